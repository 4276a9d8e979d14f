//! The PPR paper's ball-screw table as a digital twin (PPR paper sec. 2, Table 1, Fig 9-12;
//! SEED-NOTES sections 8 and 9), and closed-loop pointing runs on it.
//!
//! - [`params`]: the plant in SI from an axis preset, with the paper's load rule.
//! - [`plant`]: DC motor with amplifier (armature inductance optional; the preset neglects it,
//!   as eq. 1 does), direction-dependent viscous damping, elasto-plastic presliding friction
//!   with breakaway spread along the travel, integrated by fixed-step RK4 between controller
//!   samples.
//! - [`sensors`]: the 2 mm inductive displacement sensor and the 4000-count motor encoder.
//! - [`pointing`]: step responses under a sampled law, with the paper's figures of merit.
//! - [`tune`]: the paper's 80-candidate PID search.

pub mod params;
pub mod plant;
pub mod pointing;
pub mod sensors;
pub mod tune;

pub use params::{AxisError, BallScrewParams};
pub use plant::BallScrew;
pub use pointing::{run_step, Controller, PointingError, Sample, Slip, StepMetrics, StepRun};
pub use sensors::{Encoder, PositionSensor};
pub use tune::{tune_pid, tune_pid_with_progress, Candidate, TuneResult, PAPER_KD, PAPER_KI, PAPER_KP};
