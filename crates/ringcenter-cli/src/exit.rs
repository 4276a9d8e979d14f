//! How a command ends, in the one place that decides it: the exit code, and the error printed
//! on stderr (one line of text, or under `--json` one JSON object with a stable `error.kind`).
//!
//! 0 done and good; 1 done with a negative outcome (not centred, a step that never settled, no
//! valid model); 2 bad input, nothing moved; 3 a fault stopped the job (a cycle's fault, its
//! timeout included; an output file that could not be written).

use schemars::JsonSchema;
use serde::Serialize;
use std::fmt;

/// The exit codes as `--help` states them under every command.
pub const HELP: &str = "\
Exit codes:
  0  done and good
  1  done with a negative outcome (not centred, a step that never settled, no valid model)
  2  bad input: nothing moved
  3  a fault stopped the job (a cycle's fault, its timeout included; an output not written)";

/// How a job that ran to its end came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Finished {
    /// Done and good: exit 0.
    Good,
    /// Done, with a negative outcome the output states: exit 1.
    Negative,
    /// Stopped by a fault the output states (a cycle's fault record): exit 3.
    Faulted,
}

impl Finished {
    pub fn code(self) -> i32 {
        match self {
            Finished::Good => 0,
            Finished::Negative => 1,
            Finished::Faulted => 3,
        }
    }

    /// Good when `ok`, else negative.
    pub fn good_if(ok: bool) -> Finished {
        if ok {
            Finished::Good
        } else {
            Finished::Negative
        }
    }
}

/// What kind of error stopped a command: the stable `error.kind` of a JSON error.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ErrorKind {
    /// A flag, preset or input file the command cannot use; nothing ran (exit 2).
    BadInput,
    /// The job started and something stopped it (exit 3).
    Fault,
    /// An output file could not be written (exit 3).
    Io,
}

impl ErrorKind {
    pub fn code(self) -> i32 {
        match self {
            ErrorKind::BadInput => 2,
            ErrorKind::Fault | ErrorKind::Io => 3,
        }
    }
}

/// An error with its kind.
#[derive(Debug)]
pub struct Failure {
    pub kind: ErrorKind,
    pub message: String,
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Failure {}

/// Bad input: exit code 2.
pub fn bad_input(message: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(Failure { kind: ErrorKind::BadInput, message: message.into() })
}

/// A fault that stopped a job that had started: exit code 3.
pub fn fault(message: impl Into<String>) -> anyhow::Error {
    anyhow::Error::new(Failure { kind: ErrorKind::Fault, message: message.into() })
}

/// An output that could not be written, naming the flag and file: exit code 3.
pub fn io(what: &str, path: &std::path::Path, e: impl fmt::Display) -> anyhow::Error {
    anyhow::Error::new(Failure { kind: ErrorKind::Io, message: format!("{what} {}: cannot write: {e}", path.display()) })
}

/// Standard output that could not be written (a closed pipe, a full disk): exit code 3.
pub fn stdout_error(e: std::io::Error) -> anyhow::Error {
    anyhow::Error::new(Failure { kind: ErrorKind::Io, message: format!("cannot write to standard output: {e}") })
}

/// Outcome of a command: `Ok` for a job that ran to its end, `Err` for anything that stopped it.
pub type Outcome = anyhow::Result<Finished>;

/// The JSON error document (`ringcenter schema error`), one object on stderr under `--json`.
#[derive(Debug, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ErrorDocument {
    /// Version of this document's shape.
    pub schema_version: u32,
    /// The software that made the document: version and, built from a checkout, git commit.
    pub software_version: String,
    pub error: ErrorRecord,
}

/// What stopped the command.
#[derive(Debug, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ErrorRecord {
    /// bad_input (exit 2), fault or io (exit 3).
    pub kind: ErrorKind,
    /// The value, where it came from and what to do, as the text error says it.
    pub message: String,
    /// The process's exit code.
    pub exit_code: i32,
}

/// Prints an error on stderr, as text or as the JSON error document; returns its exit code.
pub fn print_error(kind: ErrorKind, message: &str, json: bool) -> i32 {
    let code = kind.code();
    if json {
        let doc = ErrorDocument {
            schema_version: ringcenter_runner::output::SCHEMA_VERSION,
            software_version: ringcenter_runner::output::SOFTWARE_VERSION.to_string(),
            error: ErrorRecord { kind, message: message.to_string(), exit_code: code },
        };
        eprintln!("{}", serde_json::to_string(&doc).unwrap_or_else(|_| message.to_string()));
    } else {
        eprintln!("error: {message}");
    }
    code
}

/// The exit code of an outcome, its error printed.
pub fn report(result: Outcome, json: bool) -> i32 {
    match result {
        Ok(finished) => finished.code(),
        Err(e) => {
            // An error without a kind is one the job met while running (a library's refusal
            // mid-way): a fault, not bad input, since something may have moved.
            let kind = e.downcast_ref::<Failure>().map_or(ErrorKind::Fault, |f| f.kind);
            print_error(kind, &format!("{e:#}"), json)
        }
    }
}

/// A warning on stderr (text mode only; under `--json` warnings go into the document).
pub fn warn(message: &str) {
    eprintln!("warning: {message}");
}
