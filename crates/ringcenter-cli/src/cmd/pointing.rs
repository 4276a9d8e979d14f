//! `ringcenter pointing`: step responses of a friction-afflicted axis (the PPR paper's
//! ball-screw table by default) under the PPR law or a PID, the paper's figures of merit, the
//! 80-candidate PID search, and the report of the paper's Fig 14 and 15 for our plant
//! (PPR paper sec. 4; SEED-NOTES section 8).

use crate::exit::{bad_input, io, Finished, Outcome};
use crate::out::outln;
use clap::{Args, ValueEnum};
use ringcenter_core::control::{PidGains, PprParams};
use ringcenter_report::html::Page;
use ringcenter_report::plot::Plot;
use ringcenter_runner::output::{SCHEMA_VERSION, SOFTWARE_VERSION};
use ringcenter_sim::ballscrew::pointing::check_step;
use ringcenter_sim::ballscrew::tune::{OVERSHOOT_LIMIT_PCT, OVERSHOOT_WEIGHT_S_PER_PCT, PAPER_STEPS, UNSETTLED_PENALTY_S};
use ringcenter_sim::ballscrew::{run_step, tune_pid_with_progress, BallScrewParams, Candidate, Controller, StepMetrics, StepRun};
use schemars::JsonSchema;
use serde::Serialize;
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Law {
    /// Proportional-pulse-ramp (the paper's Table 2).
    Ppr,
    /// PID (default gains: the paper's best, K_p 1, K_i 10, K_d 0.003).
    Pid,
}

/// Point the axis by steps from rest and report settling, overshoot and final error.
///
/// Exit code 1 when a step never settles within 1 um (or, with --tune-pid, no candidate
/// qualifies).
#[derive(Args)]
pub struct PointingArgs {
    /// Control law (default ppr).
    #[arg(long, value_enum)]
    controller: Option<Law>,
    /// Proportional gain, V/mm (PPR and PID; paper: 1).
    #[arg(long, allow_negative_numbers = true)]
    kp: Option<f64>,
    /// Integral gain, V/(mm s) (PID only, or with --report the PID it compares; paper's best: 10).
    #[arg(long, allow_negative_numbers = true)]
    ki: Option<f64>,
    /// Derivative gain, V s/mm (PID only, or with --report the PID it compares; paper's best:
    /// 0.003).
    #[arg(long, allow_negative_numbers = true)]
    kd: Option<f64>,
    /// Steps from rest at home, mm, comma-separated; each is its own run (default: the
    /// paper's 0.05, 0.1, 0.2 both ways). Targets must stay inside the sensor's range.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    step_mm: Vec<f64>,
    /// Load on the table, kg (the paper's 20 kgw test raises T_s 12 %, T_c 5 %, J and D 2 %).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    load_kg: f64,
    /// Seed of the breakaway spread along the travel and of the sensor noise.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = crate::values::seed)]
    seed: u64,
    /// Length of each run, s.
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    duration_s: f64,
    /// Axis preset: a built-in name or a TOML file.
    #[arg(long, default_value = "ppr-ballscrew")]
    axis: String,
    /// Run the paper's 80-candidate PID search instead and rank the candidates.
    #[arg(long)]
    tune_pid: bool,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Write every sample of every run (position, command, PPR region) to this CSV file.
    #[arg(long, value_name = "FILE.csv")]
    csv: Option<PathBuf>,
    /// Write an HTML report with the responses and control efforts of PPR and PID (Fig 14, 15);
    /// with --tune-pid, the ranking of the candidates.
    #[arg(long, value_name = "FILE.html")]
    report: Option<PathBuf>,
}

impl PointingArgs {
    /// Flags the chosen mode would not use: refused, so that none is ignored silently.
    fn check_flags(&self) -> anyhow::Result<()> {
        let given = |name: &str, v: Option<f64>| v.map(|v| format!("{name} {v}"));
        if self.tune_pid {
            let unused: Vec<String> = [given("--kp", self.kp), given("--ki", self.ki), given("--kd", self.kd)]
                .into_iter()
                .flatten()
                .chain(self.controller.map(|_| "--controller".to_string()))
                .chain(self.csv.as_ref().map(|p| format!("--csv {}", p.display())))
                .collect();
            if !unused.is_empty() {
                return Err(bad_input(format!(
                    "{}: not used by --tune-pid, which searches the paper's 80 PID gain sets; drop it, or drop --tune-pid to run one law",
                    unused.join(", ")
                )));
            }
        } else if self.controller.unwrap_or(Law::Ppr) == Law::Ppr && self.report.is_none() {
            let pid_only: Vec<String> = [given("--ki", self.ki), given("--kd", self.kd)].into_iter().flatten().collect();
            if !pid_only.is_empty() {
                return Err(bad_input(format!(
                    "{} {} --controller is ppr{}, which takes only --kp: add --controller pid, or --report FILE.html to compare PPR with that PID",
                    pid_only.join(" and "),
                    if pid_only.len() == 1 { "is a PID gain, and" } else { "are PID gains, and" },
                    if self.controller.is_none() { " (the default)" } else { "" }
                )));
            }
        }
        Ok(())
    }
}

/// `ringcenter pointing --json`: the step responses of one law.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct PointingDocument {
    /// Version of this document's shape (see `ringcenter schema pointing`).
    pub schema_version: u32,
    /// The software that made the document: version and, built from a checkout, git commit.
    pub software_version: String,
    /// ppr or pid.
    pub controller: String,
    /// Axis preset name.
    pub axis: String,
    /// Load on the table, kg.
    pub load_kg: f64,
    /// Seed of the breakaway spread and the sensor noise.
    pub seed: u64,
    /// Length of each run, s.
    pub duration_s: f64,
    /// One record per step, in the order given.
    pub steps: Vec<StepRecord>,
}

/// The figures of merit of one step from rest (PPR paper sec. 4).
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct StepRecord {
    /// The step, mm.
    pub step_mm: f64,
    /// Time after which the error stays within 1 um to the end of the run, s; null if it never does.
    pub settling_time_s: Option<f64>,
    /// Largest excursion beyond the target, % of the step.
    pub overshoot_pct: f64,
    /// Final error, target minus position, um.
    pub final_error_um: f64,
    /// Largest |error| from the settling time to the end, um; null if the step never settled.
    pub max_error_after_settle_um: Option<f64>,
}

impl From<&StepMetrics> for StepRecord {
    fn from(m: &StepMetrics) -> StepRecord {
        StepRecord {
            step_mm: m.step * 1e3,
            settling_time_s: m.settling_time,
            overshoot_pct: m.overshoot_pct(),
            final_error_um: m.final_error * 1e6,
            max_error_after_settle_um: m.max_error_after_settle.map(|e| e * 1e6),
        }
    }
}

/// `ringcenter pointing --tune-pid --json`: the 80-candidate PID search.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct TuneDocument {
    /// Version of this document's shape (see `ringcenter schema pointing-tune-pid`).
    pub schema_version: u32,
    /// The software that made the document: version and, built from a checkout, git commit.
    pub software_version: String,
    /// Axis preset name.
    pub axis: String,
    /// Load on the table, kg.
    pub load_kg: f64,
    /// Seed of the breakaway spread and the sensor noise.
    pub seed: u64,
    /// Length of each run, s.
    pub duration_s: f64,
    /// How the candidates are ranked.
    pub objective: String,
    /// The first-ranked candidate.
    pub best: CandidateRecord,
    /// Rank of the paper's K_p 1, K_i 10, K_d 0.003, from 1.
    pub paper_candidate_rank: usize,
    pub paper_candidate: CandidateRecord,
    /// Every candidate, best first.
    pub candidates: Vec<CandidateRecord>,
}

/// One PID gain set of the search.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct CandidateRecord {
    /// K_p, V/mm.
    pub kp: f64,
    /// K_i, V/(mm s).
    pub ki: f64,
    /// K_d, V s/mm.
    pub kd: f64,
    /// Mean cost over the steps, s (see `objective`).
    pub objective: f64,
    /// No step overshoots by more than the limit.
    pub qualifies: bool,
    /// Slowest settling over the steps, s; null if any step never settles.
    pub worst_settling_time_s: Option<f64>,
    /// Largest overshoot over the steps, %.
    pub worst_overshoot_pct: f64,
    /// The candidate's steps.
    pub steps: Vec<StepRecord>,
}

impl From<&Candidate> for CandidateRecord {
    fn from(c: &Candidate) -> CandidateRecord {
        CandidateRecord {
            kp: c.kp_v_per_mm,
            ki: c.ki_v_per_mm_s,
            kd: c.kd_v_s_per_mm,
            objective: c.objective,
            qualifies: c.qualifies(),
            worst_settling_time_s: c.worst_settling(),
            worst_overshoot_pct: c.worst_overshoot_pct(),
            steps: c.steps.iter().map(StepRecord::from).collect(),
        }
    }
}

fn gain(name: &str, v: Option<f64>, default: f64, max: f64) -> anyhow::Result<f64> {
    let v = v.unwrap_or(default);
    if !(v.is_finite() && (0.0..=max).contains(&v)) {
        return Err(bad_input(format!("{name} {v}: must be a finite number between 0 and {max}")));
    }
    Ok(v)
}

fn fmt_opt(v: Option<f64>, scale: f64, digits: usize) -> String {
    v.map(|x| format!("{:.*}", digits, x * scale)).unwrap_or_else(|| "never".into())
}

pub fn run(a: PointingArgs) -> Outcome {
    let preset = ringcenter_presets::load_axis(&a.axis).map_err(|e| bad_input(e.to_string()))?;
    let params = BallScrewParams::from_preset(&preset, a.load_kg).map_err(|e| bad_input(e.to_string()))?;
    let steps: Vec<f64> = if a.step_mm.is_empty() { PAPER_STEPS.to_vec() } else { a.step_mm.iter().map(|s| s * 1e-3).collect() };
    let duration = a.duration_s;
    for &s in &steps {
        check_step(&params, s, duration).map_err(|e| bad_input(format!("--step-mm / --duration-s: {e}")))?;
    }
    a.check_flags()?;
    if a.tune_pid {
        return tune(&a, &params, &steps);
    }
    let kp = gain("--kp", a.kp, 1.0, 100.0)?;
    let ki = gain("--ki", a.ki, 10.0, 1000.0)?;
    let kd = gain("--kd", a.kd, 0.003, 1.0)?;
    let pid = Controller::Pid(PidGains::per_mm(kp, ki, kd));
    let ppr = Controller::Ppr(PprParams { kp: kp * 1e3, ..PprParams::PAPER });
    let law = a.controller.unwrap_or(Law::Ppr);
    let chosen = match law {
        Law::Ppr => ppr,
        Law::Pid => pid,
    };
    let runs = run_all(&params, &chosen, &steps, duration, a.seed)?;
    if let Some(path) = &a.csv {
        write_csv(path, &runs)?;
    }
    if let Some(path) = &a.report {
        // Fig 14 and 15 compare both laws, so the report runs the other one too.
        let (ppr_runs, pid_runs) = match law {
            Law::Ppr => (runs.clone(), run_all(&params, &pid, &steps, duration, a.seed)?),
            Law::Pid => (run_all(&params, &ppr, &steps, duration, a.seed)?, runs.clone()),
        };
        write_report(path, &params, &ppr_runs, &pid_runs, (kp, ki, kd), a.seed)?;
    }
    if a.json {
        let doc = PointingDocument {
            schema_version: SCHEMA_VERSION,
            software_version: SOFTWARE_VERSION.to_string(),
            controller: chosen.name().to_string(),
            axis: params.name.clone(),
            load_kg: a.load_kg,
            seed: a.seed,
            duration_s: duration,
            steps: runs.iter().map(|r| StepRecord::from(&r.metrics)).collect(),
        };
        outln!("{}", serde_json::to_string(&doc)?)?;
    } else {
        outln!("{} on {} (load {} kg, seed {}), {} s per step", chosen.name(), params.name, a.load_kg, a.seed, duration)?;
        outln!("{:>9} {:>11} {:>10} {:>12} {:>14}", "step_mm", "settle_s", "overshoot%", "final_err_um", "max_after_um")?;
        for r in &runs {
            let m = &r.metrics;
            outln!(
                "{:>9.3} {:>11} {:>10.2} {:>12.3} {:>14}",
                m.step * 1e3,
                fmt_opt(m.settling_time, 1.0, 3),
                m.overshoot_pct(),
                m.final_error * 1e6,
                fmt_opt(m.max_error_after_settle, 1e6, 3)
            )?;
        }
    }
    Ok(Finished::good_if(runs.iter().all(|r| r.metrics.settling_time.is_some())))
}

fn run_all(params: &BallScrewParams, c: &Controller, steps: &[f64], duration: f64, seed: u64) -> anyhow::Result<Vec<StepRun>> {
    steps.iter().map(|&s| run_step(params, c, s, duration, seed, None).map_err(|e| bad_input(e.to_string()))).collect()
}

fn write_csv(path: &Path, runs: &[StepRun]) -> anyhow::Result<()> {
    let failed = |e: &dyn std::fmt::Display| io("--csv", path, e);
    let mut w = csv::Writer::from_path(path).map_err(|e| failed(&e))?;
    w.write_record(["controller", "step_mm", "time_s", "target_um", "position_um", "measured_um", "command_v", "region", "held_term_v"])?;
    for r in runs {
        for s in &r.samples {
            w.write_record([
                r.controller.name().to_string(),
                format!("{}", r.metrics.step * 1e3),
                format!("{:.3}", s.time),
                format!("{:.4}", s.target * 1e6),
                format!("{:.4}", s.position * 1e6),
                format!("{:.4}", s.measured * 1e6),
                format!("{:.6}", s.command),
                s.region.map(|g| g.to_string()).unwrap_or_default(),
                format!("{:.6}", s.held_term),
            ])
            .map_err(|e| failed(&e))?;
        }
    }
    w.flush().map_err(|e| failed(&e))
}

fn metrics_rows(runs: &[StepRun]) -> Vec<Vec<String>> {
    runs.iter()
        .map(|r| {
            let m = &r.metrics;
            vec![
                r.controller.name().into(),
                format!("{:.3}", m.step * 1e3),
                fmt_opt(m.settling_time, 1.0, 3),
                format!("{:.2}", m.overshoot_pct()),
                format!("{:.3}", m.final_error * 1e6),
                fmt_opt(m.max_error_after_settle, 1e6, 3),
            ]
        })
        .collect()
}

fn write_report(path: &Path, params: &BallScrewParams, ppr: &[StepRun], pid: &[StepRun], gains: (f64, f64, f64), seed: u64) -> anyhow::Result<()> {
    let mut page = Page::new("Pointing under stick-slip: PPR against PID")
        .text("Step responses of the PPR paper's ball-screw table (Table 1) in the digital twin, as the paper's Fig 14 (responses) and Fig 15 (control efforts) show them for the real table. Error is target minus true position.")
        .kv(&[
            ("axis", params.name.clone()),
            ("load", format!("{} kg", params.load_kg)),
            ("seed", seed.to_string()),
            ("PID gains", format!("K_p {} V/mm, K_i {} V/(mm s), K_d {} V s/mm", gains.0, gains.1, gains.2)),
            ("PPR", "Table 2: K_p 1 V/mm, V_s 0.05 mm/s, E_p 3 um, E_r 0.5 um, u_p 0.1 V, S_r 1 mV/sample".into()),
        ]);
    let headers = ["law", "step mm", "settling s", "overshoot %", "final error um", "max after settle um"];
    let mut rows = metrics_rows(ppr);
    rows.extend(metrics_rows(pid));
    page = page.heading("Figures of merit").table(&headers, rows);
    page = page.heading("Fig 14: responses (position normalised by the step)");
    for (name, runs) in [("PPR", ppr), ("PID", pid)] {
        let mut plot = Plot::new(&format!("{name}: y / step"), "time (s)", "y / step");
        for r in runs {
            let pts: Vec<(f64, f64)> = r.samples.iter().map(|s| (s.time, s.position / s.target)).collect();
            plot = plot.line(&format!("{:+.2} mm", r.metrics.step * 1e3), &pts);
        }
        page = page.svg(plot.to_svg());
    }
    page = page.heading("Error near the target");
    for (name, runs) in [("PPR", ppr), ("PID", pid)] {
        let mut plot = Plot::new(&format!("{name}: error (um), clipped to +-10 um"), "time (s)", "error (um)");
        for r in runs {
            let pts: Vec<(f64, f64)> = r.samples.iter().map(|s| (s.time, ((s.target - s.position) * 1e6).clamp(-10.0, 10.0))).collect();
            plot = plot.line(&format!("{:+.2} mm", r.metrics.step * 1e3), &pts);
        }
        page = page.svg(plot.to_svg());
    }
    page = page.heading("Fig 15: control efforts");
    for (name, runs) in [("PPR", ppr), ("PID", pid)] {
        for r in runs {
            let pts: Vec<(f64, f64)> = r.samples.iter().map(|s| (s.time, s.command)).collect();
            let plot = Plot::new(&format!("{name} {:+.2} mm: u (V)", r.metrics.step * 1e3), "time (s)", "u (V)").line("u", &pts);
            page = page.svg(plot.to_svg());
        }
    }
    std::fs::write(path, page.render()).map_err(|e| io("--report", path, e))
}

fn tune(a: &PointingArgs, params: &BallScrewParams, steps: &[f64]) -> Outcome {
    let grid = ringcenter_sim::ballscrew::PAPER_KP.len() * ringcenter_sim::ballscrew::PAPER_KI.len() * ringcenter_sim::ballscrew::PAPER_KD.len();
    let bar = crate::progress::bar(grid as u64, "PID candidates", a.json);
    let result = tune_pid_with_progress(params, steps, a.duration_s, a.seed, &|| bar.inc(1)).map_err(|e| bad_input(e.to_string()))?;
    bar.finish_and_clear();
    let objective = format!(
        "a candidate overshooting any step by more than {OVERSHOOT_LIMIT_PCT} % is disqualified (travel past the target is a fault in pointing); the rest by the mean over the steps of settling time (s, within 1 um to the end) + {OVERSHOOT_WEIGHT_S_PER_PCT} s per % overshoot; a step that never settles costs the run length + {UNSETTLED_PENALTY_S} s"
    );
    let paper_rank = result
        .candidates
        .iter()
        .position(|c| c.kp_v_per_mm == 1.0 && c.ki_v_per_mm_s == 10.0 && c.kd_v_s_per_mm == 0.003)
        .expect("the paper's gains are on the grid");
    if let Some(path) = &a.report {
        let rows = result
            .candidates
            .iter()
            .enumerate()
            .map(|(i, c)| {
                vec![
                    (i + 1).to_string(),
                    format!("{}", c.kp_v_per_mm),
                    format!("{}", c.ki_v_per_mm_s),
                    format!("{}", c.kd_v_s_per_mm),
                    format!("{:.3}", c.objective),
                    fmt_opt(c.worst_settling(), 1.0, 3),
                    format!("{:.1}", c.worst_overshoot_pct()),
                    if c.qualifies() { "yes".into() } else { "no (overshoot)".into() },
                ]
            })
            .collect();
        let page = Page::new("PID search: 80 candidates")
            .text(&format!("Objective: {objective}."))
            .table(&["rank", "K_p V/mm", "K_i V/(mm s)", "K_d V s/mm", "objective s", "worst settling s", "worst overshoot %", "qualifies"], rows);
        std::fs::write(path, page.render()).map_err(|e| io("--report", path, e))?;
    }
    if a.json {
        let doc = TuneDocument {
            schema_version: SCHEMA_VERSION,
            software_version: SOFTWARE_VERSION.to_string(),
            axis: params.name.clone(),
            load_kg: params.load_kg,
            seed: a.seed,
            duration_s: a.duration_s,
            objective: objective.clone(),
            best: CandidateRecord::from(result.best()),
            paper_candidate_rank: paper_rank + 1,
            paper_candidate: CandidateRecord::from(&result.candidates[paper_rank]),
            candidates: result.candidates.iter().map(CandidateRecord::from).collect(),
        };
        outln!("{}", serde_json::to_string(&doc)?)?;
    } else {
        outln!("PID search on {} (load {} kg, seed {}): {objective}", params.name, params.load_kg, a.seed)?;
        outln!("{:>4} {:>5} {:>5} {:>6} {:>10} {:>10} {:>11} {:>10}", "rank", "kp", "ki", "kd", "objective", "worst_set", "worst_os%", "qualifies")?;
        for (i, c) in result.candidates.iter().enumerate().take(10) {
            outln!(
                "{:>4} {:>5} {:>5} {:>6} {:>10.3} {:>10} {:>11.1} {:>10}",
                i + 1,
                c.kp_v_per_mm,
                c.ki_v_per_mm_s,
                c.kd_v_s_per_mm,
                c.objective,
                fmt_opt(c.worst_settling(), 1.0, 3),
                c.worst_overshoot_pct(),
                if c.qualifies() { "yes" } else { "no" }
            )?;
        }
        let paper = &result.candidates[paper_rank];
        outln!(
            "the paper's K_p 1, K_i 10, K_d 0.003 ranks {} of 80 (objective {:.3}, worst settling {}, worst overshoot {:.1} %{})",
            paper_rank + 1,
            paper.objective,
            fmt_opt(paper.worst_settling(), 1.0, 3),
            paper.worst_overshoot_pct(),
            if paper.qualifies() { "" } else { ", disqualified" }
        )?;
    }
    Ok(Finished::good_if(result.best().qualifies()))
}
