//! One call from a validated model to an executable push: the energy-balance velocity (or a
//! fixed one), the split of a long move, free-sliding compensation from the reaction table,
//! the adaptation offset P, the shaping lag, and the lead-angle / push-distance fixed point
//! (thesis ch. 5 and 6; SEED-NOTES sections 4 and 5). This is what the cycle's planning step
//! calls; it allocates nothing.

use super::compensation::{landing, Compensated, CompensationConfig};
use super::push::{plan_push, MoveParams, PushPlan, PushRequest};
use super::reaction::ReactionParams;
use super::table_slide::{table_move, PartOnTable, TableMove};
use super::velocity::{EnergyBalance, VelocityPlan};
use super::{finite, positive, PlanningError};
use crate::filter::Sos;
use serde::Serialize;

/// With `Planner::aim_by_model`, at most this many turns of the aim (each leaves about a tenth
/// of the bend before it), stopping once the move is within `AIM_CONVERGED` (0.01 deg) of the
/// axis's direction.
const AIM_PASSES: usize = 4;
const AIM_CONVERGED: f64 = 1.75e-4;

/// The planner's fixed configuration for one part on one station.
#[derive(Debug, Clone)]
pub struct Planner {
    pub energy: EnergyBalance,
    pub moves: MoveParams,
    /// Turn the aim until the planar model of the part on the turning table says the move
    /// points at the axis ([`super::table_slide`]).
    pub aim_by_model: bool,
    pub compensation: CompensationConfig,
    /// The planner's reaction model of the part (nominal values); `None` turns free-sliding
    /// compensation off.
    pub reaction: Option<ReactionParams>,
    /// The bandstop the controlled move is shaped through, if any; its DC group delay is
    /// added to the lead angle.
    pub shaping: Option<Sos>,
}

/// The measured state a push is planned from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PlanInput {
    /// Model offset, direction (table frame) and radius, m, rad, m.
    pub offset: f64,
    pub direction: f64,
    pub radius: f64,
    /// d_gap (eq. 5.2), m.
    pub gap: f64,
    /// dtheta/dt, rad/s.
    pub theta_rate: f64,
    /// Slide velocity along the push at its start, m/s.
    pub start_velocity: f64,
    /// Adaptation offset P (added to the push), m.
    pub adaptation: f64,
    /// Replace the energy balance by this velocity, m/s (the thesis's constant-velocity runs).
    pub fixed_velocity: Option<f64>,
    /// Measured response of this part to long pushes: actual move over the move the model was
    /// asked for (1: the model is right). The push asks the model for move / response.
    pub response: f64,
}

/// Everything decided for one push, for the executor and the log.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FullPlan {
    pub velocity: VelocityPlan,
    pub compensation: Option<Compensated>,
    /// Total shortening handed to the push plan: rest of a split move + free-slide
    /// compensation - P, m.
    pub shortening: f64,
    /// Shaping lag added to the lead, s.
    pub shaping_lag: f64,
    pub push: PushPlan,
    /// Where the push moves the part in the table's frame, by the planar model of the part on
    /// the turning table (none on a standing table or without a reaction model).
    pub table_move: TableMove,
}

impl Planner {
    pub fn plan(&self, input: &PlanInput) -> Result<FullPlan, PlanningError> {
        self.plan_reusing(input, None)
    }

    /// The same plan for an input that differs from `previous`'s only in the push's start
    /// (the following velocity): its velocity and free-slide compensation, the costly part
    /// (a model-predictive search over simulated pushes), are kept.
    pub fn replan_start(&self, input: &PlanInput, previous: &FullPlan) -> Result<FullPlan, PlanningError> {
        self.plan_reusing(input, Some(previous))
    }

    fn plan_reusing(&self, input: &PlanInput, previous: Option<&FullPlan>) -> Result<FullPlan, PlanningError> {
        let d = finite("offset", input.offset)?;
        let p = finite("adaptation", input.adaptation)?;
        let velocity = match (previous, input.fixed_velocity) {
            (Some(prev), _) => prev.velocity,
            (None, Some(v)) => VelocityPlan { velocity: positive("fixed_velocity", v)?, move_distance: d, pushes: 1, capped: false },
            (None, None) => self.energy.plan(d)?,
        };
        let response = positive("response", input.response)?;
        let asked = velocity.move_distance / response;
        let compensation = match (previous, &self.reaction) {
            (Some(prev), _) => prev.compensation,
            (None, Some(r)) => Some(landing(r, asked, velocity.velocity, self.moves.accel, &self.compensation)?),
            (None, None) => None,
        };
        let push_velocity = compensation.map_or(velocity.velocity, |c| c.velocity);
        let shortening = (d - asked) + compensation.map_or(0.0, |c| c.shortening) - p;
        let shaping_lag = self.shaping.as_ref().map_or(0.0, |f| f.dc_group_delay());
        let part = self.reaction.as_ref().map(PartOnTable::of);
        let mut request = PushRequest {
            offset: d,
            direction: input.direction,
            radius: input.radius,
            gap: input.gap,
            theta_rate: input.theta_rate,
            push_velocity,
            start_velocity: input.start_velocity,
            shortening,
            extra_lag: shaping_lag,
            free_slide: compensation.map_or(0.0, |c| c.shortening),
            aim_offset: 0.0,
        };
        let mut push = plan_push(&request, &self.moves)?;
        let bend = |push: &PushPlan, part: &PartOnTable| table_move(push, d, input.radius, input.theta_rate, input.start_velocity, part);
        let mut moved = part.map_or(TableMove::NONE, |part| bend(&push, &part));
        if let (true, Some(part)) = (self.aim_by_model, &part) {
            // Leading by the model's bend more turns the move back toward the axis (the
            // geometry changes a little with it: a few passes).
            for _ in 0..AIM_PASSES {
                if moved.angle.abs() <= AIM_CONVERGED {
                    break;
                }
                request.aim_offset += moved.angle;
                push = plan_push(&request, &self.moves)?;
                moved = bend(&push, part);
            }
        }
        Ok(FullPlan { velocity, compensation, shortening, shaping_lag, push, table_move: moved })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filter::bandstop;
    use crate::planning::reaction::ReactionParams;

    fn planner(table: bool, shaping: bool) -> Planner {
        let p = ReactionParams::thesis(18.9);
        Planner {
            energy: EnergyBalance { restitution: 0.85, mu_kinetic: p.mu_kinetic, part_mass: p.mass, slide_mass: None, max_velocity: 5.0 / 60.0 },
            moves: MoveParams::THESIS,
            aim_by_model: false,
            compensation: CompensationConfig::ON,
            reaction: table.then_some(p),
            shaping: shaping.then(|| bandstop(3, 5.0, 40.0, 1000.0).unwrap()),
        }
    }

    fn input(d: f64) -> PlanInput {
        PlanInput {
            offset: d,
            direction: 0.5,
            radius: 0.0895,
            gap: 3e-3,
            theta_rate: 2.0,
            start_velocity: 0.0,
            adaptation: 0.0,
            fixed_velocity: None,
            response: 1.0,
        }
    }

    #[test]
    fn parts_compose() {
        let plain = planner(false, false).plan(&input(500e-6)).unwrap();
        assert!(plain.compensation.is_none() && plain.shaping_lag == 0.0);
        assert!((plain.push.final_target - 0.0895).abs() < 1e-12);
        let full = planner(true, true).plan(&input(500e-6)).unwrap();
        let c = full.compensation.unwrap();
        assert!((full.push.final_target - (0.0895 + c.shortening)).abs() < 1e-12);
        assert!((full.shaping_lag - 0.05574).abs() < 1e-5);
        assert!(full.push.lead_angle > plain.push.lead_angle);
        // P lengthens the push; a fixed velocity is used as given.
        let mut i = input(500e-6);
        i.adaptation = 20e-6;
        i.fixed_velocity = Some(2000.0 / 60e3);
        let a = planner(false, false).plan(&i).unwrap();
        assert!((a.push.final_target - (0.0895 - 20e-6)).abs() < 1e-12);
        assert_eq!(a.push.push_velocity, 2000.0 / 60e3);
        // A part that moves 25% further than the model says gets a push shorter by that.
        let mut i = input(4e-3);
        i.response = 1.25;
        let scaled = planner(false, false).plan(&i).unwrap();
        assert!((scaled.shortening - (4e-3 - 4e-3 / 1.25)).abs() < 1e-12);
        // A long move is split: this push ends short by the rest.
        let long = planner(false, false).plan(&input(20e-3)).unwrap();
        assert!(long.velocity.pushes > 1);
        assert!((long.shortening - (20e-3 - long.velocity.move_distance)).abs() < 1e-15);
    }
}
