//! The ball-screw table's dynamics (PPR paper Fig 2b, eq. 1; SEED-NOTES sections 8 and 9).
//!
//! State: motor angle theta, speed omega, armature current i and the friction contact's
//! bristle deflection z (rad). Equations, with the amplifier input u held over each
//! controller sample (zero-order hold) and cut at the amplifier's saturation:
//!   L di/dt = K_A u - R i - K_B omega            (i = (K_A u - K_B omega) / R when L = 0)
//!   J domega/dt = K_T i - D(sign omega) omega - T_f
//! The preset takes L = 0, the paper's eq. 1, with which Table 1's J and D were identified:
//! with L = 1.1 mH on top, a pulse's current outlasts it by 2 ms, the table stops while the
//! contact still carries that torque, and the contact springs the table back as it decays
//! (the backward limit cycles of ppr4; docs/pointing.md, ppr5).
//! Friction has explicit modes, as the planar twin's part on its table (`crate::plant`):
//! - stuck (presliding): T_f = sigma_0 z + sigma_1 dz/dt with the elasto-plastic rate taken
//!   against the static level (core `ElastoPlastic::presliding_rate`), so the contact holds
//!   up to T_s in full however fast or slowly it is loaded, and a held load does not creep;
//!   elastic while it transmits under 0.4 T_s (preset; Dupont's z_ba < T_c / sigma_0), partly
//!   plastic above, so a pulse that does not break the contact away still leaves some of its
//!   presliding travel instead of springing all of it back;
//! - breakaway when the transmitted torque sigma_0 |z| + sigma_1 |omega| reaches T_s;
//! - sliding: Fig 1's levels with a Stribeck fall between them,
//!   T_f = sign(omega) [T_c + (T_s - T_c) exp(-(omega / omega_s)^2)] (viscous D apart), the
//!   Stribeck velocity from the preset (1 mm/s, LuGre's canonical value;
//!   the paper gives none, docs/pointing.md);
//! - back to stuck when omega crosses zero with the motor torque within T_s; the contact
//!   then carries exactly that torque (z = K_T i / sigma_0), as Fig 1's law has friction
//!   balance the load at rest; otherwise the table slides on the other way.
//!
//! Switches are tested at the end of every RK4 step (50 us): a stop is placed at most one
//! step late, with |omega| then below J^-1 T_s dt (table speed under 11 um/s, position
//! error under 0.3 nm), and breakaway overshoots T_s by at most one step's torque increment.
//! Table position y = G_r theta. The friction levels are scaled by a seeded field along the
//! travel, so identical pulses move the table by different amounts (Fig 9-11). Fixed-step
//! RK4: the stiffest rate is the presliding oscillator's, sqrt(K_s / J) ~ 190 rad/s with
//! the bristle's damping; 50 us steps are checked against 10 us in the tests.

use super::params::BallScrewParams;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// The table left its mechanical travel.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("the table left its travel of {travel_mm} mm at {position_mm:.4} mm (t = {time_s:.4} s)")]
pub struct OutOfTravel {
    pub position_mm: f64,
    pub travel_mm: f64,
    pub time_s: f64,
}

/// The simulated ball-screw table.
#[derive(Debug, Clone)]
pub struct BallScrew {
    p: BallScrewParams,
    /// Friction scale at grid nodes spaced `breakaway_correlation` along the travel.
    field: Vec<f64>,
    theta: f64,
    omega: f64,
    current: f64,
    z: f64,
    mode: Mode,
    time: f64,
    /// Amplifier input applied over the present sample, V (after saturation).
    input: f64,
}

/// The contact's friction mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mode {
    /// Has not slipped since it last stuck: a presliding spring carries the load.
    Stuck,
    /// Slipping in the direction `dir` (+1 forward, -1 backward) under Fig 1's law.
    Sliding { dir: f64 },
}

#[derive(Clone, Copy)]
struct State {
    theta: f64,
    omega: f64,
    current: f64,
    z: f64,
}

impl BallScrew {
    /// A table at rest at home with a relaxed contact; `rng` draws the breakaway field.
    pub fn new(p: BallScrewParams, rng: &mut ChaCha8Rng) -> BallScrew {
        let nodes = (p.travel / p.breakaway_correlation).ceil() as usize + 2;
        let field = if p.breakaway_spread > 0.0 { (0..nodes).map(|_| 1.0 + p.breakaway_spread * rng.gen_range(-1.0..=1.0)).collect() } else { vec![1.0; 2] };
        let theta = p.home / p.screw_ratio;
        BallScrew { p, field, theta, omega: 0.0, current: 0.0, z: 0.0, mode: Mode::Stuck, time: 0.0, input: 0.0 }
    }

    pub fn params(&self) -> &BallScrewParams {
        &self.p
    }

    /// Friction scale at table position `y` (m): piecewise linear between the field's nodes.
    pub fn friction_scale(&self, y: f64) -> f64 {
        if self.field.len() == 2 {
            return self.field[0];
        }
        let s = (y / self.p.breakaway_correlation).clamp(0.0, (self.field.len() - 2) as f64);
        let k = s.floor() as usize;
        let f = s - k as f64;
        self.field[k] * (1.0 - f) + self.field[k + 1] * f
    }

    /// Table position, m from the start of travel.
    pub fn position(&self) -> f64 {
        self.p.screw_ratio * self.theta
    }

    /// Table velocity, m/s.
    pub fn velocity(&self) -> f64 {
        self.p.screw_ratio * self.omega
    }

    /// Motor angle, rad.
    pub fn angle(&self) -> f64 {
        self.theta
    }

    /// Armature current, A.
    pub fn current(&self) -> f64 {
        self.current
    }

    /// Bristle deflection of the contact, rad.
    pub fn deflection(&self) -> f64 {
        self.z
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The contact's friction mode now.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Friction torque the contact exerts now, N m.
    pub fn friction_torque(&self) -> f64 {
        self.friction_of(self.mode, self.theta, self.omega, self.z).0
    }

    /// Friction torque and bristle rate in `mode` at angle `theta`, speed `omega`, deflection `z`.
    fn friction_of(&self, mode: Mode, theta: f64, omega: f64, z: f64) -> (f64, f64) {
        let f = &self.p.friction;
        let scale = self.friction_scale(self.p.screw_ratio * theta);
        match mode {
            Mode::Stuck => {
                let zd = f.presliding_rate(z, omega, scale);
                (f.force(z, zd), zd)
            }
            Mode::Sliding { dir } => {
                // The mode's direction, not sign(omega): RK4's stages near a stop must not
                // see the friction flip (the stop is a mode switch, handled after the step).
                let x = (omega * dir).max(0.0) / f.stribeck_velocity;
                let (fs, fc) = (f.static_level.of(dir) * scale, f.coulomb.of(dir) * scale);
                (dir * (fc + (fs - fc) * (-x * x).exp()), 0.0)
            }
        }
    }

    /// Motor torque at rest, N m (the load the contact must hold to stay stuck).
    fn motor_torque_at_rest(&self) -> f64 {
        let p = &self.p;
        if p.inductance > 0.0 {
            p.torque_constant * self.current
        } else {
            p.torque_constant * p.amplifier_gain * self.input / p.resistance
        }
    }

    /// Mode switches at the end of an RK4 step (see the module header).
    fn switch_modes(&mut self) {
        let f = self.p.friction;
        let scale = self.friction_scale(self.position());
        match self.mode {
            Mode::Stuck => {
                if f.breaks_away(self.z, self.omega, scale) {
                    self.mode = Mode::Sliding { dir: self.omega.signum() };
                }
            }
            Mode::Sliding { dir } => {
                if self.omega * dir <= 0.0 {
                    self.omega = 0.0;
                    let load = self.motor_torque_at_rest();
                    if load.abs() <= f.static_level.of(load) * scale {
                        self.mode = Mode::Stuck;
                        self.z = load / f.stiffness.of(load);
                    } else {
                        self.mode = Mode::Sliding { dir: load.signum() };
                    }
                }
            }
        }
    }

    /// A micro-slip: the table and the contact jump by `dy` (m) together, the contact's
    /// deflection (and so its load) unchanged, as when an asperity junction gives way.
    pub fn inject_slip(&mut self, dy: f64) {
        self.theta += dy / self.p.screw_ratio;
    }

    fn derivative(&self, s: State) -> State {
        let p = &self.p;
        let voltage = p.amplifier_gain * self.input;
        let (current, di) = if p.inductance > 0.0 {
            (s.current, (voltage - p.resistance * s.current - p.back_emf * s.omega) / p.inductance)
        } else {
            ((voltage - p.back_emf * s.omega) / p.resistance, 0.0)
        };
        let (tf, zd) = self.friction_of(self.mode, s.theta, s.omega, s.z);
        let domega = (p.torque_constant * current - p.viscous.of(s.omega) * s.omega - tf) / p.inertia;
        State { theta: s.omega, omega: domega, current: di, z: zd }
    }

    /// Advance one controller sample with amplifier input `u` (V) held.
    pub fn step(&mut self, u: f64) -> Result<(), OutOfTravel> {
        let max = self.p.amplifier_max_input;
        // The amplifier saturates; a NaN command (a broken law) is treated as no drive.
        self.input = if u.is_nan() { 0.0 } else { u.clamp(-max, max) };
        let dt = self.p.period() / self.p.substeps as f64;
        for _ in 0..self.p.substeps {
            let s = State { theta: self.theta, omega: self.omega, current: self.current, z: self.z };
            let add = |a: State, k: State, h: f64| State {
                theta: a.theta + h * k.theta,
                omega: a.omega + h * k.omega,
                current: a.current + h * k.current,
                z: a.z + h * k.z,
            };
            let k1 = self.derivative(s);
            let k2 = self.derivative(add(s, k1, 0.5 * dt));
            let k3 = self.derivative(add(s, k2, 0.5 * dt));
            let k4 = self.derivative(add(s, k3, dt));
            let h = dt / 6.0;
            self.theta += h * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta);
            self.omega += h * (k1.omega + 2.0 * k2.omega + 2.0 * k3.omega + k4.omega);
            self.current += h * (k1.current + 2.0 * k2.current + 2.0 * k3.current + k4.current);
            self.z += h * (k1.z + 2.0 * k2.z + 2.0 * k3.z + k4.z);
            self.switch_modes();
        }
        if self.p.inductance == 0.0 {
            self.current = (self.p.amplifier_gain * self.input - self.p.back_emf * self.omega) / self.p.resistance;
        }
        self.time += self.p.period();
        let y = self.position();
        if !(0.0..=self.p.travel).contains(&y) {
            return Err(OutOfTravel { position_mm: y * 1e3, travel_mm: self.p.travel * 1e3, time_s: self.time });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn plant() -> BallScrew {
        BallScrew::new(BallScrewParams::paper(0.0).unwrap().uniform(), &mut ChaCha8Rng::seed_from_u64(1))
    }

    #[test]
    fn holds_below_breakaway_without_creep() {
        // 90 % of the forward breakaway command, held: presliding, then no motion at all.
        let mut b = plant();
        let u = 0.9 * b.params().breakaway_command(1.0);
        for _ in 0..250 {
            b.step(u).unwrap();
        }
        let y1 = b.position();
        for _ in 0..250 {
            b.step(u).unwrap();
        }
        let moved = b.position() - b.params().home;
        assert!(moved > 0.5e-6 && moved < 6e-6, "presliding {moved}");
        assert!((b.position() - y1).abs() < 1e-10, "crept {} m in 1 s", b.position() - y1);
    }

    #[test]
    fn slides_above_breakaway() {
        let mut b = plant();
        let u = 1.2 * b.params().breakaway_command(-1.0);
        for _ in 0..50 {
            b.step(-u).unwrap();
        }
        assert!(b.params().home - b.position() > 50e-6);
    }

    #[test]
    fn fifty_us_steps_agree_with_ten_us() {
        // A pulse of 0.1 V for 20 ms from rest, then nothing: the fixed step changes the rest
        // position by far less than the sensor's resolution.
        let run = |substeps: usize| {
            let mut p = BallScrewParams::paper(0.0).unwrap();
            p.substeps = substeps;
            let mut b = BallScrew::new(p, &mut ChaCha8Rng::seed_from_u64(3));
            for k in 0..100 {
                b.step(if k < 5 { 0.1 } else { 0.0 }).unwrap();
            }
            b.position()
        };
        let (a, b) = (run(80), run(400));
        assert!((a - b).abs() < 0.02e-6, "{a} {b}");
    }
}
