//! Second-order sections in transposed direct form II: the per-sample runtime of the designed
//! filters. The cascade's state is a fixed array, so `process` never allocates.

use super::butterworth::{BandstopSpec, MAX_ORDER};
use num_complex::Complex64 as C;
use serde::Serialize;
use std::f64::consts::PI;

/// One section: H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Biquad {
    pub b: [f64; 3],
    /// a1, a2 (a0 = 1).
    pub a: [f64; 2],
}

impl Biquad {
    pub const IDENTITY: Biquad = Biquad { b: [1.0, 0.0, 0.0], a: [0.0, 0.0] };

    pub fn new(b: [f64; 3], a: [f64; 2]) -> Biquad {
        Biquad { b, a }
    }

    fn response(&self, q: C) -> C {
        let q2 = q * q;
        let num = C::from(self.b[0]) + C::from(self.b[1]) * q + C::from(self.b[2]) * q2;
        let den = C::from(1.0) + C::from(self.a[0]) * q + C::from(self.a[1]) * q2;
        num / den
    }

    /// Group delay at `q = e^{-j w}`, samples.
    fn group_delay(&self, q: C) -> f64 {
        let moment = |c0: f64, c1: f64, c2: f64| {
            let q2 = q * q;
            let s = C::from(c0) + C::from(c1) * q + C::from(c2) * q2;
            let k = C::from(c1) * q + C::from(2.0 * c2) * q2;
            (k / s).re
        };
        moment(self.b[0], self.b[1], self.b[2]) - moment(1.0, self.a[0], self.a[1])
    }

    /// Roots of 1 + a1 z^-1 + a2 z^-2 (the poles in z).
    fn poles(&self) -> [C; 2] {
        let (a1, a2) = (self.a[0], self.a[1]);
        let disc = C::from(a1 * a1 / 4.0 - a2).sqrt();
        [C::from(-a1 / 2.0) + disc, C::from(-a1 / 2.0) - disc]
    }
}

/// A cascade of up to `MAX_ORDER` sections with its state.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sos {
    sections: [Biquad; MAX_ORDER],
    n: usize,
    #[serde(skip)]
    state: [[f64; 2]; MAX_ORDER],
    fs_hz: f64,
    spec: BandstopSpec,
}

impl Sos {
    pub(crate) fn from_sections(s: &[Biquad], fs_hz: f64, spec: BandstopSpec) -> Sos {
        let mut sections = [Biquad::IDENTITY; MAX_ORDER];
        sections[..s.len()].copy_from_slice(s);
        Sos { sections, n: s.len(), state: [[0.0; 2]; MAX_ORDER], fs_hz, spec }
    }

    pub fn sections(&self) -> &[Biquad] {
        &self.sections[..self.n]
    }
    pub fn spec(&self) -> BandstopSpec {
        self.spec
    }
    pub fn fs_hz(&self) -> f64 {
        self.fs_hz
    }
    pub fn period(&self) -> f64 {
        1.0 / self.fs_hz
    }

    /// Filter one sample.
    #[inline]
    pub fn process(&mut self, x: f64) -> f64 {
        let mut u = x;
        for (s, st) in self.sections[..self.n].iter().zip(self.state.iter_mut()) {
            let y = s.b[0] * u + st[0];
            st[0] = s.b[1] * u - s.a[0] * y + st[1];
            st[1] = s.b[2] * u - s.a[1] * y;
            u = y;
        }
        u
    }

    /// Zero state (at rest).
    pub fn reset(&mut self) {
        self.state = [[0.0; 2]; MAX_ORDER];
    }

    /// State of a filter that has seen the constant input `x` forever (output `x`, since every
    /// section has unit DC gain).
    pub fn reset_to(&mut self, x: f64) {
        let mut u = x;
        for (s, st) in self.sections[..self.n].iter().zip(self.state.iter_mut()) {
            let dc = (s.b[0] + s.b[1] + s.b[2]) / (1.0 + s.a[0] + s.a[1]);
            let y = dc * u;
            st[1] = s.b[2] * u - s.a[1] * y;
            st[0] = s.b[1] * u - s.a[0] * y + st[1];
            u = y;
        }
    }

    /// Largest absolute state value (how far from rest the filter is).
    pub fn state_norm(&self) -> f64 {
        self.state[..self.n].iter().flat_map(|s| s.iter()).fold(0.0f64, |m, v| m.max(v.abs()))
    }

    fn q(&self, f_hz: f64) -> C {
        C::cis(-2.0 * PI * f_hz / self.fs_hz)
    }

    /// |H| at `f_hz`.
    pub fn magnitude(&self, f_hz: f64) -> f64 {
        let q = self.q(f_hz);
        self.sections().iter().fold(C::from(1.0), |h, s| h * s.response(q)).norm()
    }

    /// Group delay at `f_hz`, s (for a bandstop's null it is undefined; avoid it).
    pub fn group_delay(&self, f_hz: f64) -> f64 {
        let q = self.q(f_hz);
        self.sections().iter().map(|s| s.group_delay(q)).sum::<f64>() / self.fs_hz
    }

    /// Group delay at DC, s: how far a filtered constant-velocity command lags, in time
    /// (SEED-NOTES section 9: 55.74 ms for 5-40 Hz at 1 kHz).
    pub fn dc_group_delay(&self) -> f64 {
        self.group_delay(0.0)
    }

    /// Frequency of the zero on the unit circle, Hz (every section shares it).
    pub fn null_hz(&self) -> f64 {
        let b = &self.sections[0].b;
        let c = (-b[1] / (2.0 * b[0])).clamp(-1.0, 1.0);
        c.acos() * self.fs_hz / (2.0 * PI)
    }

    /// Largest pole radius (below 1 for a stable filter; it sets how long the tail rings).
    pub fn max_pole_radius(&self) -> f64 {
        self.sections().iter().flat_map(|s| s.poles()).fold(0.0f64, |m, p| m.max(p.norm()))
    }

    /// Samples after which an impulse has decayed below `fraction` of its size, from the
    /// slowest pole (an upper bound up to a modest factor for repeated-pole shapes).
    pub fn settle_samples(&self, fraction: f64) -> usize {
        let r = self.max_pole_radius();
        if r <= 0.0 {
            return 1;
        }
        // Margin of 4x over the single-pole estimate covers the polynomial factor of the
        // near-repeated poles of a bandstop.
        (4.0 * fraction.ln() / r.ln()).ceil().max(1.0) as usize
    }

    /// The cascade as one transfer function (b, a) of degree 2n, for comparison with scipy's
    /// `output="ba"` only; never run the filter in this form.
    pub fn transfer_function(&self) -> (Vec<f64>, Vec<f64>) {
        let mut b = vec![1.0];
        let mut a = vec![1.0];
        for s in self.sections() {
            b = poly_mul(&b, &s.b);
            a = poly_mul(&a, &[1.0, s.a[0], s.a[1]]);
        }
        (b, a)
    }
}

fn poly_mul(p: &[f64], q: &[f64]) -> Vec<f64> {
    let mut r = vec![0.0; p.len() + q.len() - 1];
    for (i, x) in p.iter().enumerate() {
        for (j, y) in q.iter().enumerate() {
            r[i + j] += x * y;
        }
    }
    r
}
