//! Plausibility of every sensor, every servo tick (issue 12): the probe, the force sensor, the
//! spindle and slide encoders, each against what the part and the drives can physically do.
//! Each [`Check`] is named, says why in its comment, and has its bound in servo periods; the
//! cycle calls [`Plausibility::check`] first thing in its servo task and fails with the fault
//! a check finds (its stop category from [`crate::safety`]).
//!
//! The probe is checked through the surface it reads, r = slide - extension + face: the slide
//! carries the probe, so r moves only with the part, whatever the follower does. A reading
//! whose r leaves the linear extrapolation of the last two accepted ones by more than the part
//! can move (its offset turning with the table, its own sliding, the table's acceleration) is
//! rejected: it never reaches the estimator, and the cycle steers by the prediction for that
//! tick. One rejected reading is a spike, ridden through and counted; three in a row are a
//! fault named by what they look like.

use super::drives::{Shadow, Standstill};
use crate::config::CycleConfig;
use crate::events::{Fault, Phase};
use crate::safety::StopCategory;
use ringcenter_core::geometry::Estimate;
use ringcenter_hal::{Feedback, ProbeReading, SlideMode, StationInfo};
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use std::f64::consts::{SQRT_2, TAU};

/// Standard gravity, m/s^2.
const G: f64 = 9.80665;

/// The named checks. Each comment is the check's reason; its bound is in the constants below.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Check {
    /// The spindle encoder stepped by more than twice the commanded step plus 2 counts in one
    /// period: no table turns like that, the angle is no longer known (1 period).
    SpindleStep,
    /// The spindle encoder stood still for 2 periods or more while the commanded ramp would
    /// have moved it 10 counts: the table is jammed (2 periods at 9 rpm and up).
    SpindleStill,
    /// The spindle's angle left the commanded ramp's by more than 50 counts (4.5 deg on the
    /// thesis's encoder, more than a period's turn at the top speed, so a jam is named a stall
    /// first): the drive does not do what it was told.
    SpindleFollowing,
    /// The slide encoder left the motion board's reference (the commands, replayed) by more
    /// than 0.5 mm plus what the largest force of the loop's recovery time (ten of its time
    /// constants) pushes the servo back: the drive does not follow (within the periods the
    /// commanded motion takes to leave by 0.5 mm).
    SlideFollowing,
    /// The motion board reports another mode than the commands left it in (a stop it did not
    /// take, a move it did not start) for 2 periods: the drive does not follow, even where it
    /// does not move (2 periods).
    SlideMode,
    /// Three probe readings in a row outside the plunger's stroke: no working probe reads that
    /// (3 periods; one is rejected as a spike).
    ProbeOutsideStroke,
    /// Three readings in a row left the prediction with the plunger out of its stroke: the
    /// surface cannot have left that fast, the probe lost its range (3 periods).
    ProbeLeftStroke,
    /// Three readings in a row left the prediction at one constant value the probe jumped to,
    /// or the plunger sits at the end of its stroke without the end's flag for three periods:
    /// a dead channel (3 periods).
    ProbeConstant,
    /// The counts frozen for 5 periods while the model of the still part says the reading
    /// had to move by 20 counts plus four times the model's residual (its form): the follower
    /// drives by a surface that is not there (5 periods, with a valid model, the part still).
    ProbeFrozen,
    /// The counts identical for as many readings as the probe's noise would take to move them
    /// at least once with a probability of 1 - 1e-9 (41 readings on the thesis's probe, 0.03 um
    /// of noise on 0.05 um counts): a probe without noise is frozen (the backstop without a
    /// model; a follower tracking the surface holds the reading still, so the slide's motion
    /// proves nothing: five repeats in a row happened on thesis part 2).
    ProbeNoFloor,
    /// More than 5 rejected readings among the last 50 (half a second at 100 Hz): a spike
    /// storm, the readings are unusable for the model.
    ProbeSpikeStorm,
    /// Three readings in a row left the prediction with a live probe: the surface jumped and
    /// stays, faster than anything on the table moves the part; it was knocked (3 periods).
    SurfaceStepped,
    /// The force reads one value for as many samples as a live sensor's noise would take to
    /// move it at least once with a probability of 1 - 1e-9 (890 samples, 8.9 s at 100 Hz, on
    /// the thesis's sensor: its 0.05 N of noise is under a quarter of its 0.23 N count).
    ForceNoFloor,
    /// Two periods in a row during a push the probe shows the pusher 50 um or more into the
    /// part (60 N on the thesis's pusher) and the force sensor reads 0.5 N or less (2 periods
    /// of sustained contact; a light part's pushes are impacts between samples): the force
    /// sensor is dead, or the probe is, if its counts did not move.
    ForcePressedWithoutForce,
    /// During a push's controlled move and its settling the force is more than twice the
    /// plan's model allows (the breakaway at the largest friction the estimate accepts plus
    /// the elastic impact at the planned closing speed): stop at once, not after the push
    /// (1 period).
    ForceBeyondPush,
    /// A force above the unplanned-contact limit in the jump-in or the pause: the pusher must
    /// not touch the part before the controlled move (1 period; no normal cycle over the
    /// presets read more than the sensor's noise there).
    ForceBeforeContact,
    /// The probe's lift-off reports another state than commanded for longer than its travel
    /// time plus two periods: the plunger is not where the cycle needs it (up for a push, down
    /// on the part to follow it).
    ProbeLift,
}

impl Check {
    pub fn name(self) -> &'static str {
        match self {
            Check::SpindleStep => "spindle_step",
            Check::SpindleStill => "spindle_still",
            Check::SpindleFollowing => "spindle_following",
            Check::SlideFollowing => "slide_following",
            Check::SlideMode => "slide_mode",
            Check::ProbeOutsideStroke => "probe_outside_stroke",
            Check::ProbeLeftStroke => "probe_left_stroke",
            Check::ProbeConstant => "probe_constant",
            Check::ProbeFrozen => "probe_frozen",
            Check::ProbeNoFloor => "probe_no_floor",
            Check::ProbeSpikeStorm => "probe_spike_storm",
            Check::SurfaceStepped => "surface_stepped",
            Check::ForceNoFloor => "force_no_floor",
            Check::ForcePressedWithoutForce => "force_pressed_without_force",
            Check::ForceBeyondPush => "force_beyond_push",
            Check::ForceBeforeContact => "force_before_contact",
            Check::ProbeLift => "probe_lift",
        }
    }
}

/// Spindle encoder steps beyond twice the commanded step plus this many counts are a jump.
pub const SPINDLE_STEP_SLACK: f64 = 2.0;
/// The spindle stands still for at least this many periods ...
pub const SPINDLE_STILL_PERIODS: u32 = 2;
/// ... while the commanded ramp would have moved it this many counts: a stall.
pub const SPINDLE_STILL_COUNTS: f64 = 10.0;
/// Spindle angle against the commanded ramp's, counts.
pub const SPINDLE_FOLLOWING_COUNTS: f64 = 50.0;
/// The board's mode other than commanded for this many periods.
pub const SLIDE_MODE_PERIODS: u32 = 2;
/// Slide encoder against the board's reference, m (the normal worst is 0.36 mm on the 70 kg
/// ring while its pushes press the servo back with 820 N, 0.14 mm on thesis part 4).
pub const SLIDE_FOLLOWING: f64 = 0.5e-3;
/// What the probe may do beyond the part's motion between two readings, m: form, roughness,
/// roller runout and noise (their largest effect in normal cycles over the presets is 17 um
/// of second difference, on the validation bar).
pub const PROBE_MARGIN: f64 = 50e-6;
/// Rejected readings in a row that are a fault, not a spike.
pub const PROBE_PERSIST: u32 = 3;
/// More rejected readings than this among the last [`STORM_WINDOW`] are a storm.
pub const PROBE_STORM: u32 = 5;
/// Readings the storm count looks back over.
pub const STORM_WINDOW: u32 = 50;
/// A frozen probe: identical readings for this many periods ...
pub const PROBE_FROZEN_PERIODS: u32 = 5;
/// ... while the model says the reading moved this many counts, plus ...
pub const PROBE_FROZEN_COUNTS: f64 = 20.0;
/// ... this many times the model's residual (the form it does not hold).
pub const PROBE_FROZEN_RESIDUALS: f64 = 4.0;
/// A live sensor's noise shows within its floor's run of readings but with this probability.
pub const FLOOR_MISS: f64 = 1e-9;
/// Pressed without force: the probe shows the pusher this far into the part, m ...
pub const PRESSED: f64 = 50e-6;
/// ... and the sensor reads no more than this, N ...
pub const PRESSED_FORCE: f64 = 0.5;
/// ... for this many periods running.
pub const PRESSED_PERIODS: u32 = 2;
/// A push's force beyond this many times its model's.
pub const PUSH_FORCE_FACTOR: f64 = 2.0;

/// What the cycle knows at this tick besides the feedback.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick {
    pub t: f64,
    pub phase: Phase,
    /// The valid model of the present window (no push since).
    pub model: Option<Estimate>,
    /// The push in progress: the closing speed of pusher and surface its plan expects at
    /// contact, m/s (None: not planned to touch).
    pub push: Option<Option<f64>>,
    /// The stop in progress, if any.
    pub stop: Option<StopCategory>,
}

/// What the check made of the probe reading.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Probe {
    /// Used as read (or not checked in this phase).
    Accepted,
    /// Rejected: not for the model; steer by this extension instead, m.
    Rejected { extension: f64 },
}

/// The outcome of one tick's checks.
#[derive(Debug, Clone, PartialEq)]
pub struct Seen {
    pub probe: Probe,
    pub fault: Option<(Check, Fault)>,
}

/// How close normal operation came to each bound: the largest ratio of a statistic to its
/// bound seen on readings that passed (1 would have tripped). For calibration and the tests
/// that keep normal cycles clear of the bounds.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Margins {
    pub spindle_step: f64,
    pub spindle_following: f64,
    pub slide_following: f64,
    pub probe_prediction: f64,
    pub probe_frozen: f64,
    pub probe_floor: f64,
    pub force_floor: f64,
    pub push_force: f64,
}

/// Bounds fixed for the cycle, from its configuration and the station.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Limits {
    counts_per_rad: f64,
    probe_m_per_count: f64,
    stroke_counts: i64,
    face: f64,
    /// The lift-off's travel time and the servo period, s.
    lift_time: f64,
    period: f64,
    part_radius: f64,
    max_offset: f64,
    /// The largest acceleration of a part sliding free on the table, m/s^2.
    sliding: f64,
    spindle_max_accel: f64,
    /// The largest change of the part's speed in one push's impact, m/s.
    impact_speed: f64,
    /// The slide loop's proportional stiffness, N/m (0: unknown), and the time it takes to
    /// recover from a force, s: ten of its time constants (32 ms for the thesis's 50 Hz).
    loop_stiffness: f64,
    loop_recovery: f64,
    /// Samples of one force reading that mean no floor (u32::MAX: the check is off).
    force_floor: u32,
    /// Readings of one probe value that mean no noise (u32::MAX: the check is off).
    probe_floor: u32,
    roller_radius: f64,
    /// A push's force model: the largest breakaway, N, and sqrt(k m), N s/m.
    breakaway: f64,
    impedance: f64,
    /// The closing speed assumed for a push whose plan gives none, m/s.
    closing_fallback: f64,
    unplanned_contact: f64,
}

/// The run of identical readings that means a sensor has no noise: a live sensor with Gaussian
/// noise `sigma` read through a quantiser of step `q` repeats a reading with probability at most
/// p = erf(q / (2 sqrt 2 sigma)) (its true value at the middle of a count), so n readings are
/// all one value with probability at most p^(n - 1) <= [`FLOOR_MISS`].
fn floor_samples(sigma: f64, q: f64) -> u32 {
    if !(sigma > 0.0) {
        return u32::MAX;
    }
    let p = if q > 0.0 { erf(q / (2.0 * SQRT_2 * sigma)) } else { 0.0 };
    if p <= 0.0 {
        return 3;
    }
    if p >= 1.0 {
        return u32::MAX;
    }
    let n = 1.0 + (FLOOR_MISS.ln() / p.ln()).ceil();
    if n.is_finite() && n < u32::MAX as f64 {
        (n as u32).max(3)
    } else {
        u32::MAX
    }
}

/// The error function (Abramowitz and Stegun 7.1.26, within 1.5e-7).
fn erf(x: f64) -> f64 {
    let s = x.signum();
    let x = x.abs();
    let t = 1.0 / (1.0 + 0.327_591_1 * x);
    let y = 1.0 - (((((1.061_405_429 * t - 1.453_152_027) * t) + 1.421_413_741) * t - 0.284_496_736) * t + 0.254_829_592) * t * (-x * x).exp();
    s * y
}

/// An accepted probe reading: cycle time, the surface r it shows, m, the stretch it is in.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Point {
    t: f64,
    r: f64,
    stretch: u32,
}

/// The checks' state.
#[derive(Debug, Clone, PartialEq)]
pub struct Plausibility {
    limits: Limits,
    /// Where the commands put the axes.
    pub(super) shadow: Shadow,
    standstill: Standstill,
    margins: Margins,
    /// Previous reading's spindle counts and the shadow's angle then.
    spindle_prev: Option<(i64, f64)>,
    spindle_still: (u32, f64),
    /// The shadow spindle's speed at the previous tick, rad/s.
    speed_prev: f64,
    /// The last three accepted probe readings, newest last.
    accepted: [Option<Point>; 3],
    accepted_counts: i64,
    /// Whether the readings are taken in contact (the controlled move), and the stretch of
    /// readings under one law they are in.
    contact: Option<bool>,
    stretch: u32,
    rejected_run: u32,
    rejected_first: Option<ProbeReading>,
    rejected_same: bool,
    rejected_outside: bool,
    /// The newest valid model of the present window (see `probe`).
    window_model: Option<Estimate>,
    /// The last 64 readings, newest in bit 0: set where rejected.
    storm: u64,
    spikes: u32,
    pinned: u32,
    /// The probe reading repeated, how many times, and the span the model's reading took
    /// meanwhile (min, max), m (NaN: no model).
    same_probe: (Option<ProbeReading>, u32, f64, f64),
    mode_off: u32,
    /// The forces of the slide loop's recovery time, a decreasing run (the window's maximum
    /// first): (cycle time, |F|).
    recent_force: VecDeque<(f64, f64)>,
    force_prev: Option<f64>,
    force_same: u32,
    /// Periods pressed without force, the first one's probe counts, all of them identical.
    pressed: (u32, Option<i64>, bool),
    /// The force limit of the present or last push, N.
    push_limit: Option<f64>,
}

impl Plausibility {
    pub fn new(cfg: &CycleConfig, info: &StationInfo) -> Self {
        let m = cfg.part_mass;
        let limits = Limits {
            counts_per_rad: info.spindle_counts_per_rev as f64 / TAU,
            probe_m_per_count: info.probe_m_per_count,
            stroke_counts: (info.probe_stroke / info.probe_m_per_count).round() as i64,
            face: cfg.face_extension,
            lift_time: info.probe_lift_time.unwrap_or(0.0),
            period: cfg.servo_period(),
            part_radius: cfg.part_radius,
            max_offset: cfg.max_offset,
            sliding: cfg.friction_max_factor.max(1.0) * cfg.mu_static * G,
            spindle_max_accel: info.spindle_max_accel,
            // Restitution at most 1: the part leaves at twice the closing speed at most, which
            // is the slide's top speed plus the surface's at the largest offset.
            impact_speed: 2.0 * (info.slide_max_velocity + cfg.max_offset * info.spindle_max_speed),
            loop_stiffness: cfg.slide_loop.map_or(0.0, |l| l.kp),
            // The triple pole at w_c: kv = 3 m w_c.
            loop_recovery: cfg.slide_loop.map_or(0.0, |l| 10.0 * 3.0 * l.mass / l.kv),
            force_floor: floor_samples(cfg.force_noise, cfg.force_resolution),
            probe_floor: floor_samples(cfg.probe_noise, cfg.probe_resolution),
            roller_radius: cfg.roller_radius,
            breakaway: cfg.friction_max_factor.max(1.0) * cfg.mu_static * m * G,
            impedance: (cfg.reaction.stiffness * m).max(0.0).sqrt(),
            closing_fallback: cfg.max_push_velocity.min(info.slide_max_velocity) + cfg.max_offset * info.spindle_max_speed,
            unplanned_contact: cfg.unplanned_contact_force,
        };
        Plausibility {
            limits,
            shadow: Shadow::default(),
            standstill: Standstill::default(),
            margins: Margins::default(),
            spindle_prev: None,
            spindle_still: (0, 0.0),
            speed_prev: 0.0,
            accepted: [None; 3],
            accepted_counts: 0,
            contact: None,
            stretch: 0,
            rejected_run: 0,
            rejected_first: None,
            rejected_same: true,
            rejected_outside: false,
            window_model: None,
            storm: 0,
            spikes: 0,
            pinned: 0,
            same_probe: (None, 0, f64::NAN, f64::NAN),
            mode_off: 0,
            recent_force: VecDeque::with_capacity(128),
            force_prev: None,
            force_same: 0,
            pressed: (0, None, true),
            push_limit: None,
        }
    }

    /// Readings rejected as spikes so far.
    pub fn spikes(&self) -> u32 {
        self.spikes
    }
    pub fn margins(&self) -> &Margins {
        &self.margins
    }
    pub fn standstill(&self) -> &Standstill {
        &self.standstill
    }
    /// Check one reading. `info` converts the raw values.
    pub fn check(&mut self, tick: &Tick, fb: &Feedback, info: &StationInfo) -> Seen {
        let t = tick.t;
        let slide = info.slide_position(fb.slide_counts);
        let theta = info.spindle_angle(fb.spindle_counts);
        self.standstill.observe(t, fb.spindle_counts, slide);
        if !self.shadow.started() {
            self.shadow.start(t, slide, theta);
        }
        self.shadow.advance_to(t);
        let mut seen = Seen { probe: Probe::Accepted, fault: None };
        // After an E-stop (categories 0 and 1) the drives brake at their own rates and power
        // off: nothing left to stop harder, only the rest to wait for.
        let braking = self.shadow.estopped || matches!(tick.stop, Some(StopCategory::PowerRemoved | StopCategory::EStopThenOff));
        if braking || matches!(tick.phase, Phase::Faulted | Phase::Done) {
            self.spindle_prev = None;
            return seen;
        }
        let force = info.force(fb.force_volts);
        seen.fault = self.spindle(fb.spindle_counts, theta);
        if seen.fault.is_none() {
            seen.fault = self.slide(t, slide, force, fb.slide_mode);
        }
        let probing = matches!(
            tick.phase,
            Phase::Follow | Phase::WaitPushAngle | Phase::StopForPush | Phase::Settle | Phase::JumpIn | Phase::Pause | Phase::ControlledMove
        ) && tick.stop.is_none()
            // A lifted plunger reads itself, not the part: nothing to check it against.
            && !fb.probe.lifted;
        if seen.fault.is_none() {
            seen.fault = self.lift(t, fb.probe.lifted);
        }
        if probing {
            let (probe, fault) = self.probe(tick, fb, slide, theta);
            seen.probe = probe;
            if seen.fault.is_none() {
                seen.fault = fault;
            }
        } else {
            self.reset_probe();
            // A lifted plunger is held in: over its stroke it cannot read.
            if fb.probe.lifted && fb.probe.over_range && tick.stop.is_none() && seen.fault.is_none() {
                seen.fault = Some((Check::ProbeLeftStroke, Fault::ProbeOverRange));
            }
        }
        if seen.fault.is_none() && tick.stop.is_none() {
            seen.fault = self.force(tick, fb.force_volts, force, info.peak_force(fb), fb, seen.probe);
        }
        self.speed_prev = self.shadow.spindle.speed;
        seen
    }

    fn lift(&self, t: f64, lifted: bool) -> Option<(Check, Fault)> {
        let (up, since) = self.shadow.lift;
        let late = t - since - self.limits.lift_time;
        (lifted != up && late > 1.5 * self.limits.period).then(|| {
            let (is, should) = if lifted { ("up", "down") } else { ("down", "up") };
            let detail = format!("the probe's lift-off reports {is} {:.0} ms after it was commanded {should}", (t - since) * 1e3);
            (Check::ProbeLift, Fault::DriveNotFollowing { axis: "probe lift".into(), detail })
        })
    }

    fn spindle(&mut self, counts: i64, theta: f64) -> Option<(Check, Fault)> {
        let l = self.limits;
        let shadow = self.shadow.spindle.angle;
        let prev = self.spindle_prev.replace((counts, shadow));
        let (c0, s0) = prev?;
        let measured = (counts - c0) as f64;
        let expected = (shadow - s0) * l.counts_per_rad;
        let slack = expected.abs() + SPINDLE_STEP_SLACK;
        let off = (measured - expected).abs();
        if off > slack {
            self.spindle_prev = None;
            return Some((Check::SpindleStep, Fault::EncoderJump { counts: (measured - expected).round() as i64 }));
        }
        self.margins.spindle_step = self.margins.spindle_step.max(off / slack);
        if measured == 0.0 {
            self.spindle_still.0 += 1;
            self.spindle_still.1 += expected.abs();
            let (n, would) = self.spindle_still;
            if n >= SPINDLE_STILL_PERIODS && would >= SPINDLE_STILL_COUNTS {
                return Some((
                    Check::SpindleStill,
                    Fault::SpindleStall { detail: format!("the encoder stood still for {n} periods while the commanded ramp turned {would:.0} counts") },
                ));
            }
        } else {
            self.spindle_still = (0, 0.0);
        }
        let lag = (theta - shadow) * l.counts_per_rad;
        if lag.abs() > SPINDLE_FOLLOWING_COUNTS {
            let detail = format!("the table is {lag:.0} counts off its commanded ramp (bound {SPINDLE_FOLLOWING_COUNTS})");
            // Standing still behind the ramp it is jammed (a jam between two readings shows as
            // a lag one period before it shows as two still ones); turning, its drive does not
            // follow.
            return Some(if measured == 0.0 {
                (Check::SpindleFollowing, Fault::SpindleStall { detail: format!("{detail}, standing still") })
            } else {
                (Check::SpindleFollowing, Fault::DriveNotFollowing { axis: "spindle".into(), detail })
            });
        }
        self.margins.spindle_following = self.margins.spindle_following.max(lag.abs() / SPINDLE_FOLLOWING_COUNTS);
        None
    }

    fn slide(&mut self, t: f64, slide: f64, force: f64, mode: SlideMode) -> Option<(Check, Fault)> {
        let l = self.limits;
        // The board reports its reference's mode: the one the commands left it in.
        let commanded = SlideMode::from(self.shadow.slide.mode());
        self.mode_off = if mode == commanded { 0 } else { self.mode_off + 1 };
        if self.mode_off >= SLIDE_MODE_PERIODS {
            let detail = format!("the board reports {mode:?} for {} periods, commanded {commanded:?}", self.mode_off);
            return Some((Check::SlideMode, Fault::DriveNotFollowing { axis: "slide".into(), detail }));
        }
        let error = slide - self.shadow.slide.position();
        // A contact force presses the servo off its reference by about F / kp, and the loop
        // takes several of its time constants to recover once the force is gone: the largest
        // force of the last `loop_recovery` counts (a sliding window's maximum).
        let f = if force.is_finite() { force.abs() } else { 0.0 };
        while self.recent_force.back().is_some_and(|&(_, g)| g <= f) {
            self.recent_force.pop_back();
        }
        if self.recent_force.len() == self.recent_force.capacity() {
            self.recent_force.pop_front();
        }
        self.recent_force.push_back((t, f));
        while self.recent_force.front().is_some_and(|&(at, _)| at < t - l.loop_recovery) {
            self.recent_force.pop_front();
        }
        let recent = self.recent_force.front().map_or(0.0, |&(_, g)| g);
        let push_back = if l.loop_stiffness > 0.0 { recent / l.loop_stiffness } else { 0.0 };
        let bound = SLIDE_FOLLOWING + push_back;
        if error.abs() > bound {
            return Some((
                Check::SlideFollowing,
                Fault::DriveNotFollowing {
                    axis: "slide".into(),
                    detail: format!("the carriage is {:.3} mm off its reference (bound {:.3} mm)", error * 1e3, bound * 1e3),
                },
            ));
        }
        self.margins.slide_following = self.margins.slide_following.max(error.abs() / bound);
        None
    }

    fn reset_probe(&mut self) {
        self.accepted = [None; 3];
        self.rejected_run = 0;
        self.pinned = 0;
        self.same_probe = (None, 0, f64::NAN, f64::NAN);
        self.contact = None;
    }

    /// Where the next reading should put the surface at `t`, and how far from it it may be,
    /// m: from the newest accepted point and the one before it (`skip` 1: from the two before
    /// the newest, in case the newest was a spike under the bound).
    fn predict(&self, tick: &Tick, t: f64, skip: usize) -> Option<(f64, f64)> {
        let l = self.limits;
        let newest = 2 - skip;
        let b = self.accepted[newest]?;
        let a = if newest > 0 { self.accepted[newest - 1].filter(|a| a.stretch == b.stretch && b.stretch == self.stretch) } else { None };
        let contact = tick.phase == Phase::ControlledMove;
        match a {
            Some(a) if !contact => {
                // The part turning with the table at its offset (the limacon's second
                // derivative is at most d w^2, the Euler term adds d dw/dt), and its own
                // sliding before a model shows it at rest. The offset: the model's or what the
                // newest point proves at least, with margin.
                let radius = tick.model.map_or(l.part_radius, |e| e.radius);
                let offset = tick.model.map_or(l.max_offset, |e| e.offset).max((b.r - radius).abs()) + 0.5e-3;
                let w = self.shadow.spindle.speed.abs().max(self.speed_prev.abs());
                let sliding = if tick.model.is_some() { 0.0 } else { l.sliding };
                let accel = offset * (2.0 * w * w + l.spindle_max_accel) + sliding;
                let predicted = b.r + (b.r - a.r) / (b.t - a.t) * (t - b.t);
                Some((predicted, 0.5 * accel * (t - b.t) * (t - a.t) + PROBE_MARGIN))
            }
            // In contact (or with one point only) the part's speed is what is bounded: an
            // impact changes it by `impact_speed` at most.
            _ if skip == 0 => Some((b.r, l.impact_speed * (t - b.t) + PROBE_MARGIN)),
            _ => None,
        }
    }

    fn probe(&mut self, tick: &Tick, fb: &Feedback, slide: f64, theta: f64) -> (Probe, Option<(Check, Fault)>) {
        let l = self.limits;
        let p = fb.probe;
        let t = tick.t;
        // The model the part's motion is bounded by: the newest valid one of the present
        // window, kept while a later one is not valid (the part has not been pushed since); a
        // push moves the part, so none from its controlled move on.
        if matches!(tick.phase, Phase::ControlledMove | Phase::Settle) {
            self.window_model = None;
        } else if tick.model.is_some() {
            self.window_model = tick.model;
        }
        let tick = &Tick { model: self.window_model, ..*tick };
        // A new stretch of readings where the part's motion changes its law: contact in the
        // controlled move, free otherwise.
        let contact = tick.phase == Phase::ControlledMove;
        if self.contact != Some(contact) {
            self.contact = Some(contact);
            self.stretch += 1;
        }
        self.storm <<= 1;
        let ext = p.counts as f64 * l.probe_m_per_count;
        let r = slide - ext + l.face;
        let touching = !p.over_range && !p.bottomed_out;
        // No working probe reads outside its stroke: such a reading is rejected like a spike.
        let outside = p.counts < 0 || p.counts > l.stroke_counts;
        if outside {
            // Steer by the prediction, or without one by the nearest reading the stroke holds.
            let stroke = l.stroke_counts as f64 * l.probe_m_per_count;
            let predicted = self.predict(tick, t, 0).map_or(slide - ext.clamp(0.0, stroke) + l.face, |(r, _)| r);
            return self.reject(p, r, predicted, slide - predicted + l.face, true, touching);
        }
        // The end of the stroke comes with its flag; a reading pinned there without it is dead.
        let pinned = (p.counts == 0 && !p.bottomed_out) || (p.counts == l.stroke_counts && !p.over_range);
        self.pinned = if pinned { self.pinned + 1 } else { 0 };
        if self.pinned >= PROBE_PERSIST {
            let detail = format!("the probe reads {} counts, the end of its stroke, without the end's flag for {} periods", p.counts, self.pinned);
            return (Probe::Accepted, Some((Check::ProbeConstant, Fault::ProbeDead { detail })));
        }
        if let Some(f) = self.frozen(tick, p, slide, theta, touching) {
            return (Probe::Accepted, Some(f));
        }
        let Some((predicted, bound)) = self.predict(tick, t, 0) else {
            if touching {
                self.accept(t, r, p.counts);
            }
            return (Probe::Accepted, None);
        };
        let plausible = |(predicted, bound): (f64, f64)| {
            if p.over_range {
                // The surface is at least this far out: is even that too far from the prediction?
                r >= predicted - bound
            } else if p.bottomed_out {
                r <= predicted + bound
            } else {
                (r - predicted).abs() <= bound
            }
        };
        let passed = if plausible((predicted, bound)) {
            self.margins.probe_prediction = self.margins.probe_prediction.max((r - predicted).abs() / bound);
            true
        } else if self.predict(tick, t, 1).is_some_and(plausible) {
            // The newest point was a spike under the bound: it leaves the chain, not this one.
            self.accepted = [None, self.accepted[0], self.accepted[1]];
            self.spikes += 1;
            true
        } else {
            false
        };
        if passed {
            if touching {
                self.accept(t, r, p.counts);
            } else {
                // A real loss of the surface: the follower chases it; a new chain after it.
                self.accepted = [None; 3];
            }
            self.rejected_run = 0;
            return (Probe::Accepted, None);
        }
        self.reject(p, r, predicted, slide - predicted + l.face, false, touching)
    }

    /// A rejected reading (`outside` its stroke, or off the prediction `predicted` of the
    /// surface, m): counted, steered around with `extension`, and named once it persists.
    fn reject(&mut self, p: ProbeReading, r: f64, predicted: f64, extension: f64, outside: bool, touching: bool) -> (Probe, Option<(Check, Fault)>) {
        self.rejected_run += 1;
        self.spikes += 1;
        self.storm |= 1;
        if self.rejected_run == 1 {
            self.rejected_first = Some(p);
            self.rejected_same = true;
            self.rejected_outside = true;
        } else if self.rejected_first != Some(p) {
            self.rejected_same = false;
        }
        self.rejected_outside &= outside;
        let instead = Probe::Rejected { extension };
        if self.rejected_run >= PROBE_PERSIST {
            let n = self.rejected_run;
            let miss = (r - predicted) * 1e3;
            let fault = if self.rejected_outside {
                let detail = format!("{n} readings outside the probe's stroke (0 to {} counts), the last {}", self.limits.stroke_counts, p.counts);
                (Check::ProbeOutsideStroke, Fault::SensorFault { detail })
            } else if !touching {
                (Check::ProbeLeftStroke, Fault::ProbeOverRange)
            } else if self.rejected_same && p.counts == self.accepted_counts {
                (Check::ProbeFrozen, Fault::ProbeStuck { detail: format!("{n} readings at the last live value, {miss:.3} mm off the surface's path") })
            } else if self.rejected_same {
                (Check::ProbeConstant, Fault::ProbeDead { detail: format!("{n} readings of {} counts, {miss:.3} mm off the surface's path", p.counts) })
            } else {
                (Check::SurfaceStepped, Fault::PartKnocked { detail: format!("the surface stepped {miss:.3} mm off its path and stayed for {n} readings") })
            };
            return (instead, Some(fault));
        }
        let storm = (self.storm & ((1 << STORM_WINDOW) - 1)).count_ones();
        if storm > PROBE_STORM {
            return (instead, Some((Check::ProbeSpikeStorm, Fault::ProbeSpikes { count: storm as usize })));
        }
        (instead, None)
    }

    fn accept(&mut self, t: f64, r: f64, counts: i64) {
        self.accepted = [self.accepted[1], self.accepted[2], Some(Point { t, r, stretch: self.stretch })];
        self.accepted_counts = counts;
    }

    /// Identical readings: longer than the noise allows, or while the model of a still part
    /// says the reading had to move.
    fn frozen(&mut self, tick: &Tick, p: ProbeReading, slide: f64, theta: f64, touching: bool) -> Option<(Check, Fault)> {
        let l = self.limits;
        let still = matches!(tick.phase, Phase::Follow | Phase::WaitPushAngle | Phase::StopForPush | Phase::JumpIn);
        // What the probe reads on the model's circle, from the slide it is on.
        let expected = match tick.model {
            Some(e) if still => slide - super::Cycle::reading_of(l.roller_radius, &e, theta) + l.face,
            _ => f64::NAN,
        };
        let (last, n, lo, hi) = self.same_probe;
        self.same_probe = if touching && last == Some(p) { (last, n + 1, lo.min(expected), hi.max(expected)) } else { (Some(p), 1, expected, expected) };
        let (_, n, lo, hi) = self.same_probe;
        if n >= l.probe_floor {
            let detail = format!("{} counts for {n} readings: a live probe's noise would have moved them", p.counts);
            return Some((Check::ProbeNoFloor, Fault::ProbeStuck { detail }));
        }
        if l.probe_floor != u32::MAX {
            self.margins.probe_floor = self.margins.probe_floor.max(n as f64 / l.probe_floor as f64);
        }
        let span = (hi - lo) / l.probe_m_per_count;
        if let (Some(e), true) = (tick.model, span.is_finite()) {
            let bound = PROBE_FROZEN_COUNTS + PROBE_FROZEN_RESIDUALS * e.residual_rms / l.probe_m_per_count;
            if n >= PROBE_FROZEN_PERIODS {
                if span >= bound {
                    let detail = format!("{} counts for {n} periods while the model's reading moved {:.1} um", p.counts, span * l.probe_m_per_count * 1e6);
                    return Some((Check::ProbeFrozen, Fault::ProbeStuck { detail }));
                }
                self.margins.probe_frozen = self.margins.probe_frozen.max(span / bound);
            }
        }
        None
    }

    /// `force` is the sample, `peak` the largest force since the last reading: the limits are
    /// on the peak (an impact between samples), the dead-sensor checks on the sample.
    fn force(&mut self, tick: &Tick, volts: f64, force: f64, peak: f64, fb: &Feedback, probe: Probe) -> Option<(Check, Fault)> {
        let l = self.limits;
        self.force_same = if self.force_prev == Some(volts) { self.force_same + 1 } else { 1 };
        self.force_prev = Some(volts);
        if self.force_same >= l.force_floor {
            let detail = format!("{volts} V for {} samples: a live sensor's noise would have moved it", self.force_same);
            return Some((Check::ForceNoFloor, Fault::ForceSensorDead { detail }));
        }
        if l.force_floor != u32::MAX {
            self.margins.force_floor = self.margins.force_floor.max(self.force_same as f64 / l.force_floor as f64);
        }
        let pushing = matches!(tick.phase, Phase::JumpIn | Phase::Pause | Phase::ControlledMove);
        if matches!(tick.phase, Phase::JumpIn | Phase::Pause) && peak > l.unplanned_contact {
            return Some((Check::ForceBeforeContact, Fault::UnplannedContact { force_n: peak }));
        }
        if let Some(closing) = tick.push {
            let v = closing.map_or(l.closing_fallback, f64::abs);
            self.push_limit = Some(PUSH_FORCE_FACTOR * (l.breakaway + v * l.impedance));
        } else if !matches!(tick.phase, Phase::Settle) {
            self.push_limit = None;
        }
        if let (Some(limit), Phase::ControlledMove | Phase::Settle) = (self.push_limit, tick.phase) {
            if peak > limit {
                return Some((Check::ForceBeyondPush, Fault::Collision { force_n: peak }));
            }
            self.margins.push_force = self.margins.push_force.max(peak / limit);
        }
        // The probe measures how far the pusher is pressed into the part only inside its stroke
        // (a reading at its end is no measurement) and from a reading it accepted.
        let p = fb.probe;
        let inside = p.counts > 0 && !p.over_range && !p.bottomed_out;
        let pressed = pushing && inside && probe == Probe::Accepted && l.face - p.counts as f64 * l.probe_m_per_count >= PRESSED;
        let (n, first, same) = self.pressed;
        self.pressed = match (pressed && force <= PRESSED_FORCE, first) {
            (true, Some(c)) if n > 0 => (n + 1, first, same && c == p.counts),
            (true, _) => (1, Some(p.counts), true),
            (false, _) => (0, None, true),
        };
        let (n, _, same) = self.pressed;
        if n >= PRESSED_PERIODS {
            let depth = (l.face - p.counts as f64 * l.probe_m_per_count) * 1e6;
            // Probe and force disagree; the one without noise is the one that failed: a live
            // probe in contact moves with the force on it.
            let detail = format!("the probe shows the pusher {depth:.0} um into the part for {n} periods and the force reads {force:.2} N");
            return Some(if same {
                (Check::ForcePressedWithoutForce, Fault::ProbeStuck { detail: format!("{detail}: the probe's counts did not move") })
            } else {
                (Check::ForcePressedWithoutForce, Fault::ForceSensorDead { detail })
            });
        }
        None
    }

    /// A command the station accepted at cycle time `t` (the shadow is brought there first: a
    /// stop at the end of a late tick's work starts then, not at the tick).
    pub(super) fn commanded(&mut self, t: f64, cmd: &ringcenter_hal::Command, info: &StationInfo) {
        if self.shadow.started() {
            self.shadow.advance_to(t);
            self.shadow.commanded(cmd, info);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ringcenter_hal::mock::MockStation;
    use ringcenter_hal::Command;

    fn cfg() -> (CycleConfig, StationInfo) {
        let st = ringcenter_presets::load_station("thesis-prototype").unwrap();
        let part = ringcenter_presets::load_part("thesis-part-1").unwrap();
        let _ = MockStation::thesis_info;
        let cfg = CycleConfig::new(&st, &part);
        let info = StationInfo {
            spindle_counts_per_rev: 4000,
            spindle_max_speed: TAU,
            spindle_max_accel: TAU,
            slide_m_per_count: 20e-9,
            slide_min_position: 0.0,
            slide_max_position: 0.4,
            slide_max_velocity: 0.12,
            slide_max_accel: 2.56,
            stream_period: 1e-3,
            probe_m_per_count: 50e-9,
            probe_lift_time: None,
            probe_stroke: 25e-3,
            force_v_per_n: 0.0112,
            force_range_n: 7446.0,
            watchdog_timeout: 0.03,
        };
        (cfg, info)
    }

    /// A synthetic station: a part of offset `d` turning at `w`, followed perfectly at the set
    /// point, the slide at `slide0 + r - R`; a force sensor with noise.
    struct Scene {
        p: Plausibility,
        info: StationInfo,
        cfg: CycleConfig,
        t: f64,
        d: f64,
        w: f64,
        k: u64,
        with_model: bool,
        /// Faults or rejected readings, per tick.
        log: Vec<(f64, Seen)>,
    }

    impl Scene {
        fn new(d: f64, w: f64) -> Scene {
            let (cfg, info) = cfg();
            let p = Plausibility::new(&cfg, &info);
            let mut s = Scene { p, info, cfg, t: 0.0, d, w, k: 0, with_model: true, log: Vec::new() };
            let fb = s.reading(0.0);
            let tick = Tick { t: 0.0, phase: Phase::Follow, model: Some(s.model()), push: None, stop: None };
            s.p.check(&tick, &fb, &s.info);
            s.p.commanded(0.0, &Command::SpindleSpeed { speed: w, accel: TAU }, &s.info);
            // Already turning at the scene's start.
            s.p.shadow.spindle.speed = w;
            s
        }
        fn reading(&self, t: f64) -> Feedback {
            let theta = self.w * t;
            let r = super::super::Cycle::reading_of(self.cfg.roller_radius, &self.model(), theta);
            let ext = self.cfg.follow_set_point;
            let slide = r + ext - self.cfg.face_extension;
            // Noise: a few counts of force flicker.
            let force = if self.k % 7 == 0 { 0.23 } else { 0.0 };
            Feedback {
                spindle_counts: (theta * 4000.0 / TAU).floor() as i64,
                slide_counts: (slide / 20e-9).round() as i64,
                probe: ProbeReading { counts: (ext / 50e-9).round() as i64 + (self.k % 3) as i64, over_range: false, bottomed_out: false, lifted: false },
                force_volts: force * 0.0112,
                ..Feedback::default()
            }
        }
        /// Run `n` ticks, changing each reading with `f`.
        fn run(&mut self, n: usize, phase: Phase, mut f: impl FnMut(u64, &mut Feedback)) {
            for _ in 0..n {
                self.k += 1;
                self.t += 0.01;
                let mut fb = self.reading(self.t);
                // The slide follows: keep the shadow on it (velocity mode at the surface's speed).
                let theta = self.w * self.t;
                let v = -self.d * self.w * theta.sin();
                self.p.commanded(self.t - 0.01, &Command::SlideVelocity { velocity: v, accel: 2.56 }, &self.info);
                self.p.shadow.slide = ringcenter_core::motion::ReferenceGenerator::new(fb.slide_counts as f64 * 20e-9);
                f(self.k, &mut fb);
                let tick = Tick { t: self.t, phase, model: self.with_model.then(|| self.model()), push: None, stop: None };
                let seen = self.p.check(&tick, &fb, &self.info);
                self.log.push((self.t, seen));
            }
        }
        /// The scene's part as a model sees it.
        fn model(&self) -> Estimate {
            Estimate {
                offset: self.d,
                direction: 0.0,
                radius: self.cfg.part_radius,
                offset_std: 1e-7,
                direction_std: 1e-3,
                residual_rms: 0.1e-6,
                points: 500,
                span: TAU,
            }
        }
        fn first_fault(&self) -> Option<(f64, Check, Fault)> {
            self.log.iter().find_map(|(t, s)| s.fault.clone().map(|(c, f)| (*t, c, f)))
        }
        fn rejected(&self) -> usize {
            self.log.iter().filter(|(_, s)| matches!(s.probe, Probe::Rejected { .. })).count()
        }
    }

    #[test]
    fn a_clean_follow_passes_every_check() {
        let mut s = Scene::new(5e-3, 3.0);
        s.run(300, Phase::Follow, |_, _| {});
        assert_eq!(s.first_fault(), None);
        assert_eq!(s.rejected(), 0);
        let m = s.p.margins();
        assert!(m.probe_prediction < 0.5 && m.spindle_step < 1.0, "{m:?}");
    }

    #[test]
    fn a_probe_spike_is_rejected_and_ridden_through() {
        let mut s = Scene::new(1e-3, TAU);
        s.run(100, Phase::Follow, |k, fb| {
            if k == 50 {
                fb.probe.counts += 100; // 5 um: under the margin, a reading like any other
            }
            if k == 70 {
                fb.probe.counts -= 2000; // 100 um
            }
        });
        assert_eq!(s.first_fault(), None);
        assert_eq!(s.rejected(), 1, "the 100 um spike only");
        assert_eq!(s.p.spikes(), 1);
        let (_, seen) = &s.log[69];
        let Probe::Rejected { extension } = seen.probe else { panic!("{seen:?}") };
        assert!((extension - s.cfg.follow_set_point).abs() < 5e-6, "steer by the prediction: {extension}");
        // A spike just under the bound is taken, and would throw the next predictions off by
        // twice and three times as much; the readings after it find it out instead.
        let mut s = Scene::new(1e-3, TAU);
        s.run(100, Phase::Follow, |k, fb| {
            if k == 50 {
                fb.probe.counts -= 900; // 45 um, under the 50 um margin
            }
        });
        assert_eq!((s.first_fault(), s.rejected(), s.p.spikes()), (None, 0, 1));
    }

    #[test]
    fn a_spike_storm_is_a_fault() {
        let mut s = Scene::new(1e-3, TAU);
        s.run(60, Phase::Follow, |k, fb| {
            if k > 20 && k % 2 == 0 {
                fb.probe.counts += 4000;
            }
        });
        let (t, check, fault) = s.first_fault().expect("a storm");
        assert_eq!(check, Check::ProbeSpikeStorm);
        assert!(matches!(fault, Fault::ProbeSpikes { count: 6 }), "{fault:?}");
        assert!((t - 0.32).abs() < 1e-9, "the sixth spike: {t}");
    }

    #[test]
    fn a_probe_leaving_its_stroke_faster_than_a_surface_can_is_over_range() {
        let mut s = Scene::new(5e-3, TAU);
        s.run(60, Phase::Follow, |k, fb| {
            if k > 40 {
                fb.probe = ProbeReading { counts: 500_000, over_range: true, bottomed_out: false, lifted: false };
            }
        });
        let (t, check, fault) = s.first_fault().unwrap();
        assert_eq!((check, fault), (Check::ProbeLeftStroke, Fault::ProbeOverRange));
        assert!((t - 0.43).abs() < 1e-9, "3 periods: {t}");
    }

    #[test]
    fn a_dead_or_frozen_probe_is_named_so() {
        let mut s = Scene::new(5e-3, TAU);
        s.run(60, Phase::Follow, |k, fb| {
            if k > 40 {
                fb.probe = ProbeReading { counts: 0, over_range: false, bottomed_out: false, lifted: false };
            }
        });
        let (t, check, fault) = s.first_fault().unwrap();
        assert!(matches!(fault, Fault::ProbeDead { .. }) && check == Check::ProbeConstant, "{check:?} {fault:?}");
        assert!((t - 0.43).abs() < 1e-9, "{t}");
        // Frozen where it was: the follower sees a constant error and the slide goes on at
        // its last speed, off the surface's curve.
        let frozen = |with_model: bool, w: f64| {
            let mut s = Scene::new(5e-3, w);
            s.with_model = with_model;
            if !with_model {
                s.p.window_model = None;
            }
            let (mut held, mut from) = (None, (0i64, 0i64));
            s.run(100, Phase::Follow, |k, fb| {
                if k == 40 {
                    from.0 = fb.slide_counts;
                }
                if k == 41 {
                    from.1 = fb.slide_counts - from.0;
                }
                if k > 40 {
                    fb.probe = *held.get_or_insert(fb.probe);
                    fb.slide_counts = from.0 + (k - 40) as i64 * from.1;
                }
            });
            s.first_fault().unwrap()
        };
        let (t, check, fault) = frozen(true, TAU);
        assert!(matches!(fault, Fault::ProbeStuck { .. }) && check == Check::ProbeFrozen, "{check:?} {fault:?}");
        assert!((t - 0.45).abs() < 1e-9, "5 periods: {t}");
        // Without a model only its missing noise shows: 41 readings (the table slower, so the
        // slide's straight path stays within the following bound meanwhile).
        let (t, check, _) = frozen(false, 0.5);
        assert_eq!(check, Check::ProbeNoFloor);
        assert!((t - 0.81).abs() < 1e-9, "{t}");
    }

    #[test]
    fn a_step_in_the_surface_is_a_knock() {
        let mut s = Scene::new(0.2e-3, TAU);
        s.run(60, Phase::Follow, |k, fb| {
            if k > 40 {
                fb.slide_counts += 10_000; // the surface 0.2 mm further out, the probe still live
            }
        });
        let (t, check, fault) = s.first_fault().unwrap();
        assert!(matches!(fault, Fault::PartKnocked { .. }) && check == Check::SurfaceStepped, "{check:?} {fault:?}");
        assert!((t - 0.43).abs() < 1e-9, "{t}");
    }

    #[test]
    fn spindle_jumps_stalls_and_lags_are_found() {
        let mut s = Scene::new(1e-3, TAU);
        s.run(30, Phase::Follow, |k, fb| {
            if k > 20 {
                fb.spindle_counts += 400;
            }
        });
        let (t, check, fault) = s.first_fault().unwrap();
        assert_eq!(check, Check::SpindleStep);
        assert!(matches!(fault, Fault::EncoderJump { counts } if (399..=401).contains(&counts)) && (t - 0.21).abs() < 1e-9, "{fault:?} {t}");
        let mut s = Scene::new(1e-3, TAU);
        let mut held = None;
        s.run(30, Phase::Follow, |k, fb| {
            if k > 20 {
                fb.spindle_counts = *held.get_or_insert(fb.spindle_counts);
            }
        });
        let (t, check, _) = s.first_fault().unwrap();
        assert_eq!(check, Check::SpindleStill);
        // Held from the reading at 0.21 s: still at 0.22 and 0.23 s.
        assert!((t - 0.23).abs() < 1e-9, "2 periods: {t}");
        // Slow by 20 %: 8 counts a period behind, past 50 counts on the seventh.
        let mut s = Scene::new(1e-3, TAU);
        s.run(30, Phase::Follow, |k, fb| {
            if k > 20 {
                fb.spindle_counts -= ((k - 20) as f64 * 0.2 * 40.0) as i64;
            }
        });
        let (t, check, _) = s.first_fault().unwrap();
        assert_eq!(check, Check::SpindleFollowing);
        assert!((t - 0.27).abs() < 1e-9, "{t}");
    }

    #[test]
    fn a_slide_off_its_reference_is_not_following() {
        let mut s = Scene::new(1e-3, TAU);
        s.run(30, Phase::Follow, |k, fb| {
            if k > 20 {
                fb.slide_counts += 30_000; // 0.6 mm
            }
        });
        let (_, check, fault) = s.first_fault().unwrap();
        assert_eq!(check, Check::SlideFollowing);
        assert!(matches!(fault, Fault::DriveNotFollowing { ref axis, .. } if axis == "slide"), "{fault:?}");
    }

    #[test]
    fn a_board_that_does_not_take_its_command_does_not_follow() {
        let (cfg, info) = cfg();
        let mut p = Plausibility::new(&cfg, &info);
        let fb = Feedback { slide_mode: SlideMode::Velocity, ..Feedback::default() };
        let tick = |t: f64| Tick { t, phase: Phase::Retract, model: None, push: None, stop: Some(StopCategory::Controlled) };
        p.check(&tick(0.0), &fb, &info);
        p.commanded(0.0, &Command::SlideVelocity { velocity: 0.0, accel: 2.56 }, &info);
        assert_eq!(p.check(&tick(0.01), &fb, &info).fault, None);
        // The stop is commanded; the board stays in velocity mode (its commands are ignored).
        p.commanded(0.01, &Command::SlideStop { decel: 2.56 }, &info);
        assert_eq!(p.check(&tick(0.02), &fb, &info).fault, None);
        let (check, fault) = p.check(&tick(0.03), &fb, &info).fault.unwrap();
        assert_eq!(check, Check::SlideMode);
        assert!(matches!(fault, Fault::DriveNotFollowing { ref axis, .. } if axis == "slide"), "{fault:?}");
    }

    #[test]
    fn a_force_sensor_without_noise_is_dead() {
        let (cfg, _) = cfg();
        let n = floor_samples(cfg.force_noise, cfg.force_resolution);
        // 0.05 N of noise through 0.227 N counts: a live sensor repeats its rest value with
        // p = erf(0.2272 / (2 sqrt 2 0.05)) = 0.9770, so 1 + ln 1e-9 / ln p = 890 samples; the
        // probe's 0.03 um on 0.05 um counts, p = erf(0.589) = 0.595, 41 readings.
        assert_eq!(n, 890);
        assert_eq!(floor_samples(cfg.probe_noise, cfg.probe_resolution), 41);
        assert_eq!(floor_samples(0.0, 0.2), u32::MAX, "no noise: the check is off");
        assert_eq!(floor_samples(1.0, 0.0), 3);
        assert!((erf(1.0) - 0.842_700_79).abs() < 2e-7 && (erf(-0.5) + 0.520_499_88).abs() < 2e-7);
        let mut s = Scene::new(1e-3, 1.0);
        s.run(n as usize + 20, Phase::Follow, |_, fb| fb.force_volts = 0.0);
        let (t, check, _) = s.first_fault().unwrap();
        assert_eq!(check, Check::ForceNoFloor);
        // The scene's first reading flickers; from the next one on, the n-th identical trips.
        assert!((t - n as f64 * 0.01).abs() < 1e-6, "{t}");
    }

    #[test]
    fn push_forces_beyond_the_model_and_contact_without_force() {
        let (cfg, info) = cfg();
        let mut p = Plausibility::new(&cfg, &info);
        let mut fb = Feedback { probe: ProbeReading { counts: 10_000, ..ProbeReading::default() }, ..Feedback::default() };
        let push = Tick { t: 0.0, phase: Phase::ControlledMove, model: None, push: Some(Some(0.08)), stop: None };
        p.check(&push, &fb, &info);
        // Thesis part 1: 2 (2 x 0.15 x 0.77 kg g + 0.08 m/s sqrt(1.2e6 N/m 0.77 kg)) = 158 N.
        let limit = 2.0 * (2.0 * 0.15 * 0.77 * G + 0.08 * (1.2e6f64 * 0.77).sqrt());
        fb.force_volts = 0.95 * limit * info.force_v_per_n;
        assert_eq!(p.check(&Tick { t: 0.01, ..push }, &fb, &info).fault, None);
        fb.force_volts = 1.05 * limit * info.force_v_per_n;
        let f = p.check(&Tick { t: 0.02, ..push }, &fb, &info).fault.unwrap();
        assert_eq!(f.0, Check::ForceBeyondPush);
        // The pusher 100 um into the part (the probe 0.1 mm inside the face), no force.
        let mut p = Plausibility::new(&cfg, &info);
        let face = (cfg.face_extension / 50e-9).round() as i64;
        let mut fb = Feedback { probe: ProbeReading { counts: face - 2000, ..ProbeReading::default() }, ..Feedback::default() };
        let mut faults = Vec::new();
        for k in 0..3 {
            fb.probe.counts -= 7; // a live probe: the compression moves it
            let tick = Tick { t: k as f64 * 0.01, ..push };
            faults.push(p.check(&tick, &fb, &info).fault.map(|(c, f)| (c, f.name())));
        }
        let dead = Some((Check::ForcePressedWithoutForce, "force_sensor_dead"));
        assert_eq!(faults, vec![None, dead, dead]);
        // The same with the probe's counts standing: the probe is the one without life.
        let mut p = Plausibility::new(&cfg, &info);
        let found: Vec<_> = (0..2).map(|k| p.check(&Tick { t: k as f64 * 0.01, ..push }, &fb, &info).fault.map(|(_, f)| f.name())).collect();
        assert_eq!(found, vec![None, Some("probe_stuck")]);
    }

    #[test]
    fn names_are_unique() {
        use std::collections::HashSet;
        let all = [
            Check::SpindleStep,
            Check::SpindleStill,
            Check::SpindleFollowing,
            Check::SlideFollowing,
            Check::SlideMode,
            Check::ProbeOutsideStroke,
            Check::ProbeLeftStroke,
            Check::ProbeConstant,
            Check::ProbeFrozen,
            Check::ProbeNoFloor,
            Check::ProbeSpikeStorm,
            Check::SurfaceStepped,
            Check::ForceNoFloor,
            Check::ForcePressedWithoutForce,
            Check::ForceBeyondPush,
            Check::ForceBeforeContact,
        ];
        assert_eq!(all.iter().map(|c| c.name()).collect::<HashSet<_>>().len(), all.len());
    }
}
