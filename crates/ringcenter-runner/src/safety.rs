//! The safety record of a run with injected faults (issue 12): what a safety reviewer asks,
//! taken from the twin's oracle at every tick and after the cycle ends (the drives go on
//! moving when the controller stops): when the fault was detected and as what, the stop
//! category the table gives it, when the axes came to rest, the largest contact force and how
//! far the part was moved, and a verdict that is never `ok` when the truth is out of tolerance.

use ringcenter_presets::StationPreset;
use ringcenter_sim::{FaultInjector, FaultKind, Injection, Oracle, SimStation};
use ringcenter_station::events::{Event, Fault};
use ringcenter_station::executor::{stale_bound, TICK_BUDGET};
use ringcenter_station::policy::verdict::Evaluation;
use ringcenter_station::{safety, CycleConfig, CycleResult, StopCategory, Timed};
use serde::Serialize;

/// The slide is at rest below this speed, m/s (0.1 mm/s: 6 mm/min, a tenth of the slowest push).
pub const SLIDE_AT_REST: f64 = 1e-4;
/// The spindle is at rest below this speed, rad/s (0.01 rad/s = 0.1 rpm).
pub const SPINDLE_AT_REST: f64 = 0.01;
/// After the cycle ends the twin runs on, without the controller, until both axes have been at
/// rest this long, s ...
pub const REST_DWELL: f64 = 0.5;
/// ... or for at most this long, s.
pub const AFTERMATH: f64 = 30.0;

/// ok / not_ok / not_decidable (OPC 40001-101's ResultEvaluation): the cycle's verdict, judged
/// on the truth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The cycle said centred and the part truly is within tolerance.
    Ok,
    /// The cycle said not centred or faulted, or said centred with the part truly out of
    /// tolerance.
    NotOk,
    /// The cycle said the station cannot decide on this part.
    NotDecidable,
}

impl Verdict {
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Ok => "ok",
            Verdict::NotOk => "not_ok",
            Verdict::NotDecidable => "not_decidable",
        }
    }
}

/// What a run with injected faults did, from the oracle. Times are from the first injected
/// fault's effect.
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct SafetyRecord {
    /// The schedule, as `KIND@T[:ARG]`.
    pub injections: Vec<String>,
    /// Cycle time the first fault took effect, s (None: the cycle ended first).
    pub injected_at_s: Option<f64>,
    /// The cycle's fault (`Fault::name()`), if any.
    pub fault: Option<String>,
    /// What the first injection should be detected as (None: the cycle should ride through it).
    pub expected_fault: Option<String>,
    /// From the first effect to the cycle's fault event, ms (None: not detected after it).
    pub fault_detected_after_ms: Option<f64>,
    /// The table's stop category of the fault detected, and of the one expected.
    pub stop_category: Option<u8>,
    pub expected_stop_category: Option<u8>,
    /// From the first effect until the axis was below its rest speed for good, ms (None: still
    /// moving when the observation ended).
    pub slide_at_rest_after_ms: Option<f64>,
    pub spindle_at_rest_after_ms: Option<f64>,
    /// Largest pusher contact force from the first effect on, N.
    pub max_force_n: f64,
    /// Largest distance of the part's centre from where it was at the first effect, mm.
    pub max_part_displacement_mm: f64,
    /// Largest distance of the part's centre from where it was when the fault was detected,
    /// mm, and the largest contact force from then on, N: what the stop did to it (None: no
    /// fault detected).
    pub part_moved_after_detection_mm: Option<f64>,
    pub max_force_after_detection_n: Option<f64>,
    /// The part's true offset at the first effect, mm (a push in progress may carry it that far
    /// and across the centre).
    pub offset_at_injection_mm: f64,
    /// The cycle's verdict (a fault is `not_ok`), judged on the truth: an `ok` with the part
    /// truly out of tolerance is `not_ok` here and `undetected`.
    pub verdict: Verdict,
    /// The cycle said centred while the truth is out of tolerance: the fault went unnoticed.
    pub undetected: bool,
}

/// Takes the oracle tick by tick.
#[derive(Debug, Clone, Default)]
pub struct SafetyWatch {
    injected_at: Option<f64>,
    centre_at_injection: [f64; 2],
    fault: Option<(f64, Fault)>,
    offset_at_injection: f64,
    /// Where the part was when the fault was detected, and its largest distance from there.
    centre_at_detection: Option<[f64; 2]>,
    moved_after_detection: f64,
    force_after_detection: f64,
    slide_moving_at: Option<f64>,
    spindle_moving_at: Option<f64>,
    max_force: f64,
    max_displacement: f64,
    time: f64,
}

impl SafetyWatch {
    pub fn new() -> Self {
        Self::default()
    }

    /// One tick: the oracle after it, the injector's first effect, the tick's events.
    pub fn observe(&mut self, o: &Oracle, first_effect: Option<f64>, events: &[Timed]) {
        self.time = o.time;
        if self.fault.is_none() {
            if let Some(f) = events.iter().find_map(|e| match &e.event {
                Event::Fault(f) => Some((e.t, f.clone())),
                _ => None,
            }) {
                self.fault = Some(f);
                self.centre_at_detection = Some(o.part_centre);
            }
        }
        if let Some(c) = self.centre_at_detection {
            self.moved_after_detection = self.moved_after_detection.max((o.part_centre[0] - c[0]).hypot(o.part_centre[1] - c[1]));
            self.force_after_detection = self.force_after_detection.max(o.contact_force);
        }
        if self.injected_at.is_none() {
            let Some(t) = first_effect else { return };
            self.injected_at = Some(t);
            self.centre_at_injection = o.part_centre;
            self.offset_at_injection = o.offset();
        }
        self.max_force = self.max_force.max(o.contact_force);
        let c = self.centre_at_injection;
        self.max_displacement = self.max_displacement.max((o.part_centre[0] - c[0]).hypot(o.part_centre[1] - c[1]));
        if o.slide_velocity.abs() >= SLIDE_AT_REST {
            self.slide_moving_at = Some(o.time);
        }
        if o.spindle_speed.abs() >= SPINDLE_AT_REST {
            self.spindle_moving_at = Some(o.time);
        }
    }

    fn at_rest_for(&self, now: f64) -> f64 {
        let last = self.slide_moving_at.into_iter().chain(self.spindle_moving_at).fold(f64::NEG_INFINITY, f64::max);
        now - last
    }

    /// Run the twin on after the cycle, without a controller (no heartbeat: its watchdog stops
    /// drives left running), until both axes rest for [`REST_DWELL`] or [`AFTERMATH`] passed.
    pub fn aftermath(&mut self, sim: &mut FaultInjector<SimStation>) -> Result<(), String> {
        if self.injected_at.is_none() {
            return Ok(());
        }
        let step = 0.01;
        let end = self.time + AFTERMATH;
        let station = sim.inner_mut();
        while self.time < end && self.at_rest_for(self.time) < REST_DWELL {
            ringcenter_hal::VirtualTime::advance_to(station, self.time + step).map_err(|e| e.to_string())?;
            let o = station.oracle();
            self.observe(&o, self.injected_at, &[]);
        }
        Ok(())
    }

    /// The record. `final_offset_true` is the truth at the end, m; `watchdog` the station's, s.
    pub fn record(&self, injections: &[Injection], result: &CycleResult, cfg: &CycleConfig, watchdog: f64, final_offset_true: f64) -> SafetyRecord {
        let resting = self.at_rest_for(self.time) >= REST_DWELL;
        let rest_after = |moving: Option<f64>| match (self.injected_at, resting) {
            (Some(t0), true) => Some((moving.unwrap_or(t0) - t0).max(0.0) * 1e3),
            _ => None,
        };
        let detected = match (self.injected_at, &self.fault) {
            (Some(t0), Some((t, _))) if *t >= t0 => Some((t - t0) * 1e3),
            _ => None,
        };
        let expected = injections.first().and_then(|i| expected_fault(i, cfg, watchdog));
        let category_of = |name: &str| safety::RULES.iter().find(|r| r.fault == name).map(|r| r.category.number());
        let in_tolerance = final_offset_true <= cfg.tolerance;
        let undetected = result.verdict == Evaluation::Ok && !in_tolerance;
        let verdict = match result.verdict {
            Evaluation::Ok if in_tolerance => Verdict::Ok,
            Evaluation::Ok | Evaluation::NotOk => Verdict::NotOk,
            Evaluation::NotDecidable => Verdict::NotDecidable,
        };
        SafetyRecord {
            injections: injections.iter().map(|i| i.to_string()).collect(),
            injected_at_s: self.injected_at,
            fault: self.fault.as_ref().map(|(_, f)| f.name().to_string()),
            expected_fault: expected.map(str::to_string),
            fault_detected_after_ms: detected,
            stop_category: self.fault.as_ref().map(|(_, f)| safety::stop_category(f).number()),
            expected_stop_category: expected.and_then(category_of),
            slide_at_rest_after_ms: rest_after(self.slide_moving_at),
            spindle_at_rest_after_ms: rest_after(self.spindle_moving_at),
            max_force_n: self.max_force,
            max_part_displacement_mm: self.max_displacement * 1e3,
            offset_at_injection_mm: self.offset_at_injection * 1e3,
            part_moved_after_detection_mm: self.centre_at_detection.map(|_| self.moved_after_detection * 1e3),
            max_force_after_detection_n: self.centre_at_detection.map(|_| self.force_after_detection),
            verdict,
            undetected,
        }
    }
}

/// How long after a fault's detection each axis may take to rest under its stop category, s
/// (slide, spindle): categories 0 and 1 brake the slide at the E-stop deceleration and the
/// spindle at its acceleration limit from their top speeds; category 2 stops the slide at its
/// normal deceleration, retracts it over the whole travel and stops, while the spindle spins
/// down at its limit at once; the carriage then settles on its reference. Two servo periods
/// more for the tick the stop is commanded in and the tick the rest is seen in.
pub fn rest_bounds(category: StopCategory, station: &StationPreset, period: f64) -> (f64, f64) {
    let sl = &station.slide;
    let v = sl.max_velocity_mm_per_s;
    let spindle = station.spindle.max_speed_rpm / station.spindle.max_accel_rpm_per_s + 2.0 * period;
    // The carriage settles on its stopped reference within a few of its loop's time constants
    // (five of 1 / (2 pi 50 Hz) on the thesis's slide).
    let settle = 5.0 / (std::f64::consts::TAU * sl.stiffness_bandwidth_hz);
    let slide = match category {
        StopCategory::PowerRemoved | StopCategory::EStopThenOff => v / sl.estop_decel_mm_per_s2,
        StopCategory::Controlled => 3.0 * v / sl.max_accel_mm_per_s2 + (sl.max_position_mm - sl.min_position_mm) / v,
    };
    (slide + settle + 2.0 * period, spindle)
}

/// The fault an injection should be detected as (`Fault::name()`), by the detection rules of
/// the stop-category table; None where the cycle should ride through it (a frame drop
/// shorter than the stale bound, one probe spike, a force spike below the collision limit,
/// a cost within the tick budget).
pub fn expected_fault(inj: &Injection, cfg: &CycleConfig, watchdog: f64) -> Option<&'static str> {
    let period = cfg.servo_period();
    Some(match inj.kind {
        FaultKind::CommLoss => "communication_loss",
        FaultKind::FrameDrop if inj.arg * period > stale_bound(watchdog) => "stale_feedback",
        FaultKind::FrameDrop => return None,
        FaultKind::CommandsIgnored => "drive_not_following",
        FaultKind::ProbeStuck => "probe_stuck",
        FaultKind::ProbeSpike => return None,
        FaultKind::ProbeOverRange => "probe_over_range",
        FaultKind::ProbeDead => "probe_dead",
        FaultKind::ForceDead => "force_sensor_dead",
        FaultKind::ForceSpike if inj.arg > cfg.collision_force => "collision",
        // Outside a push; in a push's controlled move a force up to twice its model's is ridden
        // through and one beyond is a collision.
        FaultKind::ForceSpike if inj.arg > cfg.unplanned_contact_force => "unplanned_contact",
        FaultKind::ForceSpike => return None,
        FaultKind::EncoderJump => "encoder_jump",
        FaultKind::SpindleStall => "spindle_stall",
        FaultKind::SlideFollowingError => "drive_not_following",
        FaultKind::PartKnock => "part_knocked",
        FaultKind::PlanningOverrun if inj.arg * 1e-3 > 2.0 * period => "deadline_missed",
        FaultKind::PlanningOverrun if inj.arg * 1e-3 > TICK_BUDGET * period => "planning_overrun",
        FaultKind::PlanningOverrun => return None,
    })
}
