//! Butterworth bandstop design, the same algorithm as `scipy.signal.butter(N, [f1, f2],
//! btype="bandstop", fs=fs)`: analog prototype poles, band edges pre-warped with
//! w = 2 fs tan(pi f / fs), the low-pass to band-stop transform, and the bilinear transform
//! (SEED-NOTES section 9). The result is grouped directly into second-order sections, each
//! with the bandstop's zero pair and unit gain at DC, so the cascade equals scipy's transfer
//! function without ever forming the ill-conditioned 2N-th order polynomials.

use super::sos::{Biquad, Sos};
use super::{finite, positive, FilterError};
use num_complex::Complex64 as C;
use serde::Serialize;
use std::f64::consts::PI;

/// Largest supported prototype order (a bandstop of order N has N second-order sections).
pub const MAX_ORDER: usize = 4;

/// What a bandstop was designed for; kept with the filter so logs can say what ran.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BandstopSpec {
    pub order: usize,
    pub low_hz: f64,
    pub high_hz: f64,
    pub fs_hz: f64,
}

/// Design an order-`order` Butterworth bandstop with -3 dB edges `low_hz` and `high_hz` for
/// sampling rate `fs_hz`.
pub fn bandstop(order: usize, low_hz: f64, high_hz: f64, fs_hz: f64) -> Result<Sos, FilterError> {
    if order == 0 || order > MAX_ORDER {
        return Err(FilterError::Order(order));
    }
    let fs = positive("fs_hz", fs_hz)?;
    finite("low_hz", low_hz)?;
    finite("high_hz", high_hz)?;
    if !(low_hz > 0.0 && low_hz < high_hz && high_hz < fs / 2.0) {
        return Err(FilterError::Band { low_hz, high_hz, nyquist_hz: fs / 2.0 });
    }
    let w1 = 2.0 * fs * (PI * low_hz / fs).tan();
    let w2 = 2.0 * fs * (PI * high_hz / fs).tan();
    let bw = w2 - w1;
    let wo = (w1 * w2).sqrt();
    let two_fs = 2.0 * fs;
    let bilinear = |p: C| (C::from(two_fs) + p) / (C::from(two_fs) - p);

    // Every section carries the same zero pair: the analog zeros +-j wo map to e^{+-j theta}.
    let theta = 2.0 * (wo / two_fs).atan();
    let b1 = -2.0 * theta.cos();
    let section = |pa: C, pb: C| {
        let (za, zb) = (bilinear(pa), bilinear(pb));
        let a1 = -(za + zb).re;
        let a2 = (za * zb).re;
        // Unit DC gain per section; the product then has scipy's gain (|H(0)| = 1).
        let g = (1.0 + a1 + a2) / (2.0 + b1);
        Biquad::new([g, g * b1, g], [a1, a2])
    };

    let mut sections = [Biquad::IDENTITY; MAX_ORDER];
    let mut n = 0;
    // Prototype poles p = -exp(j pi m / (2N)), m = -N+1, -N+3, .., N-1; those with m > 0 stand
    // for their conjugates too, m = 0 is the real pole of an odd order.
    let mut m = (order as i64 - 1) % 2;
    while m < order as i64 {
        let p = -C::cis(PI * m as f64 / (2.0 * order as f64));
        let p_hp = C::from(bw / 2.0) / p;
        let disc = (p_hp * p_hp - C::from(wo * wo)).sqrt();
        let (q1, q2) = (p_hp + disc, p_hp - disc);
        if m == 0 {
            // q1, q2 are a conjugate pair or both real: one section.
            sections[n] = section(q1, q2);
            n += 1;
        } else {
            sections[n] = section(q1, q1.conj());
            sections[n + 1] = section(q2, q2.conj());
            n += 2;
        }
        m += 2;
    }
    Ok(Sos::from_sections(&sections[..n], fs, BandstopSpec { order, low_hz, high_hz, fs_hz: fs }))
}

/// Band edges whose null (the bandstop's zero) falls exactly on `center_hz`, with
/// `high / low = ratio` in pre-warped frequency: the planner's choice of band around a
/// predicted stiction resonance. The thesis's 5-40 Hz band for its 29.9 Hz resonance puts the
/// null at 14.2 Hz, where the resonance barely sees it (SEED-NOTES section 9: gain 0.28);
/// centring the null avoids that.
pub fn band_around(center_hz: f64, ratio: f64, fs_hz: f64) -> Result<(f64, f64), FilterError> {
    let fs = positive("fs_hz", fs_hz)?;
    let fc = positive("center_hz", center_hz)?;
    let r = positive("ratio", ratio)?;
    if r <= 1.0 || fc >= fs / 2.0 {
        return Err(FilterError::Band { low_hz: fc / r.sqrt(), high_hz: fc * r.sqrt(), nyquist_hz: fs / 2.0 });
    }
    let warp = |f: f64| 2.0 * fs * (PI * f / fs).tan();
    let unwarp = |w: f64| fs / PI * (w / (2.0 * fs)).atan();
    let wo = warp(fc);
    let (low, high) = (unwarp(wo / r.sqrt()), unwarp(wo * r.sqrt()));
    if high >= fs / 2.0 {
        return Err(FilterError::Band { low_hz: low, high_hz: high, nyquist_hz: fs / 2.0 });
    }
    Ok((low, high))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_specifications() {
        assert_eq!(bandstop(0, 5.0, 40.0, 1000.0).unwrap_err(), FilterError::Order(0));
        assert!(matches!(bandstop(3, 40.0, 5.0, 1000.0), Err(FilterError::Band { .. })));
        assert!(matches!(bandstop(3, 5.0, 600.0, 1000.0), Err(FilterError::Band { .. })));
        assert!(matches!(bandstop(3, f64::NAN, 40.0, 1000.0), Err(FilterError::NotFinite { .. })));
        assert!(matches!(bandstop(3, 5.0, 40.0, -1.0), Err(FilterError::NotPositive { .. })));
    }

    #[test]
    fn band_around_puts_the_null_on_the_centre() {
        let (lo, hi) = band_around(29.9, 2.0, 1000.0).unwrap();
        let f = bandstop(3, lo, hi, 1000.0).unwrap();
        assert!((f.null_hz() - 29.9).abs() < 1e-9, "{}", f.null_hz());
        assert!(f.magnitude(29.9) < 1e-9);
    }
}
