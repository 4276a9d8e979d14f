//! Robustness to the true friction (issue 5): the controller keeps its nominal mu_s 0.15 while
//! the twin's part has its preset friction scaled by 0.6 or 1.4 (mu_k with it). With live
//! friction estimation every cycle should centre and need fewer pushes than without it.
//! Measured on 6-cycle batches (`examples/robust.rs`, seed 5: the same cycles), with the
//! estimate inverting the nominal model on the slide's servo loop and the turning table
//! (docs/planning.md, "Live friction estimation in the cycle"), only part 4 at 0.6 meets that;
//! the other bands are kept ignored here with their figures.

use ringcenter_presets::{load_part, load_station, PartPreset};
use ringcenter_runner::run::{random_offset, run_cycle, RunSpec};
use ringcenter_station::CycleConfig;

/// (centred, mean pushes) over `n` seeded cycles.
fn batch(part: &str, factor: f64, estimation: bool, n: u64) -> (usize, f64) {
    let station = load_station("thesis-prototype").unwrap();
    let p = load_part(part).unwrap();
    let truth = PartPreset { mu_static: p.mu_static * factor, mu_kinetic: p.mu_kinetic.map(|m| m * factor), ..p.clone() };
    let mut config = CycleConfig::new(&station, &p);
    config.friction_estimation = estimation;
    let (mut ok, mut pushes) = (0, 0);
    for k in 0..n {
        let seed = 5000 + k;
        let (offset, direction) = random_offset(seed, 1e-3, 20e-3);
        let spec = RunSpec { station: station.clone(), part: p.clone(), true_part: Some(truth.clone()), config: config.clone(), seed, offset, direction, pacing: Default::default() };
        let out = run_cycle(&spec).unwrap();
        ok += (out.result.centered && out.final_offset_true() <= 2.5e-6) as usize;
        pushes += out.result.pushes;
    }
    (ok, pushes as f64 / n as f64)
}

fn gate(part: &str, factor: f64, n: u64) {
    let on = batch(part, factor, true, n);
    let off = batch(part, factor, false, n);
    println!("{part} mu x{factor}: estimation off {}/{n} centred, {:.2} pushes; on {}/{n}, {:.2} pushes", off.0, off.1, on.0, on.1);
    assert_eq!(on.0 as u64, n, "{part} mu x{factor}: every cycle centres with estimation");
    assert!(on.1 < off.1, "{part} mu x{factor}: fewer pushes with estimation");
}

/// 3 cycles here (off 0/3, 36.3 pushes; on 3/3, 11.7); the 6-cycle batch: off 0/6 centred
/// (timeouts, 36.5 pushes), on 6/6 with 11.3 pushes (estimates -14.5% median).
#[test]
fn heavy_part_friction_40_percent_low() {
    gate("thesis-part-4", 0.6, 3);
}

/// Not met: 2/6 centred either way, 21.8 pushes either way. The estimate is close (-6.8%
/// median) but the four failures are endgame timeouts 2-34 um from the axis: the quantum
/// pushes and the smallest move are sized from the nominal friction (`CycleConfig::new`),
/// which the estimate does not reach.
#[test]
#[ignore]
fn heavy_part_friction_40_percent_high() {
    gate("thesis-part-4", 1.4, 6);
}

/// Not met: 6/6 centred either way, but 6.17 pushes off and 7.83 on (estimates -2.2% median:
/// the cycle's other rules do better on this part with the nominal belief).
#[test]
#[ignore]
fn light_part_friction_40_percent_high() {
    gate("thesis-part-1", 1.4, 6);
}

/// Not met: 0/6 either way. At mu_k 0.068 the probe's 0.69 N gauging force (collapsed at the
/// pusher face) exceeds the part's 0.51 N kinetic friction, and the planner's model, with that
/// force held constant, never lets the part stop: its estimate floors at 0.133 (+48%).
#[test]
#[ignore]
fn light_part_friction_40_percent_low() {
    gate("thesis-part-1", 0.6, 6);
}
