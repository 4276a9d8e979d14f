//! Twin response to short pushes: `sweep PART` prints the part's move against the travel past
//! first contact for a few push velocities (a still table, no controller).
use ringcenter_presets::*;
use ringcenter_sim::push::{run_push, PushSpec};
use ringcenter_sim::{SimOptions, SimStation};
fn main() {
    let station = load_station("thesis-prototype").unwrap();
    let part = load_part(&std::env::args().nth(1).unwrap_or("thesis-part-4".into())).unwrap();
    let vs: Vec<f64> = std::env::var("V").unwrap_or("30,100,300,1000".into()).split(',').map(|s| s.parse().unwrap()).collect();
    for v_mm_min in vs {
        let mut line = format!("v {v_mm_min:5}:");
        for t_um in (std::env::var("T0").map(|s| s.parse().unwrap()).unwrap_or(2)..=std::env::var("T1").map(|s| s.parse().unwrap()).unwrap_or(40))
            .step_by(std::env::var("TS").map(|s| s.parse().unwrap()).unwrap_or(2))
        {
            let mut sim = SimStation::new(&station, &part, &SimOptions { noise: false, ..Default::default() });
            let mut spec = PushSpec::new(v_mm_min / 6e4, t_um as f64 * 1e-6);
            spec.gap = 0.1e-3;
            let (o, _) = run_push(&mut sim, &spec).unwrap();
            line += &format!(" {t_um}:{:.1}", o.part_displacement_um);
        }
        println!("{line}");
    }
}
