//! Live friction estimation against the twin (issue 5 item 4, thesis eq. 6.12-6.15, Tables
//! 6.1-6.3; SEED-NOTES section 5): `planning::friction_estimate` with its coefficients derived
//! from the planner's nominal reaction model of `thesis-part-4` (mu_s 0.15, mu_k 0.75 mu_s) by
//! a sweep, fed the peak force and free-sliding distance the twin shows on a constant-velocity
//! push, while the twin's true mu_s is 0.10, 0.141 or 0.20.
//!
//! Measured in the model's own terms: the model's push is a pusher at constant velocity
//! meeting the resting part, for `TableConfig::DEFAULT.duration(v)`; its free slide is the
//! longest spell out of contact during that push, its peak force the largest contact force.
//! On the twin: the slide reaches its plateau before touching (a gap longer than its
//! acceleration distance), pushes for the same time, and `max_free_sliding_um` and
//! `peak_force_n` are those two quantities.
//!
//! Band (issue 5, thesis Table 6.3: 5.2% dry, 2.9% oily at 5000 mm/min; "within 10% above
//! 3000 mm/min"): the combined estimate within 10% of the truth at 3000 mm/min and above.

use ringcenter_core::planning::friction_estimate::{FrictionEstimate, FrictionEstimator};
use ringcenter_core::planning::reaction::{mm_per_min, ReactionParams, TableConfig};
use ringcenter_core::planning::servo_slide::ServoSlide;
use ringcenter_presets::{load_part, load_station, PartPreset};
use ringcenter_sim::push::{run_push, PushOutcome, PushSpec};
use ringcenter_sim::{SimOptions, SimStation};

const NOMINAL_MU: f64 = 0.15;

/// The planner's estimator for the part, built as the cycle builds its nominal model (the
/// preset's default viscous term, the probe's bias force, the station's slide loop) over 0.5-1.6 x
/// 500-5000 mm/min.
fn estimator() -> FrictionEstimator {
    let s = load_station("thesis-prototype").unwrap();
    let p = load_part("thesis-part-4").unwrap();
    let nominal = ReactionParams {
        mass: p.mass_kg,
        mu_static: NOMINAL_MU,
        mu_kinetic: 0.75 * NOMINAL_MU,
        viscous: PartPreset::default_viscous_n_s_per_m(p.mass_kg),
        stiffness: s.pusher.stiffness_n_per_mm * 1e3,
        damping: s.pusher.damping_n_s_per_mm * 1e3,
        bias_force: s.probe.force_at_face_n(),
        slide: Some(ServoSlide::triple_pole(s.slide.moving_mass_kg, s.slide.stiffness_bandwidth_hz, s.slide.servo_rate_hz).unwrap()),
    };
    let mu: Vec<f64> = (0..12).map(|i| NOMINAL_MU * (0.5 + 0.1 * i as f64)).collect();
    let v: Vec<f64> = [500.0, 750.0, 1000.0, 1500.0, 2000.0, 3000.0, 4000.0, 5000.0].iter().map(|&v| mm_per_min(v)).collect();
    FrictionEstimator::build(&nominal, &mu, &v, &TableConfig::DEFAULT).unwrap()
}

/// The twin's push of `thesis-part-4` with true static friction `mu` at `v` (m/s).
fn twin_push(mu: f64, v: f64) -> PushOutcome {
    let s = load_station("thesis-prototype").unwrap();
    let mut p = load_part("thesis-part-4").unwrap();
    p.mu_static = mu;
    let accel = s.slide.max_accel_mm_per_s2 * 1e-3;
    let mut spec = PushSpec::new(v, v * TableConfig::DEFAULT.duration(v));
    spec.gap = v * v / (2.0 * accel) + 0.5e-3;
    run_push(&mut SimStation::new(&s, &p, &SimOptions::default()), &spec).unwrap().0
}

fn estimate(est: &FrictionEstimator, o: &PushOutcome, v: f64) -> FrictionEstimate {
    est.estimate(Some(o.peak_force_n), Some(o.max_free_sliding_um * 1e-6), v).unwrap().unwrap()
}

/// What carries over from model to twin: the peak force's sensitivity to mu (thesis eq. 6.5,
/// dF/dmu = 146.2 N for this part). The twin's slope between mu_s 0.10 and 0.20, at 3000 and
/// 5000 mm/min, within 20% of the slope the estimator derived from the planner's model at
/// that velocity. Measured: twin 140.4 / 138.0 N, model with the servo slide 138.0 / 131.1 N (rigid pusher: 124.4 / 119.7 N).
#[test]
fn friction_force_sensitivity_carries_over_to_the_twin() {
    let est = estimator();
    for &vm in &[3000.0, 5000.0] {
        let v = mm_per_min(vm);
        let slope = (twin_push(0.20, v).peak_force_n - twin_push(0.10, v).peak_force_n) / 0.10;
        let c1 = est.fits.iter().find(|f| (f.velocity - v).abs() < 1e-9).unwrap().c1;
        eprintln!("{vm} mm/min: twin dF/dmu {slope:.1} N, model {c1:.1} N");
        assert!((slope - c1).abs() <= 0.2 * c1, "{vm} mm/min: twin dF/dmu {slope:.1} N, model {c1:.1} N");
    }
}

/// The band, on the planner's model with the servo-compliant pusher (the station
/// preset's 4 kg carriage and 50 Hz triple-pole loop at 5 kHz; the part's friction the only
/// unknown). Measured (docs/shaping.md): combined +5.4% to +9.9% (worst 0.10 at 5000 mm/min);
/// the free slide alone -4.9% to +0.1%, the force alone +12% to +25% (the twin's presliding
/// spring adds ~3.5 N to the impact peak the model lacks; with the twin's rigid stick-slip the
/// two peaks agree within 0.4 N). The cycle estimates from the free slide alone, so it is held
/// to the same band here.
#[test]
fn friction_estimate_within_10_percent_at_3000_mm_per_min_and_above() {
    let est = estimator();
    let (mut worst, mut worst_slide): (f64, f64) = (0.0, 0.0);
    for &mu in &[0.10, 0.141, 0.20] {
        for &vm in &[3000.0, 4000.0, 5000.0] {
            let v = mm_per_min(vm);
            let o = twin_push(mu, v);
            let e = estimate(&est, &o, v);
            let err = (e.mu_static - mu) / mu;
            eprintln!(
                "mu {mu} v {vm}: peak {:.1} N slide {:.0} um -> force {:?} slide {:?} combined {:.4} ({:+.1}%) w_F {:.2}",
                o.peak_force_n,
                o.max_free_sliding_um,
                e.from_force,
                e.from_slide,
                e.mu_static,
                100.0 * err,
                e.force_weight
            );
            worst = worst.max(err.abs());
            worst_slide = worst_slide.max((e.from_slide.unwrap() - mu).abs() / mu);
        }
    }
    assert!(worst <= 0.10, "worst error {:.1}%", 100.0 * worst);
    assert!(worst_slide <= 0.10, "worst error from the free slide alone {:.1}%", 100.0 * worst_slide);
}
