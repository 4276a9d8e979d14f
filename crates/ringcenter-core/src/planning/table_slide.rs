//! Where a push on the turning table moves the part, in the table's frame: a planar model of
//! the part sliding under Coulomb friction on the turning table while the pusher, fixed in the
//! world, drives it along the probe line (lever 4 of issue 13: "the free-slide model with the
//! turning table in it").
//!
//! The thesis's lead angle (eq. 5.17) times the push so that the centre reaches the probe line
//! as the move ends, as if the part moved with the pusher along the line and the table only
//! carried it round. But a part carried toward the axis keeps the tangential speed the table
//! gave it where it was: its material runs ahead of the table's, which is slower nearer the
//! axis, and the table's friction (which opposes the part's motion relative to the table, not
//! to the world) brings it back only at mu_k g. In the table's frame this is the Coriolis
//! force of a part moving inward: the move bends toward the table's turning, by an angle that
//! grows with the move and the table's speed (several degrees for a 10 mm push at 60 rpm),
//! and the part lands that far beside the axis. This model integrates that motion on the
//! plan's own pusher trajectory, so the planner can aim the push where the part will go.
//!
//! World frame, as in [`super::push`]: the pusher face moves along the probe line (world +x,
//! y = 0) toward -x; the table turns at `theta_rate` = dtheta/dt, a centre at world angle psi
//! falls at that rate, so the table's surface at world point c moves at w (c_y, -c_x). The
//! part is a rigid disc of radius R meeting the face with its outline through the contact's
//! spring and damper along the normal (frictionless; the face may not pull), and it is stuck to
//! the table until the contact's force exceeds static friction's hold, and again once its slip
//! has died out.

use super::push::PushPlan;
use super::reaction::ReactionParams;
use super::G;
use crate::motion::Trapezoid;
use serde::Serialize;

/// The part's net move over one push, in the table's frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TableMove {
    /// The move's component toward the axis from where the centre started, m.
    pub along: f64,
    /// Its component across, m, counter-clockwise positive (seen with the aim pointing up).
    pub across: f64,
    /// The move's angle off the aim at the axis, rad, counter-clockwise positive.
    pub angle: f64,
}

impl TableMove {
    /// No move (no contact, a standing table, nothing to model).
    pub const NONE: TableMove = TableMove { along: 0.0, across: 0.0, angle: 0.0 };
}

/// The part on the table as the model sees it, each force per unit of the part's mass.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PartOnTable {
    /// Static friction's hold, mu_s g, and kinetic friction's deceleration, mu_k g, m/s^2.
    pub hold: f64,
    pub kinetic: f64,
    /// The viscous term, k_v / m, 1/s (times the slip speed).
    pub viscous: f64,
    /// The pusher contact's stiffness k / m, 1/s^2, and damping b / m, 1/s.
    pub stiffness: f64,
    pub damping: f64,
}

impl PartOnTable {
    /// The part of the planner's reaction model (its friction, viscous term and contact).
    pub fn of(r: &ReactionParams) -> PartOnTable {
        PartOnTable {
            hold: r.mu_static * G,
            kinetic: r.mu_kinetic * G,
            viscous: r.viscous / r.mass,
            stiffness: r.stiffness / r.mass,
            damping: r.damping / r.mass,
        }
    }
}

/// The longest the model follows a part after the move's end, s: a free slide at 120 mm/s
/// under mu_k 0.01 lasts 1.2 s; the bound keeps a part told an implausibly small friction from
/// costing the planner minutes.
const MAX_SLIDE: f64 = 5.0;

/// The part's net move when `plan` is played on a part whose centre is `offset` from the axis,
/// `radius` its outline, on a table turning at `theta_rate`. `start_velocity` is the slide's
/// speed toward the part when the push starts (the plan's trapezoids start from it).
pub fn table_move(plan: &PushPlan, offset: f64, radius: f64, theta_rate: f64, start_velocity: f64, part: &PartOnTable) -> TableMove {
    let w = theta_rate;
    let alpha = plan.lead_angle;
    let c0 = [offset * alpha.cos(), offset * alpha.sin()];
    let aim = [-alpha.cos(), -alpha.sin()];
    let none = TableMove::NONE;
    let Some(t_contact) = plan.contact_time else { return none };
    if offset <= 0.0 || w == 0.0 || !(part.kinetic > 0.0 && part.hold >= part.kinetic && part.stiffness > 0.0) {
        return none;
    }
    // A tenth of the contact's 1 / omega_n, at most 0.2 ms: the result moves by less than
    // 0.01 deg when it is halved.
    let h = (0.1 / part.stiffness.sqrt()).min(2e-4);
    let rough = Trapezoid::new(0.0, start_velocity, plan.rough_distance, plan.rapid_velocity, plan.accel);
    let fine = Trapezoid::new(0.0, 0.0, plan.fine_distance, plan.push_velocity, plan.accel);
    let fine_start = plan.rough_time + plan.pause_time;
    // The face's world x and velocity.
    let face = |t: f64| {
        if t < fine_start {
            let (s, v, _) = rough.sample(t.min(plan.rough_time));
            (plan.start_position - s, if t < plan.rough_time { -v } else { 0.0 })
        } else {
            let (s, v, _) = fine.sample(t - fine_start);
            (plan.start_position - plan.rough_distance - s, -v)
        }
    };
    let table_velocity = |c: [f64; 2]| [w * c[1], -w * c[0]];
    // A held part turns exactly with the table (an Euler step would spiral it outward).
    let (turn_sin, turn_cos) = (w * h).sin_cos();
    let turn = |c: [f64; 2]| [c[0] * turn_cos + c[1] * turn_sin, -c[0] * turn_sin + c[1] * turn_cos];
    // Until contact the part turns with the table (a little before the rigid plan's contact,
    // so the compliant contact starts from no overlap).
    let t_start = (t_contact - 5e-3).max(0.0);
    let (s, co) = (w * t_start).sin_cos();
    let mut c = [c0[0] * co + c0[1] * s, -c0[0] * s + c0[1] * co];
    let mut u = table_velocity(c);
    let mut t = t_start;
    let end = plan.total_time;
    // Bounded: the free slide after the move lasts at most the part's speed over mu_k g, and
    // the part never moves faster than the face's plateau plus the table's surface speed,
    // doubled by the impact.
    let limit = end + (2.0 * (plan.rapid_velocity.max(plan.push_velocity) + w.abs() * (offset + radius)) / part.kinetic + 0.1).min(MAX_SLIDE);
    let mut stuck = true;
    while t < limit {
        t += h;
        let (x_face, v_face) = face(t);
        // The contact: penetration of the face into the outline's chord on the probe line,
        // along the normal from the centre to the contact point.
        let root = (radius * radius - c[1] * c[1]).max(0.0).sqrt();
        let pen = c[0] + root - x_face;
        let n = [root / radius, -c[1] / radius];
        let contact = if pen > 0.0 {
            let rate = u[0] - c[1] / root.max(1e-12) * u[1] - v_face;
            (part.stiffness * pen + part.damping * rate).max(0.0) * root / radius
        } else {
            0.0
        };
        let tv = table_velocity(c);
        if stuck {
            if contact <= part.hold {
                if t > end {
                    break;
                }
                c = turn(c);
                u = table_velocity(c);
                continue;
            }
            stuck = false;
        }
        let rel = [u[0] - tv[0], u[1] - tv[1]];
        let speed = rel[0].hypot(rel[1]);
        let push = [-contact * n[0], -contact * n[1]];
        if speed <= part.kinetic * h && contact <= part.hold {
            // Slip has died out and the contact cannot break it again: stuck.
            stuck = true;
            u = tv;
        } else {
            let drag = if speed > 0.0 { (part.kinetic / speed + part.viscous).min(1.0 / h) } else { 0.0 };
            u = [u[0] + h * (push[0] - drag * rel[0]), u[1] + h * (push[1] - drag * rel[1])];
        }
        c = [c[0] + h * u[0], c[1] + h * u[1]];
    }
    // Back into the table's frame (world -> table is a rotation by +theta).
    let (s, co) = (w * t).sin_cos();
    let ct = [c[0] * co - c[1] * s, c[0] * s + c[1] * co];
    let mv = [ct[0] - c0[0], ct[1] - c0[1]];
    let along = mv[0] * aim[0] + mv[1] * aim[1];
    let across = aim[0] * mv[1] - aim[1] * mv[0];
    TableMove { along, across, angle: across.atan2(along) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::push::{plan_push, MoveParams, PushRequest};
    use std::f64::consts::PI;

    const RPM: f64 = 2.0 * PI / 60.0;

    /// Thesis part 1 on the twin's nominal contact and friction (mu_s 0.15, mu_k 0.75 mu_s,
    /// k = 1200 N/mm, b = 1 N s/mm, k_v scaled to the mass).
    fn part() -> PartOnTable {
        let m = 0.77;
        PartOnTable::of(&ReactionParams { viscous: 100.0 * m / 18.9, ..ReactionParams::thesis(m) })
    }

    /// The plan of a 4000 mm/min push from `offset` on a 124 mm ring at `rpm`, and its move.
    fn moved_as(offset: f64, rpm: f64, part: &PartOnTable) -> TableMove {
        let req = PushRequest {
            offset,
            direction: 0.0,
            radius: 0.062,
            gap: 2e-3,
            theta_rate: rpm * RPM,
            push_velocity: 4000.0 / 60e3,
            start_velocity: 0.0,
            shortening: 0.0,
            extra_lag: 0.0,
            free_slide: 0.0,
            aim_offset: 0.0,
        };
        let plan = plan_push(&req, &MoveParams { aim_fraction: 0.25, ..MoveParams::THESIS }).unwrap();
        table_move(&plan, offset, 0.062, rpm * RPM, 0.0, part)
    }

    fn moved(offset: f64, rpm: f64) -> TableMove {
        moved_as(offset, rpm, &part())
    }

    #[test]
    fn a_standing_table_turns_no_move() {
        assert_eq!(moved(5e-3, 0.0), TableMove::NONE);
    }

    #[test]
    fn the_turning_bends_the_move_more_the_longer_it_is() {
        // A part carried toward the axis keeps the table's faster tangential speed: at 60 rpm
        // a 10 mm move bends by degrees, a 2 mm one by less; the move reaches the axis (and,
        // with no free-slide compensation in this plan, slides on past it).
        let (short, long) = (moved(2e-3, 60.0), moved(10e-3, 60.0));
        assert!(long.angle.abs() > short.angle.abs() + 2f64.to_radians(), "{short:?} {long:?}");
        assert!(long.angle.abs() < 15f64.to_radians(), "{long:?}");
        assert!(long.along > 10e-3 && long.along < 13e-3, "{long:?}");
        // Slowly turning, the bend vanishes.
        assert!(moved(10e-3, 0.5).angle.abs() < 0.2f64.to_radians());
    }

    #[test]
    fn the_other_turning_mirrors_the_bend() {
        let (cw, ccw) = (moved(8e-3, 60.0), moved(8e-3, -60.0));
        assert!((cw.angle + ccw.angle).abs() < 1e-3 * cw.angle.abs().max(1e-6), "{cw:?} {ccw:?}");
        assert!((cw.along - ccw.along).abs() < 1e-9);
    }

    #[test]
    fn a_part_told_almost_no_friction_is_followed_a_bounded_time() {
        let slippery = PartOnTable { hold: 1e-9, kinetic: 1e-9, viscous: 0.0, ..part() };
        // Without the bound this would integrate for years of simulated time.
        let m = moved_as(8e-3, 60.0, &slippery);
        assert!(m.along.is_finite() && m.across.is_finite() && m.angle.is_finite(), "{m:?}");
    }
}
