//! A small batch over the four thesis parts: `mini N` (RPM, RESPONSE_GAIN, LEARN_BELOW_UM
//! override the configuration for experiments).
use ringcenter_presets::*;
use ringcenter_runner::*;
use ringcenter_station::CycleConfig;
fn env(name: &str) -> Option<f64> {
    std::env::var(name).ok().map(|s| s.parse().unwrap())
}
fn main() {
    let n: usize = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(6);
    let parts: Vec<String> = std::env::var("PARTS").unwrap_or("1,2,3,4".into()).split(',').map(|p| format!("thesis-part-{p}")).collect();
    let station = load_station("thesis-prototype").unwrap();
    let parts = parts
        .iter()
        .map(|p| {
            let part = load_part(p).unwrap();
            let mut c = CycleConfig::new(&station, &part);
            if let Some(rpm) = env("RPM") {
                c.spindle_max_speed = rpm * std::f64::consts::TAU / 60.0;
            }
            if let Some(g) = env("RESPONSE_GAIN") {
                c.adaptation_config.response_gain = g;
            }
            if let Some(f) = env("FREE_FRACTION") {
                c.compensation_config.max_free_slide_fraction = f;
            }
            if let Some(v) = env("SEARCH_MM_S") {
                c.search_velocity = v * 1e-3;
            }
            if let Some(s) = env("SETTLE_S") {
                c.settle = s;
            }
            if let Some(r) = env("REACH") {
                c.follow_reach = r;
            }
            if let Some(w) = env("FINE_RPM") {
                c.fine_spindle_speed = (w > 0.0).then_some(w * std::f64::consts::TAU / 60.0);
            }
            if let Some(v) = env("FINE_V") {
                c.fine_velocity = (v > 0.0).then_some(v / 60e3);
            }
            if let Some(m) = env("MARGIN") {
                c.centred_margin_bands = m;
            }
            if let Some(a) = env("AIM") {
                c.moves.aim_fraction = a;
            }
            if let Some(l) = env("LEARN_BELOW_UM") {
                c.adaptation_config.learn_below = l * 1e-6;
            }
            (part, c)
        })
        .collect();
    let spec = BatchSpec { station, parts, cycles: n, seed: env("SEED").unwrap_or(1.0) as u64, offset_min: 1e-3, offset_max: 20e-3 };
    let rows = run_batch(&spec, &|| {}).unwrap();
    for r in rows {
        println!(
            "{:14} ok {:2}/{} time med {:5.1} p95 {:5.1} max {:5.1} pushes {:4.1} over {:3.1} ang {:4.1}/{:4.1} final med {:4.2} max {:5.2} rtf {:4.0} {:?}",
            r.part,
            r.centered,
            r.cycles,
            r.cycle_time_s.median,
            r.cycle_time_s.p95,
            r.cycle_time_s.max,
            r.pushes_mean,
            r.overshoots_per_cycle,
            r.angular_error_below_1mm_deg,
            r.angular_error_deg,
            r.final_offset_true_um.median,
            r.final_offset_true_um.max,
            r.cycle_time_s.mean * r.cycles as f64 / r.wall_time_s,
            r.faults
        );
    }
}
