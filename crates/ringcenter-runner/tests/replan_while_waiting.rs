//! Re-planning during the wait for the push angle (docs/cycle.md, "Light parts' cycle time"):
//! a light part's push is played from a model the window made while it waited (every 30 deg
//! of turn), not from the one that first planned it; with the option off it is played from the
//! older one; the heavy family re-plans too.
mod common;
use common::*;
use ringcenter_station::events::{Event, Phase};

/// Of the pushes in these cycles, how many were played from a model made during their wait
/// for the push angle (not from the one that first planned them), and how many pushes there
/// were.
fn replanned_share(replan: bool) -> (usize, usize) {
    let p = part("thesis-part-1");
    let (mut replanned, mut total) = (0, 0);
    // Forty cycles, the offsets drawn as a batch draws them: four cycles' 16-20 pushes left the
    // share to chance.
    for seed in 31u64..71 {
        let (offset, dir) = ringcenter_runner::run::random_offset(seed, 1e-3, 20e-3);
        let mut c = config(&p);
        c.replan_while_waiting = replan;
        let o = run(&p, c, seed, offset, dir);
        assert!(o.result.centered && o.result.fault.is_none(), "seed {seed}: {:?}", o.result);
        assert!(o.final_offset_true() <= 2.5e-6, "seed {seed}: {} um", o.final_offset_true() * 1e6);
        let mut during_wait: Vec<f64> = Vec::new();
        let mut waiting = false;
        for e in o.log.iter() {
            match &e.event {
                Event::Phase { phase } => {
                    waiting = *phase == Phase::WaitPushAngle;
                    if waiting {
                        during_wait.clear();
                    }
                }
                Event::Model { estimate, valid: true, .. } if waiting => during_wait.push(estimate.offset),
                Event::PushPlanned(rec) => {
                    total += 1;
                    if during_wait.contains(&rec.offset) {
                        replanned += 1;
                    }
                }
                _ => {}
            }
        }
    }
    (replanned, total)
}

#[test]
fn light_pushes_are_played_from_the_models_of_their_wait() {
    let (on, n_on) = replanned_share(true);
    let (off, n_off) = replanned_share(false);
    println!("replanning: {on} of {n_on} pushes from a model of their wait; without: {off} of {n_off}");
    // Measured (seeds 31-70): 154 of 177, and 0 of 175 without (138 of 164 before the settle
    // counted from the move's end; on the four cycles this test once ran, 19 of 19 on older
    // code, 13 of 16 and then 15 of 20). Re-planned every 30 deg of turn, a push whose wait is
    // shorter keeps its first plan, hence 80 %, not all.
    assert!(on * 10 >= n_on * 8, "replanning: {on} of {n_on} pushes from a model of their wait");
    assert_eq!(off, 0, "without: {off} of {n_off} pushes from a model of their wait");
}

/// Every part re-plans its wait, the heavy family too: a push decided on the first short arc
/// after the last push is played from a longer one. Part 4's cycles that met the part in the
/// jump-in's pause without it (a 32 deg model 7 deg off in direction: `unplanned_contact`),
/// batch 7000 cycle 939 parked and batch 13000 cycle 464 from home, end truly centred.
#[test]
fn heavy_parts_replan_too_and_their_short_arc_contacts_end_centred() {
    assert!(config(&part("thesis-part-1")).replan_while_waiting);
    assert!(config(&part("thesis-part-4")).replan_while_waiting);
    let station = station();
    let p = part("thesis-part-4");
    let c = config(&p);
    for (batch, k, parked) in [(7000, 939, true), (13000, 464, false)] {
        let start = if parked { ringcenter_runner::run::parked(&station, &p, &c) } else { station.clone() };
        let seed = ringcenter_runner::batch::cycle_seed(batch, &p.name, k);
        let out = run_seed(&start, &p, &p, &c, seed);
        assert!(ok(&out, &c), "cycle {k} of batch {batch}: {} ({}), {:?}", out.result.verdict.name(), out.result.decided_by, out.result.fault);
    }
}
