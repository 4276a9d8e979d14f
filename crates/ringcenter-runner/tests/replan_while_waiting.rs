//! Re-planning during the wait for the push angle (docs/cycle.md, "Light parts' cycle time"):
//! a light part's push is played from the newest valid model the window has when it starts,
//! not from the one that first planned it; with the option off it is played from the older
//! one; the heavy family keeps it off.
mod common;
use common::*;
use ringcenter_station::events::Event;

/// Of the pushes in these cycles, how many were played from the newest valid model seen
/// before they started, and how many pushes there were.
fn newest_model_share(replan: bool) -> (usize, usize) {
    let p = part("thesis-part-1");
    let (mut newest, mut total) = (0, 0);
    for (seed, offset_mm, dir) in [(31u64, 6.0, 0.4), (32, 12.0, 2.5), (33, 3.0, 4.0), (34, 17.0, 5.5)] {
        let mut c = config(&p);
        c.replan_while_waiting = replan;
        let o = run(&p, c, seed, offset_mm * 1e-3, dir);
        assert!(o.result.centered && o.result.fault.is_none(), "seed {seed}: {:?}", o.result);
        assert!(o.final_offset_true() <= 2.5e-6, "seed {seed}: {} um", o.final_offset_true() * 1e6);
        let mut last_valid = None;
        for e in o.log.iter() {
            match &e.event {
                Event::Model { estimate, valid: true, .. } => last_valid = Some(estimate.offset),
                Event::PushPlanned(rec) => {
                    total += 1;
                    if last_valid == Some(rec.offset) {
                        newest += 1;
                    }
                }
                _ => {}
            }
        }
    }
    (newest, total)
}

#[test]
fn light_pushes_are_played_from_the_newest_model() {
    let (on, n_on) = newest_model_share(true);
    let (off, n_off) = newest_model_share(false);
    // Measured (seeds 31-34): on 18 of 18, off 0 of 23 (and 5 more pushes). A push may keep an
    // older plan when the fresher one's start angle has just passed, hence 80 %, not all.
    assert!(on * 10 >= n_on * 8, "replanning: {on} of {n_on} pushes from the newest model");
    assert!(off * 10 <= n_off * 3, "without: {off} of {n_off} pushes from the newest model");
}

#[test]
fn the_heavy_family_does_not_replan() {
    assert!(config(&part("thesis-part-1")).replan_while_waiting);
    assert!(!config(&part("thesis-part-4")).replan_while_waiting);
}
