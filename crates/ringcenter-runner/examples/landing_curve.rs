//! The planner's reaction model beside the twin for the smallest pushes: `landing_curve PART
//! [V_MM_PER_MIN]` prints where the planner's model lands the part for pusher travels past
//! first contact of 0.5-10 um (the twin's own figures: `ringcenter sim push --distance-mm T
//! --gap-um 0`).
use ringcenter_core::planning::compensation::landing_position;
use ringcenter_presets::{load_part, load_station};
use ringcenter_station::CycleConfig;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let fail = |what: String| -> ! {
        eprintln!("landing_curve: {what}");
        std::process::exit(2)
    };
    let part = load_part(args.get(1).map_or("thesis-part-1", |s| s.as_str())).unwrap_or_else(|e| fail(e.to_string()));
    let v = match args.get(2) {
        None => 30.0,
        Some(s) => {
            s.parse::<f64>().ok().filter(|v| *v > 0.0 && v.is_finite()).unwrap_or_else(|| fail(format!("velocity {s:?} is not a positive number of mm/min")))
        }
    } / 6e4;
    let station = load_station("thesis-prototype").unwrap_or_else(|e| fail(e.to_string()));
    let cfg = CycleConfig::new(&station, &part);
    let params = ringcenter_core::planning::reaction::ReactionParams { slide: cfg.slide_loop, ..cfg.reaction };
    let decel = station.slide.max_accel_mm_per_s2 * 1e-3;
    println!("{} at {:.0} mm/min: min_contact_travel {:?} um", part.name, v * 6e4, cfg.compensation_config.min_contact_travel.map(|t| t * 1e6));
    for k in 1..=20 {
        let t = 0.5e-6 * k as f64;
        let landed = landing_position(&params, v, t, decel).unwrap_or_else(|e| fail(e.to_string()));
        println!("  travel {:5.1} um -> landed {:6.2} um", t * 1e6, landed * 1e6);
    }
}
