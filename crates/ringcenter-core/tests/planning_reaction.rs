//! The planner's reaction model (thesis eq. 5.26-5.27) against closed forms and the thesis's
//! modelled figures (Table 5.1, Table 6.1, SEED-NOTES section 9).

use ringcenter_core::filter::{band_around, bandstop};
use ringcenter_core::planning::reaction::*;
use ringcenter_core::planning::G;

#[test]
fn spring_driven_block_closed_form() {
    // SEED-NOTES section 9: m = 1 kg, k = 2 N/m, spring end at 0.1 m/s, F_s = 1.5 N,
    // F_k = 1 N: stick 5 s, slip 2.611259 s, period 7.611259 s, force 0.5..1.5 N, peak
    // velocity 0.467423 m/s. From zero compression the first breakaway is at 1.5 / 0.2 = 7.5 s.
    let p = ReactionParams { mass: 1.0, mu_static: 1.5 / G, mu_kinetic: 1.0 / G, viscous: 0.0, stiffness: 2.0, damping: 0.0, bias_force: 0.0, slide: None };
    let period = 7.611259;
    let h = Some(1e-3);
    let o = simulate(&p, &ConstantVelocity(0.1), 7.5 + 3.0 * period - 1e-3, h, None).unwrap();
    assert_eq!(o.breakaways, 3);
    let o = simulate(&p, &ConstantVelocity(0.1), 7.5 + 3.0 * period + 1e-3, h, None).unwrap();
    assert_eq!(o.breakaways, 4);
    assert!((o.peak_velocity - 0.467423).abs() < 1e-5, "{}", o.peak_velocity);
    // Stick ends at 1.5 N and begins at 0.5 N; within the slip the force oscillates about
    // F_k with amplitude k sqrt(0.25^2 + (0.1 / sqrt 2)^2) m, peaking at 1.519615 N.
    assert!((o.peak_force - 1.519615).abs() < 1e-5, "{}", o.peak_force);
    assert_eq!(o.contact_losses, 0);
}

#[test]
fn results_converge_with_step() {
    let p = ReactionParams::thesis(18.9);
    let v = mm_per_min(1000.0);
    let a = simulate(&p, &ConstantVelocity(v), 0.3, None, None).unwrap();
    let b = simulate(&p, &ConstantVelocity(v), 0.3, Some(p.default_step() / 8.0), None).unwrap();
    assert!((a.free_slide - b.free_slide).abs() < 1e-3 * b.free_slide, "{} {}", a.free_slide, b.free_slide);
    assert!((a.peak_force - b.peak_force).abs() < 1e-3 * b.peak_force);
    assert_eq!(a.contact_losses, b.contact_losses);
}

#[test]
fn seed_notes_peak_force_and_free_slide_of_the_18_9_kg_part() {
    // SEED-NOTES section 9: with mu_k = 0.75 mu_s, ~62 N peak at 600 mm/min (thesis Table 6.1
    // modelled 61.39 N) and ~280 um free slide at 1000 mm/min (thesis Table 5.1: 272 um),
    // 79 um at 600 (thesis: 109).
    let p = ReactionParams::thesis(18.9);
    let o = simulate(&p, &ConstantVelocity(mm_per_min(600.0)), 0.4, None, None).unwrap();
    assert!((o.peak_force - 62.0).abs() < 2.0, "{}", o.peak_force);
    assert!((o.free_slide * 1e6 - 79.0).abs() < 5.0, "{}", o.free_slide * 1e6);
    let o = simulate(&p, &ConstantVelocity(mm_per_min(1000.0)), 0.4, None, None).unwrap();
    assert!((o.free_slide * 1e6 - 280.0).abs() < 10.0, "{}", o.free_slide * 1e6);
    // The force oscillates near the contact natural frequency, 40.1 Hz, not the thesis's
    // 29.9 Hz (SEED-NOTES section 9: a faithful model peaks near 34-40 Hz).
    let f = o.force_frequency.unwrap();
    assert!((30.0..=41.0).contains(&f), "{f}");
}

#[test]
fn table_5_1_free_sliding() {
    // Thesis Table 5.1, modelled column (its Heun-integrated model, mu_k ratio unstated): the
    // thesis's tables are bands, not targets (SEED-NOTES section 9). Band: within 50 um or 35%,
    // whichever is larger. Measured figures are in docs/planning.md beside ours.
    let table = [
        (100.0, 0.0),
        (200.0, 0.0),
        (300.0, 13.0),
        (400.0, 36.0),
        (500.0, 65.0),
        (600.0, 109.0),
        (700.0, 140.0),
        (800.0, 184.0),
        (900.0, 229.0),
        (1000.0, 272.0),
        (1200.0, 366.0),
        (1500.0, 494.0),
        (2000.0, 948.0),
    ];
    let p = ReactionParams::thesis(18.9);
    let cfg = TableConfig::DEFAULT;
    for &(vm, thesis_um) in &table as &[(f64, f64)] {
        let v = mm_per_min(vm);
        let o = simulate(&p, &ConstantVelocity(v), cfg.duration(v), None, None).unwrap();
        let ours = o.free_slide * 1e6;
        let band = (0.35 * thesis_um).max(50.0);
        assert!((ours - thesis_um).abs() <= band, "{vm} mm/min: {ours:.1} um vs thesis {thesis_um} um");
    }
}

#[test]
fn table_6_1_modelled_peak_force() {
    // Thesis Table 6.1, modelled peak force (N) of the 18.9 kg part, every row; band 30% (its
    // Heun model and unstated mu_k; ours is the accurate reference SEED-NOTES section 9 asks
    // for). Ours runs 24% low at 100 mm/min and 28% high at 2000 (docs/planning.md).
    let table = [
        (100.0, 39.81),
        (200.0, 41.83),
        (300.0, 46.25),
        (400.0, 51.00),
        (500.0, 56.19),
        (600.0, 61.39),
        (700.0, 66.65),
        (800.0, 71.87),
        (900.0, 76.16),
        (1000.0, 79.76),
        (1200.0, 86.95),
        (1500.0, 118.48),
        (2000.0, 123.14),
    ];
    let p = ReactionParams::thesis(18.9);
    for &(vm, f) in &table {
        let v = mm_per_min(vm);
        let o = simulate(&p, &ConstantVelocity(v), TableConfig::DEFAULT.duration(v), None, None).unwrap();
        println!("{vm} {:.2} {f}", o.peak_force);
        assert!((o.peak_force - f).abs() <= 0.30 * f, "{vm}: {} vs {f}", o.peak_force);
    }
}

#[test]
fn table_interpolates_and_inverts() {
    let p = ReactionParams::thesis(18.9);
    let t = ReactionTable::build(&p, &TableConfig::DEFAULT).unwrap();
    for i in [3, 17, 30] {
        let v = t.velocity[i];
        assert!((t.free_slide(v) - t.free_slide[i]).abs() < 1e-12);
    }
    // Below the contact-loss threshold the predicted free slide is zero.
    assert_eq!(t.free_slide(mm_per_min(200.0)), 0.0);
    for &d in &[20e-6, 100e-6, 500e-6, 2e-3] {
        let v = t.velocity_for_free_slide(d);
        assert!((t.free_slide(v) - d).abs() < 0.02 * d, "{d}: {} at {v}", t.free_slide(v));
    }
    // Thesis ch. 5: 100 um of free slide at about 600 mm/min for this part.
    let v = t.velocity_for_free_slide(100e-6) * 60e3;
    assert!((500.0..=800.0).contains(&v), "{v} mm/min");
    let f = t.resonance().unwrap();
    assert!((28.0..=41.0).contains(&f), "{f}");
}

#[test]
fn light_part_keeps_contact_and_has_no_resonance_to_shape() {
    // Thesis ch. 5: the 0.8 kg part shows little free sliding; with the thesis's contact
    // damping (zeta 0.51 at 0.8 kg) this model shows none, so there is nothing to shape.
    let t = ReactionTable::build(&ReactionParams::thesis(0.8), &TableConfig::DEFAULT).unwrap();
    assert!(t.free_slide.iter().all(|&d| d == 0.0));
    assert_eq!(t.resonance(), None);
}

#[test]
fn bandstop_shaping_steadies_the_heavy_push() {
    // Thesis Fig 5.39-5.41 (18.9 kg, 600 mm/min): the shaped push's force swing and position
    // fluctuation fall (thesis: 60 N to 17 N, ~100 um to < 40 um). Issue 5 asks for at least
    // 60% and 50% less; in the planner's model a band of ratio 4 centred on the predicted
    // resonance also keeps contact.
    let p = ReactionParams::thesis(18.9);
    let t = ReactionTable::build(&p, &TableConfig::DEFAULT).unwrap();
    for vm in [600.0, 1000.0, 2000.0] {
        let v = mm_per_min(vm);
        let plain = simulate(&p, &ConstantVelocity(v), 0.4, None, None).unwrap();
        let (lo, hi) = band_around(t.resonance().unwrap(), 4.0, 1000.0).unwrap();
        let mut f = bandstop(3, lo, hi, 1000.0).unwrap();
        let samples: Vec<f64> = (0..400).map(|_| f.process(v)).collect();
        let path = StreamedPath::new(samples[0], &samples[1..], 1e-3);
        let shaped = simulate(&p, &path, 0.4, None, None).unwrap();
        assert!(shaped.force_swing <= 0.4 * plain.force_swing, "{vm}: {} vs {}", shaped.force_swing, plain.force_swing);
        assert!(shaped.position_fluctuation <= 0.5 * plain.position_fluctuation);
        assert_eq!(shaped.contact_losses, 0, "{vm}");
        assert!(plain.contact_losses > 0);
    }
}

#[test]
fn rejects_bad_parameters() {
    let mut p = ReactionParams::thesis(1.0);
    p.mu_kinetic = 0.2;
    assert!(simulate(&p, &ConstantVelocity(0.01), 0.1, None, None).is_err());
    let p = ReactionParams::thesis(f64::NAN);
    assert!(simulate(&p, &ConstantVelocity(0.01), 0.1, None, None).is_err());
    let p = ReactionParams::thesis(1.0);
    assert!(simulate(&p, &ConstantVelocity(0.01), -1.0, None, None).is_err());
}

/// The pusher on the prototype's servo slide (4 kg carriage, triple pole at 50 Hz, 5 kHz
/// servo: the station preset). Bands: the coupled part-contact-loop mode of the linear
/// analysis is 27.4 Hz (docs/shaping.md, "The servo slide"), the thesis observed 27.8 Hz on the
/// machine (ch. 5, Fig 5.34), the twin shows 27.2-27.5 Hz at 600 mm/min: within 1 Hz of 27.5.
/// The compliant pusher takes the impact: the peak force at 600 mm/min falls below the rigid
/// pusher's by more than 10% (measured 52.8 against 61.6 N; the twin's stick-slip twin 52.8 N).
#[test]
fn servo_slide_brings_the_force_frequency_to_the_coupled_mode() {
    use ringcenter_core::planning::servo_slide::ServoSlide;
    let rigid = ReactionParams { bias_force: 0.686, ..ReactionParams::thesis(18.9) };
    let servo = ReactionParams { slide: Some(ServoSlide::triple_pole(4.0, 50.0, 5000.0).unwrap()), ..rigid };
    let v = mm_per_min(600.0);
    let r = simulate(&rigid, &ConstantVelocity(v), 0.3, None, None).unwrap();
    let s = simulate(&servo, &ConstantVelocity(v), 0.3, None, None).unwrap();
    let f = s.force_frequency.unwrap();
    assert!((f - 27.5).abs() <= 1.0, "servo force frequency {f} Hz");
    assert!(s.peak_force < 0.9 * r.peak_force, "servo {} N rigid {} N", s.peak_force, r.peak_force);
    // Converged: an 8x finer step (still dividing the servo period) changes little.
    let fine = simulate(&servo, &ConstantVelocity(v), 0.3, Some(servo.default_step() / 8.0), None).unwrap();
    assert!((fine.peak_force - s.peak_force).abs() < 2e-3 * s.peak_force, "{} {}", fine.peak_force, s.peak_force);
    assert!((fine.free_slide - s.free_slide).abs() < 5e-3 * s.free_slide, "{} {}", fine.free_slide, s.free_slide);
}
