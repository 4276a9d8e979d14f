//! Thesis Table 5.2 (free-sliding compensation, 10 cycles a case on its 18.9 kg part): without
//! compensation 7.1 overshoots, 11.4 pushes and 24.0 s per cycle; with it 2.3, 9.4 and 20.2 s.
//! The shape to reproduce: with compensation fewer overshoots, fewer pushes, shorter cycles.
//!
//! On our cycle the effect is large on a light part and small on the heavy one, whose endgame
//! (quanta on a standing table) bounds its overshoots either way. 40 cycles each (examples/exp,
//! seed 7000, NORUNAWAY=1): thesis-part-1 with / without 2.12 / 4.12 overshoots, 4.55 / 8.35
//! pushes, median 12.5 / 20.6 s; thesis-part-4 2.55 / 2.85 overshoots, 5.92 / 6.25 pushes, 22.4 /
//! 25.2 s. Part 4's differences are within a 40-cycle sample's scatter, so only part 1's shape
//! is asserted, on fresh seeds (docs/cycle.md has both rows; the thesis's part 4 difference does
//! not reproduce on this cycle).

mod common;

use ringcenter_runner::batch::summarise;
use ringcenter_runner::PartStats;

fn batch(part: &str, compensation: bool, seeds: &[u64]) -> PartStats {
    let p = common::part(part);
    let mut c = common::config(&p);
    c.compensation = compensation;
    // As in the thesis's experiment, the cycle pushes on however far the part overshoots.
    c.runaway_growth = f64::INFINITY;
    let outs: Vec<_> = seeds.iter().map(|&s| common::run_seed(&common::station(), &p, &p, &c, s)).collect();
    summarise(part, &c, &outs)
}

#[test]
fn table_5_2_compensation_means_fewer_overshoots_fewer_pushes_shorter_cycles_on_a_light_part() {
    let (seeds, fresh) = common::fresh("table_5_2_compensation", 16);
    let on = batch("thesis-part-1", true, &seeds);
    let off = batch("thesis-part-1", false, &seeds);
    println!(
        "thesis-part-1: overshoots {:.2} -> {:.2}, pushes {:.1} -> {:.1}, mean time {:.1} -> {:.1} s",
        off.overshoots_per_cycle, on.overshoots_per_cycle, off.pushes_mean, on.pushes_mean, off.cycle_time_s.mean, on.cycle_time_s.mean
    );
    assert!(on.overshoots_per_cycle < off.overshoots_per_cycle, "overshoots; {fresh}");
    assert!(on.pushes_mean < off.pushes_mean, "pushes; {fresh}");
    assert!(on.cycle_time_s.mean < off.cycle_time_s.mean, "cycle time; {fresh}");
}
