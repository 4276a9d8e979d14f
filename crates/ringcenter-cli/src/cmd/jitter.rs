//! `ringcenter jitter`: how late this machine wakes a periodic real-time loop (the cyclictest
//! idea: absolute-deadline sleeps at a rate, under SCHED_FIFO where permitted, a histogram of
//! the wake-up latency and its worst case); with `--cycle`, a centring cycle on the twin on
//! the real-time executor and that executor's own histograms.

use crate::exit::{bad_input, Finished, Outcome};
use crate::out::outln;
use clap::Args;
use ringcenter_presets::{load_part, load_station};
use ringcenter_runner::run::{random_offset, run_cycle_rt, RunSpec};
use ringcenter_station::executor_rt::{link, RtOptions, Timing, MAX_SPEED};
use ringcenter_station::rt::clock::Periodic;
use ringcenter_station::rt::histogram::{Histogram, Summary};
use ringcenter_station::rt::privileges;
use ringcenter_station::CycleConfig;

/// Measure the wake-up latency of a periodic loop at a rate (and, with --cycle, the real-time
/// executor's timing in a centring cycle on the twin).
#[derive(Args)]
pub struct JitterArgs {
    /// Loop rate, Hz (1 to 10000).
    #[arg(long, default_value_t = 100.0, allow_negative_numbers = true)]
    pub rate_hz: f64,
    /// How long to loop, s (0.1 to 3600; at most 10 million wake-ups).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub seconds: f64,
    /// Instead of the bare loop, run one cycle of this part preset on the real-time executor.
    #[arg(long, value_name = "PART")]
    pub cycle: Option<String>,
    /// With --cycle: the pacing, station seconds per wall second (up to 1000).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub speed: f64,
    /// With --cycle: the seed of the part's offset and noise.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

fn row(name: &str, s: &Summary) -> String {
    format!("{name:<22} {:>9} {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>9.1}", s.count, s.min_us, s.p50_us, s.p99_us, s.p999_us, s.max_us)
}

const HEADER: &str = "                         count   min[us]   p50[us]   p99[us] p99.9[us]   max[us]";

pub fn run(a: JitterArgs) -> Outcome {
    let warning = privileges::prepare();
    if let Some(w) = &warning {
        eprintln!("{w}");
    }
    match &a.cycle {
        Some(part) => cycle(&a, part),
        None => bare(&a),
    }
}

fn bare(a: &JitterArgs) -> Outcome {
    if !(a.rate_hz >= 1.0 && a.rate_hz <= 10_000.0) {
        return Err(bad_input(format!("--rate-hz {} must lie in [1, 10000]", a.rate_hz)));
    }
    if !(a.seconds >= 0.1 && a.seconds <= 3600.0) || a.seconds * a.rate_hz > 1e7 {
        return Err(bad_input(format!("--seconds {} must lie in [0.1, 3600] with at most 10 million wake-ups at --rate-hz {}", a.seconds, a.rate_hz)));
    }
    let period_ns = (1e9 / a.rate_hz).round() as u64;
    let n = (a.seconds * a.rate_hz).round() as u64;
    let (h, fifo) = std::thread::spawn(move || {
        let fifo = privileges::set_fifo(privileges::SERVO_PRIORITY).is_ok();
        let mut h = Histogram::default();
        let mut p = Periodic::new(period_ns);
        for _ in 0..n {
            h.record(p.wait().late_ns);
        }
        (h, fifo)
    })
    .join()
    .map_err(|_| bad_input("the loop's thread panicked"))?;
    let s = h.summary();
    let misses = h.buckets().filter(|(edge, _)| *edge > period_ns).map(|(_, c)| c).sum::<u64>();
    if a.json {
        let v = serde_json::json!({ "rate_hz": a.rate_hz, "seconds": a.seconds, "fifo": fifo, "wake_latency": s, "wake_ups_later_than_a_period": misses });
        outln!("{v}")?;
        return Ok(Finished::Good);
    }
    outln!("{} wake-ups at {} Hz ({} us period), {}", s.count, a.rate_hz, period_ns / 1000, if fifo { "SCHED_FIFO 80" } else { "normal priority" })?;
    outln!("{HEADER}")?;
    outln!("{}", row("wake-up latency", &s))?;
    outln!("histogram (upper edge us: count):")?;
    for (edge, c) in h.buckets() {
        outln!("  {:>10.1}: {c}", edge as f64 * 1e-3)?;
    }
    outln!("worst case {:.1} us; {misses} wake-ups later than a whole period", s.max_us)?;
    Ok(Finished::Good)
}

fn cycle(a: &JitterArgs, part: &str) -> Outcome {
    if !(a.speed > 0.0 && a.speed <= MAX_SPEED) {
        return Err(bad_input(format!("--speed {} must lie in (0, {MAX_SPEED}]", a.speed)));
    }
    let station = load_station("thesis-prototype").map_err(|e| bad_input(e.to_string()))?;
    let part = load_part(part).map_err(|e| bad_input(e.to_string()))?;
    let config = CycleConfig::new(&station, &part);
    let (offset, direction) = random_offset(a.seed, 1e-3, 20e-3);
    let spec = RunSpec { station, part, true_part: None, config, seed: a.seed, offset, direction, pacing: Default::default(), injections: Vec::new() };
    let (_commands, mut host, target) = link(spec.config.servo_rate, a.speed);
    let (out, _) = run_cycle_rt(&spec, RtOptions { speed: a.speed, ..RtOptions::default() }, target, |_| {})
        .map_err(|e| bad_input(format!("the cycle could not run: {e}")))?;
    let t: Timing = host.timing();
    if a.json {
        outln!(
            "{}",
            serde_json::json!({ "part": spec.part.name, "seed": a.seed, "verdict": out.result.verdict, "fault": out.result.fault, "cycle_time_s": out.result.cycle_time, "timing": t })
        )?;
        return Ok(Finished::Good);
    }
    let verdict = serde_json::to_value(out.result.verdict).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default();
    outln!(
        "{} seed {}: {verdict} in {:.2} s station time, {:.2} s wall, at {} x real time ({} Hz servo, {:.0} us period)",
        spec.part.name,
        a.seed,
        out.result.cycle_time,
        out.wall_time,
        a.speed,
        t.servo_rate_hz,
        t.period_us
    )?;
    outln!(
        "servo {}, modelling {}",
        if t.servo_fifo { "SCHED_FIFO 80" } else { "normal priority" },
        if t.model_fifo { "SCHED_FIFO 70" } else { "normal priority" }
    )?;
    outln!("{HEADER}")?;
    outln!("{}", row("servo wake-up latency", &t.wake_latency))?;
    outln!("{}", row("servo tick lateness", &t.lateness))?;
    outln!("{}", row("tick", &t.tick))?;
    outln!("{}", row("  plant (twin) + read", &t.plant))?;
    outln!("{}", row("  servo task", &t.servo_task))?;
    outln!("{}", row("  comm task", &t.comm_task))?;
    outln!("{}", row("model wake-up latency", &t.model_wake_latency))?;
    outln!("{}", row("model task", &t.model_task))?;
    outln!("{}", row("plan task", &t.plan_task))?;
    let allocs = t.servo_allocations.map_or("not counted".to_string(), |n| n.to_string());
    outln!(
        "{} ticks, {} overruns (tick longer than the period), {} deadline misses; servo-thread allocations {allocs}",
        t.ticks,
        t.overruns,
        t.deadline_misses
    )?;
    Ok(Finished::Good)
}
