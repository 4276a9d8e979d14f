//! Motion-board reference generation: velocity mode, trapezoidal moves from any starting
//! velocity, streamed velocity profiles, controlled and emergency stops (thesis ch. 3,
//! Fig 5.3; eq. 5.9-5.16 for the trapezoid's timing).
//!
//! The generator is kinematic: it produces the reference position, velocity and
//! acceleration that the board's position and velocity loops then track. Within one call
//! of [`ReferenceGenerator::step`] the acceleration is piecewise constant, so positions are
//! integrated exactly.

use std::collections::VecDeque;

/// A trapezoidal (or triangular) move from (p0, v0) to rest at a target: accelerate or
/// decelerate at `accel` to the plateau, cruise, decelerate to rest. Times are from the start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trapezoid {
    p0: f64,
    v0: f64,
    /// Direction of travel after the first phase, +1 or -1.
    dir: f64,
    /// Plateau speed (magnitude).
    vp: f64,
    accel: f64,
    t1: f64,
    t2: f64,
    t3: f64,
}

impl Trapezoid {
    /// Plan a move from position `p0` moving at `v0` to rest at `target`, plateau speed at most
    /// `vmax` and acceleration `accel` (both > 0).
    pub fn new(p0: f64, v0: f64, target: f64, vmax: f64, accel: f64) -> Trapezoid {
        let d = target - p0;
        // Direction to travel once the present velocity is accounted for: if stopping from
        // v0 would already pass the target, the move turns back.
        let stop = v0 * v0.abs() / (2.0 * accel);
        let dir = if d - stop >= 0.0 { 1.0 } else { -1.0 };
        let s = dir * d; // distance to go in the travel direction, >= u0^2 / 2a if u0 > 0
        let u0 = dir * v0; // present velocity along it (negative when moving away)
                           // Peak of a triangular profile; it is never below u0 (see the choice of dir), so the
                           // first phase accelerates unless the slide already moves faster than `vmax`.
        let v_tri = ((2.0 * accel * s + u0 * u0) / 2.0).max(0.0).sqrt();
        let vp = v_tri.min(vmax);
        let t1 = (vp - u0).abs() / accel;
        let d1 = (u0 + vp) / 2.0 * t1;
        let d3 = vp * vp / (2.0 * accel);
        let t2 = if vp > 0.0 { ((s - d1 - d3) / vp).max(0.0) } else { 0.0 };
        let t3 = vp / accel;
        Trapezoid { p0, v0, dir, vp, accel, t1, t2: t1 + t2, t3: t1 + t2 + t3 }
    }

    /// Total duration, s.
    pub fn duration(&self) -> f64 {
        self.t3
    }

    /// Position, velocity and acceleration at time `t` from the start.
    pub fn sample(&self, t: f64) -> (f64, f64, f64) {
        let a = self.accel;
        let u0 = self.dir * self.v0;
        let a1 = if self.vp >= u0 { a } else { -a };
        let (s, u, acc) = if t <= 0.0 {
            (0.0, u0, 0.0)
        } else if t < self.t1 {
            (u0 * t + 0.5 * a1 * t * t, u0 + a1 * t, a1)
        } else {
            let s1 = (u0 + self.vp) / 2.0 * self.t1;
            if t < self.t2 {
                (s1 + self.vp * (t - self.t1), self.vp, 0.0)
            } else {
                let s2 = s1 + self.vp * (self.t2 - self.t1);
                if t < self.t3 {
                    let tau = t - self.t2;
                    (s2 + self.vp * tau - 0.5 * a * tau * tau, self.vp - a * tau, -a)
                } else {
                    let tau = self.t3 - self.t2;
                    (s2 + self.vp * tau - 0.5 * a * tau * tau, 0.0, 0.0)
                }
            }
        };
        (self.p0 + self.dir * s, self.dir * u, self.dir * acc)
    }
}

/// What the reference generator is doing.
#[derive(Debug, Clone, PartialEq)]
enum Mode {
    Hold,
    Velocity {
        target: f64,
        accel: f64,
    },
    Move {
        profile: Trapezoid,
        elapsed: f64,
    },
    /// Velocity samples still to play, each reached linearly over one `period`; `into` is the
    /// time already spent in the front sample.
    Stream {
        queue: VecDeque<f64>,
        period: f64,
        from: f64,
        into: f64,
    },
    Stopping {
        decel: f64,
        then_disable: bool,
    },
    Disabled,
}

/// Kinematic reference of a motion board axis: position, velocity, acceleration.
#[derive(Debug, Clone, PartialEq)]
pub struct ReferenceGenerator {
    pos: f64,
    vel: f64,
    acc: f64,
    mode: Mode,
    done: bool,
    /// The last stream's queue, emptied, kept for the next: a board's stream buffer is
    /// allocated once, and so is this one (a servo thread that plays a stream allocates
    /// nothing once the queue has held the longest stream).
    spare: VecDeque<f64>,
}

/// Samples of room the first stream queue is made with (4 s at 1 kHz).
const STREAM_ROOM: usize = 4096;

/// What the generator reports about its current activity (mirrors the hardware's modes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceMode {
    Hold,
    Velocity,
    Move,
    Stream,
    Stopping,
    EmergencyStop,
    Disabled,
}

impl ReferenceGenerator {
    /// At rest, holding `pos`.
    pub fn new(pos: f64) -> Self {
        ReferenceGenerator { pos, vel: 0.0, acc: 0.0, mode: Mode::Hold, done: true, spare: VecDeque::with_capacity(STREAM_ROOM) }
    }

    /// At rest again, holding `pos`, with the stream queue kept.
    pub fn reset(&mut self, pos: f64) {
        self.set_mode(Mode::Hold);
        *self = ReferenceGenerator { pos, vel: 0.0, acc: 0.0, mode: Mode::Hold, done: true, spare: std::mem::take(&mut self.spare) };
    }

    /// Change mode, keeping a stream's queue for the next stream.
    fn set_mode(&mut self, mode: Mode) {
        if let Mode::Stream { mut queue, .. } = std::mem::replace(&mut self.mode, mode) {
            queue.clear();
            self.spare = queue;
        }
    }
    pub fn position(&self) -> f64 {
        self.pos
    }
    pub fn velocity(&self) -> f64 {
        self.vel
    }
    pub fn acceleration(&self) -> f64 {
        self.acc
    }
    /// The last move or stream has finished (true while holding).
    pub fn motion_done(&self) -> bool {
        self.done
    }
    /// Samples of a streamed profile not yet played.
    pub fn queued(&self) -> usize {
        match &self.mode {
            Mode::Stream { queue, .. } => queue.len(),
            _ => 0,
        }
    }
    pub fn mode(&self) -> ReferenceMode {
        match &self.mode {
            Mode::Hold => ReferenceMode::Hold,
            Mode::Velocity { .. } => ReferenceMode::Velocity,
            Mode::Move { .. } => ReferenceMode::Move,
            Mode::Stream { .. } => ReferenceMode::Stream,
            Mode::Stopping { then_disable: false, .. } => ReferenceMode::Stopping,
            Mode::Stopping { then_disable: true, .. } => ReferenceMode::EmergencyStop,
            Mode::Disabled => ReferenceMode::Disabled,
        }
    }
    /// Velocity mode: ramp to `target` at `accel`.
    pub fn set_velocity(&mut self, target: f64, accel: f64) {
        if self.mode == Mode::Disabled {
            return;
        }
        self.set_mode(Mode::Velocity { target, accel });
        self.done = true;
    }
    /// Trapezoidal move from the present state to rest at `target`.
    pub fn move_to(&mut self, target: f64, vmax: f64, accel: f64) {
        if self.mode == Mode::Disabled {
            return;
        }
        let profile = Trapezoid::new(self.pos, self.vel, target, vmax, accel);
        self.set_mode(Mode::Move { profile, elapsed: 0.0 });
        self.done = false;
    }
    /// Append velocity samples played one per `period`; starts from the present velocity.
    pub fn stream(&mut self, samples: &[f64], period: f64) {
        match &mut self.mode {
            Mode::Disabled => {}
            Mode::Stream { queue, .. } => queue.extend(samples.iter().copied()),
            _ => {
                let mut queue = std::mem::take(&mut self.spare);
                queue.extend(samples.iter().copied());
                self.set_mode(Mode::Stream { queue, period, from: self.vel, into: 0.0 });
                self.done = false;
            }
        }
    }
    /// Decelerate to rest at `decel`, then hold (or disable, for an emergency stop).
    pub fn stop(&mut self, decel: f64, then_disable: bool) {
        if self.mode == Mode::Disabled {
            return;
        }
        self.set_mode(Mode::Stopping { decel, then_disable });
    }

    /// Advance by `dt`, integrating exactly under piecewise-constant acceleration.
    pub fn step(&mut self, dt: f64) {
        let mut left = dt;
        // A stream can consume several samples in one step; every other mode at most
        // switches once (to Hold or Disabled), so the loop is short.
        while left > 0.0 {
            left = match &mut self.mode {
                Mode::Hold | Mode::Disabled => {
                    self.vel = 0.0;
                    self.acc = 0.0;
                    0.0
                }
                Mode::Velocity { target, accel } => {
                    let (t, a) = (*target, *accel);
                    self.ramp_toward(t, a, left);
                    0.0
                }
                Mode::Move { profile, elapsed } => {
                    *elapsed += left;
                    let (p, v, a) = profile.sample(*elapsed);
                    self.pos = p;
                    self.vel = v;
                    self.acc = a;
                    if *elapsed >= profile.duration() {
                        self.set_mode(Mode::Hold);
                        self.done = true;
                    }
                    0.0
                }
                Mode::Stream { queue, period, from, into } => match queue.front().copied() {
                    None => {
                        // Ran dry: a profile should end at rest; if not, stop at the rate
                        // its last step implied rather than jump.
                        self.done = true;
                        self.set_mode(if self.vel == 0.0 { Mode::Hold } else { Mode::Stopping { decel: f64::INFINITY, then_disable: false } });
                        left
                    }
                    Some(v_next) => {
                        let a = (v_next - *from) / *period;
                        let tau = (*period - *into).min(left);
                        self.pos += self.vel * tau + 0.5 * a * tau * tau;
                        self.vel += a * tau;
                        self.acc = a;
                        *into += tau;
                        if *into >= *period * (1.0 - 1e-12) {
                            self.vel = v_next;
                            *from = v_next;
                            *into = 0.0;
                            queue.pop_front();
                        }
                        left - tau
                    }
                },
                Mode::Stopping { decel, then_disable } => {
                    let then_disable = *then_disable;
                    let decel = *decel;
                    let rest = if decel.is_finite() {
                        self.ramp_toward(0.0, decel, left)
                    } else {
                        self.vel = 0.0;
                        self.acc = 0.0;
                        left
                    };
                    if self.vel == 0.0 {
                        self.done = true;
                        self.set_mode(if then_disable { Mode::Disabled } else { Mode::Hold });
                    }
                    if rest > 0.0 && self.vel == 0.0 {
                        rest
                    } else {
                        0.0
                    }
                }
            };
        }
    }

    /// Change velocity toward `target` at `accel` for at most `dt`; returns the time left
    /// after the target was reached (0 if it was not).
    fn ramp_toward(&mut self, target: f64, accel: f64, dt: f64) -> f64 {
        let dv = target - self.vel;
        let a = accel.copysign(dv);
        let t_reach = dv.abs() / accel;
        if t_reach >= dt {
            self.pos += self.vel * dt + 0.5 * a * dt * dt;
            self.vel += a * dt;
            self.acc = a;
            0.0
        } else {
            self.pos += self.vel * t_reach + 0.5 * a * t_reach * t_reach + target * (dt - t_reach);
            self.vel = target;
            self.acc = 0.0;
            dt - t_reach
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_from_rest_takes_d_over_v_plus_v_over_a() {
        // Thesis eq. 5.9-5.16: a trapezoid of distance D, plateau V, acceleration a takes
        // D/V + V/a.
        let t = Trapezoid::new(0.0, 0.0, 0.01, 0.05, 2.56);
        assert!((t.duration() - (0.01 / 0.05 + 0.05 / 2.56)).abs() < 1e-12);
        let (p, v, _) = t.sample(t.duration());
        assert!((p - 0.01).abs() < 1e-15 && v == 0.0);
    }

    #[test]
    fn trapezoid_from_motion_reaches_target_at_rest() {
        for &(v0, target) in &[(0.05, 0.02), (0.05, -0.01), (-0.03, 0.004), (0.1, 0.001), (0.2, 0.5)] {
            let t = Trapezoid::new(0.0, v0, target, 0.12, 2.56);
            let (p, v, _) = t.sample(t.duration());
            assert!((p - target).abs() < 1e-12, "v0 {v0} target {target}: ended at {p}");
            assert_eq!(v, 0.0);
            // Velocity is continuous at the start.
            let (_, v_start, _) = t.sample(1e-12);
            assert!((v_start - v0).abs() < 1e-9);
        }
    }

    #[test]
    fn generator_stream_integrates_exactly() {
        let mut g = ReferenceGenerator::new(0.0);
        // 0 -> 0.01 m/s over 10 ms, hold 10 ms, back to 0 over 10 ms: 0.2 mm in all.
        let mut samples = vec![];
        for k in 1..=10 {
            samples.push(0.001 * k as f64);
        }
        samples.extend(std::iter::repeat(0.01).take(10));
        for k in (0..10).rev() {
            samples.push(0.001 * k as f64);
        }
        g.stream(&samples, 0.001);
        for _ in 0..77 {
            g.step(0.0005);
        }
        assert!(g.motion_done());
        assert!((g.position() - 0.0002).abs() < 1e-15, "{}", g.position());
    }

    #[test]
    fn generator_stops_at_the_given_rate() {
        let mut g = ReferenceGenerator::new(0.0);
        g.set_velocity(0.1, 2.56);
        for _ in 0..100 {
            g.step(0.001);
        }
        assert_eq!(g.velocity(), 0.1);
        let p = g.position();
        g.stop(2.56, false);
        for _ in 0..100 {
            g.step(0.001);
        }
        assert_eq!(g.mode(), ReferenceMode::Hold);
        assert!((g.position() - p - 0.1 * 0.1 / (2.0 * 2.56)).abs() < 1e-12);
    }
}
