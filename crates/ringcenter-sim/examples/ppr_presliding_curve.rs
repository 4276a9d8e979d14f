//! The ball-screw twin's quasi-static presliding curve, as the PPR paper's Fig 12 measures it
//! (sec. 3.5.1: displacement against command until breakaway; Table 1's K_s from its slope,
//! eq. 24; range about 3 um forward, 5 um backward): the command ramps slowly from rest on the
//! uniform table (no spread) and the table's displacement is printed at fractions of the
//! breakaway command u_s, with the displacement at breakaway and the secant gain there.
//!
//!     cargo run --release -p ringcenter-sim --example ppr_presliding_curve [-- ELASTIC_FRACTION]

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use ringcenter_sim::ballscrew::plant::Mode;
use ringcenter_sim::ballscrew::{BallScrew, BallScrewParams};

fn main() {
    let mut p = BallScrewParams::paper(0.0).unwrap().uniform();
    if let Some(a) = std::env::args().nth(1) {
        p.friction.elastic_fraction = a.parse().expect("ELASTIC_FRACTION is a number");
    }
    if let Some(a) = std::env::args().nth(2) {
        let k: f64 = a.parse().expect("STIFFNESS_MULTIPLE is a number");
        p.friction.stiffness = p.friction.stiffness.scaled(k);
        p.friction.damping *= k.sqrt();
    }
    for dir in [1.0, -1.0] {
        let mut b = BallScrew::new(p.clone(), &mut ChaCha8Rng::seed_from_u64(1));
        let u_s = p.breakaway_command(dir);
        // 2 s from rest to u_s: the slowness of Fig 12's 2 um/s command.
        let rate = u_s / 2.0 / p.sample_rate;
        let mut marks = vec![0.25, 0.5, 0.75, 0.9, 0.95, 0.99];
        let mut line = format!("{}: ", if dir > 0.0 { "forward " } else { "backward" });
        let mut k = 0;
        loop {
            k += 1;
            let u = dir * rate * k as f64;
            b.step(u).unwrap();
            let y = (b.position() - p.home) * 1e6;
            if !marks.is_empty() && u.abs() >= marks[0] * u_s {
                line += &format!("{:.2} u_s {:.2} um, ", marks[0], y.abs());
                marks.remove(0);
            }
            if b.mode() != Mode::Stuck {
                line += &format!(
                    "breaks away at {:.3} u_s after {:.2} um; secant {:.0} um/V (eq. 24 with K_s: {:.0})",
                    u.abs() / u_s,
                    y.abs(),
                    y.abs() / u.abs(),
                    p.presliding_gain(dir) * 1e6
                );
                break;
            }
        }
        println!("{line}");
    }
}
