//! Speed of the centering cycle on the twin (issue 4): wall time of one simulated cycle of each
//! thesis part as a real-time factor (simulated cycle time / wall time, single thread; goal
//! 200x), and batch throughput on all cores. Plain harness: `cargo bench -p ringcenter-runner
//! --bench cycle`. Best and median of 5 repetitions of 8 seeded cycles per part.

use ringcenter_presets::{load_part, load_station};
use ringcenter_runner::run::{random_offset, run_cycle, RunSpec};
use ringcenter_runner::{run_batch, BatchSpec};
use ringcenter_station::executor::Pacing;
use ringcenter_station::CycleConfig;
use std::time::Instant;

fn main() {
    let station = load_station("thesis-prototype").unwrap();
    let parts = ["thesis-part-1", "thesis-part-2", "thesis-part-3", "thesis-part-4"];
    println!("{:14} {:>12} {:>12} {:>10} {:>10}", "part", "sim s/cycle", "wall ms", "RT best", "RT median");
    for name in parts {
        let part = load_part(name).unwrap();
        let config = CycleConfig::new(&station, &part);
        let mut factors = Vec::new();
        let (mut sim_total, mut wall_best) = (0.0, f64::MAX);
        for _rep in 0..5 {
            let (mut sim, t0) = (0.0, Instant::now());
            for k in 0..8u64 {
                let (offset, direction) = random_offset(100 + k, 1e-3, 20e-3);
                let spec = RunSpec {
                    station: station.clone(),
                    part: part.clone(),
                    true_part: None,
                    config: config.clone(),
                    seed: 100 + k,
                    offset,
                    direction,
                    pacing: Pacing::default(),
                    injections: Vec::new(),
                };
                sim += run_cycle(&spec).unwrap().result.total_time;
            }
            let wall = t0.elapsed().as_secs_f64();
            factors.push(sim / wall);
            sim_total = sim / 8.0;
            wall_best = wall_best.min(wall / 8.0);
        }
        factors.sort_by(|a, b| a.total_cmp(b));
        println!("{:14} {:12.2} {:12.1} {:9.0}x {:9.0}x", name, sim_total, wall_best * 1e3, factors[4], factors[2]);
    }
    let parts = parts.iter().map(|p| {
        let part = load_part(p).unwrap();
        let c = CycleConfig::new(&station, &part);
        (part, c)
    });
    let spec = BatchSpec { station: station.clone(), parts: parts.collect(), cycles: 25, seed: 1, offset_min: 1e-3, offset_max: 20e-3, start_parked: false };
    let t0 = Instant::now();
    run_batch(&spec, &|| {}).unwrap();
    let wall = t0.elapsed().as_secs_f64();
    println!("batch of 100 cycles on {} threads: {:.2} s, {:.0} cycles/min", rayon::current_num_threads(), wall, 100.0 / wall * 60.0);
}
