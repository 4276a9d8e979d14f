//! The planning task apart from the servo: the push planner (free-slide compensation, the
//! start-velocity replan, the bandstop's shaping check) and the live friction estimate, the
//! cycle's two expensive computations (a light part's plan simulates its free slide under the
//! probe's force: 8 to 46 ms on this machine, several servo periods at 100 Hz).
//!
//! The servo builds each job from what it knows (the model, the learnt form, the adaptation,
//! the table's speed) and hands it over a single-producer single-consumer ring; the
//! [`PushPlanner`] holds the planner and the friction estimate's running mean, works the
//! jobs in order (a friction estimate always reaches the plan after it) and answers on a
//! second ring. It lives in the [`Modeller`](super::Modeller), so it runs wherever the
//! modelling task runs: on the servo's thread on the virtual executor, which answers each
//! job in the tick that asked (the cycle's events and outcome are those of a planner called
//! in place), and on the modelling thread on the real-time executor, where the servo keeps
//! following until the answer is there.

use super::plan::shaped_move;
use crate::config::CycleConfig;
use crate::events::FrictionRecord;
use ringcenter_core::planning::compensation::CompensationConfig;
use ringcenter_core::planning::planner::{FullPlan, PlanInput, Planner};
use ringcenter_core::planning::push::{closing_profile, surface_on_line, PushPlan};
use ringcenter_core::planning::push_friction::{estimate_push, ClosingProfile, PushObservation};
use ringcenter_core::planning::reaction::ReactionParams;
use ringcenter_hal::StationInfo;

/// Messages from the servo, in order.
#[derive(Debug, Clone, Copy)]
pub(super) enum ToPlan {
    /// A controlled move began; its stream as played (slide speed toward the part, m/s; none:
    /// the trapezoid) is the next `samples` values of the stream ring, for the friction job
    /// about that push.
    MoveStarted {
        samples: usize,
    },
    Friction(FrictionJob),
    Push(PushJob),
}

/// What a finished push tells the friction estimate: the push as planned and commanded, and
/// the move the models saw after it.
#[derive(Debug, Clone, Copy)]
pub(super) struct FrictionJob {
    pub number: usize,
    pub push: PushPlan,
    /// The model the push was planned from: the offset and radius it met, m.
    pub offset: f64,
    pub radius: f64,
    /// The table's speed during the push, rad/s, and the stream's period, s.
    pub table_rate: f64,
    pub stream_period: f64,
    /// The pusher's commanded travel past first contact, m.
    pub travel: f64,
    pub peak_force: Option<f64>,
    /// The centre's move from the model before the push to the one after it, m.
    pub moved: f64,
}

/// A push to plan: the planner's input and how to set the planner up for it.
#[derive(Debug, Clone, Copy)]
pub(super) struct PushJob {
    pub request: u64,
    pub input: PlanInput,
    /// The circle the pusher meets, m (the start-velocity replan's surface).
    pub offset: f64,
    pub radius: f64,
    pub setup: Setup,
}

#[derive(Debug, Clone, Copy)]
pub(super) enum Setup {
    /// A push to the centre: shaped if the part has a bandstop and the shaped move is
    /// playable (then with `shaped_gap`), else plain with `gap`; `fine`: the fixed fine
    /// velocity, with compensation keeping its distance rule only.
    Plain { gap: f64, shaped_gap: f64, fine: bool },
    /// A one-quantum push: plain, no compensation, jump-in to `gap`.
    Quantum { gap: f64 },
}

/// Answers, in the order of the jobs.
#[derive(Debug, Clone)]
pub(super) enum FromPlan {
    /// The plan, and for a shaped one an empty buffer with room for its stream (the servo
    /// writes the stream when the controlled move starts, from the slide's position then,
    /// without allocating).
    Push { request: u64, plan: Result<FullPlan, String>, stream_buffer: Vec<f64> },
    /// The friction estimate of a push (None: the push told it nothing).
    Friction(Option<FrictionRecord>),
}

/// Samples of room beyond the planned stream's in the buffer the servo writes it into.
const STREAM_SLACK: usize = 64;

/// Room for jobs (a cycle has at most a push's plan, its friction estimate and its move's start
/// in flight), for a controlled move's stream (about 30 s at 1 kHz), and for answers.
pub(super) const TO_PLAN_CAPACITY: usize = 64;
pub(super) const STREAM_CAPACITY: usize = 1 << 15;
pub(super) const FROM_PLAN_CAPACITY: usize = 64;

/// The friction estimate's settings, from the cycle's configuration.
#[derive(Debug, Clone, Copy)]
struct FrictionRule {
    model: ReactionParams,
    nominal_mu_static: f64,
    kinetic_ratio: f64,
    dead_band: f64,
    max_factor: f64,
}

/// The planner and the friction estimate, behind their rings.
pub struct PushPlanner {
    planner: Planner,
    /// Pushes slower than this are played plain, m/s: the planner's model has the part keep
    /// contact there, so there is no stiction resonance for the bandstop to take out.
    shaping_min_velocity: f64,
    info: StationInfo,
    friction: FrictionRule,
    /// The friction estimates so far: their sum and count.
    friction_sum: (f64, usize),
    /// The stream of the last controlled move, which the next friction job is about.
    stream: Vec<f64>,
    input: rtrb::Consumer<ToPlan>,
    streamed: rtrb::Consumer<f64>,
    output: rtrb::Producer<FromPlan>,
    lost_answers: u64,
}

impl PushPlanner {
    /// Work through every job waiting; returns the number of jobs done.
    pub fn poll(&mut self) -> usize {
        let mut jobs = 0;
        while let Ok(msg) = self.input.pop() {
            let answer = match msg {
                ToPlan::MoveStarted { samples } => {
                    self.stream.clear();
                    // The servo wrote them before the message.
                    self.stream.extend(std::iter::from_fn(|| self.streamed.pop().ok()).take(samples));
                    continue;
                }
                ToPlan::Friction(job) => FromPlan::Friction(self.learn_friction(&job)),
                ToPlan::Push(job) => {
                    let (plan, stream_buffer) = match self.plan(&job) {
                        Ok((plan, buffer)) => (Ok(plan), buffer),
                        Err(e) => (Err(e), Vec::new()),
                    };
                    FromPlan::Push { request: job.request, plan, stream_buffer }
                }
            };
            jobs += 1;
            if self.output.push(answer).is_err() {
                self.lost_answers += 1;
            }
        }
        jobs
    }

    pub fn has_work(&self) -> bool {
        !self.input.is_empty()
    }

    /// Answers lost because the servo stopped taking them.
    pub fn lost_answers(&self) -> u64 {
        self.lost_answers
    }

    /// The plan, and a buffer for its stream if it is shaped (empty otherwise).
    fn plan(&self, job: &PushJob) -> Result<(FullPlan, Vec<f64>), String> {
        match job.setup {
            Setup::Quantum { gap } => {
                let mut planner = self.planner.clone();
                planner.reaction = None;
                planner.compensation = CompensationConfig::OFF;
                // A quantum push is played plain: its move is one breakaway jump, with no
                // sustained sliding for the bandstop to smooth, and it lands where the jump's
                // moment puts it, not where the shaped profile's delayed centroid (the lag the
                // lead absorbs) would. Shaped, the centre-aimed quantum pushes of 50 part-4
                // cycles landed at a median 2.61 um from the axis (36 % within 2 um) against
                // 1.69 um (62 %) plain (docs/cycle.md).
                planner.shaping = None;
                planner.moves.safety_gap = gap;
                Ok((plan_with_start_velocity(&planner, job)?, Vec::new()))
            }
            Setup::Plain { gap, shaped_gap, fine } => {
                let plan = self.plain(job, true, gap, shaped_gap, fine)?;
                let Some(filter) = &self.planner.shaping else { return Ok((plan, Vec::new())) };
                // Shape only pushes fast enough for the part to leave the pusher in the
                // planner's model: the bandstop is there for that stiction resonance, and below
                // it (the heavy part's fine pushes) the shaped move only adds its lag to the
                // timing. Shaped, part 4's fine pushes went 0.72 deg off their aim (median, 50
                // cycles) against 0.44 deg plain. And the lead absorbs the filter's lag only if
                // the shaped profile is what will be played: one the slide cannot follow
                // (acceleration or speed over its limits, the fastest first pushes) is planned
                // and played plain, so the lead and the move agree.
                let shaped = (plan.push.push_velocity >= self.shaping_min_velocity)
                    .then(|| shaped_move(filter, &plan, plan.push.jump_in_target, &self.info, Vec::new()))
                    .flatten();
                match shaped {
                    Some(ringcenter_hal::Command::SlideStream { velocities: mut buffer }) => {
                        // The stream from where the jump-in really ends may be a sample or two
                        // longer than this one.
                        let room = buffer.capacity() + STREAM_SLACK;
                        buffer.clear();
                        buffer.reserve_exact(room);
                        Ok((plan, buffer))
                    }
                    _ => Ok((self.plain(job, false, gap, shaped_gap, fine)?, Vec::new())),
                }
            }
        }
    }

    /// A push to the centre, through the bandstop if `shape` and the part has one.
    fn plain(&self, job: &PushJob, shape: bool, gap: f64, shaped_gap: f64, fine: bool) -> Result<FullPlan, String> {
        let mut planner = self.planner.clone();
        if !shape {
            planner.shaping = None;
        }
        // The filter shapes the command from its first sample: meet the part in its start.
        planner.moves.safety_gap = if planner.shaping.is_some() { shaped_gap } else { gap };
        if fine {
            // The fine velocity is chosen against stick-slip: compensation keeps its
            // distance rule but must not slow the push back into the staircase.
            planner.compensation.velocity = false;
        }
        plan_with_start_velocity(&planner, job)
    }

    /// Judge a push's friction from the move the models saw and plan with the running mean
    /// (thesis eq. 6.12-6.15, docs/planning.md).
    fn learn_friction(&mut self, job: &FrictionJob) -> Option<FrictionRecord> {
        // The impact and the ride follow the speed the faces close at, the table's turn
        // included, and a shaped push's stream as played.
        let stream = (!self.stream.is_empty()).then_some(self.stream.as_slice());
        let speeds = closing_profile(&job.push, job.offset, job.radius, job.table_rate, stream, job.stream_period);
        let free_slide = job.moved - job.travel;
        let obs = PushObservation {
            velocity: job.push.push_velocity,
            travel: job.travel,
            decel: job.push.accel,
            peak_force: job.peak_force,
            free_slide: Some(free_slide),
            table_rate: job.table_rate,
            offset: job.offset,
            profile: (speeds.len() >= 2).then_some(ClosingProfile { speeds, period: job.stream_period }),
        };
        let Ok(Some(est)) = estimate_push(&self.friction.model, &obs) else { return None };
        let rule = self.friction;
        let nominal = rule.nominal_mu_static;
        self.friction_sum.0 += est.mu_static;
        self.friction_sum.1 += 1;
        // The nominal counts as one estimate: a single push does not overrule it alone.
        let mean = (nominal + self.friction_sum.0) / (1 + self.friction_sum.1) as f64;
        // Within the per-push scatter of the nominal the estimate is no evidence against it.
        let mu = if (mean / nominal - 1.0).abs() <= rule.dead_band { nominal } else { mean.clamp(nominal / rule.max_factor, nominal * rule.max_factor) };
        if let Some(r) = &mut self.planner.reaction {
            r.mu_static = mu;
            r.mu_kinetic = rule.kinetic_ratio * mu;
        }
        self.planner.energy.mu_kinetic = rule.kinetic_ratio * mu;
        Some(FrictionRecord {
            number: job.number,
            mu_static: est.mu_static,
            from_force: est.from_force,
            from_slide: est.from_slide,
            force_weight: est.force_weight,
            slide_weight: est.slide_weight,
            peak_force: obs.peak_force,
            free_slide,
            velocity: obs.velocity,
            planning_mu_static: mu,
        })
    }
}

/// Plan once with the slide at rest, then again with the velocity the following slide will
/// have when the push starts: the surface on the line at world angle psi is x(psi) and moves
/// at dx/dpsi * dpsi/dt with dpsi/dt = -w, i.e. toward the axis at dx/dpsi * w.
fn plan_with_start_velocity(planner: &Planner, job: &PushJob) -> Result<FullPlan, String> {
    let mut input = job.input;
    let first = planner.plan(&input).map_err(|x| x.to_string())?;
    let psi = first.push.lead_angle;
    let h = 1e-6;
    let dx = (surface_on_line(job.offset, job.radius, psi + h) - surface_on_line(job.offset, job.radius, psi - h)) / (2.0 * h);
    input.start_velocity = dx * input.theta_rate;
    planner.replan_start(&input, &first).map_err(|x| x.to_string())
}

/// The servo's ends of the planning rings and what it knows of the planner's progress.
pub(super) struct PlanLink {
    pub to_plan: rtrb::Producer<ToPlan>,
    to_stream: rtrb::Producer<f64>,
    pub from_plan: rtrb::Consumer<FromPlan>,
    /// Push jobs sent (the newest's number).
    pub requested: u64,
    /// A job has been sent since the executor last asked ([`PlanLink::take_sent`]).
    pub sent: bool,
}

impl PlanLink {
    /// Send a message; false if the ring had no room (the planner is stalled: the job is lost,
    /// and the plan waited for is caught by the stall rule).
    pub fn send(&mut self, msg: ToPlan) -> bool {
        self.sent = true;
        self.to_plan.push(msg).is_ok()
    }

    /// A controlled move began, playing `stream` (empty: the trapezoid), m/s toward the part.
    /// A stream longer than the ring's room is cut there (the friction estimate models less of
    /// the push).
    pub fn move_started(&mut self, stream: impl Iterator<Item = f64>) {
        let mut samples = 0;
        for v in stream {
            if self.to_stream.push(v).is_err() {
                break;
            }
            samples += 1;
        }
        self.send(ToPlan::MoveStarted { samples });
    }

    pub fn take_sent(&mut self) -> bool {
        std::mem::take(&mut self.sent)
    }
}

/// The planning rings of one cycle: the servo's link and the planner, set up from the
/// cycle's configuration, its planner and the shaping threshold.
pub(super) fn channel(cfg: &CycleConfig, info: &StationInfo, planner: Planner, shaping_min_velocity: f64) -> (PlanLink, PushPlanner) {
    let (to_plan, input) = rtrb::RingBuffer::new(TO_PLAN_CAPACITY);
    let (to_stream, streamed) = rtrb::RingBuffer::new(STREAM_CAPACITY);
    let (output, from_plan) = rtrb::RingBuffer::new(FROM_PLAN_CAPACITY);
    let friction = FrictionRule {
        model: cfg.estimation_model(),
        nominal_mu_static: cfg.reaction.mu_static,
        kinetic_ratio: cfg.reaction.mu_kinetic / cfg.reaction.mu_static,
        dead_band: cfg.friction_dead_band,
        max_factor: cfg.friction_max_factor,
    };
    let worker = PushPlanner {
        planner,
        shaping_min_velocity,
        info: info.clone(),
        friction,
        friction_sum: (0.0, 0),
        stream: Vec::with_capacity(STREAM_CAPACITY),
        input,
        streamed,
        output,
        lost_answers: 0,
    };
    (PlanLink { to_plan, to_stream, from_plan, requested: 0, sent: false }, worker)
}
