//! The length probe: a spring-loaded plunger on the slide whose roller tip rides on the part
//! (thesis ch. 3). Its tip sits on the probe line, world y = line offset; it reads the exact
//! intersection of that line with the part's outline (form and roughness), plus the roller's
//! runout at the roller's own rotation frequency, Gaussian noise and quantization. Its
//! gauging force rises linearly from zero at full extension to `max_force` fully pushed in,
//! and acts on the part. A pneumatic lift-off can hold the plunger back from the part.
//!
//! Bridging (issue 7 item 4; SEED-NOTES section 6): the tip is a roller of radius R_tip
//! (3.75 mm), so it rests on the outline's upper envelope, not on the point where the probe
//! line meets it. Its centre sits on the probe line at the largest x at which the circle of
//! radius R_tip touches the outline: x_c = max over |s - e| <= R_tip of
//! x_sharp(s) + sqrt(R_tip^2 - (s - e)^2), x_sharp(s) the exact intersection of the line at
//! world y = s; the reading is x_c - R_tip. Valleys narrower than the roller (curvature above
//! 1 / R_tip) are bridged; gentler form is followed. With `bridging` off the tip is a sharp
//! stylus on the probe line.

use crate::outline::Outline;
use crate::params::ProbeParams;

/// Plunger geometry for a slide position and part pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProbeContact {
    /// World x of the surface on the probe line, m (None: the line misses the part, or the
    /// plunger is provably over its range and the surface was not looked for).
    pub surface_x: Option<f64>,
    /// Plunger extension beyond bottomed-out, m, clamped to [0, stroke].
    pub extension: f64,
    pub touching: bool,
    pub over_range: bool,
    pub bottomed_out: bool,
}

/// World x of the surface on the probe line for a part centred at `centre` (table frame)
/// at table angle `theta`.
pub fn surface_x(outline: &Outline, p: &ProbeParams, centre: [f64; 2], theta: f64, rough: bool) -> Option<f64> {
    let (c, s) = (theta.cos(), theta.sin());
    // The probe line's origin (0, e) and direction +x of the world, in the table frame.
    let e = p.line_offset;
    let origin = [-e * s - centre[0], e * c - centre[1]];
    let dir = [c, s];
    outline.exit_distance(origin, dir, rough)
}

/// Sharp intersection of the line at world y = `y` with the outline, world x.
fn line_x(outline: &Outline, y: f64, centre: [f64; 2], c: f64, s: f64, rough: bool) -> Option<f64> {
    outline.exit_distance([-y * s - centre[0], y * c - centre[1]], [c, s], rough)
}

/// World x of the roller tip's lowest point (its centre less R_tip) resting on the outline,
/// found on a grid an eighth of the outline's finest wavelength apart (at least 8, at most
/// 1024 points) over the part of the roller's width where the peak can lie and refined by golden-section search around the best
/// grid point: exact to the round-off of the intersection for any outline whose envelope has
/// one maximum per grid cell, no allocation.
pub fn roller_surface_x(outline: &Outline, p: &ProbeParams, centre: [f64; 2], theta: f64, rough: bool) -> Option<f64> {
    let (s, c) = theta.sin_cos();
    let (e, rho) = (p.line_offset, p.roller_radius);
    let g = |y: f64| -> f64 {
        let dy = y - e;
        match line_x(outline, y, centre, c, s, rough) {
            Some(x) => x + (rho * rho - dy * dy).max(0.0).sqrt(),
            None => f64::NEG_INFINITY,
        }
    };
    // Where to look: on the nominal circle (radius R, centre at world y = y_c) the roller
    // touches on the line joining the centres, y0 = y_c + (e - y_c) R / (R + R_tip), and the
    // envelope falls away from there with curvature above 1 / R_tip; a deviation D from the
    // circle can move the peak at most to where that parabola has fallen by 2 D,
    // |y - y0| <= 2 sqrt(D R_tip) (searched with half as much again for margin).
    let y_centre = -s * centre[0] + c * centre[1];
    let r = outline.nominal_radius();
    let y0 = (y_centre + (e - y_centre) * r / (r + rho)).clamp(e - rho, e + rho);
    let reach = 3.0 * (outline.deviation_bound(rough) * rho).sqrt() + 1e-6;
    let (lo, hi) = ((y0 - reach).max(e - rho), (y0 + reach).min(e + rho));
    let cells = ((hi - lo) / (outline.finest_wavelength(rough) / 8.0)).ceil();
    let n = if cells.is_finite() { (cells as usize).clamp(8, 1024) } else { 8 };
    let h = (hi - lo) / n as f64;
    // The grid's best point (the first of equals), found without evaluating the points that
    // provably cannot beat the best so far: no outline point lies beyond `radius_bound` from
    // the centre, so the sharp intersection at world y is at most the exit of that circle,
    // x_centre + sqrt(R_max^2 - (y - y_centre)^2), and g at most that plus the roller's
    // height there (1 nm of margin for the round-off of the intersection). Starting at the
    // grid point nearest y0 finds a good best at once.
    let x_centre = c * centre[0] + s * centre[1];
    let r_max = outline.radius_bound();
    let bound = |y: f64| -> f64 {
        let (dc, dy) = (y - y_centre, y - e);
        x_centre + (r_max * r_max - dc * dc).max(0.0).sqrt() + (rho * rho - dy * dy).max(0.0).sqrt() + 1e-9
    };
    let first = (((y0 - lo) / h).round().max(0.0) as usize).min(n);
    let (mut best, mut best_i) = (f64::NEG_INFINITY, first);
    for i in std::iter::once(first).chain((0..=n).filter(|&i| i != first)) {
        let y = lo + i as f64 * h;
        if bound(y) < best {
            continue;
        }
        let v = g(y);
        if v > best || (v == best && i < best_i) {
            best = v;
            best_i = i;
        }
    }
    if best == f64::NEG_INFINITY {
        return None;
    }
    let best_y = lo + best_i as f64 * h;
    let (mut a, mut b) = ((best_y - h).max(lo), (best_y + h).min(hi));
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    let (mut y1, mut y2) = (b - INV_PHI * (b - a), a + INV_PHI * (b - a));
    let (mut g1, mut g2) = (g(y1), g(y2));
    for _ in 0..60 {
        if b - a < 1e-12 {
            break;
        }
        if g1 > g2 {
            b = y2;
            (y2, g2) = (y1, g1);
            y1 = b - INV_PHI * (b - a);
            g1 = g(y1);
        } else {
            a = y1;
            (y1, g1) = (y2, g2);
            y2 = a + INV_PHI * (b - a);
            g2 = g(y2);
        }
    }
    Some(best.max(g1).max(g2) - rho)
}

/// The plunger against the part, for a slide (pusher face) at world x = `slide`: the roller's
/// envelope when the probe bridges, else the sharp intersection.
pub fn contact(outline: &Outline, p: &ProbeParams, slide: f64, centre: [f64; 2], theta: f64, rough: bool) -> ProbeContact {
    if beyond_stroke(outline, p, slide, centre, theta) {
        return contact_at(p, slide, None);
    }
    let sx = if p.bridging { roller_surface_x(outline, p, centre, theta, rough) } else { surface_x(outline, p, centre, theta, rough) };
    contact_at(p, slide, sx)
}

/// The plunger is over its range whatever the outline does: even the outline's furthest
/// possible point toward the slide (`radius_bound` beyond the centre's world x; the tip, sharp
/// or roller, reads no further out than that) leaves it fully extended, with 1 nm of margin
/// for round-off. The slide's approach and retract then cost no intersection.
fn beyond_stroke(outline: &Outline, p: &ProbeParams, slide: f64, centre: [f64; 2], theta: f64) -> bool {
    let (s, c) = theta.sin_cos();
    let reach = c * centre[0] + s * centre[1] + outline.radius_bound();
    slide - reach + p.face_extension >= p.stroke + 1e-9
}

/// The plunger against the sharp intersection: for the gauging force, which moves by
/// 0.7 N / 25 mm = 28 mN/mm of extension, so the roller's envelope (at most tens of um away
/// for an off-centre part) changes it by under 2 mN, and the servo-rate update stays cheap.
pub fn sharp_contact(outline: &Outline, p: &ProbeParams, slide: f64, centre: [f64; 2], theta: f64) -> ProbeContact {
    if beyond_stroke(outline, p, slide, centre, theta) {
        return contact_at(p, slide, None);
    }
    contact_at(p, slide, surface_x(outline, p, centre, theta, false))
}

fn contact_at(p: &ProbeParams, slide: f64, sx: Option<f64>) -> ProbeContact {
    // The tip is flush with the pusher face at extension `face_extension`; it reaches out
    // toward the axis as the plunger extends.
    let raw = match sx {
        Some(x) => slide - x + p.face_extension,
        None => f64::INFINITY,
    };
    let over_range = raw >= p.stroke;
    let bottomed_out = raw <= 0.0;
    ProbeContact { surface_x: sx, extension: raw.clamp(0.0, p.stroke), touching: !over_range, over_range, bottomed_out }
}

impl ProbeContact {
    /// The plunger held by the lift-off to at most `limit` of extension, m: a surface further
    /// out than that is not touched (no reading of it, no force on it).
    pub fn lifted_to(self, limit: f64) -> ProbeContact {
        if self.extension <= limit {
            return self;
        }
        ProbeContact { extension: self.extension.min(limit), touching: false, over_range: false, ..self }
    }
}

/// Gauging force magnitude, N: zero at full extension, `max_force` fully pushed in.
pub fn gauging_force(p: &ProbeParams, c: &ProbeContact) -> f64 {
    if c.touching {
        p.max_force * (p.stroke - c.extension) / p.stroke
    } else {
        0.0
    }
}
