//! The README's 4-part batch (50 cycles, offsets 1-20 mm, as `ringcenter batch`) with the
//! planner's reaction model on the rigid or the servo-compliant pusher (issue 5 item 1,
//! docs/planning.md): `servo_model SEED [CYCLES]`; SERVO=1 gives the planner's model the
//! station's slide loop, SERVO=0 takes it away, unset keeps `CycleConfig::new`'s choice;
//! EST=1 turns live friction estimation on; BANDSTOP=1 turns the heavy parts' shaping on (its `auto` band from the same model);
//! SLIDE_LOOP=0 takes the slide loop out of the models built from `CycleConfig::slide_loop`
//! (the friction estimate's); PARTS=thesis-part-4 restricts the batch.
use ringcenter_core::planning::servo_slide::ServoSlide;
use ringcenter_presets::*;
use ringcenter_runner::batch::{run_batch, BatchSpec};
use ringcenter_station::CycleConfig;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let seed: u64 = a.get(1).map_or(1, |s| s.parse().expect("SEED"));
    let cycles: usize = a.get(2).map_or(50, |s| s.parse().expect("CYCLES"));
    let flag = |n: &str| std::env::var(n).ok().map(|v| v != "0");
    let station = load_station("thesis-prototype").unwrap();
    let names = std::env::var("PARTS").unwrap_or("thesis-part-1,thesis-part-2,thesis-part-3,thesis-part-4".into());
    let slide = ServoSlide::triple_pole(station.slide.moving_mass_kg, station.slide.stiffness_bandwidth_hz, station.slide.servo_rate_hz).unwrap();
    let parts = names
        .split(',')
        .map(|n| {
            let part = load_part(n).unwrap();
            let mut c = CycleConfig::new(&station, &part);
            match flag("SERVO") {
                Some(true) => c.reaction.slide = Some(slide),
                Some(false) => c.reaction.slide = None,
                None => {}
            }
            if flag("SLIDE_LOOP") == Some(false) {
                c.slide_loop = None;
            }
            if let Some(e) = flag("EST") {
                c.friction_estimation = e;
            }
            if let Some(b) = flag("BANDSTOP") {
                c.bandstop = b;
            }
            (part, c)
        })
        .collect();
    let spec = BatchSpec { station, parts, cycles, seed, offset_min: 1e-3, offset_max: 20e-3 };
    let t0 = std::time::Instant::now();
    let rows = run_batch(&spec, &|| {}).unwrap();
    println!(
        "seed {seed}, SERVO {:?}, SLIDE_LOOP {:?}, EST {:?}, BANDSTOP {:?}, {:.1} s wall",
        flag("SERVO"),
        flag("SLIDE_LOOP"),
        flag("EST"),
        flag("BANDSTOP"),
        t0.elapsed().as_secs_f64()
    );
    println!("| part | centred | time mean / median / p95 / max (s) | pushes | overshoots / cycle | angular error < 1 mm / all (deg) | faults |");
    for r in rows {
        let t = r.cycle_time_s;
        println!(
            "| {} | {}/{} | {:.1} / {:.1} / {:.1} / {:.1} | {:.1} | {:.2} | {:.1} / {:.1} | {:?} |",
            r.part,
            r.centered,
            r.cycles,
            t.mean,
            t.median,
            t.p95,
            t.max,
            r.pushes_mean,
            r.overshoots_per_cycle,
            r.angular_error_below_1mm_deg,
            r.angular_error_deg,
            r.faults
        );
    }
}
