//! Which parts the planner's model puts in the heavy (quantum) family, by mass and friction:
//! `family_scan` prints the one-quantum design (quantum, travel band) of the thesis station's
//! slide for masses 1-20 kg at mu_s 0.10-0.25.
use ringcenter_presets::*;
use ringcenter_station::*;
fn main() {
    let station = load_station("thesis-prototype").unwrap();
    let part = load_part("thesis-part-4").unwrap();
    for mass in [1.0, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 7.0, 8.0, 10.0, 20.0] {
        let mut line = format!("{mass:5.1} kg:");
        let cfg = CycleConfig::new(&station, &PartPreset { mass_kg: mass, ..part.clone() });
        for mu in [0.10, 0.15, 0.20, 0.25] {
            let model = ringcenter_core::planning::reaction::ReactionParams {
                mu_static: mu,
                mu_kinetic: 0.75 * mu,
                slide: cfg.slide_loop,
                bias_force: 0.0,
                ..cfg.reaction
            };
            let phys = ringcenter_station::config::PartPhysics::of(&model, station.slide.max_accel_mm_per_s2 * 1e-3).unwrap();
            line += &match phys.quantum {
                Some(q) => format!("  mu {mu:.2}: q {:5.1} um travel {:5.1}-{:5.1}", q.quantum * 1e6, q.travel_min * 1e6, q.travel_max * 1e6),
                None => format!("  mu {mu:.2}: {:>29}", "light"),
            };
        }
        println!("{line}");
    }
}
