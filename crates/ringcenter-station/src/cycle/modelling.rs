//! The modelling task (thesis ch. 3, priority 2) apart from the servo: it folds the points the
//! servo hands it into the estimator, refits and decides validity, and hands the model back.
//! The two sides speak only through two single-producer single-consumer ring buffers
//! (`rtrb`: wait-free, no allocation after construction), so the [`Modeller`] can run on the
//! servo's thread (the virtual executor, which polls it right after the servo) or on a thread
//! of its own (the real-time executor) with the same code on both sides.
//!
//! The modelling task also carries the push planner ([`PushPlanner`], `planning`): the
//! thesis's priority-2 work, which may take longer than a servo period, off the servo's tick.
//!
//! The servo keeps the bookkeeping that decides what the models mean (the window of points,
//! the form map, teaching it): all of it is cheap and in order. The modeller holds the one
//! part whose cost grows with the data, the estimator. Every request is answered, with or
//! without a model, so the servo knows how far behind the modeller is.

use super::planning::PushPlanner;
use crate::events::Sample;
use ringcenter_core::geometry::roller::RollerTip;
use ringcenter_core::geometry::validity::{Band, Decision as Validity, Validity as ValidityRule};
use ringcenter_core::geometry::{AnyEstimator, Estimate, Estimator};

/// Messages from the servo, in acquisition order. A message of a newer window generation
/// than the modeller's starts a new window (the push before it moved the part).
#[derive(Debug, Clone, Copy)]
pub(super) struct ToModel {
    pub generation: u32,
    pub kind: ToModelKind,
}

#[derive(Debug, Clone, Copy)]
pub(super) enum ToModelKind {
    /// A point for the estimator: table angle and radius, form already subtracted, m.
    Point { theta: f64, r: f64 },
    /// Refit now. `window_len` is the servo's window length then (the points this model rests
    /// on), `request` its number.
    Fit { window_len: usize, request: u64 },
}

/// The answer to one `Fit`.
#[derive(Debug, Clone, Copy)]
pub(super) struct FromModel {
    pub generation: u32,
    pub window_len: usize,
    pub request: u64,
    /// The model with both validity decisions and the chosen one; None when the estimator
    /// has nothing to say yet.
    pub model: Option<Fitted>,
}

#[derive(Debug, Clone, Copy)]
pub(super) struct Fitted {
    pub estimate: Estimate,
    pub sem: Validity,
    pub covariance: Validity,
    pub chosen: Validity,
}

/// A push does not start while a model request has waited longer than this many servo
/// periods: the model it was planned from may be about to change.
pub const MODEL_HOLD_PERIODS: f64 = 5.0;
/// A model request unanswered for this long (cycle time, s) is a stalled modelling task: the
/// cycle stops under control with `planning_overrun`.
pub const MODEL_STALL: f64 = 1.0;

/// Room in the servo -> modelling ring: a full window of points and the requests between
/// them, twice over. The servo drops a point the ring has no room for (counted by
/// [`Modeller::dropped`]'s servo-side twin), never waits.
pub(super) const TO_MODEL_CAPACITY: usize = 8192;
/// Room for answers: the servo takes them every tick.
pub(super) const FROM_MODEL_CAPACITY: usize = 256;

/// The modelling task: the estimator and its validity rule, behind its two rings, and the
/// push planner behind its own two.
pub struct Modeller {
    planner: PushPlanner,
    estimator: RollerTip<AnyEstimator>,
    validity: ValidityRule,
    generation: u32,
    input: rtrb::Consumer<ToModel>,
    output: rtrb::Producer<FromModel>,
    /// Answers the servo had no room for (it stopped taking them: it has ended).
    lost_answers: u64,
}

impl Modeller {
    pub(super) fn new(
        planner: PushPlanner,
        estimator: RollerTip<AnyEstimator>,
        validity: ValidityRule,
        input: rtrb::Consumer<ToModel>,
        output: rtrb::Producer<FromModel>,
    ) -> Modeller {
        Modeller { planner, estimator, validity, generation: 0, input, output, lost_answers: 0 }
    }

    /// Work through every model request waiting; returns the number of fits made.
    pub fn poll(&mut self) -> usize {
        let mut fits = 0;
        while let Ok(msg) = self.input.pop() {
            if msg.generation != self.generation {
                self.generation = msg.generation;
                self.estimator.reset();
            }
            match msg.kind {
                ToModelKind::Point { theta, r } => {
                    // A full buffer or a non-finite point: the sample is dropped and the model
                    // carries on with what it has; a cycle that long has timed out anyway.
                    let _ = self.estimator.push(theta, r);
                }
                ToModelKind::Fit { window_len, request } => {
                    fits += 1;
                    let model = self.estimator.estimate().ok().map(|e| {
                        let (sem, covariance) = self.validity.both(&e);
                        let chosen = match self.validity.band {
                            Band::Sem => sem,
                            Band::Covariance => covariance,
                        };
                        Fitted { estimate: e, sem, covariance, chosen }
                    });
                    let answer = FromModel { generation: self.generation, window_len, request, model };
                    if self.output.push(answer).is_err() {
                        self.lost_answers += 1;
                    }
                }
            }
        }
        fits
    }

    /// Work through every planning job waiting; returns the number done.
    pub fn poll_plans(&mut self) -> usize {
        self.planner.poll()
    }

    /// Is a message waiting, for the estimator or the planner?
    pub fn has_work(&self) -> bool {
        !self.input.is_empty() || self.planner.has_work()
    }

    /// Answers lost because the servo stopped taking them.
    pub fn lost_answers(&self) -> u64 {
        self.lost_answers + self.planner.lost_answers()
    }
}

/// The servo's ends of the two rings and what it knows of the modeller's progress.
pub(super) struct ModelLink {
    pub to_model: rtrb::Producer<ToModel>,
    pub from_model: rtrb::Consumer<FromModel>,
    /// The present window's generation (raised when a push ends).
    pub generation: u32,
    /// Fit requests sent, and the newest one answered.
    pub requested: u64,
    pub answered: u64,
    /// Cycle time since which the oldest unanswered request waits, s.
    pub waiting_since: Option<f64>,
    /// Points the ring had no room for (the modeller is stalled).
    pub dropped: u64,
}

impl ModelLink {
    pub fn send_point(&mut self, s: &Sample, r: f64) {
        let msg = ToModel { generation: self.generation, kind: ToModelKind::Point { theta: s.theta, r } };
        if self.to_model.push(msg).is_err() {
            self.dropped += 1;
        }
    }

    /// Ask for a fit; false if the ring had no room (the request is lost and counted).
    pub fn request_fit(&mut self, t: f64, window_len: usize) -> bool {
        let msg = ToModel { generation: self.generation, kind: ToModelKind::Fit { window_len, request: self.requested + 1 } };
        if self.to_model.push(msg).is_err() {
            self.dropped += 1;
            return false;
        }
        self.requested += 1;
        self.waiting_since.get_or_insert(t);
        true
    }

    /// Note an answer received at cycle time `now`.
    pub fn answered(&mut self, request: u64, now: f64) {
        self.answered = self.answered.max(request);
        // Requests are answered in order; one still open waits from about now (its exact
        // request time is within one modelling interval of it).
        self.waiting_since = (self.answered < self.requested).then_some(now);
    }
}

/// The two rings of one cycle: the servo's link and the modeller (with the planner).
pub(super) fn channel(estimator: RollerTip<AnyEstimator>, validity: ValidityRule, planner: PushPlanner) -> (ModelLink, Modeller) {
    let (to_model, input) = rtrb::RingBuffer::new(TO_MODEL_CAPACITY);
    let (output, from_model) = rtrb::RingBuffer::new(FROM_MODEL_CAPACITY);
    let link = ModelLink { to_model, from_model, generation: 0, requested: 0, answered: 0, waiting_since: None, dropped: 0 };
    (link, Modeller::new(planner, estimator, validity, input, output))
}
