//! One module per subcommand.

pub mod batch;
mod batch_report;
mod cycle_flags;
pub mod drift;
pub mod export;
pub mod fit;
pub mod history;
pub mod jitter;
pub mod pointing;
pub mod replay;
pub mod roundness;
mod roundness_report;
pub mod run;
mod run_report;
pub mod schema;
pub mod serve;
pub mod show;
pub mod sim;
mod store_flags;
