//! The simulated station: the digital twin behind the [`Station`] trait. It owns the model
//! (constant) and the state (plant, spindle, motion board, sensor noise streams), steps the
//! physics servo period by servo period when its executor advances time, and answers reads
//! in the hardware's own units: encoder counts, probe counts and flags, force volts.

use crate::oracle::Oracle;
use crate::outline::Outline;
use crate::params::SimParams;
use crate::plant::{FrictionField, Held, Model, PartMode, Plant};
use crate::probe;
use crate::slide::MotionBoard;
use crate::spindle::Spindle;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use ringcenter_hal::{Command, Feedback, HalError, Lifecycle, ProbeReading, SlideMode, Station, StationInfo, VirtualTime, Watchdog};
use ringcenter_presets::{PartPreset, StationPreset};
use std::f64::consts::TAU;

/// How a simulated run is set up.
#[derive(Debug, Clone, PartialEq)]
pub struct SimOptions {
    /// Seed of every random draw (surface, friction field, noise, runout phase).
    pub seed: u64,
    /// Initial part centre in the table frame, m.
    pub part_centre: [f64; 2],
    /// Probe and force-sensor noise on.
    pub noise: bool,
    /// Roller runout on.
    pub runout: bool,
    /// Carriage follows its reference exactly (the thesis's reaction model).
    pub ideal_slide: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions { seed: 1, part_centre: [0.0, 0.0], noise: true, runout: true, ideal_slide: false }
    }
}

/// The digital twin.
#[derive(Debug, Clone)]
pub struct SimStation {
    model: Model,
    info: StationInfo,
    plant: Plant,
    spindle: Spindle,
    board: MotionBoard,
    held: Held,
    state: Lifecycle,
    estop: bool,
    watchdog: Watchdog,
    time: f64,
    /// Time of the next servo update of the motion board.
    next_servo: f64,
    ideal: bool,
    noise: bool,
    runout: bool,
    roller_phase: f64,
    /// The lift-off's travel, 0 (down: the plunger free) to 1 (fully retracted), and where it
    /// is going.
    lift: f64,
    lift_up: bool,
    /// The largest contact force since the last read, N (the force amplifier's peak hold).
    peak_force: f64,
    probe_rng: ChaCha8Rng,
    force_rng: ChaCha8Rng,
    max_radius: f64,
    /// Injected faults (`crate::faults`): the spindle jammed; an offset in the slide loop's
    /// position feedback, m, which holds the carriage off its reference by that much.
    spindle_jammed: bool,
    loop_feedback_offset: f64,
}

impl SimStation {
    pub fn new(station: &StationPreset, part: &PartPreset, opt: &SimOptions) -> Self {
        let mut params = SimParams::new(station, part);
        params.slide.ideal = opt.ideal_slide;
        Self::from_params(params, opt)
    }

    pub fn from_params(params: SimParams, opt: &SimOptions) -> Self {
        // Independent streams, so turning one noise source off leaves the others' draws.
        let mut surface_rng = ChaCha8Rng::seed_from_u64(opt.seed);
        surface_rng.set_stream(1);
        let outline = Outline::new(params.part.radius, &params.part.form, params.part.roughness, &mut surface_rng);
        let mut field_rng = ChaCha8Rng::seed_from_u64(opt.seed);
        field_rng.set_stream(2);
        let field = FrictionField::new(params.friction.variation, &mut field_rng);
        let mut probe_rng = ChaCha8Rng::seed_from_u64(opt.seed);
        probe_rng.set_stream(3);
        let mut force_rng = ChaCha8Rng::seed_from_u64(opt.seed);
        force_rng.set_stream(4);
        let roller_phase = probe_rng.gen::<f64>() * TAU;
        let max_radius = outline.max_radius();
        let form_max_radius = {
            let plain = Outline::new(params.part.radius, &params.part.form, 0.0, &mut surface_rng.clone());
            plain.max_radius() + 4.0 * params.part.roughness
        };
        let home = params.slide.home;
        let board = MotionBoard::new(&params.slide, home);
        let info = params.info();
        let ideal = params.slide.ideal;
        let watchdog = Watchdog::new(params.watchdog_timeout);
        SimStation {
            watchdog,
            model: Model { params, outline, field, form_max_radius },
            info,
            plant: Plant::new(home, opt.part_centre),
            spindle: Spindle::new(),
            board,
            held: Held::default(),
            state: Lifecycle::Unconfigured,
            estop: false,
            time: 0.0,
            next_servo: 0.0,
            ideal,
            noise: opt.noise,
            runout: opt.runout,
            roller_phase,
            lift: 0.0,
            lift_up: false,
            peak_force: 0.0,
            probe_rng,
            force_rng,
            max_radius,
            spindle_jammed: false,
            loop_feedback_offset: 0.0,
        }
    }

    pub fn params(&self) -> &SimParams {
        &self.model.params
    }

    /// Ground truth, for tests, benchmarks and reports.
    pub fn oracle(&self) -> Oracle {
        let x = &self.plant.x;
        let pp = &self.model.params;
        let m = pp.part.mass;
        let w = self.spindle.speed;
        let z = [x.p[0] - x.anchor[0], x.p[1] - x.anchor[1]];
        let zn = z[0].hypot(z[1]);
        let stuck = self.plant.modes.part == PartMode::Stuck;
        let f = &self.plant.last_forces;
        let mut energy = 0.5 * m * (x.v[0] * x.v[0] + x.v[1] * x.v[1]) - 0.5 * m * w * w * (x.p[0] * x.p[0] + x.p[1] * x.p[1]);
        if let (Some(range), true) = (pp.friction.presliding, stuck) {
            energy += 0.5 * f.breakaway / range * zn * zn;
        }
        if self.plant.modes.contact && f.penetration > 0.0 {
            energy += 0.5 * pp.pusher.stiffness * f.penetration * f.penetration;
        }
        Oracle {
            time: self.time,
            table_angle: self.spindle.angle,
            spindle_speed: w,
            slide_position: x.s,
            slide_velocity: x.vs,
            slide_reference: if self.ideal { x.s } else { self.board.filtered_reference() },
            slide_reference_velocity: self.board.reference.velocity(),
            part_centre: x.p,
            part_velocity: x.v,
            part_mode: self.plant.modes.part,
            contact: self.plant.modes.contact,
            contact_force: if self.plant.modes.contact { f.contact.max(0.0) } else { 0.0 },
            presliding: if stuck && pp.friction.presliding.is_some() { zn } else { 0.0 },
            max_radius: self.max_radius,
            energy,
            events: self.plant.events,
            slide_motion_done: self.board.reference.motion_done(),
        }
    }

    /// Apply a force to the part (table frame, N), held until changed. Tests only: no real
    /// station can do this.
    pub fn set_external_force(&mut self, f: [f64; 2]) {
        self.held.external_force = f;
    }

    /// Give the part a velocity relative to the table (m/s, table frame). Tests only.
    pub fn kick_part(&mut self, v: [f64; 2]) {
        self.plant.x.v = v;
        if v != [0.0, 0.0] {
            self.plant.modes.part = PartMode::Sliding;
            let n = v[0].hypot(v[1]);
            self.plant.modes.slide_dir = [v[0] / n, v[1] / n];
        }
    }

    /// Jam the spindle (fault injection): it stands still whatever it is commanded.
    pub fn jam_spindle(&mut self, jammed: bool) {
        self.spindle_jammed = jammed;
    }

    /// Offset the motion board's position feedback by `by` m (fault injection: a slipping
    /// encoder coupling). The loop then holds the carriage `by` above its reference, in
    /// world +x, away from the part: a following error the controller sees on its own
    /// encoder reading, which is the true carriage position.
    pub fn offset_slide_loop(&mut self, by: f64) {
        self.loop_feedback_offset = by;
    }

    /// Exact probe geometry now (no runout or noise): the roller's envelope when the probe
    /// bridges, else the sharp intersection.
    pub fn probe_contact(&self) -> probe::ProbeContact {
        probe::contact(&self.model.outline, &self.model.params.probe, self.plant.x.s, self.plant.x.p, self.spindle.angle, true)
    }

    /// One motion-board servo period: encoder sample, loop update, held inputs, physics.
    fn servo_tick(&mut self) {
        let pp = &self.model.params;
        let period = pp.slide.servo_period;
        if self.ideal {
            let r = &mut self.board.reference;
            self.plant.x.s = r.position();
            self.plant.x.vs = r.velocity();
            let v0 = r.velocity();
            r.step(period);
            self.held.ideal_accel = (r.velocity() - v0) / period;
        } else {
            let measured = ((self.plant.x.s - self.loop_feedback_offset) / pp.slide.m_per_count).round() * pp.slide.m_per_count;
            self.board.update(&pp.slide, measured);
            self.held.motor_force = self.board.force;
        }
        self.move_lift(period);
        self.update_probe_force();
    }

    /// The lift-off moves its whole travel in the lift time.
    fn move_lift(&mut self, dt: f64) {
        let t = self.model.params.probe.lift_time;
        if t > 0.0 {
            let step = dt / t;
            self.lift = if self.lift_up { (self.lift + step).min(1.0) } else { (self.lift - step).max(0.0) };
        }
    }

    /// The plunger's reach under the lift-off, m: the full stroke when down, none when up.
    fn lift_limit(&self) -> f64 {
        (1.0 - self.lift) * self.model.params.probe.stroke
    }

    /// The gauging force on the part for the present geometry, held over the period.
    fn update_probe_force(&mut self) {
        let pp = &self.model.params;
        if pp.probe.max_force == 0.0 {
            // A probe without gauging force (the reaction model's) pushes nothing.
            self.held.probe_force = [0.0, 0.0];
            return;
        }
        let c = probe::sharp_contact(&self.model.outline, &pp.probe, self.plant.x.s, self.plant.x.p, self.spindle.angle).lifted_to(self.lift_limit());
        let f = probe::gauging_force(&pp.probe, &c);
        // Along the probe line toward the axis (world -x), in the table frame.
        let th = self.spindle.angle;
        self.held.probe_force = [-f * th.cos(), -f * th.sin()];
    }

    /// Advance physics by `dt` without a servo update.
    fn integrate(&mut self, dt: f64) -> Result<(), HalError> {
        if self.spindle_jammed {
            self.spindle.speed = 0.0;
            self.spindle.target = 0.0;
        }
        self.plant.clock = self.time;
        self.plant.advance(&self.model, &self.held, &self.spindle, dt, self.ideal).map_err(|f| HalError::Fault(format!("twin: {f}")))?;
        if self.plant.modes.contact {
            self.peak_force = self.peak_force.max(self.plant.last_forces.contact);
        }
        if self.probe_contact_touching() {
            // The roller turns with the surface passing under it.
            self.roller_phase += self.spindle.speed.abs() * self.model.params.part.radius / self.model.params.probe.roller_radius * dt;
            self.roller_phase = self.roller_phase.rem_euclid(TAU);
        }
        self.spindle.advance(dt);
        self.time += dt;
        Ok(())
    }

    fn probe_contact_touching(&self) -> bool {
        self.held.probe_force != [0.0, 0.0]
    }

    fn slide_mode(&self) -> SlideMode {
        self.board.reference.mode().into()
    }

    fn gauss(rng: &mut ChaCha8Rng) -> f64 {
        rng.sample::<f64, _>(StandardNormal)
    }
}

impl Station for SimStation {
    fn info(&self) -> &StationInfo {
        &self.info
    }
    fn lifecycle(&self) -> Lifecycle {
        self.state
    }
    fn configure(&mut self) -> Result<(), HalError> {
        self.state = self.state.after("configure")?;
        Ok(())
    }
    fn activate(&mut self) -> Result<(), HalError> {
        self.state = self.state.after("activate")?;
        self.board.reset(self.plant.x.s);
        self.watchdog.arm(self.time);
        Ok(())
    }
    fn deactivate(&mut self) -> Result<(), HalError> {
        self.state = self.state.after("deactivate")?;
        self.watchdog.disarm();
        self.board.reference.stop(self.info.slide_max_accel, false);
        self.spindle.target = 0.0;
        self.spindle.accel = self.info.spindle_max_accel;
        Ok(())
    }
    fn reset_fault(&mut self) -> Result<(), HalError> {
        if self.state == Lifecycle::Fault && self.slide_mode() != SlideMode::Disabled && self.board.reference.velocity() != 0.0 {
            return Err(HalError::Fault("the slide is still decelerating from the E-stop".into()));
        }
        self.state = self.state.after("reset_fault")?;
        self.estop = false;
        self.watchdog.clear();
        self.board.reset(self.plant.x.s);
        Ok(())
    }

    fn read(&mut self) -> Result<Feedback, HalError> {
        let pp = &self.model.params;
        let cpr = pp.spindle.counts_per_rev as f64;
        let c = probe::contact(&self.model.outline, &pp.probe, self.plant.x.s, self.plant.x.p, self.spindle.angle, true).lifted_to(self.lift_limit());
        let mut ext = c.extension;
        if c.touching {
            if self.runout {
                ext += pp.probe.runout * self.roller_phase.cos();
            }
            if self.noise {
                ext += pp.probe.noise * Self::gauss(&mut self.probe_rng);
            }
        }
        let ext = ext.clamp(0.0, pp.probe.stroke);
        let probe = ProbeReading {
            counts: (ext / pp.probe.m_per_count).round() as i64,
            over_range: c.over_range,
            bottomed_out: c.bottomed_out,
            lifted: self.lift > 0.0,
        };
        let f = if self.plant.modes.contact { self.plant.last_forces.contact.max(0.0) } else { 0.0 };
        let fs = &pp.force;
        let full_scale = fs.range * fs.v_per_n;
        let lsb = 2.0 * full_scale / 2f64.powi(fs.adc_bits as i32);
        let mut volts = f * fs.v_per_n;
        if self.noise {
            volts += fs.noise * fs.v_per_n * Self::gauss(&mut self.force_rng);
        }
        let volts = ((volts.clamp(-full_scale, full_scale)) / lsb).round() * lsb;
        // The peak hold follows the force between reads; it restarts at every read.
        let peak = ((std::mem::take(&mut self.peak_force) * fs.v_per_n).min(full_scale) / lsb).round() * lsb;
        Ok(Feedback {
            spindle_counts: (self.spindle.angle / TAU * cpr).floor() as i64,
            slide_counts: (self.plant.x.s / pp.slide.m_per_count).round() as i64,
            probe,
            force_volts: volts,
            force_peak_volts: peak.max(volts),
            slide_mode: self.slide_mode(),
            slide_motion_done: self.board.reference.motion_done(),
            stream_queued: self.board.reference.queued(),
            estop: self.estop,
            watchdog: self.watchdog.tripped(),
        })
    }

    fn command(&mut self, cmd: Command) -> Result<(), HalError> {
        if cmd == Command::EStop {
            // Works in any state.
            self.estop = true;
            self.emergency_stop();
            return Ok(());
        }
        if self.state != Lifecycle::Active {
            return Err(HalError::WrongState { action: cmd.name(), state: self.state });
        }
        self.info.check(&cmd)?;
        let r = &mut self.board.reference;
        match cmd {
            Command::SpindleSpeed { speed, accel } => {
                self.spindle.target = speed;
                self.spindle.accel = accel;
            }
            Command::SlideVelocity { velocity, accel } => r.set_velocity(velocity, accel),
            Command::SlideMove { target, velocity, accel } => r.move_to(target, velocity, accel),
            Command::SlideStream { velocities } => r.stream(&velocities, self.info.stream_period),
            Command::SlideStop { decel } => r.stop(decel, false),
            Command::EStop => unreachable!("handled above"),
            Command::ProbeLift { lifted } => self.lift_up = lifted,
        }
        Ok(())
    }

    fn heartbeat(&mut self) -> Result<(), HalError> {
        self.watchdog.beat(self.time);
        Ok(())
    }
}

impl VirtualTime for SimStation {
    fn time(&self) -> f64 {
        self.time
    }
    fn advance_to(&mut self, t: f64) -> Result<(), HalError> {
        if !(t >= self.time) {
            return Err(HalError::TimeBackwards { now: self.time, requested: t });
        }
        let period = self.model.params.slide.servo_period;
        // Travel outside the slide's range is refused at the command, but a velocity-mode
        // command held too long would leave it; the board's soft limit stops it there.
        while t - self.time > 1e-12 {
            if self.next_servo - self.time <= 1e-12 {
                // The drives check their watchdog every servo period, as a real drive does.
                if self.watchdog.expired(self.time) {
                    self.emergency_stop();
                }
                self.servo_tick();
                self.next_servo += period;
                self.soft_limits();
            }
            let dt = (self.next_servo.min(t) - self.time).max(0.0);
            if dt <= 0.0 {
                continue;
            }
            self.integrate(dt)?;
        }
        Ok(())
    }
}

impl SimStation {
    /// The drives' own emergency reaction, to an E-stop command or a tripped watchdog: the
    /// slide stops at the emergency rate and is disabled, the spindle brakes at its limit,
    /// the station faults.
    fn emergency_stop(&mut self) {
        self.state = Lifecycle::Fault;
        self.watchdog.disarm();
        let decel = self.model.params.slide.estop_decel;
        self.board.reference.stop(decel, true);
        self.spindle.target = 0.0;
        self.spindle.accel = self.info.spindle_max_accel;
    }

    /// The motion board's soft travel limits: a reference about to leave the travel is
    /// brought to rest at the maximum deceleration (and reported as a stop).
    fn soft_limits(&mut self) {
        let r = &mut self.board.reference;
        let v = r.velocity();
        let stop = v * v / (2.0 * self.info.slide_max_accel);
        let p = r.position();
        if (v < 0.0 && p - stop <= self.info.slide_min_position) || (v > 0.0 && p + stop >= self.info.slide_max_position) {
            if r.mode() == ringcenter_core::motion::ReferenceMode::Velocity {
                r.stop(self.info.slide_max_accel, false);
            }
        }
    }
}
