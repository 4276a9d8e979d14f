//! `ringcenter run`: one centering cycle on the simulated station, push by push, with a
//! summary, JSON, a CSV trace and an HTML report (the README's main job).

use super::cycle_flags::CycleFlags;
use crate::exit::{bad_input, fault, io, Finished, Outcome};
use crate::out::outln;
use clap::Args;
pub use ringcenter_runner::output::radius_bias;
use ringcenter_runner::output::{RunDocument, VerdictName};
use ringcenter_runner::run::{random_offset, run_cycle, RunOutcome, RunSpec};
use ringcenter_sim::{FaultKind, Injection};
use ringcenter_station::executor::Pacing;
use std::path::PathBuf;

/// Centre one part on the simulated station.
///
/// Without arguments it centres thesis-part-1 on thesis-prototype from an offset drawn from
/// the seed (uniform 1 to 20 mm, any direction). Exit code 0 ok (centred), 1 not centred or
/// not decidable, 3 the cycle faulted (its timeout included).
#[derive(Args)]
pub struct RunArgs {
    /// Part preset name or path to a part TOML file.
    #[arg(long, default_value = "thesis-part-1")]
    pub part: String,
    /// Seed of the offset draw, the part's surface and every sensor's noise.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = crate::values::seed)]
    pub seed: u64,
    /// Initial offset of the part's centre, mm (default: drawn from the seed, 1 to 20 mm).
    #[arg(long, allow_negative_numbers = true)]
    pub offset_mm: Option<f64>,
    /// Initial direction of the offset in the table frame, deg (default: drawn from the seed).
    #[arg(long, allow_negative_numbers = true)]
    pub direction_deg: Option<f64>,
    #[command(flatten)]
    pub cycle: CycleFlags,
    /// Pace the simulation at this many simulated seconds per wall second (1 = real time),
    /// 0.001 to 1000.
    #[arg(long, allow_negative_numbers = true, value_name = "FACTOR")]
    pub realtime: Option<f64>,
    /// Inject a fault into the twin at T seconds of cycle time (repeatable); `run --json` then
    /// adds a `safety` record from the twin's truth.
    #[arg(long = "inject", value_name = "KIND@T[:ARG]", value_parser = parse_injection, long_help = inject_help())]
    pub inject: Vec<Injection>,
    /// Print exactly one JSON object instead of the push lines and summary.
    #[arg(long)]
    pub json: bool,
    /// Write the acquired probe samples to this CSV file (t_s, angle_deg unwrapped, radius_mm,
    /// slide_mm, probe_mm): input to `fit` and `roundness`, with --last-revolution for the final turn.
    #[arg(long, value_name = "FILE.csv")]
    pub trace: Option<PathBuf>,
    /// Write a self-contained HTML report of the cycle.
    #[arg(long, value_name = "FILE.html")]
    pub report: Option<PathBuf>,
    /// Record the cycle in this results store (SQLite, created if missing): `history`, `show`,
    /// `export`, `replay` and `drift` read it.
    #[arg(long, value_name = "PATH")]
    pub db: Option<PathBuf>,
    /// The part's serial number, kept with the record (with --db; 1 to 40 characters).
    #[arg(long, value_name = "SERIAL", requires = "db")]
    pub serial: Option<String>,
}

fn parse_injection(s: &str) -> Result<Injection, String> {
    s.parse()
}

fn inject_help() -> String {
    format!(
        "Inject a fault into the twin at T seconds of cycle time (0 to {}); repeatable. `run --json` then adds a `safety` \
         record from the twin's truth: the fault and when it was detected, its stop category, when the axes came to rest, \
         the largest force, how far the part moved, the verdict (docs/faults.md). Kinds:\n{}",
        ringcenter_sim::faults::MAX_INJECTION_TIME,
        FaultKind::help()
    )
}

/// Bounds of `--realtime`: slower than a thousandth of real time or faster than a thousand
/// times is no pacing anyone watches.
const REALTIME: (f64, f64) = (1e-3, 1e3);

pub fn run(a: RunArgs) -> Outcome {
    let station = crate::values::station(&a.cycle.station)?;
    let part = crate::values::part(&a.part)?;
    let config = a.cycle.config(&station, &part)?;
    let (drawn_offset, drawn_dir) = random_offset(a.seed, 1e-3, 20e-3);
    let offset = match a.offset_mm {
        Some(x) => {
            if !(x.is_finite() && x >= 0.0) {
                return Err(bad_input(format!("--offset-mm {x} must be a number of 0 or more")));
            }
            if x >= part.outer_diameter_mm / 2.0 {
                return Err(bad_input(format!(
                    "--offset-mm {x} is not inside the part's radius ({} mm): the part would not cover the spindle axis",
                    part.outer_diameter_mm / 2.0
                )));
            }
            x * 1e-3
        }
        None => drawn_offset,
    };
    if offset > config.max_offset {
        return Err(bad_input(format!(
            "--offset-mm {} is beyond the largest offset the cycle's approach allows ({} mm)",
            offset * 1e3,
            config.max_offset * 1e3
        )));
    }
    let direction = match a.direction_deg {
        Some(d) if d.is_finite() => d.to_radians(),
        Some(d) => return Err(bad_input(format!("--direction-deg {d} must be a finite number"))),
        None => drawn_dir,
    };
    if let Some(f) = a.realtime {
        if !(f >= REALTIME.0 && f <= REALTIME.1) {
            return Err(bad_input(format!("--realtime {f:e} must lie between {} and {}", REALTIME.0, REALTIME.1)));
        }
    }
    if let Some(s) = &a.serial {
        ringcenter_store::record::check_serial(s).map_err(|e| bad_input(format!("--serial: {e}")))?;
    }
    let mut store = a.db.as_deref().map(super::store_flags::open_for_writing).transpose()?;
    let station = if a.cycle.start_parked { ringcenter_runner::run::parked(&station, &part, &config) } else { station };
    let spec = RunSpec {
        station,
        part: part.clone(),
        true_part: None,
        config,
        seed: a.seed,
        offset,
        direction,
        pacing: Pacing { realtime_factor: a.realtime },
        injections: a.inject.clone(),
    };
    let spinner = crate::progress::spinner(&format!("centering {}", spec.part.name), a.json);
    let out = run_cycle(&spec).map_err(|e| fault(format!("the cycle stopped: {e}")))?;
    spinner.finish_and_clear();
    if let Some(path) = &a.trace {
        crate::probe_csv::write_trace(path, &out)?;
    }
    if let Some(path) = &a.report {
        let html = super::run_report::render(&spec, &out);
        std::fs::write(path, html).map_err(|e| io("--report", path, e))?;
    }
    let doc = RunDocument::new(&spec, &out);
    if a.json {
        outln!("{}", serde_json::to_string(&doc)?)?;
    } else {
        print_human(&spec, &doc)?;
    }
    if let Some(store) = &mut store {
        super::store_flags::record_run(store, &spec, &out, a.serial.as_deref(), a.json)?;
    }
    Ok(match (&doc.fault, doc.verdict) {
        (Some(_), _) => Finished::Faulted,
        (None, verdict) => Finished::good_if(verdict == VerdictName::Ok),
    })
}

/// The push records as JSON objects (a view for the run report; the records are
/// `ringcenter_runner::output::pushes_log`).
pub fn pushes_log(out: &RunOutcome) -> Vec<serde_json::Value> {
    ringcenter_runner::output::pushes_log(out).iter().map(|r| serde_json::to_value(r).unwrap_or_default()).collect()
}

fn print_human(spec: &RunSpec, doc: &RunDocument) -> anyhow::Result<()> {
    outln!(
        "centering {} ({} kg, OD {} mm) from {:.3} mm at {:.1} deg, seed {}",
        spec.part.name,
        spec.part.mass_kg,
        spec.part.outer_diameter_mm,
        spec.offset * 1e3,
        spec.direction.to_degrees(),
        spec.seed
    )?;
    outln!(" push   t [s]   offset before [um]  dir [deg]  slide travel [mm]  velocity [mm/min]  offset after [um]")?;
    for r in &doc.pushes_log {
        outln!(
            " {:4}  {:6.2}  {:18.1}  {:9.1}  {:17.3}  {:17.0}  {:17.1}",
            r.push,
            r.t_s,
            r.offset_before_um,
            r.direction_before_deg,
            r.planned_distance_mm,
            r.velocity_mm_per_min,
            r.offset_after_um.unwrap_or(f64::NAN)
        )?;
    }
    let tol = doc.tolerance_um;
    let verdict = match (doc.verdict, &doc.fault) {
        (VerdictName::Ok, _) => format!("ok: centred within {tol} um"),
        (VerdictName::NotDecidable, _) => format!("not decidable: the station cannot resolve {tol} um on this part"),
        (VerdictName::NotOk, Some(fault)) => format!("not ok: FAULT {fault}"),
        (VerdictName::NotOk, None) => "not ok: not centred".to_string(),
    };
    outln!("{verdict} in {:.2} s (simulated) with {} pushes, {} overshoots (decided by {})", doc.cycle_time_s, doc.pushes, doc.overshoots, doc.decided_by)?;
    let est = match (doc.final_offset_estimated_um, doc.final_offset_uncertainty_um) {
        (Some(d), Some(u)) => format!("estimated {d:.2} +- {u:.2} um (k = 2)"),
        _ => "not estimated".to_string(),
    };
    outln!("final offset: {est}, true {:.2} um (tolerance {tol} um); wall time {:.3} s", doc.final_offset_true_um, doc.wall_time_s)?;
    if let Some(r) = &doc.safety {
        let ms = |x: Option<f64>| x.map_or("never".to_string(), |v| format!("{v:.0} ms"));
        outln!(
            "injected {}: fault {} (expected {}) detected after {}, stop category {}; slide at rest after {}, spindle after {}; max force {:.1} N, part moved {:.3} mm; verdict {}{}",
            r.injections.join(" "),
            r.fault.as_deref().unwrap_or("none"),
            r.expected_fault.as_deref().unwrap_or("none"),
            ms(r.fault_detected_after_ms),
            r.stop_category.map_or("-".to_string(), |c| c.to_string()),
            ms(r.slide_at_rest_after_ms),
            ms(r.spindle_at_rest_after_ms),
            r.max_force_n,
            r.max_part_displacement_mm,
            serde_json::to_value(r.verdict).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default(),
            if r.undetected { " (UNDETECTED: reported centred, truly out of tolerance)" } else { "" }
        )?;
    }
    Ok(())
}
