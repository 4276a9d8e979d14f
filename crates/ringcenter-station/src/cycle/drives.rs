//! What the drives were told, and whether they are at rest (issue 12). The cycle's
//! plausibility checks compare the encoders with where the commands put the axes, so every
//! command the cycle sends passes a [`Tap`] that hands it to a [`Shadow`] of the drives: the
//! motion board's own reference generator (`ringcenter_core::motion`, the one the board runs)
//! and the spindle's speed ramp (the drive ramps at the commanded rate). [`Standstill`] is the
//! measured rest the cycle waits for before it ends.

use ringcenter_core::motion::ReferenceGenerator;
use ringcenter_hal::{Command, Feedback, HalError, Lifecycle, Station, StationInfo};

/// The station as the cycle's tasks see it: every command that is accepted is kept, for the
/// shadow of the drives.
pub(super) struct Tap<'a> {
    inner: &'a mut dyn Station,
    pub sent: Sent,
}

/// The commands a task sent, for the shadow: each command but a stream as it was, a stream's
/// samples in one buffer (kept between ticks, so copying them allocates nothing once it has
/// held the longest stream).
#[derive(Debug, Default)]
pub(super) struct Sent {
    pub commands: Vec<Accepted>,
    pub samples: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub(super) enum Accepted {
    Command(Command),
    /// A `SlideStream` whose samples are `samples[from..to]`.
    Stream {
        from: usize,
        to: usize,
    },
}

impl Sent {
    /// Room for this many commands and stream samples.
    pub fn with_capacity(commands: usize, samples: usize) -> Sent {
        Sent { commands: Vec::with_capacity(commands), samples: Vec::with_capacity(samples) }
    }
}

impl<'a> Tap<'a> {
    /// `sent` is a buffer to reuse (emptied first).
    pub fn new(inner: &'a mut dyn Station, mut sent: Sent) -> Self {
        sent.commands.clear();
        sent.samples.clear();
        Tap { inner, sent }
    }
}

impl Station for Tap<'_> {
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
        self.inner.read()
    }
    fn command(&mut self, cmd: Command) -> Result<(), HalError> {
        let kept = match &cmd {
            Command::SlideStream { velocities } => {
                let from = self.sent.samples.len();
                self.sent.samples.extend_from_slice(velocities);
                Accepted::Stream { from, to: self.sent.samples.len() }
            }
            other => Accepted::Command(other.clone()),
        };
        if let Err(e) = self.inner.command(cmd) {
            if let Accepted::Stream { from, .. } = kept {
                self.sent.samples.truncate(from);
            }
            return Err(e);
        }
        self.sent.commands.push(kept);
        Ok(())
    }
    fn heartbeat(&mut self) -> Result<(), HalError> {
        self.inner.heartbeat()
    }
}

/// The spindle drive's speed loop as commanded: it ramps at the commanded acceleration toward
/// the set point (the same law as the twin's and a real drive's profile generator).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpindleRamp {
    /// rad (unwrapped), rad/s, rad/s, rad/s^2.
    pub angle: f64,
    pub speed: f64,
    pub target: f64,
    pub accel: f64,
}

impl SpindleRamp {
    pub fn advance(&mut self, dt: f64) {
        let dv = self.target - self.speed;
        if dv == 0.0 || self.accel <= 0.0 {
            self.angle += self.speed * dt;
            return;
        }
        let a = self.accel.copysign(dv);
        let reach = dv.abs() / self.accel;
        if dt <= reach {
            self.angle += self.speed * dt + 0.5 * a * dt * dt;
            self.speed += a * dt;
        } else {
            self.angle += self.speed * reach + 0.5 * a * reach * reach + self.target * (dt - reach);
            self.speed = self.target;
        }
    }
}

/// Where the commands put the axes.
#[derive(Debug, Clone, PartialEq)]
pub struct Shadow {
    /// The motion board's reference, world x of the pusher face, m.
    pub slide: ReferenceGenerator,
    pub spindle: SpindleRamp,
    /// An E-stop was commanded: the drives brake at rates the controller does not know, then
    /// power off; nothing is shadowed after it.
    pub estopped: bool,
    /// The probe's lift-off as last commanded (up?) and when, s.
    pub lift: (bool, f64),
    /// Cycle time the shadow is at, s (NaN: not started).
    pub time: f64,
}

impl Default for Shadow {
    fn default() -> Self {
        Shadow { slide: ReferenceGenerator::new(0.0), spindle: SpindleRamp::default(), estopped: false, lift: (false, 0.0), time: f64::NAN }
    }
}

impl Shadow {
    /// Start from the first reading: the board's reference starts at the carriage's position
    /// on activation, the spindle at rest.
    pub fn start(&mut self, t: f64, slide: f64, spindle_angle: f64) {
        self.slide.reset(slide);
        self.spindle = SpindleRamp { angle: spindle_angle, ..SpindleRamp::default() };
        self.time = t;
    }

    pub fn started(&self) -> bool {
        !self.time.is_nan()
    }

    /// Advance to cycle time `t` under the commands in force.
    pub fn advance_to(&mut self, t: f64) {
        let dt = t - self.time;
        if dt > 0.0 {
            self.slide.step(dt);
            self.spindle.advance(dt);
            self.time = t;
        }
    }

    /// A `SlideStream` of these samples the station accepted.
    pub fn streamed(&mut self, samples: &[f64], info: &StationInfo) {
        self.slide.stream(samples, info.stream_period);
    }

    /// A command the station accepted.
    pub fn commanded(&mut self, cmd: &Command, info: &StationInfo) {
        match cmd {
            Command::SpindleSpeed { speed, accel } => {
                self.spindle.target = *speed;
                self.spindle.accel = *accel;
            }
            Command::SlideVelocity { velocity, accel } => self.slide.set_velocity(*velocity, *accel),
            Command::SlideMove { target, velocity, accel } => self.slide.move_to(*target, *velocity, *accel),
            Command::SlideStream { velocities } => self.streamed(velocities, info),
            Command::SlideStop { decel } => self.slide.stop(*decel, false),
            Command::EStop => {
                self.estopped = true;
                self.spindle.target = 0.0;
                self.spindle.accel = info.spindle_max_accel;
            }
            Command::ProbeLift { lifted } => self.lift = (*lifted, self.time),
        }
    }
}

/// Measured rest: the cycle ends only once both axes stand still by their encoders, not on one
/// unchanged count (at a 1 kHz servo rate one unchanged count let a cycle end with the spindle
/// at 14.6 rpm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Standstill {
    since: f64,
    spindle_counts: i64,
    slide: f64,
}

impl Default for Standstill {
    fn default() -> Self {
        Standstill { since: f64::NAN, spindle_counts: 0, slide: 0.0 }
    }
}

impl Standstill {
    /// How long both axes must rest, s.
    pub const DWELL: f64 = 0.25;
    /// The slide rests while it stays within this of where its rest began, m: 0.1 mm/s over the
    /// dwell (the runner's at-rest speed, a tenth of the slowest push).
    pub const SLIDE_BAND: f64 = 1e-4 * Self::DWELL;
    /// The spindle rests while its encoder moves by at most this many counts: on the thesis's
    /// 4000-count encoder one count in the dwell is 0.006 rad/s (0.06 rpm).
    pub const SPINDLE_COUNTS: i64 = 1;

    /// One reading at cycle time `t`: spindle counts and slide position, m.
    pub fn observe(&mut self, t: f64, spindle_counts: i64, slide: f64) {
        let moved = (spindle_counts - self.spindle_counts).abs() > Self::SPINDLE_COUNTS || (slide - self.slide).abs() > Self::SLIDE_BAND;
        if self.since.is_nan() || moved {
            self.since = t;
            self.spindle_counts = spindle_counts;
            self.slide = slide;
        }
    }

    /// Both axes have rested for the dwell by cycle time `t`.
    pub fn at_rest(&self, t: f64) -> bool {
        t - self.since >= Self::DWELL - 1e-9
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ringcenter_hal::mock::MockStation;

    #[test]
    fn the_shadow_follows_the_commands_as_the_board_does() {
        let info = MockStation::thesis_info();
        let mut s = Shadow::default();
        s.start(0.0, 0.3, 0.0);
        s.commanded(&Command::SlideVelocity { velocity: -0.05, accel: 2.56 }, &info);
        s.commanded(&Command::SpindleSpeed { speed: 2.0, accel: 4.0 }, &info);
        s.advance_to(1.0);
        // 0.05 / 2.56 s of ramp, then 0.05 m/s; the spindle ramps 0.5 s then turns at 2 rad/s.
        let ramp = 0.05 / 2.56;
        assert!((s.slide.position() - (0.3 - 0.05 * (1.0 - ramp / 2.0))).abs() < 1e-12, "{}", s.slide.position());
        assert!((s.spindle.angle - (0.5 + 2.0 * 0.5)).abs() < 1e-12, "{}", s.spindle.angle);
        // In steps or at once, the same.
        let mut a = SpindleRamp { target: 3.0, accel: 2.0, ..SpindleRamp::default() };
        let mut b = a;
        for _ in 0..100 {
            a.advance(0.02);
        }
        b.advance(2.0);
        assert!((a.angle - b.angle).abs() < 1e-9 && a.speed == b.speed);
    }

    #[test]
    fn the_tap_keeps_what_the_station_accepted() {
        let mut m = MockStation::new(MockStation::thesis_info(), 0.2);
        m.configure().unwrap();
        m.activate().unwrap();
        let mut old = Sent::with_capacity(4, 16);
        old.commands.push(Accepted::Command(Command::EStop));
        old.samples.push(1.0);
        let mut tap = Tap::new(&mut m, old);
        assert!(tap.sent.commands.is_empty() && tap.sent.samples.is_empty(), "the buffer starts empty");
        tap.command(Command::SpindleSpeed { speed: 1.0, accel: 1.0 }).unwrap();
        assert!(tap.command(Command::SpindleSpeed { speed: 1e9, accel: 1.0 }).is_err());
        tap.command(Command::SlideStream { velocities: vec![-1e-3, -2e-3, 0.0] }).unwrap();
        assert_eq!(tap.sent.commands, vec![Accepted::Command(Command::SpindleSpeed { speed: 1.0, accel: 1.0 }), Accepted::Stream { from: 0, to: 3 }]);
        assert_eq!(tap.sent.samples, vec![-1e-3, -2e-3, 0.0]);
    }

    #[test]
    fn standstill_needs_the_dwell_with_both_axes_still() {
        let mut s = Standstill::default();
        // The spindle creeps one count per 0.1 s: two counts in the dwell is motion.
        for k in 0..10 {
            s.observe(k as f64 * 0.05, k / 2, 0.1);
        }
        assert!(!s.at_rest(0.45));
        // Then still: at rest a dwell later, not before.
        for k in 10..30 {
            s.observe(k as f64 * 0.05, 5, 0.1 + 1e-6);
        }
        assert!(s.at_rest(1.45));
        let mut s = Standstill::default();
        s.observe(0.0, 0, 0.1);
        s.observe(0.2, 0, 0.1);
        assert!(!s.at_rest(0.2));
        s.observe(0.25, 0, 0.1 + 2.0 * Standstill::SLIDE_BAND);
        assert!(!s.at_rest(0.3), "the slide moved");
        // One count of 4000 in the dwell: below the runner's 0.01 rad/s rest speed.
        assert!(Standstill::SPINDLE_COUNTS as f64 * std::f64::consts::TAU / 4000.0 / Standstill::DWELL < 0.01);
    }
}
