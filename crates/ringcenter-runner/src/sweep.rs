//! Unseen parts across the station's design range (issue 11, item 4; thesis ch. 1: rings of
//! 0.5 to 70 kg): a seeded draw of mass (log-uniform 0.5-70 kg), outer diameter (60-400 mm),
//! true static friction (0.10-0.25, the range the thesis measured on rings, widened down to a
//! third below the nominal) and form (one to three harmonics of 2-10 UPR summing to at most
//! 10 um), with surface roughness of 0.02-0.5 um. The controller is told the mass and diameter
//! only; it plans with its nominal mu_s 0.15 whatever the truth.

use crate::run::{random_offset, RunSpec};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use ringcenter_presets::{FormHarmonic, PartPreset, StationPreset};
use ringcenter_station::CycleConfig;

/// The design range's bounds.
pub const MASS_KG: (f64, f64) = (0.5, 70.0);
pub const DIAMETER_MM: (f64, f64) = (60.0, 400.0);
pub const MU_STATIC: (f64, f64) = (0.10, 0.25);
pub const FORM_UM: f64 = 10.0;
pub const FORM_ORDERS: (u32, u32) = (2, 10);
pub const ROUGHNESS_UM: (f64, f64) = (0.02, 0.5);

/// The part of draw `seed`, named `sweep-<seed>`.
pub fn random_part(seed: u64) -> PartPreset {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(11);
    let mass = (MASS_KG.0.ln() + rng.gen::<f64>() * (MASS_KG.1 / MASS_KG.0).ln()).exp();
    let diameter = DIAMETER_MM.0 + rng.gen::<f64>() * (DIAMETER_MM.1 - DIAMETER_MM.0);
    let mu = MU_STATIC.0 + rng.gen::<f64>() * (MU_STATIC.1 - MU_STATIC.0);
    let harmonics = rng.gen_range(1..=3usize);
    let total = rng.gen::<f64>() * FORM_UM;
    let weights: Vec<f64> = (0..harmonics).map(|_| rng.gen::<f64>() + 0.1).collect();
    let sum: f64 = weights.iter().sum();
    let mut orders: Vec<u32> = Vec::with_capacity(harmonics);
    while orders.len() < harmonics {
        let k = rng.gen_range(FORM_ORDERS.0..=FORM_ORDERS.1);
        if !orders.contains(&k) {
            orders.push(k);
        }
    }
    let form =
        orders.iter().zip(&weights).map(|(&order, w)| FormHarmonic { order, amplitude_um: total * w / sum, phase_deg: rng.gen::<f64>() * 360.0 }).collect();
    let roughness = (ROUGHNESS_UM.0.ln() + rng.gen::<f64>() * (ROUGHNESS_UM.1 / ROUGHNESS_UM.0).ln()).exp();
    PartPreset {
        name: format!("sweep-{seed}"),
        description: format!("design-range draw {seed}: {mass:.2} kg, OD {diameter:.0} mm, mu_s {mu:.3}, form {total:.1} um"),
        mass_kg: mass,
        outer_diameter_mm: diameter,
        inner_diameter_mm: None,
        mu_static: mu,
        mu_kinetic: None,
        viscous_n_s_per_mm: None,
        stribeck_velocity_mm_per_s: None,
        presliding_um: None,
        surface_noise_um: Some(roughness),
        form,
        gains: None,
    }
}

/// The cycle of draw `seed` on `station`: the part placed at a random offset of 1-20 mm.
pub fn spec(station: &StationPreset, seed: u64) -> RunSpec {
    let part = random_part(seed);
    let config = CycleConfig::new(station, &part);
    let (offset, direction) = random_offset(seed, 1e-3, 20e-3);
    RunSpec { station: station.clone(), part, true_part: None, config, seed, offset, direction, pacing: Default::default(), injections: Vec::new() }
}

/// The examples' `MASS_KG` setting, `LO,HI` in kg with 0 < LO <= HI.
pub fn parse_mass_range(v: &str) -> Result<(f64, f64), String> {
    let range = v.split_once(',').and_then(|(lo, hi)| Some((lo.trim().parse::<f64>().ok()?, hi.trim().parse::<f64>().ok()?)));
    match range {
        Some((lo, hi)) if lo > 0.0 && hi >= lo && hi.is_finite() => Ok((lo, hi)),
        _ => Err(format!("MASS_KG={v:?}: expected LO,HI in kg with 0 < LO <= HI, e.g. MASS_KG=2,8")),
    }
}

/// `spec`'s draw with its mass moved into `lo`-`hi` kg at the same log fraction of the design
/// range's masses, the rest of the draw unchanged (the examples' `MASS_KG=LO,HI`, to study one
/// class of parts); the controller's configuration follows the new mass.
pub fn with_mass_range(station: &StationPreset, spec: &mut RunSpec, (lo, hi): (f64, f64)) {
    let f = (spec.part.mass_kg / MASS_KG.0).ln() / (MASS_KG.1 / MASS_KG.0).ln();
    spec.part.mass_kg = lo * (hi / lo).powf(f);
    spec.part.description = format!("{} (mass {:.2} kg)", spec.part.description, spec.part.mass_kg);
    spec.config = CycleConfig::new(station, &spec.part);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mass_range_keeps_the_rest_of_the_draw() {
        let station = ringcenter_presets::load_station("thesis-prototype").unwrap();
        for seed in 0..50 {
            let mut s = spec(&station, seed);
            let before = s.part.clone();
            with_mass_range(&station, &mut s, (2.0, 10.0));
            assert!(s.part.mass_kg >= 2.0 - 1e-9 && s.part.mass_kg <= 10.0 + 1e-9, "{}", s.part.mass_kg);
            assert_eq!((s.part.outer_diameter_mm, s.part.mu_static, &s.part.form), (before.outer_diameter_mm, before.mu_static, &before.form));
        }
        assert_eq!(parse_mass_range(" 2, 8"), Ok((2.0, 8.0)));
        for bad in ["8,2", "0,2", "2", "a,b", "2,inf"] {
            assert!(parse_mass_range(bad).unwrap_err().contains(bad), "{bad}");
        }
    }

    #[test]
    fn draws_stay_in_the_design_range_and_repeat() {
        for seed in 0..200 {
            let p = random_part(seed);
            assert_eq!(p, random_part(seed));
            assert!(p.mass_kg >= MASS_KG.0 && p.mass_kg <= MASS_KG.1);
            assert!(p.outer_diameter_mm >= DIAMETER_MM.0 && p.outer_diameter_mm <= DIAMETER_MM.1);
            assert!(p.mu_static >= MU_STATIC.0 && p.mu_static <= MU_STATIC.1);
            let form: f64 = p.form.iter().map(|h| h.amplitude_um).sum();
            assert!(form <= FORM_UM + 1e-9 && p.form.iter().all(|h| (FORM_ORDERS.0..=FORM_ORDERS.1).contains(&h.order)));
            // What a part file would hold: it validates like one.
            let text = toml::to_string(&p).unwrap();
            PartPreset::parse(&text, "sweep").unwrap();
        }
    }
}
