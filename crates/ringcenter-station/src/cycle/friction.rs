//! Live friction estimation in the cycle (thesis eq. 6.12-6.15, docs/planning.md): what a
//! finished push tells the estimate. The estimate itself, and the running value the next
//! pushes are planned with, are the planning task's (`planning`).

use super::planning::{FrictionJob, ToPlan};
use super::{ActivePush, Cycle};
use ringcenter_hal::Station;

impl Cycle {
    /// What a finished push tells the friction estimate, if it should teach it: not a
    /// quantum push, not a fine push at the fixed fine velocity, and a move of some size.
    /// The move the models see after it (`moved`) is filled in at its judgement.
    pub(super) fn friction_observation(&self, p: &ActivePush, asked: f64) -> Option<FrictionJob> {
        let fine = self.cfg.fine_velocity.is_some() && self.cfg.fixed_velocity.is_none() && p.before.offset < self.cfg.fine_below;
        if !self.cfg.friction_estimation || p.kind.is_quantum() || fine || asked < self.cfg.friction_min_move {
            return None;
        }
        // The pusher's commanded travel past the model's contact point: the offset less the
        // plan's total shortening (split rest, compensation, minus P and any detour).
        let travel = p.before.offset - p.plan.shortening;
        if !(travel > 0.0) {
            return None;
        }
        Some(FrictionJob {
            number: p.number,
            push: p.plan.push,
            offset: p.before.offset,
            radius: p.before.radius,
            table_rate: self.spindle_speed,
            stream_period: self.info.stream_period,
            travel,
            peak_force: self.cfg.friction_from_force.then_some(p.peak_force),
            moved: f64::NAN,
        })
    }

    /// Hand a judged push to the planning task's friction estimate (it has the push's stream
    /// as played). Its answer comes back before the next plan's.
    pub(super) fn learn_friction(&mut self, t: f64, mut job: FrictionJob, moved: f64, station: &mut dyn Station) {
        job.moved = moved;
        // A lost job only costs this push's estimate; the planner keeps the last value.
        self.plans.send(ToPlan::Friction(job));
        self.plan_here(t, station);
    }
}
