//! The running offset P (thesis eq. 6.16-6.18) on pushes of other sizes than the ones that
//! taught it (docs/cycle.md, "A push's overshoot no longer shortens the smallest pushes"): a
//! push asked more than `AdaptationConfig::shorten_below` may take P down only to zero. Each
//! case is one seeded cycle of `ringcenter batch` (same seeds as the batch's rows).

mod common;

use ringcenter_runner::batch::cycle_spec;
use ringcenter_runner::run::run_cycle;
use ringcenter_station::events::Event;

/// Cycle `k` of `part` in `ringcenter batch --seed SEED [--start-parked]`, and whether it ended
/// ok with its true offset within the tolerance.
fn batch_cycle(part: &str, seed: u64, k: usize, start_parked: bool) -> (ringcenter_runner::RunOutcome, bool) {
    let part = common::part(part);
    let config = common::config(&part);
    let out = run_cycle(&cycle_spec(&common::station(), &part, &config, seed, k, (1e-3, 20e-3), start_parked)).unwrap();
    let ok = common::ok(&out, &config);
    (out, ok)
}

/// Part 1, cycle 16 of `batch --seed 62000 --start-parked`: its third push, 40 um asked at 193
/// mm/min, moved 46 um (the breakaway jump the planner's model lacks) and taught P -7.5 um; the
/// 3 um push after it then stopped short of breaking the part loose, twice. Now that push
/// teaches nothing, and the small pushes after it run with P at zero or above.
#[test]
fn a_fast_push_that_slid_past_its_aim_does_not_shorten_the_small_pushes_after_it() {
    let (out, ok) = batch_cycle("thesis-part-1", 62000, 16, true);
    let plans: Vec<(f64, f64)> =
        out.log.iter().filter_map(|e| if let Event::PushPlanned(p) = &e.event { Some((p.offset, p.adaptation)) } else { None }).collect();
    println!("pushes (offset um, P um): {:?}", plans.iter().map(|(d, p)| (d * 1e6, p * 1e6)).collect::<Vec<_>>());
    let small: Vec<_> = plans.iter().filter(|(d, _)| *d < 5e-6).collect();
    assert!(!small.is_empty(), "no push from under 5 um in this cycle any more: {plans:?}");
    assert!(small.iter().all(|(_, p)| *p >= 0.0), "a small push ran with a negative P: {plans:?}");
    assert!(ok, "{:?}", out.result);
}

/// Part 4, cycle 466 of `batch --seed 1000`: a 152 um push missed and P took its 131 um gap;
/// the next push moved 290 um for 150 asked. Its overshoot must still take P back down (with
/// long pushes teaching P nothing, every later push moved twice its offset and the cycle timed
/// out at 95 um): it does, to zero, and the cycle centres.
#[test]
fn a_long_push_overshooting_after_a_miss_takes_back_its_lengthening() {
    let (out, ok) = batch_cycle("thesis-part-4", 1000, 466, false);
    println!("{:?}, true final {:.2} um", out.result, out.final_offset_true() * 1e6);
    assert!(ok, "{:?}", out.result);
}
