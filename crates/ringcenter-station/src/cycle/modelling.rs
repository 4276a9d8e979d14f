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
use ringcenter_core::geometry::known_radius::KnownRadius;
use ringcenter_core::geometry::roller::RollerTip;
use ringcenter_core::geometry::validity::{Band, Decision as Validity, Validity as ValidityRule};
use ringcenter_core::geometry::{AnyEstimator, Estimate, Estimator, ProbeLine};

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
    /// on), `request` its number; `radius` the part's radius if the cycle knows it.
    Fit { window_len: usize, request: u64, radius: Option<RadiusPrior> },
}

/// The part's radius as a full-turn model measured it, for the windows after: on a partial
/// turn of a form-corrected window the centre is fitted with it known
/// ([`KnownRadius`]), where the limacon holds (offsets up to `max_offset`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct RadiusPrior {
    /// The part's radius and its standard uncertainty, m.
    pub radius: f64,
    pub std: f64,
    /// The limacon's error d^2 / (2 R) stays within a few hundredths of a micrometre up to
    /// this offset, m.
    pub max_offset: f64,
}

impl RadiusPrior {
    /// The limacon's error allowed, m.
    const LIMACON_ERROR: f64 = 0.02e-6;
    /// The least uncertainty granted a measured radius, m: the form map's own error and the
    /// probe's repeatability over a cycle are of this order.
    const STD_FLOOR: f64 = 0.05e-6;

    /// From a model over a full turn: its radius to the standard error of a mean over its
    /// points.
    pub fn of(e: &Estimate) -> RadiusPrior {
        let std = (e.residual_rms / (e.points.max(1) as f64).sqrt()).max(Self::STD_FLOOR);
        RadiusPrior { radius: e.radius, std, max_offset: (2.0 * e.radius * Self::LIMACON_ERROR).sqrt() }
    }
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
    /// The same window's points about the spindle axis (the roller's centre where the probe
    /// line meets it), for a centre at a known radius.
    known: KnownRadius,
    probe_line: ProbeLine,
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
        probe_line: ProbeLine,
        validity: ValidityRule,
        input: rtrb::Consumer<ToModel>,
        output: rtrb::Producer<FromModel>,
    ) -> Modeller {
        Modeller { planner, estimator, known: KnownRadius::default(), probe_line, validity, generation: 0, input, output, lost_answers: 0 }
    }

    /// Work through every model request waiting; returns the number of fits made.
    pub fn poll(&mut self) -> usize {
        let mut fits = 0;
        while let Ok(msg) = self.input.pop() {
            if msg.generation != self.generation {
                self.generation = msg.generation;
                self.estimator.reset();
                self.known.reset();
            }
            match msg.kind {
                ToModelKind::Point { theta, r } => {
                    // A full buffer or a non-finite point: the sample is dropped and the model
                    // carries on with what it has; a cycle that long has timed out anyway.
                    let _ = self.estimator.push(theta, r);
                    // Readings plus the roller's radius lie on the circle of R + R_tip, at the
                    // contact's polar angle and distance about the axis.
                    let (angle, rho) = self.probe_line.polar(theta, r + self.estimator.radius);
                    self.known.push(angle, rho);
                }
                ToModelKind::Fit { window_len, request, radius } => {
                    fits += 1;
                    let (known, rt) = (&self.known, self.estimator.radius);
                    let model = self.estimator.estimate().ok().map(|e| radius.and_then(|p| at_known_radius(&e, known, rt, &p)).unwrap_or(e)).map(|e| {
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

/// The centre of a partial-turn model `e` refitted on the same points (`known`, fed the roller
/// centre's polar position about the axis: readings plus `roller` along the probe line) at the
/// part's known radius, if it is the surer of the two and the limacon holds at its offset. A
/// full turn keeps the three-parameter fit: it needs no prior, and the verdict rests on it
/// alone.
fn at_known_radius(e: &Estimate, known: &KnownRadius, roller: f64, prior: &RadiusPrior) -> Option<Estimate> {
    if e.covered() + 1e-9 >= std::f64::consts::TAU {
        return None;
    }
    let k = known.estimate(prior.radius + roller, prior.std, e.span)?;
    (k.offset <= prior.max_offset && k.offset_std < e.offset_std).then_some(Estimate { radius: prior.radius, points: e.points, ..k })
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
    pub fn request_fit(&mut self, t: f64, window_len: usize, radius: Option<RadiusPrior>) -> bool {
        let msg = ToModel { generation: self.generation, kind: ToModelKind::Fit { window_len, request: self.requested + 1, radius } };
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
pub(super) fn channel(estimator: RollerTip<AnyEstimator>, probe_line: ProbeLine, validity: ValidityRule, planner: PushPlanner) -> (ModelLink, Modeller) {
    let (to_model, input) = rtrb::RingBuffer::new(TO_MODEL_CAPACITY);
    let (output, from_model) = rtrb::RingBuffer::new(FROM_MODEL_CAPACITY);
    let link = ModelLink { to_model, from_model, generation: 0, requested: 0, answered: 0, waiting_since: None, dropped: 0 };
    (link, Modeller::new(planner, estimator, probe_line, validity, input, output))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ringcenter_core::geometry::{EstimatorConfig, Method};
    use ringcenter_core::planning::push::surface_on_line;

    /// A roller of radius `rt` on a ring of radius `r` centred at `c`: the reading at `theta`
    /// (the roller's lowest point, its centre on the circle of radius r + rt).
    fn reading(r: f64, rt: f64, c: [f64; 2], theta: f64) -> f64 {
        surface_on_line(c[0].hypot(c[1]), r + rt, c[1].atan2(c[0]) - theta) - rt
    }

    /// A small deterministic reading noise, uniform in +-0.4 um.
    fn noise(k: usize) -> f64 {
        0.4e-6 * (((k as f64 * 12.9898).sin() * 43758.5453).fract().abs() * 2.0 - 1.0)
    }

    fn fed(points: &[[f64; 2]], rt: f64, line: ProbeLine) -> (RollerTip<AnyEstimator>, KnownRadius) {
        let cfg = EstimatorConfig { probe_line: line, ..EstimatorConfig::default() };
        let mut est = RollerTip::new(Method::Taubin.build(&cfg).unwrap(), rt);
        let mut known = KnownRadius::default();
        for p in points {
            est.push(p[0], p[1]).unwrap();
            let (angle, rho) = line.polar(p[0], p[1] + rt);
            known.push(angle, rho);
        }
        (est, known)
    }

    #[test]
    fn a_probe_line_beside_the_axis_is_fitted_about_the_axis() {
        // The line 2 mm beside the axis: the roller's centre at t u + h v on the circle of
        // R + R_tip about c, read as t - R_tip.
        let (r, rt, h, c) = (0.06194, 3.75e-3, 2e-3, [2.2e-6, -1.6e-6]);
        let line = ProbeLine { offset: h };
        let read = |th: f64| {
            let (s, co) = th.sin_cos();
            let (u, v) = ([co, s], [-s, co]);
            let p = [h * v[0] - c[0], h * v[1] - c[1]];
            let b = p[0] * u[0] + p[1] * u[1];
            let q = p[0] * p[0] + p[1] * p[1] - (r + rt) * (r + rt);
            -b + (b * b - q).sqrt() - rt
        };
        let exact: Vec<[f64; 2]> = (0..50).map(|k| 1.0 + (2.0 * k as f64).to_radians()).map(|th| [th, read(th)]).collect();
        let (est, known) = fed(&exact, rt, line);
        let k = known.estimate(r + rt, 0.0, est.span()).unwrap();
        assert!((k.cx() - c[0]).hypot(k.cy() - c[1]) < 1e-10, "{k:?}");
        // With the reading's noise it is the surer fit, and it holds the centre.
        let noisy: Vec<[f64; 2]> = exact.iter().enumerate().map(|(i, p)| [p[0], p[1] + noise(i)]).collect();
        let (est, known) = fed(&noisy, rt, line);
        let prior = RadiusPrior { radius: r, std: 0.05e-6, max_offset: 50e-6 };
        let k = at_known_radius(&est.estimate().unwrap(), &known, rt, &prior).expect("a partial turn at a known radius");
        assert!((k.cx() - c[0]).hypot(k.cy() - c[1]) < 3.0 * k.offset_std.max(k.offset * k.direction_std), "{k:?}");
    }

    #[test]
    fn a_partial_turn_is_fitted_at_the_known_radius_and_a_full_turn_is_not() {
        // Part 1's ring (61.94 mm, the 3.75 mm roller) 2.7 um off, read with 0.4 um of noise
        // over 100 deg: the window after a small push.
        let (r, rt, c) = (0.06194, 3.75e-3, [2.2e-6, -1.6e-6]);
        let arc: Vec<[f64; 2]> =
            (0..50).map(|k| 1.0 + (2.0 * k as f64).to_radians()).enumerate().map(|(k, th)| [th, reading(r, rt, c, th) + noise(k)]).collect();
        let (est, known) = fed(&arc, rt, ProbeLine::default());
        let e = est.estimate().unwrap();
        let prior = RadiusPrior { radius: r, std: 0.05e-6, max_offset: (2.0 * r * 0.02e-6f64).sqrt() };
        let k = at_known_radius(&e, &known, rt, &prior).expect("a partial turn at a known radius");
        assert!(k.offset_std * 2.0 < e.offset_std, "known {:.3e} against {:.3e}", k.offset_std, e.offset_std);
        assert_eq!((k.radius, k.points, k.span), (r, e.points, e.span));
        let err = (k.cx() - c[0]).hypot(k.cy() - c[1]);
        assert!(err < 3.0 * k.offset_std.max(k.offset * k.direction_std), "{err:e} off, {:.3e} std", k.offset_std);
        // Beyond the limacon's reach (here a prior allowing 1 um) the three-parameter fit stays.
        assert!(at_known_radius(&e, &known, rt, &RadiusPrior { max_offset: 1e-6, ..prior }).is_none());
        // A full turn needs no prior.
        let turn: Vec<[f64; 2]> = (0..180).map(|k| (2.0 * k as f64).to_radians()).map(|th| [th, reading(r, rt, c, th)]).collect();
        let (est, known) = fed(&turn, rt, ProbeLine::default());
        assert!(at_known_radius(&est.estimate().unwrap(), &known, rt, &prior).is_none());
    }

    #[test]
    fn the_prior_is_the_full_turn_radius_to_its_standard_error() {
        let e = Estimate { offset: 1e-6, direction: 0.0, radius: 0.062, offset_std: 0.1e-6, direction_std: 0.1, residual_rms: 0.8e-6, points: 64, span: 6.2 };
        let p = RadiusPrior::of(&e);
        assert!((p.std - 0.1e-6).abs() < 1e-15 && p.radius == 0.062);
        // 0.02 um of limacon error at 50 um off a 62 mm ring.
        assert!((p.max_offset - 49.8e-6).abs() < 0.1e-6, "{:e}", p.max_offset);
        assert_eq!(RadiusPrior::of(&Estimate { residual_rms: 0.0, ..e }).std, RadiusPrior::STD_FLOOR);
    }
}
