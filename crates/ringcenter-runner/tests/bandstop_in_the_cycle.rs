//! Stiction-resonance shaping in the cycle (issue 5, thesis ch. 5), on by default above 15 kg:
//! on the 18.9 kg part the bandstop-shaped controlled moves, started at the part, leave fewer
//! overshoots than the plain moves and every cycle still centres; the endgame's one-quantum
//! pushes are played plain, with no filter lag in their lead angle (shaped, they landed
//! further from the axis and stalled cycles: docs/cycle.md).

use ringcenter_presets::{load_part, load_station};
use ringcenter_runner::batch::legacy_cycle_seed;
use ringcenter_runner::run::{random_offset, run_cycle, RunSpec};
use ringcenter_runner::{run_batch, BatchSpec, PartStats};
use ringcenter_station::events::Event;
use ringcenter_station::CycleConfig;

fn config(bandstop: bool) -> (ringcenter_presets::StationPreset, ringcenter_presets::PartPreset, CycleConfig) {
    let station = load_station("thesis-prototype").unwrap();
    let p = load_part("thesis-part-4").unwrap();
    let mut c = CycleConfig::new(&station, &p);
    c.bandstop = bandstop;
    (station, p, c)
}

fn batch(bandstop: bool) -> PartStats {
    let (station, p, c) = config(bandstop);
    let spec = BatchSpec { station, parts: vec![(p, c)], cycles: 10, seed: 2, offset_min: 1e-3, offset_max: 20e-3, start_parked: false };
    run_batch(&spec, &|| {}).unwrap().remove(0)
}

/// On by default (every one of 400 part-4 cycles, seeds 1-4 alone and in the 4-part batch,
/// centres with it: docs/cycle.md); only parts of 15 kg and up are shaped.
#[test]
fn shaping_is_on_by_default_and_for_heavy_parts_only() {
    let station = load_station("thesis-prototype").unwrap();
    let heavy = CycleConfig::new(&station, &load_part("thesis-part-4").unwrap());
    assert!(heavy.bandstop);
    assert!(heavy.part_mass >= heavy.bandstop_min_mass);
    let light = CycleConfig::new(&station, &load_part("thesis-part-1").unwrap());
    assert!(light.part_mass < light.bandstop_min_mass);
}

#[test]
fn shaped_pushes_overshoot_less_on_the_heavy_part() {
    let (on, off) = (batch(true), batch(false));
    println!(
        "overshoots per cycle {:.2} -> {:.2}, pushes {:.1} -> {:.1}, centred {} -> {}, median {:.1} -> {:.1} s",
        off.overshoots_per_cycle,
        on.overshoots_per_cycle,
        off.pushes_mean,
        on.pushes_mean,
        off.centered,
        on.centered,
        off.cycle_time_s.median,
        on.cycle_time_s.median
    );
    assert_eq!(on.centered, on.cycles, "faults with shaping: {:?}", on.faults);
    assert!(on.overshoots_per_cycle < off.overshoots_per_cycle);
}

/// Quantum pushes' lead angles, deg, in cycle `k` of the batch seeded 1.
fn quantum_leads(bandstop: bool, k: usize) -> Vec<f64> {
    let (station, part, mut config) = config(bandstop);
    // The quantum's travel, and with it its timing, follows the cycle's friction estimates,
    // which the shaping changes: compare the two at the nominal travel.
    config.friction_estimation = false;
    let q = config.quantum.unwrap().velocity;
    let seed = legacy_cycle_seed(1, 0, k);
    let (offset, direction) = random_offset(seed, 1e-3, 20e-3);
    let out =
        run_cycle(&RunSpec { station, part, true_part: None, config, seed, offset, direction, pacing: Default::default(), injections: Vec::new() }).unwrap();
    out.log
        .iter()
        .filter_map(|e| match &e.event {
            Event::PushPlanned(p) if (p.velocity - q).abs() < 1e-9 => Some(p.lead_angle.to_degrees()),
            _ => None,
        })
        .collect()
}

#[test]
fn quantum_pushes_carry_no_filter_lag() {
    // At 20 rpm the bandstop's DC group delay (about 14 ms) would add 1.7 deg to the lead.
    let plain = quantum_leads(false, 6);
    let shaped = quantum_leads(true, 6);
    assert!(!plain.is_empty() && !shaped.is_empty());
    let reference = plain[0];
    for lead in &shaped {
        assert!((lead - reference).abs() < 0.5, "quantum lead {lead:.2} deg shaped, {reference:.2} deg plain");
    }
}
