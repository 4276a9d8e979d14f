//! Commands, feedback, lifecycle, limits and errors of the hardware interface.

use serde::Serialize;

/// Lifecycle of a station (ros2_control's managed-node states, simplified).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Lifecycle {
    Unconfigured,
    Inactive,
    Active,
    Fault,
}

/// Resolutions and limits of a station, as its hardware reports them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StationInfo {
    /// Spindle encoder counts per revolution (thesis: 4000).
    pub spindle_counts_per_rev: u32,
    /// Largest spindle speed the drive accepts, rad/s.
    pub spindle_max_speed: f64,
    /// Largest spindle acceleration the drive accepts, rad/s^2.
    pub spindle_max_accel: f64,
    /// Slide encoder resolution, m per count (thesis: 20 nm).
    pub slide_m_per_count: f64,
    /// Slide travel: the pusher face may be commanded within [min, max], m, world x.
    pub slide_min_position: f64,
    pub slide_max_position: f64,
    /// Slide velocity limit, m/s (thesis: 120 mm/s).
    pub slide_max_velocity: f64,
    /// Slide acceleration / deceleration limit, m/s^2 (thesis: 2560 mm/s^2).
    pub slide_max_accel: f64,
    /// Sample period of streamed velocity profiles, s.
    pub stream_period: f64,
    /// Probe resolution, m per count (thesis: 50 nm).
    pub probe_m_per_count: f64,
    /// Probe plunger stroke, m (thesis: 25 mm).
    pub probe_stroke: f64,
    /// Time the probe's lift-off takes to pull the plunger clear or let it down, s; None: the
    /// probe has no lift-off (`Command::ProbeLift` is refused).
    pub probe_lift_time: Option<f64>,
    /// Force sensor sensitivity, V per N (thesis: 11.2 mV/N).
    pub force_v_per_n: f64,
    /// Force sensor range, N (thesis: 7446 N).
    pub force_range_n: f64,
    /// Watchdog time of the drives, s: a drive that gets no [`crate::Station::heartbeat`] for
    /// longer than this stops itself (slide at the E-stop deceleration, then disabled; spindle
    /// braked at its limit) and the station enters `Lifecycle::Fault` with
    /// [`Feedback::watchdog`] set. The controller must beat at least this often.
    pub watchdog_timeout: f64,
}

/// One probe sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct ProbeReading {
    /// Plunger extension beyond its bottomed-out position, counts. It grows as the tip moves
    /// out toward the spindle axis; it shrinks as the part pushes the plunger in.
    pub counts: i64,
    /// The plunger is at full extension: nothing touches it, or the surface is beyond reach.
    pub over_range: bool,
    /// The plunger is pushed fully in.
    pub bottomed_out: bool,
    /// The lift-off holds the plunger retracted (or is moving it): the reading is the
    /// plunger's, not the part's.
    pub lifted: bool,
}

/// What the motion board is doing with the slide.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SlideMode {
    /// Holding its last position.
    #[default]
    Hold,
    /// Velocity mode (probe following).
    Velocity,
    /// Executing a trapezoidal move.
    Move,
    /// Playing a streamed velocity profile.
    Stream,
    /// Decelerating after a stop command.
    Stopping,
    /// Emergency stop: decelerating at the emergency rate, then disabled.
    EStop,
    /// Drive disabled.
    Disabled,
}

impl From<ringcenter_core::motion::ReferenceMode> for SlideMode {
    fn from(m: ringcenter_core::motion::ReferenceMode) -> Self {
        use ringcenter_core::motion::ReferenceMode as R;
        match m {
            R::Hold => SlideMode::Hold,
            R::Velocity => SlideMode::Velocity,
            R::Move => SlideMode::Move,
            R::Stream => SlideMode::Stream,
            R::Stopping => SlideMode::Stopping,
            R::EmergencyStop => SlideMode::EStop,
            R::Disabled => SlideMode::Disabled,
        }
    }
}

impl Lifecycle {
    /// The state a lifecycle action leads to from this one (ros2_control's transitions), or
    /// the error for an action the state does not allow. Shared by every implementation.
    pub fn after(self, action: &'static str) -> Result<Lifecycle, HalError> {
        use Lifecycle::*;
        match (action, self) {
            ("configure", Unconfigured | Inactive) => Ok(Inactive),
            ("activate", Inactive) => Ok(Active),
            ("deactivate", Active) => Ok(Inactive),
            ("reset_fault", Fault) => Ok(Inactive),
            (_, state) => Err(HalError::WrongState { action, state }),
        }
    }
}

/// All sensor values of one read.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct Feedback {
    /// Spindle encoder, counts since activation (multi-turn, counter-clockwise positive).
    pub spindle_counts: i64,
    /// Slide encoder, counts; position = counts * `slide_m_per_count` in world x.
    pub slide_counts: i64,
    pub probe: ProbeReading,
    /// Force sensor output, V (compression positive).
    pub force_volts: f64,
    /// The largest force sensor output since the previous read, V (the amplifier's peak hold;
    /// at least `force_volts`): an impact shorter than the servo period shows here.
    pub force_peak_volts: f64,
    pub slide_mode: SlideMode,
    /// The last trapezoidal move or streamed profile has finished.
    pub slide_motion_done: bool,
    /// Samples of a streamed profile not yet played.
    pub stream_queued: usize,
    /// The E-stop circuit is open.
    pub estop: bool,
    /// The drives' watchdog tripped: the heartbeat was missed for longer than
    /// `StationInfo::watchdog_timeout` and the drives stopped themselves.
    pub watchdog: bool,
}

/// A command to the station. Positions are world x of the pusher face (m); velocities m/s
/// (negative toward the spindle axis); accelerations are magnitudes, m/s^2.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "command", rename_all = "snake_case")]
pub enum Command {
    /// Spindle speed set point, rad/s (counter-clockwise positive), reached at `accel`.
    SpindleSpeed { speed: f64, accel: f64 },
    /// Slide velocity mode: ramp to `velocity` at `accel` and hold it.
    SlideVelocity { velocity: f64, accel: f64 },
    /// Trapezoidal move to `target` with plateau speed `velocity` and acceleration `accel`.
    SlideMove { target: f64, velocity: f64, accel: f64 },
    /// Append velocity samples, one per `StationInfo::stream_period`, to the profile queue.
    /// The profile starts from the slide's current velocity; the last sample should be 0.
    SlideStream { velocities: Vec<f64> },
    /// Decelerate to rest at `decel` and hold.
    SlideStop { decel: f64 },
    /// Emergency stop: slide stopped at the emergency deceleration, spindle braked at its
    /// limit, drives disabled; the station enters `Lifecycle::Fault`.
    EStop,
    /// The probe's lift-off: retract the plunger clear of the part (true) or let it back down
    /// onto it (false), taking `StationInfo::probe_lift_time`.
    ProbeLift { lifted: bool },
}

impl Command {
    /// Short name, for messages.
    pub fn name(&self) -> &'static str {
        match self {
            Command::SpindleSpeed { .. } => "spindle_speed",
            Command::SlideVelocity { .. } => "slide_velocity",
            Command::SlideMove { .. } => "slide_move",
            Command::SlideStream { .. } => "slide_stream",
            Command::SlideStop { .. } => "slide_stop",
            Command::EStop => "estop",
            Command::ProbeLift { .. } => "probe_lift",
        }
    }
}

/// Errors of the hardware interface.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HalError {
    #[error("{command}: {quantity} = {value} is outside the station's limit of {limit}")]
    OutOfLimits { command: &'static str, quantity: &'static str, value: f64, limit: f64 },
    #[error("{command}: {quantity} is not a finite number ({value})")]
    NonFinite { command: &'static str, quantity: &'static str, value: f64 },
    #[error("{action} is not possible while the station is {state:?}")]
    WrongState { action: &'static str, state: Lifecycle },
    #[error("time cannot go backwards: asked for {requested} s at {now} s")]
    TimeBackwards { now: f64, requested: f64 },
    #[error("hardware fault: {0}")]
    Fault(String),
    #[error("{command}: {detail}")]
    Unsupported { command: &'static str, detail: &'static str },
    /// The link to the station is down: the command, heartbeat or read did not get through.
    #[error("no communication with the station: {0}")]
    Communication(String),
}

impl StationInfo {
    /// Check a command against these limits; the one place limits are enforced, so the
    /// simulator, the mock and real drivers refuse exactly the same commands.
    pub fn check(&self, cmd: &Command) -> Result<(), HalError> {
        let name = cmd.name();
        let finite = |quantity: &'static str, value: f64| {
            if value.is_finite() {
                Ok(())
            } else {
                Err(HalError::NonFinite { command: name, quantity, value })
            }
        };
        let within = |quantity: &'static str, value: f64, limit: f64| {
            finite(quantity, value)?;
            if value.abs() <= limit * (1.0 + 1e-12) {
                Ok(())
            } else {
                Err(HalError::OutOfLimits { command: name, quantity, value, limit })
            }
        };
        let positive = |quantity: &'static str, value: f64, limit: f64| {
            within(quantity, value, limit)?;
            if value > 0.0 {
                Ok(())
            } else {
                Err(HalError::OutOfLimits { command: name, quantity, value, limit: 0.0 })
            }
        };
        match cmd {
            Command::SpindleSpeed { speed, accel } => {
                within("speed", *speed, self.spindle_max_speed)?;
                positive("accel", *accel, self.spindle_max_accel)
            }
            Command::SlideVelocity { velocity, accel } => {
                within("velocity", *velocity, self.slide_max_velocity)?;
                positive("accel", *accel, self.slide_max_accel)
            }
            Command::SlideMove { target, velocity, accel } => {
                finite("target", *target)?;
                if *target < self.slide_min_position {
                    return Err(HalError::OutOfLimits { command: name, quantity: "target", value: *target, limit: self.slide_min_position });
                }
                if *target > self.slide_max_position {
                    return Err(HalError::OutOfLimits { command: name, quantity: "target", value: *target, limit: self.slide_max_position });
                }
                positive("velocity", *velocity, self.slide_max_velocity)?;
                positive("accel", *accel, self.slide_max_accel)
            }
            Command::SlideStream { velocities } => {
                let step = self.slide_max_accel * self.stream_period;
                let mut prev: Option<f64> = None;
                for &v in velocities {
                    within("velocity sample", v, self.slide_max_velocity)?;
                    if let Some(p) = prev {
                        within("velocity step between samples", v - p, step)?;
                    }
                    prev = Some(v);
                }
                Ok(())
            }
            Command::SlideStop { decel } => positive("decel", *decel, self.slide_max_accel),
            Command::EStop => Ok(()),
            Command::ProbeLift { .. } => match self.probe_lift_time {
                Some(_) => Ok(()),
                None => Err(HalError::Unsupported { command: name, detail: "the probe has no lift-off" }),
            },
        }
    }

    /// Spindle angle of an encoder reading, rad.
    pub fn spindle_angle(&self, counts: i64) -> f64 {
        counts as f64 * std::f64::consts::TAU / self.spindle_counts_per_rev as f64
    }
    /// Slide position of an encoder reading, m.
    pub fn slide_position(&self, counts: i64) -> f64 {
        counts as f64 * self.slide_m_per_count
    }
    /// Probe plunger extension of a reading, m.
    pub fn probe_extension(&self, counts: i64) -> f64 {
        counts as f64 * self.probe_m_per_count
    }
    /// Force of a sensor voltage, N.
    pub fn force(&self, volts: f64) -> f64 {
        volts / self.force_v_per_n
    }

    /// The largest force since the previous reading, N: the peak hold's, never below the
    /// sample (a station without peak hold reports 0 and so gives the sample).
    pub fn peak_force(&self, fb: &Feedback) -> f64 {
        self.force(fb.force_peak_volts).max(self.force(fb.force_volts))
    }
}
