//! Thesis Fig 5.6-5.11: constant-velocity pushing limit-cycles. Fixed 2000 mm/min pushes stay
//! far from the centre (around a millimetre in the thesis), fixed 500 mm/min nearer (tens of
//! um); neither reaches 2.5 um within 60 s on part 1, the energy balance does. On the thesis's
//! own station: its gauge had no lift-off, so the plunger pressed on the part as it slid.

mod common;

fn fixed(v_mm_per_min: Option<f64>, seed: u64, offset: f64) -> ringcenter_runner::RunOutcome {
    let part = common::part("thesis-part-1");
    let mut c = ringcenter_station::CycleConfig::new(&common::thesis_gauge_station(), &part);
    if let Some(v) = v_mm_per_min {
        // The thesis's constant-velocity runs had neither compensation nor adaptation.
        c.fixed_velocity = Some(v / 60e3);
        c.compensation = false;
        c.adaptation = false;
    }
    let spec = ringcenter_runner::RunSpec {
        station: common::thesis_gauge_station(),
        part: part.clone(),
        true_part: None,
        config: c,
        seed,
        offset,
        direction: 0.7,
        pacing: Default::default(),
        injections: Vec::new(),
    };
    ringcenter_runner::run_cycle(&spec).unwrap()
}

#[test]
fn fixed_velocities_limit_cycle_the_energy_balance_centres() {
    for seed in [3, 4] {
        let fast = fixed(Some(2000.0), seed, 5e-3);
        let slow = fixed(Some(500.0), seed, 5e-3);
        let energy = fixed(None, seed, 5e-3);
        let best = |o: &ringcenter_runner::RunOutcome| o.pushes.iter().map(|p| p.after[0].hypot(p.after[1])).fold(f64::INFINITY, f64::min);
        eprintln!(
            "seed {seed}: closest 2000 mm/min {:.1} um, 500 mm/min {:.1} um; energy balance {:.1} s, {} pushes",
            best(&fast) * 1e6,
            best(&slow) * 1e6,
            energy.result.cycle_time,
            energy.result.pushes
        );
        assert!(!fast.result.centered && !slow.result.centered, "seed {seed}");
        // Far from centre: the 2000 mm/min pushes never get below 100 um (thesis ~1 mm), the
        // 500 mm/min ones never below 30 um (thesis ~70 um; tens of um).
        assert!(best(&fast) > 100e-6, "seed {seed}: 2000 mm/min reached {:.1} um", best(&fast) * 1e6);
        assert!(best(&slow) > 30e-6, "seed {seed}: 500 mm/min reached {:.1} um", best(&slow) * 1e6);
        assert!(energy.result.centered && energy.final_offset_true() <= 2.5e-6, "seed {seed}: {:?}", energy.result);
    }
}
