//! Thesis eq. 3.7-3.9: a gravity-held part on a turning table sticks while m w^2 d < mu_s m g,
//! so slip starts at w_c = sqrt(mu_s g / d). The issue asks for 2%.

mod common;
use common::*;
use ringcenter_hal::{Command, Station};
use ringcenter_presets::FrictionModel;

fn slip_speed(presliding: bool) -> f64 {
    slip_speed_at(presliding, 0.0, [0.6, 0.8])
}

/// Spindle speed at which a part centred 40 mm out in direction `dir` starts to slip, on a
/// table whose friction varies by `variation`.
fn slip_speed_at(presliding: bool, variation: f64, dir: [f64; 2]) -> f64 {
    let mut s = reaction_model(station());
    s.table.friction_variation = variation;
    if presliding {
        s.table.friction_model = FrictionModel::Presliding;
    }
    let mut p = smooth(part("thesis-part-1"));
    p.mu_static = 0.1;
    let d = 0.04;
    let mut sim = active(&s, &p, &quiet_options([d * dir[0], d * dir[1]]));
    // A slow ramp: the Euler force m (dw/dt) d stays below 0.2% of the friction limit.
    sim.command(Command::SpindleSpeed { speed: 6.0, accel: 0.02 }).unwrap();
    let mut at = None;
    // Second by second until it slips: once slipping it slides on, off the table in the end
    // (where the twin stops with a fault).
    let mut t = 0.0;
    while at.is_none() && t < 300.0 {
        t += 1.0;
        run_until(&mut sim, t, 5e-3, |sim| {
            let o = sim.oracle();
            if at.is_none() && o.events.breakaways > 0 {
                at = Some(o.spindle_speed);
            }
        });
    }
    at.expect("the part never slipped")
}

#[test]
fn centrifugal_slip_starts_at_the_friction_limit() {
    let expect = (0.1 * G / 0.04f64).sqrt();
    for presliding in [false, true] {
        let w = slip_speed(presliding);
        assert!((w - expect).abs() < 0.02 * expect, "presliding {presliding}: slip at {w} rad/s, expected {expect}");
    }
}

#[test]
fn friction_varies_across_the_table_when_asked() {
    // Issue 2: friction may vary across the table surface by a configurable amount. The slip
    // speed scales with sqrt(mu), so two places on a varied table slip at different speeds,
    // within the configured spread; on a uniform table they do not differ.
    let places = [[0.6, 0.8], [-0.8, 0.6], [0.0, -1.0]];
    let uniform: Vec<f64> = places.iter().map(|&d| slip_speed_at(false, 0.0, d)).collect();
    let varied: Vec<f64> = places.iter().map(|&d| slip_speed_at(false, 0.3, d)).collect();
    let spread = |v: &[f64]| v.iter().cloned().fold(f64::MIN, f64::max) / v.iter().cloned().fold(f64::MAX, f64::min) - 1.0;
    assert!(spread(&uniform) < 1e-3, "{uniform:?}");
    assert!(spread(&varied) > 0.01, "{varied:?}");
    // mu within 1 +- 0.3, so the speed within sqrt(0.7) .. sqrt(1.3) of the uniform one.
    for w in &varied {
        assert!(*w > uniform[0] * 0.7f64.sqrt() * 0.98 && *w < uniform[0] * 1.3f64.sqrt() * 1.02, "{varied:?}");
    }
}
