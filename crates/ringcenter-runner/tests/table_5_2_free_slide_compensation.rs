//! Thesis Table 5.2 (free-sliding compensation, 10 cycles a case on its 18.9 kg part):
//! without compensation 7.1 overshoots, 11.4 pushes and 24.0 s per cycle; with it 2.3, 9.4 and
//! 20.2 s. The issue asks for the shape: with compensation, fewer overshoots, fewer pushes and
//! shorter cycles, on thesis-part-1 and thesis-part-4. 12 seeded cycles a case here (the
//! 50-cycle figures are in docs/cycle.md, from `ringcenter batch ... --no-free-slide-compensation`).

use ringcenter_presets::{load_part, load_station};
use ringcenter_runner::{run_batch, BatchSpec, PartStats};
use ringcenter_station::CycleConfig;

fn batch(part: &str, compensation: bool) -> PartStats {
    let station = load_station("thesis-prototype").unwrap();
    let p = load_part(part).unwrap();
    let mut c = CycleConfig::new(&station, &p);
    c.compensation = compensation;
    // As in the thesis's experiment, the cycle pushes on however far the part overshoots
    // (uncompensated, part 1 is thrown across the centre push after push).
    c.runaway_growth = f64::INFINITY;
    let spec = BatchSpec { station, parts: vec![(p, c)], cycles: 12, seed: 52, offset_min: 1e-3, offset_max: 20e-3 };
    run_batch(&spec, &|| {}).unwrap().remove(0)
}

#[test]
fn table_5_2_compensation_means_fewer_overshoots_fewer_pushes_shorter_cycles() {
    for part in ["thesis-part-1", "thesis-part-4"] {
        let on = batch(part, true);
        let off = batch(part, false);
        println!(
            "{part}: overshoots {:.2} -> {:.2}, pushes {:.1} -> {:.1}, mean time {:.1} -> {:.1} s, centred {} -> {} of 12",
            off.overshoots_per_cycle,
            on.overshoots_per_cycle,
            off.pushes_mean,
            on.pushes_mean,
            off.cycle_time_s.mean,
            on.cycle_time_s.mean,
            off.centered,
            on.centered
        );
        assert!(on.overshoots_per_cycle < off.overshoots_per_cycle, "{part}: overshoots");
        assert!(on.pushes_mean < off.pushes_mean, "{part}: pushes");
        assert!(on.cycle_time_s.mean < off.cycle_time_s.mean, "{part}: cycle time");
    }
}
