//! Centering cycles on the digital twin. The cycle (`ringcenter-station`) sees only the
//! hardware interface; this crate places a part on the simulated table, runs the cycle on the
//! virtual executor, and records beside the cycle's own event stream the truth that tests,
//! batch statistics and reports need (true offset after every push, overshoots, true
//! angular error of each push), read from the simulator's oracle.

pub mod batch;
pub mod fresh_seeds;
pub mod output;
pub mod run;
pub mod safety;
pub mod sweep;

pub use batch::{run_batch, run_batch_cycles, BatchSpec, CycleRecord, PartBatch, PartStats, TimeStats};
pub use run::{run_cycle, PushTruth, RunOutcome, RunSpec};
pub use safety::SafetyRecord;
