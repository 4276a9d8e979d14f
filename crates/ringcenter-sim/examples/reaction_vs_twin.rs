//! The planner's reaction model beside the twin at nominal friction (issue 5 items 1 and 4,
//! docs/shaping.md "The servo slide" and docs/planning.md "The reaction model"): constant
//! pushes of a resting part with the slide at its plateau before touching, for the rigid
//! pusher (the thesis's model) and the servo-compliant pusher on the preset's carriage and
//! loop. The twin is the default `thesis-prototype` twin with the part's preset friction
//! replaced by mu_s (mu_k 0.75 mu_s, both the planner's nominal).
//!
//!     cargo run --release -p ringcenter-sim --example reaction_vs_twin [PART] [MU_S]

use ringcenter_core::planning::compensation::landing_position;
use ringcenter_core::planning::push_friction::{estimate_push, PushObservation};
use ringcenter_core::planning::reaction::{mm_per_min, simulate, ConstantVelocity, ReactionParams, ReactionTable, TableConfig};
use ringcenter_core::planning::servo_slide::ServoSlide;
use ringcenter_presets::{load_part, load_station, PartPreset};
use ringcenter_sim::push::{run_push, PushSpec};
use ringcenter_sim::{SimOptions, SimStation};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let part_name = args.get(1).map_or("thesis-part-4", |s| s.as_str());
    let mu: f64 = args.get(2).map_or(0.15, |s| s.parse().expect("MU_S must be a number"));
    let mut s = load_station("thesis-prototype").unwrap();
    // Scratch switches for finding where twin and model part (not part of the comparison).
    if std::env::var("TWIN_STICKSLIP").is_ok() {
        s.table.friction_model = ringcenter_presets::FrictionModel::StickSlip;
    }
    if std::env::var("TWIN_ABRUPT").is_ok() {
        s.table.friction_drop = ringcenter_presets::FrictionDrop::Abrupt;
    }
    let mut p = load_part(part_name).unwrap();
    let rigid = ReactionParams {
        mass: p.mass_kg,
        mu_static: mu,
        mu_kinetic: 0.75 * mu,
        viscous: PartPreset::default_viscous_n_s_per_m(p.mass_kg),
        stiffness: s.pusher.stiffness_n_per_mm * 1e3,
        damping: s.pusher.damping_n_s_per_mm * 1e3,
        bias_force: s.probe.force_at_face_n(),
        slide: None,
    };
    let servo = ReactionParams {
        slide: Some(ServoSlide::triple_pole(s.slide.moving_mass_kg, s.slide.stiffness_bandwidth_hz, s.slide.servo_rate_hz).unwrap()),
        ..rigid
    };
    p.mu_static = mu;
    p.mu_kinetic = Some(0.75 * mu);
    let accel = s.slide.max_accel_mm_per_s2 * 1e-3;
    println!("{part_name}, mu_s {mu}: v mm/min | twin peak N, slide um, Hz | rigid peak, slide, Hz | servo peak, slide, Hz");
    for vm in [300.0, 600.0, 1000.0, 1500.0, 2000.0, 3000.0, 4000.0, 5000.0] {
        let v = mm_per_min(vm);
        let dur = TableConfig::DEFAULT.duration(v);
        let mut spec = PushSpec::new(v, v * dur);
        spec.gap = v * v / (2.0 * accel) + 0.5e-3;
        let twin = run_push(&mut SimStation::new(&s, &p, &SimOptions::default()), &spec).unwrap().0;
        let r = simulate(&rigid, &ConstantVelocity(v), dur, None, None).unwrap();
        let c = simulate(&servo, &ConstantVelocity(v), dur, None, None).unwrap();
        let hz = |f: Option<f64>| f.unwrap_or(0.0);
        println!(
            "{vm:6.0} | {:7.1} {:7.1} {:5.1} | {:7.1} {:7.1} {:5.1} | {:7.1} {:7.1} {:5.1}",
            twin.peak_force_n,
            twin.max_free_sliding_um,
            twin.force_dominant_hz,
            r.peak_force,
            r.free_slide * 1e6,
            hz(r.force_frequency),
            c.peak_force,
            c.free_slide * 1e6,
            hz(c.force_frequency)
        );
    }
    let res = |m: &ReactionParams| ReactionTable::build(m, &TableConfig::DEFAULT).unwrap().resonance().unwrap_or(f64::NAN);
    println!("table resonance (median force frequency where contact is lost): rigid {:.1} Hz, servo {:.1} Hz", res(&rigid), res(&servo));
    // Finite pushes as the cycle makes them (touch at the plateau, travel past contact, stop
    // at the slide's acceleration): the part's move beyond the travel, twin against models.
    println!("finite pushes: v mm/min, travel mm | twin move - travel um | rigid | servo | mu from the slide: rigid, servo");
    for vm in [1000.0, 2000.0, 3000.0, 4500.0] {
        for travel in [0.5e-3, 2e-3, 5e-3] {
            let v = mm_per_min(vm);
            let mut spec = PushSpec::new(v, travel);
            spec.gap = v * v / (2.0 * accel) + 0.5e-3;
            spec.settle = 1.0;
            let twin = run_push(&mut SimStation::new(&s, &p, &SimOptions::default()), &spec).unwrap().0;
            let r = landing_position(&rigid, v, travel, accel).unwrap();
            let c = landing_position(&servo, v, travel, accel).unwrap();
            let d = twin.part_displacement_um * 1e-6 - travel;
            let obs =
                PushObservation { velocity: v, travel, decel: accel, peak_force: None, free_slide: Some(d), table_rate: 0.0, offset: 20e-3, profile: None };
            let nominal = |m: &ReactionParams| ReactionParams { mu_static: 0.15, mu_kinetic: 0.1125, ..*m };
            let mu = |m: &ReactionParams| estimate_push(&nominal(m), &obs).unwrap().map_or(f64::NAN, |e| e.mu_static);
            println!(
                "{vm:6.0} {:4.1} | {:8.1} | {:8.1} | {:8.1} | {:.4} {:.4}",
                travel * 1e3,
                d * 1e6,
                (r - travel) * 1e6,
                (c - travel) * 1e6,
                mu(&rigid),
                mu(&servo)
            );
        }
    }
}
