//! SEED-NOTES section 9, closed-form checks: a 1 kg block driven through a 2 N/m spring whose
//! end moves at 0.1 m/s, static 1.5 N, kinetic 1 N: slip 2.611259 s, stick 5.000000 s, period
//! 7.611259 s, spring force between 0.5 and 1.5 N, peak velocity 0.467423 m/s. The pusher
//! contact here is that spring (undamped, 0.002 N/mm): its force stays positive, so the
//! unilateral contact never opens and the case is exactly the textbook one.

mod common;
use common::*;
use ringcenter_hal::{Command, Station, VirtualTime};

#[test]
fn closed_form_coulomb_stick_slip() {
    let mut s = reaction_model(station());
    s.pusher.stiffness_n_per_mm = 0.002;
    s.pusher.damping_n_s_per_mm = 0.0;
    // The soft spring is the pusher here: it compresses by up to 0.75 m, which the twin's bound
    // on the pusher's depth into the part (its tip) must allow. On the line of centres the tip's
    // radius changes nothing else.
    s.pusher.tip_radius_mm = 1000.0;
    s.slide.max_position_mm = 20_000.0;
    s.slide.home_position_mm = 10_000.0;
    s.physics.max_step_us = 200.0;
    let mut p = smooth(part("thesis-part-1"));
    p.mass_kg = 1.0;
    p.outer_diameter_mm = 10_000.0; // R = 5 m: the spring compresses by up to 0.75 m
    p.inner_diameter_mm = None;
    p.mu_static = 1.5 / G;
    p.mu_kinetic = Some(1.0 / G);
    p.viscous_n_s_per_mm = Some(0.0);
    let mut o = quiet_options([0.0, 0.0]);
    o.ideal_slide = true;
    let mut sim = active(&s, &p, &o);
    // Start just touching, then drive the spring end toward the axis at 0.1 m/s.
    sim.command(Command::SlideMove { target: 5.0, velocity: 0.12, accel: 2.56 }).unwrap();
    run_until(&mut sim, 50.0, 0.01, |_| {});
    sim.command(Command::SlideMove { target: 0.01, velocity: 0.1, accel: 2.56 }).unwrap();
    let t0 = sim.time();
    let mut breakaways = Vec::new();
    let mut sticks = Vec::new();
    let (mut last_b, mut last_s) = (0, 0);
    let mut vmax: f64 = 0.0;
    let (mut fmin, mut fmax) = (f64::MAX, f64::MIN);
    run_until(&mut sim, t0 + 40.0, 1e-3, |sim| {
        let o = sim.oracle();
        if o.events.breakaways != last_b {
            last_b = o.events.breakaways;
            breakaways.push(o.events.last_breakaway_at);
        }
        if o.events.sticks != last_s {
            last_s = o.events.sticks;
            sticks.push(o.events.last_stick_at);
        }
        if breakaways.len() >= 2 {
            vmax = vmax.max(o.part_velocity[0].hypot(o.part_velocity[1]));
            fmin = fmin.min(o.contact_force);
            fmax = fmax.max(o.contact_force);
        }
    });
    assert!(breakaways.len() >= 4 && sticks.len() >= 3, "{breakaways:?} {sticks:?}");
    // The first cycle starts from rest at zero spring force; from the second on the motion is
    // periodic. Stick k follows breakaway k.
    let slip = sticks[2] - breakaways[2];
    let stick = breakaways[3] - sticks[2];
    let period = breakaways[3] - breakaways[2];
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    assert!(rel(slip, 2.611259) < 1e-4, "slip {slip}");
    assert!(rel(stick, 5.0) < 1e-4, "stick {stick}");
    assert!(rel(period, 7.611259) < 1e-4, "period {period}");
    assert!(rel(vmax, 0.467423) < 1e-4, "peak velocity {vmax}");
    // The spring force is 1.5 N at breakaway and 0.5 N at stick (stick lasts (1.5 - 0.5) / kV
    // = 5 s); in between it swings about F_k with amplitude sqrt((F_s - F_k)^2 + m k V^2),
    // so its extremes are 1 -/+ 0.519615 N (the notes' "between 0.5 and 1.5 N" are the
    // values at the switches).
    let amp = (0.25f64 + 1.0 * 2.0 * 0.01).sqrt();
    assert!(rel(fmin, 1.0 - amp) < 1e-4 && rel(fmax, 1.0 + amp) < 1e-4, "force {fmin}..{fmax}");
}
