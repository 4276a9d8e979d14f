//! Algebraic circle fits from centred moments, after Chernov ("Circular and Linear
//! Regression", 2010, and his published C++/MATLAB routines): Kasa (linear least squares on
//! z = x^2 + y^2), Pratt and Taubin (the constrained eigenproblems, solved by Newton's method
//! on their characteristic polynomials from 0), and Hyper (Al-Sharadqah and Chernov 2009).
//!
//! Hyper minimises A^T M A subject to A^T (2T - P) A = 1. For centred data its characteristic
//! polynomial det(M - eta (2T - P)) is identical to Pratt's det(M - eta P) (checked
//! symbolically; see docs/estimation.md), so its centre is Pratt's and only the radius
//! differs: r^2 = |c|^2 + Mz - 2 eta against Pratt's Mz + 2 eta.

use super::{check_points, rms_residual, Circle, FitError, Moments};

/// The algebraic fits by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algebraic {
    Kasa,
    Pratt,
    Taubin,
    Hyper,
}

const NEWTON_MAX: usize = 99;

impl Algebraic {
    /// The fit from moments alone; `rms` is the first-order estimate from the algebraic
    /// residuals (|p - c|^2 - r^2) / (2 r), exact as the residuals go to zero.
    pub fn fit_moments(self, m: &Moments) -> Result<Circle, FitError> {
        m.check_spread()?;
        let mz = m.mz();
        let cov_xy = m.mxx * m.myy - m.mxy * m.mxy;
        let (a, b, r2) = match self {
            Algebraic::Kasa => {
                // Minimise sum (z - 2 a u - 2 b v - c)^2: the 2x2 normal equations.
                let a = (m.mxz * m.myy - m.myz * m.mxy) / (2.0 * cov_xy);
                let b = (m.myz * m.mxx - m.mxz * m.mxy) / (2.0 * cov_xy);
                (a, b, a * a + b * b + mz)
            }
            Algebraic::Pratt | Algebraic::Hyper | Algebraic::Taubin => {
                let var_z = m.mzz - mz * mz;
                let a1 = var_z * mz + 4.0 * cov_xy * mz - m.mxz * m.mxz - m.myz * m.myz;
                let a0 = m.mxz * (m.mxz * m.myy - m.myz * m.mxy) + m.myz * (m.myz * m.mxx - m.mxz * m.mxy) - var_z * cov_xy;
                // Pratt / Hyper: p(x) = a0 + a1 x + a2 x^2 + 4 x^4; Taubin: a0 + a1 x + a2 x^2 + a3 x^3.
                let (a2, a3, a4) = match self {
                    Algebraic::Taubin => (-3.0 * mz * mz - m.mzz, 4.0 * mz, 0.0),
                    _ => (4.0 * cov_xy - 3.0 * mz * mz - m.mzz, 0.0, 4.0),
                };
                let p = |x: f64| a0 + x * (a1 + x * (a2 + x * (a3 + x * a4)));
                let dp = |x: f64| a1 + x * (2.0 * a2 + x * (3.0 * a3 + x * 4.0 * a4));
                // Newton from 0 descends monotonically to the smallest positive root; stop when
                // |p| stops falling (Chernov's rule), which is where round-off takes over.
                let (mut x, mut y) = (0.0f64, a0);
                let mut converged = false;
                for _ in 0..NEWTON_MAX {
                    let xn = x - y / dp(x);
                    if xn == x || !xn.is_finite() {
                        converged = true;
                        break;
                    }
                    let yn = p(xn);
                    if yn.abs() >= y.abs() {
                        converged = true;
                        break;
                    }
                    x = xn;
                    y = yn;
                }
                if !converged {
                    return Err(FitError::NoConvergence { method: self.name(), iterations: NEWTON_MAX });
                }
                let det = x * x - x * mz + cov_xy;
                if !(det.abs() > 1e-300) {
                    return Err(FitError::Degenerate { reason: "singular centre equations" });
                }
                let a = (m.mxz * (m.myy - x) - m.myz * m.mxy) / det / 2.0;
                let b = (m.myz * (m.mxx - x) - m.mxz * m.mxy) / det / 2.0;
                let r2 = match self {
                    Algebraic::Pratt => a * a + b * b + mz + 2.0 * x,
                    Algebraic::Hyper => a * a + b * b + mz - 2.0 * x,
                    _ => a * a + b * b + mz,
                };
                (a, b, r2)
            }
        };
        if !(r2 > 0.0 && r2.is_finite() && a.is_finite() && b.is_finite()) {
            return Err(FitError::Degenerate { reason: "no real circle (the fit is a line or an imaginary circle)" });
        }
        let r = r2.sqrt();
        let c = a * a + b * b - r2;
        let alg = m.mzz + 2.0 * c * mz + c * c - 4.0 * (a * m.mxz + b * m.myz) + 4.0 * (a * a * m.mxx + 2.0 * a * b * m.mxy + b * b * m.myy);
        let rms = alg.max(0.0).sqrt() / (2.0 * r);
        Ok(Circle { cx: a + m.mean_x, cy: b + m.mean_y, r, rms })
    }

    /// The batch fit of `points`, with the exact RMS geometric residual.
    pub fn fit(self, points: &[[f64; 2]]) -> Result<Circle, FitError> {
        check_points(points, 3)?;
        let mut c = self.fit_moments(&Moments::of(points)?)?;
        c.rms = rms_residual(points, c.cx, c.cy, c.r);
        Ok(c)
    }

    pub fn name(self) -> &'static str {
        match self {
            Algebraic::Kasa => "kasa",
            Algebraic::Pratt => "pratt",
            Algebraic::Taubin => "taubin",
            Algebraic::Hyper => "hyper",
        }
    }
}

/// Kasa's fit: fast and exact on a circle, but biased small on short noisy arcs.
pub fn kasa(points: &[[f64; 2]]) -> Result<Circle, FitError> {
    Algebraic::Kasa.fit(points)
}

/// Pratt's fit: algebraic distance normalised by the gradient at the circle (B^2 + C^2 - 4AD).
pub fn pratt(points: &[[f64; 2]]) -> Result<Circle, FitError> {
    Algebraic::Pratt.fit(points)
}

/// Taubin's fit: algebraic distance normalised by the mean squared gradient at the points.
pub fn taubin(points: &[[f64; 2]]) -> Result<Circle, FitError> {
    Algebraic::Taubin.fit(points)
}

/// Al-Sharadqah and Chernov's Hyper fit (no essential bias): Pratt's centre, its own radius.
pub fn hyper(points: &[[f64; 2]]) -> Result<Circle, FitError> {
    Algebraic::Hyper.fit(points)
}
