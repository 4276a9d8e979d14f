//! Spindle speed under the centrifugal slip limit (thesis eq. 3.7-3.9, SEED-NOTES section 1).
//!
//! A part held by friction alone sticks while m w^2 d < mu_s m g, so w_c = sqrt(mu_s g / d).
//! The cycle turns as fast as that allows with a safety factor on the nominal friction (the
//! true mu is not known), which lets the table speed up as the offset falls, within the
//! station's limits. The table's angular acceleration adds a tangential inertial force
//! m (dw/dt) d, so [`max_angular_accel`] bounds it by the same friction budget.

use super::{non_negative, positive, PlanningError, G};
use serde::Serialize;

/// Centrifugal slip limit w_c = sqrt(mu g / d), rad/s (infinite at d = 0). Eq. 3.8.
pub fn centrifugal_limit(mu_static: f64, offset: f64) -> f64 {
    if offset <= 0.0 {
        f64::INFINITY
    } else {
        (mu_static * G / offset).sqrt()
    }
}

/// How the cycle picks the spindle speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpindleRule {
    /// Nominal static friction coefficient of the part.
    pub mu_static: f64,
    /// Divides mu_static before the limit is taken (>= 1).
    pub safety_factor: f64,
    /// Slowest useful speed, rad/s (a part that cannot turn this fast without slipping is a
    /// planning error, not a silent clamp).
    pub min_speed: f64,
    /// Station's speed limit (or the cycle's working maximum), rad/s.
    pub max_speed: f64,
}

/// Which limit set the chosen speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedBound {
    Centrifugal,
    Station,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpindleChoice {
    /// Commanded speed, rad/s.
    pub speed: f64,
    /// sqrt(mu_s g / d) with the nominal mu_s, rad/s.
    pub centrifugal_limit: f64,
    /// The same with mu_s / safety_factor, rad/s.
    pub safe_limit: f64,
    pub bound: SpeedBound,
}

impl SpindleRule {
    fn validate(&self) -> Result<(), PlanningError> {
        positive("mu_static", self.mu_static)?;
        let sf = positive("safety_factor", self.safety_factor)?;
        if sf < 1.0 {
            return Err(PlanningError::OutOfRange { name: "safety_factor", value: sf, min: 1.0, max: f64::INFINITY });
        }
        non_negative("min_speed", self.min_speed)?;
        let max = positive("max_speed", self.max_speed)?;
        if self.min_speed > max {
            return Err(PlanningError::OutOfRange { name: "min_speed", value: self.min_speed, min: 0.0, max });
        }
        Ok(())
    }

    /// Speed for a part at `offset` (m): the safe centrifugal limit, at most the station's.
    pub fn choose(&self, offset: f64) -> Result<SpindleChoice, PlanningError> {
        self.validate()?;
        let d = non_negative("offset", offset)?;
        let nominal = centrifugal_limit(self.mu_static, d);
        let safe = centrifugal_limit(self.mu_static / self.safety_factor, d);
        if safe < self.min_speed {
            return Err(PlanningError::SpindleTooSlow { limit: safe, offset: d, min_speed: self.min_speed });
        }
        let (speed, bound) = if safe >= self.max_speed { (self.max_speed, SpeedBound::Station) } else { (safe, SpeedBound::Centrifugal) };
        Ok(SpindleChoice { speed, centrifugal_limit: nominal, safe_limit: safe, bound })
    }

    /// Largest angular acceleration at `speed` (rad/s) and `offset` (m) keeping the vector sum
    /// of centrifugal and tangential inertial forces within mu_s g / safety_factor per unit
    /// mass, rad/s^2 (0 if the speed alone uses the budget; infinite at d = 0).
    pub fn max_angular_accel(&self, speed: f64, offset: f64) -> Result<f64, PlanningError> {
        self.validate()?;
        let d = non_negative("offset", offset)?;
        let budget = self.mu_static / self.safety_factor * G;
        Ok(max_angular_accel(budget, speed, d))
    }
}

fn max_angular_accel(budget: f64, w: f64, d: f64) -> f64 {
    if d <= 0.0 {
        return f64::INFINITY;
    }
    let radial = w * w * d;
    if radial >= budget {
        0.0
    } else {
        (budget * budget - radial * radial).sqrt() / d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const RPM: f64 = 2.0 * PI / 60.0;

    #[test]
    fn thesis_example_42_3_rpm() {
        // Thesis eq. 3.9: mu_s = 0.05, d = 25 mm gives 42.3 rpm.
        let w = centrifugal_limit(0.05, 0.025);
        assert!((w / RPM - 42.3).abs() < 0.05, "{} rpm", w / RPM);
    }

    #[test]
    fn speed_rises_as_offset_falls_within_limits() {
        let rule = SpindleRule { mu_static: 0.15, safety_factor: 3.0, min_speed: 5.0 * RPM, max_speed: 60.0 * RPM };
        let mut last = 0.0;
        for &d in &[20e-3, 10e-3, 5e-3, 1e-3, 1e-4, 0.0] {
            let c = rule.choose(d).unwrap();
            assert!(c.speed >= last && c.speed <= rule.max_speed);
            assert!(c.speed <= c.safe_limit && c.safe_limit <= c.centrifugal_limit);
            last = c.speed;
        }
        assert_eq!(rule.choose(0.0).unwrap().bound, SpeedBound::Station);
        let slow = SpindleRule { min_speed: 59.0 * RPM, ..rule };
        assert!(matches!(slow.choose(20e-3), Err(PlanningError::SpindleTooSlow { .. })));
        assert!(rule.choose(-1.0).is_err());
        assert!(SpindleRule { safety_factor: 0.5, ..rule }.choose(1e-3).is_err());
    }

    #[test]
    fn acceleration_budget_shrinks_with_speed() {
        let rule = SpindleRule { mu_static: 0.15, safety_factor: 2.0, min_speed: 0.0, max_speed: 10.0 };
        let d = 10e-3;
        let a0 = rule.max_angular_accel(0.0, d).unwrap();
        assert!((a0 - 0.075 * G / d).abs() < 1e-9);
        let wc = centrifugal_limit(0.075, d);
        assert!(rule.max_angular_accel(0.5 * wc, d).unwrap() < a0);
        assert_eq!(rule.max_angular_accel(wc * 1.01, d).unwrap(), 0.0);
    }
}
