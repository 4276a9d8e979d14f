//! Seed sweep of the PPR paper's Fig 14 and Fig 16 bands on the ball-screw twin (PPR paper
//! sec. 4; docs/pointing.md): for every seed (the breakaway spread along the travel and the
//! sensor noise) and the unloaded and 20 kgw tables, the six paper steps under the unchanged
//! Table 2 law, counted against the bands (settles within 1 um in under 0.5 s, overshoot at
//! most 1 um, final error at most 1 um). Misses are listed with their figures.
//!
//!     cargo run --release -p ringcenter-sim --example ppr_seed_sweep [-- FIRST_SEED LAST_SEED [KEY=VALUE ...]]
//!
//! KEY=VALUE overrides a plant parameter of the preset for the sensitivity scans of the
//! docs: `elastic` (elastic fraction), `damping` (sigma_1
//! as a multiple of the preset's), `stiffness` (sigma_0 as a multiple, sigma_1 with its root); and `inductance_mh`.

use ringcenter_core::control::PprParams;
use ringcenter_sim::ballscrew::tune::PAPER_STEPS;
use ringcenter_sim::ballscrew::{run_step, BallScrewParams, Controller};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: ppr_seed_sweep [FIRST_SEED LAST_SEED [KEY=VALUE ...]]";
    let (first, last) = match args.as_slice() {
        [] => (1, 10),
        [a, b, ..] => (a.parse().expect(usage), b.parse().expect(usage)),
        _ => panic!("{usage}"),
    };
    let overrides: Vec<(String, f64)> = args
        .iter()
        .skip(2)
        .map(|kv| {
            let (k, v) = kv.split_once('=').expect(usage);
            (k.to_string(), v.parse().expect(usage))
        })
        .collect();
    for load in [0.0, 20.0] {
        let mut p = BallScrewParams::paper(load).unwrap();
        for (k, v) in &overrides {
            if k == "inductance_mh" {
                p.inductance = v * 1e-3;
                continue;
            }
            let f = &mut p.friction;
            match k.as_str() {
                "elastic" => f.elastic_fraction = *v,
                "damping" => f.damping *= *v,
                "stiffness" => {
                    f.stiffness = f.stiffness.scaled(*v);
                    f.damping *= v.sqrt();
                }
                _ => panic!("unknown key {k}: {usage}"),
            }
        }
        let (mut pass, mut total, mut never) = (0, 0, 0);
        let mut worst: f64 = 0.0;
        // Settling range forward and backward, largest overshoot and final error, um.
        let mut range = [(f64::MAX, 0.0f64); 2];
        let (mut overshoot, mut final_error): (f64, f64) = (0.0, 0.0);
        for seed in first..=last {
            for s in PAPER_STEPS {
                let m = run_step(&p, &Controller::Ppr(PprParams::PAPER), s, 2.0, seed, None).unwrap().metrics;
                total += 1;
                let ok = m.settling_time.is_some_and(|t| t < 0.5) && m.overshoot <= 1e-6 && m.final_error.abs() <= 1e-6;
                if m.settling_time.is_none() {
                    never += 1;
                }
                if let Some(t) = m.settling_time {
                    worst = worst.max(t);
                    let r = &mut range[usize::from(s < 0.0)];
                    *r = (r.0.min(t), r.1.max(t));
                }
                overshoot = overshoot.max(m.overshoot * 1e6);
                final_error = final_error.max(m.final_error.abs() * 1e6);
                if ok {
                    pass += 1;
                } else {
                    println!(
                        "  miss: load {load} kg, seed {seed}, step {:+.2} mm: settling {}, overshoot {:.2} um, final {:+.2} um",
                        s * 1e3,
                        m.settling_time.map_or("never".to_string(), |t| format!("{t:.3} s")),
                        m.overshoot * 1e6,
                        m.final_error * 1e6
                    );
                }
            }
        }
        println!("load {load} kg, seeds {first}-{last}: {pass} of {total} steps meet the bands; {never} never settle; slowest settling {worst:.3} s");
        println!(
            "  settling forward {:.3}-{:.3} s, backward {:.3}-{:.3} s; largest overshoot {overshoot:.2} um, largest |final error| {final_error:.2} um",
            range[0].0, range[0].1, range[1].0, range[1].1
        );
    }
}
