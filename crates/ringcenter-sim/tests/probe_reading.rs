//! The probe (issue 2; thesis eq. 3.1-3.2, 4.11): with noise and runout off the reading is the
//! exact intersection of the probe line with the part, d cos(theta - phi) +
//! sqrt(R^2 - d^2 sin^2(theta - phi)), to 1 nm; the gauging force is 0.7 N at full stroke; the
//! roller's runout appears at f_part R / R_tip.

mod common;
use common::*;
use ringcenter_hal::{Command, Station, VirtualTime};
use ringcenter_sim::probe::{gauging_force, ProbeContact};

#[test]
fn reading_is_the_exact_intersection() {
    let mut s = reaction_model(station());
    // The sharp stylus: the roller's envelope is tested in roller_bridging.rs.
    s.probe.bridging = false;
    let p = smooth(part("thesis-part-1"));
    let r = p.outer_diameter_mm * 0.5e-3;
    let (d, phi): (f64, f64) = (0.008, 2.1);
    let mut sim = active(&s, &p, &quiet_options([d * phi.cos(), d * phi.sin()]));
    // Hold the slide so the probe stays within its stroke over a whole revolution.
    sim.command(Command::SlideMove { target: r + 0.010, velocity: 0.12, accel: 2.56 }).unwrap();
    run_until(&mut sim, 3.0, 0.01, |_| {});
    spin(&mut sim, 2.0, 4.0);
    let info = sim.info().clone();
    let face = s.probe.face_extension_mm * 1e-3;
    let mut worst: f64 = 0.0;
    let end = sim.time() + 3.5;
    run_until(&mut sim, end, 0.01, |sim| {
        let o = sim.oracle();
        let th = o.table_angle;
        // The gauging force presses the part a little on its presliding spring, so take the
        // centre from the truth at this instant.
        let (d, phi) = (o.offset(), o.direction());
        let expect = d * (th - phi).cos() + (r * r - (d * (th - phi).sin()).powi(2)).sqrt();
        let c = sim.probe_contact();
        assert!(c.touching, "probe off the part at theta {th}");
        let measured = o.slide_position - c.extension + face;
        worst = worst.max((measured - expect).abs());
        // The counts are that extension at 50 nm.
        let f = sim.read().unwrap();
        let from_counts = info.probe_extension(f.probe.counts);
        assert!((from_counts - c.extension).abs() <= 25e-9 + 1e-15);
    });
    assert!(worst < 1e-9, "worst deviation {worst} m");
}

#[test]
fn gauging_force_rises_to_0_7_n_at_full_stroke() {
    let s = station();
    let p = ringcenter_sim::SimParams::new(&s, &part("thesis-part-1")).probe;
    let at =
        |extension: f64| ProbeContact { surface_x: Some(0.0), extension, touching: extension < p.stroke, over_range: false, bottomed_out: extension <= 0.0 };
    assert!((gauging_force(&p, &at(0.0)) - 0.7).abs() < 1e-12);
    assert!((gauging_force(&p, &at(p.stroke / 2.0)) - 0.35).abs() < 1e-12);
    assert_eq!(gauging_force(&p, &at(p.stroke)), 0.0);
}

#[test]
fn roller_runout_appears_at_its_rolling_frequency() {
    let s = station();
    let p = smooth(part("thesis-part-1"));
    let r = p.outer_diameter_mm * 0.5e-3;
    let mut o = quiet_options([0.0, 0.0]);
    o.runout = true;
    let mut sim = active(&s, &p, &o);
    sim.command(Command::SlideMove { target: r + 0.012, velocity: 0.12, accel: 2.56 }).unwrap();
    run_until(&mut sim, 3.0, 0.01, |_| {});
    let w = 20.0 / 60.0 * std::f64::consts::TAU; // 20 rpm
    spin(&mut sim, w, 4.0);
    let dt = 1e-3;
    let mut x = Vec::new();
    let end = sim.time() + 6.0;
    run_until(&mut sim, end, dt, |sim| x.push(sim.read().unwrap().probe.counts as f64));
    let f_expect = w / std::f64::consts::TAU * r / (s.probe.roller_radius_mm * 1e-3);
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let x: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let f = ringcenter_sim::push::dominant_frequency(&x, dt);
    assert!((f - f_expect).abs() < 0.25, "runout at {f} Hz, expected {f_expect} Hz");
}
