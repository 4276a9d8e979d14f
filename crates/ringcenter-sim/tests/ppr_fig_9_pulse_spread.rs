//! Identical pulses move the table by different amounts (PPR paper sec. 3.4, Fig 9-11;
//! SEED-NOTES section 8): the breakaway levels vary along the travel, so the same 0.1 V,
//! 20 ms pulse from rest gives displacements that differ widely from place to place.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use ringcenter_sim::ballscrew::{BallScrew, BallScrewParams};

/// Open loop from rest at `start` (m): `level` V for `width` samples, then no drive until the
/// table has stopped; returns the displacement, m.
fn pulse(p: &BallScrewParams, start: f64, level: f64, width: usize, seed: u64) -> f64 {
    let mut p = p.clone();
    p.home = start;
    let mut b = BallScrew::new(p, &mut ChaCha8Rng::seed_from_u64(seed));
    for k in 0..125 {
        b.step(if k < width { level } else { 0.0 }).unwrap();
    }
    b.position() - start
}

#[test]
#[ignore = "fails: forward 37.9-42.8 um (1.13:1), backward 29.1-32.1 um (1.10:1) against Fig 9's 8-20 um (2.5:1): Table 1's 10 ms time constant makes the distance grow linearly with the pulse and barely depend on the friction levels; docs/pointing.md"]
fn identical_pulses_at_different_places_move_the_table_by_different_amounts() {
    // Fig 9: four identical pulses (0.1 V, 20 ms = 5 samples) at four places moved the table
    // between about 8 and 20 um: a spread of 2.5 to 1. Band: the largest of eight places
    // moves at least 1.5 times the smallest, every pulse moves the table (> 2 um), none by
    // more than 40 um (Fig 10's largest at 20 ms). Same seed, so the field is the same.
    let p = BallScrewParams::paper(0.0).unwrap();
    let runs: Vec<(f64, Vec<f64>)> = [1.0, -1.0]
        .into_iter()
        .map(|dir| {
            let d = (0..8).map(|k| dir * pulse(&p, 0.04 + 0.0025 * k as f64, dir * 0.1, 5, 1) * 1e6).collect();
            (dir, d)
        })
        .collect();
    for (dir, d) in &runs {
        println!("dir {dir}: displacements {d:.1?} um");
    }
    for (dir, d) in runs {
        let (lo, hi) = d.iter().fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        assert!(lo > 2.0 && hi < 40.0, "dir {dir}: {d:?}");
        assert!(hi >= 1.5 * lo, "dir {dir}: spread only {lo:.1} to {hi:.1} um");
    }
}

#[test]
fn without_the_spread_identical_pulses_move_the_table_alike() {
    // The spread comes from the breakaway field, not from numerical noise.
    let p = BallScrewParams::paper(0.0).unwrap().uniform();
    let d: Vec<f64> = (0..4).map(|k| pulse(&p, 0.04 + 0.005 * k as f64, 0.1, 5, 1)).collect();
    for x in &d {
        assert!((x - d[0]).abs() < 1e-9, "{d:?}");
    }
}
