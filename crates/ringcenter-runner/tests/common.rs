//! Shared set-up for the cycle tests: the thesis station, a part's default configuration, one
//! seeded run, and the robustness runs' parts whose true friction is off the nominal.
#![allow(dead_code)]

use ringcenter_presets::{load_part, load_station, PartPreset, StationPreset};
use ringcenter_runner::{run_cycle, RunOutcome, RunSpec};
use ringcenter_station::CycleConfig;

pub fn station() -> StationPreset {
    load_station("thesis-prototype").unwrap()
}

/// The thesis's own station: its gauge had no lift-off, so the collapsed plunger keeps pressing
/// on a part that slides free after a push (the thesis's experiments ran so).
pub fn thesis_gauge_station() -> StationPreset {
    let mut s = station();
    s.probe.lift_off_ms = 0.0;
    s
}

/// `n` seeds for the claim `label`, derived from the commit under test (docs/testing.md).
pub fn fresh(label: &str, n: usize) -> (Vec<u64>, ringcenter_runner::fresh_seeds::FreshSeeds) {
    let fresh = ringcenter_runner::fresh_seeds::FreshSeeds::from_env().unwrap_or_else(|e| panic!("{e}"));
    (fresh.seeds(label, n), fresh)
}

/// The cycle of `seed` on `station`: the controller told `part`, the twin holding `truth`, at the
/// seed's random offset of 1-20 mm.
pub fn run_seed(station: &StationPreset, part: &PartPreset, truth: &PartPreset, config: &CycleConfig, seed: u64) -> RunOutcome {
    let (offset, direction) = ringcenter_runner::run::random_offset(seed, 1e-3, 20e-3);
    let spec = RunSpec {
        station: station.clone(),
        part: part.clone(),
        true_part: (truth != part).then(|| truth.clone()),
        config: config.clone(),
        seed,
        offset,
        direction,
        pacing: Default::default(),
        injections: Vec::new(),
    };
    run_cycle(&spec).unwrap()
}

/// Did the cycle end ok with its true final offset within the tolerance?
pub fn ok(out: &RunOutcome, config: &CycleConfig) -> bool {
    out.result.centered && out.final_offset_true() <= config.tolerance
}

pub fn part(name: &str) -> PartPreset {
    load_part(name).unwrap()
}

pub fn config(part: &PartPreset) -> CycleConfig {
    CycleConfig::new(&station(), part)
}

pub fn run(part: &PartPreset, config: CycleConfig, seed: u64, offset: f64, direction: f64) -> RunOutcome {
    let spec = RunSpec {
        station: station(),
        part: part.clone(),
        true_part: None,
        config,
        seed,
        offset,
        direction,
        pacing: Default::default(),
        injections: Vec::new(),
    };
    run_cycle(&spec).unwrap()
}

/// `part` with its preset friction (mu_s, and mu_k with it) scaled by `factor`: the twin's
/// truth in a robustness run, while the controller keeps the preset.
pub fn with_friction(part: &PartPreset, factor: f64) -> PartPreset {
    PartPreset { mu_static: part.mu_static * factor, mu_kinetic: part.mu_kinetic.map(|m| m * factor), ..part.clone() }
}

/// Robustness cycle `k` of the fixed set (seed 5000 + k, a random offset of 1-20 mm): the
/// controller plans for `part`, the twin holds `truth`.
pub fn run_off_nominal(part: &PartPreset, truth: &PartPreset, config: &CycleConfig, k: u64) -> RunOutcome {
    run_seed(&station(), part, truth, config, 5000 + k)
}
