//! The result of a finished cycle: the document `ringcenter run --json` prints
//! (`ringcenter_runner::output::RunDocument`, its schema `ringcenter schema run`), built from the
//! real-time run's outcome exactly as the CLI builds it from the virtual one.

use ringcenter_runner::output::RunDocument;
use ringcenter_runner::run::{RunOutcome, RunSpec};

pub fn run_document(spec: &RunSpec, out: &RunOutcome) -> serde_json::Value {
    serde_json::to_value(RunDocument::new(spec, out)).unwrap_or(serde_json::Value::Null)
}
