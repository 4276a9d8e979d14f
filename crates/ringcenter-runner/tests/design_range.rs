//! The station's whole design range (issue 11, item 4; thesis ch. 1: rings of 0.5 to 70 kg):
//! every built-in part preset centres, and so do unseen parts across the range
//! (`ringcenter_runner::sweep`: mass 0.5-70 kg, OD 60-400 mm, true mu_s 0.10-0.25 with the
//! controller told 0.15, form up to 10 um at 2-10 UPR), on fresh seeds (docs/testing.md), with
//! never a false accept. The longer sweeps are `examples/range_sweep` (docs/cycle.md).

mod common;

use ringcenter_runner::fresh_seeds::allowed_failures;
use ringcenter_runner::run::run_cycle;
use ringcenter_runner::sweep;

/// Every built-in preset outside the thesis's four parts, a few fresh cycles each: all ok (its
/// claim of 99 % allows no failure on six cycles).
#[test]
fn the_range_presets_centre() {
    for name in ["ring-0.5kg", "ring-70kg", "validation-bar-167", "rondcom-ring-123.88"] {
        let part = common::part(name);
        let config = common::config(&part);
        let (seeds, fresh) = common::fresh(&format!("range_preset_{name}"), 6);
        for seed in seeds {
            let out = common::run_seed(&common::station(), &part, &part, &config, seed);
            assert!(
                common::ok(&out, &config),
                "{name} seed {seed}: {} ({}), true final {:.2} um; {fresh}",
                out.result.verdict.name(),
                out.result.decided_by,
                out.final_offset_true() * 1e6
            );
        }
    }
}

/// Unseen parts: at least 99 % ok (300 of the sweep's parts, seeds 2000-2299, gave 297), and
/// no false accept at all.
#[test]
fn unseen_parts_across_the_range_centre_and_none_is_falsely_passed() {
    let n = 120;
    let (seeds, fresh) = common::fresh("design_range_sweep", n);
    let station = common::station();
    let outs: Vec<_> = {
        use rayon::prelude::*;
        seeds.par_iter().map(|&s| (s, sweep::spec(&station, s))).map(|(s, spec)| (s, run_cycle(&spec).unwrap(), spec)).collect()
    };
    let mut failed = Vec::new();
    for (seed, out, spec) in &outs {
        let truth_in = out.final_offset_true() <= spec.config.tolerance;
        assert!(
            !(out.result.centered && !truth_in),
            "seed {seed}: {} passed as ok with its true final offset {:.2} um; {fresh}",
            spec.part.description,
            out.final_offset_true() * 1e6
        );
        if !(out.result.centered && truth_in) {
            failed.push((*seed, spec.part.description.clone(), out.result.decided_by));
        }
    }
    let k = allowed_failures(n, 0.99, 0.01);
    println!("{} of {n} unseen parts not ok (at most {k} allowed): {failed:?}", failed.len());
    assert!(failed.len() <= k, "{} of {n} unseen parts not ok (claim 99 %, at most {k}): {failed:?}; {fresh}", failed.len());
}

/// A part the station physically cannot hold is refused before any motion, with what would
/// make it work: too light for the probe's gauging force, or (without a lift-off) for its force
/// at the pusher face.
#[test]
fn parts_outside_the_station_are_refused_before_motion() {
    let light = ringcenter_presets::PartPreset::parse("mass_kg = 0.1\nouter_diameter_mm = 80\nmu_static = 0.15\n", "light.toml").unwrap();
    let spec = ringcenter_runner::RunSpec {
        station: common::station(),
        part: light.clone(),
        true_part: None,
        config: common::config(&light),
        seed: 1,
        offset: 2e-3,
        direction: 0.0,
        pacing: Default::default(),
        injections: Vec::new(),
    };
    let e = run_cycle(&spec).err().expect("refused");
    assert!(e.contains("cannot be measured") && e.contains("gauging force") && e.contains("at most"), "{e}");
    let half = common::part("ring-0.5kg");
    let station = common::thesis_gauge_station();
    let spec =
        ringcenter_runner::RunSpec { station: station.clone(), part: half.clone(), config: ringcenter_station::CycleConfig::new(&station, &half), ..spec };
    let e = run_cycle(&spec).err().expect("refused");
    assert!(e.contains("cannot be centred") && e.contains("lift-off") && e.contains("0.69 N"), "{e}");
}

/// Cycles that once failed on the way, each by its seed: the 70 kg ring's quanta at 20 rpm and
/// its double quanta (friction-scaled travel), a 53 kg ring at mu_s 0.10 thrown once past its
/// first offset, 22-57 kg rings at mu_s 0.22-0.24 whose travel sat on the plateau's foot, and
/// light rings whose last pushes stalled, repeated as shortened as before (0.6-1.9 kg at mu_s
/// 0.10 and 0.23: sweep parts 2079, 5101, 9038), and middle parts whose smallest move was learnt
/// from their own overshoots and swung their detours wider to the timeout (4.1-5.5 kg at mu_s
/// 0.16-0.25: sweep parts 2018, 2269, 2280, 5068, 5114, 5249, 9098).
#[test]
fn cycles_that_failed_on_the_way_centre() {
    let station = common::station();
    let big = common::part("ring-70kg");
    let config = common::config(&big);
    for k in [0, 3, 8, 10] {
        let seed = ringcenter_runner::batch::cycle_seed(1000, &big.name, k);
        let out = common::run_seed(&station, &big, &big, &config, seed);
        assert!(common::ok(&out, &config), "ring-70kg cycle {k} of batch 1000: {} ({})", out.result.verdict.name(), out.result.decided_by);
    }
    for seed in [1042, 2099, 2108, 2154, 2165, 2255, 2079, 5101, 9038, 2018, 2269, 2280, 5068, 5114, 5249, 9098] {
        let spec = sweep::spec(&station, seed);
        let out = run_cycle(&spec).unwrap();
        assert!(common::ok(&out, &spec.config), "sweep {seed} ({}): {} ({})", spec.part.description, out.result.verdict.name(), out.result.decided_by);
    }
}

/// The batch where issue 11 found part 4 passed as ok with its truth out of tolerance (`batch
/// --seed 5 --cycles 20`, part 4 the fourth row, before seeds followed part names): its 20
/// cycles on the cycle as it is now, none passed falsely, none timed out.
#[test]
fn the_batch_with_the_false_accepts_found_none() {
    let part = common::part("thesis-part-4");
    let config = common::config(&part);
    for k in 0..20 {
        let seed = ringcenter_runner::batch::legacy_cycle_seed(5, 3, k);
        let out = common::run_seed(&common::station(), &part, &part, &config, seed);
        assert!(!(out.result.centered && out.final_offset_true() > config.tolerance), "cycle {k}: false accept at {:.2} um", out.final_offset_true() * 1e6);
        assert!(common::ok(&out, &config), "cycle {k}: {} ({})", out.result.verdict.name(), out.result.decided_by);
    }
}

/// Cycles of the rough validation bar and the Rondcom ring that once ended wrong, each by its
/// batch seed, cycle and start: the bar's false accepts (batch 1000 cycle 197 from home, 2.67
/// um true for 1.82 um estimated; cycle 331 parked, 2.55 um), its timeouts (batch 1000 cycle
/// 368 parked; batch 3000 parked cycles 57 and 71: straight quanta aimed back by the median
/// of earlier turns and landing 1.8-3.1 um off) and the Rondcom ring's `not_decidable` (batch
/// 3000 cycle 592 parked: 3.6 um with 0.6 um of its U drift), and part 4's runaway quantum
/// travel (batch 3000 cycle 21 parked: its first quantum judged on a short arc), and the bar's
/// quantum taken from one sighting judged long (batch 7000 cycle 888 parked: the true quanta
/// then looked short, the travel grew, until the timeout).
#[test]
fn rough_settling_and_misjudged_cycles_that_failed_on_the_way_end_truly_centred() {
    let station = common::station();
    let cases = [
        ("validation-bar-167", 1000, 197, false),
        ("validation-bar-167", 1000, 331, true),
        ("validation-bar-167", 1000, 368, true),
        ("validation-bar-167", 3000, 57, true),
        ("validation-bar-167", 3000, 71, true),
        ("rondcom-ring-123.88", 3000, 592, true),
        ("thesis-part-4", 3000, 21, true),
        ("validation-bar-167", 7000, 888, true),
    ];
    let outs: Vec<_> = {
        use rayon::prelude::*;
        cases
            .par_iter()
            .map(|&(name, batch, k, parked)| {
                let part = common::part(name);
                let config = common::config(&part);
                let start = if parked { ringcenter_runner::run::parked(&station, &part, &config) } else { station.clone() };
                let seed = ringcenter_runner::batch::cycle_seed(batch, &part.name, k);
                (name, batch, k, parked, common::run_seed(&start, &part, &part, &config, seed), config)
            })
            .collect()
    };
    for (name, batch, k, parked, out, config) in outs {
        assert!(
            common::ok(&out, &config),
            "{name} cycle {k} of batch {batch}{}: {} ({}), true final {:.2} um",
            if parked { " parked" } else { "" },
            out.result.verdict.name(),
            out.result.decided_by,
            out.final_offset_true() * 1e6
        );
    }
}
