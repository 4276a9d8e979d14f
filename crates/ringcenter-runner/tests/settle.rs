//! The settle after a push is the part's time to finish sliding, counted from the end of the
//! controlled move (docs/cycle.md, "The settle counted from the move's end"): a light part's
//! lifted probe spends it backing off and landing, and the cycle measures from the landing;
//! a heavy part (no lift) waits it out after the move.

mod common;

use ringcenter_station::events::Event;
use ringcenter_station::Phase;

/// (move end, settle entry, follow entry) for each push of a cycle of `part`, s.
fn settles(part: &str, seed: u64) -> (Vec<(f64, f64, f64)>, f64, f64) {
    let p = common::part(part);
    let config = common::config(&p);
    let (settle, tick) = (config.settle, config.servo_period());
    let o = common::run(&p, config, seed, 5e-3, 0.7);
    assert!(o.result.centered && o.final_offset_true() <= 2.5e-6, "{part}: {} ({})", o.result.verdict.name(), o.result.decided_by);
    let (mut out, mut prev, mut moved, mut settled) = (Vec::new(), None, f64::NAN, f64::NAN);
    for e in o.log.iter() {
        if let Event::Phase { phase } = e.event {
            if prev == Some(Phase::ControlledMove) {
                moved = e.t;
            }
            if phase == Phase::Settle {
                settled = e.t;
            }
            if phase == Phase::Follow && prev == Some(Phase::Settle) {
                out.push((moved, settled, e.t));
            }
            prev = Some(phase);
        }
    }
    assert!(!out.is_empty(), "{part}: no push");
    (out, settle, tick)
}

#[test]
fn a_light_part_measures_from_the_landing_once_its_settle_has_passed() {
    let (pushes, settle, tick) = settles("thesis-part-1", 3);
    for (moved, settled, follow) in pushes {
        // The back-off and the landing outlast the settle: one tick, not 0.2 s more.
        assert!(settled - moved >= settle, "the lifted probe landed {:.3} s after the move", settled - moved);
        assert!(follow - settled <= tick + 1e-9, "measured {:.3} s after the landing", follow - settled);
    }
}

#[test]
fn a_heavy_part_waits_its_settle_after_the_move() {
    let (pushes, settle, _) = settles("thesis-part-4", 3);
    for (moved, settled, follow) in pushes {
        assert!(settled - moved < 1e-9, "the settle began {:.3} s after the move", settled - moved);
        assert!(follow - moved >= settle - 1e-9, "measured {:.3} s after the move", follow - moved);
    }
}
