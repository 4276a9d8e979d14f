//! Push distance, lead angle and the timing of the push move (thesis eq. 5.1-5.17, Fig 5.1-5.3;
//! SEED-NOTES section 4).
//!
//! The pusher sits on the probe line at world +x. A push starts when the part's centre, turning
//! with the table, is the lead angle alpha_L ahead of the line, so that it reaches the line as
//! the move ends: alpha_L = w t7 (eq. 5.17), w the table's angular rate and t7 the move time.
//! The move (Fig 5.3) is a rapid trapezoidal jump-in to a safety gap short of the part, a pause,
//! and a controlled trapezoid at the push velocity to the final position. The push distance
//! (eq. 5.6) d_push = d_gap + d cos alpha_L - R + sqrt(R^2 - d^2 sin^2 alpha_L) depends on the
//! lead angle, and the move time on the push distance: the two are iterated to a fixed point.
//!
//! Frame (project convention): theta is the table angle of the probe line; a centre at table
//! direction phi lies at world angle psi = phi - theta, which falls at the rate w = dtheta/dt.
//! The push starts at theta_start = phi - alpha_L. Distances along the push (toward the
//! spindle axis, world -x) are positive here; world positions of the pusher face decrease.

use super::{finite, non_negative, positive, PlanningError};
use crate::motion::Trapezoid;
use serde::Serialize;
use std::f64::consts::TAU;

/// The slide's move parameters for a push (thesis Fig 5.3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct MoveParams {
    /// Plateau speed of the rapid jump-in, m/s (thesis: 5000 mm/min).
    pub rapid_velocity: f64,
    /// Acceleration of both trapezoids, m/s^2 (thesis: 2560 mm/s^2).
    pub accel: f64,
    /// Pause between jump-in and controlled move, s (thesis: 50 ms).
    pub pause: f64,
    /// Gap left before the part's nearest possible surface at the end of the jump-in, m
    /// (thesis: 500 um).
    pub safety_gap: f64,
    /// Where in the part's motion the lead angle aims, as a fraction of the contact travel
    /// back from the move's end (thesis: 0, the end of the move). A slow push carries the
    /// part along its last d - shortening of travel while the table turns, so the part's
    /// move points where the table was in the middle of it (0.5).
    pub aim_fraction: f64,
}

impl MoveParams {
    pub const THESIS: MoveParams = MoveParams { rapid_velocity: 5.0 / 60.0, accel: 2.56, pause: 0.05, safety_gap: 500e-6, aim_fraction: 0.0 };

    fn validate(&self) -> Result<(), PlanningError> {
        positive("rapid_velocity", self.rapid_velocity)?;
        positive("accel", self.accel)?;
        non_negative("pause", self.pause)?;
        non_negative("safety_gap", self.safety_gap)?;
        let f = non_negative("aim_fraction", self.aim_fraction)?;
        if f > 1.0 {
            return Err(PlanningError::OutOfRange { name: "aim_fraction", value: f, min: 0.0, max: 1.0 });
        }
        Ok(())
    }
}

/// What the planner knows when it plans a push.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PushRequest {
    /// Model offset d_ampl, m.
    pub offset: f64,
    /// Model direction phi of the centre in the table frame, rad.
    pub direction: f64,
    /// Model radius R, m.
    pub radius: f64,
    /// d_gap: the probe tip's lead over the pusher face (probe reading minus the reading
    /// collapsed to the face, eq. 5.2), m.
    pub gap: f64,
    /// Table angular rate dtheta/dt, rad/s (either sign).
    pub theta_rate: f64,
    /// Controlled (push) velocity, m/s.
    pub push_velocity: f64,
    /// Slide velocity along the push when the push starts (following), m/s.
    pub start_velocity: f64,
    /// How far short of the geometric target the pusher should stop, m: free-slide
    /// compensation, the rest of a split move, minus the adaptation offset P (may be < 0).
    pub shortening: f64,
    /// Extra time between the move's end and the part's arrival on the line, s: the lag of a
    /// shaped velocity profile (the bandstop's DC group delay), absorbed in the lead angle.
    pub extra_lag: f64,
    /// How far the part is expected to slide on by itself once the pusher stops, m (the
    /// compensation's shortening; 0 without it): that motion, too, happens while the table
    /// turns, so the aim moves toward it.
    pub free_slide: f64,
    /// Added to the lead angle, rad (its sign): the turn by which the planar model of the part
    /// on the turning table ([`super::table_slide`]) corrects the aim; 0 for the lead alone.
    pub aim_offset: f64,
}

/// A planned push: what the cycle commands and logs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PushPlan {
    /// Lead angle alpha_L, rad (signed like `theta_rate`).
    pub lead_angle: f64,
    /// Table angle at which to start the move, rad, in [0, 2 pi).
    pub theta_start: f64,
    /// Geometric push distance d_push of eq. 5.6, m.
    pub push_distance: f64,
    /// Distance the slide travels: push_distance - shortening, m.
    pub commanded_distance: f64,
    pub rough_distance: f64,
    pub fine_distance: f64,
    /// World x of the pusher face at the start, at the end of the jump-in, and at the end, m
    /// (the start is the model's surface plus the gap; the cycle may re-base on the encoder).
    pub start_position: f64,
    pub jump_in_target: f64,
    pub final_target: f64,
    pub rapid_velocity: f64,
    pub push_velocity: f64,
    pub accel: f64,
    /// Durations: jump-in, pause, controlled move, s; `total` is t7 of eq. 5.16.
    pub rough_time: f64,
    pub pause_time: f64,
    pub fine_time: f64,
    pub total_time: f64,
    /// t7 + extra lag, less the aim back into the contact: the time alpha_L leads by, s.
    pub aim_time: f64,
    /// Time from the start when the pusher is expected to touch the part, s, and the slide
    /// speed then, m/s; `None` if the planned move ends before it reaches the part.
    pub contact_time: Option<f64>,
    pub contact_velocity: Option<f64>,
    /// The speed the pusher face and the part's surface close at when they touch, m/s: the
    /// slide speed plus the speed the turning table brings the part's material toward the
    /// face. The lead starts the push before the centre reaches the probe line, so at contact
    /// an eccentric part is still coming toward the pusher: at 60 rpm and 10 mm off the axis,
    /// 30 deg before the line, by 33 mm/s, against an 81 mm/s push. The impact, and what the
    /// part does after it, follow this speed, not the slide's.
    pub contact_closing_velocity: Option<f64>,
    pub iterations: usize,
}

/// The surface of the model circle on the probe line, world x, when the centre is at world
/// angle psi: d cos psi + sqrt(R^2 - d^2 sin^2 psi) (eq. 3.1).
pub fn surface_on_line(offset: f64, radius: f64, psi: f64) -> f64 {
    let s = offset * psi.sin();
    offset * psi.cos() + (radius * radius - s * s).max(0.0).sqrt()
}

/// Geometric push distance, eq. 5.6: d_gap + d cos alpha - R + sqrt(R^2 - d^2 sin^2 alpha).
pub fn push_distance(gap: f64, offset: f64, radius: f64, lead_angle: f64) -> f64 {
    gap + surface_on_line(offset, radius, lead_angle) - radius
}

/// Lead correction d_lead of eq. 5.5: d (1 - cos alpha) + R [1 - cos(asin(d sin alpha / R))].
pub fn lead_distance(offset: f64, radius: f64, lead_angle: f64) -> f64 {
    offset * (1.0 - lead_angle.cos()) + radius * (1.0 - (offset * lead_angle.sin() / radius).asin().cos())
}

/// The speed (m/s) at which the turning table brings a part's material toward the pusher face
/// at the probe line, with the centre at world angle `psi`. The part, stuck to the table,
/// turns rigidly about the axis, so its material at the contact moves along the contact
/// normal (centre -> contact point on the line) as its centre does: with c = d (cos psi,
/// sin psi) and dpsi/dt = -w, c' . n = d w sin(psi) x_s / R.
pub fn table_approach(offset: f64, radius: f64, theta_rate: f64, psi: f64) -> f64 {
    offset * theta_rate * psi.sin() * surface_on_line(offset, radius, psi) / radius
}

/// The speed the pusher face closes on the part's material, every `period` s from contact
/// until the pusher stops (then 0): the slide's speed toward the part plus
/// [`table_approach`] at each instant. `pusher` is the slide's speed toward the part every
/// `period` from the start of the controlled move (a shaped stream); `None` takes the plan's
/// own trapezoid. Contact is where the slide has covered the plan's approach (its travel to
/// the planned contact). Empty if the plan never reaches the part. This is the path, relative
/// to the table under the part, that the friction estimate's model of the push follows.
pub fn closing_profile(plan: &PushPlan, offset: f64, radius: f64, theta_rate: f64, pusher: Option<&[f64]>, period: f64) -> Vec<f64> {
    let Some(t_contact) = plan.contact_time else { return Vec::new() };
    let fine_start = plan.rough_time + plan.pause_time;
    let fine = Trapezoid::new(0.0, 0.0, plan.fine_distance, plan.push_velocity, plan.accel);
    let approach = fine.sample(t_contact - fine_start).0;
    let own: Vec<f64>;
    let speeds = match pusher {
        Some(p) => p,
        None => {
            let n = (fine.duration() / period).ceil() as usize + 1;
            own = (0..=n).map(|k| fine.sample(k as f64 * period).1).collect();
            &own
        }
    };
    let mut travelled = 0.0;
    let mut first = 0;
    while first + 1 < speeds.len() && travelled < approach {
        travelled += 0.5 * period * (speeds[first] + speeds[first + 1]);
        first += 1;
    }
    // Up to the pusher's last moving sample (a shaped stream may dip below zero on the way).
    let end = speeds.iter().rposition(|&v| v != 0.0).map_or(first, |k| (k + 1).max(first));
    let mut out: Vec<f64> =
        (first..end).map(|k| speeds[k] + table_approach(offset, radius, theta_rate, plan.lead_angle - theta_rate * (fine_start + k as f64 * period))).collect();
    out.push(0.0);
    out
}

/// Plan one push: iterate push distance and lead angle to a fixed point.
pub fn plan_push(req: &PushRequest, mv: &MoveParams) -> Result<PushPlan, PlanningError> {
    mv.validate()?;
    let d = non_negative("offset", req.offset)?;
    let r = positive("radius", req.radius)?;
    finite("direction", req.direction)?;
    finite("gap", req.gap)?;
    let w = finite("theta_rate", req.theta_rate)?;
    let v = positive("push_velocity", req.push_velocity)?;
    let v0 = finite("start_velocity", req.start_velocity)?;
    let shortening = finite("shortening", req.shortening)?;
    let lag = non_negative("extra_lag", req.extra_lag)?;
    let aim_offset = finite("aim_offset", req.aim_offset)?;
    // eq. 5.7-5.8: R > d guarantees R > d sin alpha for any lead.
    if d >= r {
        return Err(PlanningError::NoPart { offset: d, radius: r });
    }

    // The nearest the part's surface comes to the slide during the move is at psi = 0: d + R.
    // The jump-in stops the safety gap short of it; the controlled move does the rest.
    let x_end = r + shortening;
    let fine_nominal = (d + r + mv.safety_gap) - x_end;
    let timing = |alpha: f64| {
        let dp = push_distance(req.gap, d, r, alpha);
        let cmd = dp - shortening;
        let (rough, fine) = if cmd - fine_nominal > 0.0 { (cmd - fine_nominal, fine_nominal) } else { (0.0, cmd) };
        // The jump-in always ends at rest and the pause always follows, even when there is no
        // room for a rapid approach (rough = 0: the slide just stops from the following
        // velocity): the move time is then continuous in alpha, so the fixed point exists.
        let t_rough = Trapezoid::new(0.0, v0, rough, mv.rapid_velocity, mv.accel).duration();
        let t_pause = mv.pause;
        let t_fine = Trapezoid::new(0.0, 0.0, fine, v, mv.accel).duration();
        (dp, cmd, rough, fine, t_rough, t_pause, t_fine)
    };

    // The part is in contact over the last d - shortening of the pusher's travel (when the
    // centre is on the line at the end) and then slides on by `free_slide`, decelerating
    // uniformly from v (its displacement's centre of time 2 s / 3v after the pusher stops).
    // The part's net move points where the table was at the displacement-weighted mean time
    // of the whole motion: aim `aim_fraction` of the contact time back from the end for the
    // contact part, forward by the free slide's share, never before the move starts.
    let contact_travel = (d - shortening).max(0.0);
    let free_slide = non_negative("free_slide", req.free_slide)?;
    let back = if contact_travel + free_slide > 0.0 {
        let contact = contact_travel * mv.aim_fraction * contact_travel / v;
        let slide = free_slide * 2.0 * free_slide / (3.0 * v);
        (contact - slide) / (contact_travel + free_slide)
    } else {
        0.0
    };
    let g = |alpha: f64| {
        let (.., t_rough, t_pause, t_fine) = timing(alpha);
        w * (t_rough + t_pause + t_fine - back.min(0.5 * t_fine) + lag) + aim_offset
    };
    // Plain iteration: the map alpha -> w t7(alpha) has slope ~ w d sin(alpha) / v_rapid,
    // far below 1 for usual stations, so it converges in a few steps.
    let mut alpha = 0.0;
    let mut iterations = 0;
    let mut change = f64::INFINITY;
    while iterations < 60 && change > 1e-12 {
        iterations += 1;
        let next = g(alpha);
        change = (next - alpha).abs();
        alpha = next;
    }
    if change > 1e-12 {
        // Slow long pushes on a fast table make the map expansive (without room for a
        // jump-in the whole approach runs at the push velocity). t7 depends on alpha only
        // through the surface x_s(alpha), so alpha = w t7 lies between w min t7 and w max t7
        // over a turn, where h(alpha) = alpha - w t7(alpha) goes from <= 0 to >= 0 and is
        // continuous: bisect it.
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..=256 {
            let x = g(TAU * i as f64 / 256.0);
            lo = lo.min(x);
            hi = hi.max(x);
        }
        // The sampled extremes may miss a sharp corner of g (where the commanded distance
        // changes sign, t7 has a V-shaped minimum between samples): widen each end until it
        // brackets. Any lo at or below the true minimum of g has h(lo) <= 0 (and any hi at or
        // above the maximum h(hi) >= 0), and g is bounded, so the doubling ends.
        let h = |x: f64| x - g(x);
        let mut pad = 1e-6 * (hi - lo).max(1e-9);
        let (mut lo, mut hi) = (lo - pad, hi + pad);
        for _ in 0..60 {
            if h(lo) <= 0.0 && h(hi) >= 0.0 {
                break;
            }
            pad *= 2.0;
            if h(lo) > 0.0 {
                lo -= pad;
            }
            if h(hi) < 0.0 {
                hi += pad;
            }
        }
        if h(lo) > 0.0 || h(hi) < 0.0 {
            return Err(PlanningError::LeadNotConverged { iterations, change });
        }
        for _ in 0..200 {
            iterations += 1;
            let mid = 0.5 * (lo + hi);
            if h(mid) <= 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-14 * hi.abs().max(1.0) {
                break;
            }
        }
        alpha = 0.5 * (lo + hi);
        change = h(alpha).abs();
        if change > 1e-9 * alpha.abs().max(1.0) {
            return Err(PlanningError::LeadNotConverged { iterations, change });
        }
    }
    let (dp, cmd, rough, fine, t_rough, t_pause, t_fine) = timing(alpha);
    let total = t_rough + t_pause + t_fine;
    let x_start = surface_on_line(d, r, alpha) + req.gap;

    // Contact: the face (x_start - s(t)) meets the turning surface during the controlled move.
    let fine_start = t_rough + t_pause;
    let fine_traj = Trapezoid::new(0.0, 0.0, fine, v, mv.accel);
    let face_minus_surface = |t: f64| {
        let (s, _, _) = fine_traj.sample(t - fine_start);
        (x_start - rough - s) - surface_on_line(d, r, alpha - w * t)
    };
    // Scan the controlled move on a fine grid, then bisect the first crossing.
    let mut contact = None;
    if face_minus_surface(fine_start) <= 0.0 {
        contact = Some(fine_start);
    } else {
        let n = 256;
        let mut t_prev = fine_start;
        for i in 1..=n {
            let t = fine_start + t_fine * i as f64 / n as f64;
            if face_minus_surface(t) <= 0.0 {
                let (mut lo, mut hi) = (t_prev, t);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if face_minus_surface(mid) > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                contact = Some(hi);
                break;
            }
            t_prev = t;
        }
    }
    let contact_velocity = contact.map(|t| fine_traj.sample(t - fine_start).1);
    let contact_closing_velocity = contact.zip(contact_velocity).map(|(t, vc)| vc + table_approach(d, r, w, alpha - w * t));

    Ok(PushPlan {
        lead_angle: alpha,
        theta_start: (req.direction - alpha).rem_euclid(TAU),
        push_distance: dp,
        commanded_distance: cmd,
        rough_distance: rough,
        fine_distance: fine,
        start_position: x_start,
        jump_in_target: x_start - rough,
        final_target: x_start - cmd,
        rapid_velocity: mv.rapid_velocity,
        push_velocity: v,
        accel: mv.accel,
        rough_time: t_rough,
        pause_time: t_pause,
        fine_time: t_fine,
        total_time: total,
        aim_time: total - back.min(0.5 * t_fine) + lag,
        contact_time: contact,
        contact_velocity,
        contact_closing_velocity,
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq_5_5_and_5_6_agree() {
        // eq. 5.1: d_push = d_gap + d_ampl - d_lead, and eq. 5.6 its simplification.
        for &(d, r, a) in &[(1e-3, 0.06, 0.3), (20e-3, 0.0895, 1.0), (0.0, 0.05, 0.5), (5e-3, 0.006, 2.0)] {
            let a1 = push_distance(2e-3, d, r, a);
            let a2 = 2e-3 + d - lead_distance(d, r, a);
            assert!((a1 - a2).abs() < 1e-15, "{a1} {a2}");
        }
    }
}
