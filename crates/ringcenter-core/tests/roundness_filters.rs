//! Closed-profile filters and harmonics (README "Analytic cases" in shared/reference/data):
//! Gaussian transmission 2^-((n/nc)^2) at nc/2, nc, 2nc within 1e-3, no wrap-around end
//! effects, zero phase; 2CR 75% at the cut-off; band-pass.

use ringcenter_core::roundness::{spectrum, Filter, FilterKind, Profile};
use std::f64::consts::PI;

fn profile(n: usize, jitter: f64, f: impl Fn(f64) -> f64) -> Profile {
    let a: Vec<f64> = (0..n).map(|i| 0.3 + 2.0 * PI * (i as f64 + jitter * ((i * 37 % 11) as f64 / 11.0 - 0.5)) / n as f64).collect();
    let r: Vec<f64> = a.iter().map(|&t| f(t)).collect();
    Profile::new(&a, &r).unwrap()
}

/// Amplitude ratio and phase shift of harmonic k through `filter` on n samples.
fn pass(filter: &Filter, n: usize, jitter: f64, k: usize) -> (f64, f64) {
    let (amp, ph) = (1e-6, 0.8);
    let p = profile(n, jitter, |t| 0.05 + amp * (k as f64 * t - ph).cos());
    let out = p.with_radii(filter.apply(&p).unwrap());
    let h = spectrum(&out).unwrap().harmonic(k);
    (h.amplitude / amp, h.phase - ph)
}

#[test]
fn gaussian_transmission_at_half_one_and_two_cutoffs() {
    // ISO 16610-21: a(n) = exp(-pi (alpha n / nc)^2) = 2^-((n / nc)^2): 0.8409, 0.5, 0.0625.
    for nc in [15.0, 50.0, 150.0, 500.0, 24.0] {
        let f = Filter::low_pass(FilterKind::Gaussian, nc).unwrap();
        for (x, want) in [(0.5, 0.8409), (1.0, 0.5), (2.0, 0.0625)] {
            let k = (x * nc) as usize;
            let n = 4096.max(4 * k + 8);
            let exact = 2f64.powf(-((k as f64 / nc).powi(2)));
            let (t, dphi) = pass(&f, n, 0.0, k);
            assert!((t - exact).abs() < 1e-3, "nc {nc} n {k}: {t} vs {exact}");
            if (k as f64 - x * nc).abs() < 1e-12 {
                assert!((t - want).abs() < 1e-3, "nc {nc}: {t} vs {want}");
            }
            assert!(dphi.abs() < 1e-9, "Gaussian shifts phase by {dphi}");
        }
    }
}

#[test]
fn non_uniform_sampling_filters_the_same() {
    let f = Filter::low_pass(FilterKind::Gaussian, 15.0).unwrap();
    for k in [7, 15, 30] {
        let (t, dphi) = pass(&f, 360, 0.4, k);
        let exact = 2f64.powf(-((k as f64 / 15.0).powi(2)));
        assert!((t - exact).abs() < 1e-3 && dphi.abs() < 1e-6, "k {k}: {t} {dphi}");
    }
}

#[test]
fn no_end_effects_at_the_seam() {
    // Wrap-around: a filtered harmonic is the same harmonic scaled by the transmission at
    // every sample, the first and last ones included (an open-profile filter would sag there).
    let f = Filter::low_pass(FilterKind::Gaussian, 50.0).unwrap();
    for (n, jitter) in [(720, 0.0), (360, 0.4)] {
        let p = profile(n, jitter, |t| 0.05 + 1e-6 * (37.0 * t - 0.2).cos());
        let out = f.apply(&p).unwrap();
        let t = 2f64.powf(-((37.0f64 / 50.0).powi(2)));
        let worst = p.angles().iter().zip(&out).map(|(&a, &r)| (r - 0.05 - t * 1e-6 * (37.0 * a - 0.2).cos()).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-15, "n {n}: worst sample off by {worst:e}");
    }
}

#[test]
fn two_cr_is_75_percent_at_the_cutoff_and_pc_has_no_phase() {
    let nc = 50.0;
    let f = Filter::low_pass(FilterKind::TwoCr, nc).unwrap();
    let (t, dphi) = pass(&f, 1024, 0.0, 50);
    assert!((t - 0.75).abs() < 1e-9, "{t}");
    // Two RC poles at sqrt(3) nc: phase lag 2 atan(1 / sqrt 3) = 60 deg at the cut-off.
    // The lag moves each peak to a later angle: the phase phi of A cos(n theta - phi) grows.
    assert!((dphi - PI / 3.0).abs() < 1e-9, "{dphi}");
    let pc = Filter::low_pass(FilterKind::TwoCrPc, nc).unwrap();
    let (t, dphi) = pass(&pc, 1024, 0.0, 50);
    assert!((t - 0.75).abs() < 1e-9 && dphi.abs() < 1e-9);
}

#[test]
fn band_pass_keeps_the_band_and_the_centring() {
    let f = Filter::band_pass(FilterKind::Gaussian, 15.0, 150.0).unwrap();
    let (low, _) = pass(&f, 2048, 0.0, 2);
    let (mid, _) = pass(&f, 2048, 0.0, 50);
    let (high, _) = pass(&f, 2048, 0.0, 400);
    let band = |n: f64| 2f64.powf(-((n / 150.0).powi(2))) * (1.0 - 2f64.powf(-((n / 15.0).powi(2))));
    for (got, n) in [(low, 2.0), (mid, 50.0), (high, 400.0)] {
        assert!((got - band(n)).abs() < 1e-9, "{n} UPR: {got} vs {}", band(n));
    }
    assert!(low < 0.02 && mid > 0.9 && high < 0.01);
    // Size and centring pass whole so the reference circles stay put.
    let (one, _) = pass(&f, 2048, 0.0, 1);
    assert!((one - 1.0).abs() < 1e-12);
    assert!(Filter::band_pass(FilterKind::Gaussian, 150.0, 15.0).is_err());
    assert!(Filter::low_pass(FilterKind::Gaussian, f64::NAN).is_err());
}
