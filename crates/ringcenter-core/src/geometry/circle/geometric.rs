//! Geometric (orthogonal distance) least-squares circle: minimise sum w_i (|p_i - c| - r)^2 by
//! Levenberg-Marquardt, started from Taubin's fit (Chernov's recommended pairing). This is the
//! least-squares circle of ISO 12181 / ASME B89.4.10 that the NIST reference fits certify.

use super::{check_points, taubin, Circle, FitError};
use crate::geometry::linalg::solve3;

/// Stopping rules of the Levenberg-Marquardt iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeometricOptions {
    pub max_iterations: usize,
    /// Converged when a step moves (cx, cy, r) by less than this times the radius.
    pub step_tolerance: f64,
}

impl Default for GeometricOptions {
    fn default() -> Self {
        GeometricOptions { max_iterations: 500, step_tolerance: 1e-13 }
    }
}

/// The geometric fit started from Taubin's fit of the same points.
pub fn geometric(points: &[[f64; 2]]) -> Result<Circle, FitError> {
    let start = taubin(points)?;
    geometric_from(points, &start)
}

/// The geometric fit started from `guess` (its `rms` is ignored).
pub fn geometric_from(points: &[[f64; 2]], guess: &Circle) -> Result<Circle, FitError> {
    geometric_weighted(points, None, guess, GeometricOptions::default())
}

/// The weighted geometric fit: minimises sum w_i (|p_i - c| - r)^2 (all weights 1 when None).
/// `rms` of the result is the weighted RMS sqrt(sum w e^2 / sum w).
pub fn geometric_weighted(points: &[[f64; 2]], weights: Option<&[f64]>, guess: &Circle, options: GeometricOptions) -> Result<Circle, FitError> {
    check_points(points, 3)?;
    if let Some(w) = weights {
        if w.len() != points.len() {
            return Err(FitError::BadWeight { index: w.len().min(points.len()), value: f64::NAN });
        }
        for (index, &value) in w.iter().enumerate() {
            if !(value.is_finite() && value >= 0.0) {
                return Err(FitError::BadWeight { index, value });
            }
        }
        if w.iter().filter(|&&v| v > 0.0).count() < 3 {
            return Err(FitError::TooFewPoints { got: w.iter().filter(|&&v| v > 0.0).count(), need: 3 });
        }
    }
    if !(guess.cx.is_finite() && guess.cy.is_finite() && guess.r.is_finite() && guess.r > 0.0) {
        return Err(FitError::Degenerate { reason: "the initial circle is not a finite circle" });
    }
    // Work about the centroid so coordinates far from the origin keep their digits.
    let n = points.len() as f64;
    let o = [points.iter().map(|p| p[0]).sum::<f64>() / n, points.iter().map(|p| p[1]).sum::<f64>() / n];
    let (mut a, mut b, mut r) = (guess.cx - o[0], guess.cy - o[1], guess.r);
    let mut lambda = 1e-3;
    for _ in 0..options.max_iterations {
        let (jtj, jte, f) = normal_equations(points, weights, o, [a, b, r]);
        loop {
            let mut m = jtj;
            for j in 0..3 {
                m[j][j] += lambda * jtj[j][j].max(1e-300);
            }
            let step = solve3(m, [-jte[0], -jte[1], -jte[2]]);
            let Some(d) = step else {
                lambda *= 10.0;
                if lambda > 1e20 {
                    return Err(FitError::Degenerate { reason: "singular geometric normal equations" });
                }
                continue;
            };
            let (na, nb, nr) = (a + d[0], b + d[1], r + d[2]);
            let nf = normal_equations(points, weights, o, [na, nb, nr]).2;
            let small = d[0].abs().max(d[1].abs()).max(d[2].abs()) <= options.step_tolerance * r.abs().max(f64::MIN_POSITIVE);
            if nf <= f {
                a = na;
                b = nb;
                r = nr;
                lambda = (lambda / 10.0).max(1e-15);
                if small {
                    return polish(points, weights, o, [a, b, r], options);
                }
                break;
            }
            lambda *= 10.0;
            // No step, however short, lowers the cost: the minimum is reached to round-off.
            if small || lambda > 1e20 {
                return polish(points, weights, o, [a, b, r], options);
            }
        }
    }
    Err(FitError::NoConvergence { method: "geometric", iterations: options.max_iterations })
}

/// Normal equations at (a, b, r) about `o`: J^T W J, J^T W e and the cost sum w e^2.
fn normal_equations(points: &[[f64; 2]], weights: Option<&[f64]>, o: [f64; 2], p: [f64; 3]) -> ([[f64; 3]; 3], [f64; 3], f64) {
    let mut jtj = [[0.0; 3]; 3];
    let mut jte = [0.0; 3];
    let mut f = 0.0;
    for (i, q) in points.iter().enumerate() {
        let (du, dv) = (q[0] - o[0] - p[0], q[1] - o[1] - p[1]);
        let rho = du.hypot(dv);
        let g = if rho > 0.0 { [-du / rho, -dv / rho, -1.0] } else { [0.0, 0.0, -1.0] };
        let w = weights.map_or(1.0, |w| w[i]);
        let e = rho - p[2];
        f += w * e * e;
        for j in 0..3 {
            jte[j] += w * g[j] * e;
            for k in 0..3 {
                jtj[j][k] += w * g[j] * g[k];
            }
        }
    }
    (jtj, jte, f)
}

/// Undamped Gauss-Newton steps from the Levenberg-Marquardt optimum, keeping the point with
/// the smallest gradient. On a short arc the cost is flat along the valley to round-off, so
/// comparing costs stopped LM 4e-8 short in cy on Pratt's 4-point set; the gradient still
/// points the way, and Gauss-Newton converges quadratically this close to the minimum.
fn polish(points: &[[f64; 2]], weights: Option<&[f64]>, o: [f64; 2], start: [f64; 3], options: GeometricOptions) -> Result<Circle, FitError> {
    let (mut jtj, mut jte, mut f) = normal_equations(points, weights, o, start);
    let mut p = start;
    let grad = |g: &[f64; 3]| g[0].abs().max(g[1].abs()).max(g[2].abs());
    let (mut best, mut best_f, mut best_g) = (p, f, grad(&jte));
    for _ in 0..20 {
        let Some(d) = solve3(jtj, [-jte[0], -jte[1], -jte[2]]) else { break };
        p = [p[0] + d[0], p[1] + d[1], p[2] + d[2]];
        (jtj, jte, f) = normal_equations(points, weights, o, p);
        // A step that raises the cost beyond round-off has left the basin: stop there.
        if !(f <= best_f * (1.0 + 1e-9) + f64::MIN_POSITIVE) {
            break;
        }
        if grad(&jte) < best_g {
            (best, best_f, best_g) = (p, f, grad(&jte));
        }
        if d[0].abs().max(d[1].abs()).max(d[2].abs()) <= options.step_tolerance * p[2].abs() * 0.01 {
            break;
        }
    }
    finish(points, weights, o[0] + best[0], o[1] + best[1], best[2], best_f)
}

fn finish(points: &[[f64; 2]], weights: Option<&[f64]>, cx: f64, cy: f64, r: f64, f: f64) -> Result<Circle, FitError> {
    let sw = weights.map_or(points.len() as f64, |w| w.iter().sum());
    if !(r > 0.0) {
        return Err(FitError::Degenerate { reason: "the geometric fit ran to a non-positive radius" });
    }
    Ok(Circle { cx, cy, r, rms: (f / sw).sqrt() })
}
