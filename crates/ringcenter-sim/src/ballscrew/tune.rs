//! The PPR paper's PID search (sec. 4): 80 candidates, K_p in {0.5, 1, 2, 3} V/mm,
//! K_i in {0, 5, 10, 20} V/(mm s), K_d in {0, 0.001, 0.003, 0.005, 0.01} V s/mm, each run on
//! steps of 0.05, 0.1 and 0.2 mm both ways.
//!
//! Objective (the paper states none; this one says what it asks for, "settle within 1 um as
//! fast as possible, penalising overshoot"):
//! - a candidate that overshoots any step by more than 10 % of the step is disqualified
//!   (ranked after every candidate that does not, in the same order among themselves). In a
//!   pointing task the overshoot is travel past the target: 46 % on a 0.2 mm step drives the
//!   table 92 um beyond it, which on a station is a probe or pusher driven into the part, a
//!   fault however quickly the loop then comes back. 10 % is the paper's own line: it calls
//!   10-60 % "conspicuous overshoots" and counts them against the PID (sec. 4 and 5);
//! - among the rest, the mean over the six steps of (settling time + 0.01 s per percent of
//!   overshoot), with a run that never settles charged its whole duration plus 1 s. So the
//!   overshoot that is tolerated still costs time: 10 % as much as 0.1 s of settling.

use super::params::BallScrewParams;
use super::pointing::{run_step, Controller, PointingError, StepMetrics};
use rayon::prelude::*;
use ringcenter_core::control::PidGains;

pub const PAPER_KP: [f64; 4] = [0.5, 1.0, 2.0, 3.0];
pub const PAPER_KI: [f64; 4] = [0.0, 5.0, 10.0, 20.0];
pub const PAPER_KD: [f64; 5] = [0.0, 0.001, 0.003, 0.005, 0.01];
/// The six steps of Fig 14, m.
pub const PAPER_STEPS: [f64; 6] = [0.05e-3, 0.1e-3, 0.2e-3, -0.05e-3, -0.1e-3, -0.2e-3];
/// Seconds of cost per percent of overshoot.
pub const OVERSHOOT_WEIGHT_S_PER_PCT: f64 = 0.01;
/// Extra cost of a run that never settles, s.
pub const UNSETTLED_PENALTY_S: f64 = 1.0;
/// Overshoot beyond which a candidate is disqualified, percent of the step.
pub const OVERSHOOT_LIMIT_PCT: f64 = 10.0;

/// One candidate's gains (paper units: per mm) and results.
#[derive(Debug, Clone)]
pub struct Candidate {
    pub kp_v_per_mm: f64,
    pub ki_v_per_mm_s: f64,
    pub kd_v_s_per_mm: f64,
    pub steps: Vec<StepMetrics>,
    pub objective: f64,
}

impl Candidate {
    pub fn gains(&self) -> PidGains {
        PidGains::per_mm(self.kp_v_per_mm, self.ki_v_per_mm_s, self.kd_v_s_per_mm)
    }
    /// Slowest settling over the steps, s (None if any step never settles).
    pub fn worst_settling(&self) -> Option<f64> {
        self.steps.iter().try_fold(0.0_f64, |m, s| s.settling_time.map(|t| m.max(t)))
    }
    pub fn worst_overshoot_pct(&self) -> f64 {
        self.steps.iter().map(|s| s.overshoot_pct()).fold(0.0, f64::max)
    }
    /// No step overshoots by more than `OVERSHOOT_LIMIT_PCT`.
    pub fn qualifies(&self) -> bool {
        self.worst_overshoot_pct() <= OVERSHOOT_LIMIT_PCT
    }
}

/// Cost of one step's metrics in a run of `duration` s.
pub fn step_cost(m: &StepMetrics, duration: f64) -> f64 {
    let settle = m.settling_time.unwrap_or(duration + UNSETTLED_PENALTY_S);
    settle + OVERSHOOT_WEIGHT_S_PER_PCT * m.overshoot_pct()
}

/// All candidates: those within the overshoot limit first, each group by lowest objective;
/// ties keep the grid order.
#[derive(Debug, Clone)]
pub struct TuneResult {
    pub candidates: Vec<Candidate>,
    pub duration: f64,
}

impl TuneResult {
    pub fn best(&self) -> &Candidate {
        &self.candidates[0]
    }
}

/// Run the 80-candidate search on `steps` (m), each `duration` s, seeded by `seed`.
pub fn tune_pid(params: &BallScrewParams, steps: &[f64], duration: f64, seed: u64) -> Result<TuneResult, PointingError> {
    tune_pid_with_progress(params, steps, duration, seed, &|| {})
}

/// [`tune_pid`], calling `progress` once per finished candidate (from worker threads).
pub fn tune_pid_with_progress(
    params: &BallScrewParams,
    steps: &[f64],
    duration: f64,
    seed: u64,
    progress: &(dyn Fn() + Sync),
) -> Result<TuneResult, PointingError> {
    let grid: Vec<(f64, f64, f64)> =
        PAPER_KP.iter().flat_map(|&kp| PAPER_KI.iter().flat_map(move |&ki| PAPER_KD.iter().map(move |&kd| (kp, ki, kd)))).collect();
    let mut candidates = grid
        .par_iter()
        .map(|&(kp, ki, kd)| {
            let c = Controller::Pid(PidGains::per_mm(kp, ki, kd));
            let steps = steps.iter().map(|&s| run_step(params, &c, s, duration, seed, None).map(|r| r.metrics)).collect::<Result<Vec<_>, _>>()?;
            let objective = steps.iter().map(|m| step_cost(m, duration)).sum::<f64>() / steps.len() as f64;
            progress();
            Ok(Candidate { kp_v_per_mm: kp, ki_v_per_mm_s: ki, kd_v_s_per_mm: kd, steps, objective })
        })
        .collect::<Result<Vec<_>, PointingError>>()?;
    candidates.sort_by(|a, b| (!a.qualifies()).cmp(&!b.qualifies()).then(a.objective.total_cmp(&b.objective)));
    Ok(TuneResult { candidates, duration })
}
