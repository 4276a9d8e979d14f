//! The centering cycle as an explicit state machine and its tasks (thesis ch. 3 and 5,
//! Fig 3.x cycle; SEED-NOTES sections 2, 4, 5): spin up, approach, search, follow and
//! measure, plan, push (jump-in, pause, controlled move), settle, repeat until the validated
//! estimate is within tolerance; then retract and spin down. Faults end it in a safe state.
//!
//! The tasks, in the thesis's priority order: [`Cycle::servo`] (servo and acquisition, every
//! tick, fixed order: read, check, acquire, control, command), [`Cycle::model`] (every
//! `model_every` of spindle rotation: refit and decide validity), [`Cycle::comm`] (10 Hz:
//! hand the new events to the host side). They see the [`Station`] and the time the executor
//! hands them, nothing else. Points cross from acquisition to modelling, and models back,
//! through two lock-free rings (`modelling`), so an executor on threads runs the
//! [`Modeller`] on a thread of its own ([`Cycle::take_modeller`]) without changing this code.
//! The push planner and the friction estimate, which may take longer than a servo period,
//! travel with the modeller behind two more rings (`planning`): the servo asks for a plan
//! and keeps following until it is there.

mod drives;
mod friction;
mod modelling;
mod plan;
mod planning;
pub mod plausibility;

use modelling::{ModelLink, RadiusPrior};
pub use modelling::{Modeller, MODEL_HOLD_PERIODS, MODEL_STALL};
use planning::{FrictionJob, FromPlan, PlanLink, ToPlan};

use plan::{resonance_bandstop, shaped_move};

use crate::config::CycleConfig;
use crate::events::{Event, EventLog, Fault, Phase, PushOutcome, Sample};
use crate::form::FormMap;
use crate::policy::judge::{self, Judged};
use crate::policy::uncertainty::{self, Uncertainty};
use crate::policy::verdict::Evaluation;
use crate::policy::{self, slip, Decision, Memory, Now, PushKind, Rule};
use crate::safety::{self, StopCategory};
use plausibility::{Plausibility, Probe};
use ringcenter_core::filter::Sos;
use ringcenter_core::following::Follower;
use ringcenter_core::geometry::roller::RollerTip;
use ringcenter_core::geometry::validity::Decision as Validity;
use ringcenter_core::geometry::Estimate;
use ringcenter_core::planning::adaptation::{Adaptation, Centre};
use ringcenter_core::planning::compensation::CompensationConfig;
use ringcenter_core::planning::planner::{FullPlan, Planner};
use ringcenter_core::planning::push::{surface_on_line, PushPlan};
use ringcenter_core::planning::spindle::SpindleRule;
use ringcenter_core::planning::velocity::EnergyBalance;
use ringcenter_hal::{Command, Feedback, HalError, Station, StationInfo};
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// The outcome of one cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CycleResult {
    /// The result evaluation (OPC 40001-101): `ok` only when the part conforms.
    pub verdict: Evaluation,
    /// The policy rule or the fault that ended the cycle.
    #[serde(deserialize_with = "crate::events::static_name")]
    pub decided_by: crate::events::StaticName,
    /// The verdict is `ok`.
    pub centered: bool,
    pub fault: Option<Fault>,
    /// The last validated model's offset and direction (table frame), m and rad.
    pub final_offset_estimated: Option<f64>,
    pub final_direction_estimated: Option<f64>,
    /// The expanded uncertainty (k = 2) of that offset, m, and its budget.
    pub final_offset_uncertainty: Option<f64>,
    pub final_uncertainty_budget: Option<Uncertainty>,
    /// Time to the verdict (or to the fault), s.
    pub cycle_time: f64,
    /// Time until retracted and spun down, s.
    pub total_time: f64,
    pub pushes: usize,
}

/// A push in progress.
#[derive(Debug, Clone, Copy)]
struct ActivePush {
    number: usize,
    plan: FullPlan,
    before: Estimate,
    peak_force: f64,
    /// The response the plan was scaled by.
    response: f64,
    kind: PushKind,
}

/// A planned push waiting for its start angle: the plan, the model it was made from, what the
/// policy asked for and the rule that asked.
#[derive(Debug, Clone, Copy)]
struct PlannedPush {
    plan: FullPlan,
    before: Estimate,
    kind: PushKind,
    rule: Rule,
}

/// Stream samples the cycle keeps room for up front (4 s at 1 kHz: the longest controlled move
/// of the thesis parts is under 2 s).
const STREAM_SAMPLES: usize = 4096;

/// A push asked of the planning task and not yet answered: what it was asked from and when.
#[derive(Debug, Clone, Copy)]
struct PendingPlan {
    request: u64,
    before: Estimate,
    kind: PushKind,
    rule: Rule,
    replan: bool,
    since: f64,
}

/// The state of one centering cycle.
pub struct Cycle {
    cfg: CycleConfig,
    info: StationInfo,
    phase: Phase,
    phase_since: f64,
    log: EventLog,
    comm_cursor: usize,
    /// The servo's ends of the rings to and from the modelling task.
    link: ModelLink,
    /// The modelling task, while it runs on the servo's thread (None while an executor runs it
    /// on its own).
    modeller: Option<Modeller>,
    /// Acquisition -> modelling queue (bounded: handed to the modeller every model request).
    queue: Vec<Sample>,
    /// Every point of the present model's window (since the last push), for the form
    /// residual at the contact point.
    window: Vec<Sample>,
    collecting: bool,
    /// The part's form against outline angle, learnt from full revolutions.
    form: FormMap,
    /// The present window's samples reach the estimator with the form subtracted.
    window_corrected: bool,
    /// Start of the first window whose samples had the form subtracted: every model logged
    /// after this cycle time is fitted to them (the map, once complete, stays so).
    form_subtracted_after: Option<f64>,
    /// The present window has already taught the form map.
    window_taught: bool,
    last_model_theta: f64,
    /// Modelling -> servo latest value: the newest model and its validity.
    latest: Option<(Estimate, Validity)>,
    /// A new model has been published since the servo last looked.
    fresh: bool,
    follower: Follower,
    /// The servo's ends of the rings to and from the planning task, and the push asked of it.
    plans: PlanLink,
    pending_plan: Option<PendingPlan>,
    /// The bandstop the controlled moves are played through (the planner has its own copy).
    shaping: Option<Sos>,
    spindle: SpindleRule,
    spindle_speed: f64,
    adaptation: Adaptation,
    adaptation_started: bool,
    push: Option<ActivePush>,
    planned: Option<PlannedPush>,
    awaiting_judgement: Option<Judged>,
    /// A judged push whose move is learnt from the first model of half a turn or more after it
    /// (or the model a push is decided on, if that comes first): a quantum push's quantum, a
    /// push to the centre's stall (`judge::count_stall`). The first models after a push see a
    /// short arc, whose centre the form moves by micrometres. Part 4, cycle 21 of `batch --seed
    /// 3000 --start-parked`: its first quantum was judged 39.0 um on a short arc for a true
    /// 34.4; every true quantum after it then looked partial, the travel grew until a double
    /// move passed for one quantum, and the cycle timed out. On a few micrometres those models
    /// read moves of 1-2 um for a true 0.3.
    to_learn: Option<Judged>,
    /// The part's radius from the newest valid full-turn model (`CycleConfig::known_radius_fit`).
    radius_prior: Option<RadiusPrior>,
    /// What the policy remembers: pushes, quanta, crossings, the slip check's reference.
    memory: Memory,
    /// The last rule logged as `Decided` (cleared when a push starts).
    last_rule: Option<Rule>,
    /// The buffer the next shaped controlled move's stream is written into (the planning
    /// task sends it with the plan: the servo does not allocate it).
    stream_buffer: Vec<f64>,
    /// A finished push waiting for its judgement to give a friction estimate.
    pending_friction: Option<FrictionJob>,
    lost_since_theta: Option<f64>,
    search_exhausted_at: Option<f64>,
    fault: Option<Fault>,
    /// When the verdict was reached (or the fault stopped the centring), the verdict and what
    /// decided it.
    decided_at: Option<f64>,
    verdict: Option<(Evaluation, &'static str)>,
    last_valid: Option<(Estimate, Uncertainty)>,
    /// Every sensor's plausibility checks and the shadow of the drives they compare with.
    plausibility: Plausibility,
    /// The commands of the present task, for the shadow (a buffer kept between ticks).
    sent: drives::Sent,
    /// The stop in progress (IEC 60204-1 category), once a fault is found.
    stop: Option<StopCategory>,
    /// The present window's first model over half a turn or more (the uncertainty's drift
    /// term compares later models with it).
    half_turn: Option<Estimate>,
    result: Option<CycleResult>,
    /// Probe gap left at the end of the last stroke, for the adaptation's miss rule.
    pending_gap: f64,
    /// The spindle reaches its commanded speed at this time; pushes wait for it.
    spindle_settled_at: f64,
    /// The table speed to turn at again after a push on a standing table, rad/s (0: none).
    resume_speed: f64,
    /// When the last push's controlled move ended: the settle counts from here.
    move_done_at: f64,
    /// While the table speeds up again after such a push, a sample is taken only this far in
    /// angle from the last one taken, rad: the spacing a tick gives at the speed it is going
    /// to (0: every tick).
    spin_up_spacing: f64,
    last_sample_theta: f64,
    /// The table speed before a slower second look (0: none): the look is for that one model's
    /// window, and the table turns at this again after the push that follows.
    before_second_look: f64,
    retract_commanded: bool,
    /// Table angle at the previous tick while waiting for the push angle.
    wait_prev_theta: f64,
    /// Table angle of the last decision while waiting for the push angle (NaN: the wait has
    /// just begun, the next tick starts the count).
    replanned_at: f64,
}

impl Cycle {
    pub fn new(cfg: CycleConfig, info: StationInfo) -> Result<Cycle, String> {
        cfg.feasibility(&info)?;
        let estimator = RollerTip::new(cfg.method.build(&cfg.estimator).map_err(|e| e.to_string())?, cfg.roller_radius);
        cfg.validity.check().map_err(|e| e.to_string())?;
        let vmax = info.slide_max_velocity;
        let follower = Follower::new(cfg.follow_kp, cfg.follow_ki, cfg.follow_set_point, vmax);
        let shaping = if cfg.bandstop && cfg.part_mass >= cfg.bandstop_min_mass { resonance_bandstop(&cfg, &info)? } else { None };
        let planner = Planner {
            energy: EnergyBalance {
                restitution: cfg.restitution,
                mu_kinetic: cfg.mu_kinetic,
                part_mass: cfg.part_mass,
                slide_mass: None,
                max_velocity: cfg.max_push_velocity.min(vmax),
            },
            moves: cfg.moves,
            aim_by_model: cfg.aim_by_turning_model,
            compensation: if cfg.compensation { cfg.compensation_config } else { CompensationConfig::OFF },
            reaction: if cfg.compensation {
                cfg.reaction.validate().map_err(|e| e.to_string())?;
                Some(cfg.reaction)
            } else {
                None
            },
            shaping: shaping.as_ref().map(|(f, _)| f.clone()),
        };
        let servo_shaping = planner.shaping.clone();
        let (plans, push_planner) = planning::channel(&cfg, &info, planner, shaping.map_or(0.0, |(_, v)| v));
        let (link, modeller) = modelling::channel(estimator, cfg.estimator.probe_line, cfg.validity, push_planner);
        let spindle = SpindleRule {
            mu_static: cfg.mu_static,
            safety_factor: cfg.spindle_safety_factor,
            min_speed: cfg.spindle_min_speed,
            max_speed: cfg.spindle_max_speed.min(info.spindle_max_speed),
        };
        let adaptation = Adaptation::new(cfg.adaptation_config, cfg.adaptation).map_err(|e| e.to_string())?;
        Ok(Cycle {
            plausibility: Plausibility::new(&cfg, &info),
            info,
            phase: Phase::Idle,
            phase_since: 0.0,
            log: EventLog::default(),
            comm_cursor: 0,
            link,
            modeller: Some(modeller),
            queue: Vec::with_capacity(1024),
            window: Vec::with_capacity(cfg.estimator.capacity),
            collecting: false,
            form: FormMap::new(crate::form::BINS),
            form_subtracted_after: None,
            window_corrected: false,
            window_taught: false,
            last_model_theta: f64::NEG_INFINITY,
            latest: None,
            fresh: false,
            follower,
            plans,
            pending_plan: None,
            shaping: servo_shaping,
            spindle,
            spindle_speed: 0.0,
            adaptation,
            adaptation_started: false,
            push: None,
            planned: None,
            awaiting_judgement: None,
            to_learn: None,
            radius_prior: None,
            memory: Memory::new(&cfg),
            last_rule: None,
            stream_buffer: Vec::new(),
            pending_friction: None,
            lost_since_theta: None,
            search_exhausted_at: None,
            fault: None,
            decided_at: None,
            verdict: None,
            last_valid: None,
            half_turn: None,
            sent: drives::Sent::with_capacity(8, STREAM_SAMPLES),
            stop: None,
            result: None,
            pending_gap: 0.0,
            spindle_settled_at: 0.0,
            resume_speed: 0.0,
            move_done_at: 0.0,
            spin_up_spacing: 0.0,
            last_sample_theta: f64::NAN,
            before_second_look: 0.0,
            retract_commanded: false,
            wait_prev_theta: f64::NAN,
            replanned_at: f64::NAN,
            cfg,
        })
    }

    pub fn config(&self) -> &CycleConfig {
        &self.cfg
    }
    pub fn phase(&self) -> Phase {
        self.phase
    }
    pub fn log(&self) -> &EventLog {
        &self.log
    }
    /// The part's form learnt so far (what later models subtract from their samples).
    pub fn form(&self) -> &FormMap {
        &self.form
    }
    /// Cycle time after which every model is fitted to samples with the form subtracted (its
    /// residual RMS is about the circle plus the form); `None` while they are as measured.
    pub fn form_subtracted_after(&self) -> Option<f64> {
        self.form_subtracted_after
    }
    pub fn result(&self) -> Option<&CycleResult> {
        self.result.as_ref()
    }
    /// The sensors' plausibility checks: spikes rejected, how close normal readings came to
    /// each bound.
    pub fn plausibility(&self) -> &Plausibility {
        &self.plausibility
    }
    pub fn finished(&self) -> bool {
        self.result.is_some()
    }
    fn enter(&mut self, t: f64, phase: Phase) {
        if self.phase != phase {
            self.phase = phase;
            self.phase_since = t;
            self.log.push(t, Event::Phase { phase });
        }
    }

    /// Stop for `fault` as the stop-category table says (`safety::RULES`): categories 0 and 1
    /// E-stop the drives and wait for the axes to rest, category 2 stops the motion and
    /// retracts. A fault found during the stop of an earlier one only stops harder.
    fn fail(&mut self, t: f64, fault: Fault, station: &mut dyn Station) {
        let category = safety::stop_category(&fault);
        if self.fault.is_some() {
            if self.stop.is_some_and(|c| category < c) {
                self.log.push(t, Event::Fault(fault));
                self.stop_now(t, category, station);
            }
            return;
        }
        self.log.push(t, Event::Fault(fault.clone()));
        // A fault ends the cycle not_ok whatever came before it (a part centred and then knocked
        // during the retract is not a centred part).
        self.verdict = Some((Evaluation::NotOk, fault.name()));
        self.fault = Some(fault);
        self.collecting = false;
        if self.decided_at.is_none() {
            self.decided_at = Some(t);
        }
        self.stop_now(t, category, station);
    }

    fn stop_now(&mut self, t: f64, category: StopCategory, station: &mut dyn Station) {
        self.stop = Some(category);
        self.log.push(t, Event::Stop { category });
        // A refused stop (the link is down) is the drives' watchdog's to make.
        let _ = safety::stop(category, station);
        self.enter(t, if category == StopCategory::Controlled { Phase::Retract } else { Phase::Faulted });
    }

    /// A fault found outside the cycle's own tasks (the executor's deadline watch).
    pub fn fault(&mut self, t: f64, fault: Fault, station: &mut dyn Station) {
        if self.result.is_none() {
            self.tapped(t, station, |c, s| c.fail(t, fault, s));
        }
    }

    /// The controller's work at tick `t` took `cost` s (the executor's account of it): past
    /// `executor::TICK_BUDGET` of the period the plan it produced came late.
    pub fn tick_cost(&mut self, t: f64, cost: f64, station: &mut dyn Station) {
        if cost > crate::executor::TICK_BUDGET * self.cfg.servo_period() {
            self.fault(t, Fault::PlanningOverrun { cost_s: cost }, station);
        }
    }

    fn command(&mut self, t: f64, station: &mut dyn Station, cmd: Command) -> bool {
        match station.command(cmd) {
            Ok(()) => true,
            Err(HalError::WrongState { .. }) if self.fault.is_some() => false,
            Err(HalError::Communication(e)) => {
                self.fail(t, Fault::CommunicationLoss { detail: format!("a command did not reach the station: {e}") }, station);
                false
            }
            Err(e) => {
                self.fail(t, Fault::Planning { detail: format!("the station refused a command: {e}") }, station);
                false
            }
        }
    }

    /// Servo and acquisition task, every tick.
    pub fn servo(&mut self, t: f64, fb: &Feedback, station: &mut dyn Station) {
        self.tapped(t, station, |c, s| c.servo_tick(t, fb, s));
    }

    /// Run a task at cycle time `t` with every command it sends handed to the plausibility
    /// checks' shadow of the drives.
    fn tapped(&mut self, t: f64, station: &mut dyn Station, task: impl FnOnce(&mut Cycle, &mut dyn Station)) {
        let mut tap = drives::Tap::new(station, std::mem::take(&mut self.sent));
        task(self, &mut tap);
        let sent = tap.sent;
        for accepted in &sent.commands {
            match accepted {
                drives::Accepted::Command(cmd) => self.plausibility.commanded(t, cmd, &self.info),
                drives::Accepted::Stream { from, to } => self.plausibility.streamed(t, &sent.samples[*from..*to], &self.info),
            }
        }
        self.sent = sent;
    }

    fn servo_tick(&mut self, t: f64, fb: &Feedback, station: &mut dyn Station) {
        if self.result.is_some() {
            return;
        }
        self.receive_models(t);
        self.receive_plans(t, station);
        let tick = plausibility::Tick {
            t,
            phase: self.phase,
            model: self.latest.filter(|(_, v)| v.valid).map(|(e, _)| e),
            push: self.push.map(|p| p.plan.push.contact_closing_velocity),
            stop: self.stop,
        };
        let seen = self.plausibility.check(&tick, fb, &self.info);
        let dt = self.cfg.servo_period();
        let theta = self.info.spindle_angle(fb.spindle_counts);
        let slide = self.info.slide_position(fb.slide_counts);
        // A rejected reading is not used: the cycle steers by the prediction for this tick.
        let (ext, rejected) = match seen.probe {
            Probe::Rejected { extension } => (extension, true),
            Probe::Accepted => (self.info.probe_extension(fb.probe.counts), false),
        };
        let force = self.info.force(fb.force_volts);
        let touching = rejected || (!fb.probe.over_range && !fb.probe.bottomed_out);
        if rejected {
            self.log.push(t, Event::ProbeRejected { theta, extension: self.info.probe_extension(fb.probe.counts), count: self.plausibility.spikes() });
        }
        if fb.watchdog {
            self.fail(t, Fault::CommunicationLoss { detail: "the drives' watchdog tripped: they missed the heartbeat".into() }, station);
        }
        if !force.is_finite() {
            self.fail(t, Fault::SensorFault { detail: format!("force sensor reads {} V", fb.force_volts) }, station);
        }
        if fb.estop && self.fault.is_none() {
            self.fail(t, Fault::EStop, station);
        }
        // The timeout bounds the centring; a cycle centred in time is not failed by its retract.
        if self.fault.is_none() && self.decided_at.is_none() && t > self.cfg.timeout {
            self.fail(t, Fault::Timeout { after_s: self.cfg.timeout }, station);
        }
        // The peak since the last reading: a collision shorter than the period shows there.
        let peak = self.info.peak_force(fb);
        if self.fault.is_none() && peak > self.cfg.collision_force {
            self.fail(t, Fault::Collision { force_n: peak }, station);
        }
        // The modelling task has not answered for this long: it is stalled, and every model
        // or plan it might still bring is stale. The servo kept its period, so stop under
        // control.
        let waited = self.model_wait(t).max(self.plan_wait(t));
        if self.fault.is_none() && self.decided_at.is_none() && waited > MODEL_STALL {
            self.fail(t, Fault::PlanningOverrun { cost_s: waited }, station);
        }
        let pushing = matches!(self.phase, Phase::JumpIn | Phase::Pause | Phase::ControlledMove);
        if self.fault.is_none() && !pushing && self.phase != Phase::Settle && force > self.cfg.unplanned_contact_force {
            self.fail(t, Fault::UnplannedContact { force_n: force }, station);
        }
        // After the checks above: a collision the same reading shows is the harder stop.
        if let Some((check, fault)) = seen.fault {
            self.log.push(t, Event::Detected { check });
            self.fail(t, fault, station);
        }

        // Acquisition: one (theta, r) point per tick while collecting; never a rejected one;
        // while the table speeds up after a standing push, one per `spin_up_spacing` of turn
        // (the first after the push always: its last angle is NaN).
        if self.spin_up_spacing > 0.0 && t >= self.spindle_settled_at {
            self.spin_up_spacing = 0.0;
        }
        let spaced = !((theta - self.last_sample_theta).abs() < self.spin_up_spacing);
        if self.collecting && touching && !rejected && spaced {
            self.last_sample_theta = theta;
            let s = Sample { theta, r: slide - ext + self.cfg.face_extension, slide, extension: ext };
            if self.queue.len() < self.queue.capacity() {
                self.queue.push(s);
            }
            self.log.push(t, Event::Sample(s));
        }

        match self.phase {
            Phase::Idle => {
                let speed = match self.cfg.spindle_override {
                    Some(w) => w,
                    None => match self.spindle.choose(self.cfg.max_offset) {
                        Ok(c) => c.speed.min(policy::when::follower_reach(&self.cfg, self.info.slide_max_velocity, self.cfg.max_offset)),
                        Err(e) => {
                            self.fail(t, Fault::Planning { detail: e.to_string() }, station);
                            return;
                        }
                    },
                };
                self.set_spindle(t, speed, self.cfg.max_offset, station);
                self.enter(t, Phase::SpinUp);
                let target = self.cfg.ready_position();
                let v = self.info.slide_max_velocity;
                if self.command(t, station, Command::SlideMove { target, velocity: v, accel: self.info.slide_max_accel }) {
                    self.enter(t, Phase::Approach);
                }
            }
            Phase::SpinUp => {}
            Phase::Approach => {
                if touching {
                    self.start_following(t);
                } else if fb.slide_motion_done {
                    // The look-ahead rule (eq. 3.3-3.6): the remaining stroke must exceed the
                    // stopping distance at the closing speed (slide plus surface).
                    let stroke_left = self.info.probe_stroke - self.cfg.face_extension;
                    let a = self.info.slide_max_accel;
                    let surface = self.cfg.max_offset * self.spindle_speed.abs();
                    let v = self.cfg.search_velocity.min(((2.0 * a * 0.5 * stroke_left).sqrt() - surface).max(1e-3));
                    if self.command(t, station, Command::SlideVelocity { velocity: -v, accel: a }) {
                        self.enter(t, Phase::Search);
                    }
                }
            }
            Phase::Search => {
                if touching {
                    self.start_following(t);
                } else {
                    // The tip reaches toward the axis; once it is well inside the nominal
                    // radius with nothing touched, wait one revolution, then give up.
                    let tip = slide - (self.info.probe_stroke - self.cfg.face_extension);
                    if tip < self.cfg.part_radius - 2e-3 {
                        let _ = station.command(Command::SlideVelocity { velocity: 0.0, accel: self.info.slide_max_accel });
                        match self.search_exhausted_at {
                            None => self.search_exhausted_at = Some(theta),
                            Some(th0) if (theta - th0).abs() > TAU => {
                                self.fail(t, Fault::NoPart { detail: "no contact within the probe's stroke".into() }, station);
                            }
                            _ => {}
                        }
                    }
                }
            }
            Phase::Follow | Phase::WaitPushAngle | Phase::Settle => {
                self.follow(t, ext, touching, theta, dt, station);
                if self.fault.is_some() {
                    return;
                }
                // The settle is the part's time to finish sliding, from the move's end: a lifted
                // probe's back-off and lowering spend part or all of it (0.27 s on a light
                // part, whose longest free slide, at the top push velocity and the lowest
                // friction of the design range, is 0.11 s).
                if self.phase == Phase::Settle && t - self.move_done_at >= self.cfg.settle {
                    // After a push on a standing table, turn again and measure while the table
                    // speeds up, at the angular spacing of the speed it is going to: every
                    // tick's sample would crowd the slow first degrees and weigh them in the
                    // fit. (Waiting for the speed cost a second a push on the heavy parts: the
                    // spin-up turns the table half a revolution.)
                    if self.resume_speed > 0.0 {
                        let speed = std::mem::take(&mut self.resume_speed);
                        let offset = self.last_valid.map_or(self.cfg.max_offset, |(e, _)| e.offset);
                        self.set_spindle(t, speed, offset, station);
                        self.spin_up_spacing = speed * self.cfg.servo_period();
                        self.last_sample_theta = f64::NAN;
                    }
                    if t >= self.spindle_settled_at || self.spin_up_spacing > 0.0 {
                        self.collecting = true;
                        self.enter(t, Phase::Follow);
                    }
                }
                if self.phase == Phase::Follow && self.fresh {
                    self.fresh = false;
                    self.on_model(t, station, false);
                }
                // The window keeps filling while the table turns to the push angle: decide
                // again (centred now? a better plan?) every `replan_every` of turn, not on
                // every 5 deg model: a plan with its model-predictive compensation costs up to
                // milliseconds on a light part (its free slide under the probe's force is long
                // to simulate).
                if self.phase == Phase::WaitPushAngle && self.fresh && self.cfg.replan_while_waiting {
                    self.fresh = false;
                    if self.replanned_at.is_nan() {
                        self.replanned_at = theta;
                    } else if (theta - self.replanned_at).abs() >= self.cfg.replan_every {
                        self.replanned_at = theta;
                        self.on_model(t, station, true);
                    }
                }
                if self.phase == Phase::WaitPushAngle {
                    self.maybe_start_push(t, theta, station);
                }
            }
            Phase::StopForPush => {
                self.follow(t, ext, touching, theta, dt, station);
                if self.fault.is_some() {
                    return;
                }
                self.stop_at_push_angle(t, theta, station);
            }
            Phase::JumpIn => {
                self.track_force(force);
                if fb.slide_motion_done {
                    self.enter(t, Phase::Pause);
                }
            }
            Phase::Pause => {
                self.track_force(force);
                let p = self.push.expect("a push is active in its pause");
                if self.pause_over(t, theta, &p.plan.push) {
                    if self.cfg.estop_on_push == Some(p.number) {
                        let _ = station.command(Command::EStop);
                        self.fail(t, Fault::EStop, station);
                        return;
                    }
                    let trapezoid = Command::SlideMove { target: p.plan.push.final_target, velocity: p.plan.push.push_velocity, accel: p.plan.push.accel };
                    // Shaped only if planned shaped (its lead holds the filter's lag); from the
                    // slide's actual position, so the stream ends on the final target.
                    let cmd = match &self.shaping {
                        Some(filter) if p.plan.shaping_lag > 0.0 => {
                            shaped_move(filter, &p.plan, slide, &self.info, std::mem::take(&mut self.stream_buffer)).unwrap_or(trapezoid)
                        }
                        _ => trapezoid,
                    };
                    // What the friction estimate's model of this push will follow.
                    let played: &[f64] = if let Command::SlideStream { velocities } = &cmd { velocities } else { &[] };
                    self.plans.move_started(played.iter().map(|v| -v));
                    if self.command(t, station, cmd) {
                        self.enter(t, Phase::ControlledMove);
                    }
                }
            }
            Phase::ControlledMove => {
                self.track_force(force);
                if fb.slide_motion_done {
                    let p = self.push.take().expect("a push is active in its controlled move");
                    self.move_done_at = t;
                    let out = PushOutcome {
                        number: p.number,
                        peak_force: p.peak_force,
                        // A lifted plunger reads itself, not the gap to the part.
                        remaining_gap: if self.cfg.lift_probe { 0.0 } else { ext - self.cfg.face_extension },
                        stroke_error: slide - p.plan.push.final_target,
                    };
                    self.log.push(t, Event::PushDone(out));
                    // The move the model was asked for (the response scales long pushes).
                    let asked = p.plan.velocity.move_distance / p.response + p.kind.detour();
                    if !p.kind.is_quantum() {
                        // A quantum push's move is the quantum, not a travel: it teaches P nothing.
                        let _ = self.adaptation.push_made(Centre { offset: p.before.offset, direction: p.before.direction }, asked);
                    }
                    self.awaiting_judgement =
                        Some(Judged { number: p.number, before: p.before, asked, quantum: p.kind.is_quantum(), beta: p.kind.beta(), peak_force: p.peak_force });
                    self.pending_friction = self.friction_observation(&p, asked);
                    self.pending_gap = out.remaining_gap;
                    // The next window starts: the modeller resets its estimator on it.
                    self.link.generation += 1;
                    self.queue.clear();
                    self.window.clear();
                    self.start_window(t);
                    self.latest = None;
                    self.fresh = false;
                    self.last_model_theta = theta;
                    self.follower.reset();
                    if self.cfg.lift_probe {
                        // Back to where the plunger, let down, rests at its following
                        // extension on the part the pusher has just left.
                        let target = (slide + self.cfg.follow_set_point - self.cfg.face_extension).min(self.info.slide_max_position);
                        let cmd = Command::SlideMove { target, velocity: self.info.slide_max_velocity, accel: self.info.slide_max_accel };
                        if self.command(t, station, cmd) {
                            self.enter(t, Phase::BackOff);
                        }
                    } else {
                        self.enter(t, Phase::Settle);
                    }
                }
            }
            Phase::BackOff => {
                if fb.slide_motion_done && self.command(t, station, Command::ProbeLift { lifted: false }) {
                    self.enter(t, Phase::LowerProbe);
                }
            }
            Phase::LowerProbe => {
                // One servo period more than the lift's travel, for the plunger to land.
                let lift = self.info.probe_lift_time.unwrap_or(0.0);
                if t - self.phase_since >= lift + self.cfg.servo_period() - 1e-9 {
                    self.enter(t, Phase::Settle);
                }
            }
            Phase::Retract => {
                // Stopped (SlideStop issued on entry), then back only as far as loading needs:
                // the park position, where the next part's approach starts.
                if fb.slide_mode == ringcenter_hal::SlideMode::Hold {
                    let target = self.cfg.park_position(&self.info);
                    if self.retract_commanded || (slide - target).abs() < 1e-4 {
                        let _ = station.command(Command::SpindleSpeed { speed: 0.0, accel: self.info.spindle_max_accel });
                        self.enter(t, Phase::SpinDown);
                    } else {
                        self.retract_commanded = true;
                        let cmd = Command::SlideMove { target, velocity: self.info.slide_max_velocity, accel: self.info.slide_max_accel };
                        if station.command(cmd).is_err() {
                            self.enter(t, Phase::SpinDown);
                        }
                        // The spin-down overlaps the retract (issue 13, lever 6): nothing is
                        // measured any more, and the table decelerates as it would after it.
                        let _ = station.command(Command::SpindleSpeed { speed: 0.0, accel: self.info.spindle_max_accel });
                    }
                }
            }
            Phase::SpinDown | Phase::Faulted => {
                // The end waits for both axes to rest by their encoders.
                if self.plausibility.standstill().at_rest(t) {
                    self.finish(t);
                }
            }
            Phase::Done => {}
        }
    }

    fn track_force(&mut self, force: f64) {
        if let Some(p) = &mut self.push {
            p.peak_force = p.peak_force.max(force);
        }
    }

    fn start_following(&mut self, t: f64) {
        self.follower.reset();
        self.start_window(t);
        self.collecting = true;
        self.enter(t, Phase::Follow);
    }

    /// A new model window, at cycle time `t`: it subtracts the form if the map is complete.
    /// (The servo takes the modeller's answers at the start of its tick, before this: a model
    /// logged at `t` itself belongs to the window before, and "after `t`" holds the new
    /// window's, whose first points come a tick later.)
    fn start_window(&mut self, t: f64) {
        self.window_corrected = self.cfg.learn_form && self.form.complete();
        if self.window_corrected && self.form_subtracted_after.is_none() {
            self.form_subtracted_after = Some(t);
        }
        self.window_taught = false;
        self.half_turn = None;
    }

    /// Direction of a probe sample's contact point seen from the model centre (table frame):
    /// where on the outline the form residual belongs.
    pub fn outline_angle(e: &Estimate, theta: f64, r: f64) -> f64 {
        (r * theta.sin() - e.cy()).atan2(r * theta.cos() - e.cx())
    }

    /// Command the spindle, at an acceleration the part's friction budget allows.
    fn set_spindle(&mut self, t: f64, speed: f64, offset: f64, station: &mut dyn Station) {
        let speed = speed.min(self.info.spindle_max_speed);
        if (speed - self.spindle_speed).abs() < 1e-9 {
            return;
        }
        let budget = self.spindle.max_angular_accel(speed.max(self.spindle_speed), offset).unwrap_or(0.0);
        let accel = budget.min(self.info.spindle_max_accel).max(0.05 * self.info.spindle_max_accel);
        if self.command(t, station, Command::SpindleSpeed { speed, accel }) {
            self.spindle_settled_at = t + (speed - self.spindle_speed).abs() / accel;
            self.spindle_speed = speed;
            self.log.push(t, Event::SpindleSpeed { speed });
        }
    }

    /// Keep the plunger at its set point; find the surface again if it was lost.
    fn follow(&mut self, t: f64, ext: f64, touching: bool, theta: f64, dt: f64, station: &mut dyn Station) {
        let a = self.info.slide_max_accel;
        if touching {
            self.lost_since_theta = None;
            let v = self.follower.update(ext, dt);
            self.command(t, station, Command::SlideVelocity { velocity: v, accel: a });
            return;
        }
        // Over range: the surface receded beyond the stroke, possibly faster than the search
        // speed (up to the largest offset times the table's rate), so chase it at that speed;
        // the stroke leaves room to stop when it reappears. Bottomed out: it came too close,
        // so back off as fast as the slide can.
        let vmax = self.info.slide_max_velocity;
        let chase = (self.cfg.search_velocity + self.cfg.max_offset * self.spindle_speed.abs()).min(vmax);
        let v = if ext >= self.info.probe_stroke * 0.5 { -chase } else { vmax };
        self.command(t, station, Command::SlideVelocity { velocity: v, accel: a });
        let since = *self.lost_since_theta.get_or_insert(theta);
        if (theta - since).abs() > PI / 2.0 {
            let fault = slip::surface_lost(self.last_valid.as_ref().map(|(e, _)| e), self.info.probe_stroke);
            self.fail(t, fault, station);
        }
    }

    /// A fresh model while following: judge the last push, check for slips, then do what the
    /// policy decides. With `replan` (a push is planned and waits for its angle), a centred
    /// model ends the wait and a plain push is planned again from the longer arc; a planned
    /// quantum push, a spindle change or a start angle the table has already passed keeps the
    /// plan as it is.
    fn on_model(&mut self, t: f64, station: &mut dyn Station, replan: bool) {
        let Some((e, decision)) = self.latest else { return };
        // While the planning task works on a push, the next decision waits for it.
        if !decision.valid || self.pending_plan.is_some() {
            return;
        }
        if replan && self.planned.is_some_and(|p| matches!(p.kind, PushKind::Quantum { .. })) {
            return;
        }
        let centre = Centre { offset: e.offset, direction: e.direction };
        if !self.adaptation_started {
            self.adaptation.begin_cycle(centre);
            self.adaptation_started = true;
        }
        if let Some(push) = self.awaiting_judgement.take() {
            let angular_error = judge::angular_error(&push.before, &e, push.beta);
            self.log.push(t, Event::PushJudged { number: push.number, offset_after: e.offset, direction_after: e.direction, angular_error });
            if let Some((fault, rule)) = judge::runs_away(&self.cfg, &mut self.memory, &push, &e) {
                self.fail_by(t, fault, rule, station);
                return;
            }
            let moved = judge::moved(&push.before, &e);
            if !push.quantum {
                judge::learn(&self.cfg, &mut self.memory, &push, moved);
            }
            self.to_learn = Some(push);
            if let Some(job) = self.pending_friction.take() {
                if job.number == push.number {
                    self.learn_friction(t, job, moved, station);
                }
            }
            match self.adaptation.model_after_push(centre, self.pending_gap) {
                Ok(ev) => self.log.push(t, Event::Adaptation(ev)),
                Err(err) => {
                    self.fail(t, Fault::Planning { detail: err.to_string() }, station);
                    return;
                }
            }
        } else if let Some(prev) = self.memory.last_model_without_push {
            if let Some((fault, rule)) = slip::model_jump(&prev, &e, decision.band) {
                self.fail_by(t, fault, rule, station);
                return;
            }
            self.log.push(t, Event::Adaptation(self.adaptation.model_update(centre)));
        }
        // The slip check compares against models of a quarter turn or more: the first models
        // after a push see a short arc, where the form leaks into the centre by more than their
        // fit's sigma says (part 2: 927 um read for 881 um true, the next model 123 um away, a
        // false `part_slipped`).
        self.memory.last_model_without_push = (e.covered() >= FRAC_PI_2).then_some(e);
        let form_error = if self.window_corrected { self.form.residual_error() } else { std::f64::consts::SQRT_2 * e.residual_rms };
        let inputs = uncertainty::Inputs {
            probe_noise: self.cfg.probe_noise,
            probe_resolution: self.cfg.probe_resolution,
            form_error,
            form_subtracted: self.window_corrected,
            half_turn: self.half_turn,
        };
        let u = uncertainty::of(&e, &inputs);
        self.last_valid = Some((e, u));
        if e.covered() >= PI {
            learn_later(&self.cfg, &mut self.memory, &mut self.to_learn, &e);
        }
        let now = Now {
            cfg: &self.cfg,
            model: e,
            uncertainty: u,
            window_corrected: self.window_corrected,
            replan,
            spindle_speed: self.spindle_speed,
            spindle_settled: t >= self.spindle_settled_at,
            spindle_max_speed: self.info.spindle_max_speed,
            slide_max_velocity: self.info.slide_max_velocity,
            spindle: &self.spindle,
        };
        let mut decision = policy::decide(&now, &self.memory);
        if matches!(decision, Decision::Push { .. }) && learn_later(&self.cfg, &mut self.memory, &mut self.to_learn, &e) {
            decision = policy::decide(&now, &self.memory);
        }
        match decision {
            Decision::Wait(rule) => self.decided(t, rule),
            Decision::Fault { fault, rule } => self.fail_by(t, fault, rule, station),
            Decision::Centred(rule) => {
                self.log.push(t, Event::Centred { offset: e.offset, direction: e.direction, uncertainty: u.expanded, rule });
                self.conclude(t, Evaluation::Ok, rule, station);
            }
            Decision::NotDecidable(rule) => {
                self.log.push(t, Event::NotDecidable { offset: e.offset, uncertainty: u.expanded, rule });
                self.conclude(t, Evaluation::NotDecidable, rule, station);
            }
            Decision::Spindle { speed, rule } => {
                self.decided(t, rule);
                if rule == Rule::SpindleSlowerForSecondLook && self.before_second_look == 0.0 {
                    self.before_second_look = self.spindle_speed;
                }
                self.set_spindle(t, speed, e.offset, station);
            }
            Decision::Push { kind, rule } => self.plan_push(t, e, kind, rule, replan, station),
        }
    }

    /// The cycle's verdict is in: stop measuring, retract and spin down.
    fn conclude(&mut self, t: f64, verdict: Evaluation, rule: Rule, station: &mut dyn Station) {
        self.decided_at = Some(t);
        self.verdict = Some((verdict, rule.name()));
        self.planned = None;
        self.collecting = false;
        let _ = station.command(Command::SlideStop { decel: self.info.slide_max_accel });
        self.enter(t, Phase::Retract);
    }

    /// A fault the policy found, under the rule that found it.
    fn fail_by(&mut self, t: f64, fault: Fault, rule: Rule, station: &mut dyn Station) {
        self.decided(t, rule);
        self.fail(t, fault, station);
        self.verdict = Some((Evaluation::NotOk, rule.name()));
    }

    /// Log the policy's rule when it differs from the last one logged.
    fn decided(&mut self, t: f64, rule: Rule) {
        if self.last_rule != Some(rule) {
            self.last_rule = Some(rule);
            self.log.push(t, Event::Decided { rule });
        }
    }

    /// Ask the planning task for the push the policy asked for. On the servo's own thread (the
    /// virtual executor) the planner answers at once; on its own thread the answer comes in a
    /// later tick ([`Cycle::receive_plans`]) while the servo keeps following.
    fn plan_push(&mut self, t: f64, e: Estimate, kind: PushKind, rule: Rule, replan: bool, station: &mut dyn Station) {
        let job = match kind {
            PushKind::Quantum { beta } => self.quantum_job(&e, beta),
            PushKind::Plain { detour } => Ok(self.plain_job(&e, detour)),
        };
        let request = self.plans.requested + 1;
        let pending = PendingPlan { request, before: e, kind, rule, replan, since: t };
        let mut job = match job {
            Ok(job) => job,
            Err(detail) => return self.take_plan(t, pending, Err(detail), Vec::new(), station),
        };
        job.request = request;
        if !self.plans.send(ToPlan::Push(job)) {
            // No room: the planner has stopped taking jobs; it is stalled.
            return self.fail(t, Fault::PlanningOverrun { cost_s: self.plan_wait(t) }, station);
        }
        self.plans.requested = request;
        self.pending_plan = Some(pending);
        self.plan_here(t, station);
    }

    /// With the planning task on the servo's thread (the virtual executor), let it answer now:
    /// its events and the plan land where a planner called in place would put them.
    fn plan_here(&mut self, t: f64, station: &mut dyn Station) {
        if let Some(m) = &mut self.modeller {
            m.poll_plans();
            self.receive_plans(t, station);
        }
    }

    /// Take the planning task's answers: friction estimates to the log, the plan asked for to
    /// [`Cycle::take_plan`].
    fn receive_plans(&mut self, t: f64, station: &mut dyn Station) {
        while let Ok(answer) = self.plans.from_plan.pop() {
            match answer {
                FromPlan::Friction(record) => {
                    if let Some(r) = record {
                        self.log.push(t, Event::FrictionEstimated(r));
                    }
                }
                FromPlan::Push { request, plan, stream_buffer } => {
                    if let Some(p) = self.pending_plan.filter(|p| p.request == request) {
                        self.pending_plan = None;
                        self.take_plan(t, p, plan, stream_buffer, station);
                    }
                }
            }
        }
    }

    /// How long the push asked of the planning task has waited for its plan, s (0: none).
    pub fn plan_wait(&self, t: f64) -> f64 {
        self.pending_plan.map_or(0.0, |p| (t - p.since).max(0.0))
    }

    /// A job has gone to the planning task since the last call: an executor running it on a
    /// thread of its own wakes that thread.
    pub fn plan_requested(&mut self) -> bool {
        self.plans.take_sent()
    }

    /// A plan is back: wait for its start angle, or, with `replan`, replace the waiting plan
    /// only if the new one starts ahead of the table.
    fn take_plan(&mut self, t: f64, p: PendingPlan, planned: Result<FullPlan, String>, stream_buffer: Vec<f64>, station: &mut dyn Station) {
        // The cycle has moved on while the planner worked (a fault, a verdict).
        if self.fault.is_some() || self.decided_at.is_some() {
            return;
        }
        match planned {
            Ok(plan) => {
                if p.replan {
                    // The push it would replace has started meanwhile.
                    if self.phase != Phase::WaitPushAngle || self.planned.is_none() {
                        return;
                    }
                    // A start angle the table has just passed would cost a whole turn: the
                    // plan made from the shorter arc starts instead.
                    let ahead = (plan.push.theta_start - self.wait_prev_theta + PI).rem_euclid(TAU) - PI;
                    let step = self.spindle_speed.abs() * self.cfg.servo_period();
                    // (`wait_prev_theta` is the last tick's angle: the window opens half a step
                    // before the start angle, so this tick may still start it.)
                    if !(ahead * self.spindle_speed.signum() > 0.5 * step) {
                        return;
                    }
                } else {
                    self.wait_prev_theta = f64::NAN;
                    self.replanned_at = f64::NAN;
                    self.enter(t, if self.still_table(&p.before) { Phase::StopForPush } else { Phase::WaitPushAngle });
                }
                self.planned = Some(PlannedPush { plan, before: p.before, kind: p.kind, rule: p.rule });
                self.stream_buffer = stream_buffer;
            }
            // A replan that fails keeps the plan it would have replaced.
            Err(_) if p.replan => {}
            Err(detail) => self.fail(t, Fault::Planning { detail }, station),
        }
    }

    /// Is a push from model `e` made on a standing table?
    fn still_table(&self, e: &Estimate) -> bool {
        self.cfg.still_table_below.is_some_and(|b| e.offset < b)
    }

    /// Bring the table to rest at the planned push's angle, then push. The drive ramps at the
    /// commanded rate exactly, so the deceleration is commanded once the angle left is within a
    /// tick of what the drive's limit needs, at the rate that ends the turn on the angle.
    fn stop_at_push_angle(&mut self, t: f64, theta: f64, station: &mut dyn Station) {
        let Some(planned) = self.planned else { return };
        let w = self.spindle_speed;
        if w != 0.0 {
            let left = ((planned.plan.push.theta_start - theta) * w.signum()).rem_euclid(TAU);
            let least = w * w / (2.0 * self.info.spindle_max_accel);
            let step = w.abs() * self.cfg.servo_period();
            if left >= least && left < least + 1.5 * step {
                let accel = w * w / (2.0 * left);
                if self.command(t, station, Command::SpindleSpeed { speed: 0.0, accel }) {
                    self.resume_speed = w.abs().max(std::mem::take(&mut self.before_second_look));
                    self.spindle_settled_at = t + w.abs() / accel;
                    self.spindle_speed = 0.0;
                    self.log.push(t, Event::SpindleSpeed { speed: 0.0 });
                }
            }
            return;
        }
        // One tick more than the ramp, for the drive to settle on it.
        if t >= self.spindle_settled_at + self.cfg.servo_period() {
            self.start_push(t, planned, station);
        }
    }

    /// Is the pause before the controlled move over? On a standing table, after the planned
    /// pause. On a turning one, where the controlled move starts at the table angle its plan
    /// (its lead angle) assumed: the push starts on a tick within a step of its start angle
    /// and the jump-in's end is seen on the tick after it, so a fixed pause would start the
    /// move up to two ticks (at 60 rpm and the 100 Hz servo, 7 deg) late, and the part's move
    /// would point that far off the axis. The pause ends on the tick nearest the planned angle
    /// (within half a step), so the move's error is at most half a tick's turn; it never
    /// lasts less than half the planned pause (the slide's settling after the jump-in).
    fn pause_over(&self, t: f64, theta: f64, plan: &PushPlan) -> bool {
        let paused = t - self.phase_since + 1e-9;
        let w = self.spindle_speed;
        if w == 0.0 {
            return paused >= plan.pause_time;
        }
        if paused < 0.5 * plan.pause_time {
            return false;
        }
        let at = plan.theta_start + w * (plan.rough_time + plan.pause_time);
        let ahead = ((at - theta) * w.signum() + PI).rem_euclid(TAU) - PI;
        // Bounded by twice the pause, should the angle ever be missed.
        ahead <= 0.5 * w.abs() * self.cfg.servo_period() || paused >= 2.0 * plan.pause_time
    }

    fn maybe_start_push(&mut self, t: f64, theta: f64, station: &mut dyn Station) {
        let Some(planned) = self.planned else { return };
        let plan = planned.plan;
        // Start on the first tick within half a step before the start angle or less than a
        // step past it, the step being this tick's actual turn (the encoder's, not the
        // commanded speed's: while the spindle still changes speed a window from the command
        // can alias against the ticks and never be hit).
        let turned = (theta - self.wait_prev_theta).abs();
        self.wait_prev_theta = theta;
        let nominal = self.spindle_speed.abs() * self.cfg.servo_period();
        let step = if turned.is_finite() { turned.clamp(nominal, 3.0 * nominal) } else { nominal };
        let ahead = (plan.push.theta_start - theta).rem_euclid(TAU);
        let ahead = if ahead > PI { ahead - TAU } else { ahead };
        let ahead = ahead * self.spindle_speed.signum();
        // The window is 1.5 steps wide: the encoder quantises each tick's turn (13 or 14 counts
        // at 20 rpm), and at speeds that fit a whole number of ticks in a turn the sampled
        // angles repeat, so a window exactly one nominal step wide can be straddled forever.
        if ahead > step / 2.0 || ahead <= -step {
            return;
        }
        self.start_push(t, planned, station);
    }

    /// Start the planned push: log its plan, jump in.
    fn start_push(&mut self, t: f64, planned: PlannedPush, station: &mut dyn Station) {
        // A modeller that is behind may be about to say the plan's model is wrong: hold (keep
        // following) until it has caught up, or until its stall stops the cycle.
        if self.model_wait(t) > MODEL_HOLD_PERIODS * self.cfg.servo_period() {
            return;
        }
        let (plan, before) = (planned.plan, planned.before);
        self.planned = None;
        self.memory.pushes += 1;
        self.last_rule = None;
        let number = self.memory.pushes;
        let rec = self.plan_record(number, &planned);
        self.log.push(t, Event::PushPlanned(rec));
        // A light part's push and free slide, out of the gauging force's reach.
        if self.cfg.lift_probe && !self.command(t, station, Command::ProbeLift { lifted: true }) {
            return;
        }
        let cmd = Command::SlideMove { target: plan.push.jump_in_target, velocity: plan.push.rapid_velocity, accel: plan.push.accel };
        if self.command(t, station, cmd) {
            self.collecting = false;
            let response = if before.offset > self.cfg.adaptation_config.learn_below { self.adaptation.response() } else { 1.0 };
            self.push = Some(ActivePush { number, plan, before, peak_force: 0.0, response, kind: planned.kind });
            self.log.push(t, Event::PushStarted { number });
            self.enter(t, Phase::JumpIn);
        }
    }

    fn finish(&mut self, t: f64) {
        let (verdict, decided_by) = self.verdict.unwrap_or((Evaluation::NotOk, "ended_before_a_verdict"));
        self.log.push(t, Event::Verdict { verdict, decided_by });
        self.result = Some(CycleResult {
            verdict,
            decided_by,
            centered: verdict == Evaluation::Ok,
            fault: self.fault.clone(),
            final_offset_estimated: self.last_valid.map(|(e, _)| e.offset),
            final_direction_estimated: self.last_valid.map(|(e, _)| e.direction),
            final_offset_uncertainty: self.last_valid.map(|(_, u)| u.expanded),
            final_uncertainty_budget: self.last_valid.map(|(_, u)| u),
            cycle_time: self.decided_at.unwrap_or(t),
            total_time: t,
            pushes: self.memory.pushes,
        });
        self.enter(t, Phase::Done);
    }

    /// The servo task of a tick without a fresh reading (the read failed): the drives keep the
    /// last commands, for at most `executor::stale_bound` of the station's watchdog time; past
    /// it the cycle stops blind, `communication_loss` if the heartbeat does not get through
    /// either (`link_down`), else `stale_feedback`, and ends: it cannot watch the stop.
    pub fn servo_stale(&mut self, t: f64, stale_for: f64, link_down: bool, station: &mut dyn Station) {
        if self.result.is_some() || stale_for <= crate::executor::stale_bound(self.info.watchdog_timeout) * (1.0 + 1e-9) {
            return;
        }
        let ms = stale_for * 1e3;
        let fault = if link_down {
            Fault::CommunicationLoss { detail: format!("no feedback and no heartbeat through for {ms:.0} ms") }
        } else {
            Fault::StaleFeedback { for_s: stale_for }
        };
        self.tapped(t, station, |c, s| c.fail(t, fault, s));
        self.finish(t);
    }

    /// Make room for `n` events in the log up front (a real-time executor: the servo thread
    /// then does not grow it).
    pub fn reserve_events(&mut self, n: usize) {
        self.log.events.reserve(n);
    }

    /// A controlled stop asked from outside the cycle (the operator, through the station
    /// service): stop category 2, the slide stopped and retracted, the spindle spun down.
    pub fn request_stop(&mut self, t: f64, station: &mut dyn Station) {
        if self.result.is_none() {
            self.fail(t, Fault::StopRequested, station);
        }
    }

    /// The push planned and waiting for its start angle, as it will be logged when it starts.
    pub fn next_push(&self) -> Option<crate::events::PushPlanRecord> {
        self.planned.as_ref().map(|p| self.plan_record(self.memory.pushes + 1, p))
    }

    /// End the cycle now (the executor's safety net).
    pub fn abort(&mut self, t: f64, fault: Fault) {
        if self.fault.is_none() {
            self.log.push(t, Event::Fault(fault.clone()));
            self.fault = Some(fault);
        }
        if self.result.is_none() {
            self.finish(t);
        }
    }

    /// Is the modelling task due at this table angle?
    pub fn model_due(&self, fb: &Feedback) -> bool {
        self.collecting && (self.info.spindle_angle(fb.spindle_counts) - self.last_model_theta).abs() >= self.cfg.model_every
    }

    /// Modelling task, on the servo's thread: request a model ([`Cycle::request_model`]),
    /// let the modeller make it, take it back.
    pub fn model(&mut self, t: f64, fb: &Feedback) {
        self.request_model(t, fb);
        if let Some(m) = &mut self.modeller {
            m.poll();
        }
        self.receive_models(t);
    }

    /// The servo's half of the modelling task: hand the queued points, form subtracted, to the
    /// modeller with a request to refit. Never waits: a point the ring has no room for is
    /// dropped and counted.
    pub fn request_model(&mut self, t: f64, fb: &Feedback) {
        self.last_model_theta = self.info.spindle_angle(fb.spindle_counts);
        for s in self.queue.drain(..) {
            if self.window.len() < self.window.capacity() {
                self.window.push(s);
            }
            // With the form learnt, the outline angle of a point is close enough from the last
            // model (or the sample's own angle before there is one).
            let r = match (self.window_corrected, self.latest) {
                (true, Some((e, _))) => s.r - self.form.at(Self::outline_angle(&e, s.theta, s.r)).unwrap_or(0.0),
                (true, None) => s.r - self.form.at(s.theta).unwrap_or(0.0),
                _ => s.r,
            };
            self.link.send_point(&s, r);
        }
        // The part's radius is known for a form-corrected window (both from full turns).
        let radius = self.radius_prior.filter(|_| self.window_corrected && self.cfg.known_radius_fit);
        self.link.request_fit(t, self.window.len(), radius);
    }

    /// Take the modeller's answers: teach the form from a first full-turn model, publish each
    /// model of the present window as the latest (answers from a window a push has ended are
    /// dropped).
    fn receive_models(&mut self, now: f64) {
        while let Ok(answer) = self.link.from_model.pop() {
            self.link.answered(answer.request, now);
            let Some(fitted) = answer.model.filter(|_| answer.generation == self.link.generation) else { continue };
            let (e, chosen) = (fitted.estimate, fitted.chosen);
            if self.cfg.learn_form && !self.window_taught && e.covered() + 1e-9 >= TAU && chosen.valid {
                // Raw residuals against the fitted circle: with a corrected window that circle
                // is the form-free one, so they are the whole form again.
                self.window_taught = true;
                let rt = self.cfg.roller_radius;
                let res = self.window[..answer.window_len.min(self.window.len())].iter().map(|s| {
                    let along = Self::reading_of(rt, &e, s.theta);
                    (Self::outline_angle(&e, s.theta, s.r), s.r - along)
                });
                self.form.add_revolution(res);
            }
            if chosen.valid && e.covered() + 1e-9 >= TAU {
                self.radius_prior = Some(RadiusPrior::of(&e));
            }
            if self.half_turn.is_none() && e.covered() + 1e-9 >= std::f64::consts::PI {
                self.half_turn = Some(e);
            }
            // Logged when the servo has it (on the virtual executor, the request's own tick).
            self.log.push(now, Event::Model { estimate: e, sem: fitted.sem, covariance: fitted.covariance, valid: chosen.valid });
            self.latest = Some((e, chosen));
            self.fresh = true;
        }
    }

    /// Move the modelling task off the servo's thread: the executor runs it, polling
    /// [`Modeller::poll`], and hands it back with [`Cycle::return_modeller`]. Until then
    /// [`Cycle::model`] only requests models.
    pub fn take_modeller(&mut self) -> Option<Modeller> {
        self.modeller.take()
    }

    pub fn return_modeller(&mut self, m: Modeller) {
        self.modeller = Some(m);
    }

    /// How long the oldest model request has waited for its answer, s (0: none waits).
    pub fn model_wait(&self, t: f64) -> f64 {
        self.link.waiting_since.map_or(0.0, |since| (t - since).max(0.0))
    }

    /// Points and requests the modelling ring had no room for.
    pub fn model_points_dropped(&self) -> u64 {
        self.link.dropped
    }

    /// What the probe reads at table angle `theta` on the model's circle: where the roller
    /// tip rests on it (its centre on the circle of radius R + R_tip), not where the line
    /// meets it; the two differ by a 2 UPR shape of d^2 R_tip / (2 R (R + R_tip)).
    pub fn reading_of(rt: f64, e: &Estimate, theta: f64) -> f64 {
        surface_on_line(e.offset, e.radius + rt, e.direction - theta) - rt
    }

    /// Communication task: hand every event since the last call to `sink`.
    pub fn comm(&mut self, sink: &mut dyn FnMut(&crate::events::Timed)) {
        for e in &self.log.events[self.comm_cursor..] {
            sink(e);
        }
        self.comm_cursor = self.log.events.len();
    }
}

/// Learn from the pending push (`Cycle::to_learn`) with model `e`: a quantum push's move, a push
/// to the centre's stall; whether a quantum push was learnt (the decision may change with it). A
/// free function: the caller holds the cycle's other fields borrowed.
fn learn_later(cfg: &CycleConfig, memory: &mut Memory, pending: &mut Option<Judged>, e: &Estimate) -> bool {
    let Some(p) = pending.take() else { return false };
    let moved = judge::moved(&p.before, e);
    if p.quantum {
        judge::learn(cfg, memory, &p, moved);
    } else {
        judge::count_stall(memory, &p, e, moved);
    }
    p.quantum
}
