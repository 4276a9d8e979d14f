//! The heavy part's quantum endgame made sure (issue 5, shaping on by default; thesis ch. 5 and
//! docs/cycle.md "Making the endgame sure"): the part-4 cycles that stalled or ended off the
//! truth before now centre, each for the reason it failed:
//! - a partial slip judged as a quantum (18 um against 35) had become the running mean's first
//!   sighting, and its 10.8 deg turn the aim correction: every later plan was wrong (timeout);
//! - landings 1.5-2.5 um true, estimated 2.0-2.8 um on one revolution, were pushed a quantum
//!   out again and again (timeout);
//! - a landing estimated at 2.00 um on one revolution was 2.52 um true (off the truth).
//!
//! Each is one seeded cycle of `ringcenter batch` (same seeds as the batch's rows).

mod common;

use ringcenter_runner::batch::legacy_cycle_seed;
use ringcenter_runner::run::random_offset;

/// Cycle `k` of part 4 in batch `seed`, as row `row` (0: part 4 alone; 3: its row of the
/// 4-part batch), with shaping on or off: (centred, true final offset um, cycle time s).
fn cycle(seed: u64, row: usize, k: usize, bandstop: bool) -> (bool, f64, f64) {
    let p = common::part("thesis-part-4");
    let mut c = common::config(&p);
    c.bandstop = bandstop;
    let s = legacy_cycle_seed(seed, row, k);
    let (offset, direction) = random_offset(s, 1e-3, 20e-3);
    let o = common::run(&p, c, s, offset, direction);
    (o.result.centered && o.result.fault.is_none(), o.final_offset_true() * 1e6, o.result.cycle_time)
}

fn assert_centres(seed: u64, row: usize, k: usize, bandstop: bool) {
    let (centred, fin, t) = cycle(seed, row, k, bandstop);
    println!("seed {seed} row {row} cycle {k} shaping {bandstop}: centred {centred}, {fin:.2} um true, {t:.1} s");
    // The tolerance: the true final offset within 2.5 um, within the 60 s timeout.
    assert!(centred && fin <= 2.5, "seed {seed} row {row} cycle {k}: centred {centred}, {fin:.2} um true after {t:.1} s");
}

#[test]
fn a_partial_slip_does_not_become_the_quantum() {
    assert_centres(1, 3, 35, true);
}

#[test]
fn a_landing_just_outside_on_one_revolution_is_not_pushed_out_again() {
    assert_centres(2, 3, 6, true);
    assert_centres(2, 3, 21, false);
}

#[test]
fn a_landing_at_the_limit_is_judged_on_two_revolutions() {
    assert_centres(2, 0, 46, true);
}

/// After a push on a standing table the cycle measures while the table speeds up again (issue
/// 13: it waited for the speed, a second a push), a sample only where the angle has advanced by
/// what a tick turns at the speed it is going to, so that the slow first degrees are not
/// crowded into the fit; the cycle still centres.
#[test]
fn the_table_speeding_up_after_a_standing_push_is_measured_at_its_final_spacing() {
    use ringcenter_station::events::Event;
    let p = common::part("thesis-part-4");
    let config = common::config(&p);
    let (w_max, dt) = (config.spindle_max_speed, config.servo_period());
    let o = common::run(&p, config, 7, 5e-3, 0.7);
    assert!(o.result.centered && o.final_offset_true() <= 2.5e-6, "{} ({})", o.result.verdict.name(), o.result.decided_by);
    let log: Vec<_> = o.log.iter().collect();
    let mut stopped = false;
    let mut resumes = 0;
    for (i, e) in log.iter().enumerate() {
        match e.event {
            Event::SpindleSpeed { speed } if speed == 0.0 => stopped = true,
            Event::SpindleSpeed { speed } if stopped && speed > 0.0 => {
                stopped = false;
                resumes += 1;
                assert!((speed - w_max).abs() < 1e-9, "resumes at {speed} rad/s");
                // The ramp to 60 rpm takes a second at the spindle's 60 rpm/s: its first 0.9 s.
                let thetas: Vec<f64> =
                    log[i..].iter().take_while(|s| s.t < e.t + 0.9).filter_map(|s| if let Event::Sample(x) = s.event { Some(x.theta) } else { None }).collect();
                // 0.9 s of ramp turns the table 146 deg: about 40 samples at 3.6 deg, against
                // 90 ticks.
                assert!((30..=50).contains(&thetas.len()), "{} samples in the ramp at {:.2} s", thetas.len(), e.t);
                for w in thetas.windows(2) {
                    assert!((w[1] - w[0]).abs() >= w_max * dt * (1.0 - 1e-9), "spacing {:.3} deg at {:.2} s", (w[1] - w[0]).to_degrees(), e.t);
                }
            }
            _ => {}
        }
    }
    assert!(resumes >= 1, "no push on a standing table in this cycle");
}
