//! Thesis Fig 6.9 / 6.10: with a 20 um following-gap error (the controller's face extension off
//! by 20 um, so every push stops 20 um short) the cycle without adaptation limit-cycles and
//! does not converge within 60 s; with the discrete adaptation (eq. 6.16-6.18) it converges.

mod common;

fn gap_error(adaptation: bool, seed: u64, offset: f64) -> ringcenter_runner::RunOutcome {
    let part = common::part("thesis-part-1");
    let mut c = common::config(&part);
    // Believing the plunger sticks out 20 um further reads every radius 20 um large: the
    // pusher stops 20 um short of where it means to.
    c.face_extension += 20e-6;
    c.adaptation = adaptation;
    common::run(&part, c, seed, offset, -1.1)
}

#[test]
fn adaptation_absorbs_a_20_um_gap_error() {
    for seed in [5, 6] {
        let off = gap_error(false, seed, 2e-3);
        let on = gap_error(true, seed, 2e-3);
        eprintln!(
            "seed {seed}: without adaptation {} pushes, true final {:.1} um, {:?}; with it centred in {:.1} s, {} pushes",
            off.result.pushes,
            off.final_offset_true() * 1e6,
            off.result.fault.as_ref().map(|f| f.name()),
            on.result.cycle_time,
            on.result.pushes
        );
        assert!(!off.result.centered, "seed {seed}: centred without adaptation {:?}", off.result);
        assert!(on.result.centered && on.final_offset_true() <= 2.5e-6, "seed {seed}: {:?} true {:.2} um", on.result, on.final_offset_true() * 1e6);
    }
}
