//! The coupled physics of the twin between two servo ticks of the motion board: the slide
//! carriage, the pusher's unilateral contact, and the planar part sliding on the turning
//! table with stick/slip modes (thesis eq. 5.26-5.27 in 2-D; SEED-NOTES section 9).
//!
//! Within a mode the dynamics are smooth, so fixed-step RK4 is accurate; where a mode
//! switches (contact made or lost, stick to slip, slip to stick) the step is bisected to
//! the switching instant and the new mode starts there. While stuck, the part does not creep:
//! either it is rigidly held (the thesis's model) or it sits on an elastic-plastic presliding
//! spring that only yields permanently near breakaway and only while it is being loaded.
//!
//! The part's state lives in the table frame, where a stuck part is at rest; the table turns
//! clockwise seen from above as theta grows, so its angular velocity is -omega z and the
//! frame's fictitious forces are centrifugal m w^2 r, Coriolis 2 m w (-v_y, v_x) and Euler
//! m (dw/dt) (-r_y, r_x).

use crate::outline::Outline;
use crate::params::{SimParams, G};
use crate::spindle::Spindle;
use ringcenter_core::friction::SlidingFriction;

/// Whether the part is held by static friction or sliding on the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PartMode {
    Stuck,
    Sliding,
}

/// Continuous state: slide position and velocity (world x), part centre, velocity and
/// presliding anchor (table frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    pub s: f64,
    pub vs: f64,
    pub p: [f64; 2],
    pub v: [f64; 2],
    pub anchor: [f64; 2],
}

impl State {
    fn axpy(&self, h: f64, d: &State) -> State {
        State {
            s: self.s + h * d.s,
            vs: self.vs + h * d.vs,
            p: [self.p[0] + h * d.p[0], self.p[1] + h * d.p[1]],
            v: [self.v[0] + h * d.v[0], self.v[1] + h * d.v[1]],
            anchor: [self.anchor[0] + h * d.anchor[0], self.anchor[1] + h * d.anchor[1]],
        }
    }
}

/// The discrete part of the state: which laws hold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Modes {
    pub part: PartMode,
    pub contact: bool,
    /// Direction the sliding part moves along (table frame, unit); the slip-to-stick witness
    /// watches the velocity's component along it.
    pub slide_dir: [f64; 2],
}

/// Inputs held constant over one servo period.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Held {
    /// Motor force on the carriage, N.
    pub motor_force: f64,
    /// Carriage acceleration when the slide is ideal (follows its reference exactly), m/s^2.
    pub ideal_accel: f64,
    /// Probe gauging force on the part, table frame, N.
    pub probe_force: [f64; 2],
    /// Any other force on the part (tests only), table frame, N.
    pub external_force: [f64; 2],
}

/// The spindle's state at one instant with the rotation's cosine and sine, computed once per
/// instant and shared by the RK4 stages that fall on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spin {
    pub theta: f64,
    pub omega: f64,
    pub domega: f64,
    pub cos: f64,
    pub sin: f64,
}

impl Spin {
    pub fn at(spindle: &Spindle, tau: f64) -> Spin {
        let (theta, omega, domega) = spindle.at(tau);
        let (sin, cos) = theta.sin_cos();
        Spin { theta, omega, domega, cos, sin }
    }
}

/// Forces of one evaluation, for the oracle and witnesses.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Forces {
    /// Pusher contact force magnitude along the normal, N (may be negative inside a
    /// contact step; the mode switch happens where it crosses zero).
    pub contact: f64,
    /// What the contact force would be if touching: k pen + b pen_rate, N.
    pub compression: f64,
    /// Penetration of the pusher into the part, m (negative: gap).
    pub penetration: f64,
    /// Resultant of all forces on the part except friction and Coriolis, table frame, N.
    pub applied: [f64; 2],
    /// Breakaway force at the part's place on the table, N.
    pub breakaway: f64,
}

/// Friction coefficients across the table: mu (1 + variation * field(p)), field in [-1, 1]
/// from three seeded plane waves of 30-80 mm wavelength.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionField {
    waves: [(f64, f64, f64); 3],
    variation: f64,
}

impl FrictionField {
    pub fn new(variation: f64, rng: &mut rand_chacha::ChaCha8Rng) -> Self {
        use rand::Rng;
        let mut waves = [(0.0, 0.0, 0.0); 3];
        for w in &mut waves {
            let lambda = 0.03 + 0.05 * rng.gen::<f64>();
            let dir = rng.gen::<f64>() * std::f64::consts::TAU;
            let k = std::f64::consts::TAU / lambda;
            *w = (k * dir.cos(), k * dir.sin(), rng.gen::<f64>() * std::f64::consts::TAU);
        }
        FrictionField { waves, variation }
    }
    pub fn factor(&self, p: [f64; 2]) -> f64 {
        if self.variation == 0.0 {
            return 1.0;
        }
        let f: f64 = self.waves.iter().map(|(kx, ky, ph)| (kx * p[0] + ky * p[1] + ph).sin()).sum();
        1.0 + self.variation * f / 3.0
    }
}

/// The model: constant during a run (Drake's split of model and context).
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub params: SimParams,
    pub outline: Outline,
    pub field: FrictionField,
    /// Largest outline radius of the form, for the no-contact-possible test.
    pub form_max_radius: f64,
}

impl Model {
    fn friction_at(&self, p: [f64; 2]) -> SlidingFriction {
        let f = &self.params.friction;
        let w = self.params.part.mass * G * self.field.factor(p);
        SlidingFriction { static_force: f.mu_static * w, kinetic_force: f.mu_kinetic * w, drop: f.drop, viscous: f.viscous }
    }

    /// Pusher tip centre in world coordinates: the button's leading point is the slide
    /// position, on the probe line.
    fn tip_centre(&self, s: f64) -> [f64; 2] {
        [s + self.params.pusher.tip_radius, self.params.probe.line_offset]
    }

    /// Pusher geometry: (penetration, its rate, unit normal from part centre to tip centre in
    /// the table frame).
    fn pusher_geometry(&self, x: &State, spin: &Spin) -> (f64, f64, [f64; 2]) {
        let (c, sn, omega) = (spin.cos, spin.sin, spin.omega);
        // table -> world is a rotation by -theta.
        let pw = [c * x.p[0] + sn * x.p[1], -sn * x.p[0] + c * x.p[1]];
        let tip = self.tip_centre(x.s);
        let d = [tip[0] - pw[0], tip[1] - pw[1]];
        let dist = (d[0] * d[0] + d[1] * d[1]).sqrt().max(1e-12);
        let uw = [d[0] / dist, d[1] / dist];
        // Contact direction in the table frame (world -> table is a rotation by +theta).
        let ut = [c * uw[0] - sn * uw[1], sn * uw[0] + c * uw[1]];
        let (r, dr) = self.outline.form_radius_dir(ut[0], ut[1]);
        let pen = r + self.params.pusher.tip_radius - dist;
        // World velocity of the part centre: rotated relative velocity plus the table's
        // rotation (-omega z) x p_w.
        let vw = [c * x.v[0] + sn * x.v[1] + omega * pw[1], -sn * x.v[0] + c * x.v[1] - omega * pw[0]];
        let rel = [x.vs - vw[0], -vw[1]];
        let dist_rate = uw[0] * rel[0] + uw[1] * rel[1];
        // The contact point sweeps the outline at the table's rate.
        let pen_rate = dr * omega - dist_rate;
        (pen, pen_rate, ut)
    }

    /// Derivative of the state and the forces, under the given modes and held inputs, at
    /// spindle state (theta, omega, domega).
    pub fn rhs(&self, x: &State, modes: &Modes, held: &Held, sp: (f64, f64, f64), ideal: bool) -> (State, Forces) {
        let (theta, omega, domega) = sp;
        let (sin, cos) = theta.sin_cos();
        self.eval(x, modes, held, &Spin { theta, omega, domega, cos, sin }, ideal, true)
    }

    /// [`Self::rhs`] at a precomputed spindle state. With `witness` false and no contact the
    /// pusher geometry is skipped (it changes no derivative then; only the witnesses and the
    /// oracle read it), and the returned forces leave penetration and compression at zero.
    pub fn eval(&self, x: &State, modes: &Modes, held: &Held, spin: &Spin, ideal: bool, witness: bool) -> (State, Forces) {
        let (omega, domega) = (spin.omega, spin.domega);
        let pp = &self.params;
        let m = pp.part.mass;
        let mut forces = Forces::default();
        let mut f = [held.probe_force[0] + held.external_force[0], held.probe_force[1] + held.external_force[1]];
        let mut slide_reaction = 0.0;
        if modes.contact || witness {
            let (pen, pen_rate, ut) = self.pusher_geometry(x, spin);
            forces.penetration = pen;
            forces.compression = pp.pusher.stiffness * pen + pp.pusher.damping * pen_rate;
            if modes.contact {
                let fc = forces.compression;
                forces.contact = fc;
                // On the part: along -ut (from the tip toward the part centre).
                f[0] -= fc * ut[0];
                f[1] -= fc * ut[1];
                // On the carriage: the world-x component of the reaction, pushing it back (+x).
                let uw_x = spin.cos * ut[0] + spin.sin * ut[1];
                slide_reaction = fc * uw_x;
            }
        }
        // Fictitious forces of the turning table frame.
        f[0] += m * (omega * omega * x.p[0] - domega * x.p[1]);
        f[1] += m * (omega * omega * x.p[1] + domega * x.p[0]);
        forces.applied = f;
        let fr = self.friction_at(x.p);
        forces.breakaway = fr.static_force;

        let mut d = State { s: x.vs, ..State::default() };
        d.vs = if ideal { held.ideal_accel } else { (held.motor_force + slide_reaction) / pp.slide.mass };
        let cor = [2.0 * m * omega * -x.v[1], 2.0 * m * omega * x.v[0]];
        match modes.part {
            PartMode::Stuck => match pp.friction.presliding {
                None => {}
                Some(range) => {
                    let (sigma0, sigma1, z_ba) = presliding_constants(&fr, range, pp, m);
                    let z = [x.p[0] - x.anchor[0], x.p[1] - x.anchor[1]];
                    let zn = (z[0] * z[0] + z[1] * z[1]).sqrt();
                    // Plastic flow while loading beyond the elastic range: the anchor takes
                    // alpha / (1 + alpha) of the radial velocity.
                    let mut da = [0.0, 0.0];
                    if zn > z_ba {
                        let zh = [z[0] / zn, z[1] / zn];
                        let radial = x.v[0] * zh[0] + x.v[1] * zh[1];
                        if radial > 0.0 {
                            let u = ((zn - z_ba) / (range - z_ba)).clamp(0.0, 1.0);
                            let alpha = u * u * (3.0 - 2.0 * u);
                            let k = alpha / (1.0 + alpha) * radial;
                            da = [k * zh[0], k * zh[1]];
                        }
                    }
                    let zd = [x.v[0] - da[0], x.v[1] - da[1]];
                    d.p = x.v;
                    d.anchor = da;
                    d.v = [(f[0] + cor[0] - sigma0 * z[0] - sigma1 * zd[0]) / m, (f[1] + cor[1] - sigma0 * z[1] - sigma1 * zd[1]) / m];
                }
            },
            PartMode::Sliding => {
                let speed = (x.v[0] * x.v[0] + x.v[1] * x.v[1]).sqrt();
                // Friction opposes the velocity, but once the velocity turns against the
                // mode's direction the mode has ended (the witness locates that instant), so
                // the law keeps the mode's direction there; otherwise RK4's stages straddle
                // the reversal and stall the part just short of rest.
                let along = x.v[0] * modes.slide_dir[0] + x.v[1] * modes.slide_dir[1];
                let dir = if speed > 1e-12 && along > 0.0 { [x.v[0] / speed, x.v[1] / speed] } else { modes.slide_dir };
                let ff = fr.sliding(speed);
                d.p = x.v;
                d.anchor = x.v;
                d.v = [(f[0] + cor[0] - ff * dir[0]) / m, (f[1] + cor[1] - ff * dir[1]) / m];
            }
        }
        (d, forces)
    }
}

/// Presliding spring, damper and elastic limit for the local breakaway force.
fn presliding_constants(fr: &SlidingFriction, range: f64, pp: &SimParams, m: f64) -> (f64, f64, f64) {
    let sigma0 = fr.static_force / range;
    let sigma1 = 2.0 * pp.friction.presliding_damping_ratio * (sigma0 * m).sqrt();
    (sigma0, sigma1, pp.friction.elastic_fraction * range)
}

/// Which modes the state calls for, given the modes it is in (hysteresis lives here: a
/// mode is left only when its own condition fails).
fn wanted(model: &Model, x: &State, modes: &Modes, forces: &Forces) -> (bool, PartMode) {
    let pp = &model.params;
    // Touching while penetrating and compressed; the damper may not pull, so contact ends
    // where the compression force reaches zero even if the bodies still overlap.
    let contact = forces.penetration > 0.0 && forces.compression > 0.0;
    let part = match modes.part {
        PartMode::Stuck => {
            let load = match pp.friction.presliding {
                None => norm(forces.applied),
                Some(range) => {
                    let fr = model.friction_at(x.p);
                    let sigma0 = fr.static_force / range;
                    sigma0 * norm([x.p[0] - x.anchor[0], x.p[1] - x.anchor[1]])
                }
            };
            if load > forces.breakaway {
                PartMode::Sliding
            } else {
                PartMode::Stuck
            }
        }
        PartMode::Sliding => {
            if x.v[0] * modes.slide_dir[0] + x.v[1] * modes.slide_dir[1] < 0.0 {
                PartMode::Stuck
            } else {
                PartMode::Sliding
            }
        }
    };
    (contact, part)
}

fn norm(v: [f64; 2]) -> f64 {
    (v[0] * v[0] + v[1] * v[1]).sqrt()
}

/// Mode switches that happened, for the oracle's counters.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Events {
    pub contacts_made: u32,
    pub contacts_lost: u32,
    pub breakaways: u32,
    pub sticks: u32,
    /// Exact times of the last breakaway and the last stick, s (located inside the step).
    pub last_breakaway_at: f64,
    pub last_stick_at: f64,
}

/// The twin's state left what its model describes: it stops there, with the reason, rather
/// than integrate on into numbers that mean nothing (a part flung off a turning table grows its
/// offset exponentially; a heavy part under a deaf slide reached 6.5e37 mm).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TwinFault {
    #[error("the twin's state is not finite at {at_s} s")]
    NonFinite { at_s: f64 },
    /// The part's centre is further from the spindle axis than the slide reaches: it has left
    /// the table.
    #[error("the part left the table at {at_s} s: its centre is {distance_mm:.1} mm from the axis, beyond the station's reach of {reach_mm:.1} mm")]
    PartOffTable { at_s: f64, distance_mm: f64, reach_mm: f64 },
    /// The pusher is pressed into the part by more than its own tip: the contact model (a
    /// spring at the surface) no longer holds, the pusher would be through the part's body.
    #[error("the pusher is {depth_mm:.2} mm into the part at {at_s} s, more than its {tip_mm:.2} mm tip: it cannot pass through the part's body")]
    PusherThroughPart { at_s: f64, depth_mm: f64, tip_mm: f64 },
}

/// The plant's continuous and discrete state plus what it needs to step.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    /// Absolute time at the start of the present `advance`, s.
    pub clock: f64,
    pub x: State,
    pub modes: Modes,
    pub events: Events,
    pub last_forces: Forces,
    /// Set once the state left the model's bounds; the plant does not move after it.
    pub fault: Option<TwinFault>,
}

impl Plant {
    pub fn new(slide: f64, centre: [f64; 2]) -> Self {
        Plant {
            clock: 0.0,
            x: State { s: slide, vs: 0.0, p: centre, v: [0.0; 2], anchor: centre },
            modes: Modes { part: PartMode::Stuck, contact: false, slide_dir: [1.0, 0.0] },
            events: Events::default(),
            last_forces: Forces::default(),
            fault: None,
        }
    }

    /// The physical bounds of the model, checked after every period.
    fn check(&mut self, model: &Model, at: f64) -> Result<(), TwinFault> {
        let x = &self.x;
        let finite = [x.s, x.vs, x.p[0], x.p[1], x.v[0], x.v[1], x.anchor[0], x.anchor[1]].iter().all(|v| v.is_finite());
        let reach = model.params.slide.max_position;
        let tip = model.params.pusher.tip_radius;
        let fault = if !finite {
            Some(TwinFault::NonFinite { at_s: at })
        } else if norm(x.p) > reach {
            Some(TwinFault::PartOffTable { at_s: at, distance_mm: norm(x.p) * 1e3, reach_mm: reach * 1e3 })
        } else if self.modes.contact && self.last_forces.penetration > tip {
            Some(TwinFault::PusherThroughPart { at_s: at, depth_mm: self.last_forces.penetration * 1e3, tip_mm: tip * 1e3 })
        } else {
            None
        };
        match fault {
            Some(f) => {
                self.fault = Some(f.clone());
                Err(f)
            }
            None => Ok(()),
        }
    }

    /// One RK4 step of length h from `x`, whose derivative is `k1`; `s_mid` and `s1` are the
    /// spindle's states at h / 2 and h.
    #[allow(clippy::too_many_arguments)]
    fn rk4(model: &Model, x: &State, k1: &State, modes: &Modes, held: &Held, s_mid: &Spin, s1: &Spin, h: f64, ideal: bool) -> State {
        let k2 = model.eval(&x.axpy(h / 2.0, &k1), modes, held, s_mid, ideal, false).0;
        let k3 = model.eval(&x.axpy(h / 2.0, &k2), modes, held, s_mid, ideal, false).0;
        let k4 = model.eval(&x.axpy(h, &k3), modes, held, s1, ideal, false).0;
        let mut out = *x;
        let w = h / 6.0;
        out.s += w * (k1.s + 2.0 * k2.s + 2.0 * k3.s + k4.s);
        out.vs += w * (k1.vs + 2.0 * k2.vs + 2.0 * k3.vs + k4.vs);
        for i in 0..2 {
            out.p[i] += w * (k1.p[i] + 2.0 * k2.p[i] + 2.0 * k3.p[i] + k4.p[i]);
            out.v[i] += w * (k1.v[i] + 2.0 * k2.v[i] + 2.0 * k3.v[i] + k4.v[i]);
            out.anchor[i] += w * (k1.anchor[i] + 2.0 * k2.anchor[i] + 2.0 * k3.anchor[i] + k4.anchor[i]);
        }
        out
    }

    /// Can the pusher touch the part within `dt`? If not, and the part is stuck, one RK4 step
    /// over the whole period is exact enough (no contact, slow presliding dynamics).
    fn quiet(&self, model: &Model, dt: f64, held: &Held, spindle: &Spindle) -> bool {
        if self.modes.contact || self.modes.part != PartMode::Stuck {
            return false;
        }
        let pp = &model.params;
        let tip = model.tip_centre(self.x.s);
        // Conservative: the distance from the tip centre to the part's centre now, less the
        // largest reach of the outline and the tip, less how far the tip can travel and the
        // stuck part can turn with the table (at the spindle's top speed) or move on its
        // presliding spring (within its range of its anchor, twice for margin) over `dt`.
        let (sn, c) = spindle.angle.sin_cos();
        let pw = [c * self.x.p[0] + sn * self.x.p[1], -sn * self.x.p[0] + c * self.x.p[1]];
        let gap = norm([tip[0] - pw[0], tip[1] - pw[1]]) - model.form_max_radius - pp.pusher.tip_radius;
        let a = held.motor_force.abs() / pp.slide.mass + held.ideal_accel.abs();
        let travel = self.x.vs.abs() * dt + 0.5 * a * dt * dt;
        let w = spindle.speed.abs().max(spindle.target.abs()).max(pp.spindle.max_speed);
        let turn = w * norm(self.x.p) * dt;
        let presliding = 2.0 * pp.friction.presliding.unwrap_or(0.0);
        gap > travel + turn + presliding + 1e-6
    }

    /// Advance by `dt` (one servo period) from spindle state `spindle` (which the caller
    /// advances afterwards), locating every mode switch inside it; refused once the state has
    /// left the model's bounds.
    pub fn advance(&mut self, model: &Model, held: &Held, spindle: &Spindle, dt: f64, ideal: bool) -> Result<(), TwinFault> {
        if let Some(f) = &self.fault {
            return Err(f.clone());
        }
        self.step(model, held, spindle, dt, ideal);
        self.check(model, self.clock + dt)
    }

    fn step(&mut self, model: &Model, held: &Held, spindle: &Spindle, dt: f64, ideal: bool) {
        let max_step = if self.quiet(model, dt, held, spindle) { dt } else { model.params.max_step };
        let mut t = 0.0;
        // A still table (the pushing experiment) has one rotation for the whole period.
        let still = spindle.speed == 0.0 && spindle.target == 0.0;
        let spin_at = |tau: f64| if still { Spin::at(spindle, 0.0) } else { Spin::at(spindle, tau) };
        let mut s0 = Spin::at(spindle, 0.0);
        // The derivative at the step's start: the witness evaluation at the end of an accepted
        // step is the next step's first stage.
        let mut k1 = model.eval(&self.x, &self.modes, held, &s0, ideal, false).0;
        let mut guard = 0u32;
        while t < dt * (1.0 - 1e-12) {
            guard += 1;
            if guard > 100_000 {
                // A chattering mode switch would be a model bug; stop this period rather
                // than hang, and let the next period continue.
                break;
            }
            let h = max_step.min(dt - t);
            let s_mid = spin_at(t + h / 2.0);
            let s1 = spin_at(t + h);
            let x1 = Self::rk4(model, &self.x, &k1, &self.modes, held, &s_mid, &s1, h, ideal);
            let (d1, f1) = model.eval(&x1, &self.modes, held, &s1, ideal, true);
            let (c1, p1) = wanted(model, &x1, &self.modes, &f1);
            if c1 == self.modes.contact && p1 == self.modes.part {
                self.x = x1;
                self.last_forces = f1;
                t += h;
                s0 = s1;
                // The sliding law reads the mode's direction only when the velocity is tiny or
                // not along it; then the refreshed direction needs a fresh first stage.
                let along = self.x.v[0] * self.modes.slide_dir[0] + self.x.v[1] * self.modes.slide_dir[1];
                let reads_dir = self.modes.part == PartMode::Sliding && !(norm(self.x.v) > 1e-12 && along > 0.0);
                self.refresh_direction();
                k1 = if reads_dir { model.eval(&self.x, &self.modes, held, &s0, ideal, false).0 } else { d1 };
                continue;
            }
            // Bisect for the first instant a mode condition fails.
            let (mut lo, mut hi) = (0.0, h);
            let mut x_hi = x1;
            for _ in 0..48 {
                if hi - lo < 1e-11 {
                    break;
                }
                let mid = 0.5 * (lo + hi);
                let (sm_half, sm) = (spin_at(t + mid / 2.0), spin_at(t + mid));
                let xm = Self::rk4(model, &self.x, &k1, &self.modes, held, &sm_half, &sm, mid, ideal);
                let fm = model.eval(&xm, &self.modes, held, &sm, ideal, true).1;
                let (cm, pm) = wanted(model, &xm, &self.modes, &fm);
                if cm == self.modes.contact && pm == self.modes.part {
                    lo = mid;
                } else {
                    hi = mid;
                    x_hi = xm;
                }
            }
            self.x = x_hi;
            t += hi;
            s0 = spin_at(t);
            let f = model.eval(&self.x, &self.modes, held, &s0, ideal, true).1;
            let (c, p) = wanted(model, &self.x, &self.modes, &f);
            self.switch(c, p, &f, self.clock + t);
            let (d, f) = model.eval(&self.x, &self.modes, held, &s0, ideal, true);
            self.last_forces = f;
            k1 = d;
        }
    }

    fn switch(&mut self, contact: bool, part: PartMode, f: &Forces, at: f64) {
        if contact != self.modes.contact {
            self.modes.contact = contact;
            if contact {
                self.events.contacts_made += 1;
            } else {
                self.events.contacts_lost += 1;
            }
        }
        if part != self.modes.part {
            match part {
                PartMode::Sliding => {
                    self.events.breakaways += 1;
                    self.events.last_breakaway_at = at;
                    let speed = norm(self.x.v);
                    self.modes.slide_dir = if speed > 1e-12 { [self.x.v[0] / speed, self.x.v[1] / speed] } else { unit_or(f.applied, self.modes.slide_dir) };
                    self.modes.part = PartMode::Sliding;
                }
                PartMode::Stuck => {
                    // The velocity reversed within the step: the part is at rest. It stays
                    // if friction can hold it, else slides on along the applied force.
                    self.x.v = [0.0; 2];
                    let fa = norm(f.applied);
                    if fa <= f.breakaway {
                        self.events.sticks += 1;
                        self.events.last_stick_at = at;
                        self.modes.part = PartMode::Stuck;
                        self.x.anchor = self.x.p;
                    } else {
                        self.modes.slide_dir = unit_or(f.applied, self.modes.slide_dir);
                    }
                }
            }
        } else if part == PartMode::Sliding {
            let speed = norm(self.x.v);
            if speed > 1e-12 {
                self.modes.slide_dir = [self.x.v[0] / speed, self.x.v[1] / speed];
            }
        }
    }

    /// Keep the slip-to-stick witness aligned with the motion after every accepted step, so a
    /// path curved by the Coriolis force never reads as a reversal.
    fn refresh_direction(&mut self) {
        if self.modes.part == PartMode::Sliding {
            let speed = norm(self.x.v);
            if speed > 1e-12 {
                self.modes.slide_dir = [self.x.v[0] / speed, self.x.v[1] / speed];
            }
        }
    }
}

fn unit_or(v: [f64; 2], fallback: [f64; 2]) -> [f64; 2] {
    let n = norm(v);
    if n > 0.0 {
        [v[0] / n, v[1] / n]
    } else {
        fallback
    }
}
