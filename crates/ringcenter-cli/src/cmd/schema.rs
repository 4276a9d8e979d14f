//! `ringcenter schema DOCUMENT`: the JSON Schema (draft 2020-12) of what a command prints
//! with `--json`, generated from the types that print it, so it cannot drift from the output.

use crate::exit::{Finished, Outcome};
use clap::{Args, ValueEnum};

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Document {
    /// `run --json`.
    Run,
    /// `batch --json`.
    Batch,
    /// `sim push --json`.
    SimPush,
    /// `fit --json`.
    Fit,
    /// `roundness --json`.
    Roundness,
    /// `pointing --json`.
    Pointing,
    /// `pointing --tune-pid --json`.
    PointingTunePid,
    /// The error object every command prints on stderr under `--json`.
    Error,
}

/// Print the JSON Schema of a command's `--json` output.
///
/// Every document carries `schema_version` (raised when a key is removed, renamed or changes
/// meaning; new keys may appear without it) and `software_version`.
#[derive(Args)]
pub struct SchemaArgs {
    /// Which document.
    #[arg(value_enum)]
    pub document: Document,
}

/// The schema of `document`, as a JSON value. It describes what is written (schemars's
/// serialize contract): a key that may be null is still required, since it is always there.
pub fn schema(document: Document) -> serde_json::Value {
    fn of<T: schemars::JsonSchema>() -> schemars::Schema {
        schemars::generate::SchemaSettings::draft2020_12().for_serialize().into_generator().into_root_schema_for::<T>()
    }
    let s = match document {
        Document::Run => of::<ringcenter_runner::output::RunDocument>(),
        Document::Batch => of::<ringcenter_runner::output::BatchDocument>(),
        Document::SimPush => of::<super::sim::SimPushDocument>(),
        Document::Fit => of::<super::fit::FitDocument>(),
        Document::Roundness => of::<super::roundness::RoundnessDocument>(),
        Document::Pointing => of::<super::pointing::PointingDocument>(),
        Document::PointingTunePid => of::<super::pointing::TuneDocument>(),
        Document::Error => of::<crate::exit::ErrorDocument>(),
    };
    s.to_value()
}

pub fn run(a: SchemaArgs) -> Outcome {
    println!("{}", serde_json::to_string_pretty(&schema(a.document))?);
    Ok(Finished::Good)
}
