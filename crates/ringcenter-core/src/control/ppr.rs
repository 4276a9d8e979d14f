//! The proportional-pulse-ramp (PPR) pointing law (PPR paper sec. 3, Table 2, Fig 6 and 7;
//! SEED-NOTES section 8).
//!
//! The (e, y') plane is split into four regions, decided anew at every sample from the error
//! and the first-difference velocity (eq. 6):
//! - 0, |y'| > V_s (moving): u = K_p e.
//! - I, |e| > E_p, |y'| <= V_s (stuck far from the target): u = K_p e + u_p sign(e). The pulse
//!   is one sample wide; while it fails to start the table the next sample is in region I
//!   again, so consecutive samples form a wider pulse (the variable width of sec. 3.4).
//! - II, E_r < |e| <= E_p, |y'| <= V_s (stuck within the presliding range): u = K_p e + u_r
//!   with the ramp u_r(k) = sign(e(k)) S_r + u_r(k-1) (eq. 19), which bends the contact's
//!   asperities until the table creeps into the target.
//! - III, |e| <= E_r, |y'| <= V_s (in the target): u = K_p e + u_R, the ramp held at its value
//!   on entry (eq. 31). Leaving III back into II resumes the ramp from the held value (the
//!   "second ramp" of Fig 15).
//!
//! Eq. 17 starts the ramp from zero at t = 0 of each ramp phase: the ramp is cleared by a
//! pulse (region I), which starts every new approach. After a pulse the ramp is zero, so in
//! every region-0 phase that follows a pulse the command is Table 2's u = K_p e exactly. The
//! paper does not say what happens to a ramp or hold already built when a sample reads as
//! moving (sensor noise, a micro-slip, the table creeping past a count); here the ramp stays
//! commanded (u = K_p e + u_r) until the next pulse. Dropping it would release the held
//! torque, and the contact, which carries it, would spring back by the presliding gain times
//! the hold (about 92 um/V x 40 mV = 4 um), read as motion again and chatter; the paper's Fig
//! 15 shows instead a "second ramp" that brings a 1 um overrun back within 0.2 s.

use super::{check_non_negative, check_positive, ControlError, PointingLaw};

/// Table 2's parameters, in SI and command units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PprParams {
    /// Proportional gain K_p, command per metre (paper: 1 V/mm = 1000 V/m).
    pub kp: f64,
    /// Motion threshold V_s, m/s (paper: 0.05 mm/s).
    pub motion_threshold: f64,
    /// Pulse error limit E_p, m (paper: 3 um, the presliding range).
    pub pulse_limit: f64,
    /// Target half-width E_r, m (paper: 0.5 um, half the sensor resolution).
    pub target_half_width: f64,
    /// Pulse level u_p, command units (paper: 0.1 V, twice the breakaway control).
    pub pulse_level: f64,
    /// Ramp slope S_r per sample, command units (paper: 1 mV per sample).
    pub ramp_slope: f64,
}

impl PprParams {
    /// The paper's Table 2.
    pub const PAPER: PprParams =
        PprParams { kp: 1000.0, motion_threshold: 0.05e-3, pulse_limit: 3e-6, target_half_width: 0.5e-6, pulse_level: 0.1, ramp_slope: 1e-3 };

    pub fn validate(&self) -> Result<(), ControlError> {
        check_non_negative("kp", self.kp)?;
        check_non_negative("motion_threshold", self.motion_threshold)?;
        check_positive("pulse_limit", self.pulse_limit)?;
        check_non_negative("target_half_width", self.target_half_width)?;
        check_non_negative("pulse_level", self.pulse_level)?;
        check_positive("ramp_slope", self.ramp_slope)?;
        if self.pulse_limit <= self.target_half_width {
            return Err(ControlError::Regions { e_p: self.pulse_limit, e_r: self.target_half_width });
        }
        Ok(())
    }

    /// Ramp slope for a ramp that reaches `breakaway_command` in `ramp_time` at `sample_rate`
    /// (eq. 28: S_r = u_s / (F_s T_r)).
    pub fn ramp_slope_for(breakaway_command: f64, sample_rate: f64, ramp_time: f64) -> f64 {
        breakaway_command / (sample_rate * ramp_time)
    }
}

/// The region of the (e, y') plane a sample fell in (Fig 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Region {
    /// 0: moving, proportional.
    Moving,
    /// I: stuck, far: pulse.
    Pulse,
    /// II: stuck, near: ramp.
    Ramp,
    /// III: in the target: hold.
    Hold,
}

impl Region {
    /// The paper's numbering, 0 to 3.
    pub fn number(self) -> u8 {
        match self {
            Region::Moving => 0,
            Region::Pulse => 1,
            Region::Ramp => 2,
            Region::Hold => 3,
        }
    }
}

/// The PPR law and its state.
#[derive(Debug, Clone)]
pub struct Ppr {
    params: PprParams,
    previous: Option<f64>,
    ramp: f64,
    region: Region,
    velocity: f64,
}

impl Ppr {
    pub fn new(params: PprParams) -> Result<Ppr, ControlError> {
        params.validate()?;
        Ok(Ppr { params, previous: None, ramp: 0.0, region: Region::Moving, velocity: 0.0 })
    }

    pub fn params(&self) -> &PprParams {
        &self.params
    }

    /// Region of the last sample.
    pub fn region(&self) -> Region {
        self.region
    }

    /// Ramp term u_r after the last sample.
    pub fn ramp(&self) -> f64 {
        self.ramp
    }

    /// First-difference velocity of the last sample, m/s.
    pub fn velocity(&self) -> f64 {
        self.velocity
    }
}

impl PointingLaw for Ppr {
    fn update(&mut self, target: f64, measured: f64, period: f64) -> f64 {
        let p = &self.params;
        // Eq. 6; the first sample after a reset has no previous reading and counts as at rest.
        self.velocity = match self.previous {
            Some(prev) => (measured - prev) / period,
            None => 0.0,
        };
        self.previous = Some(measured);
        let e = target - measured;
        let sign = if e > 0.0 {
            1.0
        } else if e < 0.0 {
            -1.0
        } else {
            0.0
        };
        let proportional = p.kp * e;
        self.region = if self.velocity.abs() > p.motion_threshold {
            Region::Moving
        } else if e.abs() > p.pulse_limit {
            Region::Pulse
        } else if e.abs() > p.target_half_width {
            Region::Ramp
        } else {
            Region::Hold
        };
        match self.region {
            Region::Moving => proportional + self.ramp,
            Region::Pulse => {
                self.ramp = 0.0;
                proportional + p.pulse_level * sign
            }
            Region::Ramp => {
                self.ramp += sign * p.ramp_slope;
                proportional + self.ramp
            }
            Region::Hold => proportional + self.ramp,
        }
    }

    fn reset(&mut self) {
        self.previous = None;
        self.ramp = 0.0;
        self.region = Region::Moving;
        self.velocity = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: f64 = 1.0 / 250.0;

    #[test]
    fn regions_follow_table_2() {
        let mut c = Ppr::new(PprParams::PAPER).unwrap();
        // At rest 10 um short: region I, K_p e + u_p.
        let u = c.update(10e-6, 0.0, T);
        assert_eq!(c.region(), Region::Pulse);
        assert!((u - (1000.0 * 10e-6 + 0.1)).abs() < 1e-12);
        // Still not moving next sample: the pulse widens.
        c.update(10e-6, 0.0, T);
        assert_eq!(c.region(), Region::Pulse);
        // Moving at 1 mm/s: proportional only.
        let u = c.update(10e-6, 4e-6, T);
        assert_eq!(c.region(), Region::Moving);
        assert!((u - 1000.0 * 6e-6).abs() < 1e-12);
        // Stopped 2 um short: the ramp grows 1 mV a sample.
        c.update(10e-6, 8e-6, T);
        let u1 = c.update(10e-6, 8e-6, T);
        let u2 = c.update(10e-6, 8e-6, T);
        assert_eq!(c.region(), Region::Ramp);
        assert!((u2 - u1 - 1e-3).abs() < 1e-12 && (c.ramp() - 2e-3).abs() < 1e-12, "{u1} {u2}");
        // Creeping at 0.0375 mm/s (below V_s) into the target: the ramp goes on until
        // |e| <= E_r, then holds its value.
        let mut y = 8e-6;
        while 10e-6 - y > 0.5e-6 {
            y += 0.15e-6;
            c.update(10e-6, y, T);
        }
        assert_eq!(c.region(), Region::Hold);
        let held = c.ramp();
        // Nine ramp samples on the way (e from 1.85 to 0.65 um), the tenth lands in the target.
        assert!((held - 2e-3 - 9e-3).abs() < 1e-12, "{held}");
        let u = c.update(10e-6, y, T);
        assert!((u - (1000.0 * (10e-6 - y) + held)).abs() < 1e-12);
        // It slipped back out of the target slowly: the second ramp resumes from the held value.
        c.update(10e-6, y - 0.15e-6, T);
        assert_eq!(c.region(), Region::Ramp);
        assert!((c.ramp() - held - 1e-3).abs() < 1e-12);
        // A sample that reads as moving (a slip of 1 um in 4 ms) keeps the ramp commanded.
        let y = y - 0.15e-6;
        let u = c.update(10e-6, y + 1e-6, T);
        assert_eq!(c.region(), Region::Moving);
        assert!((u - (1000.0 * (10e-6 - y - 1e-6) + held + 1e-3)).abs() < 1e-12, "{u}");
    }

    #[test]
    fn ramp_slope_of_eq_29() {
        // Eq. 29: 50 mV reached in 0.2 s at 250 Hz is 1 mV per sample.
        assert!((PprParams::ramp_slope_for(0.05, 250.0, 0.2) - 1e-3).abs() < 1e-15);
    }

    #[test]
    fn bad_parameters_are_refused() {
        let mut p = PprParams::PAPER;
        p.kp = f64::NAN;
        assert!(matches!(Ppr::new(p), Err(ControlError::OutOfRange { name: "kp", .. })));
        let mut p = PprParams::PAPER;
        p.pulse_limit = 0.4e-6;
        assert!(matches!(Ppr::new(p), Err(ControlError::Regions { .. })));
    }
}
