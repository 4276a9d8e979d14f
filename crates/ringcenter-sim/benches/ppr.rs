//! Step rates of the PPR ball-screw twin and of the pointing laws (a small bench binary:
//! `cargo bench -p ringcenter-sim --bench ppr`). Prints one line per measurement.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use ringcenter_core::control::{Pid, PidGains, PointingLaw, Ppr, PprParams};
use ringcenter_sim::ballscrew::{run_step, BallScrew, BallScrewParams, Controller};
use std::hint::black_box;
use std::time::Instant;

fn rate(name: &str, unit: &str, n: usize, f: impl FnOnce()) {
    let t = Instant::now();
    f();
    let s = t.elapsed().as_secs_f64();
    println!("{name:<44} {:>12.0} {unit}/s  ({:.1} ns each)", n as f64 / s, 1e9 * s / n as f64);
}

fn main() {
    let p = BallScrewParams::paper(0.0).expect("built-in preset");
    let samples = 25_000;
    let mut plant = BallScrew::new(p.clone(), &mut ChaCha8Rng::seed_from_u64(1));
    let t = Instant::now();
    rate("plant: controller samples (80 RK4 steps each)", "samples", samples, || {
        for k in 0..samples {
            // Alternate pushes so the table slides, sticks and presslides.
            let u = if (k / 50) % 2 == 0 { 0.08 } else { -0.1 };
            black_box(plant.step(black_box(u)).ok());
        }
    });
    let secs = t.elapsed().as_secs_f64();
    println!("  = {:.2e} RK4 steps/s, {:.0}x real time at {} Hz", (samples * p.substeps) as f64 / secs, samples as f64 / p.sample_rate / secs, p.sample_rate);
    let n = 10_000_000;
    let mut ppr = Ppr::new(PprParams::PAPER).unwrap();
    rate("law: PPR update", "updates", n, || {
        for k in 0..n {
            black_box(ppr.update(black_box(1e-4), black_box((k % 97) as f64 * 1e-6), 0.004));
        }
    });
    let mut pid = Pid::new(PidGains::PAPER_BEST).unwrap();
    rate("law: PID update", "updates", n, || {
        for k in 0..n {
            black_box(pid.update(black_box(1e-4), black_box((k % 97) as f64 * 1e-6), 0.004));
        }
    });
    let runs = 20;
    rate("closed loop: 1 s step run with PPR (250 samples)", "runs", runs, || {
        for _ in 0..runs {
            black_box(run_step(&p, &Controller::Ppr(PprParams::PAPER), 1e-4, 1.0, 1, None).ok());
        }
    });
}
