//! The part's outline in its own frame: a circle of radius R with form harmonics and a
//! surface-finish roughness profile fixed to the part, and the exact intersection of the
//! probe line with it (thesis eq. 3.1, 3.2 for the circle).

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use std::f64::consts::TAU;

/// Samples of the roughness table over one revolution.
const ROUGHNESS_SAMPLES: usize = 4096;

#[derive(Debug, Clone, PartialEq)]
pub struct Outline {
    radius: f64,
    /// The form harmonics r += A cos(order psi - phase), sorted by order and kept as
    /// (order, A cos phase, A sin phase), so the radius
    /// in a direction (cos psi, sin psi) needs only complex powers of that direction: no
    /// atan2 and no cos per harmonic on the simulator's hot paths.
    terms: Vec<(u32, f64, f64)>,
    /// Periodic roughness samples, m; empty when the surface is ideal.
    roughness: Vec<f64>,
    /// The form amplitudes' sum and the roughness table's largest magnitude, m: fixed with
    /// the part, kept so that the probe's bounds cost nothing per reading.
    form_deviation: f64,
    roughness_peak: f64,
}

impl Outline {
    /// `roughness_rms` > 0 draws a band-limited random profile (about 50 to 500 UPR) from `rng`.
    pub fn new(radius: f64, form: &[(u32, f64, f64)], roughness_rms: f64, rng: &mut ChaCha8Rng) -> Self {
        let mut roughness = Vec::new();
        if roughness_rms > 0.0 {
            // Random-phase harmonics between 50 and 500 UPR with a falling spectrum, scaled to
            // the requested RMS: a ground surface's finish, far above the form orders.
            // The table is sum_k a_k cos(k psi_i + ph_k) at psi_i = 2 pi i / N: the real part of
            // one inverse DFT whose bin k holds a_k e^(i ph_k).
            use rustfft::num_complex::Complex64;
            let mut spectrum = vec![Complex64::new(0.0, 0.0); ROUGHNESS_SAMPLES];
            for k in 50..=500 {
                let a: f64 = rng.sample::<f64, _>(StandardNormal) / (k as f64).sqrt();
                let ph = rng.gen::<f64>() * TAU;
                spectrum[k] = Complex64::from_polar(a, ph);
            }
            rustfft::FftPlanner::new().plan_fft_inverse(ROUGHNESS_SAMPLES).process(&mut spectrum);
            let mut table: Vec<f64> = spectrum.iter().map(|z| z.re).collect();
            let rms = (table.iter().map(|v| v * v).sum::<f64>() / table.len() as f64).sqrt();
            for v in &mut table {
                *v *= roughness_rms / rms;
            }
            roughness = table;
        }
        Self::with_roughness_table(radius, form, roughness)
    }

    fn with_roughness_table(radius: f64, form: &[(u32, f64, f64)], roughness: Vec<f64>) -> Self {
        let mut terms: Vec<(u32, f64, f64)> = form.iter().map(|&(k, a, ph)| (k, a * ph.cos(), a * ph.sin())).collect();
        terms.sort_by_key(|t| t.0);
        let form_deviation = terms.iter().map(|&(_, ac, as_)| ac.hypot(as_)).sum();
        let roughness_peak = roughness.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        Outline { radius, terms, roughness, form_deviation, roughness_peak }
    }

    /// A perfect circle.
    pub fn circle(radius: f64) -> Self {
        Self::with_roughness_table(radius, &[], Vec::new())
    }

    pub fn nominal_radius(&self) -> f64 {
        self.radius
    }

    /// Largest deviation of the outline from its nominal circle, m: the form amplitudes' sum
    /// plus the roughness table's largest magnitude.
    pub fn deviation_bound(&self, with_roughness: bool) -> f64 {
        self.form_deviation + if with_roughness { self.roughness_peak } else { 0.0 }
    }

    /// No point of the outline (form and roughness) lies further than this from its centre, m.
    pub fn radius_bound(&self) -> f64 {
        self.radius + self.deviation_bound(true)
    }

    /// Shortest wavelength along the outline, m: of the highest form harmonic, and with
    /// roughness of the roughness table's sample spacing (linear between samples); infinite
    /// for a circle.
    pub fn finest_wavelength(&self, with_roughness: bool) -> f64 {
        let arc = std::f64::consts::TAU * self.radius;
        let mut w = match self.terms.last() {
            Some(&(k, _, _)) if k > 0 => arc / k as f64,
            _ => f64::INFINITY,
        };
        if with_roughness && !self.roughness.is_empty() {
            w = w.min(arc / self.roughness.len() as f64);
        }
        w
    }

    /// Radius of the form (no roughness) at angle `psi` of the part frame, and its derivative.
    pub fn form_radius(&self, psi: f64) -> (f64, f64) {
        if self.terms.is_empty() {
            return (self.radius, 0.0);
        }
        self.form_radius_dir(psi.cos(), psi.sin())
    }

    /// [`Self::form_radius`] in the direction of the unit vector (c, s) = (cos psi, sin psi):
    /// A cos(k psi - ph) = Re(z^k) A cos ph + Im(z^k) A sin ph with z = c + i s, the powers
    /// walked up to the highest order (relative round-off about k 1e-16, far below a
    /// nanometre for any form amplitude).
    pub fn form_radius_dir(&self, c: f64, s: f64) -> (f64, f64) {
        let mut r = self.radius;
        let mut dr = 0.0;
        let (mut zc, mut zs, mut k) = (1.0, 0.0, 0u32);
        for &(order, ac, as_) in &self.terms {
            while k < order {
                (zc, zs) = (zc * c - zs * s, zc * s + zs * c);
                k += 1;
            }
            r += ac * zc + as_ * zs;
            // d/dpsi A cos(k psi - ph) = -k A sin(k psi - ph) = -k (Im(z^k) A cos ph - Re(z^k) A sin ph).
            dr -= order as f64 * (ac * zs - as_ * zc);
        }
        (r, dr)
    }

    /// Radius including roughness: what a sharp stylus would trace.
    pub fn radius_at(&self, psi: f64) -> f64 {
        self.form_radius(psi).0 + self.roughness_at(psi)
    }

    /// Radius of the outline in the direction of the point (x, y) of the part frame (not at
    /// the centre), with or without roughness.
    pub fn radius_toward(&self, x: f64, y: f64, with_roughness: bool) -> f64 {
        let n = x.hypot(y);
        let mut r = if self.terms.is_empty() { self.radius } else { self.form_radius_dir(x / n, y / n).0 };
        if with_roughness && !self.roughness.is_empty() {
            r += self.roughness_at(y.atan2(x));
        }
        r
    }

    fn roughness_at(&self, psi: f64) -> f64 {
        if self.roughness.is_empty() {
            return 0.0;
        }
        let n = self.roughness.len();
        let u = psi.rem_euclid(TAU) / TAU * n as f64;
        let i = (u.floor() as usize).min(n - 1);
        let f = u - i as f64;
        self.roughness[i] * (1.0 - f) + self.roughness[(i + 1) % n] * f
    }

    /// Largest radius of the outline (form and roughness), found on a fine grid refined by
    /// golden-section search: the true maximum material condition, for the oracle.
    pub fn max_radius(&self) -> f64 {
        let n = 8192;
        let (mut best, mut best_psi) = (f64::MIN, 0.0);
        for i in 0..n {
            let psi = TAU * i as f64 / n as f64;
            let r = self.radius_at(psi);
            if r > best {
                best = r;
                best_psi = psi;
            }
        }
        let h = TAU / n as f64;
        let (mut a, mut b) = (best_psi - h, best_psi + h);
        for _ in 0..60 {
            let m1 = b - (b - a) / 1.618_033_988_75;
            let m2 = a + (b - a) / 1.618_033_988_75;
            if self.radius_at(m1) > self.radius_at(m2) {
                b = m2;
            } else {
                a = m1;
            }
        }
        best.max(self.radius_at(0.5 * (a + b)))
    }

    /// Where the line through `origin` along unit direction `dir` (both in the part's frame,
    /// relative to the part's centre) leaves the outline on the `dir` side: the distance along
    /// the line from `origin`. The probe line meets the part at most once on the side facing
    /// the slide; `None` when the line misses the part.
    ///
    /// For a circle this is the closed form of eq. 3.1; with form error the polar radius is
    /// refined by a fixed-point iteration that contracts by about |dr/dpsi| / R per step.
    pub fn exit_distance(&self, origin: [f64; 2], dir: [f64; 2], with_roughness: bool) -> Option<f64> {
        let b = origin[0] * dir[0] + origin[1] * dir[1];
        let c0 = origin[0] * origin[0] + origin[1] * origin[1];
        let mut r = self.radius;
        let mut t = 0.0;
        for _ in 0..8 {
            let disc = b * b - (c0 - r * r);
            if disc < 0.0 {
                return None;
            }
            let t_new = -b + disc.sqrt();
            let x = origin[0] + t_new * dir[0];
            let y = origin[1] + t_new * dir[1];
            let r_new = self.radius_toward(x, y, with_roughness);
            let done = (t_new - t).abs() < 1e-13 && (r_new - r).abs() < 1e-13;
            t = t_new;
            r = r_new;
            if done {
                break;
            }
        }
        Some(t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn circle_exit_is_the_law_of_cosines() {
        let o = Outline::circle(0.03);
        // Centre 25 mm off the probe line's origin, as in the thesis's eq. 3.3 example.
        let (d, phi): (f64, f64) = (0.025, 0.7);
        for k in 0..36 {
            let th = k as f64 * 0.17;
            // Part frame origin at -c, direction of the probe line at angle theta.
            let origin = [-d * phi.cos(), -d * phi.sin()];
            let dir = [th.cos(), th.sin()];
            let t = o.exit_distance(origin, dir, false).unwrap();
            let expect = d * (th - phi).cos() + (0.03f64.powi(2) - (d * (th - phi).sin()).powi(2)).sqrt();
            assert!((t - expect).abs() < 1e-15, "{t} {expect}");
        }
    }

    #[test]
    fn form_error_lies_on_the_outline() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let o = Outline::new(0.06, &[(3, 5e-6, 0.4), (2, 3e-6, 1.0)], 0.1e-6, &mut rng);
        let origin = [-0.004, 0.001];
        let dir = [0.6f64.cos(), 0.6f64.sin()];
        let t = o.exit_distance(origin, dir, true).unwrap();
        let (x, y) = (origin[0] + t * dir[0], origin[1] + t * dir[1]);
        assert!(((x * x + y * y).sqrt() - o.radius_at(y.atan2(x))).abs() < 1e-12);
        assert!(o.max_radius() > 0.06 + 7e-6 && o.max_radius() < 0.06 + 8.5e-6);
    }
}
