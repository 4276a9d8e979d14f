//! The planner's reaction model of pushing against stick-slip (thesis eq. 5.26-5.27, Fig 5.14;
//! SEED-NOTES sections 4 and 9): what the controller believes happens when the pusher meets
//! the part, from nominal parameters (not the simulator's truth).
//!
//! One dimension along the line of action: pusher (slide) position y(t) is prescribed, part
//! position x obeys m x'' = F_c - F_f with a unilateral spring-damper contact
//! F_c = k (y - x) + b (y' - x') while touching, and friction with explicit modes: stuck while
//! x' = 0 and F_c <= F_s = mu_s m g (acceleration held at zero), sliding with
//! F_f = mu_k m g + k_v x'. Mode switches are located exactly (bisection on the switching
//! function, re-integrating the step from its start), fixed-step RK4 runs within modes, and a
//! witness only fires if it was strictly on its pre-event side at the step start (the disarm
//! rule of SEED-NOTES section 9). The thesis integrated with modified Euler; this is the
//! accurate reference it asks for.
//!
//! With a [`ServoSlide`] the pusher is the slide's carriage on its position loop instead of a
//! kinematic path: the path is the loop's reference, and the contact force pushes the
//! carriage off it by the deviation u, m_c u'' = F_c - F_pid, with the board's PID force held
//! over each servo period (see [`super::servo_slide`]). The contact then meets a compliant
//! pusher: a lower impact peak at fast pushes, a coupled mode below the contact frequency.
//!
//! [`ReactionTable`] caches, per part, the predictions against push velocity so that a plan
//! costs an interpolation.

use super::servo_slide::{PidState, ServoSlide};
use super::{non_negative, positive, PlanningError, G};
use serde::Serialize;
use std::f64::consts::PI;

/// Nominal parameters of the part and contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct ReactionParams {
    pub mass: f64,
    pub mu_static: f64,
    pub mu_kinetic: f64,
    /// k_v, N s/m.
    pub viscous: f64,
    /// Contact stiffness k, N/m.
    pub stiffness: f64,
    /// Contact damping b, N s/m.
    pub damping: f64,
    /// A steady force on the part along the push, N: the probe's gauging force, which the
    /// plunger, collapsed against the pusher face, keeps pressing on the part while it slides
    /// free (0 in the thesis's model). Below the breakaway force.
    pub bias_force: f64,
    /// The slide's carriage and position loop the pusher rides on; None: the pusher follows
    /// its path exactly (the thesis's model).
    pub slide: Option<ServoSlide>,
}

impl ReactionParams {
    /// The thesis's tuned model (ch. 5): k = 1200 N/mm, b = 1 N s/mm, mu_s = 0.15, k_v = 0.1
    /// N s/mm, with mu_k = 0.75 mu_s (the thesis's observed ratio, which SEED-NOTES section 9
    /// finds reproduces its modelled peak force and free slides).
    pub fn thesis(mass: f64) -> ReactionParams {
        ReactionParams { mass, mu_static: 0.15, mu_kinetic: 0.1125, viscous: 100.0, stiffness: 1.2e6, damping: 1000.0, bias_force: 0.0, slide: None }
    }

    /// The same part with another static friction, keeping mu_k / mu_s.
    pub fn with_mu_static(&self, mu_static: f64) -> ReactionParams {
        ReactionParams { mu_static, mu_kinetic: mu_static * self.mu_kinetic / self.mu_static, ..*self }
    }

    pub fn validate(&self) -> Result<(), PlanningError> {
        positive("mass", self.mass)?;
        positive("mu_static", self.mu_static)?;
        positive("mu_kinetic", self.mu_kinetic)?;
        if self.mu_kinetic > self.mu_static {
            return Err(PlanningError::OutOfRange { name: "mu_kinetic", value: self.mu_kinetic, min: 0.0, max: self.mu_static });
        }
        non_negative("viscous", self.viscous)?;
        positive("stiffness", self.stiffness)?;
        non_negative("damping", self.damping)?;
        let b = non_negative("bias_force", self.bias_force)?;
        if b >= self.kinetic_force() {
            // A part the bias alone keeps sliding would never stop.
            return Err(PlanningError::OutOfRange { name: "bias_force", value: b, min: 0.0, max: self.kinetic_force() });
        }
        if let Some(s) = &self.slide {
            s.validate()?;
        }
        Ok(())
    }

    /// Breakaway force F_s, N.
    pub fn static_force(&self) -> f64 {
        self.mu_static * self.mass * G
    }
    pub fn kinetic_force(&self) -> f64 {
        self.mu_kinetic * self.mass * G
    }

    /// Contact natural frequency sqrt(k / m) / 2 pi, Hz.
    pub fn contact_frequency(&self) -> f64 {
        (self.stiffness / self.mass).sqrt() / (2.0 * PI)
    }

    /// An RK4 step that resolves the contact oscillation (100 steps a period, omega h = 0.063,
    /// where RK4's local error is ~1e-8 of the state) and the damping time constant m / b
    /// (10 steps), s. With a servo slide the contact couples part and carriage (their reduced
    /// mass sets both), and the step divides the servo period so the held force changes on
    /// step boundaries only.
    pub fn default_step(&self) -> f64 {
        let m = match &self.slide {
            Some(s) => self.mass * s.mass / (self.mass + s.mass),
            None => self.mass,
        };
        let period = 2.0 * PI * (m / self.stiffness).sqrt();
        let mut h = period / 100.0;
        if self.damping > 0.0 {
            h = h.min(0.1 * m / self.damping);
        }
        match &self.slide {
            Some(s) => s.period / (s.period / h).ceil(),
            None => h,
        }
    }
}

/// A prescribed pusher trajectory: position and velocity at time t (t = 0 at first touch,
/// y(0) = 0 = the part's surface).
pub trait PusherPath {
    fn at(&self, t: f64) -> (f64, f64);
}

/// The thesis's constant-velocity push.
#[derive(Debug, Clone, Copy)]
pub struct ConstantVelocity(pub f64);

impl PusherPath for ConstantVelocity {
    fn at(&self, t: f64) -> (f64, f64) {
        (self.0 * t, self.0)
    }
}

/// A push that touches at `velocity`, travels `travel` beyond the touch point in all, the last
/// part of it decelerating at `decel` to rest: the end of a controlled trapezoid move.
#[derive(Debug, Clone, Copy)]
pub struct FinitePush {
    pub velocity: f64,
    pub travel: f64,
    pub decel: f64,
}

impl FinitePush {
    fn cruise_time(&self) -> f64 {
        ((self.travel - self.velocity * self.velocity / (2.0 * self.decel)) / self.velocity).max(0.0)
    }
    /// Velocity at the start of the deceleration (below `velocity` if the travel is short).
    fn v_dec(&self) -> f64 {
        self.velocity.min((2.0 * self.decel * self.travel).max(0.0).sqrt())
    }
    /// Time at which the pusher is at rest.
    pub fn end_time(&self) -> f64 {
        self.cruise_time() + self.v_dec() / self.decel
    }
}

impl PusherPath for FinitePush {
    fn at(&self, t: f64) -> (f64, f64) {
        let tc = self.cruise_time();
        let vd = self.v_dec();
        if tc > 0.0 && t <= tc {
            return (self.velocity * t, self.velocity);
        }
        // (A short travel jumps from `velocity` to `v_dec` at touch: the pusher was already
        // decelerating when it met the part.)
        let y0 = self.velocity * tc;
        let tau = (t - tc).min(vd / self.decel);
        (y0 + vd * tau - 0.5 * self.decel * tau * tau, vd - self.decel * tau)
    }
}

/// A streamed velocity profile: `start` velocity at t = 0, then `samples[k]` at (k + 1) *
/// period, linear in between, the last held after the end (as the motion board plays it).
#[derive(Debug, Clone)]
pub struct StreamedPath {
    v: Vec<f64>,
    y: Vec<f64>,
    period: f64,
}

impl StreamedPath {
    pub fn new(start: f64, samples: &[f64], period: f64) -> StreamedPath {
        let mut v = Vec::with_capacity(samples.len() + 1);
        v.push(start);
        v.extend_from_slice(samples);
        let mut y = Vec::with_capacity(v.len());
        y.push(0.0);
        for k in 1..v.len() {
            y.push(y[k - 1] + 0.5 * period * (v[k - 1] + v[k]));
        }
        StreamedPath { v, y, period }
    }
}

impl PusherPath for StreamedPath {
    fn at(&self, t: f64) -> (f64, f64) {
        let n = self.v.len();
        let s = (t / self.period).max(0.0);
        let k = s.floor() as usize;
        if k + 1 >= n {
            let last = n - 1;
            let dt = t - last as f64 * self.period;
            return (self.y[last] + self.v[last] * dt, self.v[last]);
        }
        let f = (s - k as f64) * self.period;
        let a = (self.v[k + 1] - self.v[k]) / self.period;
        (self.y[k] + self.v[k] * f + 0.5 * a * f * f, self.v[k] + a * f)
    }
}

/// What one simulated push did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PushOutcome {
    /// Largest contact force, N.
    pub peak_force: f64,
    /// Free-sliding distance: the longest distance the part travels in one spell out of
    /// contact, m. This reading of the thesis's Table 5.1 reproduces its modelled values
    /// (SEED-NOTES section 9: ~280 um at 1000 mm/min, ~79 at 600 for 18.9 kg).
    pub free_slide: f64,
    /// Largest lead of the part over the pusher, max(x - y), m.
    pub max_lead: f64,
    /// Times contact was lost after the first touch.
    pub contact_losses: usize,
    /// Stuck-to-sliding switches.
    pub breakaways: usize,
    /// Dominant frequency of the contact force, Hz (None if the force never varied).
    pub force_frequency: Option<f64>,
    /// Peak-to-peak contact force after the first 0.05 s of contact, N.
    pub force_swing: f64,
    /// Peak-to-peak of x - y after the first 0.05 s of contact, m.
    pub position_fluctuation: f64,
    /// Largest part velocity, m/s.
    pub peak_velocity: f64,
    /// Part position and velocity when the simulation ended, m, m/s.
    pub final_position: f64,
    pub final_velocity: f64,
    /// The part came to rest after the pusher stopped (for finite pushes).
    pub settled: bool,
    pub duration: f64,
    pub steps: usize,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Mode {
    stuck: bool,
    contact: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Contact,
    Break,
    Loss,
    Stop,
}

const FORCE_SAMPLES: usize = 256;

/// Part position and velocity, and the carriage's deviation behind the pusher path and its
/// rate (both zero without a servo slide).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct State {
    x: f64,
    v: f64,
    u: f64,
    w: f64,
}

struct Sim<'a, P: PusherPath> {
    p: &'a ReactionParams,
    path: &'a P,
    fs: f64,
    fk: f64,
    /// The loop's force held over the present servo period, N.
    held: f64,
}

impl<P: PusherPath> Sim<'_, P> {
    /// The pusher face: the path less the carriage's deviation.
    fn pusher(&self, t: f64, s: &State) -> (f64, f64) {
        let (y, yd) = self.path.at(t);
        (y - s.u, yd - s.w)
    }

    /// Compression force expression k delta + b delta' (meaningful in contact).
    fn force_expr(&self, t: f64, s: &State) -> f64 {
        let (y, yd) = self.pusher(t, s);
        self.p.stiffness * (y - s.x) + self.p.damping * (yd - s.v)
    }

    /// Part and carriage-deviation accelerations.
    fn accel(&self, m: Mode, t: f64, s: &State) -> (f64, f64) {
        let fc = if m.contact { self.force_expr(t, s) } else { 0.0 };
        let a_part = if m.stuck { 0.0 } else { (fc + self.p.bias_force - self.fk - self.p.viscous * s.v) / self.p.mass };
        let a_dev = match &self.p.slide {
            Some(sl) => (fc - self.held) / sl.mass,
            None => 0.0,
        };
        (a_part, a_dev)
    }

    fn deriv(&self, m: Mode, t: f64, s: &State) -> State {
        let (a, b) = self.accel(m, t, s);
        State { x: if m.stuck { 0.0 } else { s.v }, v: a, u: s.w, w: b }
    }

    fn rk4(&self, m: Mode, t: f64, s: &State, h: f64) -> State {
        let add = |a: &State, k: &State, f: f64| State { x: a.x + f * k.x, v: a.v + f * k.v, u: a.u + f * k.u, w: a.w + f * k.w };
        let k1 = self.deriv(m, t, s);
        let k2 = self.deriv(m, t + 0.5 * h, &add(s, &k1, 0.5 * h));
        let k3 = self.deriv(m, t + 0.5 * h, &add(s, &k2, 0.5 * h));
        let k4 = self.deriv(m, t + h, &add(s, &k3, h));
        let mut out = State {
            x: s.x + h / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
            v: s.v + h / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v),
            u: s.u + h / 6.0 * (k1.u + 2.0 * k2.u + 2.0 * k3.u + k4.u),
            w: s.w + h / 6.0 * (k1.w + 2.0 * k2.w + 2.0 * k3.w + k4.w),
        };
        if m.stuck {
            out.v = 0.0;
        }
        out
    }

    /// Switching functions of a mode; each fires when it crosses zero upward.
    fn witnesses(&self, m: Mode, t: f64, s: &State) -> [(Kind, f64); 2] {
        let fe = self.force_expr(t, s);
        let (y, _) = self.pusher(t, s);
        let touch = (self.p.stiffness * (y - s.x)).min(fe);
        match (m.stuck, m.contact) {
            (true, false) => [(Kind::Contact, touch), (Kind::Contact, f64::NEG_INFINITY)],
            (true, true) => [(Kind::Break, fe + self.p.bias_force - self.fs), (Kind::Loss, -fe)],
            (false, true) => [(Kind::Stop, -s.v), (Kind::Loss, -fe)],
            (false, false) => [(Kind::Stop, -s.v), (Kind::Contact, touch)],
        }
    }

    /// Settle the mode at a state: contact if touching, sliding if the force exceeds F_s.
    fn resolve(&self, mut m: Mode, t: f64, s: &State) -> Mode {
        if m.stuck && m.contact && self.force_expr(t, s) + self.p.bias_force > self.fs {
            m.stuck = false;
        }
        m
    }

    /// The carriage is back on its path (or there is no carriage).
    fn slide_at_rest(&self, s: &State) -> bool {
        self.p.slide.is_none() || (s.u.abs() < 1e-8 && s.w.abs() < 1e-5)
    }
}

/// The most RK4 steps one simulation may take. The default step is a hundredth of the contact's
/// period, about 40 us for a light part on the thesis's 1200 N/mm pusher, so the cap is some 80
/// s of simulated push and slide; the cycle's pushes and free slides last a few seconds. Past
/// it the input is refused, so the planner's cost stays bounded by its inputs
/// (`--fixed-velocity-mm-per-min 0.1` asked for hours of pushing, 1e9 steps).
pub const MAX_STEPS: usize = 2_000_000;

/// A finite push along `path`, the pusher at rest from `end` s on, and the part's free slide
/// after it, for a pusher no faster than `top` m/s: simulated long enough for the longest free
/// slide the kinetic friction less the bias force allows, ending once all is at rest.
pub fn push_then_slide<P: PusherPath>(params: &ReactionParams, path: &P, end: f64, top: f64) -> Result<PushOutcome, PlanningError> {
    let decel_part = (params.kinetic_force() - params.bias_force) / params.mass;
    let slide_time = 4.0 * top / decel_part.max(1e-3) + 0.1;
    simulate(params, path, end + slide_time + 0.05, None, Some(end))
}

/// Simulate a push along `path` for at most `duration` s with RK4 step `step` (None: the
/// part's [`ReactionParams::default_step`]; with a servo slide a given step is shortened to
/// divide the servo period). The part starts at rest at x = 0, touching the pusher, the
/// carriage on its path; `stop_after` ends the run once the pusher has stopped (t >=
/// stop_after), the part is stuck and the carriage is back on its path.
pub fn simulate<P: PusherPath>(
    params: &ReactionParams,
    path: &P,
    duration: f64,
    step: Option<f64>,
    stop_after: Option<f64>,
) -> Result<PushOutcome, PlanningError> {
    params.validate()?;
    let duration = positive("duration", duration)?;
    let mut h = match step {
        Some(h) => positive("step", h)?,
        None => params.default_step(),
    };
    // Steps per servo tick (the held force changes on grid points only).
    let per_tick = match &params.slide {
        Some(s) => {
            let n = (s.period / h).ceil().max(1.0);
            h = s.period / n;
            n as usize
        }
        None => 0,
    };
    let mut sim = Sim { p: params, path, fs: params.static_force(), fk: params.kinetic_force(), held: 0.0 };
    let mut pid = PidState::default();
    let mut t = 0.0;
    let mut s = State::default();
    // Touching at t = 0: in contact if the pusher is closing in.
    let mut mode = sim.resolve(Mode { stuck: true, contact: path.at(0.0).1 > 0.0 }, 0.0, &s);

    let steps = (duration / h).ceil();
    if !(steps <= MAX_STEPS as f64) {
        return Err(PlanningError::TooManySteps { duration_s: duration, step_s: h, steps, max: MAX_STEPS });
    }
    let total_steps = steps as usize;
    let decim = total_steps.div_ceil(FORCE_SAMPLES).max(1);
    let mut forces = [0.0f64; FORCE_SAMPLES];
    let mut n_forces = 0usize;

    let mut out = PushOutcome {
        peak_force: 0.0,
        free_slide: 0.0,
        max_lead: 0.0,
        contact_losses: 0,
        breakaways: if mode.stuck { 0 } else { 1 },
        force_frequency: None,
        force_swing: 0.0,
        position_fluctuation: 0.0,
        peak_velocity: 0.0,
        final_position: 0.0,
        final_velocity: 0.0,
        settled: false,
        duration: 0.0,
        steps: 0,
    };
    let first_contact = 0.0;
    let window = first_contact + 0.05;
    let (mut f_lo, mut f_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut g_lo, mut g_hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut flight_start: Option<f64> = if mode.contact { None } else { Some(0.0) };

    let observe = |t: f64, s: &State, mode: Mode, sim: &Sim<P>, out: &mut PushOutcome, f_lo: &mut f64, f_hi: &mut f64, g_lo: &mut f64, g_hi: &mut f64| {
        let (y, _) = path.at(t);
        let fc = if mode.contact { sim.force_expr(t, s).max(0.0) } else { 0.0 };
        out.peak_force = out.peak_force.max(fc);
        out.max_lead = out.max_lead.max(s.x - (y - s.u));
        out.peak_velocity = out.peak_velocity.max(s.v);
        if t >= window {
            // Fluctuation against the commanded path (what the twin's metric reads).
            *f_lo = f_lo.min(fc);
            *f_hi = f_hi.max(fc);
            *g_lo = g_lo.min(s.x - y);
            *g_hi = g_hi.max(s.x - y);
        }
        fc
    };
    observe(0.0, &s, mode, &sim, &mut out, &mut f_lo, &mut f_hi, &mut g_lo, &mut g_hi);

    for n in 1..=total_steps {
        let t_end = n as f64 * h;
        // Integrate to the grid point, splitting at every event inside the step.
        while t < t_end {
            let dt = t_end - t;
            let w0 = sim.witnesses(mode, t, &s);
            let s1 = sim.rk4(mode, t, &s, dt);
            let w1 = sim.witnesses(mode, t + dt, &s1);
            let mut first: Option<(f64, Kind)> = None;
            for i in 0..2 {
                if w0[i].1 < 0.0 && w1[i].1 >= 0.0 {
                    let (kind, _) = w0[i];
                    let (mut lo, mut hi) = (0.0, dt);
                    for _ in 0..48 {
                        let mid = 0.5 * (lo + hi);
                        let sm = sim.rk4(mode, t, &s, mid);
                        if sim.witnesses(mode, t + mid, &sm)[i].1 >= 0.0 {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    if !matches!(first, Some((tau, _)) if tau <= hi) {
                        first = Some((hi, kind));
                    }
                }
            }
            match first {
                None => {
                    s = s1;
                    t = t_end;
                }
                Some((tau, kind)) => {
                    s = sim.rk4(mode, t, &s, tau);
                    t += tau;
                    match kind {
                        Kind::Contact => {
                            mode.contact = true;
                            if let Some(x0) = flight_start.take() {
                                out.free_slide = out.free_slide.max(s.x - x0);
                            }
                        }
                        Kind::Loss => {
                            mode.contact = false;
                            out.contact_losses += 1;
                            flight_start = Some(s.x);
                        }
                        Kind::Break => {
                            mode.stuck = false;
                            out.breakaways += 1;
                        }
                        Kind::Stop => {
                            s.v = 0.0;
                            let fc = if mode.contact { sim.force_expr(t, &s) } else { 0.0 };
                            if fc + params.bias_force <= sim.fs {
                                mode.stuck = true;
                                if let (false, Some(x0)) = (mode.contact, flight_start) {
                                    out.free_slide = out.free_slide.max(s.x - x0);
                                }
                            }
                        }
                    }
                    let before = mode.stuck;
                    mode = sim.resolve(mode, t, &s);
                    if before && !mode.stuck {
                        out.breakaways += 1;
                    }
                    observe(t, &s, mode, &sim, &mut out, &mut f_lo, &mut f_hi, &mut g_lo, &mut g_hi);
                }
            }
        }
        // The board's tick: a new force to hold over the next period.
        if per_tick > 0 && n % per_tick == 0 {
            if let Some(sl) = &params.slide {
                sim.held = pid.tick(sl, s.u);
            }
        }
        let fc = observe(t, &s, mode, &sim, &mut out, &mut f_lo, &mut f_hi, &mut g_lo, &mut g_hi);
        if n % decim == 0 && n_forces < FORCE_SAMPLES {
            forces[n_forces] = fc;
            n_forces += 1;
        }
        out.steps = n;
        if let Some(ts) = stop_after {
            if t >= ts && mode.stuck && path.at(t).1 == 0.0 && sim.slide_at_rest(&s) {
                out.settled = true;
                break;
            }
        }
    }
    if let (Some(x0), false) = (flight_start, mode.contact) {
        out.free_slide = out.free_slide.max(s.x - x0);
    }
    out.duration = t;
    out.final_position = s.x;
    out.final_velocity = s.v;
    if f_hi >= f_lo {
        out.force_swing = f_hi - f_lo;
        out.position_fluctuation = g_hi - g_lo;
    }
    out.force_frequency = dominant_frequency(&forces[..n_forces], 1.0 / (decim as f64 * h));
    Ok(out)
}

/// Frequency of the largest spectral peak of `x` (mean removed) between 2 Hz and 0.45 fs,
/// refined by a parabola through the peak's log-magnitudes. Goertzel on a 0.5-bin grid.
fn dominant_frequency(x: &[f64], fs: f64) -> Option<f64> {
    let n = x.len();
    if n < 16 {
        return None;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let power = |f: f64| {
        let w = 2.0 * PI * f / fs;
        let c = 2.0 * w.cos();
        let (mut s1, mut s2) = (0.0, 0.0);
        for &xi in x {
            let s0 = xi - mean + c * s1 - s2;
            s2 = s1;
            s1 = s0;
        }
        s1 * s1 + s2 * s2 - c * s1 * s2
    };
    // One-bin grid, then the best bin's neighbourhood at a quarter bin.
    let bin = fs / n as f64;
    let (f_min, f_max) = (2.0f64.max(bin), 0.45 * fs);
    let (mut best_f, mut best_p) = (0.0, 0.0);
    let mut f = f_min;
    while f <= f_max {
        let p = power(f);
        if p > best_p {
            best_p = p;
            best_f = f;
        }
        f += bin;
    }
    let centre = best_f;
    for k in -3..=3 {
        let f = centre + 0.25 * bin * k as f64;
        if f >= f_min {
            let p = power(f);
            if p > best_p {
                best_p = p;
                best_f = f;
            }
        }
    }
    let df = 0.25 * bin;
    if best_p <= 1e-18 * n as f64 {
        return None;
    }
    let (pl, pr) = (power(best_f - df).max(1e-300).ln(), power(best_f + df).max(1e-300).ln());
    let pc = best_p.ln();
    let denom = pl - 2.0 * pc + pr;
    let shift = if denom < 0.0 { 0.5 * (pl - pr) / denom } else { 0.0 };
    Some(best_f + shift.clamp(-0.5, 0.5) * df)
}

/// How long a table entry simulates a constant-velocity push: long enough for the pusher to
/// travel `travel` (the thesis pushed 1 to 5 mm to see two stick-slip periods), within
/// `min_time` ..= `max_time`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TableConfig {
    pub travel: f64,
    pub min_time: f64,
    pub max_time: f64,
    /// Velocity grid, m/s: `points` geometric steps from `v_min` to `v_max`.
    pub v_min: f64,
    pub v_max: f64,
    pub points: usize,
}

impl TableConfig {
    /// 50 to 5000 mm/min, 2 mm of travel in 0.3 ..= 1.5 s.
    pub const DEFAULT: TableConfig = TableConfig { travel: 2e-3, min_time: 0.3, max_time: 1.5, v_min: 50.0 / 60e3, v_max: 5000.0 / 60e3, points: 40 };

    pub fn duration(&self, v: f64) -> f64 {
        (self.travel / v).clamp(self.min_time, self.max_time)
    }
}

/// How many built tables [`ReactionTable::build`] keeps per thread.
pub const TABLES_KEPT: usize = 8;

thread_local! {
    static BUILT: std::cell::RefCell<Vec<(String, ReactionTable)>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The reaction model's predictions against push velocity for one part, for interpolation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReactionTable {
    pub params: ReactionParams,
    pub config: TableConfig,
    pub velocity: Vec<f64>,
    pub free_slide: Vec<f64>,
    pub max_lead: Vec<f64>,
    pub peak_force: Vec<f64>,
    /// NaN where the force had no dominant frequency.
    pub force_frequency: Vec<f64>,
    pub contact_losses: Vec<usize>,
}

impl ReactionTable {
    /// Simulate the grid (a few to a few tens of milliseconds), or hand back a copy of the table
    /// already built from the same parameters: a pure function of them, so each of a batch's
    /// cycles (which all build their part's table) costs one build per part and thread. The
    /// last [`TABLES_KEPT`] tables are kept per thread, keyed by the parameters' exact values.
    pub fn build(params: &ReactionParams, config: &TableConfig) -> Result<ReactionTable, PlanningError> {
        // `{:?}` writes each f64 so that it reads back to the same bits (and -0 as -0).
        let key = format!("{params:?} {config:?}");
        if let Some(t) = BUILT.with(|b| b.borrow().iter().find(|(k, _)| *k == key).map(|(_, t)| t.clone())) {
            return Ok(t);
        }
        let t = Self::simulate_grid(params, config)?;
        BUILT.with(|b| {
            let mut b = b.borrow_mut();
            if b.len() == TABLES_KEPT {
                b.remove(0);
            }
            b.push((key, t.clone()));
        });
        Ok(t)
    }

    fn simulate_grid(params: &ReactionParams, config: &TableConfig) -> Result<ReactionTable, PlanningError> {
        params.validate()?;
        let (v0, v1) = (positive("v_min", config.v_min)?, positive("v_max", config.v_max)?);
        if v1 <= v0 {
            return Err(PlanningError::OutOfRange { name: "v_max", value: v1, min: v0, max: f64::INFINITY });
        }
        positive("travel", config.travel)?;
        let n = config.points;
        if n < 2 {
            return Err(PlanningError::Table("needs at least 2 velocities"));
        }
        let mut t = ReactionTable {
            params: *params,
            config: *config,
            velocity: Vec::with_capacity(n),
            free_slide: Vec::with_capacity(n),
            max_lead: Vec::with_capacity(n),
            peak_force: Vec::with_capacity(n),
            force_frequency: Vec::with_capacity(n),
            contact_losses: Vec::with_capacity(n),
        };
        for i in 0..n {
            let v = v0 * (v1 / v0).powf(i as f64 / (n - 1) as f64);
            let o = simulate(params, &ConstantVelocity(v), config.duration(v), None, None)?;
            t.velocity.push(v);
            t.free_slide.push(o.free_slide);
            t.max_lead.push(o.max_lead);
            t.peak_force.push(o.peak_force);
            t.force_frequency.push(o.force_frequency.unwrap_or(f64::NAN));
            t.contact_losses.push(o.contact_losses);
        }
        Ok(t)
    }

    /// Fractional index of `v` on the grid (clamped to its ends).
    fn locate(&self, v: f64) -> (usize, f64) {
        let n = self.velocity.len();
        let (v0, v1) = (self.velocity[0], self.velocity[n - 1]);
        let s = ((v.max(v0).min(v1) / v0).ln() / (v1 / v0).ln() * (n - 1) as f64).max(0.0);
        let i = (s.floor() as usize).min(n - 2);
        (i, (s - i as f64).min(1.0))
    }

    fn interp(&self, y: &[f64], v: f64) -> f64 {
        let (i, f) = self.locate(v);
        y[i] + f * (y[i + 1] - y[i])
    }

    /// Predicted free-sliding distance at push velocity `v`, m (0 below the grid, where the
    /// part does not lose contact; held at the last value beyond it).
    pub fn free_slide(&self, v: f64) -> f64 {
        if v < self.velocity[0] {
            return self.free_slide[0] * (v / self.velocity[0]).max(0.0);
        }
        self.interp(&self.free_slide, v)
    }
    pub fn peak_force(&self, v: f64) -> f64 {
        self.interp(&self.peak_force, v)
    }
    /// Dominant contact-force frequency, Hz (NaN where it had none).
    pub fn force_frequency(&self, v: f64) -> f64 {
        self.interp(&self.force_frequency, v)
    }

    /// Median of the force frequencies over the grid where the part loses contact: the
    /// stiction resonance to shape around (nearly independent of velocity, thesis Fig 5.34).
    /// None when the part never loses contact (light parts: nothing to shape).
    pub fn resonance(&self) -> Option<f64> {
        let mut f: Vec<f64> =
            (0..self.velocity.len()).filter(|&i| self.contact_losses[i] > 0 && self.force_frequency[i].is_finite()).map(|i| self.force_frequency[i]).collect();
        if f.is_empty() {
            return None;
        }
        f.sort_by(|a, b| a.total_cmp(b));
        Some(f[f.len() / 2])
    }

    /// Largest velocity on the grid whose predicted free slide (and that of every slower
    /// velocity) does not exceed `distance`, m/s: the velocity augmentation's limit.
    pub fn velocity_for_free_slide(&self, distance: f64) -> f64 {
        let mut envelope = 0.0f64;
        let mut prev_v = self.velocity[0];
        let mut prev_d = self.free_slide[0];
        if prev_d > distance {
            return self.velocity[0] * distance / prev_d;
        }
        for i in 1..self.velocity.len() {
            envelope = envelope.max(self.free_slide[i]);
            if envelope > distance {
                // Linear in the segment from the previous envelope value.
                let f = (distance - prev_d) / (envelope - prev_d);
                return prev_v + f * (self.velocity[i] - prev_v);
            }
            prev_v = self.velocity[i];
            prev_d = envelope.max(prev_d);
        }
        self.velocity[self.velocity.len() - 1]
    }
}

/// Velocity from mm/min (test and doc convenience).
pub fn mm_per_min(v: f64) -> f64 {
    v / 60e3
}
