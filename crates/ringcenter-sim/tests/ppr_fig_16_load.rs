//! The robustness test (PPR paper sec. 4, Fig 16; SEED-NOTES section 8): a 20 kgw block on the
//! table raises T_s by 12 %, T_c by 5 %, J and D by about 2 %; the PPR controller designed for
//! the unloaded table, unchanged, still settles within 1 um in under 0.5 s without overshoot.

use ringcenter_core::control::PprParams;
use ringcenter_sim::ballscrew::tune::PAPER_STEPS;
use ringcenter_sim::ballscrew::{run_step, BallScrewParams, Controller};

#[test]
fn unchanged_ppr_meets_its_bands_with_a_20_kgw_load() {
    // Bands as for Fig 14 (the paper: the loaded table "performs the same"), on the same ten
    // spreads of the breakaway levels along the travel.
    let p = BallScrewParams::paper(20.0).unwrap();
    for seed in 1..=10 {
        for s in PAPER_STEPS {
            let m = run_step(&p, &Controller::Ppr(PprParams::PAPER), s, 2.0, seed, None).unwrap().metrics;
            assert!(m.settling_time.is_some_and(|t| t < 0.5), "seed {seed}, step {s}: settling {:?}", m.settling_time);
            assert!(m.overshoot <= 1e-6, "seed {seed}, step {s}: overshoot {} um", m.overshoot * 1e6);
            assert!(m.final_error.abs() <= 1e-6, "seed {seed}, step {s}: final error {} um", m.final_error * 1e6);
        }
    }
}
