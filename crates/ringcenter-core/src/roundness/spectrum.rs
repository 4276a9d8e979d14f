//! Harmonic analysis of a revolution in undulations per revolution (UPR) (SEED-NOTES
//! section 6; thesis ch. 6 "Loss of High-Frequency Information", eq. 6.21-6.22).
//!
//! The profile is written r(theta) = mean + sum_n A_n cos(n theta - phi_n), phi_n the
//! angle of the n-th harmonic's first peak; for n = 1 that is the direction of the centre
//! offset (b1 = cx, b2 = cy in the frame convention). Uniform sampling: the FFT, which is the
//! exact least-squares fit of all harmonics up to the Nyquist limit n / 2 (360 points resolve
//! 180 UPR, at any speed). Non-uniform sampling: the least-squares fit of harmonics 0..K with
//! K below pi / (largest gap), solved through the normal equations (their entries are sums of
//! cos m theta and sin m theta, so building them costs O(n K)), K capped at
//! [`NON_UNIFORM_MAX_UPR`] to bound the O(K^3) solve.

use super::error::RoundnessError;
use super::profile::{Profile, Sampling};
use nalgebra::{Cholesky, DMatrix, DVector, Dyn};
use num_complex::Complex64;
use rustfft::FftPlanner;

/// Highest harmonic fitted on non-uniformly sampled profiles (a 1001-unknown solve, ~0.2 s,
/// done once per revolution: [`Profile`] keeps the factorisation for every spectrum of it).
pub const NON_UNIFORM_MAX_UPR: usize = 500;

/// One harmonic: A cos(n theta - phi).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Harmonic {
    pub upr: usize,
    /// Amplitude A, in the profile's units (m).
    pub amplitude: f64,
    /// Phase phi, rad in (-pi, pi].
    pub phase: f64,
}

/// Fourier series of a profile: mean + sum_{n=1}^{K} (a_n cos n theta + b_n sin n theta).
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    pub mean: f64,
    /// a[n], b[n] for n = 0..=K (index 0 unused, kept zero).
    pub a: Vec<f64>,
    pub b: Vec<f64>,
}

impl Spectrum {
    /// Highest harmonic present, UPR.
    pub fn max_upr(&self) -> usize {
        self.a.len().saturating_sub(1)
    }

    pub fn harmonic(&self, n: usize) -> Harmonic {
        Harmonic { upr: n, amplitude: self.a[n].hypot(self.b[n]), phase: self.b[n].atan2(self.a[n]) }
    }

    /// Harmonics `from..=K` sorted by decreasing amplitude (ties by UPR), at most `count`.
    pub fn strongest(&self, from: usize, count: usize) -> Vec<Harmonic> {
        let mut h: Vec<Harmonic> = (from.max(1)..=self.max_upr()).map(|n| self.harmonic(n)).collect();
        h.sort_by(|x, y| y.amplitude.total_cmp(&x.amplitude).then(x.upr.cmp(&y.upr)));
        h.truncate(count);
        h
    }

    /// The series at the given angles.
    pub fn evaluate(&self, angles: &[f64]) -> Vec<f64> {
        angles
            .iter()
            .map(|&t| {
                let step = Complex64::from_polar(1.0, t);
                let mut z = Complex64::new(1.0, 0.0);
                let mut s = self.mean;
                for n in 1..=self.max_upr() {
                    z *= step;
                    s += self.a[n] * z.re + self.b[n] * z.im;
                }
                s
            })
            .collect()
    }
}

/// The spectrum of `profile`'s radii: FFT for uniform sampling, least squares otherwise, up
/// to [`analysis_upr`].
pub fn spectrum(profile: &Profile) -> Result<Spectrum, RoundnessError> {
    spectrum_of(profile, profile.radii())
}

/// Highest harmonic the analysis gives for this sampling: the Nyquist limit, capped at
/// [`NON_UNIFORM_MAX_UPR`] for non-uniform sampling.
pub fn analysis_upr(profile: &Profile) -> usize {
    match profile.sampling() {
        Sampling::Uniform { .. } => profile.nyquist_upr(),
        Sampling::NonUniform { .. } => profile.nyquist_upr().min(NON_UNIFORM_MAX_UPR),
    }
}

/// The spectrum of other values sampled at `profile`'s angles (sorted order).
pub(crate) fn spectrum_of(profile: &Profile, values: &[f64]) -> Result<Spectrum, RoundnessError> {
    match profile.sampling() {
        Sampling::Uniform { start } => Ok(uniform_spectrum(values, start)),
        Sampling::NonUniform { .. } => {
            let k = analysis_upr(profile);
            let ls = profile.harmonic_basis()?;
            let coef = ls.fit(values);
            let mut s = Spectrum { mean: 0.0, a: vec![0.0; k + 1], b: vec![0.0; k + 1] };
            for (col, &(n, is_sin)) in ls.columns.iter().enumerate() {
                match (n, is_sin) {
                    (0, _) => s.mean = coef[col],
                    (_, false) => s.a[n] = coef[col],
                    (_, true) => s.b[n] = coef[col],
                }
            }
            Ok(s)
        }
    }
}

/// Forward FFT of real values, as complex, unnormalised.
pub(crate) fn fft(values: &[f64]) -> Vec<Complex64> {
    let mut buf: Vec<Complex64> = values.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    FftPlanner::new().plan_fft_forward(buf.len()).process(&mut buf);
    buf
}

/// Inverse FFT, normalised (1 / n), real part.
pub(crate) fn ifft_real(mut buf: Vec<Complex64>) -> Vec<f64> {
    let n = buf.len();
    FftPlanner::new().plan_fft_inverse(n).process(&mut buf);
    buf.iter().map(|c| c.re / n as f64).collect()
}

fn uniform_spectrum(values: &[f64], start: f64) -> Spectrum {
    let n = values.len();
    let x = fft(values);
    let k = n / 2;
    let mut s = Spectrum { mean: x[0].re / n as f64, a: vec![0.0; k + 1], b: vec![0.0; k + 1] };
    for m in 1..=k {
        // sum r_i e^{-i m theta_i} = e^{-i m start} X_m; a - i b = w (that) / n.
        let w = if 2 * m == n { 1.0 } else { 2.0 };
        let c = Complex64::from_polar(1.0, -(m as f64) * start) * x[m] * (w / n as f64);
        s.a[m] = c.re;
        s.b[m] = -c.im;
    }
    s
}

/// Least-squares fit of a set of harmonics at arbitrary angles (columns 1 for n = 0, and
/// cos n theta, sin n theta otherwise), factorised once for several right-hand sides.
#[derive(Debug, Clone)]
pub(crate) struct TrigLeastSquares {
    angles: Vec<f64>,
    /// (n, is_sin) per column.
    pub(crate) columns: Vec<(usize, bool)>,
    /// Cholesky factor of the normal matrix.
    chol: Cholesky<f64, Dyn>,
}

impl TrigLeastSquares {
    pub(crate) fn new(angles: &[f64], harmonics: &[usize]) -> Result<TrigLeastSquares, RoundnessError> {
        let mut columns = Vec::new();
        for &n in harmonics {
            columns.push((n, false));
            if n > 0 {
                columns.push((n, true));
            }
        }
        let p = columns.len();
        if p > angles.len() {
            return Err(RoundnessError::Degenerate { method: "harmonic fit", reason: "more harmonics than samples" });
        }
        let top = harmonics.iter().copied().max().unwrap_or(0);
        // C(m) = sum cos m theta, S(m) = sum sin m theta for m = 0..=2 top.
        let mut cm = vec![0.0; 2 * top + 1];
        let mut sm = vec![0.0; 2 * top + 1];
        for &t in angles {
            let step = Complex64::from_polar(1.0, t);
            let mut z = Complex64::new(1.0, 0.0);
            for m in 0..=2 * top {
                cm[m] += z.re;
                sm[m] += z.im;
                z *= step;
            }
        }
        let c = |m: isize| cm[m.unsigned_abs()];
        let s = |m: isize| m.signum() as f64 * sm[m.unsigned_abs()];
        // The lower triangle of the normal matrix (all the factorisation reads).
        let mut g = DMatrix::<f64>::zeros(p, p);
        for (i, &(j, sj)) in columns.iter().enumerate() {
            for (l, &(k, sk)) in columns.iter().enumerate().take(i + 1) {
                let (j, k) = (j as isize, k as isize);
                g[(i, l)] = match (sj, sk) {
                    (false, false) => 0.5 * (c(j - k) + c(j + k)),
                    (true, true) => 0.5 * (c(j - k) - c(j + k)),
                    (false, true) => 0.5 * (s(j + k) - s(j - k)),
                    (true, false) => 0.5 * (s(j + k) + s(j - k)),
                };
            }
        }
        let degenerate = RoundnessError::Degenerate { method: "harmonic fit", reason: "the sampling does not determine the harmonics (gaps too large)" };
        let chol = Cholesky::new(g).ok_or(degenerate.clone())?;
        // A pivot this small relative to the sample count leaves a harmonic undetermined.
        if chol.l_dirty().diagonal().iter().any(|&d| d * d <= 1e-12 * angles.len() as f64) {
            return Err(degenerate);
        }
        Ok(TrigLeastSquares { angles: angles.to_vec(), columns, chol })
    }

    /// Coefficients per column of the least-squares fit to `values`.
    pub(crate) fn fit(&self, values: &[f64]) -> Vec<f64> {
        let top = self.columns.iter().map(|c| c.0).max().unwrap_or(0);
        let mut cr = vec![0.0; top + 1];
        let mut sr = vec![0.0; top + 1];
        for (&t, &v) in self.angles.iter().zip(values) {
            let step = Complex64::from_polar(1.0, t);
            let mut z = Complex64::new(v, 0.0);
            for m in 0..=top {
                cr[m] += z.re;
                sr[m] += z.im;
                z *= step;
            }
        }
        let mut y = DVector::from_iterator(self.columns.len(), self.columns.iter().map(|&(n, is_sin)| if is_sin { sr[n] } else { cr[n] }));
        self.chol.solve_mut(&mut y);
        y.as_slice().to_vec()
    }

    /// The fitted series at the sample angles.
    pub(crate) fn evaluate(&self, coef: &[f64]) -> Vec<f64> {
        self.angles
            .iter()
            .map(|&t| {
                self.columns
                    .iter()
                    .zip(coef)
                    .map(|(&(n, is_sin), &c)| {
                        let x = n as f64 * t;
                        c * if is_sin { x.sin() } else { x.cos() }
                    })
                    .sum()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn profile(angles: &[f64], f: impl Fn(f64) -> f64) -> Profile {
        let r: Vec<f64> = angles.iter().map(|&t| f(t)).collect();
        Profile::new(angles, &r).unwrap()
    }

    #[test]
    fn uniform_and_least_squares_agree_on_band_limited_profiles() {
        let f = |t: f64| 0.05 + 3e-6 * (t - 0.4).cos() + 1e-6 * (3.0 * t - 1.0).cos() + 0.2e-6 * (40.0 * t + 2.0).cos();
        let uniform: Vec<f64> = (0..360).map(|i| 0.1 + 2.0 * PI * i as f64 / 360.0).collect();
        let jitter: Vec<f64> = uniform.iter().enumerate().map(|(i, &t)| t + 0.004 * ((i * 37 % 11) as f64 / 11.0 - 0.5)).collect();
        for angles in [&uniform, &jitter] {
            let s = spectrum(&profile(angles, f)).unwrap();
            let h1 = s.harmonic(1);
            assert!((h1.amplitude - 3e-6).abs() < 1e-15 && (h1.phase - 0.4).abs() < 1e-9, "{h1:?}");
            let h3 = s.harmonic(3);
            assert!((h3.amplitude - 1e-6).abs() < 1e-15 && (h3.phase - 1.0).abs() < 1e-9, "{h3:?}");
            let h40 = s.harmonic(40);
            assert!((h40.amplitude - 0.2e-6).abs() < 1e-15 && (h40.phase + 2.0).abs() < 1e-8, "{h40:?}");
            assert!((s.mean - 0.05).abs() < 1e-15);
            assert_eq!(s.strongest(2, 2).iter().map(|h| h.upr).collect::<Vec<_>>(), vec![3, 40]);
        }
    }

    #[test]
    fn the_nyquist_limit_is_stated_by_the_sampling() {
        let uniform: Vec<f64> = (0..360).map(|i| 2.0 * PI * i as f64 / 360.0).collect();
        let p = profile(&uniform, |_| 0.05);
        assert_eq!(p.nyquist_upr(), 180);
        assert_eq!(spectrum(&p).unwrap().max_upr(), 180);
        // 181 UPR on 360 points aliases to 179 UPR: the reason nothing above 180 is resolved.
        let p = profile(&uniform, |t| 0.05 + 1e-6 * (181.0 * t).cos());
        let s = spectrum(&p).unwrap();
        assert!((s.harmonic(179).amplitude - 1e-6).abs() < 1e-14);
    }

    /// The hand-written Cholesky solve this module used before nalgebra's, kept as the
    /// reference: the normal matrix (lower triangle, row-major) factorised in place, then
    /// forward and back substitution.
    fn reference_solve(ls: &TrigLeastSquares, values: &[f64]) -> Vec<f64> {
        let p = ls.columns.len();
        let mut g = vec![0.0; p * p];
        let n = |i: usize| ls.columns[i];
        let basis = |t: f64, (k, is_sin): (usize, bool)| if is_sin { (k as f64 * t).sin() } else { (k as f64 * t).cos() };
        for i in 0..p {
            for l in 0..=i {
                g[i * p + l] = ls.angles.iter().map(|&t| basis(t, n(i)) * basis(t, n(l))).sum();
            }
        }
        for i in 0..p {
            for l in 0..=i {
                let mut v = g[i * p + l];
                for q in 0..l {
                    v -= g[i * p + q] * g[l * p + q];
                }
                g[i * p + l] = if i == l { v.sqrt() } else { v / g[l * p + l] };
            }
        }
        let mut y: Vec<f64> = (0..p).map(|i| ls.angles.iter().zip(values).map(|(&t, &v)| v * basis(t, n(i))).sum()).collect();
        for i in 0..p {
            y[i] = (y[i] - (0..i).map(|q| g[i * p + q] * y[q]).sum::<f64>()) / g[i * p + i];
        }
        for i in (0..p).rev() {
            y[i] = (y[i] - (i + 1..p).map(|q| g[q * p + i] * y[q]).sum::<f64>()) / g[i * p + i];
        }
        y
    }

    #[test]
    fn the_non_uniform_fit_matches_the_reference_solve_within_round_off() {
        // 400 jittered points: harmonics 0..199, a 399-unknown solve.
        let angles: Vec<f64> = (0..400).map(|i| 2.0 * PI * (i as f64 + 0.3 * ((i * 37 % 11) as f64 / 11.0 - 0.5)) / 400.0).collect();
        let p = profile(&angles, |t| 0.06 + 2e-6 * (t - 0.3).cos() + 0.2e-6 * (43.0 * t).cos() + 0.02e-6 * ((t * 977.0).sin() * 43758.5453).fract());
        assert!(matches!(p.sampling(), Sampling::NonUniform { .. }));
        let ls = p.harmonic_basis().unwrap();
        assert_eq!(ls.columns.len(), 2 * analysis_upr(&p) + 1);
        let (ours, reference) = (ls.fit(p.radii()), reference_solve(ls, p.radii()));
        // One ulp of the 0.06 m mean is 7e-18 m; the jitter keeps the normal matrix near n / 2
        // times the identity (well conditioned), so two orders of summation agree within a few
        // hundred ulps: 1e-15 m (measured: 1.4e-17 m).
        let worst = ours.iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-15, "largest difference {worst:e} m");
    }

    #[test]
    fn a_revolution_is_factorised_once_for_all_its_spectra() {
        let angles: Vec<f64> = (0..100).map(|i| 2.0 * PI * (i as f64 + 0.2 * ((i % 3) as f64 - 1.0)) / 100.0).collect();
        let p = profile(&angles, |t| 0.05 + 1e-6 * (3.0 * t).cos());
        let filtered = p.with_radii(p.radii().iter().map(|r| r + 1e-9).collect());
        assert!(std::ptr::eq(p.harmonic_basis().unwrap(), filtered.harmonic_basis().unwrap()));
    }
}
