//! One module per subcommand.

pub mod batch;
mod batch_report;
mod cycle_flags;
pub mod fit;
pub mod jitter;
pub mod pointing;
pub mod roundness;
mod roundness_report;
pub mod run;
mod run_report;
pub mod schema;
pub mod serve;
pub mod sim;
