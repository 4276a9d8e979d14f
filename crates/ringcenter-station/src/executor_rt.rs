//! The real-time executor (DESIGN.md seam 3; thesis ch. 3's prioritised loops on the PXI
//! target): the cycle's tasks, unchanged, on threads that keep time by the monotonic clock.
//!
//! - The **servo thread** (SCHED_FIFO [`SERVO_PRIORITY`] where permitted) wakes on absolute
//!   deadlines one servo period apart (`clock_nanosleep(TIMER_ABSTIME)`: no drift) and runs the
//!   tick in the virtual executor's order: the plant's step (the twin's physics; nothing on
//!   real hardware), heartbeat, the host's commands, read, servo and acquisition, the model
//!   request, communication at the cycle's rate. It never waits on another thread, takes no
//!   lock, and allocates only where the cycle's own tasks do (counted: [`Timing`]).
//! - The **modelling thread** (SCHED_FIFO [`MODEL_PRIORITY`]) runs the [`Modeller`] whenever the
//!   servo has handed it a request (it is unparked; it parks again when the ring is empty).
//! - The **host side** (any thread, never real-time) holds the [`HostEnds`]: commands in, the
//!   event stream, live frames and the timing out, all through wait-free single-producer
//!   single-consumer rings (`rtrb`) and latest-value buffers (`triple_buffer`).
//!
//! The twin is stepped by the servo thread, one servo period of its time per tick, and paced
//! at `speed` times real time: its physics stays deterministic per tick; what may differ from
//! the virtual executor is when a model comes back (a tick later or more, as the threads
//! interleave).
//!
//! Safety duties, as the virtual executor's (its module says why): the heartbeat every tick,
//! stale feedback, the net; and deadlines measured, not modelled: a tick that wakes more than
//! one servo period late ([`deadline_limit_ns`]) E-stops the station and ends the cycle with
//! `deadline_missed`.

use crate::cycle::{Cycle, CycleResult, Modeller};
use crate::events::{Fault, Phase, PushPlanRecord, Timed};
use crate::executor::{stale_bound, ExecutorError, ExecutorStats, NET_MARGIN};
use crate::rt::alloc_count;
use crate::rt::clock::{now_ns, Periodic};
use crate::rt::histogram::{Histogram, Summary};
use crate::rt::privileges::{set_fifo, MODEL_PRIORITY, SERVO_PRIORITY};
use crate::safety::{self, StopCategory};
use ringcenter_hal::{HalError, SlideMode, Station};
use schemars::JsonSchema;
use serde::Serialize;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;

/// The fastest pacing: the twin's physics cannot be stepped faster than the machine runs it
/// anyway, and a wall period under 20 us is below what any scheduler keeps.
pub const MAX_SPEED: f64 = 1000.0;

/// How the real-time executor runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RtOptions {
    /// Station seconds per wall second (1: real time), in (0, [`MAX_SPEED`]].
    pub speed: f64,
    /// Ask for SCHED_FIFO on the servo and modelling threads.
    pub fifo: bool,
    /// Tests: the modelling thread stops working for this long once the cycle reaches this
    /// time.
    pub model_stall: Option<ModelStall>,
}

impl Default for RtOptions {
    fn default() -> RtOptions {
        RtOptions { speed: 1.0, fifo: true, model_stall: None }
    }
}

/// An injected stall of the modelling thread.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelStall {
    /// Cycle time it begins, s.
    pub at: f64,
    /// Wall time it lasts.
    pub lasts: Duration,
}

/// What the host may ask of the target while a cycle runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HostCommand {
    /// Controlled stop (category 2): stop, retract, spin down, power kept.
    Stop,
    /// Emergency stop (category 1): the drives' E-stop deceleration, then off.
    EStop,
}

/// One servo tick as the live view shows it (SI units; the host converts at its edge).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LiveFrame {
    /// Cycle time, s.
    pub t: f64,
    pub phase: Phase,
    /// Table angle, rad (unwrapped).
    pub theta: f64,
    /// Pusher face position, m (world x), and the probe's plunger extension, m.
    pub slide: f64,
    pub probe_extension: f64,
    /// The probe touches the part (neither over range nor bottomed out).
    pub touching: bool,
    /// Force sensor, N.
    pub force: f64,
    pub slide_mode: SlideMode,
    pub estop: bool,
    /// The push planned and waiting for its start angle.
    pub next_push: Option<PushPlanRecord>,
}

/// The part's learnt form as the servo hands it to the host (a latest value, written when it
/// changes): a fixed-size copy of the cycle's [`crate::form::FormMap`], so the servo thread
/// allocates nothing for it; the host builds the protocol's message from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FormFrame {
    /// Full-revolution fits folded into the map (0: nothing learnt yet).
    pub revolutions: usize,
    /// Every bin is filled: `profile` holds the form, else it is all zero.
    pub complete: bool,
    /// The form at the bins' centres, m (bin `k` at outline angle (k + 0.5) / BINS of a
    /// turn), as [`crate::form::FormMap::profile`].
    pub profile: [f64; crate::form::BINS],
    /// [`Cycle::form_subtracted_after`]: models logged after this cycle time are fitted to
    /// samples with the form subtracted.
    pub subtracted_after: Option<f64>,
}

impl FormFrame {
    const NONE: FormFrame = FormFrame { revolutions: 0, complete: false, profile: [0.0; crate::form::BINS], subtracted_after: None };

    /// Does it still say what the cycle's map and windows say?
    fn current(&self, cycle: &Cycle) -> bool {
        self.revolutions == cycle.form().revolutions() && self.subtracted_after == cycle.form_subtracted_after()
    }

    /// The frame of `form`: a copy, no allocation.
    pub fn of(form: &crate::form::FormMap, subtracted_after: Option<f64>) -> FormFrame {
        let mut f = FormFrame { revolutions: form.revolutions(), subtracted_after, ..FormFrame::NONE };
        // The cycle's map has BINS bins (form::BINS); a map of another size is not copied.
        if form.profile().len() == f.profile.len() {
            f.profile.copy_from_slice(form.profile());
            f.complete = true;
        }
        f
    }
}

/// Events a tick logs on average at most (a sample, and now and then a model or a phase).
const EVENTS_PER_TICK: usize = 2;
/// The reservation's cap (about 200 MB of events): a longer cycle grows its log as it goes.
const MAX_RESERVED_EVENTS: usize = 1 << 20;

/// Room in the rings to the host: a few seconds of events and frames at 1 kHz between two
/// 10 Hz host reads.
pub const EVENT_CAPACITY: usize = 16384;
pub const LIVE_CAPACITY: usize = 8192;
pub const COMMAND_CAPACITY: usize = 64;

/// The servo thread's own account, published at the communication rate.
#[derive(Debug, Clone, Copy, Default)]
struct ServoTiming {
    wake: Histogram,
    lateness: Histogram,
    tick: Histogram,
    plant: Histogram,
    servo: Histogram,
    comm: Histogram,
    ticks: u64,
    overruns: u64,
    deadline_misses: u64,
    fifo: bool,
    allocations: u64,
    events_dropped: u64,
    live_dropped: u64,
    model_points_dropped: u64,
}

/// The modelling thread's.
#[derive(Debug, Clone, Copy, Default)]
struct ModelTiming {
    task: Histogram,
    plan: Histogram,
    wake: Histogram,
    fifo: bool,
}

/// The executor's timing as the host reports it (`GET /api/status`, `ringcenter jitter`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, JsonSchema)]
pub struct Timing {
    /// The cycle's servo rate, Hz, and the pacing (station seconds per wall second).
    pub servo_rate_hz: f64,
    pub speed: f64,
    /// The servo's wall-clock period, us (the servo period over the speed).
    pub period_us: f64,
    /// The servo and modelling threads run under SCHED_FIFO.
    pub servo_fifo: bool,
    pub model_fifo: bool,
    pub ticks: u64,
    /// Ticks whose work took longer than the paced period.
    pub overruns: u64,
    /// Ticks that woke more than one servo period late ([`deadline_limit_ns`]; the first ends
    /// the cycle: `deadline_missed`).
    pub deadline_misses: u64,
    /// Servo wake-up latency: how late after its deadline the thread ran when it had slept
    /// (the system's share), and how late every tick began (overruns' debt included: what
    /// the deadline rule judges).
    pub wake_latency: Summary,
    pub lateness: Summary,
    /// Execution time of the whole tick and of its parts: the plant step (the twin's
    /// physics, with the read), the servo task (servo, acquisition, model request), the
    /// communication task.
    pub tick: Summary,
    pub plant: Summary,
    pub servo_task: Summary,
    pub comm_task: Summary,
    /// The modelling thread: time from its wake-up to the answers being out (one poll of
    /// the ring), the planning task's time on the same thread (one poll of its ring: a push's
    /// plan, a friction estimate), and its wake-up latency after the servo's request.
    pub model_task: Summary,
    pub plan_task: Summary,
    pub model_wake_latency: Summary,
    /// Heap allocations inside the servo and communication tasks on the servo thread (null:
    /// the counting allocator is not installed in this binary).
    pub servo_allocations: Option<u64>,
    /// Events and live frames the host rings had no room for (the host stopped reading), and
    /// points the modelling ring had none for (the modeller stalled).
    pub events_dropped: u64,
    pub live_dropped: u64,
    pub model_points_dropped: u64,
}

/// Cycle time, published by the servo thread for the host and the modelling thread, and
/// when the servo last handed the modeller a request (monotonic ns).
#[derive(Debug, Default)]
struct Clock {
    t_bits: AtomicU64,
    requested_ns: AtomicU64,
}

impl Clock {
    fn set(&self, t: f64) {
        self.t_bits.store(t.to_bits(), Ordering::Relaxed);
    }
    fn get(&self) -> f64 {
        f64::from_bits(self.t_bits.load(Ordering::Relaxed))
    }
}

/// The host's end of the command ring (one writer: the host serialises its commands).
pub type Commander = rtrb::Producer<HostCommand>;

/// The host's ends of the links from a running cycle.
pub struct HostEnds {
    pub events: rtrb::Consumer<Timed>,
    pub live: rtrb::Consumer<LiveFrame>,
    servo_timing: triple_buffer::Output<ServoTiming>,
    model_timing: triple_buffer::Output<ModelTiming>,
    form: triple_buffer::Output<FormFrame>,
    clock: Arc<Clock>,
    allocations_counted: bool,
    rate_hz: f64,
    speed: f64,
}

/// The target's ends, handed to [`run_rt`].
pub struct TargetEnds {
    commands: rtrb::Consumer<HostCommand>,
    events: rtrb::Producer<Timed>,
    live: rtrb::Producer<LiveFrame>,
    servo_timing: triple_buffer::Input<ServoTiming>,
    model_timing: triple_buffer::Input<ModelTiming>,
    form: triple_buffer::Input<FormFrame>,
    clock: Arc<Clock>,
}

/// The links of one cycle, for a cycle of servo rate `rate_hz` paced at `speed`.
pub fn link(rate_hz: f64, speed: f64) -> (Commander, HostEnds, TargetEnds) {
    let (commands, commands_rx) = rtrb::RingBuffer::new(COMMAND_CAPACITY);
    let (events_tx, events) = rtrb::RingBuffer::new(EVENT_CAPACITY);
    let (live_tx, live) = rtrb::RingBuffer::new(LIVE_CAPACITY);
    let (servo_in, servo_out) = triple_buffer::triple_buffer(&ServoTiming::default());
    let (model_in, model_out) = triple_buffer::triple_buffer(&ModelTiming::default());
    let (form_in, form_out) = triple_buffer::triple_buffer(&FormFrame::NONE);
    let clock = Arc::new(Clock::default());
    let host = HostEnds {
        events,
        live,
        servo_timing: servo_out,
        model_timing: model_out,
        form: form_out,
        clock: clock.clone(),
        allocations_counted: alloc_count::installed(),
        rate_hz,
        speed,
    };
    let target = TargetEnds { commands: commands_rx, events: events_tx, live: live_tx, servo_timing: servo_in, model_timing: model_in, form: form_in, clock };
    (commands, host, target)
}

impl HostEnds {
    /// The cycle time the servo has reached, s.
    pub fn station_time(&self) -> f64 {
        self.clock.get()
    }

    /// The part's learnt form, when the servo has published a new one since the last call.
    /// Read it after the events: the servo publishes it before the events of the same tick,
    /// so it already covers every model among the events read.
    pub fn form(&mut self) -> Option<FormFrame> {
        self.form.update().then(|| *self.form.output_buffer())
    }

    /// The executor's timing so far.
    pub fn timing(&mut self) -> Timing {
        let s = *self.servo_timing.read();
        let m = *self.model_timing.read();
        Timing {
            servo_rate_hz: self.rate_hz,
            speed: self.speed,
            period_us: 1e6 / self.rate_hz / self.speed,
            servo_fifo: s.fifo,
            model_fifo: m.fifo,
            ticks: s.ticks,
            overruns: s.overruns,
            deadline_misses: s.deadline_misses,
            wake_latency: s.wake.summary(),
            lateness: s.lateness.summary(),
            tick: s.tick.summary(),
            plant: s.plant.summary(),
            servo_task: s.servo.summary(),
            comm_task: s.comm.summary(),
            model_task: m.task.summary(),
            plan_task: m.plan.summary(),
            model_wake_latency: m.wake.summary(),
            servo_allocations: self.allocations_counted.then_some(s.allocations),
            events_dropped: s.events_dropped,
            live_dropped: s.live_dropped,
            model_points_dropped: s.model_points_dropped,
        }
    }
}

/// One cycle's end on the real-time executor.
#[derive(Debug, Clone, PartialEq)]
pub struct RtRun {
    pub result: CycleResult,
    pub stats: ExecutorStats,
    /// Cycle time at which the host's E-stop reached the target (its first tick after the
    /// command), s.
    pub estop_at: Option<f64>,
    /// Cycle time at which the host's controlled stop reached it, s.
    pub stop_at: Option<f64>,
}

/// Run one cycle to its end. `plant` brings the station to cycle time `t` at the start of each
/// tick (the twin: `advance_to`; real hardware: nothing, its time runs by itself). `observer`
/// sees the station and the tick's events after each tick on the servo thread, outside the
/// allocation count (tests and reports read the twin's oracle there; the cycle never does).
/// Returns when the cycle has ended; the host may keep reading its ends until then and after.
pub fn run_rt<S: Station + Send>(
    station: &mut S,
    cycle: &mut Cycle,
    opts: RtOptions,
    plant: impl FnMut(&mut S, f64) -> Result<(), HalError> + Send,
    observer: impl FnMut(&S, &[Timed]) + Send,
    target: TargetEnds,
) -> Result<RtRun, RtError> {
    crate::executor::check(cycle, station.info())?;
    if !(opts.speed > 0.0 && opts.speed <= MAX_SPEED) {
        return Err(RtError::Speed(opts.speed));
    }
    let Some(modeller) = cycle.take_modeller() else { return Err(RtError::ModellerAway) };
    // Room for the whole cycle's events: one sample and a few others per tick up to the net.
    let ticks = ((cycle.config().timeout + NET_MARGIN) / cycle.config().servo_period()).ceil() as usize;
    cycle.reserve_events(ticks.saturating_mul(EVENTS_PER_TICK).min(MAX_RESERVED_EVENTS));
    station.configure()?;
    station.activate()?;
    let TargetEnds { commands, events, live, servo_timing, model_timing, form, clock } = target;
    let done = AtomicBool::new(false);
    let period_ns = (cycle.config().servo_period() / opts.speed * 1e9).round() as u64;
    let (run, modeller) = std::thread::scope(|s| {
        let model = s.spawn(|| model_loop(modeller, model_timing, &clock, &done, opts, period_ns));
        let model_thread = model.thread().clone();
        let (clock, done, servo_cycle) = (&clock, &done, &mut *cycle);
        let servo = s.spawn(move || {
            let ends = ServoEnds { commands, events, live, timing: servo_timing, form, clock };
            let run = servo_loop(station, servo_cycle, opts, period_ns, plant, observer, ends, &model_thread);
            done.store(true, Ordering::Release);
            model_thread.unpark();
            run
        });
        let run = servo.join();
        (run, model.join())
    });
    match modeller {
        Ok(m) => cycle.return_modeller(m),
        Err(_) => return Err(RtError::ThreadPanicked("modelling")),
    }
    run.map_err(|_| RtError::ThreadPanicked("servo"))
}

/// Why the real-time executor could not run a cycle.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RtError {
    #[error(transparent)]
    Executor(#[from] ExecutorError),
    #[error("the speed factor {0} must lie in (0, {MAX_SPEED}]")]
    Speed(f64),
    #[error("the cycle's modelling task is already running elsewhere")]
    ModellerAway,
    #[error("the {0} thread panicked")]
    ThreadPanicked(&'static str),
}

impl From<HalError> for RtError {
    fn from(e: HalError) -> RtError {
        RtError::Executor(ExecutorError::Station(e))
    }
}

struct ServoEnds<'a> {
    commands: rtrb::Consumer<HostCommand>,
    events: rtrb::Producer<Timed>,
    live: rtrb::Producer<LiveFrame>,
    timing: triple_buffer::Input<ServoTiming>,
    form: triple_buffer::Input<FormFrame>,
    clock: &'a Clock,
}

impl ServoEnds<'_> {
    /// The communication task's hand-over: the form first, if it changed, then the events
    /// (the host reads them in the other order, [`HostEnds::form`]).
    fn communicate(&mut self, cycle: &mut Cycle, form: &mut FormFrame, timing: &mut ServoTiming) {
        if !form.current(cycle) {
            *form = FormFrame::of(cycle.form(), cycle.form_subtracted_after());
            self.form.write(*form);
        }
        let events = &mut self.events;
        let mut sink = |e: &Timed| {
            if events.push(e.clone()).is_err() {
                timing.events_dropped += 1;
            }
        };
        cycle.comm(&mut sink);
    }
}

#[allow(clippy::too_many_arguments)]
fn servo_loop<S: Station>(
    station: &mut S,
    cycle: &mut Cycle,
    opts: RtOptions,
    period_ns: u64,
    mut plant: impl FnMut(&mut S, f64) -> Result<(), HalError>,
    mut observer: impl FnMut(&S, &[Timed]),
    mut ends: ServoEnds,
    model_thread: &std::thread::Thread,
) -> RtRun {
    let mut timing = ServoTiming { fifo: opts.fifo && set_fifo(SERVO_PRIORITY).is_ok(), ..ServoTiming::default() };
    let cfg = cycle.config();
    let dt = cfg.servo_period();
    let comm_period = 1.0 / cfg.comm_rate;
    let net = cfg.timeout + NET_MARGIN;
    let stale_limit = stale_bound(station.info().watchdog_timeout);
    let mut stats = ExecutorStats::default();
    let (mut estop_at, mut stop_at) = (None, None);
    let mut next_comm = 0.0;
    let mut seen = 0;
    let mut stale_since: Option<f64> = None;
    let miss_limit_ns = deadline_limit_ns(dt, period_ns);
    let mut clock = Periodic::new(period_ns);
    let mut form = FormFrame::NONE;
    let mut k: u64 = 0;
    while !cycle.finished() {
        let wake = clock.wait();
        let woke = now_ns();
        let late = wake.late_ns;
        if wake.slept {
            timing.wake.record(late);
        }
        timing.lateness.record(late);
        k += 1;
        stats.ticks += 1;
        timing.ticks += 1;
        let t = k as f64 * dt;
        ends.clock.set(t);
        if let Err(e) = plant(station, t) {
            // The twin refused to step (its physics failed): nothing to steer any more.
            let _ = safety::stop(StopCategory::EStopThenOff, station);
            cycle.abort(t, Fault::SensorFault { detail: format!("the station could not advance: {e}") });
            break;
        }
        // A beat that does not get through is for the station's watchdog to notice, and tells
        // the cycle the link is down when reads fail too.
        let link_down = matches!(station.heartbeat(), Err(HalError::Communication(_)));
        while let Ok(c) = ends.commands.pop() {
            match c {
                HostCommand::Stop => {
                    stop_at.get_or_insert(t);
                    alloc_count::counting(|| cycle.request_stop(t, station));
                }
                HostCommand::EStop => {
                    estop_at.get_or_insert(t);
                    let _ = safety::stop(StopCategory::EStopThenOff, station);
                }
            }
        }
        let read = station.read();
        let plant_done = now_ns();
        timing.plant.record(plant_done - woke);
        let mut frame = None;
        match read {
            Ok(fb) => {
                stale_since = None;
                let ((), allocs) = alloc_count::counting(|| {
                    cycle.servo(t, &fb, station);
                    let model = cycle.model_due(&fb);
                    if model {
                        cycle.request_model(t, &fb);
                    }
                    // A model asked for, or a planning job sent during the servo task.
                    if cycle.plan_requested() | model {
                        ends.clock.requested_ns.store(now_ns(), Ordering::Relaxed);
                        model_thread.unpark();
                    }
                });
                timing.allocations += allocs;
                frame = Some(fb);
            }
            Err(_) => {
                stats.read_failures += 1;
                let since = *stale_since.get_or_insert(t);
                let stale_for = t - since + dt;
                stats.longest_stale_s = stats.longest_stale_s.max(stale_for);
                // No control on an old frame: the cycle's stale tick holds the last commands
                // and stops once the stale bound has passed.
                let ((), allocs) = alloc_count::counting(|| cycle.servo_stale(t, stale_for, link_down, station));
                timing.allocations += allocs;
                stats.feedback_lost |= stale_for > stale_limit * (1.0 + 1e-9);
            }
        }
        let servo_done = now_ns();
        timing.servo.record(servo_done - plant_done);
        if t >= next_comm {
            let ((), allocs) = alloc_count::counting(|| ends.communicate(cycle, &mut form, &mut timing));
            timing.allocations += allocs;
            next_comm += comm_period;
            timing.model_points_dropped = cycle.model_points_dropped();
            timing.comm.record(now_ns() - servo_done);
            ends.timing.write(timing);
        }
        if let Some(fb) = frame {
            let info = station.info();
            let f = LiveFrame {
                t,
                phase: cycle.phase(),
                theta: info.spindle_angle(fb.spindle_counts),
                slide: info.slide_position(fb.slide_counts),
                probe_extension: info.probe_extension(fb.probe.counts),
                touching: !fb.probe.over_range && !fb.probe.bottomed_out,
                force: info.force(fb.force_volts),
                slide_mode: fb.slide_mode,
                estop: fb.estop,
                next_push: cycle.next_push(),
            };
            if ends.live.push(f).is_err() {
                timing.live_dropped += 1;
            }
        }
        let events = &cycle.log().events;
        alloc_count::not_counting(|| observer(station, &events[seen..]));
        seen = events.len();
        if t > net && !stats.net_fired {
            stats.net_fired = true;
            let _ = safety::stop(StopCategory::EStopThenOff, station);
            cycle.abort(t, Fault::Timeout { after_s: t });
        }
        // A deadline missed by more than one period: the last command ran unwatched for that
        // long. Stop the station as the table says (category 1) and end the cycle.
        if late > miss_limit_ns {
            timing.deadline_misses += 1;
            if !cycle.finished() {
                let _ = safety::stop(StopCategory::EStopThenOff, station);
                cycle.abort(t, Fault::DeadlineMissed { late_s: late as f64 * 1e-9 });
            }
        }
        let cost = now_ns() - woke;
        timing.tick.record(cost);
        if cost > period_ns {
            timing.overruns += 1;
            stats.overruns += 1;
        }
        stats.worst_cost_s = stats.worst_cost_s.max(cost as f64 * 1e-9 * opts.speed);
    }
    let events = &cycle.log().events;
    if seen < events.len() {
        observer(station, &events[seen..]);
    }
    // The last tick's hand-over.
    ends.communicate(cycle, &mut form, &mut timing);
    timing.model_points_dropped = cycle.model_points_dropped();
    ends.timing.write(timing);
    let result = cycle.result().cloned().expect("a finished cycle has a result");
    RtRun { result, stats, estop_at, stop_at }
}

/// How late a tick may wake before it is a missed deadline, ns: late by more than one servo
/// period of the station's own time. At real time that is the period itself. Paced faster,
/// the twin's time stands still while a tick is late (it is stepped, not running), and a tick
/// that wakes `late` after a compressed period of `paced` would have woken `late + paced -
/// period` after its deadline at real time: the limit is the lateness that is a miss at real
/// time, `2 period - paced`. Slower than real time, the paced period.
pub fn deadline_limit_ns(servo_period: f64, paced_period_ns: u64) -> u64 {
    let period = (servo_period * 1e9).round() as u64;
    paced_period_ns.max((2 * period).saturating_sub(paced_period_ns))
}

fn model_loop(mut m: Modeller, mut out: triple_buffer::Input<ModelTiming>, clock: &Clock, done: &AtomicBool, opts: RtOptions, period_ns: u64) -> Modeller {
    let mut timing = ModelTiming { fifo: opts.fifo && set_fifo(MODEL_PRIORITY).is_ok(), ..ModelTiming::default() };
    let mut stall = opts.model_stall;
    // Parked without work, the thread still looks every few periods (an unpark is never
    // lost, but the done flag is checked on the way).
    let idle = Duration::from_nanos(period_ns.saturating_mul(4).max(1_000));
    loop {
        if let Some(st) = stall {
            if clock.get() >= st.at {
                stall = None;
                std::thread::sleep(st.lasts);
            }
        }
        if m.has_work() {
            let t0 = now_ns();
            let fits = m.poll();
            let t1 = now_ns();
            if fits > 0 {
                timing.task.record(t1 - t0);
            }
            if m.poll_plans() > 0 {
                timing.plan.record(now_ns() - t1);
            }
            out.write(timing);
            continue;
        }
        if done.load(Ordering::Acquire) {
            break;
        }
        std::thread::park_timeout(idle);
        if m.has_work() {
            // From the servo's unpark to running (or from the request, if the timeout woke it).
            timing.wake.record(now_ns().saturating_sub(clock.requested_ns.load(Ordering::Relaxed)));
        }
    }
    m
}
