//! The centre on a partial arc when the radius is already known: the limacon
//! r = R + cx cos theta + cy sin theta (thesis eq. 4.4) with R given, a linear least-squares
//! fit of the two centre coordinates alone.
//!
//! On a short arc the three-parameter fit cannot tell the offset along the arc's bisector from
//! the radius (both raise the readings in the middle of the arc), so its centre is far less
//! certain there than across it. A cycle knows its part's radius once a model over a full turn
//! is in, and a push does not change it: the windows after later pushes need only the centre.
//! The radius's own uncertainty enters the centre's covariance (it moves the centre along the
//! bisector one for one, weighted by the arc's mean cosine).
//!
//! The limacon is the circle to first order in offset / radius: its error, d^2 / (2 R) of 2 UPR
//! shape, is 0.02 um at 50 um off a 62 mm ring; the caller keeps to offsets where it is small.

use super::{polar_with_uncertainty, Estimate};

/// Running sums of the points of one window, for a centre at any radius asked later.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct KnownRadius {
    n: usize,
    /// The first point's radius: the sums hold r - r0, so they keep the offset's digits.
    r0: f64,
    c: f64,
    s: f64,
    cc: f64,
    ss: f64,
    cs: f64,
    z: f64,
    zz: f64,
    zc: f64,
    zs: f64,
}

impl KnownRadius {
    pub fn reset(&mut self) {
        *self = KnownRadius::default();
    }

    /// Add a point: table angle theta (rad) and the radius read there (m). A non-finite point
    /// is left out.
    pub fn push(&mut self, theta: f64, r: f64) {
        if !(theta.is_finite() && r.is_finite()) {
            return;
        }
        if self.n == 0 {
            self.r0 = r;
        }
        let z = r - self.r0;
        let (s, c) = theta.sin_cos();
        self.n += 1;
        self.c += c;
        self.s += s;
        self.cc += c * c;
        self.ss += s * s;
        self.cs += c * s;
        self.z += z;
        self.zz += z * z;
        self.zc += z * c;
        self.zs += z * s;
    }

    pub fn len(&self) -> usize {
        self.n
    }

    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The centre for a radius known to be `radius` with standard uncertainty `radius_std`
    /// (m), on points spanning `span` (rad, the caller's span tracker), or None with fewer than
    /// three points or on an arc too short to fix both coordinates.
    pub fn estimate(&self, radius: f64, radius_std: f64, span: f64) -> Option<Estimate> {
        if self.n < 3 || !radius.is_finite() || !radius_std.is_finite() {
            return None;
        }
        let n = self.n as f64;
        let det = self.cc * self.ss - self.cs * self.cs;
        // Both coordinates need an arc: on a few degrees det is ~0 to rounding.
        if det <= 1e-9 * n * n {
            return None;
        }
        let inv = [[self.ss / det, -self.cs / det], [-self.cs / det, self.cc / det]];
        // Residuals of the readings about the known radius.
        let k = radius - self.r0;
        let rhs = [self.zc - k * self.c, self.zs - k * self.s];
        let b = [inv[0][0] * rhs[0] + inv[0][1] * rhs[1], inv[1][0] * rhs[0] + inv[1][1] * rhs[1]];
        let zz = self.zz - 2.0 * k * self.z + n * k * k;
        // At the least-squares optimum the residual sum is zz - b . rhs.
        let sse = (zz - (b[0] * rhs[0] + b[1] * rhs[1])).max(0.0);
        let var = if self.n > 2 { sse / (n - 2.0) } else { f64::INFINITY };
        // How the centre moves per unit error of the radius: -(H^T H)^-1 H^T 1.
        let g = [inv[0][0] * self.c + inv[0][1] * self.s, inv[1][0] * self.c + inv[1][1] * self.s];
        let u2 = radius_std * radius_std;
        let cov = [
            [var * inv[0][0] + u2 * g[0] * g[0], var * inv[0][1] + u2 * g[0] * g[1]],
            [var * inv[1][0] + u2 * g[1] * g[0], var * inv[1][1] + u2 * g[1] * g[1]],
        ];
        let (d, phi, d_std, phi_std) = polar_with_uncertainty(b[0], b[1], cov);
        Some(Estimate { offset: d, direction: phi, radius, offset_std: d_std, direction_std: phi_std, residual_rms: (sse / n).sqrt(), points: self.n, span })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::limacon::fit;
    use crate::planning::push::surface_on_line;

    /// Readings of a circle (radius r, centre c) on a line through the axis at angle theta.
    fn reading(r: f64, c: [f64; 2], theta: f64) -> f64 {
        surface_on_line(c[0].hypot(c[1]), r, c[1].atan2(c[0]) - theta)
    }

    /// A small deterministic noise, uniform in [-a, a].
    fn noise(k: usize, a: f64) -> f64 {
        let x = ((k as f64 * 12.9898).sin() * 43758.5453).fract();
        a * (2.0 * x.abs() - 1.0)
    }

    #[test]
    fn a_known_radius_gives_the_centre_on_a_short_arc() {
        let (r, c) = (0.062, [2.0e-6, -1.5e-6]);
        let mut k = KnownRadius::default();
        let pts: Vec<[f64; 2]> = (0..40).map(|i| 0.4 + (i as f64 * 3.0).to_radians()).map(|th| [th, reading(r, c, th)]).collect();
        for p in &pts {
            k.push(p[0], p[1]);
        }
        let e = k.estimate(r, 0.0, 117f64.to_radians()).unwrap();
        // Exact to the limacon's second order (d^2 / 2R: 5e-11 m here).
        assert!((e.cx() - c[0]).abs() < 1e-10 && (e.cy() - c[1]).abs() < 1e-10, "{e:?}");
        assert_eq!((e.points, e.radius), (40, r));
        assert!(e.residual_rms < 1e-10);
    }

    #[test]
    fn knowing_the_radius_narrows_the_centre_along_a_short_arc() {
        // 120 deg of a 62 mm ring 3 um off, with 0.5 um of reading noise: the three-parameter
        // fit's centre is several times less certain than the two-parameter one's.
        let (r, c) = (0.062, [3.0e-6, 0.0]);
        let pts: Vec<[f64; 2]> =
            (0..60).map(|i| -1.0 + (i as f64 * 2.0).to_radians()).enumerate().map(|(i, th)| [th, reading(r, c, th) + noise(i, 0.5e-6)]).collect();
        let mut k = KnownRadius::default();
        for p in &pts {
            k.push(p[0], p[1]);
        }
        let known = k.estimate(r, 0.0, 118f64.to_radians()).unwrap();
        let free = fit(&pts, None).unwrap().estimate(118f64.to_radians(), false);
        assert!(known.offset_std * 3.0 < free.offset_std, "known {:.3e}, free {:.3e}", known.offset_std, free.offset_std);
        assert!((known.cx() - c[0]).hypot(known.cy() - c[1]) < 3.0 * known.offset_std.max(known.direction_std * known.offset));
        // The radius's own uncertainty widens the centre along the arc's bisector (angle 0.18).
        let unsure = k.estimate(r, 0.3e-6, 118f64.to_radians()).unwrap();
        assert!(unsure.offset_std > known.offset_std);
        // A radius off by 0.3 um moves the centre about as much.
        let off = k.estimate(r + 0.3e-6, 0.0, 118f64.to_radians()).unwrap();
        let moved = (off.cx() - known.cx()).hypot(off.cy() - known.cy());
        assert!(moved > 0.2e-6 && moved < 0.6e-6, "{moved:e}");
    }

    #[test]
    fn too_few_points_or_no_arc_give_nothing() {
        let mut k = KnownRadius::default();
        assert!(k.estimate(0.06, 0.0, 0.0).is_none());
        k.push(0.3, 0.06);
        k.push(0.3, 0.06);
        k.push(f64::NAN, 0.06);
        assert_eq!(k.len(), 2);
        k.push(0.3, 0.06);
        assert!(k.estimate(0.06, 0.0, 0.0).is_none(), "three points at one angle fix no centre");
        k.reset();
        assert!(k.is_empty());
    }
}
