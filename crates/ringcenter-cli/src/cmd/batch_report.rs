//! The HTML report of a batch (`ringcenter batch --report`): per part, the verdict counts (ok /
//! not ok / not decidable, false accepts), the histograms of cycle time, pushes and final true
//! offset (the tolerance marked), a Pareto of the faults, and the cycles that did not end ok
//! within the tolerance, with what reruns them. A view of the batch's
//! per-cycle records and statistics (`ringcenter_runner::run_batch_cycles`), with the numbers
//! `batch --json` prints. docs/reports.md says what each chart shows.

use anyhow::Context;
use ringcenter_report::html::{Figure, Page, Tone};
use ringcenter_report::plot::{histogram_bins, Plot};
use ringcenter_report::polar::TOLERANCE_COLOUR;
use ringcenter_report::svg::Dash;
use ringcenter_runner::{BatchSpec, CycleRecord, PartBatch};
use std::path::Path;

const GOOD: &str = "#237a2b";
const NEGATIVE: &str = "#e08a1e";
const FAULT: &str = "#b3202a";
const BARS: &str = "#4c78a8";

fn verdict_chart(p: &PartBatch) -> String {
    let v = &p.stats.verdicts;
    let names = ["ok", "not ok", "not decidable"];
    let mut plot = Plot::new("Verdicts", "", "cycles").categories(&names).integer_y().size(380.0, 260.0);
    for (k, (count, colour)) in [(v.ok, GOOD), (v.not_ok, FAULT), (v.not_decidable, NEGATIVE)].into_iter().enumerate() {
        plot = plot.bars("", &[(k as f64, count as f64)], 0.7).colour(colour).labels(vec![count.to_string()]);
    }
    if p.stats.false_accepts > 0 {
        plot = plot.note(&format!("{} false accepts (ok, truth outside)", p.stats.false_accepts));
    }
    plot.to_svg()
}

/// Cycles a fault stopped.
fn faulted(p: &PartBatch) -> usize {
    p.cycles.iter().filter(|c| c.fault.is_some()).count()
}

fn histogram(title: &str, x_label: &str, values: &[f64], integer: bool, from_zero: bool) -> Plot {
    let (bins, width) = histogram_bins(values, 12, integer, from_zero);
    let plot = Plot::new(title, x_label, "cycles").bars("", &bins, width).colour(BARS).integer_y().size(420.0, 260.0);
    if integer {
        plot.integer_x()
    } else {
        plot
    }
}

fn median(values: &[f64]) -> f64 {
    ringcenter_runner::TimeStats::of(values).median
}

/// The faults by count, most frequent first, with each one's count and the running share.
fn fault_pareto(p: &PartBatch) -> String {
    let mut faults: Vec<(&String, &usize)> = p.stats.faults.iter().collect();
    faults.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
    let total: usize = faults.iter().map(|f| *f.1).sum();
    let names: Vec<&str> = faults.iter().map(|f| f.0.as_str()).collect();
    let mut running = 0;
    let labels: Vec<String> = faults
        .iter()
        .map(|(_, c)| {
            running += **c;
            format!("{c} ({:.0} %)", 100.0 * running as f64 / total.max(1) as f64)
        })
        .collect();
    let bars: Vec<(f64, f64)> = faults.iter().enumerate().map(|(k, f)| (k as f64, *f.1 as f64)).collect();
    let plot = Plot::new("Faults (Pareto)", "", "cycles").integer_y().size(420.0, 260.0).empty_message(&format!("No faults in {} cycles", p.stats.cycles));
    if faults.is_empty() {
        return plot.to_svg();
    }
    plot.categories(&names).bars("", &bars, 0.7).colour(FAULT).labels(labels).note("count (cumulative share)").to_svg()
}

fn part_section(page: Page, p: &PartBatch, tolerance: f64) -> Page {
    let s = &p.stats;
    let v = &s.verdicts;
    let times: Vec<f64> = p.cycles.iter().map(|c| c.cycle_time).collect();
    let pushes: Vec<f64> = p.cycles.iter().map(|c| c.pushes as f64).collect();
    // The final offset of the cycles that ended ok: where it meets the tolerance. The others
    // are listed below the charts.
    let finals: Vec<f64> = p.cycles.iter().filter(|c| c.centered).map(|c| c.final_offset_true * 1e6).collect();
    let tol_um = tolerance * 1e6;
    let tone = if v.not_ok > 0 || s.false_accepts > 0 {
        Tone::Fault
    } else if v.not_decidable > 0 {
        Tone::Negative
    } else {
        Tone::Good
    };
    let summary = format!(
        "{} of {} ok, {} not ok ({} faults), {} not decidable; {} false accepts",
        v.ok,
        s.cycles,
        v.not_ok,
        faulted(p),
        v.not_decidable,
        s.false_accepts
    );
    let page = page.subheading(&s.part).verdict(&summary, tone);
    let time_plot = histogram("Cycle time", "cycle time, simulated (s)", &times, false, false)
        .vline(s.cycle_time_s.median, &format!("median {:.1} s", s.cycle_time_s.median), "#333", Dash::Dashed)
        .vline(s.cycle_time_s.p95, &format!("p95 {:.1} s", s.cycle_time_s.p95), "#333", Dash::Dotted);
    let push_median = median(&pushes);
    let push_plot =
        histogram("Pushes", "pushes in the cycle", &pushes, true, false).vline(push_median, &format!("median {push_median:.1}"), "#333", Dash::Dashed);
    let widest = finals.iter().fold(1.2 * tol_um, |m, v| m.max(*v));
    let final_plot = histogram("Final true offset", "final offset, true (µm)", &finals, false, true)
        .x_range(0.0, 1.05 * widest)
        .vline(tol_um, &format!("tolerance {tol_um} µm"), TOLERANCE_COLOUR, Dash::Dashed)
        .empty_message("no cycle ended ok");
    let mut page = page.figures(vec![
        Figure::new(
            verdict_chart(p),
            "The cycles' verdicts (ISO 14253-1): ok, the offset plus its guard band (2.5 combined standard uncertainties) inside the tolerance; not ok, not centred or a \
             fault; not decidable, the uncertainty too large for the tolerance. A false accept is an ok whose true offset is outside.",
        ),
        Figure::new(time_plot.to_svg(), "Simulated time from the start to the verdict (or the fault), every cycle."),
        Figure::new(push_plot.to_svg(), "Pushes each cycle made."),
        Figure::new(final_plot.to_svg(), "The simulator's true offset at the end of each cycle that ended ok, against the tolerance."),
        Figure::new(fault_pareto(p), "What stopped cycles, most frequent first."),
    ]);
    let failed: Vec<&CycleRecord> = p.cycles.iter().filter(|c| !c.centered_within_tolerance).collect();
    if !failed.is_empty() {
        let rows = failed
            .iter()
            .map(|c| {
                vec![
                    c.seed.to_string(),
                    // Every digit: a chaotic cycle started a few nanometres off ends elsewhere.
                    format!("{}", c.offset * 1e3),
                    format!("{}", c.direction.to_degrees()),
                    match (&c.fault, c.centered) {
                        (Some(f), _) => format!("not ok: fault {f}"),
                        (None, true) => "ok, true offset outside (false accept)".into(),
                        (None, false) => c.verdict.name().replace('_', " "),
                    },
                    c.pushes.to_string(),
                    format!("{:.2}", c.cycle_time),
                    format!("{:.2}", c.final_offset_true * 1e6),
                ]
            })
            .collect();
        page = page
            .text(
                "Cycles that did not end ok within the tolerance. `ringcenter run --part P --seed S --offset-mm X --direction-deg Y`, with the batch's cycle flags and the values \
                 below, runs one again (the same cycle wherever these decimals convert back to the batch's exact offset and direction, as they \
                 nearly always do).",
            )
            .table(&["seed", "offset (mm)", "direction (°)", "outcome", "pushes", "time (s)", "final offset, true (µm)"], rows);
    }
    page
}

/// Write the report of `parts`, run as `spec` says, to `path`.
pub fn write(path: &Path, spec: &BatchSpec, parts: &[PartBatch]) -> anyhow::Result<()> {
    std::fs::write(path, render(spec, parts)).with_context(|| format!("cannot write the report {}", path.display()))
}

pub fn render(spec: &BatchSpec, parts: &[PartBatch]) -> String {
    let names: Vec<&str> = parts.iter().map(|p| p.stats.part.as_str()).collect();
    let mut page = Page::new(&format!("Batch: {} cycles per part", spec.cycles)).header(&[
        ("parts", names.join(", ")),
        ("station", spec.station.name.clone()),
        ("source", format!("digital twin, batch seed {}", spec.seed)),
        ("initial offsets", format!("{}–{} mm, any direction (uniform)", spec.offset_min * 1e3, spec.offset_max * 1e3)),
        ("date", super::run_report::report_date()),
        ("software", format!("ringcenter {}", ringcenter_runner::output::software_version())),
    ]);
    let rows = parts
        .iter()
        .zip(&spec.parts)
        .map(|(p, (_, config))| {
            let (s, v) = (&p.stats, &p.stats.verdicts);
            vec![
                s.part.clone(),
                s.cycles.to_string(),
                v.ok.to_string(),
                v.not_ok.to_string(),
                v.not_decidable.to_string(),
                s.false_accepts.to_string(),
                faulted(p).to_string(),
                format!("{:.1}", s.cycle_time_s.mean),
                format!("{:.1}", s.cycle_time_s.median),
                format!("{:.1}", s.cycle_time_s.p95),
                format!("{:.2}", s.pushes_mean),
                format!("{:.2}", s.overshoots_per_cycle),
                format!("{:.2}", s.final_offset_true_um.median),
                format!("{:.2}", s.final_offset_true_um.max),
                format!("{}", config.tolerance * 1e6),
            ]
        })
        .collect();
    page = page.heading("Summary").table(
        &[
            "part",
            "cycles",
            "ok",
            "not ok",
            "not decidable",
            "false accepts",
            "faults",
            "time mean (s)",
            "median (s)",
            "p95 (s)",
            "pushes mean",
            "overshoots / cycle",
            "final offset median (µm)",
            "max (µm)",
            "tolerance (µm)",
        ],
        rows,
    );
    page = page.heading("Per part");
    for (p, (_, config)) in parts.iter().zip(&spec.parts) {
        page = part_section(page, p, config.tolerance);
    }
    page.render()
}
