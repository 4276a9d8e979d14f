//! Push planning for the centering cycle (thesis ch. 3, 5 and 6; SEED-NOTES sections 1, 4, 5
//! and 9): pure functions and small state structs the cycle's tasks call.
//!
//! - [`push`]: push distance with lead angle and the jump-in / pause / controlled-move timing,
//!   iterated to a fixed point (eq. 5.1-5.17).
//! - [`velocity`]: the energy-balance push velocity (eq. 5.18-5.25).
//! - [`spindle`]: spindle speed under the centrifugal slip limit (eq. 3.7-3.9).
//! - [`adaptation`]: the discrete adaptation offset P (eq. 6.16-6.18).
//! - [`reaction`]: the planner's own stick-slip pushing model (eq. 5.26-5.27) and its table.
//! - [`servo_slide`]: the slide's carriage and position loop the model's pusher can ride on.
//! - [`compensation`]: free-sliding compensation (thesis ch. 5, distance and velocity).
//! - [`friction_estimate`]: live friction estimation from peak force and free slide
//!   (eq. 6.3-6.15).
//! - [`push_friction`]: the same estimate from one finite push of the cycle.
//! - [`quantum`]: a heavy part's one-quantum push, designed on the reaction model.
//! - [`table_slide`]: where a push on the turning table moves the part in the table's frame.
//! - [`planner`]: all of the above composed into one push plan.
//!
//! Units are SI throughout (m, s, rad, N, kg); mm/min appears only in docs and tests.

pub mod adaptation;
pub mod compensation;
pub mod friction_estimate;
pub mod planner;
pub mod push;
pub mod push_friction;
pub mod quantum;
pub mod reaction;
pub mod servo_slide;
pub mod spindle;
pub mod table_slide;
pub mod velocity;

/// Standard gravity, m/s^2.
pub const G: f64 = 9.80665;

/// Why a plan could not be made. Each variant names the offending value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanningError {
    #[error("{name} = {value} is not a finite number")]
    NotFinite { name: &'static str, value: f64 },
    #[error("{name} = {value} must be positive")]
    NotPositive { name: &'static str, value: f64 },
    #[error("{name} = {value} must not be negative")]
    Negative { name: &'static str, value: f64 },
    #[error("{name} = {value} is outside {min} ..= {max}")]
    OutOfRange { name: &'static str, value: f64, min: f64, max: f64 },
    #[error("offset {offset} m is not inside the part radius {radius} m: the probe line would meet no part (eq. 5.7-5.8)")]
    NoPart { offset: f64, radius: f64 },
    #[error("lead angle and push distance did not converge in {iterations} iterations (last change {change} rad)")]
    LeadNotConverged { iterations: usize, change: f64 },
    #[error("the centrifugal limit {limit} rad/s at offset {offset} m (with safety factor) is below the slowest usable spindle speed {min_speed} rad/s")]
    SpindleTooSlow { limit: f64, offset: f64, min_speed: f64 },
    #[error("reaction table: {0}")]
    Table(&'static str),
    /// The reaction model would need more steps than the cap: its cost is bounded by its
    /// inputs, and an input this slow or this long is refused rather than simulated for minutes.
    #[error("simulating {duration_s} s at a {step_s} s step takes {steps} steps, more than the cap of {max} (a push this slow or this long is outside what the planner can model)")]
    TooManySteps { duration_s: f64, step_s: f64, steps: f64, max: usize },
}

pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, PlanningError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(PlanningError::NotFinite { name, value })
    }
}

pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, PlanningError> {
    if finite(name, value)? > 0.0 {
        Ok(value)
    } else {
        Err(PlanningError::NotPositive { name, value })
    }
}

pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, PlanningError> {
    if finite(name, value)? >= 0.0 {
        Ok(value)
    } else {
        Err(PlanningError::Negative { name, value })
    }
}
