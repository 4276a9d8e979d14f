//! Shared by the store's tests: cycles on the twin and scratch files.

#![allow(dead_code)]

use ringcenter_presets::{load_part, load_station};
use ringcenter_runner::run::{random_offset, run_cycle, RunOutcome, RunSpec};
use ringcenter_station::executor::Pacing;
use ringcenter_station::CycleConfig;

/// A cycle of `part` on the prototype with the seed's offset, as `ringcenter run` makes it.
pub fn spec(part: &str, seed: u64) -> RunSpec {
    let station = load_station("thesis-prototype").unwrap();
    let part = load_part(part).unwrap();
    let config = CycleConfig::new(&station, &part);
    let (offset, direction) = random_offset(seed, 1e-3, 20e-3);
    RunSpec { station, part, true_part: None, config, seed, offset, direction, pacing: Pacing::default(), injections: Vec::new() }
}

pub fn run(spec: &RunSpec) -> RunOutcome {
    run_cycle(spec).unwrap()
}

/// A scratch directory, removed when dropped.
pub fn scratch() -> tempfile::TempDir {
    tempfile::Builder::new().prefix("ringcenter-store-").tempdir().unwrap()
}

/// A fixed wall clock: 2026-12-17T10:31:05.123Z.
pub const CLOCK: i64 = 1_797_503_465_123;
