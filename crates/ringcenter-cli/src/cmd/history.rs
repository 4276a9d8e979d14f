//! `ringcenter history`: the cycles a results store keeps, one line each, oldest first; `--csv`
//! and `--json` give every figure of the line (the same rows `export --format csv` writes).

use super::store_flags::{store_error, DbArg, FilterArgs};
use crate::exit::{Finished, Outcome};
use crate::out::outln;
use clap::Args;
use ringcenter_runner::output::{SCHEMA_VERSION, SOFTWARE_VERSION};
use ringcenter_store::export::CycleLine;
use ringcenter_store::CycleRow;
use schemars::JsonSchema;
use serde::Serialize;

/// List recorded cycles.
#[derive(Args)]
pub struct HistoryArgs {
    #[command(flatten)]
    pub db: DbArg,
    #[command(flatten)]
    pub filter: FilterArgs,
    /// Print one JSON object: {"schema_version", "software_version", "cycles": [...]}.
    #[arg(long, conflicts_with = "csv")]
    pub json: bool,
    /// Print CSV with a header line.
    #[arg(long)]
    pub csv: bool,
}

/// `ringcenter history --json`.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct HistoryDocument {
    /// Version of this document's shape (see `ringcenter schema history`).
    pub schema_version: u32,
    /// The software that made the document.
    pub software_version: String,
    /// The cycles, oldest first, as `history --csv` and `export --format csv` write them.
    pub cycles: Vec<CycleLine>,
}

pub fn run(a: HistoryArgs) -> Outcome {
    let filter = a.filter.filter()?;
    let store = a.db.open()?;
    let rows = store.cycles(&filter).map_err(store_error)?;
    if a.json {
        let doc = HistoryDocument {
            schema_version: SCHEMA_VERSION,
            software_version: SOFTWARE_VERSION.to_string(),
            cycles: rows.iter().map(CycleLine::from).collect(),
        };
        outln!("{}", serde_json::to_string(&doc)?)?;
    } else if a.csv {
        let mut text = Vec::new();
        ringcenter_store::export::csv(&rows, &mut text).map_err(anyhow::Error::msg)?;
        outln!("{}", String::from_utf8_lossy(&text).trim_end())?;
    } else {
        print_table(&rows, &store.path().display().to_string())?;
    }
    Ok(Finished::Good)
}

/// `2026-12-17T10:31:05.123Z` as `2026-12-17 10:31:05`.
pub fn short_time(utc: &str) -> String {
    utc.get(..19).unwrap_or(utc).replace('T', " ")
}

fn um(v: Option<f64>, p: usize) -> String {
    v.map_or("-".to_string(), |x| format!("{:.p$}", x * 1e6))
}

fn print_table(rows: &[CycleRow], path: &str) -> anyhow::Result<()> {
    let mut stations: Vec<&str> = rows.iter().map(|r| r.station.as_str()).collect();
    stations.dedup();
    stations.sort_unstable();
    stations.dedup();
    outln!("{} cycles in {path}, oldest first (station {})", rows.len(), if stations.is_empty() { "-".to_string() } else { stations.join(", ") })?;
    if rows.is_empty() {
        return Ok(());
    }
    outln!(
        "{:26}  {:19}  {:18}  {:10}  {:13}  {:>16}  {:>6}  {:>8}  decided by",
        "id",
        "ended (UTC)",
        "part",
        "serial",
        "verdict",
        "offset ± U [um]",
        "pushes",
        "time [s]"
    )?;
    for r in rows {
        outln!(
            "{:26}  {:19}  {:18}  {:10}  {:13}  {:>16}  {:>6}  {:>8.2}  {}",
            r.id,
            short_time(&r.ended_utc),
            r.part,
            r.serial.as_deref().unwrap_or("-"),
            r.verdict.name(),
            format!("{} ± {}", um(r.final_offset, 2), um(r.final_offset_u, 2)),
            r.pushes,
            r.cycle_time,
            r.decided_by
        )?;
    }
    Ok(())
}
