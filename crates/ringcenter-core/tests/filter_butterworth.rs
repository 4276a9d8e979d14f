//! The bandstop design against scipy.signal.butter (test vector made by
//! scripts/butterworth_bandstop_vectors.py) and against the properties and numbers of
//! SEED-NOTES section 9.

use ringcenter_core::filter::{band_around, bandstop, grid_push_profile, shape_push, Sos};
use serde_json::Value;
use std::f64::consts::PI;

fn vectors() -> Value {
    let text = include_str!("data/butterworth_bandstop.json");
    serde_json::from_str(text).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn design(c: &Value) -> Sos {
    bandstop(c["order"].as_u64().unwrap() as usize, c["low_hz"].as_f64().unwrap(), c["high_hz"].as_f64().unwrap(), c["fs_hz"].as_f64().unwrap()).unwrap()
}

#[test]
fn coefficients_match_scipy() {
    for c in vectors()["cases"].as_array().unwrap() {
        let f = design(c);
        let (b, a) = f.transfer_function();
        let (sb, sa) = (floats(&c["b"]), floats(&c["a"]));
        assert_eq!(b.len(), sb.len());
        for (x, y) in b.iter().zip(&sb).chain(a.iter().zip(&sa)) {
            // Polynomial coefficients reach ~16 in size; 1e-9 absolute is far below any
            // difference a design error would make.
            assert!((x - y).abs() < 1e-9, "case {c:?}: {x} vs scipy {y}", c = (c["low_hz"].clone(), c["high_hz"].clone(), c["fs_hz"].clone()));
        }
    }
}

#[test]
fn magnitude_and_dc_group_delay_match_scipy() {
    for c in vectors()["cases"].as_array().unwrap() {
        let f = design(c);
        for (fr, m) in floats(&c["freqs_hz"]).iter().zip(floats(&c["magnitude"])) {
            // Both from second-order sections.
            assert!((f.magnitude(*fr) - m).abs() < 1e-10, "{fr} Hz: {} vs {m}", f.magnitude(*fr));
        }
        let tau = c["dc_group_delay_s"].as_f64().unwrap();
        assert!((f.dc_group_delay() - tau).abs() < 1e-12 * tau.max(1.0), "{} vs {tau}", f.dc_group_delay());
    }
}

#[test]
fn step_response_matches_scipy_sosfilt() {
    for c in vectors()["cases"].as_array().unwrap() {
        let mut f = design(c);
        for (k, want) in floats(&c["step_response"]).iter().enumerate() {
            let y = f.process(1.0);
            assert!((y - want).abs() < 1e-10, "sample {k}: {y} vs {want}");
        }
    }
}

#[test]
fn seed_notes_5_to_40_hz_numbers() {
    // SEED-NOTES section 9, 5-40 Hz at 1 kHz.
    let f = bandstop(3, 5.0, 40.0, 1000.0).unwrap();
    let (b, a) = f.transfer_function();
    let b_ref = [0.802230560381, -4.79431649319, 11.9573419854, -15.9305117063, 11.9573419854, -4.79431649319, 0.802230560381];
    let a_ref = [1.0, -5.53900310758, 12.8146162864, -15.8525983936, 11.0609560985, -4.12754319152, 0.643572706711];
    for (x, y) in b.iter().zip(&b_ref).chain(a.iter().zip(&a_ref)) {
        assert!((x - y).abs() < 1e-10, "{x} vs {y}");
    }
    assert!((f.magnitude(0.0) - 1.0).abs() < 1e-13);
    assert!((f.magnitude(500.0) - 1.0).abs() < 1e-13);
    assert!((f.magnitude(5.0) - 0.5f64.sqrt()).abs() < 1e-9);
    assert!((f.magnitude(40.0) - 0.5f64.sqrt()).abs() < 1e-9);
    assert!((f.null_hz() - 14.1708).abs() < 1e-4, "{}", f.null_hz());
    assert!(f.magnitude(14.1708) < 1e-4);
    assert!((f.magnitude(29.9) - 0.2777).abs() < 1e-4, "{}", f.magnitude(29.9));
    assert!((f.dc_group_delay() - 0.05574).abs() < 1e-5, "{}", f.dc_group_delay());
}

#[test]
fn seed_notes_other_bands() {
    // SEED-NOTES section 9: 20-40 Hz null 28.3029 Hz, gain 0.0037 at 29.9 Hz, 7.98 ms;
    // 10-100 Hz null 32.06 Hz, gain 0.0377 at 51 Hz, 28.74 ms.
    let f = bandstop(3, 20.0, 40.0, 1000.0).unwrap();
    assert!((f.null_hz() - 28.3029).abs() < 1e-4);
    assert!((f.magnitude(29.9) - 0.0037).abs() < 1e-4);
    assert!((f.dc_group_delay() - 0.00798).abs() < 1e-5);
    let f = bandstop(3, 10.0, 100.0, 1000.0).unwrap();
    assert!((f.null_hz() - 32.06).abs() < 1e-2);
    assert!((f.magnitude(51.0) - 0.0377).abs() < 1e-4);
    assert!((f.dc_group_delay() - 0.02874).abs() < 1e-5);
}

#[test]
fn properties_hold_across_specifications() {
    for &fs in &[100.0, 500.0, 1000.0, 2000.0] {
        for &(lo, hi) in &[(2.0, 10.0), (5.0, 40.0), (10.0, 45.0), (1.0, 49.0)] {
            for order in 1..=4 {
                let f = bandstop(order, lo, hi, fs).unwrap();
                assert!((f.magnitude(0.0) - 1.0).abs() < 1e-12);
                assert!((f.magnitude(fs / 2.0) - 1.0).abs() < 1e-9);
                assert!((f.magnitude(lo) - 0.5f64.sqrt()).abs() < 1e-9);
                assert!((f.magnitude(hi) - 0.5f64.sqrt()).abs() < 1e-9);
                let w = |x: f64| 2.0 * fs * (PI * x / fs).tan();
                let f_null = fs / PI * ((w(lo) * w(hi)).sqrt() / (2.0 * fs)).atan();
                assert!((f.null_hz() - f_null).abs() < 1e-9 * fs);
                assert!(f.magnitude(f_null) < 1e-7);
                assert!(f.max_pole_radius() < 1.0);
            }
        }
    }
}

#[test]
fn dc_gain_survives_a_long_constant_input_in_sections() {
    // SEED-NOTES section 9: the 6th-order polynomial form loses ~2e-9 of DC gain; sections
    // must not.
    let mut f = bandstop(3, 5.0, 40.0, 1000.0).unwrap();
    let mut y = 0.0;
    for _ in 0..20_000 {
        y = f.process(1.0);
    }
    assert!((y - 1.0).abs() < 1e-12, "{y}");
    f.reset_to(2.5);
    assert!((f.process(2.5) - 2.5).abs() < 1e-12);
}

#[test]
fn shaped_push_keeps_distance_and_lags_by_the_group_delay() {
    // A filtered constant-velocity command lags by v * tau_g(0) (SEED-NOTES section 9), and the
    // centroid of any profile moves by exactly tau_g(0) since the DC gain is 1.
    let f = bandstop(3, 5.0, 40.0, 1000.0).unwrap();
    let push = grid_push_profile(-2e-3, 0.01, 2.56, 1e-3).unwrap();
    assert!((push.distance() + 2e-3).abs() < 1e-15);
    let mut out = vec![0.0; 4000];
    let s = shape_push(&f, &push, &mut out).unwrap();
    // The tail is cut with at most 10 nm still to come.
    assert!((s.distance - push.distance()).abs() < 1.1e-8, "{} vs {}", s.distance, push.distance());
    assert_eq!(out[s.samples - 1], 0.0);
    let centroid = |v: &[f64]| {
        let (m0, m1) = v.iter().enumerate().fold((0.0, 0.0), |(a, b), (k, x)| (a + x, b + k as f64 * x));
        m1 / m0
    };
    let unshaped: Vec<f64> = (1..=push.len()).map(|k| push.sample(k)).collect();
    let shift = (centroid(&out[..s.samples]) - centroid(&unshaped)) * 1e-3;
    assert!((shift - s.lag_time).abs() < 1e-3 * s.lag_time, "{shift} vs {}", s.lag_time);
    assert!((s.lag_distance - (-0.01 * 0.05574)).abs() < 1e-6);
    // In the middle of the cruise, position lag approaches v tau_g(0).
    let mut x_shaped = 0.0;
    let mut x_plain = 0.0;
    let (mut ps, mut pp) = (0.0, 0.0);
    for k in 0..150 {
        x_shaped += 0.5e-3 * (ps + out[k]);
        x_plain += 0.5e-3 * (pp + unshaped[k]);
        ps = out[k];
        pp = unshaped[k];
    }
    let lag = x_shaped - x_plain;
    assert!((lag + s.lag_distance).abs() < 0.1 * s.lag_distance.abs(), "lag {lag} vs {}", s.lag_distance);
    // A buffer too short is an error, not a truncated profile.
    assert!(shape_push(&f, &push, &mut out[..10]).is_err());
}

#[test]
fn band_around_a_resonance_nulls_it() {
    for &fr in &[12.0, 29.9, 40.1, 51.0] {
        let (lo, hi) = band_around(fr, 2.0, 1000.0).unwrap();
        assert!(lo < fr && fr < hi);
        let f = bandstop(3, lo, hi, 1000.0).unwrap();
        assert!(f.magnitude(fr) < 1e-6);
    }
}
