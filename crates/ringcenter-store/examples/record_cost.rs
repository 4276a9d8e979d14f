//! What recording costs a cycle: for seeded cycles of each part, the time to run the cycle on
//! the twin, to prepare its record (feed-forward analysis, CBOR, zstd, hashes) and to write it
//! (one immediate transaction, synchronous = FULL: a sync per cycle), one after the other in
//! one thread. Each as the thread's CPU time (what a batch's workers share, whatever else the
//! machine runs) and, for the write, its wall time too (the sync waits for the disk, and a
//! batch's other worker computes meanwhile).
//!
//!     cargo run --release -p ringcenter-store --example record_cost -- CYCLES [PART...]

use ringcenter_presets::{load_part, load_station};
use ringcenter_runner::run::{random_offset, run_cycle, RunSpec};
use ringcenter_station::CycleConfig;
use ringcenter_store::{NewCycle, Prepared, Store};
use std::time::Instant;

/// This thread's CPU time, s.
fn cpu() -> f64 {
    let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cycles: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(10);
    let parts: Vec<String> = if args.len() > 1 { args[1..].to_vec() } else { (1..=4).map(|i| format!("thesis-part-{i}")).collect() };
    let dir = tempfile::tempdir().unwrap();
    let mut store = Store::open(&dir.path().join("cost.sqlite")).unwrap();
    let station = load_station("thesis-prototype").unwrap();
    let (mut run_all, mut prep_all, mut write_all, mut wall_all) = (0.0, 0.0, 0.0, 0.0);
    println!("part               cycles  run [ms CPU]  prepare [ms CPU]  write [ms CPU]  write [ms wall]  record/run (CPU)");
    for name in &parts {
        let part = load_part(name).unwrap();
        let config = CycleConfig::new(&station, &part);
        let (mut run, mut prep, mut write, mut wall) = (0.0, 0.0, 0.0, 0.0);
        for k in 0..cycles {
            let seed = ringcenter_runner::batch::cycle_seed(1, &part.name, k);
            let (offset, direction) = random_offset(seed, 1e-3, 20e-3);
            let spec = RunSpec {
                station: station.clone(),
                part: part.clone(),
                true_part: None,
                config: config.clone(),
                seed,
                offset,
                direction,
                pacing: Default::default(),
                injections: Vec::new(),
            };
            let t = cpu();
            let out = run_cycle(&spec).unwrap();
            run += cpu() - t;
            let t = cpu();
            let prepared = Prepared::new(&NewCycle::of_run(&spec, &out, None, ringcenter_store::utc::now_ms())).unwrap();
            prep += cpu() - t;
            let (t, w) = (cpu(), Instant::now());
            store.insert(&prepared).unwrap();
            write += cpu() - t;
            wall += w.elapsed().as_secs_f64();
        }
        let n = cycles as f64;
        println!(
            "{name:18} {cycles:6}  {:12.1}  {:16.2}  {:14.2}  {:15.2}  {:15.1} %",
            run / n * 1e3,
            prep / n * 1e3,
            write / n * 1e3,
            wall / n * 1e3,
            (prep + write) / run * 100.0
        );
        (run_all, prep_all, write_all, wall_all) = (run_all + run, prep_all + prep, write_all + write, wall_all + wall);
    }
    println!(
        "all: recording costs {:.1} % of the cycles' CPU time ({:.1} % preparing, {:.1} % writing); the writes' wall time is {:.1} % of it",
        (prep_all + write_all) / run_all * 100.0,
        prep_all / run_all * 100.0,
        write_all / run_all * 100.0,
        wall_all / run_all * 100.0
    );
}
