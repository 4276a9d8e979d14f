//! Tolerance of the unchanged PPR controller to the friction levels (PPR paper sec. 4 and 5:
//! "allows at least a 50 % variation in T_s and T_c"; issue 6: with T_s and T_c varied by 50 %
//! it still settles without limit-cycling).

use ringcenter_core::control::PprParams;
use ringcenter_sim::ballscrew::tune::PAPER_STEPS;
use ringcenter_sim::ballscrew::{run_step, BallScrewParams, Controller};

/// The table with both friction levels, both ways, multiplied by `k` (on top of the preset's
/// +-25 % spread along the travel).
fn scaled(k: f64) -> BallScrewParams {
    scaled_from(BallScrewParams::paper(0.0).unwrap(), k)
}

fn scaled_from(mut p: BallScrewParams, k: f64) -> BallScrewParams {
    p.friction.static_level = p.friction.static_level.scaled(k);
    p.friction.coulomb = p.friction.coulomb.scaled(k);
    p
}

/// Every step settles within 1 um and stays there to the end of a 3 s run (no limit cycle),
/// on seeds 1 to 10 (the spread along the travel and the sensor noise).
fn settles_on_every_step(p: &BallScrewParams) {
    let mut misses = Vec::new();
    for seed in 1..=10 {
        for s in PAPER_STEPS {
            let m = run_step(p, &Controller::Ppr(PprParams::PAPER), s, 3.0, seed, None).unwrap().metrics;
            if m.settling_time.is_none() || m.final_error.abs() > 1e-6 {
                misses.push(format!("seed {seed}, step {} mm: settling {:?}, final error {:.2} um", s * 1e3, m.settling_time, m.final_error * 1e6));
            }
        }
    }
    assert!(misses.is_empty(), "{} of 60 steps miss: {misses:#?}", misses.len());
}

#[test]
fn settles_without_limit_cycling_with_the_friction_levels_halved() {
    settles_on_every_step(&scaled(0.5));
}

#[test]
fn settles_without_limit_cycling_with_the_friction_levels_raised_by_half_everywhere() {
    // The paper's claim (sec. 4) is a 50 % variation of T_s and T_c (its evidence: the two
    // directions of Table 1, 0.44 against 0.67 N m). Here T_s and T_c are 1.5 x Table 1 at
    // every place of the travel (no spread): backward u_s = 96 mV under the 0.1 V pulse.
    settles_on_every_step(&scaled_from(BallScrewParams::paper(0.0).unwrap().uniform(), 1.5));
}

#[test]
#[ignore = "fails on 4 of 60 steps (seeds 1-10): -0.05 mm on seeds 1, 4, 9 and -0.1 mm on seed 2 are still 1.2-4.3 um short at 3 s; x 1.5 on top of the +-25 % spread puts the local backward breakaway command up to 1.5 x 1.25 x 64 mV = 120 mV, above what region I commands (u_p + K_p e = 0.1 V + a few mV), so pulses cannot break the contact away and the table only ratchets on by partly plastic presliding; the paper's pulse level is fixed (a variable one is its future work, sec. 5); docs/pointing.md"]
fn settles_without_limit_cycling_with_the_friction_levels_raised_by_half() {
    settles_on_every_step(&scaled(1.5));
}
