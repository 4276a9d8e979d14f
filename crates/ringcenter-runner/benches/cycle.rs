//! Speed of the centering cycle on the twin (issue 13, Simulation): CPU time per cycle of each
//! thesis part on one thread, against a reference measured in the same run, and the 4-part
//! batch's throughput.
//!
//! CPU time (the thread's own clock, `CLOCK_THREAD_CPUTIME_ID`) is steadier than wall time on
//! a shared machine; what still varies with the machine (its clock, its caches, the other
//! engineers' load on them) the reference shows: the planner's 1-D reaction model
//! (`planning::reaction::simulate`, 1 s of the 18.9 kg push at 600 mm/min as in the sim's
//! `speed` bench, 20 times), a fixed piece of work in the same run, so `cycle / reference` compares runs
//! across machines and days. The cycles are the batch's own (`cycle_seed(1000, part, k)`,
//! offsets 1-20 mm), the same ones every run. Goal: 1000 cycles a minute on 2 cores, i.e.
//! at most 120 ms of CPU per cycle over the four parts.
//!
//! Run: `cargo bench -p ringcenter-runner --bench cycle` (plain harness); `-- N` sets the
//! cycles per part (default 8). Prints one line per part, the reference, and the batch.

use ringcenter_core::planning::reaction::{simulate, ConstantVelocity, ReactionParams};
use ringcenter_presets::{load_part, load_station};
use ringcenter_runner::batch::cycle_seed;
use ringcenter_runner::run::{random_offset, run_cycle, RunSpec};
use ringcenter_runner::{run_batch, BatchSpec};
use ringcenter_station::executor::Pacing;
use ringcenter_station::CycleConfig;
use std::hint::black_box;
use std::time::Instant;

const PARTS: [&str; 4] = ["thesis-part-1", "thesis-part-2", "thesis-part-3", "thesis-part-4"];
const SEED: u64 = 1000;

/// This thread's CPU time, s.
fn thread_cpu() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `ts` is a valid timespec the call writes into; the clock id is a constant.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    assert_eq!(rc, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID) failed");
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// CPU ms of the reaction-model reference (20 runs of the push, some ten ms): the best of 5,
/// the least disturbed.
fn reference_ms() -> f64 {
    let p = ReactionParams::thesis(18.9);
    (0..5)
        .map(|_| {
            let t0 = thread_cpu();
            for _ in 0..20 {
                black_box(simulate(&p, &ConstantVelocity(600.0 / 6e4), 1.0, None, None).unwrap());
            }
            (thread_cpu() - t0) * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let cycles: usize = std::env::args().skip(1).find_map(|a| a.parse().ok()).unwrap_or(8);
    let station = load_station("thesis-prototype").unwrap();
    let reference_before = reference_ms();
    println!("{:14} {:>7} {:>12} {:>14} {:>12}", "part", "cycles", "sim s/cycle", "CPU ms/cycle", "/ reference");
    let mut per_part = Vec::new();
    for name in PARTS {
        let part = load_part(name).unwrap();
        let config = CycleConfig::new(&station, &part);
        let (mut sim, mut cpu) = (0.0, 0.0);
        for k in 0..cycles {
            let seed = cycle_seed(SEED, name, k);
            let (offset, direction) = random_offset(seed, 1e-3, 20e-3);
            let spec = RunSpec {
                station: station.clone(),
                part: part.clone(),
                true_part: None,
                config: config.clone(),
                seed,
                offset,
                direction,
                pacing: Pacing::default(),
                injections: Vec::new(),
            };
            let t0 = thread_cpu();
            sim += black_box(run_cycle(&spec).unwrap()).result.total_time;
            cpu += thread_cpu() - t0;
        }
        per_part.push((name, sim / cycles as f64, cpu * 1e3 / cycles as f64));
    }
    // The reference before and after the parts: the slower of the two (the machine's state
    // over the parts' run lies between them).
    let reference = reference_before.max(reference_ms());
    for (name, sim, ms) in &per_part {
        println!("{name:14} {cycles:7} {sim:12.2} {ms:14.1} {:11.1}x", ms / reference);
    }
    let mean = per_part.iter().map(|p| p.2).sum::<f64>() / per_part.len() as f64;
    println!("{:14} {:7} {:>12} {:14.1} {:11.1}x", "mean", cycles * PARTS.len(), "", mean, mean / reference);
    println!("reference: planning::reaction::simulate, 20 x 1 s of the 18.9 kg push at 600 mm/min: {reference:.2} ms CPU");
    println!("from CPU time: {:.0} cycles/min on 2 cores (goal 1000)", 2.0 * 60e3 / mean);

    let parts = PARTS.iter().map(|p| {
        let part = load_part(p).unwrap();
        let config = CycleConfig::new(&station, &part);
        (part, config)
    });
    let spec = BatchSpec { station: station.clone(), parts: parts.collect(), cycles, seed: SEED, offset_min: 1e-3, offset_max: 20e-3, start_parked: false };
    let t0 = Instant::now();
    run_batch(&spec, &|| {}).unwrap();
    let wall = t0.elapsed().as_secs_f64();
    let n = cycles * PARTS.len();
    println!(
        "batch of {n} cycles on {} threads: wall {wall:.2} s, {:.0} cycles/min (wall time: depends on the machine's other load)",
        rayon::current_num_threads(),
        n as f64 / wall * 60.0
    );
}
