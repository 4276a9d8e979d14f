//! Free-sliding compensation (thesis ch. 5, "Applicability of reaction model to actuation";
//! SEED-NOTES section 4), from the planner's reaction model table.
//!
//! - Velocity augmentation: if the free slide predicted at the energy-balance velocity exceeds
//!   the wanted move, an overshoot is certain; lower the velocity to the one whose free slide
//!   equals the move.
//! - Distance augmentation: end the push short by the free slide predicted at the chosen
//!   velocity, so the part slides the rest.
//!
//! Taken literally the two rules cancel each other at the limit: a velocity whose free slide
//! equals the move, followed by a push shortened by that free slide, ends exactly where the
//! part's surface was and never touches it. So the shortening leaves the pusher at least
//! `min_contact_travel` past the touch point (by default twice the compression F_s / k that
//! breaks the part loose), and this is reported when it binds.

use super::reaction::{push_then_slide, FinitePush, ReactionParams, ReactionTable};
use super::{non_negative, positive, PlanningError};
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct CompensationConfig {
    pub distance: bool,
    pub velocity: bool,
    /// Least travel past the touch point a shortened push keeps, m; `None`: 2 F_s / k.
    pub min_contact_travel: Option<f64>,
    /// Velocity augmentation never goes below this, m/s.
    pub min_velocity: f64,
    /// Model-predictive compensation ([`landing`]) lowers the velocity until the free slide
    /// after the shortest push is at most this fraction of the move (1: the thesis's rule,
    /// free slide at most the move); smaller values make small moves pushes the part rides
    /// with the pusher rather than throws.
    pub max_free_slide_fraction: f64,
}

impl CompensationConfig {
    pub const ON: CompensationConfig =
        CompensationConfig { distance: true, velocity: true, min_contact_travel: None, min_velocity: 20.0 / 60e3, max_free_slide_fraction: 1.0 };
    pub const OFF: CompensationConfig = CompensationConfig { distance: false, velocity: false, ..Self::ON };
}

/// A compensated push: its velocity and how much shorter than the wanted move it ends.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Compensated {
    /// Push velocity, m/s.
    pub velocity: f64,
    /// Free slide the model predicts at `velocity`, m.
    pub predicted_free_slide: f64,
    /// Distance to end the push short by, m (the push request's shortening term).
    pub shortening: f64,
    /// The velocity augmentation lowered the velocity.
    pub velocity_limited: bool,
    /// The contact-travel floor cut the shortening below the predicted free slide.
    pub shortening_limited: bool,
}

/// Compensate a push of `wanted_move` (m) planned at `velocity` (m/s, the energy balance's).
pub fn compensate(table: &ReactionTable, wanted_move: f64, velocity: f64, config: &CompensationConfig) -> Result<Compensated, PlanningError> {
    let d = non_negative("wanted_move", wanted_move)?;
    let mut v = positive("velocity", velocity)?;
    let mut velocity_limited = false;
    if config.velocity && table.free_slide(v) > d {
        let limit = table.velocity_for_free_slide(d).max(config.min_velocity);
        if limit < v {
            v = limit;
            velocity_limited = true;
        }
    }
    let slide = table.free_slide(v);
    let (mut shortening, mut shortening_limited) = (0.0, false);
    if config.distance {
        let p = &table.params;
        let floor = match config.min_contact_travel {
            Some(t) => non_negative("min_contact_travel", t)?,
            None => 2.0 * p.static_force() / p.stiffness,
        };
        let most = (d - floor).max(0.0);
        shortening = slide.min(most);
        shortening_limited = slide > most;
    }
    Ok(Compensated { velocity: v, predicted_free_slide: slide, shortening, velocity_limited, shortening_limited })
}

/// Final part displacement of a push that meets the part at `velocity` and travels `travel`
/// past first contact before decelerating to rest at `decel`, by the reaction model.
pub fn landing_position(params: &ReactionParams, velocity: f64, travel: f64, decel: f64) -> Result<f64, PlanningError> {
    let path = FinitePush { velocity, travel: travel.max(0.0), decel };
    Ok(push_then_slide(params, &path, path.end_time(), velocity)?.final_position)
}

/// Model-predictive free-sliding compensation: the pusher travel past first contact (and if
/// needed a lower velocity) for which the reaction model leaves the part moved by exactly
/// `wanted_move`, simulating the whole finite push (impact, push, the slide's deceleration and
/// the free slide after it, with the probe's bias force) instead of reading a constant-velocity
/// table. `decel` is the slide's deceleration at the end of the push.
pub fn landing(params: &ReactionParams, wanted_move: f64, velocity: f64, decel: f64, config: &CompensationConfig) -> Result<Compensated, PlanningError> {
    let d = non_negative("wanted_move", wanted_move)?;
    let mut v = positive("velocity", velocity)?;
    let decel = positive("decel", decel)?;
    let floor = match config.min_contact_travel {
        Some(t) => non_negative("min_contact_travel", t)?,
        None => 2.0 * params.static_force() / params.stiffness,
    };
    // Below the floor the pusher only compresses the contact and the part never breaks loose,
    // however small the move: a push always travels at least that far past contact.
    let min_travel = floor;
    let mut velocity_limited = false;
    let fraction = config.max_free_slide_fraction;
    let too_far = |v: f64| -> Result<bool, PlanningError> {
        let landed = landing_position(params, v, min_travel, decel)?;
        Ok(landed > d || landed - min_travel > fraction * d)
    };
    if config.velocity && too_far(v)? {
        // Bisect the velocity down until the shortest push slides at most `fraction` of the
        // move and lands within it.
        let (mut lo, mut hi) = (config.min_velocity.min(v), v);
        for _ in 0..30 {
            let mid = 0.5 * (lo + hi);
            if too_far(mid)? {
                hi = mid;
            } else {
                lo = mid;
            }
            if hi - lo < 1e-4 * hi {
                break;
            }
        }
        if lo < v {
            v = lo;
            velocity_limited = true;
        }
    }
    let mut travel = d;
    let mut shortening_limited = false;
    if config.distance {
        // The landing grows with the travel, nearly one for one: secant steps from the
        // travel that ignores the free slide, bracketed below by the floor.
        let f = |t: f64| -> Result<f64, PlanningError> { Ok(landing_position(params, v, t, decel)? - d) };
        let f_min = f(min_travel)?;
        if f_min >= 0.0 {
            travel = min_travel;
            shortening_limited = true;
        } else {
            let (mut a, mut fa) = (min_travel, f_min);
            let start = d.max(min_travel * 1.5);
            let (mut b, mut fb) = (start, f(start)?);
            for _ in 0..12 {
                if fb.abs() < 1e-7 || (b - a).abs() < 1e-8 {
                    break;
                }
                let next = if fb != fa { b - fb * (b - a) / (fb - fa) } else { 0.5 * (a + b) };
                let next = next.clamp(min_travel, d.max(min_travel) * 2.0 + 1e-3);
                let fnext = f(next)?;
                a = b;
                fa = fb;
                b = next;
                fb = fnext;
            }
            travel = b.max(min_travel);
        }
    }
    let landed = landing_position(params, v, travel, decel)?;
    Ok(Compensated { velocity: v, predicted_free_slide: (landed - travel).max(0.0), shortening: (d - travel).max(0.0), velocity_limited, shortening_limited })
}
