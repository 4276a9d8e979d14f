//! Robustness to the true friction (issue 5): the controller keeps its nominal mu_s 0.15 while
//! the twin's part has its preset friction scaled by 0.6 or 1.4 (mu_k with it). With live
//! friction estimation every cycle should centre and need fewer pushes than without it.
//! Measured on seeded batches of 3 to 24 cycles (`examples/robust.rs`, seed 5: the same cycles), with the
//! estimate inverting the nominal model on the slide's servo loop and the turning table
//! (docs/planning.md, "Live friction estimation in the cycle"): part 4 at 0.6 and 1.4 and part
//! 1 at 1.4 meet that; part 1 at 0.6 cannot (below) and is ignored with its figures and reason.

mod common;

use ringcenter_station::events::Fault;

/// (centred, mean pushes) over `n` seeded cycles.
fn batch(part: &str, factor: f64, estimation: bool, n: u64) -> (usize, f64) {
    let p = common::part(part);
    let truth = common::with_friction(&p, factor);
    let mut config = common::config(&p);
    config.friction_estimation = estimation;
    // The question is how many pushes centring takes: both cycles push on to the timeout
    // rather than stop at `part_runs_away` (kept for the last test below).
    config.runaway_growth = f64::INFINITY;
    let (mut ok, mut pushes) = (0, 0);
    for k in 0..n {
        let out = common::run_off_nominal(&p, &truth, &config, k);
        ok += (out.result.centered && out.final_offset_true() <= 2.5e-6) as usize;
        pushes += out.result.pushes;
    }
    (ok, pushes as f64 / n as f64)
}

fn gate(part: &str, factor: f64, n: u64) {
    let on = batch(part, factor, true, n);
    let off = batch(part, factor, false, n);
    println!("{part} mu x{factor}: estimation off {}/{n} centred, {:.2} pushes; on {}/{n}, {:.2} pushes", off.0, off.1, on.0, on.1);
    assert_eq!(on.0 as u64, n, "{part} mu x{factor}: every cycle centres with estimation");
    assert!(on.1 < off.1, "{part} mu x{factor}: fewer pushes with estimation");
}

/// 24 cycles, shaping on: estimation off 23/24 centred with 10.71 pushes, on 24/24 with 9.33
/// (a perfect estimate, BELIEF=0.6 EST=0 in `examples/robust.rs`: 23/24, 7.71). Before the
/// estimate's model followed the push as it closed on the part (the table's approach, the
/// shaped stream; docs/cycle.md, "Robustness to the true friction"): on 23/24 with 9.75.
#[test]
fn heavy_part_friction_40_percent_low() {
    gate("thesis-part-4", 0.6, 24);
}

/// 24 cycles: estimation off 20/24 centred with 10.04 pushes, on 24/24 with 8.67 (a perfect
/// estimate, BELIEF=1.4 EST=0: 22/24, 8.58). Off, the four misses are endgame timeouts. On, two
/// things carry it (docs/cycle.md, "Robustness to the true friction"): the estimate's model
/// follows each push as it closed on the part (before: on 20/24 with 10.29), and the quantum
/// push's travel past contact grows with the cycle's estimates above the nominal (before: 22/24
/// with 9.17; with the dead-banded planning value instead of the estimates' mean, 23/24 with
/// 8.71: one cycle whose only long push read 0.172 kept the nominal travel and timed out).
#[test]
fn heavy_part_friction_40_percent_high() {
    gate("thesis-part-4", 1.4, 24);
}

/// 24 cycles: estimation off 24/24 centred with 7.25 pushes, on 24/24 with 5.62 (a perfect
/// estimate, BELIEF=1.4 EST=0: 5.92, the spindle rule then also knowing the friction). The
/// estimates run +1.4 % (median of 12 cycles; 10-90 %: -3.5 / +16.3 %) against the true 0.21.
/// (Before the estimate's model followed the push as it closed on the part: 5.96; on session
/// 2's code, before the 0.14 N follow set point and the re-planning while waiting, 6.50 pushes
/// both ways on the first six.)
#[test]
fn light_part_friction_40_percent_high() {
    gate("thesis-part-1", 1.4, 24);
}

/// Not met, and not possible on this station: at mu_k 0.068 the part's kinetic friction
/// (0.51 N) is below the probe's gauging force at the pusher face (0.69 N), so after every push
/// the probe drives it on for millimetres (its static friction, 0.68 N, does not even hold it
/// against the probe there). The thesis sizes the station by the same rule (ch. 3: 0.5 kg is the
/// smallest part at mu_s 0.15 for the 0.7 N gauge). What the cycle does instead is tested below.
#[test]
#[ignore]
fn light_part_friction_40_percent_low() {
    gate("thesis-part-1", 0.6, 6);
}

/// Outside the envelope the cycle stops with a fault that says why, at the first push that
/// made the offset worse by a millimetre (after 1-16 pushes on seeds 5000-5005), instead of pushing on until the probe loses the part
/// (before `Fault::PartRunsAway`, seeds 5000-5005 ended in probe_over_range after 7-10 pushes
/// with the part 0.37-0.82 m away: pushed out past the largest offset at 60 rpm, it slid off).
#[test]
fn light_part_below_the_probe_force_faults_as_running_away() {
    let p = common::part("thesis-part-1");
    let truth = common::with_friction(&p, 0.6);
    let config = common::config(&p);
    for k in 0..3 {
        let seed = 5000 + k;
        let out = common::run_off_nominal(&p, &truth, &config, k);
        match &out.result.fault {
            Some(Fault::PartRunsAway { detail }) => assert!(detail.contains("0.69 N"), "{detail}"),
            other => panic!("seed {seed}: expected part_runs_away, got {other:?}"),
        }
        assert!(out.result.cycle_time < 30.0, "seed {seed}: the fault came only after {:.1} s", out.result.cycle_time);
        assert!(out.final_offset_true() < 25e-3, "seed {seed}: part left {:.1} mm off", out.final_offset_true() * 1e3);
    }
}
