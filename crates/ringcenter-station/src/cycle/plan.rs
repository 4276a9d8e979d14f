//! Turning the policy's decision into a planning job: the planner's input from the model, the
//! learnt form and the cycle's adaptation, for a push to the centre or the heavy part's
//! quantum push (the planning task plans it: `planning`); the bandstop shaping of the
//! controlled move.

use super::planning::{PushJob, Setup};
use super::{Cycle, PlannedPush};
use crate::config::CycleConfig;
use crate::events::PushPlanRecord;
use ringcenter_core::geometry::Estimate;
use ringcenter_core::planning::planner::{FullPlan, PlanInput};
use ringcenter_hal::{Command, StationInfo};
use std::f64::consts::{PI, TAU};

impl Cycle {
    /// The record of the plan a push is about to play (logged when it starts, so a plan
    /// refreshed during the wait is the one recorded).
    pub(super) fn plan_record(&self, number: usize, p: &PlannedPush) -> PushPlanRecord {
        let (plan, e) = (&p.plan, &p.before);
        PushPlanRecord {
            number,
            offset: e.offset,
            direction: e.direction,
            radius: e.radius,
            velocity: plan.push.push_velocity,
            distance: plan.push.commanded_distance,
            lead_angle: plan.push.lead_angle,
            theta_start: plan.push.theta_start,
            jump_in_target: plan.push.jump_in_target,
            final_target: plan.push.final_target,
            adaptation: self.adaptation.p(),
            pushes_needed: plan.velocity.pushes,
            detour: p.kind.detour(),
            aim_off_axis: p.kind.beta(),
            rule: p.rule,
            predicted_deflection: plan.table_move.angle,
        }
    }

    /// The planning job for a push to the centre from model `e` (its input; the planning task
    /// plans it with the slide at rest, then with the following velocity the slide will have
    /// at the planned start angle, shaped where the shaped move is playable).
    pub(super) fn plain_job(&self, e: &Estimate, detour: f64) -> PushJob {
        // A model known to a few um lets a small push jump in much closer than the thesis's
        // fixed 500 um, which at a slow push velocity would cost most of a second.
        let band = self.latest.map_or(f64::INFINITY, |(_, d)| d.band);
        let gap = (0.25 * e.offset + 10.0 * band + 10e-6).clamp(self.cfg.safety_gap_min, self.cfg.moves.safety_gap);
        let shaped_gap = self.cfg.safety_gap_min.max(3.0 * band);
        let fine_velocity = self.cfg.fine_velocity.filter(|_| self.cfg.fixed_velocity.is_none() && e.offset < self.cfg.fine_below);
        let input = PlanInput {
            offset: e.offset,
            direction: e.direction,
            // The pusher meets the part where the probe saw it at theta = phi: its local
            // radius there (form error included) decides where contact starts.
            radius: e.radius + self.form_residual(e, e.direction),
            gap: self.cfg.follow_set_point - self.cfg.face_extension,
            // On a standing table the push meets the part where the probe line points.
            theta_rate: if self.still_table(e) { 0.0 } else { self.spindle_speed },
            start_velocity: 0.0,
            // The running offset may lengthen a push, but never shorten it by more than half
            // its move (a push must still reach the part), nor at all after one that stalled.
            adaptation: self.adaptation.p().max(crate::policy::judge::least_running_offset(&self.cfg, &self.memory, e.offset)) + detour,
            fixed_velocity: self.cfg.fixed_velocity.or(fine_velocity),
            // Long pushes are scaled by the part's measured response; short ones learn P.
            response: if e.offset > self.cfg.adaptation_config.learn_below { self.adaptation.response() } else { 1.0 },
        };
        let setup = Setup::Plain { gap, shaped_gap, fine: fine_velocity.is_some() };
        PushJob { request: 0, input, offset: e.offset, radius: e.radius, setup }
    }

    /// The planning job for a one-quantum push whose contact comes at table angle phi + beta:
    /// the part moves along -(phi + beta). The planner sees a centre at that direction with
    /// the offset's component along it (the surface the pusher meets is there to a few nm at
    /// these offsets), no compensation, the quantum velocity, and a travel past contact fixed
    /// by the running-offset term.
    pub(super) fn quantum_job(&self, e: &Estimate, beta: f64) -> Result<PushJob, String> {
        let q = self.cfg.quantum.ok_or_else(|| "no quantum push configured".to_string())?;
        let direction = e.direction + beta;
        let offset = (e.offset * beta.cos()).max(0.0);
        let input = PlanInput {
            offset,
            direction,
            radius: e.radius + self.form_residual(e, direction),
            gap: self.cfg.follow_set_point - self.cfg.face_extension,
            // On a standing table the push meets the part where the probe line points.
            theta_rate: if self.still_table(e) { 0.0 } else { self.spindle_speed },
            start_velocity: 0.0,
            adaptation: crate::policy::endgame::quantum_travel(&self.cfg, &self.memory) - offset,
            fixed_velocity: Some(q.velocity),
            response: 1.0,
        };
        Ok(PushJob { request: 0, input, offset, radius: e.radius, setup: Setup::Quantum { gap: self.cfg.safety_gap_min } })
    }

    /// The part's form error where the outline faces table direction `at`, m: from the form
    /// map once learnt, else the mean residual of the window's points within 3 deg of `at`
    /// against the model circle (0 when no point is that close).
    pub(super) fn form_residual(&self, e: &Estimate, at: f64) -> f64 {
        if self.cfg.learn_form {
            if let Some(v) = self.form.at(at) {
                return v;
            }
        }
        let half = 3f64.to_radians();
        let (mut sum, mut n) = (0.0, 0usize);
        for s in &self.window {
            let d = (s.theta - at + PI).rem_euclid(TAU) - PI;
            if d.abs() <= half {
                sum += s.r - Self::reading_of(self.cfg.roller_radius, e, s.theta);
                n += 1;
            }
        }
        if n > 0 {
            sum / n as f64
        } else {
            0.0
        }
    }
}

/// Room after the shaped profile for the filter's ring-down, samples.
const STREAM_TAIL: usize = 4096;

/// The bandstop around the stiction resonance the planner's reaction model predicts for the
/// part (ratio 4, at the stream rate) and the slowest push velocity at which that model has
/// the part lose contact (m/s), or None if it predicts no resonance (the part keeps contact).
pub(super) fn resonance_bandstop(cfg: &CycleConfig, info: &StationInfo) -> Result<Option<(ringcenter_core::filter::Sos, f64)>, String> {
    use ringcenter_core::planning::reaction::{ReactionTable, TableConfig};
    let table = ReactionTable::build(&cfg.reaction, &TableConfig::DEFAULT).map_err(|e| e.to_string())?;
    let Some(f) = table.resonance() else { return Ok(None) };
    let Some(i) = table.contact_losses.iter().position(|&n| n > 0) else { return Ok(None) };
    let fs = 1.0 / info.stream_period;
    let (lo, hi) = ringcenter_core::filter::band_around(f, 4.0, fs).map_err(|e| e.to_string())?;
    Ok(Some((ringcenter_core::filter::bandstop(3, lo, hi, fs).map_err(|e| e.to_string())?, table.velocity[i])))
}

/// The controlled move from `slide` to the plan's final target as a streamed velocity profile
/// shaped through `filter`, written into `out` (a buffer with room for it allocates nothing);
/// None (play the trapezoid) if the shaped profile would need more acceleration than the slide
/// has.
pub(super) fn shaped_move(filter: &ringcenter_core::filter::Sos, plan: &FullPlan, slide: f64, info: &StationInfo, mut out: Vec<f64>) -> Option<Command> {
    use ringcenter_core::filter::{grid_push_profile, shape_push};
    let grid = grid_push_profile(plan.push.final_target - slide, plan.push.push_velocity, plan.push.accel, info.stream_period).ok()?;
    out.clear();
    out.resize(grid.len() + STREAM_TAIL, 0.0);
    let summary = shape_push(filter, &grid, &mut out).ok()?;
    if summary.max_accel > info.slide_max_accel || summary.max_velocity.abs().max(summary.min_velocity.abs()) > info.slide_max_velocity {
        return None;
    }
    out.truncate(summary.samples);
    Some(Command::SlideStream { velocities: out })
}
