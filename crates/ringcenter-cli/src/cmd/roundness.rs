//! `ringcenter roundness FILE.csv`: the ISO 12181 evaluation of one revolution (SEED-NOTES
//! section 6; thesis ch. 6): the four reference circles with RONt/p/v/q, the harmonics, the
//! maximum material radius, optionally with the roller-tip runout removed; as a summary, one
//! JSON object, or a person's roundness sheet in HTML.

use crate::exit::{bad_input, io, Finished, Outcome};
use crate::out::outln;
use crate::probe_csv::{self, Layout, Row};
use clap::{Args, ValueEnum};
use ringcenter_core::roundness::{analyse, Analysis, Evaluation, Filter, FilterKind, Options, RollerTip, RoundnessError};
use ringcenter_runner::output::{FilterRecord, RoundnessRecord, SCHEMA_VERSION, SOFTWARE_VERSION};
use schemars::JsonSchema;
use serde::Serialize;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FilterArg {
    /// ISO 16610-21 Gaussian: 50% transmission at the cut-off, no phase shift.
    Gaussian,
    /// 2CR network of older instruments: 75% at the cut-off, with its phase lag.
    #[value(name = "2cr")]
    TwoCr,
    /// Phase-corrected 2CR: 75% at the cut-off, no phase shift.
    #[value(name = "2cr-pc")]
    TwoCrPc,
    /// No filter: evaluate the profile as measured.
    None,
}

#[derive(Args)]
pub struct RoundnessArgs {
    /// CSV with the columns `angle_deg,radius_mm` (others are read past): one revolution of
    /// table angles (deg, counter-clockwise) and probe radii (mm). Rows may come in any order,
    /// but the first row is taken as the start of the acquisition (the roller-tip runout runs
    /// with the angle turned since then).
    file: PathBuf,
    /// Analyse only the final revolution: the rows within one turn of the last angle (the
    /// part as a cycle left it, from a `run --trace` file, whose angles are unwrapped).
    #[arg(long)]
    last_revolution: bool,
    /// Profile filter applied before the reference circles and harmonics (size and centring,
    /// 0 and 1 UPR, always pass whole).
    #[arg(long, value_enum, default_value = "gaussian")]
    filter: FilterArg,
    /// Low-pass cut-off of the filter, undulations per revolution (ISO 12181 steps: 15, 50,
    /// 150, 500; any value above 1 is accepted).
    #[arg(long, default_value_t = 50.0, allow_negative_numbers = true)]
    cutoff_upr: f64,
    /// Band-pass instead of a low-pass: keep undulations between LOW and HIGH UPR (the
    /// low-pass at HIGH times the complementary high-pass at LOW). Replaces --cutoff-upr.
    #[arg(long, value_name = "LOW,HIGH")]
    band_upr: Option<String>,
    /// Radius of the probe's roller tip, mm (3.75 on the thesis's prototype). With
    /// --part-radius-mm, removes the roller's runout at R / R_tip UPR by fitting it.
    #[arg(long, requires = "part_radius_mm", allow_negative_numbers = true)]
    roller_radius_mm: Option<f64>,
    /// Radius of the part where the roller runs on it, mm (needed with --roller-radius-mm).
    #[arg(long, requires = "roller_radius_mm", allow_negative_numbers = true)]
    part_radius_mm: Option<f64>,
    /// How many of the strongest form harmonics (2 UPR and up) to list.
    #[arg(long, default_value_t = 10)]
    harmonics: usize,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    json: bool,
    /// Also write a roundness sheet (polar profile with the four circles, parameters,
    /// spectrum) to this HTML file.
    #[arg(long, value_name = "FILE.html")]
    report: Option<PathBuf>,
}

/// `ringcenter roundness --json`: the evaluation and the file it came from.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct RoundnessDocument {
    /// Version of this document's shape (see `ringcenter schema roundness`).
    pub schema_version: u32,
    /// The software that made the document: version and, built from a checkout, git commit.
    pub software_version: String,
    /// The CSV file analysed.
    pub file: String,
    /// The first and last line of the file analysed.
    pub lines: [u64; 2],
    #[serde(flatten)]
    pub roundness: RoundnessRecord,
}

pub fn run(a: RoundnessArgs) -> Outcome {
    let data = probe_csv::read(&a.file, &[Layout::Polar])?;
    let rows = if a.last_revolution { probe_csv::last_revolution(&data.rows) } else { &data.rows[..] };
    let span = probe_csv::angle_span_deg(rows);
    if span >= 360.0 + 1e-6 {
        return Err(bad_input(format!(
            "{}: the angles span {span:.1} deg, more than one revolution; give one revolution, or --last-revolution for the final one (a `run --trace` file)",
            a.file.display()
        )));
    }
    let options = options(&a)?;
    let angle: Vec<f64> = rows.iter().map(|r| r.values[0].to_radians()).collect();
    let radius: Vec<f64> = rows.iter().map(|r| r.values[1] * 1e-3).collect();
    let analysis = analyse(&angle, &radius, &options).map_err(|e| located(&a.file, rows, e))?;
    // Past the analysis's own checks (each naming its line): a dead (constant) signal or
    // non-positive radii measure no roundness.
    let readings: Vec<[f64; 2]> = angle.iter().zip(&radius).map(|(&t, &r)| [t, r]).collect();
    ringcenter_core::geometry::decidable::check_readings(&readings).map_err(|why| bad_input(format!("{}: not decidable: {why}", a.file.display())))?;
    if let Some(path) = &a.report {
        std::fs::write(path, super::roundness_report::sheet(&a.file, &analysis)).map_err(|e| io("--report", path, e))?;
    }
    if a.json {
        let doc = RoundnessDocument {
            schema_version: SCHEMA_VERSION,
            software_version: SOFTWARE_VERSION.to_string(),
            file: a.file.display().to_string(),
            lines: [rows.first().map_or(0, |r| r.line), rows.last().map_or(0, |r| r.line)],
            roundness: RoundnessRecord::from(&analysis),
        };
        outln!("{}", serde_json::to_string(&doc)?)?;
    } else {
        print_summary(&analysis)?;
    }
    Ok(Finished::Good)
}

fn options(a: &RoundnessArgs) -> Result<Options, anyhow::Error> {
    let kind = match a.filter {
        FilterArg::Gaussian => Some(FilterKind::Gaussian),
        FilterArg::TwoCr => Some(FilterKind::TwoCr),
        FilterArg::TwoCrPc => Some(FilterKind::TwoCrPc),
        FilterArg::None => None,
    };
    let filter = match (kind, &a.band_upr) {
        (None, Some(_)) => return Err(bad_input("--band-upr needs a filter; --filter none has no band")),
        (None, None) => None,
        (Some(k), None) => Some(Filter::low_pass(k, a.cutoff_upr).map_err(|e| bad_input(format!("--cutoff-upr: {e}")))?),
        (Some(k), Some(band)) => {
            let parts: Vec<&str> = band.split(',').map(str::trim).collect();
            let parsed: Vec<Option<f64>> = parts.iter().map(|s| s.parse::<f64>().ok()).collect();
            let [Some(low), Some(high)] = parsed[..] else {
                return Err(bad_input(format!("--band-upr {band:?}: expected LOW,HIGH in UPR, e.g. 15,150")));
            };
            Some(Filter::band_pass(k, low, high).map_err(|e| bad_input(format!("--band-upr {band}: {e}")))?)
        }
    };
    let roller = match (a.roller_radius_mm, a.part_radius_mm) {
        (Some(t), Some(p)) => Some(RollerTip { tip_radius: t * 1e-3, part_radius: p * 1e-3 }),
        _ => None,
    };
    Ok(Options { filter, roller, harmonics: a.harmonics })
}

/// A core error with the offending row's line number.
fn located(path: &Path, rows: &[Row], e: RoundnessError) -> anyhow::Error {
    match e.sample_index().and_then(|i| rows.get(i)) {
        Some(row) => bad_input(format!("{} line {}: {e}", path.display(), row.line)),
        None => bad_input(format!("{}: {e}", path.display())),
    }
}

fn um(v: f64) -> f64 {
    (v * 1e9).round() / 1e3
}

fn references(a: &Analysis) -> [(&'static str, &Evaluation); 4] {
    [("LSC", &a.lsc), ("MZC", &a.mzc), ("MCC", &a.mcc), ("MIC", &a.mic)]
}

fn print_summary(a: &Analysis) -> anyhow::Result<()> {
    outln!("{} points ({} UPR resolvable), filter {}", a.points, a.nyquist_upr, FilterRecord::of(a))?;
    if let Some(r) = &a.runout {
        outln!(
            "roller runout: {:.3} um at {:.3} UPR removed (spectrum peak {:.2} UPR{})",
            r.amplitude * 1e6,
            r.expected_upr,
            r.peak_upr,
            if r.peak_agrees { "" } else { ", DOES NOT AGREE with the geometry" }
        )?;
    }
    outln!("MMC radius {:.6} mm", a.mmc_radius * 1e3)?;
    outln!("ref  centre x um  centre y um   radius mm     RONt um  RONp um  RONv um  RONq um")?;
    for (name, e) in references(a) {
        outln!(
            "{name}  {:>11.3}  {:>11.3}  {:>10.6}  {:>10.3}  {:>7.3}  {:>7.3}  {:>7.3}",
            e.circle.centre[0] * 1e6,
            e.circle.centre[1] * 1e6,
            e.circle.radius * 1e3,
            um(e.parameters.ront),
            um(e.parameters.ronp),
            um(e.parameters.ronv),
            um(e.parameters.ronq)
        )?;
    }
    let list: Vec<String> = a.harmonics.iter().map(|h| format!("{}: {:.3}", h.upr, h.amplitude * 1e6)).collect();
    outln!("strongest harmonics (UPR: um): {}", list.join(", "))?;
    Ok(())
}
