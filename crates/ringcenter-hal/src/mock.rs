//! A mock station that mirrors commands back as feedback, without physics (ros2_control's
//! mock hardware; LinuxCNC's loop-back configurations). The slide follows its motion-board
//! reference exactly, the spindle follows its speed ramp, and the probe and force sensor read
//! whatever the test sets. For testing code paths: lifecycle, limits, sequencing.

use crate::{Command, Feedback, HalError, Lifecycle, ProbeReading, Station, StationInfo, VirtualTime, Watchdog};
use ringcenter_core::motion::ReferenceGenerator;

/// Commands mirrored back; probe and force set by the test.
#[derive(Debug, Clone)]
pub struct MockStation {
    info: StationInfo,
    state: Lifecycle,
    time: f64,
    spindle_angle: f64,
    spindle_speed: f64,
    spindle_target: f64,
    spindle_accel: f64,
    slide: ReferenceGenerator,
    estop: bool,
    watchdog: Watchdog,
    /// What the probe reads; set by the test.
    pub probe: ProbeReading,
    /// What the force sensor reads, V; set by the test.
    pub force_volts: f64,
    /// Every accepted command with the time it arrived.
    pub log: Vec<(f64, Command)>,
}

impl MockStation {
    pub fn new(info: StationInfo, slide_position: f64) -> Self {
        MockStation {
            watchdog: Watchdog::new(info.watchdog_timeout),
            info,
            state: Lifecycle::Unconfigured,
            time: 0.0,
            spindle_angle: 0.0,
            spindle_speed: 0.0,
            spindle_target: 0.0,
            spindle_accel: 1.0,
            slide: ReferenceGenerator::new(slide_position),
            estop: false,
            probe: ProbeReading::default(),
            force_volts: 0.0,
            log: Vec::new(),
        }
    }

    /// The thesis prototype's resolutions and limits, for tests.
    pub fn thesis_info() -> StationInfo {
        StationInfo {
            spindle_counts_per_rev: 4000,
            spindle_max_speed: 60.0 * std::f64::consts::TAU / 60.0,
            spindle_max_accel: 60.0 * std::f64::consts::TAU / 60.0,
            slide_m_per_count: 20e-9,
            slide_min_position: 0.0,
            slide_max_position: 0.4,
            slide_max_velocity: 0.12,
            slide_max_accel: 2.56,
            stream_period: 1e-3,
            probe_m_per_count: 50e-9,
            probe_stroke: 0.025,
            probe_lift_time: Some(0.05),
            force_v_per_n: 0.0112,
            force_range_n: 7446.0,
            watchdog_timeout: 0.03,
        }
    }

    pub fn slide_position(&self) -> f64 {
        self.slide.position()
    }
    pub fn spindle_speed(&self) -> f64 {
        self.spindle_speed
    }
}

impl Station for MockStation {
    fn info(&self) -> &StationInfo {
        &self.info
    }
    fn lifecycle(&self) -> Lifecycle {
        self.state
    }
    fn configure(&mut self) -> Result<(), HalError> {
        self.state = self.state.after("configure")?;
        Ok(())
    }
    fn activate(&mut self) -> Result<(), HalError> {
        self.state = self.state.after("activate")?;
        self.slide = ReferenceGenerator::new(self.slide.position());
        self.watchdog.arm(self.time);
        Ok(())
    }
    fn deactivate(&mut self) -> Result<(), HalError> {
        self.state = self.state.after("deactivate")?;
        self.watchdog.disarm();
        self.slide.stop(self.info.slide_max_accel, true);
        self.spindle_target = 0.0;
        Ok(())
    }
    fn reset_fault(&mut self) -> Result<(), HalError> {
        self.state = self.state.after("reset_fault")?;
        self.estop = false;
        self.watchdog.clear();
        Ok(())
    }
    fn read(&mut self) -> Result<Feedback, HalError> {
        let cpr = self.info.spindle_counts_per_rev as f64;
        Ok(Feedback {
            spindle_counts: (self.spindle_angle / std::f64::consts::TAU * cpr).floor() as i64,
            slide_counts: (self.slide.position() / self.info.slide_m_per_count).round() as i64,
            probe: self.probe,
            force_volts: self.force_volts,
            force_peak_volts: self.force_volts,
            slide_mode: self.slide.mode().into(),
            slide_motion_done: self.slide.motion_done(),
            stream_queued: self.slide.queued(),
            estop: self.estop,
            watchdog: self.watchdog.tripped(),
        })
    }
    fn command(&mut self, cmd: Command) -> Result<(), HalError> {
        if cmd == Command::EStop {
            self.estop = true;
            self.emergency_stop();
            self.log.push((self.time, cmd));
            return Ok(());
        }
        if self.state != Lifecycle::Active {
            return Err(HalError::WrongState { action: cmd.name(), state: self.state });
        }
        self.info.check(&cmd)?;
        match &cmd {
            Command::SpindleSpeed { speed, accel } => {
                self.spindle_target = *speed;
                self.spindle_accel = *accel;
            }
            Command::SlideVelocity { velocity, accel } => self.slide.set_velocity(*velocity, *accel),
            Command::SlideMove { target, velocity, accel } => self.slide.move_to(*target, *velocity, *accel),
            Command::SlideStream { velocities } => self.slide.stream(velocities, self.info.stream_period),
            Command::SlideStop { decel } => self.slide.stop(*decel, false),
            Command::EStop => unreachable!("handled above"),
            // The mirrored reading says whether the plunger is held up.
            Command::ProbeLift { lifted } => self.probe.lifted = *lifted,
        }
        self.log.push((self.time, cmd));
        Ok(())
    }
    fn heartbeat(&mut self) -> Result<(), HalError> {
        self.watchdog.beat(self.time);
        Ok(())
    }
}

impl MockStation {
    /// The drives' own emergency reaction (an E-stop command or the watchdog): slide stopped
    /// at ten times its acceleration limit then disabled, spindle braked at its limit.
    fn emergency_stop(&mut self) {
        self.state = Lifecycle::Fault;
        self.watchdog.disarm();
        self.slide.stop(self.info.slide_max_accel * 10.0, true);
        self.spindle_target = 0.0;
        self.spindle_accel = self.info.spindle_max_accel;
    }
}

impl VirtualTime for MockStation {
    fn time(&self) -> f64 {
        self.time
    }
    fn advance_to(&mut self, t: f64) -> Result<(), HalError> {
        if !(t >= self.time) {
            return Err(HalError::TimeBackwards { now: self.time, requested: t });
        }
        // The watchdog is checked at the step's start, as a drive checks it every cycle:
        // a gap longer than the timeout trips it before the plant moves on.
        if self.watchdog.expired(t) {
            self.emergency_stop();
        }
        let dt = t - self.time;
        // Spindle: constant acceleration toward the set point, angle integrated exactly.
        let dv = self.spindle_target - self.spindle_speed;
        let reach = dv.abs() / self.spindle_accel;
        let a = self.spindle_accel.copysign(dv);
        if reach >= dt {
            self.spindle_angle += self.spindle_speed * dt + 0.5 * a * dt * dt;
            self.spindle_speed += a * dt;
        } else {
            self.spindle_angle += self.spindle_speed * reach + 0.5 * a * reach * reach + self.spindle_target * (dt - reach);
            self.spindle_speed = self.spindle_target;
        }
        self.slide.step(dt);
        self.time = t;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn active() -> MockStation {
        let mut m = MockStation::new(MockStation::thesis_info(), 0.2);
        m.configure().unwrap();
        m.activate().unwrap();
        m
    }

    #[test]
    fn commands_are_mirrored_back() {
        let mut m = active();
        m.command(Command::SlideMove { target: 0.19, velocity: 0.05, accel: 2.56 }).unwrap();
        m.command(Command::SpindleSpeed { speed: 2.0, accel: 4.0 }).unwrap();
        // In 10 ms ticks with a heartbeat each, as an executor runs it.
        for k in 1..=100 {
            m.advance_to(k as f64 * 0.01).unwrap();
            m.heartbeat().unwrap();
        }
        let f = m.read().unwrap();
        assert_eq!(f.slide_counts, (0.19f64 / 20e-9).round() as i64);
        assert!(f.slide_motion_done);
        // 0.5 s ramp then 0.5 s at 2 rad/s: 0.5 + 1.0 rad.
        assert_eq!(f.spindle_counts, (1.5 / std::f64::consts::TAU * 4000.0f64).floor() as i64);
    }

    #[test]
    fn out_of_limit_commands_are_refused_not_clamped() {
        let mut m = active();
        let e = m.command(Command::SlideVelocity { velocity: -0.2, accel: 1.0 }).unwrap_err();
        assert!(matches!(e, HalError::OutOfLimits { quantity: "velocity", .. }), "{e}");
        let e = m.command(Command::SlideMove { target: 0.5, velocity: 0.1, accel: 1.0 }).unwrap_err();
        assert!(matches!(e, HalError::OutOfLimits { quantity: "target", .. }), "{e}");
        let e = m.command(Command::SpindleSpeed { speed: f64::NAN, accel: 1.0 }).unwrap_err();
        assert!(matches!(e, HalError::NonFinite { .. }), "{e}");
        let e = m.command(Command::SlideStream { velocities: vec![0.0, 0.1] }).unwrap_err();
        assert!(matches!(e, HalError::OutOfLimits { .. }), "{e}");
        assert!(m.log.is_empty());
    }

    #[test]
    fn lifecycle_guards_commands() {
        let mut m = MockStation::new(MockStation::thesis_info(), 0.2);
        assert!(m.command(Command::SlideStop { decel: 1.0 }).is_err());
        m.configure().unwrap();
        m.activate().unwrap();
        m.command(Command::EStop).unwrap();
        assert_eq!(m.lifecycle(), Lifecycle::Fault);
        assert!(m.command(Command::SlideVelocity { velocity: 0.01, accel: 1.0 }).is_err());
        m.reset_fault().unwrap();
        assert_eq!(m.lifecycle(), Lifecycle::Inactive);
    }

    #[test]
    fn a_missed_heartbeat_stops_the_drives() {
        let mut m = active();
        m.command(Command::SlideVelocity { velocity: -0.05, accel: 2.56 }).unwrap();
        m.command(Command::SpindleSpeed { speed: 2.0, accel: 4.0 }).unwrap();
        for k in 1..=100 {
            m.advance_to(k as f64 * 0.01).unwrap();
            m.heartbeat().unwrap();
        }
        assert_eq!(m.lifecycle(), Lifecycle::Active, "beating every 10 ms keeps a 30 ms watchdog quiet");
        assert!(!m.read().unwrap().watchdog);
        // The controller stops beating: 40 ms later the drives have stopped themselves.
        m.advance_to(1.04).unwrap();
        let f = m.read().unwrap();
        assert!(f.watchdog && !f.estop, "{f:?}");
        assert_eq!(m.lifecycle(), Lifecycle::Fault);
        assert!(m.command(Command::SlideVelocity { velocity: 0.01, accel: 1.0 }).is_err(), "no commands until reset");
        m.advance_to(3.0).unwrap();
        assert_eq!(m.spindle_speed(), 0.0);
        assert_eq!(m.read().unwrap().slide_mode, crate::SlideMode::Disabled);
        m.reset_fault().unwrap();
        assert!(!m.read().unwrap().watchdog);
    }
}
