//! The slide's position loop as the planner's reaction model sees it (thesis ch. 3, eq. 3.18,
//! Table 3.2; SEED-NOTES sections 4 and 9): the pusher is not a kinematic path but a carriage
//! of known mass held on its reference by the motion board's PID, so a contact force pushes it
//! back off the path and the loop's compliance takes part in the impact and the stick-slip.
//!
//! The controller legitimately knows this structure and its nominal gains: the station preset
//! gives the carriage mass, the servo rate and the stiffness bandwidth the board is tuned to
//! (a triple pole at -w_c: m s^3 + kv s^2 + kp s + ki = m (s + w_c)^3). Only the part's
//! friction is unknown. The board runs a per-sample PID: at each tick it reads the encoder,
//! compares it with the reference, integrates the error, differences it for the rate term,
//! and holds the new force over the coming period; its acceleration feedforward makes the
//! unloaded carriage follow the reference, so under load only the deviation u = reference -
//! carriage obeys m u'' = F_contact - F_pid (the model the loop's linearity allows).

use super::{positive, PlanningError};
use serde::Serialize;
use std::f64::consts::TAU;

/// Carriage mass and the board's per-sample PID gains.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct ServoSlide {
    /// Moving mass of the carriage with the pusher, kg.
    pub mass: f64,
    /// Proportional gain, N/m.
    pub kp: f64,
    /// Rate gain on the first difference of the error, N s/m.
    pub kv: f64,
    /// Integral gain, N/(m s).
    pub ki: f64,
    /// Servo period, s.
    pub period: f64,
}

impl ServoSlide {
    /// The board's tuning from the station preset: a triple pole at 2 pi `bandwidth_hz` for a
    /// carriage of `mass` kg, sampled at `servo_rate_hz` (kp = 3 m w^2, kv = 3 m w, ki = m w^3).
    pub fn triple_pole(mass: f64, bandwidth_hz: f64, servo_rate_hz: f64) -> Result<ServoSlide, PlanningError> {
        let m = positive("slide mass", mass)?;
        let w = TAU * positive("stiffness bandwidth", bandwidth_hz)?;
        let period = 1.0 / positive("servo rate", servo_rate_hz)?;
        let s = ServoSlide { mass: m, kp: 3.0 * m * w * w, kv: 3.0 * m * w, ki: m * w * w * w, period };
        s.validate()?;
        Ok(s)
    }

    pub fn validate(&self) -> Result<(), PlanningError> {
        positive("slide mass", self.mass)?;
        positive("slide kp", self.kp)?;
        positive("slide kv", self.kv)?;
        super::non_negative("slide ki", self.ki)?;
        positive("servo period", self.period)?;
        Ok(())
    }
}

/// The board's discrete PID state over a push (integral and last error).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PidState {
    integral: f64,
    last: f64,
}

impl PidState {
    /// One servo tick on the deviation `u` (m, positive: carriage behind its reference):
    /// the force to hold over the next period, N. The same order as the board: integrate the
    /// error over the period just ended, then add the rate and proportional terms.
    pub fn tick(&mut self, s: &ServoSlide, u: f64) -> f64 {
        self.integral += u * s.period;
        let rate = (u - self.last) / s.period;
        self.last = u;
        s.kp * u + s.kv * rate + s.ki * self.integral
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triple_pole_gains_of_the_prototype() {
        // Thesis prototype preset: 4 kg carriage, 50 Hz stiffness bandwidth, 5 kHz servo:
        // kp = 3 m w^2 = 1.184 N/um (docs/shaping.md).
        let s = ServoSlide::triple_pole(4.0, 50.0, 5000.0).unwrap();
        assert!((s.kp - 1.1844e6).abs() < 1e2, "{}", s.kp);
        assert!((s.ki / s.mass - (TAU * 50.0f64).powi(3)).abs() < 1.0);
        assert!(ServoSlide::triple_pole(4.0, f64::NAN, 5000.0).is_err());
        assert!(ServoSlide::triple_pole(0.0, 50.0, 5000.0).is_err());
    }

    #[test]
    fn a_steady_load_is_carried_by_the_integral() {
        // A constant deviation: the integral grows by u T each tick.
        let s = ServoSlide::triple_pole(4.0, 50.0, 5000.0).unwrap();
        let mut pid = PidState::default();
        let f1 = pid.tick(&s, 1e-6);
        let f2 = pid.tick(&s, 1e-6);
        assert!((f2 - f1 - (s.ki * 1e-6 * s.period - s.kv * 1e-6 / s.period)).abs() < 1e-9);
    }
}
