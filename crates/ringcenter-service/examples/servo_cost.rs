//! The longest servo task of cycles on the virtual executor, wall clock. The virtual executor
//! runs the planning task in place, inside the tick that asks for a plan, so this is what the
//! planner would cost a servo tick without its own thread (the real-time executor runs it on
//! the modelling thread: `ringcenter jitter --cycle` prints its "plan task" row).
use ringcenter_hal::{Station, VirtualTime};
use ringcenter_presets::{load_part, load_station};
use ringcenter_runner::run::random_offset;
use ringcenter_sim::{SimOptions, SimStation};
use ringcenter_station::{Cycle, CycleConfig};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let part_name = args.first().cloned().unwrap_or("thesis-part-1".into());
    let cycles: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(5);
    let station = load_station("thesis-prototype").unwrap();
    let part = load_part(&part_name).unwrap();
    for k in 0..cycles {
        let seed = ringcenter_runner::batch::cycle_seed(1000, &part.name, k as usize);
        let (offset, direction) = random_offset(seed, 1e-3, 20e-3);
        let opt = SimOptions { seed, part_centre: [offset * direction.cos(), offset * direction.sin()], ..SimOptions::default() };
        let mut sim = SimStation::new(&station, &part, &opt);
        let mut cycle = Cycle::new(CycleConfig::new(&station, &part), sim.info().clone()).unwrap();
        sim.configure().unwrap();
        sim.activate().unwrap();
        let dt = cycle.config().servo_period();
        let (mut worst, mut over_10, mut kk) = (0.0f64, 0, 0u64);
        while !cycle.finished() && kk < 20000 {
            kk += 1;
            let t = kk as f64 * dt;
            sim.advance_to(t).unwrap();
            let _ = sim.heartbeat();
            let fb = sim.read().unwrap();
            let n0 = cycle.log().events.len();
            let phase = cycle.phase();
            let w = std::time::Instant::now();
            cycle.servo(t, &fb, &mut sim);
            let c = w.elapsed().as_secs_f64();
            if c > 0.005 && std::env::var_os("SHOW").is_some() {
                let kinds: Vec<String> =
                    cycle.log().events[n0..].iter().map(|e| serde_json::to_value(e).unwrap()["event"].as_str().unwrap_or("").to_string()).collect();
                println!("  t {t:.2} {:.1} ms in {phase:?}: {}", c * 1e3, kinds.join(" "));
            }
            if cycle.model_due(&fb) {
                cycle.model(t, &fb);
            }
            worst = worst.max(c);
            over_10 += (c > 0.01) as u32;
        }
        println!("{part_name} cycle {k}: worst servo task {:.1} ms, {over_10} ticks over 10 ms", worst * 1e3);
    }
}
