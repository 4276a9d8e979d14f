//! Noise-free exactness, the limacon radius correction (thesis Figs 4.4-4.7, eq. 4.22),
//! properties of the batch fits, and the robust option against dust spikes.

mod estimation_support;
use estimation_support::*;

use proptest::prelude::*;

mod proptest_seed;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use ringcenter_core::geometry::correction::{self, corrected_radius, error_map};
use ringcenter_core::geometry::robust::Robust;
use ringcenter_core::geometry::{Estimator, EstimatorConfig, Method, ProbeLine};
use std::f64::consts::PI;

const LIMACON: [Method; 3] = [Method::Lsq, Method::Rls, Method::Prls];
const CIRCLES: [Method; 5] = [Method::Kasa, Method::Pratt, Method::Taubin, Method::Hyper, Method::Geometric];

#[test]
fn limacon_estimators_exact_on_limacon_data() {
    // Issue 3: noise-free limacon data, every limacon estimator exact to 1e-9 relative.
    let config = EstimatorConfig { correct_radius: false, ..EstimatorConfig::default() };
    for &(rr, d, phi) in &[(0.06, 100e-6, 0.3), (0.0835, 3.6e-3, -2.0), (0.03, 20e-3, 3.0)] {
        let pts: Vec<(f64, f64)> = uniform(360, 0.1).iter().map(|&t| (t, rr + d * (t - phi).cos())).collect();
        for m in LIMACON {
            let e = run(m, &config, &pts);
            assert!((e.offset - d).abs() < 1e-9 * d, "{m}: d {} vs {d}", e.offset);
            assert!((e.radius - rr).abs() < 1e-9 * rr, "{m}: R {} vs {rr}", e.radius);
            assert!(angle_diff(e.direction, phi).abs() < 1e-9, "{m}: phi {} vs {phi}", e.direction);
        }
    }
}

#[test]
fn circle_fits_exact_on_offset_circles_up_to_0_9_r() {
    // Issue 3: noise-free offset circle data (law of cosines), every circle fit exact to 1e-9
    // relative at offsets up to 0.9 R, also with a known sideways probe-line offset.
    let rr = 0.05;
    for &e_line in &[0.0, 1.5e-3] {
        let config = EstimatorConfig { probe_line: ProbeLine { offset: e_line }, ..EstimatorConfig::default() };
        for &frac in &[0.001, 0.1, 0.5, 0.9] {
            let (d, phi) = (frac * rr, 1.1);
            let pts: Vec<(f64, f64)> = uniform(360, 0.0).iter().map(|&t| (t, reading(rr, d, phi, e_line, t))).collect();
            for m in CIRCLES {
                let e = run(m, &config, &pts);
                assert!((e.cx() - d * phi.cos()).abs() < 1e-9 * d && (e.cy() - d * phi.sin()).abs() < 1e-9 * d, "{m} at {frac}: {e:?}");
                assert!((e.radius - rr).abs() < 1e-9 * rr, "{m} at {frac}: R {}", e.radius);
            }
        }
    }
}

#[test]
fn limacon_radius_error_and_its_correction() {
    // Thesis Fig 4.4 / 4.8: the limacon fit underestimates R, worst at d = R (34.5% with 10 um
    // noise, 26.7% with 500 um); eq. 4.22 brings that to 0.2% / 0.3%. Noise-free, the fit of a
    // full revolution at d = R gives R_est = 2R / pi exactly (36.3% low) and the corrected
    // radius is within 0.6% (measured worst 0.59%): the 0.2346 quadratic's own error near d = R, which the thesis puts at
    // 0.009 in R / R_est = 0.6% (Fig 4.7). docs/estimation.md compares the two.
    let config = EstimatorConfig { correct_radius: false, ..EstimatorConfig::default() };
    let rr = 0.06;
    let mut worst_raw = 0.0f64;
    let mut worst_corr = 0.0f64;
    for i in 0..=100 {
        let d = rr * i as f64 / 100.0;
        let pts: Vec<(f64, f64)> = uniform(3600, 0.5 * 2.0 * PI / 3600.0).iter().map(|&t| (t, correction::circle_reading(rr, d, 0.4, t).unwrap())).collect();
        let e = run(Method::Lsq, &config, &pts);
        // The limacon reads the offset right whatever d.
        assert!((e.offset - d).abs() < 1e-6 * rr, "offset {} vs {d}", e.offset);
        worst_raw = worst_raw.max((rr - e.radius) / rr);
        worst_corr = worst_corr.max((corrected_radius(e.radius, e.offset) - rr).abs() / rr);
    }
    println!("limacon radius error at worst: uncorrected {:.2}%, corrected {:.3}%", 100.0 * worst_raw, 100.0 * worst_corr);
    assert!((0.345..0.37).contains(&worst_raw), "uncorrected worst {worst_raw}");
    assert!(worst_corr < 0.006, "corrected worst {worst_corr}");
    // Up to 0.9 R the correction is within the thesis's 0.3%.
    let d = 0.9 * rr;
    let pts: Vec<(f64, f64)> = uniform(3600, 0.001).iter().map(|&t| (t, correction::circle_reading(rr, d, 0.0, t).unwrap())).collect();
    let e = run(Method::Lsq, &EstimatorConfig::default(), &pts);
    assert!((e.radius - rr).abs() / rr < 0.003, "corrected at 0.9 R: {}", e.radius);
}

#[test]
fn numerical_error_map_against_the_0_2346_fit() {
    // Thesis Fig 4.7: the quadratic deviates from the numerical map by at most 0.009 in
    // R / R_est, 0.6%, at d = R.
    let mut worst = 0.0f64;
    for i in 0..=200 {
        let (x, ratio) = error_map(i as f64 / 200.0, 3600).unwrap();
        let model = correction::C2 * x * x + 1.0;
        worst = worst.max((model - ratio).abs() / ratio);
    }
    println!("0.2346 fit against the numerical map: worst {:.3}%", 100.0 * worst);
    assert!(worst < 0.006, "worst relative deviation {worst}");
    assert!(worst > 0.003, "the quadratic is an approximation: {worst}");
}

fn noisy_circle(seed: u64, n: usize, d: f64, phi: f64) -> Vec<(f64, f64)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    uniform(n, 0.2).iter().map(|&t| (t, reading(0.04, d, phi, 0.0, t) + gauss(&mut rng, 1e-6))).collect()
}

proptest! {
    #![proptest_config(proptest_seed::seeded(Some(24)))]

    #[test]
    fn rotating_the_data_rotates_phi(seed in 0u64..1000, rot in -3.0f64..3.0) {
        let pts = noisy_circle(seed, 90, 300e-6, 0.7);
        let turned: Vec<(f64, f64)> = pts.iter().map(|&(t, r)| (t + rot, r)).collect();
        for m in [Method::Lsq, Method::Rls, Method::Taubin, Method::Geometric] {
            let (a, b) = (run(m, &EstimatorConfig::default(), &pts), run(m, &EstimatorConfig::default(), &turned));
            prop_assert!((a.offset - b.offset).abs() < 1e-12 && (a.radius - b.radius).abs() < 1e-12, "{m}");
            prop_assert!(angle_diff(b.direction, a.direction + rot).abs() < 1e-8, "{m}");
        }
    }

    #[test]
    fn scaling_the_data_scales_d_and_r(seed in 0u64..1000, k in 0.1f64..10.0) {
        let pts = noisy_circle(seed, 90, 300e-6, 0.7);
        let scaled: Vec<(f64, f64)> = pts.iter().map(|&(t, r)| (t, k * r)).collect();
        for m in [Method::Lsq, Method::Rls, Method::Pratt, Method::Hyper, Method::Geometric] {
            let (a, b) = (run(m, &EstimatorConfig::default(), &pts), run(m, &EstimatorConfig::default(), &scaled));
            prop_assert!((k * a.offset - b.offset).abs() < 1e-9 * b.offset && (k * a.radius - b.radius).abs() < 1e-12 * b.radius, "{m}");
            prop_assert!(angle_diff(a.direction, b.direction).abs() < 1e-9, "{m}");
        }
    }

    #[test]
    fn point_order_does_not_change_batch_fits(seed in 0u64..1000) {
        let pts = noisy_circle(seed, 90, 300e-6, -1.2);
        let mut shuffled = pts.clone();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for i in (1..shuffled.len()).rev() {
            let j = (uniform01(&mut rng) * (i + 1) as f64) as usize;
            shuffled.swap(i, j.min(i));
        }
        for m in [Method::Lsq, Method::Prls, Method::Kasa, Method::Pratt, Method::Taubin, Method::Hyper, Method::Geometric] {
            let (a, b) = (run(m, &EstimatorConfig::default(), &pts), run(m, &EstimatorConfig::default(), &shuffled));
            prop_assert!((a.cx() - b.cx()).abs() < 1e-12 && (a.cy() - b.cy()).abs() < 1e-12 && (a.radius - b.radius).abs() < 1e-12, "{m}");
        }
    }
}

#[test]
fn dust_spikes_move_the_robust_centre_by_under_0_1_um() {
    // Issue 3: 50 um spikes on 1% of the points, 100 um offset: the robust fit's centre moves
    // by under 0.1 um, the plain fit's by more. 720 points, 0.2 um probe noise.
    let (d, phi) = (100e-6, 0.9);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let clean: Vec<(f64, f64)> = uniform(720, 0.0).iter().map(|&t| (t, reading(0.05, d, phi, 0.0, t) + gauss(&mut rng, 0.2e-6))).collect();
    let mut dusty = clean.clone();
    for k in (3..720).step_by(100) {
        dusty[k].1 += 50e-6;
    }
    let plain = EstimatorConfig::default();
    let robust = EstimatorConfig { robust: Some(Robust::tukey()), ..EstimatorConfig::default() };
    for m in [Method::Lsq, Method::Prls, Method::Kasa, Method::Taubin, Method::Geometric] {
        let reference = run(m, &plain, &clean);
        let moved = |c: &EstimatorConfig| {
            let e = run(m, c, &dusty);
            (e.cx() - reference.cx()).hypot(e.cy() - reference.cy())
        };
        let (p, r) = (moved(&plain), moved(&robust));
        println!("{m}: dust moves the plain centre {:.3} um, the robust {:.4} um", p * 1e6, r * 1e6);
        assert!(r < 0.1e-6, "{m}: robust moved {r}");
        assert!(p > r && p > 0.1e-6, "{m}: plain moved {p}, robust {r}");
    }
}

#[test]
fn not_ready_and_bad_samples() {
    use ringcenter_core::geometry::{NotReady, SampleError};
    for m in Method::ALL {
        let mut e = m.build(&EstimatorConfig::default()).unwrap();
        assert!(matches!(e.estimate(), Err(NotReady::TooFewPoints { got: 0, .. })), "{m}");
        e.push(0.1, 0.05).unwrap();
        e.push(0.2, 0.05).unwrap();
        assert!(matches!(e.estimate(), Err(NotReady::TooFewPoints { got: 2, .. })), "{m}");
        assert!(matches!(e.push(f64::NAN, 0.05), Err(SampleError::NonFinite { index: 2, .. })), "{m}");
        // All at one angle: no estimator can answer, none returns NaN.
        e.reset();
        for _ in 0..10 {
            e.push(0.3, 0.05).unwrap();
        }
        assert!(e.estimate().is_err(), "{m}: {:?}", e.estimate());
    }
    let small = EstimatorConfig { capacity: 4, ..EstimatorConfig::default() };
    let mut e = Method::Lsq.build(&small).unwrap();
    for k in 0..4 {
        e.push(k as f64, 0.05).unwrap();
    }
    assert!(matches!(e.push(5.0, 0.05), Err(SampleError::BufferFull { index: 4, capacity: 4 })));
    assert_eq!("rls".parse::<Method>().unwrap(), Method::Rls);
    assert!("newton".parse::<Method>().is_err());
}
