//! `ringcenter batch`: Monte Carlo over parts, seeded offsets and noise, in parallel on all
//! cores with a progress bar; a table per part like thesis Table 5.4.

use super::cycle_flags::CycleFlags;
use crate::exit::{bad_input, fault, Finished, Outcome};
use crate::out::outln;
use clap::Args;
use ringcenter_runner::output::BatchDocument;
use ringcenter_runner::{run_batch_cycles_keeping, BatchSpec};

/// Run many seeded cycles per part and summarise them (thesis Table 5.4).
///
/// Exit code 1 when any cycle did not end ok with its true offset within tolerance, faulted
/// ones included: the batch itself ran to its end.
#[derive(Args)]
pub struct BatchArgs {
    /// Part preset name or TOML path; repeat for several parts.
    #[arg(long = "part", required = true)]
    pub parts: Vec<String>,
    /// Cycles per part, 1 to 100000.
    #[arg(long, default_value_t = 20, allow_negative_numbers = true)]
    pub cycles: usize,
    /// Seed of the whole batch (each cycle's seed derives from it).
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = crate::values::seed)]
    pub seed: u64,
    /// Smallest initial offset, mm (0 or more).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub offset_mm_min: f64,
    /// Largest initial offset, mm (at least the smallest, inside the part's radius).
    #[arg(long, allow_negative_numbers = true, default_value_t = 20.0)]
    pub offset_mm_max: f64,
    /// Worker threads, 1 to 256 (default: all cores).
    #[arg(long, allow_negative_numbers = true)]
    pub jobs: Option<usize>,
    #[command(flatten)]
    pub cycle: CycleFlags,
    /// Print exactly one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Write a self-contained HTML report (histograms, verdicts, fault Pareto per part).
    #[arg(long, value_name = "FILE.html")]
    pub report: Option<std::path::PathBuf>,
    /// Record every cycle in this results store (SQLite, created if missing), one transaction
    /// per cycle from the worker that ran it.
    #[arg(long, value_name = "PATH")]
    pub db: Option<std::path::PathBuf>,
}

/// Bounds of `--cycles` (a million cycles of the four thesis parts take days) and `--jobs`.
const MAX_CYCLES: usize = 100_000;
const MAX_JOBS: usize = 256;

pub fn run(a: BatchArgs) -> Outcome {
    if !(1..=MAX_CYCLES).contains(&a.cycles) {
        return Err(bad_input(format!("--cycles {} must lie between 1 and {MAX_CYCLES}", a.cycles)));
    }
    let (lo, hi) = (a.offset_mm_min, a.offset_mm_max);
    if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi >= lo) {
        return Err(bad_input(format!("--offset-mm-min {lo} and --offset-mm-max {hi} must satisfy 0 <= min <= max")));
    }
    let station = crate::values::station(&a.cycle.station)?;
    let mut parts = Vec::new();
    for p in &a.parts {
        let part = crate::values::part(p)?;
        let config = a.cycle.config(&station, &part)?;
        if hi * 1e-3 >= part.radius_m() {
            return Err(bad_input(format!("--offset-mm-max {hi} is not inside {}'s radius ({} mm)", part.name, part.radius_m() * 1e3)));
        }
        if hi * 1e-3 > config.max_offset {
            return Err(bad_input(format!("--offset-mm-max {hi} is beyond the cycle's largest offset ({} mm)", config.max_offset * 1e3)));
        }
        parts.push((part, config));
    }
    if let Some(j) = a.jobs {
        if !(1..=MAX_JOBS).contains(&j) {
            return Err(bad_input(format!("--jobs {j} must lie between 1 and {MAX_JOBS}")));
        }
        // Ignore the error if the global pool was already built (tests in one process).
        let _ = rayon::ThreadPoolBuilder::new().num_threads(j).build_global();
    }
    let store = a.db.as_deref().map(super::store_flags::open_for_writing).transpose()?.map(std::sync::Mutex::new);
    let total = (a.cycles as u64).saturating_mul(parts.len() as u64);
    let bar = crate::progress::bar(total, "cycles", a.json);
    let spec = BatchSpec { station, parts, cycles: a.cycles, seed: a.seed, offset_min: lo * 1e-3, offset_max: hi * 1e-3, start_parked: a.cycle.start_parked };
    let wall = std::time::Instant::now();
    let keep = |run: &ringcenter_runner::RunSpec, out: &ringcenter_runner::RunOutcome| super::store_flags::keep(store.as_ref(), run, out);
    let batches = run_batch_cycles_keeping(&spec, &|| bar.inc(1), &keep).map_err(|e| fault(format!("a cycle of the batch stopped: {e}")))?;
    if let Some(path) = &a.report {
        super::batch_report::write(path, &spec, &batches)?;
    }
    let rows: Vec<_> = batches.into_iter().map(|b| b.stats).collect();
    bar.finish_and_clear();
    let wall = wall.elapsed().as_secs_f64();
    if a.json {
        outln!("{}", serde_json::to_string(&BatchDocument::new(&spec, &rows, wall))?)?;
    } else {
        outln!("{} cycles per part, offsets {lo} to {hi} mm, seed {}; {:.1} s wall ({:.0} cycles/min)", a.cycles, a.seed, wall, total as f64 / wall * 60.0)?;
        outln!("part                cycles     ok  time mean  median    p95    max  pushes  overshoots  ang err <1mm/all  faults")?;
        for r in &rows {
            let faults: Vec<String> = r.faults.iter().map(|(k, v)| format!("{k}: {v}")).collect();
            outln!(
                "{:18} {:7} {:6.0}% {:8.1}s {:6.1}s {:5.1}s {:5.1}s {:7.1} {:11.2} {:9.1}/{:4.1} deg  {}",
                r.part,
                r.cycles,
                100.0 * r.success_rate,
                r.cycle_time_s.mean,
                r.cycle_time_s.median,
                r.cycle_time_s.p95,
                r.cycle_time_s.max,
                r.pushes_mean,
                r.overshoots_per_cycle,
                r.angular_error_below_1mm_deg,
                r.angular_error_deg,
                if faults.is_empty() { "none".to_string() } else { faults.join(", ") }
            )?;
        }
    }
    Ok(Finished::good_if(rows.iter().all(|r| r.centered == r.cycles)))
}
