//! Live friction estimation from one push of the centering cycle (thesis eq. 6.3-6.15,
//! SEED-NOTES section 5): the planner's reaction model of *that* push (as it closed on the
//! part: the slide's move from contact, shaped or not, plus the speed the turning table brought
//! the part toward the pusher, [`ClosingProfile`]; or touching at a velocity, travelling past
//! contact and stopping at the slide's deceleration) is swept over mu_s, and the measured peak force and
//! free slide are inverted on the swept curves. The two are combined weighted by their
//! sensitivity to mu at the estimate, as [`super::friction_estimate`] does (eq. 6.12, 6.15):
//! w_F = |dF/dmu|, w_d = |dd/dmu| (force range / slide range over the sweep).
//!
//! [`super::friction_estimate::FrictionEstimator`] fits constant-velocity pushes (the thesis's
//! experiment); a cycle's push is a finite move whose free slide is what the part travels
//! after the pusher stops, so its curves are made here for the push actually made. That curve
//! is not monotone for long pushes (see [`invert`]): a push whose measurement does not fix mu
//! teaches nothing.
//!
//! The cycle pushes on a turning table: once the part leaves the pusher it slides on a surface
//! turning under it at the spindle's rate, so in the table frame (where the cycle measures
//! the move, as the distance between the centres before and after) Coriolis turns its
//! velocity at 2 w and the centrifugal term pulls it outward; at the cycle's 60 rpm a 50 ms
//! slide turns by 35 deg. The 1-D model's free slide is therefore re-flown in 2-D: the launch
//! speed that gives the 1-D free slide under the same friction, viscous and bias forces, then a
//! point sliding on the turning table from where the push left it ([`turning_table_slide`]).
//!
//! The cycle gives the nominal model on the slide's servo loop
//! (`ReactionParams::slide`), which follows the twin's finite pushes within a few percent
//! where the rigid pusher is off by up to 60% (docs/planning.md). The sweep costs `MU_POINTS`
//! reaction simulations (the planner's landing search costs more), once per push, in the
//! modelling task's time, never in the servo tick.

use super::friction_estimate::FrictionEstimate;
use super::reaction::{push_then_slide, FinitePush, ReactionParams, StreamedPath};
use super::{non_negative, positive, PlanningError};

/// Points of the mu sweep.
pub const MU_POINTS: usize = 17;

/// The sweep spans this factor below and above the nominal mu_s.
const SPAN: f64 = 2.5;

/// The path of a cycle's push relative to the table under the part, from contact: the speed
/// the pusher face closes on the part's material every `period` s
/// ([`super::push::closing_profile`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ClosingProfile {
    pub speeds: Vec<f64>,
    pub period: f64,
}

/// One push as the planner made it and as it was measured.
#[derive(Debug, Clone, PartialEq)]
pub struct PushObservation {
    /// Velocity at first contact, m/s.
    pub velocity: f64,
    /// Pusher travel past first contact the plan commanded, m.
    pub travel: f64,
    /// The slide's deceleration at the end of the move, m/s^2.
    pub decel: f64,
    /// Peak contact force the cycle sampled, N (None: not used).
    pub peak_force: Option<f64>,
    /// Measured part move minus `travel`, m (None: not used). Negative values (the part moved
    /// less than the pusher travelled) are read as no free slide.
    pub free_slide: Option<f64>,
    /// Spindle rate during the push, rad/s (0: a still table, the thesis's experiment).
    pub table_rate: f64,
    /// Distance of the part's centre from the spindle axis when the push began, m.
    pub offset: f64,
    /// The push as it closed on the part, if known (a cycle's push: the slide's move, shaped or
    /// not, plus the turning table's approach). None: the pusher touches at `velocity`, travels
    /// `travel` and stops at `decel` (the thesis's experiment on a still table).
    pub profile: Option<ClosingProfile>,
}

/// Integration step of the free slide on the turning table, s.
const FLIGHT_STEP: f64 = 1e-4;

/// Launch speed (m/s) at which a part sliding along a line under kinetic force `c` (N, bias
/// already taken off), viscous `kv` (N s/m) and mass `m` slides `s` m before it stops.
fn launch_speed(s: f64, c: f64, kv: f64, m: f64) -> f64 {
    let dist = |u: f64| if kv > 0.0 { m / kv * (u - c / kv * (1.0 + kv * u / c).ln()) } else { m * u * u / (2.0 * c) };
    let (mut lo, mut hi) = (0.0, 0.01);
    while dist(hi) < s && hi < 1e3 {
        hi *= 2.0;
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if dist(mid) < s {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The free slide the cycle measures after a push whose 1-D model slides `slide_1d` m on a
/// still table: the same launch flown on the table turning at `o.table_rate`, from the
/// centre's position where the push left it (`o.offset - o.travel` from the axis, along the
/// push), in the table frame: m r'' = -2 m w x r' + m w^2 r - F_k r'/|r'| - k_v r' + bias
/// (along the push). Returns the straight-line move (push travel plus flight) less `o.travel`,
/// as the cycle measures it (the distance between the centres before and after).
pub fn turning_table_slide(p: &ReactionParams, slide_1d: f64, o: &PushObservation) -> f64 {
    let w = o.table_rate;
    if slide_1d <= 0.0 || w == 0.0 {
        return slide_1d.max(0.0);
    }
    let (m, fk, kv, bias) = (p.mass, p.kinetic_force(), p.viscous, p.bias_force);
    let u0 = launch_speed(slide_1d, fk - bias, kv, m);
    // Push along -x toward the axis; the part leaves the pusher at x = offset - travel.
    let acc = |r: [f64; 2], v: [f64; 2]| -> [f64; 2] {
        let sp = (v[0] * v[0] + v[1] * v[1]).sqrt().max(1e-12);
        [2.0 * w * v[1] + w * w * r[0] - (fk * v[0] / sp + kv * v[0] + bias) / m, -2.0 * w * v[0] + w * w * r[1] - (fk * v[1] / sp + kv * v[1]) / m]
    };
    let start = [o.offset - o.travel, 0.0];
    let (mut r, mut v) = (start, [-u0, 0.0]);
    let h = FLIGHT_STEP;
    // Kinetic friction alone stops the part within u0 / (F_k / m); the limit only guards.
    let max_steps = (4.0 * u0 / ((fk - bias) / m) / h) as usize + 100;
    for _ in 0..max_steps {
        let speed = (v[0] * v[0] + v[1] * v[1]).sqrt();
        // Friction takes (F_k / m) h of speed a step: below that the part has stopped.
        if speed <= (fk / m) * h {
            break;
        }
        let add = |a: [f64; 2], k: [f64; 2], f: f64| [a[0] + f * k[0], a[1] + f * k[1]];
        let (k1r, k1v) = (v, acc(r, v));
        let (k2r, k2v) = (add(v, k1v, 0.5 * h), acc(add(r, k1r, 0.5 * h), add(v, k1v, 0.5 * h)));
        let (k3r, k3v) = (add(v, k2v, 0.5 * h), acc(add(r, k2r, 0.5 * h), add(v, k2v, 0.5 * h)));
        let (k4r, k4v) = (add(v, k3v, h), acc(add(r, k3r, h), add(v, k3v, h)));
        for i in 0..2 {
            r[i] += h / 6.0 * (k1r[i] + 2.0 * k2r[i] + 2.0 * k3r[i] + k4r[i]);
            v[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
    }
    let d = [-o.travel + (r[0] - start[0]), r[1] - start[1]];
    ((d[0] * d[0] + d[1] * d[1]).sqrt() - o.travel).max(0.0)
}

/// Peak force and free slide (final part position minus travel) the model gives for this push
/// at `mu` (mu_k / mu_s kept).
fn model(nominal: &ReactionParams, mu: f64, o: &PushObservation) -> Result<(f64, f64), PlanningError> {
    let p = nominal.with_mu_static(mu);
    let out = match &o.profile {
        Some(c) if c.speeds.len() >= 2 => {
            let path = StreamedPath::new(c.speeds[0], &c.speeds[1..], c.period);
            let top = c.speeds.iter().cloned().fold(o.velocity, f64::max);
            push_then_slide(&p, &path, (c.speeds.len() - 1) as f64 * c.period, top)?
        }
        _ => {
            let path = FinitePush { velocity: o.velocity, travel: o.travel, decel: o.decel };
            push_then_slide(&p, &path, path.end_time(), o.velocity)?
        }
    };
    let still = (out.final_position - o.travel).max(0.0);
    Ok((out.peak_force, turning_table_slide(&p, still, o)))
}

/// Crossings of one measured value farther apart than this factor make the measurement
/// ambiguous.
const AMBIGUITY: f64 = 1.3;

/// Invert a sampled curve y(mu) at `y` by linear interpolation. Returns mu and the local slope
/// dy/dmu, or None when the measurement does not fix mu.
///
/// A finite push's free slide is not monotone in mu: the pusher stops at whatever phase of
/// the stick-slip it is in, so a long push's curve wiggles and one measured value has several
/// solutions. The crossing nearest `prior` (in log mu) is taken if every crossing lies within
/// [`AMBIGUITY`] of it and the curve is monotone from the prior to it and a segment beyond
/// (the solution is on the prior's branch; a wiggle may hide crossings between the sweep's
/// points); otherwise the push says nothing about friction. Outside the sweep, the nearer
/// end's segment extrapolates under the same condition.
fn invert(mu: &[f64], ys: &[f64], y: f64, prior: f64) -> Option<(f64, f64)> {
    let n = mu.len();
    let slope = |i: usize| (ys[i + 1] - ys[i]) / (mu[i + 1] - mu[i]);
    let seg = |i: usize| -> Option<(f64, f64)> {
        let s = slope(i);
        (s.abs() > 1e-15).then(|| (mu[i] + (y - ys[i]) / s, s))
    };
    // The segment holding the prior: the solution must lie on the prior's branch.
    let ip = mu.iter().position(|&m| m > prior).map_or(n - 2, |k| k.saturating_sub(1).min(n - 2));
    // Same slope sign on every segment from the prior's to i, one more either side.
    let monotone_at = |i: usize| {
        let s = slope(i).signum();
        (i.min(ip).saturating_sub(1)..=(i.max(ip) + 1).min(n - 2)).all(|j| slope(j).signum() == s)
    };
    let far = |m: f64| (m.max(1e-12) / prior).ln().abs();
    let (mut best, mut lo, mut hi): (Option<(usize, f64, f64)>, f64, f64) = (None, f64::INFINITY, 0.0);
    for i in 0..n - 1 {
        let (a, b) = (ys[i], ys[i + 1]);
        if (a - y) * (b - y) <= 0.0 && a != b {
            if let Some((m, s)) = seg(i) {
                lo = lo.min(m);
                hi = hi.max(m);
                if best.is_none_or(|(_, bm, _)| far(m) < far(bm)) {
                    best = Some((i, m, s));
                }
            }
        }
    }
    if let Some((i, m, s)) = best {
        return (hi <= AMBIGUITY * lo && monotone_at(i)).then_some((m, s));
    }
    // Outside the swept range: extrapolate from the end whose value is nearer.
    let (y_lo, y_hi) = (ys[0], ys[n - 1]);
    let i = if (y - y_lo).abs() <= (y - y_hi).abs() { 0 } else { n - 2 };
    if monotone_at(i) {
        seg(i)
    } else {
        None
    }
}

/// Estimate mu_s from one push: each measurement inverted on the model's curve for that push,
/// combined by sensitivity. None when neither measurement carries information (the curve is
/// flat over the sweep or nothing was measured).
pub fn estimate_push(nominal: &ReactionParams, o: &PushObservation) -> Result<Option<FrictionEstimate>, PlanningError> {
    nominal.validate()?;
    positive("velocity", o.velocity)?;
    positive("travel", o.travel)?;
    positive("decel", o.decel)?;
    if let Some(f) = o.peak_force {
        non_negative("peak_force", f)?;
    }
    if let Some(d) = o.free_slide {
        super::finite("free_slide", d)?;
    }
    super::finite("table_rate", o.table_rate)?;
    non_negative("offset", o.offset)?;
    let mu0 = nominal.mu_static;
    // Below the friction at which the kinetic force no longer exceeds the probe's bias force
    // the model's part never stops: the sweep starts above it.
    let ratio = nominal.mu_kinetic / mu0;
    let floor = 1.1 * nominal.bias_force / (ratio * nominal.mass * super::G);
    let hi = mu0 * SPAN;
    let lo = (mu0 / SPAN).max(floor);
    if lo >= 0.9 * hi {
        return Ok(None);
    }
    let mut mu = [0.0; MU_POINTS];
    let mut force = [0.0; MU_POINTS];
    let mut slide = [0.0; MU_POINTS];
    for i in 0..MU_POINTS {
        // Geometric spacing: the free slide changes fastest at low friction.
        mu[i] = lo * (hi / lo).powf(i as f64 / (MU_POINTS - 1) as f64);
        let (f, d) = model(nominal, mu[i], o)?;
        force[i] = f;
        slide[i] = d;
    }
    let range = |y: &[f64]| y.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - y.iter().cloned().fold(f64::INFINITY, f64::min);
    let (force_range, slide_range) = (range(&force), range(&slide));
    let clamp = |m: f64| m.clamp(lo, 1.5 * hi);
    let from_force = match o.peak_force {
        Some(f) if force_range > 1e-9 => invert(&mu, &force, f, mu0).map(|(m, s)| (clamp(m), s.abs())),
        _ => None,
    };
    let from_slide = match o.free_slide {
        Some(d) if slide_range > 1e-9 => invert(&mu, &slide, d.max(0.0), mu0).map(|(m, s)| (clamp(m), s.abs() * force_range.max(1e-9) / slide_range)),
        _ => None,
    };
    let wf = from_force.map_or(0.0, |(_, w)| w);
    let wd = from_slide.map_or(0.0, |(_, w)| w);
    let total = wf + wd;
    if !(total > 0.0) {
        return Ok(None);
    }
    let mu_s = (wf * from_force.map_or(0.0, |(m, _)| m) + wd * from_slide.map_or(0.0, |(m, _)| m)) / total;
    Ok(Some(FrictionEstimate {
        mu_static: mu_s,
        from_force: from_force.map(|(m, _)| m),
        from_slide: from_slide.map(|(m, _)| m),
        force_weight: wf / total,
        slide_weight: wd / total,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::reaction::PusherPath;

    /// A 2 mm push at 3000 mm/min on a still table, nothing measured yet.
    fn still_push() -> PushObservation {
        PushObservation { velocity: 3000.0 / 60e3, travel: 2e-3, decel: 2.0, peak_force: None, free_slide: None, table_rate: 0.0, offset: 10e-3, profile: None }
    }

    /// The model's own push, read back: both estimators return the mu that made it.
    #[test]
    fn recovers_the_models_own_friction() {
        let nominal = ReactionParams { bias_force: 0.6, ..ReactionParams::thesis(18.9) };
        for true_mu in [0.09, 0.15, 0.21] {
            let o = still_push();
            let (f, d) = model(&nominal, true_mu, &o).unwrap();
            let e = estimate_push(&nominal, &PushObservation { peak_force: Some(f), free_slide: Some(d), ..o.clone() }).unwrap().unwrap();
            assert!((e.mu_static - true_mu).abs() < 0.05 * true_mu, "mu {true_mu}: {e:?}");
            assert!((e.force_weight + e.slide_weight - 1.0).abs() < 1e-12);
        }
    }

    /// A profile that is the plain push sampled gives the plain push's model; one that closes
    /// faster (the turning table bringing the part toward the pusher) throws the part farther,
    /// so the same measured slide reads as more friction.
    #[test]
    fn a_closing_profile_is_the_path_the_model_follows() {
        let nominal = ReactionParams { bias_force: 0.6, ..ReactionParams::thesis(18.9) };
        let o = still_push();
        let path = FinitePush { velocity: o.velocity, travel: o.travel, decel: o.decel };
        let period = 1e-4;
        let n = (path.end_time() / period).ceil() as usize;
        let speeds: Vec<f64> = (0..=n).map(|k| path.at(k as f64 * period).1).chain([0.0]).collect();
        let sampled = PushObservation { profile: Some(ClosingProfile { speeds: speeds.clone(), period }), ..o.clone() };
        let (_, plain) = model(&nominal, 0.15, &o).unwrap();
        let (_, along) = model(&nominal, 0.15, &sampled).unwrap();
        assert!((along / plain - 1.0).abs() < 0.01, "{along} vs {plain}");
        let faster = PushObservation { profile: Some(ClosingProfile { speeds: speeds.iter().map(|v| v * 1.3).collect(), period }), ..o.clone() };
        let (_, thrown) = model(&nominal, 0.15, &faster).unwrap();
        assert!(thrown > 1.2 * plain, "{thrown} vs {plain}");
        let e = estimate_push(&nominal, &PushObservation { free_slide: Some(thrown), ..o.clone() }).unwrap().unwrap();
        assert!(e.mu_static < 0.15 * 0.9, "the plain model reads the thrown part as slippery: {e:?}");
        let e = estimate_push(&nominal, &PushObservation { free_slide: Some(thrown), ..faster }).unwrap().unwrap();
        assert!((e.mu_static / 0.15 - 1.0).abs() < 0.05, "{e:?}");
    }

    #[test]
    fn nothing_measured_is_no_estimate() {
        let nominal = ReactionParams::thesis(0.77);
        let o = PushObservation { velocity: 0.02, travel: 1e-3, decel: 2.0, peak_force: None, free_slide: None, table_rate: 0.0, offset: 1e-3, profile: None };
        assert_eq!(estimate_push(&nominal, &o).unwrap(), None);
        let bad = PushObservation { peak_force: Some(f64::NAN), ..o.clone() };
        assert!(estimate_push(&nominal, &bad).is_err());
    }

    /// A curve with two branches: a value met only on the far branch says nothing; one met on
    /// the prior's branch inverts there.
    #[test]
    fn a_measurement_off_the_priors_branch_is_no_estimate() {
        let mu = [0.06, 0.08, 0.10, 0.12, 0.14, 0.16, 0.18, 0.20];
        // Falls to a minimum at 0.10, rises after it (a long push's stick-slip phase).
        let ys = [1.5, 1.2, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5];
        let (m, _) = invert(&mu, &ys, 2.25, 0.15).unwrap();
        assert!((m - 0.15).abs() < 1e-12, "{m}");
        // 1.3 is met on both branches (0.073 and 0.112): ambiguous.
        assert_eq!(invert(&mu, &ys, 1.3, 0.15), None);
        // 1.1 is met near the minimum only, but the curve is not monotone from there to the
        // prior: the sweep may have missed crossings.
        assert_eq!(invert(&mu, &ys, 1.1, 0.15), None);
        // Monotone everywhere: inverted.
        let mono = [4.0, 3.5, 3.0, 2.5, 2.0, 1.5, 1.0, 0.5];
        let (m, s) = invert(&mu, &mono, 2.25, 0.15).unwrap();
        assert!((m - 0.13).abs() < 1e-12 && s < 0.0);
    }

    /// The 2-D flight on a barely turning table gives back the 1-D slide it was launched for
    /// (launch-speed inversion and integrator agree); at 60 rpm the Coriolis turn of a 2 mm
    /// slide through the axis shortens the straight-line move.
    #[test]
    fn turning_table_flight() {
        let p = ReactionParams { bias_force: 0.686, ..ReactionParams::thesis(18.9) };
        let o =
            PushObservation { velocity: 0.05, travel: 5e-3, decel: 2.56, peak_force: None, free_slide: None, table_rate: 1e-6, offset: 5e-3, profile: None };
        let d = turning_table_slide(&p, 2e-3, &o);
        assert!((d - 2e-3).abs() < 2e-6, "{d}");
        assert_eq!(turning_table_slide(&p, 2e-3, &PushObservation { table_rate: 0.0, ..o.clone() }), 2e-3);
        let fast = turning_table_slide(&p, 2e-3, &PushObservation { table_rate: std::f64::consts::TAU, ..o.clone() });
        assert!(fast < 2e-3 && fast > 1e-3, "{fast}");
    }
}
