//! `ringcenter export --format csv | json | dfq`: recorded cycles for quality systems. CSV is one
//! line per cycle (as `history --csv`); JSON follows OPC UA's result-transfer and GMS
//! characteristic objects; DFQ is the Q-DAS ASCII transfer format. docs/records.md has an
//! example of each and the fields.

use super::store_flags::{store_error, DbArg, FilterArgs};
use crate::exit::{io, Finished, Outcome};
use crate::out::outln;
use clap::{Args, ValueEnum};
use ringcenter_store::export;
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Format {
    Csv,
    Json,
    Dfq,
}

/// Export recorded cycles.
#[derive(Args)]
pub struct ExportArgs {
    #[command(flatten)]
    pub db: DbArg,
    #[command(flatten)]
    pub filter: FilterArgs,
    /// csv (one line per cycle), json (OPC UA result objects) or dfq (Q-DAS ASCII transfer format).
    #[arg(long)]
    pub format: Format,
    /// Write to this file instead of standard output.
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,
}

pub fn run(a: ExportArgs) -> Outcome {
    let filter = a.filter.filter()?;
    let store = a.db.open()?;
    let rows = store.cycles(&filter).map_err(store_error)?;
    let text = match a.format {
        Format::Csv => {
            let mut buf = Vec::new();
            export::csv(&rows, &mut buf).map_err(anyhow::Error::msg)?;
            String::from_utf8(buf)?
        }
        Format::Json => serde_json::to_string(&export::json::document(&rows))? + "\n",
        Format::Dfq => export::dfq::dfq(&rows, &store.part_descriptions(&rows).map_err(store_error)?),
    };
    match &a.output {
        Some(path) => std::fs::write(path, text).map_err(|e| io("--output", path, e))?,
        // The text's own line ends (CR LF in a DFQ) stay; outln adds the last LF back.
        None => outln!("{}", text.strip_suffix('\n').unwrap_or(&text))?,
    }
    Ok(Finished::Good)
}
