//! Robust fitting against dust spikes and probe glitches (issue 3, item 6): iteratively
//! reweighted least squares with Huber or Tukey weights on residuals scaled by the MAD.
//! Off by default. The weights and the scratch for the median are allocated once per fit,
//! never per sample.

use super::ConfigError;

/// The weight function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Weight {
    /// w = min(1, c / |u|): bounded influence, never rejects a point outright.
    Huber,
    /// w = (1 - (u / c)^2)^2 for |u| < c, else 0: rejects gross outliers completely.
    Tukey,
}

/// Robust reweighting settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Robust {
    pub weight: Weight,
    /// Tuning constant c in units of the robust scale (95% efficiency at the normal:
    /// Huber 1.345, Tukey 4.685).
    pub tuning: f64,
    pub max_iterations: usize,
}

impl Robust {
    pub fn tukey() -> Robust {
        Robust { weight: Weight::Tukey, tuning: 4.685, max_iterations: 50 }
    }
    pub fn huber() -> Robust {
        Robust { weight: Weight::Huber, tuning: 1.345, max_iterations: 50 }
    }

    pub(crate) fn check(&self) -> Result<(), ConfigError> {
        if !(self.tuning.is_finite() && self.tuning > 0.0) {
            return Err(ConfigError::OutOfRange { key: "robust.tuning", value: self.tuning, expected: "> 0" });
        }
        Ok(())
    }

    /// Weight of a residual `u` already divided by the scale.
    #[inline]
    pub fn weight(&self, u: f64) -> f64 {
        let a = u.abs();
        match self.weight {
            Weight::Huber => {
                if a <= self.tuning {
                    1.0
                } else {
                    self.tuning / a
                }
            }
            Weight::Tukey => {
                if a >= self.tuning {
                    0.0
                } else {
                    let t = 1.0 - (u / self.tuning).powi(2);
                    t * t
                }
            }
        }
    }

    /// IRLS: fit unweighted, then refit with weights from the residuals of the last fit
    /// scaled by 1.4826 MAD, until the weights settle. Returns the fit and its weights.
    pub fn irls<M, E>(&self, n: usize, mut fit: impl FnMut(Option<&[f64]>) -> Result<M, E>, residual: impl Fn(&M, usize) -> f64) -> Result<(M, Vec<f64>), E> {
        let mut model = fit(None)?;
        let mut weights = vec![1.0; n];
        let mut scratch = vec![0.0; n];
        for _ in 0..self.max_iterations {
            for (i, s) in scratch.iter_mut().enumerate() {
                *s = residual(&model, i).abs();
            }
            let largest = scratch.iter().fold(0.0f64, |m, &v| m.max(v));
            let scale = 1.4826 * median(&mut scratch);
            // A perfect majority fit: the MAD is zero, keep the exact points only.
            let scale = if scale > 1e-12 * largest { scale } else { 1e-12 * largest.max(f64::MIN_POSITIVE) };
            let mut change = 0.0f64;
            for (i, w) in weights.iter_mut().enumerate() {
                let nw = self.weight(residual(&model, i) / scale);
                change = change.max((nw - *w).abs());
                *w = nw;
            }
            model = fit(Some(&weights))?;
            if change < 1e-9 {
                break;
            }
        }
        Ok((model, weights))
    }
}

/// Median of `v` (reordered in place); 0 for an empty slice.
pub fn median(v: &mut [f64]) -> f64 {
    let n = v.len();
    if n == 0 {
        return 0.0;
    }
    let mid = n / 2;
    let (_, m, _) = v.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    let upper = *m;
    if n % 2 == 1 {
        upper
    } else {
        let lower = v[..mid].iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
        0.5 * (lower + upper)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_and_median() {
        let t = Robust::tukey();
        assert_eq!(t.weight(0.0), 1.0);
        assert_eq!(t.weight(5.0), 0.0);
        let h = Robust::huber();
        assert!((h.weight(2.69) - 0.5).abs() < 1e-12);
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), 2.5);
    }
}
