//! The part's form error against table angle, learnt from full revolutions during the cycle
//! (issue 4; thesis ch. 4 and 6: form harmonics pass for offset on a short arc). Pushes move
//! the part on the table but do not turn it, so the outline's deviation from its circle seen
//! at table angle theta stays the same from push to push (for offsets far below the radius).
//! Subtracting it from later samples makes short-arc models unbiased, and it gives the local
//! radius where the pusher meets the part.
//!
//! The map is learnt only from fits over a full revolution. Bins of equal outline angle hold
//! running means; reading interpolates linearly between bin centres, wrapping at 2 pi. The
//! map's mean and first harmonic are projected out: they are the radius and the offset, not
//! form. That matters: the points of a turn are evenly spaced in table angle, not in outline
//! angle (their density varies by about d / R around the part), so at a large offset the
//! fit's centre takes in a part of the form (the 2 UPR form times that 1 UPR density gives a
//! 1 UPR term of about (d / R) A / 2), and its residuals carry the opposite of it. Kept in the
//! map, that spurious first harmonic was subtracted from every later window and shifted every
//! later centre by the same vector, and the later windows' residuals, taken against those
//! shifted centres, taught it back: on the 18.9 kg part (6 um of 2 UPR form) the final
//! estimates were off the truth by 0.42 um rms, constant through each cycle (docs/cycle.md).

use std::f64::consts::TAU;

/// Bins of the cycle's map: 10 deg each, fine enough for the form orders that leak into a
/// short arc's centre (docs/cycle.md), and a fixed size so the real-time executor can hand a
/// copy of the profile to the host without allocating ([`crate::executor_rt::FormFrame`]).
pub const BINS: usize = 36;

/// Mean form residual per angular bin, m.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FormMap {
    sum: Vec<f64>,
    count: Vec<u32>,
    revolutions: usize,
    /// The bins' means less their mean and first harmonic, once every bin is filled.
    profile: Vec<f64>,
}

impl FormMap {
    /// A map of `bins` equal bins (at least 8).
    pub fn new(bins: usize) -> FormMap {
        let bins = bins.max(8);
        FormMap { sum: vec![0.0; bins], count: vec![0; bins], revolutions: 0, profile: Vec::with_capacity(bins) }
    }

    /// Full-revolution fits folded in so far.
    pub fn revolutions(&self) -> usize {
        self.revolutions
    }

    /// Number of bins; bin `k` is centred on outline angle (k + 0.5) / bins of a turn.
    pub fn bins(&self) -> usize {
        self.sum.len()
    }

    /// The form at the bins' centres, m, as [`FormMap::at`] interpolates it (mean and first
    /// harmonic projected out); empty until the map is complete.
    pub fn profile(&self) -> &[f64] {
        &self.profile
    }

    /// Is every bin filled?
    pub fn complete(&self) -> bool {
        self.revolutions > 0 && self.count.iter().all(|&c| c > 0)
    }

    fn bin_of(&self, theta: f64) -> (usize, f64) {
        let n = self.sum.len();
        let x = theta.rem_euclid(TAU) / TAU * n as f64;
        let i = (x.floor() as usize).min(n - 1);
        (i, x - i as f64)
    }

    /// Fold in the residuals (theta, r minus the fitted circle's radius there) of one fit over
    /// at least a full revolution. Non-finite residuals are skipped.
    pub fn add_revolution(&mut self, residuals: impl Iterator<Item = (f64, f64)>) {
        for (theta, res) in residuals {
            if !theta.is_finite() || !res.is_finite() {
                continue;
            }
            let (i, _) = self.bin_of(theta);
            self.sum[i] += res;
            self.count[i] += 1;
        }
        self.revolutions += 1;
        self.profile.clear();
        if self.complete() {
            let n = self.sum.len();
            let means = (0..n).map(|i| self.sum[i] / self.count[i] as f64);
            self.profile.extend(means);
            // The bins are evenly spaced, so the harmonics' least-squares coefficients are the
            // discrete Fourier sums.
            let centre = |i: usize| TAU * (i as f64 + 0.5) / n as f64;
            let (mut a0, mut a1, mut b1) = (0.0, 0.0, 0.0);
            for (i, v) in self.profile.iter().enumerate() {
                let (s, c) = centre(i).sin_cos();
                a0 += v;
                a1 += v * c;
                b1 += v * s;
            }
            let (a0, a1, b1) = (a0 / n as f64, 2.0 * a1 / n as f64, 2.0 * b1 / n as f64);
            for (i, v) in self.profile.iter_mut().enumerate() {
                let (s, c) = centre(i).sin_cos();
                *v -= a0 + a1 * c + b1 * s;
            }
        }
    }

    /// The form the map leaves in data it is subtracted from, m: per harmonic of order k (from
    /// 2 up to half the bins), its amplitude A_k times the linear interpolation's error between
    /// bin centres, (k w)^2 / 8, and the bin mean's loss, (k w)^2 / 24, for bins w wide. 0
    /// until the map is complete.
    pub fn residual_error(&self) -> f64 {
        let n = self.profile.len();
        if n == 0 {
            return 0.0;
        }
        let w = TAU / n as f64;
        (2..n / 2)
            .map(|k| {
                let (mut a, mut b) = (0.0, 0.0);
                for (i, v) in self.profile.iter().enumerate() {
                    let (s, c) = (k as f64 * w * (i as f64 + 0.5)).sin_cos();
                    a += v * c;
                    b += v * s;
                }
                let amplitude = 2.0 * a.hypot(b) / n as f64;
                let kw = k as f64 * w;
                amplitude * kw * kw * (1.0 / 8.0 + 1.0 / 24.0)
            })
            .sum()
    }

    /// Form residual at table angle `theta`, m; `None` until the map is complete.
    pub fn at(&self, theta: f64) -> Option<f64> {
        if !self.complete() {
            return None;
        }
        let n = self.sum.len();
        // Bin centres sit at (i + 0.5) / n of a turn.
        let (i, f) = self.bin_of(theta - 0.5 * TAU / n as f64);
        let (a, b) = (self.profile[i], self.profile[(i + 1) % n]);
        Some(a + (b - a) * f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn learns_a_harmonic_and_interpolates() {
        let mut m = FormMap::new(180);
        assert_eq!(m.at(1.0), None);
        let form = |t: f64| 6e-6 * (2.0 * t).cos() + 4e-6 * (3.0 * t + 1.0).cos();
        m.add_revolution((0..3600).map(|k| {
            let t = TAU * k as f64 / 3600.0 + 7.0 * TAU;
            (t, form(t))
        }));
        assert!(m.complete());
        for k in 0..50 {
            let t = 0.123 + k as f64 * 0.37;
            // 2 deg bins: the mean over a bin of a 3rd harmonic loses ~0.1 %, interpolation
            // between bin centres ~ (3 * 2 deg)^2 / 8 of the amplitude.
            assert!((m.at(t).unwrap() - form(t)).abs() < 0.05e-6, "{t}");
        }
        m.add_revolution([(f64::NAN, 1.0), (1.0, f64::INFINITY)].into_iter());
        assert!(m.at(1.0).unwrap().is_finite());
    }

    #[test]
    fn what_the_map_leaves_grows_with_the_order() {
        let learn = |order: f64| {
            let mut m = FormMap::new(36);
            m.add_revolution((0..3600).map(|k| {
                let t = TAU * k as f64 / 3600.0;
                (t, 6e-6 * (order * t).cos())
            }));
            m
        };
        assert_eq!(FormMap::new(36).residual_error(), 0.0);
        let (two, five) = (learn(2.0).residual_error(), learn(5.0).residual_error());
        // 2 UPR in 10 deg bins: (2 x 10 deg)^2 / 6 = 2 % of 6 um (the bin means lose 0.5 % of
        // the amplitude first).
        assert!((two - 6e-6 * (2.0 * TAU / 36.0f64).powi(2) / 6.0).abs() < 0.01e-6, "{two}");
        assert!(five > 5.0 * two, "{five} vs {two}");
    }

    #[test]
    fn the_mean_and_the_first_harmonic_are_not_form() {
        let mut m = FormMap::new(36);
        let form = |t: f64| 6e-6 * (2.0 * t).cos();
        // Residuals that took in an offset (a first harmonic) and a radius error.
        m.add_revolution((0..3600).map(|k| {
            let t = TAU * k as f64 / 3600.0;
            (t, form(t) + 0.7e-6 * (t - 0.4).cos() + 0.2e-6)
        }));
        for k in 0..36 {
            let t = 0.05 + k as f64 * 0.17;
            // 10 deg bins: a bin's mean of a 2 UPR term loses 0.5 % of it, the interpolation
            // between bin centres up to (2 * 10 deg)^2 / 8 = 1.5 %: 0.12 um of 6 um. Left in, the
            // first harmonic and the mean would be off by up to 0.9 um.
            assert!((m.at(t).unwrap() - form(t)).abs() < 0.15e-6, "{t}: {} vs {}", m.at(t).unwrap(), form(t));
        }
    }
}
