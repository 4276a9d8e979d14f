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

/// Every step settles within 1 um and stays there to the end of a 3 s run (no limit cycle).
fn settles_on_every_step(p: &BallScrewParams) {
    for s in PAPER_STEPS {
        let m = run_step(p, &Controller::Ppr(PprParams::PAPER), s, 3.0, 1, None).unwrap().metrics;
        assert!(m.settling_time.is_some(), "step {s}: never settles, final error {} um", m.final_error * 1e6);
        assert!(m.final_error.abs() <= 1e-6, "step {s}: final error {} um", m.final_error * 1e6);
    }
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
#[ignore = "fails by construction: x 1.5 on top of the +-25 % spread puts the local backward breakaway command up to 1.5 x 1.25 x 64 mV = 120 mV, above what region I commands (u_p + K_p e = 0.1 V + 11 mV); -0.05 mm stalls 11.1 um short where the local u_s is 0.110 V; the paper's law has a fixed pulse level (a variable one is its future work, sec. 5); docs/pointing.md"]
fn settles_without_limit_cycling_with_the_friction_levels_raised_by_half() {
    settles_on_every_step(&scaled(1.5));
}
