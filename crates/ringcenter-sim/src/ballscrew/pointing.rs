//! Step responses of the ball-screw table under a sampled pointing law, with the figures of
//! merit of the PPR paper's sec. 4 (Fig 14-16): settling within 1 um, overshoot, final error.
//!
//! Each run starts at rest at home with a relaxed contact; the law reads the position sensor
//! once per sample and its command is held over the sample. The figures of merit are taken
//! from the true table position (the twin's oracle), not from the sensor the law sees.

use super::params::BallScrewParams;
use super::plant::{BallScrew, OutOfTravel};
use super::sensors::PositionSensor;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use ringcenter_core::control::{ControlError, Pid, PidGains, PointingLaw, Ppr, PprParams};

/// The settle band of the paper's figures: 1 um.
pub const SETTLE_BAND: f64 = 1e-6;

/// Which law drives the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Controller {
    Ppr(PprParams),
    Pid(PidGains),
}

impl Controller {
    pub fn name(&self) -> &'static str {
        match self {
            Controller::Ppr(_) => "ppr",
            Controller::Pid(_) => "pid",
        }
    }
}

/// A micro-slip injected into a run: the table jumps by `size` (m) at `time` (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slip {
    pub time: f64,
    pub size: f64,
}

/// What stops a run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PointingError {
    #[error("step {step_mm} mm: the target would lie outside the position sensor's range of +-{half_range_mm} mm around home")]
    StepOutOfRange { step_mm: f64, half_range_mm: f64 },
    #[error("step {0} mm: a step must be a finite, non-zero distance")]
    BadStep(f64),
    #[error("duration {0} s: must be a finite number above 0 and at most 600 s")]
    BadDuration(f64),
    #[error(transparent)]
    Control(#[from] ControlError),
    #[error(transparent)]
    Travel(#[from] OutOfTravel),
}

/// One controller sample of a run. Positions are relative to home, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub time: f64,
    pub target: f64,
    /// True table position.
    pub position: f64,
    /// What the sensor read.
    pub measured: f64,
    /// Command to the amplifier, V.
    pub command: f64,
    /// PPR region 0 to 3 (PID: none).
    pub region: Option<u8>,
    /// PPR ramp term, or the PID's integral term, V.
    pub held_term: f64,
}

/// Figures of merit of one step (PPR paper sec. 4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepMetrics {
    pub step: f64,
    /// Time after which |error| stays within 1 um to the end of the run; None if it never does.
    pub settling_time: Option<f64>,
    /// Largest excursion beyond the target, m (0 if none).
    pub overshoot: f64,
    /// Final error, target minus position, m.
    pub final_error: f64,
    /// Largest |error| from the settling time to the end, m.
    pub max_error_after_settle: Option<f64>,
}

impl StepMetrics {
    /// Overshoot in percent of the step.
    pub fn overshoot_pct(&self) -> f64 {
        100.0 * self.overshoot / self.step.abs()
    }

    /// From the samples of a run of a step of `step` (m).
    pub fn from_samples(step: f64, samples: &[Sample]) -> StepMetrics {
        let dir = step.signum();
        let mut overshoot: f64 = 0.0;
        let mut last_out = None;
        for (k, s) in samples.iter().enumerate() {
            overshoot = overshoot.max(dir * (s.position - s.target));
            if (s.target - s.position).abs() > SETTLE_BAND {
                last_out = Some(k);
            }
        }
        let settle_index = match last_out {
            None => Some(0),
            Some(k) if k + 1 < samples.len() => Some(k + 1),
            Some(_) => None,
        };
        let settling_time = settle_index.map(|k| samples[k].time);
        let max_error_after_settle = settle_index.map(|k| samples[k..].iter().map(|s| (s.target - s.position).abs()).fold(0.0, f64::max));
        let last = samples.last().map(|s| s.target - s.position).unwrap_or(step);
        StepMetrics { step, settling_time, overshoot, final_error: last, max_error_after_settle }
    }
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct StepRun {
    pub controller: Controller,
    pub samples: Vec<Sample>,
    pub metrics: StepMetrics,
}

/// Check a step against the sensor's range and a duration.
pub fn check_step(params: &BallScrewParams, step: f64, duration: f64) -> Result<(), PointingError> {
    if !(step.is_finite() && step != 0.0) {
        return Err(PointingError::BadStep(step * 1e3));
    }
    if step.abs() >= 0.5 * params.sensor_range {
        return Err(PointingError::StepOutOfRange { step_mm: step * 1e3, half_range_mm: 0.5 * params.sensor_range * 1e3 });
    }
    if !(duration.is_finite() && duration > 0.0 && duration <= 600.0) {
        return Err(PointingError::BadDuration(duration));
    }
    Ok(())
}

/// Run a step of `step` (m) from rest at home for `duration` (s) under `controller`. `seed`
/// draws the breakaway field and the sensor noise (separate streams, so the field does not
/// depend on the run length).
pub fn run_step(params: &BallScrewParams, controller: &Controller, step: f64, duration: f64, seed: u64, slip: Option<Slip>) -> Result<StepRun, PointingError> {
    check_step(params, step, duration)?;
    let mut field_rng = ChaCha8Rng::seed_from_u64(seed);
    let mut noise_rng = ChaCha8Rng::seed_from_u64(seed);
    noise_rng.set_stream(1);
    let mut plant = BallScrew::new(params.clone(), &mut field_rng);
    let sensor = PositionSensor::new(params);
    let period = params.period();
    let n = (duration / period).round() as usize;
    let target = sensor.home_reading() + step;
    let home = params.home;
    let mut samples = Vec::with_capacity(n + 1);
    let mut slip = slip;
    let mut ppr;
    let mut pid;
    let law: &mut dyn PointingLaw = match controller {
        Controller::Ppr(p) => {
            ppr = Ppr::new(*p)?;
            &mut ppr
        }
        Controller::Pid(g) => {
            pid = Pid::new(*g)?;
            &mut pid
        }
    };
    for k in 0..=n {
        let time = k as f64 * period;
        if let Some(s) = slip {
            if time >= s.time {
                plant.inject_slip(s.size);
                slip = None;
            }
        }
        let measured = sensor.read(&plant, &mut noise_rng);
        let command = law.update(target, measured, period);
        samples.push(Sample {
            time,
            target: step,
            position: plant.position() - home,
            measured: measured - sensor.home_reading(),
            command,
            region: None,
            held_term: 0.0,
        });
        if k < n {
            plant.step(command)?;
        }
    }
    // The law's internal terms, for the traces: replayed from the typed laws below.
    let mut run = StepRun { controller: *controller, metrics: StepMetrics::from_samples(step, &samples), samples };
    annotate(&mut run, target - step, period)?;
    Ok(run)
}

/// Fill in the PPR region and held ramp (or the PID integral) of every sample by replaying the
/// law on the recorded readings (the laws are deterministic functions of their inputs).
fn annotate(run: &mut StepRun, home_reading: f64, period: f64) -> Result<(), PointingError> {
    match run.controller {
        Controller::Ppr(p) => {
            let mut law = Ppr::new(p)?;
            for s in &mut run.samples {
                law.update(home_reading + s.target, home_reading + s.measured, period);
                s.region = Some(law.region().number());
                s.held_term = law.ramp();
            }
        }
        Controller::Pid(g) => {
            let mut law = Pid::new(g)?;
            for s in &mut run.samples {
                law.update(home_reading + s.target, home_reading + s.measured, period);
                s.held_term = law.integral_term();
            }
        }
    }
    Ok(())
}
