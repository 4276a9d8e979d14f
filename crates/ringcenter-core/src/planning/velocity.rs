//! Energy-balance push velocity (thesis eq. 5.18-5.25, SEED-NOTES section 4): the slide speed
//! that, by Newton's impact law with restitution e and momentum balance, gives a part at rest
//! the speed v0 = sqrt(2 mu_k g d) with which kinetic friction stops it after the wanted move d:
//! v_slide = v0 (m_slide + m_part) / (m_slide (1 + e)), or v0 / (1 + e) when m_slide >> m_part
//! (eq. 5.24-5.25, the thesis's choice since the slide is driven, not free). Capped (thesis:
//! 5000 mm/min); a move the cap cannot reach in one push is split into equal pushes.

use super::{finite, non_negative, positive, PlanningError, G};
use serde::Serialize;

/// The energy-balance rule's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergyBalance {
    /// Coefficient of restitution (thesis: 0.85 measured).
    pub restitution: f64,
    /// Kinetic friction coefficient assumed for the part.
    pub mu_kinetic: f64,
    pub part_mass: f64,
    /// Moving mass of the slide, kg; `None` takes the limit m_slide >> m_part (eq. 5.25).
    pub slide_mass: Option<f64>,
    /// Largest push velocity, m/s (thesis: 5000 mm/min).
    pub max_velocity: f64,
}

/// The velocity of one push and how a long move is split.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct VelocityPlan {
    /// Slide velocity for this push, m/s.
    pub velocity: f64,
    /// Distance this push should move the part, m (the wanted move / `pushes`).
    pub move_distance: f64,
    /// Pushes the whole move needs at this split.
    pub pushes: usize,
    /// The energy balance asked for more than `max_velocity` for the whole move.
    pub capped: bool,
}

impl EnergyBalance {
    /// 5000 mm/min, the thesis's cap.
    pub const THESIS_MAX_VELOCITY: f64 = 5.0 / 60.0;
    pub const THESIS_RESTITUTION: f64 = 0.85;

    pub fn validate(&self) -> Result<(), PlanningError> {
        let e = finite("restitution", self.restitution)?;
        if !(0.0..=1.0).contains(&e) {
            return Err(PlanningError::OutOfRange { name: "restitution", value: e, min: 0.0, max: 1.0 });
        }
        positive("mu_kinetic", self.mu_kinetic)?;
        positive("part_mass", self.part_mass)?;
        if let Some(m) = self.slide_mass {
            positive("slide_mass", m)?;
        }
        positive("max_velocity", self.max_velocity)?;
        Ok(())
    }

    /// (m_slide + m_part) / (m_slide (1 + e)), or 1 / (1 + e) in the limit.
    fn factor(&self) -> f64 {
        let mass = match self.slide_mass {
            Some(ms) => (ms + self.part_mass) / ms,
            None => 1.0,
        };
        mass / (1.0 + self.restitution)
    }

    /// Uncapped slide velocity to move a part at rest by `distance` (eq. 5.23 / 5.25), m/s.
    pub fn velocity_for(&self, distance: f64) -> Result<f64, PlanningError> {
        self.validate()?;
        let d = non_negative("distance", distance)?;
        Ok(self.factor() * (2.0 * self.mu_kinetic * G * d).sqrt())
    }

    /// Distance a push at slide velocity `velocity` moves the part by the same balance, m.
    pub fn distance_for(&self, velocity: f64) -> Result<f64, PlanningError> {
        self.validate()?;
        let v = non_negative("velocity", velocity)?;
        let v0 = v / self.factor();
        Ok(v0 * v0 / (2.0 * self.mu_kinetic * G))
    }

    /// Plan the push for a wanted move of `distance`: one push below the cap, else the fewest
    /// equal pushes each within it (the cycle re-measures between them).
    pub fn plan(&self, distance: f64) -> Result<VelocityPlan, PlanningError> {
        let v = self.velocity_for(distance)?;
        if v <= self.max_velocity {
            return Ok(VelocityPlan { velocity: v, move_distance: distance, pushes: 1, capped: false });
        }
        let reach = self.distance_for(self.max_velocity)?;
        // Round-off may leave distance / n a hair beyond the reach; the min keeps v <= cap.
        let n = (distance / reach * (1.0 - 1e-12)).ceil().max(1.0);
        let each = distance / n;
        let v_each = self.velocity_for(each)?.min(self.max_velocity);
        Ok(VelocityPlan { velocity: v_each, move_distance: each, pushes: n as usize, capped: true })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thesis(m: f64, slide: Option<f64>) -> EnergyBalance {
        EnergyBalance { restitution: 0.85, mu_kinetic: 0.75 * 0.15, part_mass: m, slide_mass: slide, max_velocity: EnergyBalance::THESIS_MAX_VELOCITY }
    }

    #[test]
    fn formula_and_inverse_agree() {
        let eb = thesis(18.9, None);
        let v = eb.velocity_for(100e-6).unwrap();
        // sqrt(2 * 0.1125 * 9.80665 * 1e-4) / 1.85 = 8.03 mm/s = 482 mm/min, not the thesis's
        // quoted 3700 mm/min (SEED-NOTES section 4; see docs/planning.md).
        assert!((v * 60e3 - 482.0).abs() < 1.0, "{} mm/min", v * 60e3);
        assert!((eb.distance_for(v).unwrap() - 100e-6).abs() < 1e-15);
    }

    #[test]
    fn finite_slide_mass_asks_for_more() {
        let lim = thesis(18.9, None).velocity_for(1e-3).unwrap();
        let fin = thesis(18.9, Some(4.0)).velocity_for(1e-3).unwrap();
        assert!((fin / lim - 22.9 / 4.0).abs() < 1e-12);
    }

    #[test]
    fn long_moves_split_within_the_cap() {
        let eb = thesis(0.8, None);
        let p = eb.plan(20e-3).unwrap();
        assert!(p.capped && p.pushes > 1);
        assert!(p.velocity <= eb.max_velocity);
        assert!((p.move_distance * p.pushes as f64 - 20e-3).abs() < 1e-15);
        assert!(eb.plan((p.pushes - 1) as f64 * eb.distance_for(eb.max_velocity).unwrap() * 1.0001).unwrap().pushes == p.pushes);
        let short = eb.plan(50e-6).unwrap();
        assert_eq!(short.pushes, 1);
        assert!(!short.capped);
    }

    #[test]
    fn rejects_bad_input() {
        let mut eb = thesis(1.0, None);
        assert!(eb.velocity_for(-1.0).is_err());
        assert!(eb.velocity_for(f64::NAN).is_err());
        eb.restitution = 1.5;
        assert!(eb.velocity_for(1e-3).is_err());
    }
}
