//! Fault injection around the twin (issue 12): [`FaultInjector`] wraps a station and applies
//! scheduled faults at given times of the cycle, in the link (communication loss, lost frames,
//! commands ignored), the sensors (probe, force sensor, spindle encoder), the mechanics
//! (spindle jam, slide held back, a knock on the part) and the controller's own timing (a
//! planning overrun the virtual executor accounts as compute time). The schedule is written
//! `KIND@T[:ARG]`, T in seconds of cycle time; [`Injection::from_str`] is the one parser.
//!
//! The wrapped station still holds the truth (its oracle); the controller sees only what the
//! faults let through.

use crate::station::SimStation;
use ringcenter_hal::{Command, Feedback, HalError, Lifecycle, Station, StationInfo, VirtualTime};
use std::fmt;
use std::str::FromStr;

/// What can be injected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FaultKind {
    CommLoss,
    FrameDrop,
    CommandsIgnored,
    ProbeStuck,
    ProbeSpike,
    ProbeOverRange,
    ProbeDead,
    ForceDead,
    ForceSpike,
    EncoderJump,
    SpindleStall,
    SlideFollowingError,
    PartKnock,
    PlanningOverrun,
}

/// What a kind's ARG means: (unit, default, lowest, highest, whole numbers only). A duration's
/// default is the rest of the run (infinite).
struct ArgSpec {
    meaning: &'static str,
    default: f64,
    lo: f64,
    hi: f64,
    whole: bool,
}

const DURATION: ArgSpec = ArgSpec { meaning: "duration, s (default: the rest of the run)", default: f64::INFINITY, lo: 1e-6, hi: 3600.0, whole: false };

impl FaultKind {
    pub const ALL: [FaultKind; 14] = [
        FaultKind::CommLoss,
        FaultKind::FrameDrop,
        FaultKind::CommandsIgnored,
        FaultKind::ProbeStuck,
        FaultKind::ProbeSpike,
        FaultKind::ProbeOverRange,
        FaultKind::ProbeDead,
        FaultKind::ForceDead,
        FaultKind::ForceSpike,
        FaultKind::EncoderJump,
        FaultKind::SpindleStall,
        FaultKind::SlideFollowingError,
        FaultKind::PartKnock,
        FaultKind::PlanningOverrun,
    ];

    pub fn name(self) -> &'static str {
        match self {
            FaultKind::CommLoss => "comm-loss",
            FaultKind::FrameDrop => "frame-drop",
            FaultKind::CommandsIgnored => "commands-ignored",
            FaultKind::ProbeStuck => "probe-stuck",
            FaultKind::ProbeSpike => "probe-spike",
            FaultKind::ProbeOverRange => "probe-over-range",
            FaultKind::ProbeDead => "probe-dead",
            FaultKind::ForceDead => "force-dead",
            FaultKind::ForceSpike => "force-spike",
            FaultKind::EncoderJump => "encoder-jump",
            FaultKind::SpindleStall => "spindle-stall",
            FaultKind::SlideFollowingError => "slide-following-error",
            FaultKind::PartKnock => "part-knock",
            FaultKind::PlanningOverrun => "planning-overrun",
        }
    }

    /// What the fault does, for `--help` and docs/faults.md.
    pub fn description(self) -> &'static str {
        match self {
            FaultKind::CommLoss => "commands and heartbeats stop reaching the drives, reads fail",
            FaultKind::FrameDrop => "reads fail",
            FaultKind::CommandsIgnored => "the drives accept motion commands and do not follow them (the E-stop circuit still works)",
            FaultKind::ProbeStuck => "the probe reading freezes at its value at T",
            FaultKind::ProbeSpike => "one probe reading off by ARG",
            FaultKind::ProbeOverRange => "the probe reads full extension, over range",
            FaultKind::ProbeDead => "the probe reads 0 counts, no noise, no flags",
            FaultKind::ForceDead => "the force sensor reads 0 V, no noise",
            FaultKind::ForceSpike => "one force reading of ARG",
            FaultKind::EncoderJump => "the spindle counts jump by ARG and stay offset",
            FaultKind::SpindleStall => "the spindle jams: it stands still whatever it is commanded",
            FaultKind::SlideFollowingError => "the carriage is held back (world +x) by ARG from its reference",
            FaultKind::PartKnock => "the part is knocked outward (away from the axis) to ARG",
            FaultKind::PlanningOverrun => "the controller's work in the tick at T takes ARG",
        }
    }

    fn arg(self) -> ArgSpec {
        match self {
            FaultKind::CommLoss
            | FaultKind::CommandsIgnored
            | FaultKind::ProbeStuck
            | FaultKind::ProbeOverRange
            | FaultKind::ProbeDead
            | FaultKind::ForceDead
            | FaultKind::SpindleStall => DURATION,
            FaultKind::FrameDrop => ArgSpec { meaning: "reads lost", default: 1.0, lo: 1.0, hi: 1e6, whole: true },
            FaultKind::ProbeSpike => ArgSpec { meaning: "mm added to the reading", default: 5.0, lo: -1000.0, hi: 1000.0, whole: false },
            FaultKind::ForceSpike => ArgSpec { meaning: "N", default: 3000.0, lo: -1e6, hi: 1e6, whole: false },
            FaultKind::EncoderJump => ArgSpec { meaning: "counts", default: 400.0, lo: -1e9, hi: 1e9, whole: true },
            FaultKind::SlideFollowingError => ArgSpec { meaning: "mm", default: 1.0, lo: 1e-6, hi: 100.0, whole: false },
            FaultKind::PartKnock => ArgSpec { meaning: "mm/s of part speed on the table", default: 20.0, lo: 1e-3, hi: 10_000.0, whole: false },
            FaultKind::PlanningOverrun => ArgSpec { meaning: "ms", default: 50.0, lo: 1e-3, hi: 60_000.0, whole: false },
        }
    }

    /// One line per kind: name, ARG and default, what it does.
    pub fn help() -> String {
        let mut s = String::new();
        for k in FaultKind::ALL {
            let a = k.arg();
            let default = if a.default.is_finite() { format!(", default {}", a.default) } else { String::new() };
            s.push_str(&format!("{}: {} (ARG: {}{default}, {} to {})\n", k.name(), k.description(), a.meaning, a.lo, a.hi));
        }
        s
    }
}

impl fmt::Display for FaultKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The longest cycle time an injection may be scheduled at, s (the cycle's timeout bound).
pub const MAX_INJECTION_TIME: f64 = 3600.0;

/// One scheduled fault: `kind` at cycle time `at` (s) with its argument (the kind's default
/// when not given).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Injection {
    pub kind: FaultKind,
    pub at: f64,
    pub arg: f64,
}

impl fmt::Display for Injection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}@{}", self.kind, self.at)?;
        if self.arg.is_finite() {
            write!(f, ":{}", self.arg)?;
        }
        Ok(())
    }
}

impl FromStr for Injection {
    type Err = String;
    /// `KIND@T[:ARG]`.
    fn from_str(s: &str) -> Result<Injection, String> {
        let (kind, rest) = s.split_once('@').ok_or_else(|| format!("{s:?} is not KIND@T[:ARG] (no '@')"))?;
        let kind = FaultKind::ALL.into_iter().find(|k| k.name() == kind).ok_or_else(|| {
            let names: Vec<&str> = FaultKind::ALL.iter().map(|k| k.name()).collect();
            format!("unknown fault kind {kind:?} in {s:?}; known kinds: {}", names.join(", "))
        })?;
        let (t, arg) = match rest.split_once(':') {
            Some((t, a)) => (t, Some(a)),
            None => (rest, None),
        };
        let at: f64 = t.parse().map_err(|_| format!("{s:?}: the time T = {t:?} is not a number of seconds"))?;
        if !(at.is_finite() && (0.0..=MAX_INJECTION_TIME).contains(&at)) {
            return Err(format!("{s:?}: the time T = {at} s must lie between 0 and {MAX_INJECTION_TIME} s of cycle time"));
        }
        let spec = kind.arg();
        let arg = match arg {
            None => spec.default,
            Some(a) => {
                let v: f64 = a.parse().map_err(|_| format!("{s:?}: ARG = {a:?} is not a number ({} for {kind})", spec.meaning))?;
                if !(v.is_finite() && v >= spec.lo && v <= spec.hi) || (spec.whole && v.fract() != 0.0) {
                    let what = if spec.whole { "a whole number" } else { "a number" };
                    return Err(format!("{s:?}: ARG = {a} must be {what} from {} to {} ({} for {kind})", spec.lo, spec.hi, spec.meaning));
                }
                if kind == FaultKind::EncoderJump && v == 0.0 {
                    return Err(format!("{s:?}: an encoder jump of 0 counts is no jump"));
                }
                v
            }
        };
        Ok(Injection { kind, at, arg })
    }
}

/// The physical faults a twin must be able to suffer; the link and sensor faults need only
/// the `Station` interface.
pub trait Physical: Station + VirtualTime {
    fn jam_spindle(&mut self, jammed: bool);
    /// Hold the carriage `by` m off its reference (world +x).
    fn hold_slide_back(&mut self, by: f64);
    /// Give the part this velocity on the table (table frame), m/s.
    fn knock_part(&mut self, v: [f64; 2]);
    /// Where the part's centre is (table frame), m: the direction of a knock.
    fn part_centre(&self) -> [f64; 2];
}

impl Physical for SimStation {
    fn jam_spindle(&mut self, jammed: bool) {
        SimStation::jam_spindle(self, jammed);
    }
    fn hold_slide_back(&mut self, by: f64) {
        self.offset_slide_loop(by);
    }
    fn knock_part(&mut self, v: [f64; 2]) {
        self.kick_part(v);
    }
    fn part_centre(&self) -> [f64; 2] {
        self.oracle().part_centre
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Scheduled {
    inj: Injection,
    /// Applied (its start action done, or its reads taken).
    started: bool,
    /// Reads still to be lost (frame drop) or spent (spikes).
    left: f64,
    /// The probe reading it froze (probe-stuck).
    frozen: Option<ringcenter_hal::ProbeReading>,
}

/// Cycle time `t` has reached `at` (to a nanosecond: the plant's clock is a sum of steps).
fn reached(t: f64, at: f64) -> bool {
    t + 1e-9 >= at
}

impl Scheduled {
    fn due(&self, t: f64) -> bool {
        reached(t, self.inj.at)
    }
    /// Active at cycle time `t` (for the kinds with a duration).
    fn active(&self, t: f64) -> bool {
        self.due(t) && !reached(t, self.inj.at + self.inj.arg)
    }
}

/// A station with scheduled faults.
#[derive(Debug, Clone)]
pub struct FaultInjector<S> {
    inner: S,
    /// Station time of cycle time 0.
    origin: f64,
    schedule: Vec<Scheduled>,
    /// Cycle time the first fault took effect, s.
    first_effect: Option<f64>,
}

impl<S: Physical> FaultInjector<S> {
    /// Wrap `inner`; its present time is cycle time 0.
    pub fn new(inner: S, injections: &[Injection]) -> Self {
        let origin = inner.time();
        let schedule = injections.iter().map(|&inj| Scheduled { inj, started: false, left: inj.arg, frozen: None }).collect();
        FaultInjector { inner, origin, schedule, first_effect: None }
    }

    pub fn inner(&self) -> &S {
        &self.inner
    }
    /// The station itself, past every fault of the link and the sensors (the mechanical ones
    /// it suffers stay).
    pub fn inner_mut(&mut self) -> &mut S {
        &mut self.inner
    }
    pub fn into_inner(self) -> S {
        self.inner
    }
    pub fn injections(&self) -> Vec<Injection> {
        self.schedule.iter().map(|s| s.inj).collect()
    }
    /// Cycle time at which the first scheduled fault took effect, s.
    pub fn first_effect(&self) -> Option<f64> {
        self.first_effect
    }

    fn now(&self) -> f64 {
        self.inner.time() - self.origin
    }

    fn mark(&mut self, t: f64) {
        if self.first_effect.is_none() {
            self.first_effect = Some(t);
        }
    }

    /// A duration fault of `kind` is active now.
    fn active(&self, kind: FaultKind) -> bool {
        let t = self.now();
        self.schedule.iter().any(|s| s.inj.kind == kind && s.active(t))
    }

    /// Start and end the physical faults due by cycle time `t`.
    fn apply_physical(&mut self, t: f64) {
        for i in 0..self.schedule.len() {
            let s = self.schedule[i];
            let due = s.due(t);
            match s.inj.kind {
                FaultKind::SpindleStall if due => {
                    let on = s.active(t);
                    if on && !s.started {
                        self.schedule[i].started = true;
                        self.inner.jam_spindle(true);
                        self.mark(s.inj.at);
                    } else if !on && s.started {
                        self.inner.jam_spindle(false);
                    }
                }
                FaultKind::SlideFollowingError if due && !s.started => {
                    self.schedule[i].started = true;
                    self.inner.hold_slide_back(s.inj.arg * 1e-3);
                    self.mark(s.inj.at);
                }
                FaultKind::PartKnock if due && !s.started => {
                    self.schedule[i].started = true;
                    let c = self.inner.part_centre();
                    let d = c[0].hypot(c[1]);
                    let dir = if d > 0.0 { [c[0] / d, c[1] / d] } else { [1.0, 0.0] };
                    let v = s.inj.arg * 1e-3;
                    self.inner.knock_part([v * dir[0], v * dir[1]]);
                    self.mark(s.inj.at);
                }
                _ => {}
            }
        }
    }
}

impl<S: Physical> Station for FaultInjector<S> {
    fn info(&self) -> &StationInfo {
        self.inner.info()
    }
    fn lifecycle(&self) -> Lifecycle {
        self.inner.lifecycle()
    }
    fn configure(&mut self) -> Result<(), HalError> {
        self.inner.configure()
    }
    fn activate(&mut self) -> Result<(), HalError> {
        self.inner.activate()
    }
    fn deactivate(&mut self) -> Result<(), HalError> {
        self.inner.deactivate()
    }
    fn reset_fault(&mut self) -> Result<(), HalError> {
        self.inner.reset_fault()
    }

    fn read(&mut self) -> Result<Feedback, HalError> {
        let t = self.now();
        if self.active(FaultKind::CommLoss) {
            self.mark(t);
            return Err(HalError::Communication("no answer from the station".into()));
        }
        if let Some(i) = self.schedule.iter().position(|s| s.inj.kind == FaultKind::FrameDrop && s.due(t) && s.left > 0.0) {
            self.schedule[i].left -= 1.0;
            self.mark(t);
            return Err(HalError::Communication("feedback frame lost".into()));
        }
        let mut fb = self.inner.read()?;
        let info = self.inner.info().clone();
        let mut touched = false;
        for s in self.schedule.iter_mut() {
            if !s.due(t) {
                continue;
            }
            let active = s.active(t);
            match s.inj.kind {
                FaultKind::ProbeStuck if active => {
                    // The gauge's channel freezes; the lift-off's own switch goes on reporting.
                    fb.probe = ringcenter_hal::ProbeReading { lifted: fb.probe.lifted, ..*s.frozen.get_or_insert(fb.probe) };
                    touched = true;
                }
                FaultKind::ProbeOverRange if active => {
                    fb.probe = ringcenter_hal::ProbeReading {
                        counts: (info.probe_stroke / info.probe_m_per_count).round() as i64,
                        over_range: true,
                        bottomed_out: false,
                        lifted: fb.probe.lifted,
                    };
                    touched = true;
                }
                FaultKind::ProbeDead if active => {
                    fb.probe = ringcenter_hal::ProbeReading { counts: 0, over_range: false, bottomed_out: false, lifted: fb.probe.lifted };
                    touched = true;
                }
                FaultKind::ForceDead if active => {
                    fb.force_volts = 0.0;
                    fb.force_peak_volts = 0.0;
                    touched = true;
                }
                FaultKind::ProbeSpike if !s.started => {
                    s.started = true;
                    fb.probe.counts += (s.inj.arg * 1e-3 / info.probe_m_per_count).round() as i64;
                    touched = true;
                }
                FaultKind::ForceSpike if !s.started => {
                    s.started = true;
                    fb.force_volts = s.inj.arg * info.force_v_per_n;
                    fb.force_peak_volts = fb.force_peak_volts.max(fb.force_volts);
                    touched = true;
                }
                FaultKind::EncoderJump => {
                    fb.spindle_counts += s.inj.arg as i64;
                    touched = true;
                }
                _ => {}
            }
        }
        if touched {
            self.mark(t);
        }
        Ok(fb)
    }

    fn command(&mut self, cmd: Command) -> Result<(), HalError> {
        if self.active(FaultKind::CommLoss) {
            return Err(HalError::Communication(format!("{} did not reach the station", cmd.name())));
        }
        if cmd != Command::EStop && self.active(FaultKind::CommandsIgnored) {
            // Accepted, then not followed: the drive answers as if all were well.
            let t = self.now();
            self.mark(t);
            return if self.inner.lifecycle() == Lifecycle::Active { self.inner.info().check(&cmd) } else { self.inner.command(cmd) };
        }
        self.inner.command(cmd)
    }

    fn heartbeat(&mut self) -> Result<(), HalError> {
        if self.active(FaultKind::CommLoss) {
            return Err(HalError::Communication("heartbeat did not reach the station".into()));
        }
        self.inner.heartbeat()
    }
}

impl<S: Physical> VirtualTime for FaultInjector<S> {
    fn time(&self) -> f64 {
        self.inner.time()
    }
    fn advance_to(&mut self, t: f64) -> Result<(), HalError> {
        // Physical faults start at their time to within one servo step of the board (the
        // advance is split there).
        let target = t - self.origin;
        let mut next: Vec<f64> =
            self.schedule.iter().flat_map(|s| [s.inj.at, s.inj.at + s.inj.arg]).filter(|&x| x.is_finite() && x > self.now() && x < target).collect();
        next.sort_by(f64::total_cmp);
        for x in next {
            self.inner.advance_to(self.origin + x)?;
            self.apply_physical(x);
        }
        // A fault due at the tick itself (its time within round-off of it) starts there: after
        // the plant has reached it, not over the period before.
        self.inner.advance_to(t)?;
        self.apply_physical(target);
        Ok(())
    }
    fn compute_cost(&mut self, t: f64) -> f64 {
        let mut cost = self.inner.compute_cost(t);
        for i in 0..self.schedule.len() {
            let s = self.schedule[i];
            if s.inj.kind == FaultKind::PlanningOverrun && !s.started && s.due(t) {
                self.schedule[i].started = true;
                self.mark(t);
                cost += s.inj.arg * 1e-3;
            }
        }
        cost
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_kind_time_and_arg_with_clear_errors() {
        let i: Injection = "frame-drop@2.5:3".parse().unwrap();
        assert_eq!((i.kind, i.at, i.arg), (FaultKind::FrameDrop, 2.5, 3.0));
        let i: Injection = "comm-loss@1".parse().unwrap();
        assert!(i.arg.is_infinite());
        let e = "probe-melt@1".parse::<Injection>().unwrap_err();
        assert!(e.contains("probe-melt") && e.contains("comm-loss") && e.contains("planning-overrun"), "{e}");
        let e = "frame-drop@soon".parse::<Injection>().unwrap_err();
        assert!(e.contains("soon"), "{e}");
        let e = "frame-drop@1:1.5".parse::<Injection>().unwrap_err();
        assert!(e.contains("1.5") && e.contains("whole"), "{e}");
        let e = "force-spike@1:nan".parse::<Injection>().unwrap_err();
        assert!(e.contains("nan"), "{e}");
        assert!("frame-drop@-1".parse::<Injection>().is_err());
        assert!("frame-drop@1e9".parse::<Injection>().is_err());
        assert!("encoder-jump@1:0".parse::<Injection>().is_err());
        assert!("frame-drop".parse::<Injection>().unwrap_err().contains("'@'"));
        // Display round-trips.
        let i: Injection = "force-spike@1.25:1000".parse().unwrap();
        assert_eq!(i.to_string().parse::<Injection>().unwrap(), i);
    }

    fn station() -> SimStation {
        let st = ringcenter_presets::load_station("thesis-prototype").unwrap();
        let part = ringcenter_presets::load_part("thesis-part-1").unwrap();
        SimStation::new(&st, &part, &crate::SimOptions { part_centre: [2e-3, 0.0], ..Default::default() })
    }

    fn active(injections: &[&str]) -> FaultInjector<SimStation> {
        let inj: Vec<Injection> = injections.iter().map(|s| s.parse().unwrap()).collect();
        let mut f = FaultInjector::new(station(), &inj);
        f.configure().unwrap();
        f.activate().unwrap();
        f
    }

    /// Advance in 10 ms ticks with a heartbeat each, to cycle time `t`.
    fn run_to(f: &mut FaultInjector<SimStation>, t: f64) {
        let mut k = (f.time() / 0.01).round() as i64;
        while f.time() < t - 1e-9 {
            k += 1;
            f.advance_to((k as f64 * 0.01).min(t)).unwrap();
            let _ = f.heartbeat();
        }
    }

    #[test]
    fn comm_loss_trips_the_drives_watchdog() {
        let mut f = active(&["comm-loss@0.5"]);
        f.command(Command::SpindleSpeed { speed: 6.0, accel: 6.0 }).unwrap();
        f.command(Command::SlideVelocity { velocity: -0.05, accel: 2.56 }).unwrap();
        run_to(&mut f, 0.5);
        assert!(f.read().is_err() && f.command(Command::SlideStop { decel: 2.56 }).is_err());
        run_to(&mut f, 0.52);
        assert_eq!(f.inner().lifecycle(), Lifecycle::Active, "20 ms without a beat is inside the 30 ms watchdog");
        run_to(&mut f, 0.55);
        assert_eq!(f.inner().lifecycle(), Lifecycle::Fault, "the drives stopped themselves");
        run_to(&mut f, 3.0);
        let o = f.inner().oracle();
        assert!(o.slide_velocity.abs() < 1e-4 && o.spindle_speed.abs() < 1e-9, "{o:?}");
        assert!((f.first_effect().unwrap() - 0.5).abs() < 1e-9);
    }

    #[test]
    fn frame_drop_loses_that_many_reads() {
        let mut f = active(&["frame-drop@0.1:2"]);
        run_to(&mut f, 0.1);
        assert!(f.read().is_err());
        assert!(f.read().is_err());
        assert!(f.read().is_ok());
    }

    #[test]
    fn commands_ignored_are_accepted_and_not_followed() {
        let mut f = active(&["commands-ignored@0"]);
        f.command(Command::SlideVelocity { velocity: -0.05, accel: 2.56 }).unwrap();
        assert!(f.command(Command::SlideVelocity { velocity: -9.0, accel: 2.56 }).is_err(), "limits are still checked");
        let before = f.inner().oracle().slide_position;
        run_to(&mut f, 0.5);
        assert!((f.inner().oracle().slide_position - before).abs() < 1e-9);
        f.command(Command::EStop).unwrap();
        assert_eq!(f.lifecycle(), Lifecycle::Fault, "the E-stop circuit still works");
    }

    #[test]
    fn sensor_faults_change_the_readings() {
        let mut f = active(&["force-spike@0.2:1000", "encoder-jump@0.3:400", "probe-dead@0.4:0.1", "force-dead@0.6", "probe-over-range@0.7"]);
        run_to(&mut f, 0.2);
        let info = f.info().clone();
        assert!((info.force(f.read().unwrap().force_volts) - 1000.0).abs() < 1.0);
        assert!(info.force(f.read().unwrap().force_volts).abs() < 1.0, "one tick only");
        let c0 = f.read().unwrap().spindle_counts;
        run_to(&mut f, 0.3);
        assert_eq!(f.read().unwrap().spindle_counts, c0 + 400);
        run_to(&mut f, 0.4);
        assert_eq!(f.read().unwrap().probe.counts, 0);
        run_to(&mut f, 0.55);
        assert!(f.read().unwrap().probe.counts > 0, "ended after its 0.1 s");
        run_to(&mut f, 0.6);
        assert!((0..5).all(|_| f.read().unwrap().force_volts == 0.0));
        run_to(&mut f, 0.7);
        let p = f.read().unwrap().probe;
        assert!(p.over_range && !p.bottomed_out);
    }

    #[test]
    fn physical_faults_move_the_truth() {
        let mut f = active(&["spindle-stall@0.5", "slide-following-error@0.5:1", "part-knock@0.7:20"]);
        f.command(Command::SpindleSpeed { speed: 6.0, accel: 6.0 }).unwrap();
        let s0 = f.inner().oracle().slide_position;
        run_to(&mut f, 0.49);
        assert!(f.inner().oracle().spindle_speed > 2.0, "{:?}", f.inner().oracle());
        run_to(&mut f, 0.69);
        let o = f.inner().oracle();
        assert_eq!(o.spindle_speed, 0.0, "jammed");
        assert!((o.slide_position - s0 - 1e-3).abs() < 2e-5, "held back 1 mm: {} m", o.slide_position - s0);
        run_to(&mut f, 0.71);
        assert!(f.inner().oracle().part_velocity[0].hypot(f.inner().oracle().part_velocity[1]) > 1e-3, "knocked");
    }

    /// The twin's bound (issue 12): thesis part 4 under a slide that drives on into it deaf (in
    /// velocity mode, commands ignored) on a turning table is pushed through the axis and flung
    /// off; before the bound its offset grew to 6.5e37 mm. Now the twin stops where the part
    /// leaves the table, with the reason, and its state stays finite.
    #[test]
    fn a_part_flung_off_the_table_is_a_twin_fault_not_a_number() {
        let st = ringcenter_presets::load_station("thesis-prototype").unwrap();
        let part = ringcenter_presets::load_part("thesis-part-4").unwrap();
        let sim = SimStation::new(&st, &part, &crate::SimOptions { part_centre: [14e-3, 0.0], ..Default::default() });
        let mut f = FaultInjector::new(sim, &["commands-ignored@0.01".parse().unwrap()]);
        f.configure().unwrap();
        f.activate().unwrap();
        f.command(Command::SpindleSpeed { speed: 3.36, accel: 6.0 }).unwrap();
        f.command(Command::SlideVelocity { velocity: -0.1, accel: 2.56 }).unwrap();
        let mut k = 0;
        let err = loop {
            k += 1;
            if let Err(e) = f.advance_to(k as f64 * 0.01) {
                break e;
            }
            let _ = f.heartbeat();
            let o = f.inner().oracle();
            assert!(o.part_centre.iter().chain(&o.part_velocity).all(|v| v.is_finite()), "{o:?}");
            assert!(k < 6000, "still on the table after 60 s: {o:?}");
        };
        let HalError::Fault(msg) = &err else { panic!("{err:?}") };
        assert!(msg.contains("left the table") && msg.contains("400.0 mm"), "{msg}");
        let o = f.inner().oracle();
        assert!(o.offset() < 0.41 && o.offset().is_finite(), "{} m", o.offset());
        assert!(f.advance_to(k as f64 * 0.01 + 1.0).is_err(), "the twin does not go on");
    }

    #[test]
    fn planning_overrun_costs_once() {
        let mut f = active(&["planning-overrun@0.2:80"]);
        assert_eq!(f.compute_cost(0.1), 0.0);
        assert!((f.compute_cost(0.2) - 0.08).abs() < 1e-12);
        assert_eq!(f.compute_cost(0.3), 0.0);
    }
}
