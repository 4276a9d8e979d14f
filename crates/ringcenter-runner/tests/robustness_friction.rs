//! Robustness to the true friction (issue 5; issue 18: claims as pass rates on seeds nobody
//! chose): the controller keeps its nominal mu_s 0.15 while the twin's part has its preset
//! friction scaled by 0.6 or 1.4 (mu_k with it). Each claim runs on fresh seeds derived from the
//! commit under test (`common::fresh`, docs/testing.md), with the failures a true claim may show
//! on that sample size (`allowed_failures`, alpha 0.01).
//!
//! Measured on 30 cycles each (examples/robust.rs, SEED=7): thesis-part-1 at 0.6x 30/30 ok
//! with 5.07 pushes (estimation off: 9.07), at 1.4x 30/30 with 4.47 (off 4.90); thesis-part-4 at
//! 0.6x 29/30 with 7.33 (off 29/30, 8.87), at 1.4x 30/30 with 6.23 (off 30/30, 5.50: on part 4
//! at 1.4x the long pushes' estimate no longer saves pushes, since the endgame measures the
//! breakaway itself).

mod common;

use ringcenter_runner::fresh_seeds::allowed_failures;
use ringcenter_station::events::Fault;

/// Cycles that ended ok with the truth in tolerance, and the mean pushes, over `seeds`.
fn batch(part: &str, factor: f64, estimation: bool, seeds: &[u64]) -> (Vec<u64>, f64) {
    let p = common::part(part);
    let truth = common::with_friction(&p, factor);
    let mut config = common::config(&p);
    config.friction_estimation = estimation;
    let (mut failed, mut pushes) = (Vec::new(), 0);
    for &seed in seeds {
        let out = common::run_seed(&common::station(), &p, &truth, &config, seed);
        if !common::ok(&out, &config) {
            failed.push(seed);
        }
        pushes += out.result.pushes;
    }
    (failed, pushes as f64 / seeds.len() as f64)
}

/// The claim: at least 95 % of cycles end ok at this friction.
fn centres(part: &str, factor: f64, n: usize) -> f64 {
    let label = format!("{part}_at_{factor}x_friction");
    let (seeds, fresh) = common::fresh(&label, n);
    let (failed, pushes) = batch(part, factor, true, &seeds);
    let k = allowed_failures(n, 0.95, 0.01);
    println!("{label}: {} of {n} not ok, {pushes:.2} pushes", failed.len());
    assert!(failed.len() <= k, "{label}: {} of {n} not ok (claim 95 %, at most {k} allowed): seeds {failed:?}; {fresh}", failed.len());
    pushes
}

#[test]
fn light_part_friction_40_percent_low() {
    centres("thesis-part-1", 0.6, 24);
}

#[test]
fn light_part_friction_40_percent_high() {
    centres("thesis-part-1", 1.4, 24);
}

#[test]
fn heavy_part_friction_40_percent_low() {
    centres("thesis-part-4", 0.6, 24);
}

#[test]
fn heavy_part_friction_40_percent_high() {
    centres("thesis-part-4", 1.4, 24);
}

/// With friction 40 % low, the live estimate saves pushes: part 1 needs about 4 fewer (5.07
/// against 9.07 over 30 cycles), part 4 about 1.5 (7.33 against 8.87). The claim is the
/// direction, on the same fresh cycles with and without it: at these differences and the
/// cycles' scatter (a standard deviation of 2-3 pushes), 24 cycles leave the mean's difference
/// well clear of its error for part 1; part 4's 1.5 pushes is about three standard errors.
#[test]
fn friction_40_percent_low_estimation_saves_pushes() {
    for part in ["thesis-part-1", "thesis-part-4"] {
        let (seeds, fresh) = common::fresh(&format!("{part}_estimation_saves_pushes"), 24);
        let (_, on) = batch(part, 0.6, true, &seeds);
        let (_, off) = batch(part, 0.6, false, &seeds);
        println!("{part} at 0.6x: {on:.2} pushes with the estimate, {off:.2} without");
        assert!(on < off, "{part} at 0.6x: {on:.2} pushes with the estimate, {off:.2} without; {fresh}");
    }
}

/// A light part whose kinetic friction is below the probe's gauging force collapsed at the
/// pusher face cannot be centred without a probe lift-off: the probe drives it on after every
/// push (thesis ch. 3). On the thesis's own gauge, which had none, part 1 at 0.6x friction
/// (mu_k 0.068: 0.51 N against the probe's 0.69 N) is stopped as `part_runs_away` within a few
/// pushes, with the part still on the table (before that rule: pushed until the probe lost it,
/// 0.37-0.82 m away). With the lift-off the same part centres (the 0.6x test above).
#[test]
fn light_part_below_the_probe_force_faults_as_running_away_without_a_lift_off() {
    let station = common::thesis_gauge_station();
    let p = common::part("thesis-part-1");
    let truth = common::with_friction(&p, 0.6);
    let config = ringcenter_station::CycleConfig::new(&station, &p);
    assert!(!config.lift_probe);
    let (seeds, fresh) = common::fresh("light_part_below_the_probe_force_runs_away", 6);
    for seed in seeds {
        let out = common::run_seed(&station, &p, &truth, &config, seed);
        let fault = out.result.fault.clone();
        assert!(matches!(fault, Some(Fault::PartRunsAway { .. })), "seed {seed}: expected part_runs_away, got {fault:?}; {fresh}");
        assert!(out.result.pushes <= 16, "seed {seed}: {} pushes", out.result.pushes);
        assert!(out.final_offset_true() < 20e-3, "seed {seed}: part {:.1} mm off", out.final_offset_true() * 1e3);
    }
}
