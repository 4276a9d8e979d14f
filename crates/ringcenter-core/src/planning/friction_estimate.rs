//! Live friction estimation from a push's peak force and free-sliding distance (thesis eq.
//! 6.3-6.15, SEED-NOTES section 5), with each estimator's coefficients derived for the part by
//! sweeping the planner's reaction model over mu_s (mu_k / mu_s fixed) and velocity, not the
//! thesis's constants, which hold only for its 18.9 kg part.
//!
//! At each velocity of the grid:
//! - force: F_p = c0 + c1 mu_s fitted by least squares (the thesis's eq. 6.3, with the
//!   intercept per velocity instead of its averaged 0.0529 v), so mu_F = (F_p - c0) / c1;
//! - free slide: d = d0 + A (mu_s - mu0)^2 (eq. 6.7) fitted as a quadratic in mu_s, so
//!   mu_d = mu0 - sqrt((d - d0) / A) on the branch where more friction slides less.
//!   The thesis's power laws d0 = C_d v^k_d, A = C_A v^k_A are replaced by the grid itself.
//!
//! The two are combined weighted by their sensitivity to mu at the push velocity (eq. 6.12):
//! w_F = |dF/dmu| = |c1| and w_d = |dd/dmu| (dF/dd), the distance slope 2 A (mu - mu0)
//! scaled to force units by the ratio of the force and distance ranges over the sweep
//! (eq. 6.15). Estimates at velocities between grid points interpolate the neighbours'.

use super::reaction::{simulate, ConstantVelocity, ReactionParams, TableConfig};
use super::{finite, non_negative, positive, PlanningError};
use serde::Serialize;

/// One velocity's fitted coefficients.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VelocityFit {
    pub velocity: f64,
    /// Force line: F = c0 + c1 mu.
    pub c0: f64,
    pub c1: f64,
    /// Free-slide quadratic: d = q0 + q1 mu + q2 mu^2.
    pub q: [f64; 3],
    /// Force and free-slide ranges over the mu sweep (for eq. 6.15's scaling), N and m.
    pub force_range: f64,
    pub slide_range: f64,
    /// RMS residuals of the two fits, N and m.
    pub force_rms: f64,
    pub slide_rms: f64,
}

/// The estimators derived for one part.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrictionEstimator {
    pub nominal: ReactionParams,
    pub mu_min: f64,
    pub mu_max: f64,
    pub fits: Vec<VelocityFit>,
    /// Added to an observed peak force before inversion, N (the thesis added 14.1 N for its
    /// hardware's model error, eq. 6.1; 0 when planner and world share the model).
    pub force_bias: f64,
}

/// One push's estimate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrictionEstimate {
    /// Combined mu_s.
    pub mu_static: f64,
    pub from_force: Option<f64>,
    pub from_slide: Option<f64>,
    pub force_weight: f64,
    pub slide_weight: f64,
}

fn lsq_line(x: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let c1 = sxy / sxx;
    let c0 = my - c1 * mx;
    let rms = (x.iter().zip(y).map(|(a, b)| (b - c0 - c1 * a).powi(2)).sum::<f64>() / n).sqrt();
    (c0, c1, rms)
}

fn lsq_quadratic(x: &[f64], y: &[f64]) -> ([f64; 3], f64) {
    // Normal equations on centred x, solved by Cramer's rule (3x3, well conditioned there).
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let mut s = [0.0; 5];
    let mut t = [0.0; 3];
    for (a, b) in x.iter().zip(y) {
        let u = a - m;
        let mut p = 1.0;
        for (k, sk) in s.iter_mut().enumerate() {
            *sk += p;
            if k < 3 {
                t[k] += p * b;
            }
            p *= u;
        }
    }
    let mat = [[s[0], s[1], s[2]], [s[1], s[2], s[3]], [s[2], s[3], s[4]]];
    let det3 = |a: [[f64; 3]; 3]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d = det3(mat);
    let mut c = [0.0; 3];
    for (j, cj) in c.iter_mut().enumerate() {
        let mut mj = mat;
        for i in 0..3 {
            mj[i][j] = t[i];
        }
        *cj = det3(mj) / d;
    }
    // Back from u = x - m to x.
    let q = [c[0] - c[1] * m + c[2] * m * m, c[1] - 2.0 * c[2] * m, c[2]];
    let rms = (x.iter().zip(y).map(|(a, b)| (b - q[0] - q[1] * a - q[2] * a * a).powi(2)).sum::<f64>() / n).sqrt();
    (q, rms)
}

impl VelocityFit {
    fn mu_from_force(&self, f: f64) -> Option<f64> {
        if self.c1.abs() < 1e-12 {
            return None;
        }
        Some((f - self.c0) / self.c1)
    }

    fn mu_from_slide(&self, d: f64) -> Option<f64> {
        let [q0, q1, q2] = self.q;
        if self.slide_range <= 0.0 {
            return None;
        }
        if q2.abs() < 1e-15 {
            return if q1.abs() > 0.0 { Some((d - q0) / q1) } else { None };
        }
        let mu0 = -q1 / (2.0 * q2);
        let d0 = q0 - q1 * q1 / (4.0 * q2);
        let r = ((d - d0) / q2).max(0.0).sqrt();
        // The decreasing branch: free slide falls as friction rises.
        Some(if q2 > 0.0 { mu0 - r } else { mu0 + r })
    }

    /// |dF/dmu| and |dd/dmu| (dF/dd) at `mu`.
    fn weights(&self, mu: f64) -> (f64, f64) {
        let w_f = self.c1.abs();
        let slope_d = (self.q[1] + 2.0 * self.q[2] * mu).abs();
        let scale = if self.slide_range > 0.0 { self.force_range / self.slide_range } else { 0.0 };
        (w_f, slope_d * scale)
    }
}

impl FrictionEstimator {
    /// Sweep `nominal` over the static friction values `mu_grid` (mu_k / mu_s kept) at the
    /// velocities `velocities` (m/s), each simulated as a constant-velocity push for
    /// `config.duration(v)`.
    pub fn build(nominal: &ReactionParams, mu_grid: &[f64], velocities: &[f64], config: &TableConfig) -> Result<FrictionEstimator, PlanningError> {
        nominal.validate()?;
        if mu_grid.len() < 3 {
            return Err(PlanningError::Table("the mu sweep needs at least 3 values"));
        }
        if velocities.is_empty() {
            return Err(PlanningError::Table("the velocity grid is empty"));
        }
        for &m in mu_grid {
            positive("mu_grid", m)?;
        }
        let mut fits = Vec::with_capacity(velocities.len());
        let mut force = vec![0.0; mu_grid.len()];
        let mut slide = vec![0.0; mu_grid.len()];
        let mut last_v = 0.0;
        for &v in velocities {
            positive("velocities", v)?;
            if v <= last_v {
                return Err(PlanningError::Table("velocities must increase"));
            }
            last_v = v;
            for (i, &mu) in mu_grid.iter().enumerate() {
                let p = nominal.with_mu_static(mu);
                let o = simulate(&p, &ConstantVelocity(v), config.duration(v), None, None)?;
                force[i] = o.peak_force;
                slide[i] = o.free_slide;
            }
            let (c0, c1, force_rms) = lsq_line(mu_grid, &force);
            let (q, slide_rms) = lsq_quadratic(mu_grid, &slide);
            let range = |y: &[f64]| y.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - y.iter().cloned().fold(f64::INFINITY, f64::min);
            fits.push(VelocityFit { velocity: v, c0, c1, q, force_range: range(&force), slide_range: range(&slide), force_rms, slide_rms });
        }
        let mu_min = mu_grid.iter().cloned().fold(f64::INFINITY, f64::min);
        let mu_max = mu_grid.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        Ok(FrictionEstimator { nominal: *nominal, mu_min, mu_max, fits, force_bias: 0.0 })
    }

    /// Neighbouring fits of `v` and the interpolation weight of the upper one.
    fn bracket(&self, v: f64) -> (usize, usize, f64) {
        let n = self.fits.len();
        if n == 1 || v <= self.fits[0].velocity {
            return (0, 0, 0.0);
        }
        if v >= self.fits[n - 1].velocity {
            return (n - 1, n - 1, 0.0);
        }
        let i = self.fits.iter().position(|f| f.velocity > v).unwrap_or(n - 1);
        let (a, b) = (&self.fits[i - 1], &self.fits[i]);
        (i - 1, i, (v - a.velocity) / (b.velocity - a.velocity))
    }

    fn blend(&self, v: f64, f: impl Fn(&VelocityFit) -> Option<f64>) -> Option<f64> {
        let (i, j, w) = self.bracket(v);
        match (f(&self.fits[i]), f(&self.fits[j])) {
            (Some(a), Some(b)) => Some(a + w * (b - a)),
            (Some(a), None) if w < 0.5 => Some(a),
            (None, Some(b)) if w >= 0.5 => Some(b),
            _ => None,
        }
    }

    fn clamp(&self, mu: f64) -> f64 {
        // Extrapolating the fits far beyond the sweep is not trustworthy.
        mu.clamp(0.5 * self.mu_min, 1.5 * self.mu_max)
    }

    /// mu_s from the observed peak force (N) at push velocity `v` (m/s).
    pub fn from_force(&self, peak_force: f64, v: f64) -> Result<Option<f64>, PlanningError> {
        let f = non_negative("peak_force", peak_force)? + self.force_bias;
        positive("velocity", v)?;
        Ok(self.blend(v, |fit| fit.mu_from_force(f)).map(|m| self.clamp(m)))
    }

    /// mu_s from the observed free-sliding distance (m) at push velocity `v` (m/s); None when
    /// the part did not slide free (no information in a zero).
    pub fn from_slide(&self, free_slide: f64, v: f64) -> Result<Option<f64>, PlanningError> {
        let d = non_negative("free_slide", free_slide)?;
        positive("velocity", v)?;
        if d == 0.0 {
            return Ok(None);
        }
        Ok(self.blend(v, |fit| fit.mu_from_slide(d)).map(|m| self.clamp(m)))
    }

    /// Combine both (either may be missing) weighted by sensitivity (eq. 6.12).
    pub fn estimate(&self, peak_force: Option<f64>, free_slide: Option<f64>, v: f64) -> Result<Option<FrictionEstimate>, PlanningError> {
        let v = positive("velocity", v)?;
        let mu_f = match peak_force {
            Some(f) => self.from_force(finite("peak_force", f)?, v)?,
            None => None,
        };
        let mu_d = match free_slide {
            Some(d) => self.from_slide(finite("free_slide", d)?, v)?,
            None => None,
        };
        let at = mu_d.or(mu_f).unwrap_or(self.nominal.mu_static);
        let (i, j, w) = self.bracket(v);
        let (wf_i, wd_i) = self.fits[i].weights(at);
        let (wf_j, wd_j) = self.fits[j].weights(at);
        let wf = if mu_f.is_some() { wf_i + w * (wf_j - wf_i) } else { 0.0 };
        let wd = if mu_d.is_some() { wd_i + w * (wd_j - wd_i) } else { 0.0 };
        let total = wf + wd;
        if total <= 0.0 {
            return Ok(None);
        }
        let mu = (wf * mu_f.unwrap_or(0.0) + wd * mu_d.unwrap_or(0.0)) / total;
        Ok(Some(FrictionEstimate { mu_static: mu, from_force: mu_f, from_slide: mu_d, force_weight: wf / total, slide_weight: wd / total }))
    }
}
