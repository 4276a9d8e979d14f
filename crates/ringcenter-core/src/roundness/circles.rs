//! ISO 12181 reference circles of a profile (formerly ISO 4291 / ISO 6318; SEED-NOTES
//! section 6, thesis ch. 6 "Roundness Estimation"): minimum zone (MZC), minimum circumscribed
//! (MCC) and maximum inscribed (MIC), solved exactly, and the least-squares circle (LSC).
//!
//! Each is a sequence of small linear programs on the linearised radial model: about a centre
//! c the distance of point i from c + d is rho_i - u_i . d + O(|d|^2 / rho) (u_i the unit
//! vector from c to the point), which makes each circle a three- or four-unknown LP whose
//! optimal basis is the set of contact points. The first LP about a centre near the axis is
//! the limacon evaluation a roundness instrument makes; re-linearising about the new centre
//! until the step vanishes gives the exact geometric circle (at a fixed point the LP's
//! optimality conditions are the exact problem's first-order conditions; for the MCC, a convex
//! problem, that is the global optimum, for MZC and MIC the optimum nearest the start).
//! The least-squares circle (LSC) is the geometric fit of `geometry::circle`.

use super::error::RoundnessError;
use super::lp::{self, LpError};

/// Which side of the reference a contact point touches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// On the outer circle (a peak).
    Outer,
    /// On the inner circle (a valley).
    Inner,
}

/// A point that holds a reference circle in place: its index in the points given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Contact {
    pub index: usize,
    pub side: Side,
}

/// A reference circle: centre and radius in the points' units (for the minimum zone, the mean
/// of its two concentric circles), and the contact points that determine it (none for the
/// least-squares circle, which every point determines).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ReferenceCircle {
    pub centre: [f64; 2],
    pub radius: f64,
    pub contacts: Vec<Contact>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Mzc,
    Mcc,
    Mic,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Mzc => "minimum zone circle",
            Kind::Mcc => "minimum circumscribed circle",
            Kind::Mic => "maximum inscribed circle",
        }
    }

    /// The exact objective at a centre, to be minimised.
    fn objective(self, points: &[[f64; 2]], c: [f64; 2]) -> f64 {
        let (lo, hi) = radius_range(points, c);
        match self {
            Kind::Mzc => hi - lo,
            Kind::Mcc => hi,
            Kind::Mic => -lo,
        }
    }
}

/// The least-squares circle: the geometric fit minimising sum (|p_i - c| - R)^2 (the circle
/// the NIST reference fits certify), from `geometry::circle`.
pub fn least_squares(points: &[[f64; 2]]) -> Result<ReferenceCircle, RoundnessError> {
    use crate::geometry::circle::{geometric, FitError};
    let method = "least-squares circle";
    let c = geometric(points).map_err(|e| match e {
        FitError::TooFewPoints { got, need } => RoundnessError::TooFewPoints { got, need },
        FitError::NonFinite { index, x, y } => {
            RoundnessError::NonFinite { index, what: if x.is_finite() { "y" } else { "x" }, value: if x.is_finite() { y } else { x } }
        }
        FitError::BadWeight { .. } | FitError::Degenerate { .. } => RoundnessError::Degenerate { method, reason: "no circle fits the points" },
        FitError::NoConvergence { iterations, .. } => RoundnessError::NoConvergence { method, iterations },
    })?;
    Ok(ReferenceCircle { centre: [c.cx, c.cy], radius: c.r, contacts: Vec::new() })
}

/// The minimum zone circle: the centre of the two concentric circles of least radial
/// separation that hold all points; `start` is a centre estimate (the LSC centre serves).
pub fn minimum_zone(points: &[[f64; 2]], start: [f64; 2]) -> Result<ReferenceCircle, RoundnessError> {
    sequential(points, start, Kind::Mzc)
}

/// The smallest circle that contains all points.
pub fn minimum_circumscribed(points: &[[f64; 2]], start: [f64; 2]) -> Result<ReferenceCircle, RoundnessError> {
    sequential(points, start, Kind::Mcc)
}

/// The largest circle, centred among the points, that has no point inside it.
pub fn maximum_inscribed(points: &[[f64; 2]], start: [f64; 2]) -> Result<ReferenceCircle, RoundnessError> {
    sequential(points, start, Kind::Mic)
}

/// Smallest and largest distance of the points from `c`.
pub fn radius_range(points: &[[f64; 2]], c: [f64; 2]) -> (f64, f64) {
    points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
        let r = (p[0] - c[0]).hypot(p[1] - c[1]);
        (lo.min(r), hi.max(r))
    })
}

const MAX_OUTER: usize = 60;

fn sequential(points: &[[f64; 2]], start: [f64; 2], kind: Kind) -> Result<ReferenceCircle, RoundnessError> {
    let n = points.len();
    if n < 4 {
        return Err(RoundnessError::TooFewPoints { got: n, need: 4 });
    }
    for (index, p) in points.iter().enumerate() {
        for (v, what) in [(p[0], "x"), (p[1], "y")] {
            if !v.is_finite() {
                return Err(RoundnessError::NonFinite { index, what, value: v });
            }
        }
    }
    if !(start[0].is_finite() && start[1].is_finite()) {
        return Err(RoundnessError::BadOption { what: "start centre", value: start[0] + start[1], why: "must be finite" });
    }
    let mut c = start;
    let mut rho = vec![0.0; n];
    let mut u = vec![[0.0; 2]; n];
    for _ in 0..MAX_OUTER {
        let mut mean = 0.0;
        for i in 0..n {
            let (dx, dy) = (points[i][0] - c[0], points[i][1] - c[1]);
            let r = dx.hypot(dy);
            if r == 0.0 {
                return Err(RoundnessError::Degenerate { method: kind.name(), reason: "a point lies at the centre" });
            }
            rho[i] = r;
            u[i] = [dx / r, dy / r];
            mean += r;
        }
        mean /= n as f64;
        // Scale the LP to O(1) numbers so its tolerances mean the same for any part size.
        let spread = rho.iter().fold(0.0f64, |s, r| s.max((r - mean).abs())).max(mean * 1e-14);
        let q = |i: usize| (rho[i] - mean) / spread;
        let (step, lp_contacts) = match kind {
            Kind::Mcc | Kind::Mic => {
                let s = if kind == Kind::Mcc { 1.0 } else { -1.0 };
                let rows: Vec<[f64; 3]> = (0..n).map(|i| [s * u[i][0], s * u[i][1], s]).collect();
                let rhs: Vec<f64> = (0..n).map(|i| s * q(i)).collect();
                let mut seed = seed_rows(&rho, &u, kind == Kind::Mcc, 0);
                let sol = lp::solve_by_generation(&rows, &rhs, [0.0, 0.0, s], &mut seed).map_err(|e| lp_error(e, kind))?;
                let side = if kind == Kind::Mcc { Side::Outer } else { Side::Inner };
                let cs = contacts_of(&sol.active, &sol.weight, |k| Contact { index: k, side });
                ([sol.x[0] * spread, sol.x[1] * spread], cs)
            }
            Kind::Mzc => {
                let mut rows: Vec<[f64; 4]> = Vec::with_capacity(2 * n);
                let mut rhs = Vec::with_capacity(2 * n);
                for i in 0..n {
                    rows.push([u[i][0], u[i][1], 1.0, 1.0]);
                    rhs.push(q(i));
                }
                for i in 0..n {
                    rows.push([-u[i][0], -u[i][1], -1.0, 1.0]);
                    rhs.push(-q(i));
                }
                let mut seed = seed_rows(&rho, &u, true, 0);
                seed.extend(seed_rows(&rho, &u, false, n));
                let sol = lp::solve_by_generation(&rows, &rhs, [0.0, 0.0, 0.0, 1.0], &mut seed).map_err(|e| lp_error(e, kind))?;
                let cs = contacts_of(&sol.active, &sol.weight, |k| {
                    if k < n {
                        Contact { index: k, side: Side::Outer }
                    } else {
                        Contact { index: k - n, side: Side::Inner }
                    }
                });
                ([sol.x[0] * spread, sol.x[1] * spread], cs)
            }
        };
        let contacts = lp_contacts;
        let len = step[0].hypot(step[1]);
        if len <= 1e-13 * mean {
            return Ok(finish(points, c, kind, contacts));
        }
        // The linearised step can overshoot when the start is far off; halve it until the
        // exact objective does not rise.
        let f0 = kind.objective(points, c);
        let mut t = 1.0;
        let mut next = [c[0] + step[0], c[1] + step[1]];
        while kind.objective(points, next) > f0 && t > 1e-6 {
            t *= 0.5;
            next = [c[0] + t * step[0], c[1] + t * step[1]];
        }
        let f1 = kind.objective(points, next);
        // No gain beyond rounding: the centre is optimal. This also ends the case of a flat
        // optimum (an oval's MCC and MIC can slide across the major axis at no first-order
        // cost), where successive LPs pick different vertices of the flat set while the exact
        // objective changes only at second order, |d|^2 / (2 rho).
        if f0 - f1 <= 1e-12 * spread {
            let best = if f1 < f0 { next } else { c };
            return Ok(finish(points, best, kind, contacts));
        }
        c = next;
    }
    Err(RoundnessError::NoConvergence { method: kind.name(), iterations: MAX_OUTER })
}

/// Rows to start constraint generation from: in each of eight sectors around the centre the
/// farthest point (`outer`) or the nearest (inner), so the first small LP is bounded, and the
/// eight most extreme points overall. `offset` is where this family's rows start.
fn seed_rows(rho: &[f64], u: &[[f64; 2]], outer: bool, offset: usize) -> Vec<usize> {
    const SECTORS: usize = 8;
    let key = |i: usize| if outer { rho[i] } else { -rho[i] };
    let mut best: [Option<usize>; SECTORS] = [None; SECTORS];
    for i in 0..rho.len() {
        let a = u[i][1].atan2(u[i][0]).rem_euclid(2.0 * std::f64::consts::PI);
        let s = ((a / (2.0 * std::f64::consts::PI) * SECTORS as f64) as usize).min(SECTORS - 1);
        if best[s].is_none_or(|b| key(i) > key(b)) {
            best[s] = Some(i);
        }
    }
    let mut order: Vec<usize> = (0..rho.len()).collect();
    let top = SECTORS.min(order.len() - 1);
    order.select_nth_unstable_by(top, |&a, &b| key(b).total_cmp(&key(a)));
    order.truncate(top);
    order.extend(best.iter().flatten());
    order.iter().map(|i| i + offset).collect()
}

fn finish(points: &[[f64; 2]], c: [f64; 2], kind: Kind, contacts: Vec<Contact>) -> ReferenceCircle {
    let (lo, hi) = radius_range(points, c);
    let radius = match kind {
        Kind::Mzc => 0.5 * (lo + hi),
        Kind::Mcc => hi,
        Kind::Mic => lo,
    };
    ReferenceCircle { centre: c, radius, contacts }
}

fn contacts_of<const D: usize>(active: &[usize; D], weight: &[f64; D], f: impl Fn(usize) -> Contact) -> Vec<Contact> {
    let mut cs: Vec<Contact> = (0..D).filter(|&j| active[j] != usize::MAX && weight[j] > 1e-12).map(|j| f(active[j])).collect();
    cs.sort_by_key(|c| c.index);
    cs
}

fn lp_error(e: LpError, kind: Kind) -> RoundnessError {
    match e {
        LpError::Infeasible | LpError::Unbounded => RoundnessError::Degenerate { method: kind.name(), reason: "the points do not surround the centre" },
        LpError::Iterations(iterations) => RoundnessError::NoConvergence { method: kind.name(), iterations },
    }
}
