//! What the commands that read or write the results store share: `--db PATH` (default: the
//! platform's data directory), the cycle filters, opening the store with a clear error, and
//! recording a cycle run on the twin.

use crate::exit::{bad_input, fault};
use crate::out::outln;
use clap::Args;
use ringcenter_runner::run::{RunOutcome, RunSpec};
use ringcenter_station::policy::verdict::Evaluation;
use ringcenter_store::{default_path, utc, Filter, NewCycle, Store, StoreError};
use std::path::{Path, PathBuf};

/// `--db PATH` of the commands that read the store.
#[derive(Args, Clone, Debug)]
pub struct DbArg {
    /// The results store (SQLite) to read. Default: cycles.sqlite in the platform's data
    /// directory for ringcenter (~/.local/share/ringcenter on Linux), where `serve` records.
    #[arg(long, value_name = "PATH")]
    pub db: Option<PathBuf>,
}

impl DbArg {
    pub fn path(&self) -> anyhow::Result<PathBuf> {
        match &self.db {
            Some(p) => Ok(p.clone()),
            None => default_path().map_err(store_error),
        }
    }

    /// Open the store to read it (it must exist).
    pub fn open(&self) -> anyhow::Result<Store> {
        Store::open_existing(&self.path()?).map_err(store_error)
    }
}

/// Which cycles: `--station`, `--part`, `--since`, `--verdict`, `--limit`.
#[derive(Args, Clone, Debug)]
pub struct FilterArgs {
    /// Only cycles of this station preset name.
    #[arg(long)]
    pub station: Option<String>,
    /// Only cycles of this part preset name.
    #[arg(long)]
    pub part: Option<String>,
    /// Only cycles that ended at or after this UTC time: YYYY-MM-DD or YYYY-MM-DDTHH:MM[:SS][Z].
    #[arg(long, value_name = "T")]
    pub since: Option<String>,
    /// Only cycles with this verdict: ok, not_ok or not_decidable.
    #[arg(long, value_name = "V")]
    pub verdict: Option<String>,
    /// Only the newest N of them (1 to 10000000).
    #[arg(long, value_name = "N")]
    pub limit: Option<usize>,
}

impl FilterArgs {
    pub fn filter(&self) -> anyhow::Result<Filter> {
        let since = self.since.as_deref().map(|t| utc::parse(t, "--since")).transpose().map_err(bad_input)?;
        let verdict = match self.verdict.as_deref() {
            None => None,
            Some(v) => Some(
                [Evaluation::Ok, Evaluation::NotOk, Evaluation::NotDecidable]
                    .into_iter()
                    .find(|e| e.name() == v)
                    .ok_or_else(|| bad_input(format!("--verdict {v:?} is not a verdict: give ok, not_ok or not_decidable")))?,
            ),
        };
        if let Some(n) = self.limit {
            if !(1..=10_000_000).contains(&n) {
                return Err(bad_input(format!("--limit {n} must lie between 1 and 10000000")));
            }
        }
        Ok(Filter { station: self.station.clone(), part: self.part.clone(), since, verdict, limit: self.limit })
    }
}

/// A store error for the command line: what the user can mend (a missing store, an unknown
/// id, a bad value) is bad input (exit 2); a failing or full store is a fault that stopped the
/// job (exit 3).
pub fn store_error(e: StoreError) -> anyhow::Error {
    match e {
        StoreError::Missing { .. } | StoreError::NoSuchCycle { .. } | StoreError::Input(_) => bad_input(e.to_string()),
        other => fault(other.to_string()),
    }
}

/// Open (or create) the store a job records into, before the job runs: a place that cannot be
/// written is found out at start, not after the cycle.
pub fn open_for_writing(path: &Path) -> anyhow::Result<Store> {
    Store::open(path).map_err(|e| match e {
        StoreError::Open { .. } | StoreError::TooNew { .. } => bad_input(e.to_string()),
        other => store_error(other),
    })
}

/// Record a cycle run on the twin, ended now, and say so (on stderr under `--json`, whose
/// standard output is one object).
pub fn record_run(store: &mut Store, spec: &RunSpec, out: &RunOutcome, serial: Option<&str>, json: bool) -> anyhow::Result<()> {
    let id = store.record(&NewCycle::of_run(spec, out, serial, utc::now_ms())).map_err(store_error)?;
    let line = format!("recorded as {id} in {}", store.path().display());
    if json {
        eprintln!("{line}");
        Ok(())
    } else {
        outln!("{line}")
    }
}

/// Record one cycle of a batch from the worker that ran it: encoded on the worker, written
/// under the store's lock in one transaction. No store, nothing to do.
pub fn keep(store: Option<&std::sync::Mutex<Store>>, spec: &RunSpec, out: &RunOutcome) -> Result<(), String> {
    let Some(store) = store else { return Ok(()) };
    let prepared = ringcenter_store::Prepared::new(&NewCycle::of_run(spec, out, None, utc::now_ms()))?;
    let mut store = store.lock().map_err(|_| "the results store's lock was poisoned by a failed worker".to_string())?;
    store.insert(&prepared).map(|_| ()).map_err(|e| e.to_string())
}
