//! The probe's roller-tip runout (SEED-NOTES section 6; thesis eq. 6.19-6.20, Fig 6.16): the
//! roller (R_tip = 3.75 mm on the prototype) rolls on the part, so its own runout of up to
//! 3 um appears at f_tip = f_part R / R_tip, that is at R / R_tip UPR, usually not a whole
//! number: over one revolution it is a sinusoid in the angle turned since the acquisition
//! started, which does not close on itself.
//!
//! The thesis band-stopped that frequency, which also removes part harmonics beside it. Here
//! the runout is fitted and subtracted instead: a least-squares fit of the part's harmonics
//! 0..K *together with* the runout sinusoid, where only the one or two whole harmonics within
//! 1 UPR of R / R_tip are left out of the part's model (one revolution cannot tell a part
//! harmonic that close from the runout), so every other part harmonic is kept. The
//! frequency is checked against the peak of the profile's fine-stepped spectrum around it.

use super::error::RoundnessError;
use super::profile::{wrap, Profile, Sampling};
use super::spectrum::{analysis_upr, spectrum, TrigLeastSquares};
use rustfft::num_complex::Complex64;

/// The roller's and the part's radii, m.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RollerTip {
    pub tip_radius: f64,
    pub part_radius: f64,
}

impl RollerTip {
    /// Runout frequency in UPR: f_tip / f_part = R / R_tip (eq. 6.19).
    pub fn frequency_upr(&self) -> f64 {
        self.part_radius / self.tip_radius
    }
}

/// What the runout removal found.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Runout {
    /// R / R_tip, UPR.
    pub expected_upr: f64,
    /// Peak of the profile's spectrum within 2 UPR of the expected frequency (0.01 UPR steps),
    /// after the size and centring harmonics are taken out.
    pub peak_upr: f64,
    /// Whether the peak lies within 0.5 UPR of the expected frequency (the resolution of one
    /// revolution is 1 UPR).
    pub peak_agrees: bool,
    /// Fitted runout amplitude, m.
    pub amplitude: f64,
    /// Fitted runout phase: the runout is A cos((R / R_tip) psi - phase), psi the angle turned
    /// since the first sample, rad.
    pub phase: f64,
    /// Whole harmonics left out of the part's model, UPR.
    pub excluded_upr: Vec<usize>,
}

/// Fits the runout and returns it with the corrected radii (sorted order).
pub fn remove_runout(profile: &Profile, tip: &RollerTip) -> Result<(Runout, Vec<f64>), RoundnessError> {
    for (what, v) in [("roller radius", tip.tip_radius), ("part radius", tip.part_radius)] {
        if !v.is_finite() || v <= 0.0 {
            return Err(RoundnessError::BadOption { what, value: v, why: "must be a positive finite length" });
        }
    }
    let rho = tip.frequency_upr();
    let k = analysis_upr(profile);
    if rho < 2.0 || rho + 1.0 >= k as f64 {
        return Err(RoundnessError::BadOption {
            what: "runout frequency R / R_tip (UPR)",
            value: rho,
            why: "must lie between 2 UPR and 1 UPR below the sampling's analysis limit",
        });
    }
    let excluded: Vec<usize> =
        [rho.floor() as usize, rho.ceil() as usize].into_iter().filter(|&n| (n as f64 - rho).abs() < 1.0).fold(Vec::new(), |mut v, n| {
            if !v.contains(&n) {
                v.push(n);
            }
            v
        });
    let start = profile.start_angle();
    let psi: Vec<f64> = profile.angles().iter().map(|&t| wrap(t - start)).collect();
    let sc: Vec<f64> = psi.iter().map(|&p| (rho * p).cos()).collect();
    let ss: Vec<f64> = psi.iter().map(|&p| (rho * p).sin()).collect();
    let z = profile.radii();

    // Normal equations of the runout pair after projecting out the kept part harmonics.
    let gram: [[f64; 3]; 3] = match profile.sampling() {
        Sampling::Uniform { .. } => {
            // Orthogonal basis: the projection leaves just the excluded harmonics' content.
            let n = profile.len() as f64;
            let coeffs = |v: &[f64]| -> Vec<(f64, f64)> {
                excluded
                    .iter()
                    .map(|&h| {
                        let (mut a, mut b) = (0.0, 0.0);
                        for (&t, &x) in profile.angles().iter().zip(v) {
                            a += x * (h as f64 * t).cos();
                            b += x * (h as f64 * t).sin();
                        }
                        (2.0 * a / n, 2.0 * b / n)
                    })
                    .collect()
            };
            let c = [coeffs(&sc), coeffs(&ss), coeffs(z)];
            std::array::from_fn(|i| std::array::from_fn(|j| c[i].iter().zip(&c[j]).map(|(x, y)| 0.5 * n * (x.0 * y.0 + x.1 * y.1)).sum()))
        }
        Sampling::NonUniform { .. } => {
            let kept: Vec<usize> = (0..=k).filter(|n| !excluded.contains(n)).collect();
            let ls = TrigLeastSquares::new(profile.angles(), &kept)?;
            let residual = |v: &[f64]| -> Vec<f64> {
                let fit = ls.evaluate(&ls.fit(v));
                v.iter().zip(fit).map(|(x, f)| x - f).collect()
            };
            let r = [residual(&sc), residual(&ss), residual(z)];
            std::array::from_fn(|i| std::array::from_fn(|j| r[i].iter().zip(&r[j]).map(|(x, y)| x * y).sum()))
        }
    };
    let det = gram[0][0] * gram[1][1] - gram[0][1] * gram[1][0];
    if !(det > 1e-12 * gram[0][0] * gram[1][1]) {
        return Err(RoundnessError::Degenerate { method: "runout fit", reason: "the runout is not separable from the part" });
    }
    let bc = (gram[2][0] * gram[1][1] - gram[2][1] * gram[0][1]) / det;
    let bs = (gram[0][0] * gram[2][1] - gram[1][0] * gram[2][0]) / det;
    let corrected: Vec<f64> = (0..z.len()).map(|i| z[i] - bc * sc[i] - bs * ss[i]).collect();

    // Check against the spectrum's peak, size and centring taken out first.
    let s = spectrum(profile)?;
    let e: Vec<f64> = profile.angles().iter().zip(z).map(|(&t, &r)| r - s.mean - s.a[1] * t.cos() - s.b[1] * t.sin()).collect();
    let mut peak = (rho, f64::NEG_INFINITY);
    for step in -200..=200 {
        let f = rho + 0.01 * step as f64;
        let sum: Complex64 = psi.iter().zip(&e).map(|(&p, &x)| Complex64::from_polar(x, -f * p)).sum();
        if sum.norm() > peak.1 {
            peak = (f, sum.norm());
        }
    }
    let runout = Runout {
        expected_upr: rho,
        peak_upr: peak.0,
        peak_agrees: (peak.0 - rho).abs() <= 0.5,
        amplitude: bc.hypot(bs),
        phase: bs.atan2(bc),
        excluded_upr: excluded,
    };
    Ok((runout, corrected))
}
