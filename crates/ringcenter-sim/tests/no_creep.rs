//! Explicit stick/slip modes must not creep below breakaway (SEED-NOTES section 9; Modelica's
//! MassWithStopAndFriction). A part held at 95% of its breakaway force for 10 s, once its
//! presliding transient has settled, moves less than 1 nm; without presliding it does not
//! move at all.

mod common;
use common::*;
use ringcenter_presets::FrictionModel;

fn hold(presliding: bool) -> (f64, f64) {
    let mut s = reaction_model(station());
    if presliding {
        s.table.friction_model = FrictionModel::Presliding;
    }
    let p = smooth(part("thesis-part-3"));
    let fs = p.mu_static * p.mass_kg * G;
    let mut sim = active(&s, &p, &quiet_options([0.01, 0.0]));
    // Load gradually over 1 s so the presliding spring is not rung past breakaway.
    let dir = [0.8, 0.6];
    let mut k = 0;
    run_until(&mut sim, 1.0, 1e-3, |sim| {
        k += 1;
        let f = 0.95 * fs * (k as f64 / 1000.0).min(1.0);
        sim.set_external_force([f * dir[0], f * dir[1]]);
    });
    run_until(&mut sim, 3.0, 1e-2, |_| {});
    let settled = sim.oracle().part_centre;
    run_until(&mut sim, 13.0, 1e-2, |_| {});
    let end = sim.oracle();
    assert_eq!(end.events.breakaways, 0, "the part broke away");
    let moved = (end.part_centre[0] - settled[0]).hypot(end.part_centre[1] - settled[1]);
    let total = (end.part_centre[0] - 0.01).hypot(end.part_centre[1]);
    (moved, total)
}

#[test]
fn presliding_part_does_not_creep_at_95_percent_of_breakaway() {
    let (moved, total) = hold(true);
    assert!(moved < 1e-9, "moved {moved} m in 10 s");
    // It did preslide: a few micrometres, as the presliding range says.
    assert!(total > 1e-6 && total < 4e-6, "presliding displacement {total}");
}

#[test]
fn rigid_part_does_not_move_at_all() {
    let (moved, total) = hold(false);
    assert_eq!(moved, 0.0);
    assert_eq!(total, 0.0);
}

/// Load to `fraction` of breakaway over 1 s, hold, unload over 1 s; the displacement left.
fn permanent_after(fraction: f64) -> f64 {
    let mut s = reaction_model(station());
    s.table.friction_model = FrictionModel::Presliding;
    let p = smooth(part("thesis-part-3"));
    let fs = p.mu_static * p.mass_kg * G;
    let mut sim = active(&s, &p, &quiet_options([0.01, 0.0]));
    let mut k = 0;
    run_until(&mut sim, 4.0, 1e-3, |sim| {
        k += 1;
        let ramp = if k <= 1000 {
            k as f64 / 1000.0
        } else if k <= 2000 {
            1.0
        } else {
            (3000.0 - k as f64).max(0.0) / 1000.0
        };
        sim.set_external_force([fraction * fs * ramp, 0.0]);
    });
    let o = sim.oracle();
    assert_eq!(o.events.breakaways, 0);
    (o.part_centre[0] - 0.01).hypot(o.part_centre[1])
}

#[test]
fn presliding_is_elastic_far_from_breakaway_and_partly_permanent_near_it() {
    // Issue 2 (the PPR paper section 3.5.1, elasto-plastic friction): below the elastic
    // fraction of the range the part springs back; loaded near breakaway, part of the travel
    // stays.
    let low = permanent_after(0.5);
    let high = permanent_after(0.95);
    assert!(low < 1e-9, "permanent displacement after 50% load: {low}");
    assert!(high > 0.05e-6 && high < 1.5e-6, "permanent displacement after 95% load: {high}");
}
