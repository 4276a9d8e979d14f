//! Closed-profile filters in UPR (SEED-NOTES section 6; thesis Table 6.4 filters): the ISO
//! 16610-21 Gaussian, the 2CR network of older instruments and its phase-corrected form, as
//! low-pass by one cut-off or band-pass by two.
//!
//! A closed profile is periodic, so each filter is its transmission applied to the profile's
//! Fourier series: exact wrap-around, no end effects, and (Gaussian, 2CR-PC) no phase shift.
//! The Gaussian's transmission is a(n) = exp(-pi (alpha n / nc)^2), alpha = sqrt(ln 2 / pi),
//! i.e. 2^-((n / nc)^2) (the Fourier series of its periodised weighting function, so this is
//! the standard's convolution done exactly). 2CR: two RC stages with 75% transmission at nc,
//! H(n) = 1 / (1 + j n / (sqrt 3 nc))^2, |H| = 1 / (1 + (n / nc)^2 / 3), whose phase lag is
//! what an analogue 2CR instrument shows; 2CR-PC is |H| with zero phase.
//! Harmonics 0 and 1 (size and centring, not form) always pass whole: a 15 UPR Gaussian
//! would otherwise shrink a 100 um eccentricity by 0.3 um and move every reference centre.
//! A band LOW..HIGH is the low-pass at HIGH times the complementary high-pass 1 - H at LOW.
//! On non-uniformly sampled profiles, content above the analysis limit (see
//! `spectrum::analysis_upr`) cannot be represented and is not passed.

use super::error::RoundnessError;
use super::profile::{Profile, Sampling};
use super::spectrum::{fft, ifft_real, spectrum};
use rustfft::num_complex::Complex64;

/// The filter's characteristic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FilterKind {
    /// ISO 16610-21 Gaussian, 50% at the cut-off, zero phase.
    Gaussian,
    /// Analogue 2CR, 75% at the cut-off, with the network's phase lag.
    #[serde(rename = "2cr")]
    TwoCr,
    /// Phase-corrected 2CR: the 2CR magnitude, zero phase.
    #[serde(rename = "2cr_pc")]
    TwoCrPc,
}

/// A closed-profile filter: low-pass at `cutoff_upr`, and high-pass at `low_cutoff_upr` too
/// when given (band-pass).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Filter {
    pub kind: FilterKind,
    pub cutoff_upr: f64,
    pub low_cutoff_upr: Option<f64>,
}

impl Filter {
    pub fn low_pass(kind: FilterKind, cutoff_upr: f64) -> Result<Filter, RoundnessError> {
        check_cutoff("cut-off (UPR)", cutoff_upr)?;
        Ok(Filter { kind, cutoff_upr, low_cutoff_upr: None })
    }

    pub fn band_pass(kind: FilterKind, low_upr: f64, high_upr: f64) -> Result<Filter, RoundnessError> {
        check_cutoff("band low cut-off (UPR)", low_upr)?;
        check_cutoff("band high cut-off (UPR)", high_upr)?;
        if low_upr >= high_upr {
            return Err(RoundnessError::BadOption { what: "band low cut-off (UPR)", value: low_upr, why: "must be below the high cut-off" });
        }
        Ok(Filter { kind, cutoff_upr: high_upr, low_cutoff_upr: Some(low_upr) })
    }

    /// Complex transmission at harmonic n >= 0 (for n < 0 it is the conjugate).
    pub fn transmission(&self, n: usize) -> Complex64 {
        if n <= 1 {
            return Complex64::new(1.0, 0.0);
        }
        let lp = |nc: f64| -> Complex64 {
            let x = n as f64 / nc;
            match self.kind {
                FilterKind::Gaussian => Complex64::new((-(x * x) * std::f64::consts::LN_2).exp(), 0.0),
                FilterKind::TwoCr => {
                    let d = Complex64::new(1.0, x / 3f64.sqrt());
                    (d * d).inv()
                }
                FilterKind::TwoCrPc => Complex64::new(1.0 / (1.0 + x * x / 3.0), 0.0),
            }
        };
        let h = lp(self.cutoff_upr);
        match self.low_cutoff_upr {
            Some(low) => h * (Complex64::new(1.0, 0.0) - lp(low)),
            None => h,
        }
    }

    /// The filtered radii at the profile's (sorted) angles.
    pub fn apply(&self, profile: &Profile) -> Result<Vec<f64>, RoundnessError> {
        match profile.sampling() {
            Sampling::Uniform { .. } => {
                let n = profile.len();
                let mut x = fft(profile.radii());
                for m in 1..n {
                    // Bin m is harmonic m, or -(n - m) above the middle; theta_0 only rotates
                    // each bin's phase, which the transmission (a per-harmonic factor) ignores.
                    let (k, neg) = if m <= n / 2 { (m, false) } else { (n - m, true) };
                    let mut t = self.transmission(k);
                    if neg {
                        t = t.conj();
                    }
                    if 2 * m == n {
                        // The Nyquist bin is real; keep it so by its magnitude-preserving part.
                        t = Complex64::new(t.re, 0.0);
                    }
                    x[m] *= t;
                }
                Ok(ifft_real(x))
            }
            Sampling::NonUniform { .. } => {
                let mut s = spectrum(profile)?;
                for n in 1..=s.max_upr() {
                    // a - i b is the e^{i n theta} coefficient (times 2): it takes the factor.
                    let c = self.transmission(n) * Complex64::new(s.a[n], -s.b[n]);
                    s.a[n] = c.re;
                    s.b[n] = -c.im;
                }
                Ok(s.evaluate(profile.angles()))
            }
        }
    }
}

fn check_cutoff(what: &'static str, v: f64) -> Result<(), RoundnessError> {
    if !v.is_finite() || v <= 1.0 {
        return Err(RoundnessError::BadOption { what, value: v, why: "must be a finite number of UPR above 1" });
    }
    Ok(())
}
