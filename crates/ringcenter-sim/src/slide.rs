//! The slide's motion board: reference generation (velocity mode, trapezoids, streamed
//! profiles, stops), a critically damped 2nd-order reference prefilter that gives the
//! thesis's 825 Hz tracking bandwidth, and a PID position loop with acceleration feedforward
//! at the board's servo rate (thesis ch. 3, eq. 3.18, Table 3.2). The loop's triple pole sets
//! how far contact forces push the carriage off its reference (the following error while
//! pushing). The carriage itself is integrated by the plant.

use crate::params::SlideParams;
use ringcenter_core::motion::ReferenceGenerator;

#[derive(Debug, Clone, PartialEq)]
pub struct MotionBoard {
    pub reference: ReferenceGenerator,
    /// Prefilter state: filtered reference position and velocity.
    xf: f64,
    vf: f64,
    /// Exact ZOH discretisation of the prefilter over one servo period.
    phi: [[f64; 2]; 2],
    gamma: [f64; 2],
    kp: f64,
    kv: f64,
    ki: f64,
    integral: f64,
    last_measured: f64,
    last_xf: f64,
    /// Motor force held over the present servo period, N.
    pub force: f64,
}

impl MotionBoard {
    pub fn new(p: &SlideParams, position: f64) -> Self {
        let (w, t) = (p.prefilter_omega, p.servo_period);
        let e = (-w * t).exp();
        let phi = [[e * (1.0 + w * t), e * t], [-w * w * t * e, e * (1.0 - w * t)]];
        let gamma = [1.0 - phi[0][0], -phi[1][0]];
        // Triple pole at -w_c: m s^3 + kv s^2 + kp s + ki = m (s + w_c)^3.
        let wc = p.loop_omega;
        MotionBoard {
            reference: ReferenceGenerator::new(position),
            xf: position,
            vf: 0.0,
            phi,
            gamma,
            kp: 3.0 * p.mass * wc * wc,
            kv: 3.0 * p.mass * wc,
            ki: p.mass * wc * wc * wc,
            integral: 0.0,
            last_measured: position,
            last_xf: position,
            force: 0.0,
        }
    }

    /// One servo period: sample the encoder, update the loop, hold the new motor force; then
    /// advance the reference to the next period.
    pub fn update(&mut self, p: &SlideParams, measured: f64) {
        let t = p.servo_period;
        let r = self.reference.position();
        // Advance the prefilter first: the feedforward acceleration is the filtered
        // reference's mean acceleration over the coming period, which a force held over that
        // period can actually follow. (Its instantaneous value at the period's start swings
        // with the reference's zero-order hold and would kick the carriage at every change
        // of slope.)
        let (x, v) = (self.xf, self.vf);
        self.xf = self.phi[0][0] * x + self.phi[0][1] * v + self.gamma[0] * r;
        self.vf = self.phi[1][0] * x + self.phi[1][1] * v + self.gamma[1] * r;
        let af = (self.vf - v) / t;
        // The encoder's first difference is the mean velocity over the last period; compare
        // it with the filtered reference's mean over the same period, not its value now.
        let v_meas = (measured - self.last_measured) / t;
        let v_ref = (x - self.last_xf) / t;
        self.last_measured = measured;
        self.last_xf = x;
        let e = x - measured;
        self.integral += e * t;
        self.force = p.mass * af + self.kv * (v_ref - v_meas) + self.kp * e + self.ki * self.integral;
        self.reference.step(t);
    }

    /// Re-centre the loop on the present position (after activation or a reset).
    pub fn reset(&mut self, position: f64) {
        self.reference.reset(position);
        self.xf = position;
        self.vf = 0.0;
        self.integral = 0.0;
        self.last_measured = position;
        self.last_xf = position;
        self.force = 0.0;
    }

    /// Filtered reference, for the oracle's following error.
    pub fn filtered_reference(&self) -> f64 {
        self.xf
    }
}
