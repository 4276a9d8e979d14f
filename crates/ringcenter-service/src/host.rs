//! The host side of the station (thesis ch. 3's host computer): it starts cycles on the
//! real-time executor, passes the operator's commands to the target, and runs the
//! communication task at 10 Hz, reading the target's rings into the cycle's record and out to
//! every client. It never runs on a real-time thread, and the target never waits on it: a
//! host that stops reading (every client gone, the process busy) costs the stream messages,
//! never the cycle.

use crate::document::run_document;
use crate::error::ApiError;
use crate::protocol::*;
use ringcenter_presets::{load_part, PartPreset, StationPreset, BUILTIN_PARTS};
use ringcenter_runner::run::{random_offset, run_cycle_rt, RunOutcome, RunSpec};
use ringcenter_station::events::{Event, Phase};
use ringcenter_station::executor_rt::{link, Commander, HostCommand, HostEnds, ModelStall, RtOptions, RtRun, Timing};
use ringcenter_station::CycleConfig;
use std::collections::BTreeMap;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};
use tokio::sync::broadcast;

/// The communication task's period (the thesis's 10 Hz host link).
pub const COMM_PERIOD: Duration = Duration::from_millis(100);
/// Timing goes out once a second.
const TIMING_PERIOD: Duration = Duration::from_secs(1);
/// Messages a client may fall behind by before it is told (`lagged`) and sent a new snapshot.
const BROADCAST_CAPACITY: usize = 1024;
/// Live samples outside a push go out at most this often per wall second; a push's are all
/// sent (its force trace).
const LIVE_PER_SECOND: f64 = 50.0;
/// Samples on the stream: one per this much table angle, rad (1 deg).
const SAMPLE_SPACING: f64 = std::f64::consts::PI / 180.0;
/// The host keeps the events of this many recent cycles (for snapshots), the view and result
/// of this many more; older cycles are the results store's.
const CYCLES_WITH_EVENTS: usize = 8;
const CYCLES_KEPT: usize = 1000;
/// Client ids remembered, per kind of command: a repeat comes within seconds, not hours.
const CLIENT_IDS_KEPT: usize = 256;

/// The most recent client ids and what their command did, oldest first.
struct Recent<V> {
    entries: std::collections::VecDeque<(String, V)>,
}

impl<V: Clone> Recent<V> {
    fn new() -> Recent<V> {
        Recent { entries: std::collections::VecDeque::with_capacity(CLIENT_IDS_KEPT) }
    }
    fn get(&self, id: &str) -> Option<V> {
        self.entries.iter().find(|(k, _)| k == id).map(|(_, v)| v.clone())
    }
    fn insert(&mut self, id: &str, v: V) {
        if self.entries.len() == CLIENT_IDS_KEPT {
            self.entries.pop_front();
        }
        self.entries.push_back((id.to_string(), v));
    }
}

/// What `GET /api/cycles/{id}` and the hook see of a cycle that has ended.
pub struct FinishedCycle<'a> {
    pub id: u64,
    pub spec: &'a RunSpec,
    pub outcome: &'a RunOutcome,
    pub run: &'a RtRun,
    /// The run document (`run --json`).
    pub document: &'a serde_json::Value,
}

/// Called on the host side when a cycle has ended, with its whole record (the results store
/// plugs in here); the drift alerts it returns go out on the stream.
pub type FinishedHook = Arc<dyn Fn(&FinishedCycle) -> Vec<DriftNotice> + Send + Sync>;

/// Renders a finished cycle's HTML report (the CLI's `run --report`); called once per cycle,
/// at its end.
pub type ReportHook = Arc<dyn Fn(&RunSpec, &RunOutcome) -> String + Send + Sync>;

/// The roundness sheet of a finished cycle's final revolution, as the reports draw it;
/// `None` without a full final revolution (a cycle stopped early).
fn roundness_sheet(spec: &RunSpec, out: &RunOutcome) -> Option<RoundnessSheet> {
    use ringcenter_report::roundness::{filter_words, reference_table, spectrum_chart, RoundnessChart};
    let roller = spec.station.probe.roller_radius_mm * 1e-3;
    let options = ringcenter_core::roundness::Options::default();
    let f = ringcenter_station::feedforward::record(&out.log, roller, ringcenter_runner::output::radius_bias(spec), &options).ok()??;
    let a = &f.analysis;
    let marks: Vec<(f64, String)> = a.runout.iter().map(|r| (r.expected_upr, format!("roller runout {:.1} UPR (removed)", r.expected_upr))).collect();
    let (headers, rows) = reference_table(a);
    Some(RoundnessSheet {
        filter: filter_words(a.filter.as_ref()),
        cutoff_upr: a.filter.as_ref().map(|f| f.cutoff_upr),
        points: a.points,
        nyquist_upr: a.nyquist_upr,
        mmc_radius_mm: a.mmc_radius * 1e3,
        mmc_radius_about_centre_mm: f.mmc_about_centre * 1e3,
        runout: a.runout.as_ref().map(|r| format!("{:.3} µm at {:.2} UPR", r.amplitude * 1e6, r.expected_upr)),
        reference_headers: headers.iter().map(|h| h.to_string()).collect(),
        references: rows,
        harmonics: a.harmonics.iter().map(|h| HarmonicRow { upr: h.upr, amplitude_um: h.amplitude * 1e6, phase_deg: h.phase.to_degrees() }).collect(),
        profile_svg: RoundnessChart::new("Roundness profile, deviation from the LSC", a).to_svg(),
        spectrum_svg: spectrum_chart(a, &marks),
    })
}

/// The twin's truth at one servo tick. Only for tests, through the Rust API
/// ([`TestHooks::record_oracle`]): never on the protocol, never to the controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OracleSample {
    pub t: f64,
    pub slide_position: f64,
    pub slide_velocity: f64,
    pub part_centre: [f64; 2],
    pub contact: bool,
}

/// Test-only settings, not reachable from the command line or the protocol.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TestHooks {
    /// Record the twin's oracle every tick ([`Host::oracle_trace`]).
    pub record_oracle: bool,
    /// Stall the modelling thread in every cycle.
    pub model_stall: Option<ModelStall>,
}

/// How the host runs.
#[derive(Clone)]
pub struct HostConfig {
    pub station: StationPreset,
    pub speed: f64,
    pub realtime: Realtime,
    pub hooks: TestHooks,
    pub on_finished: Option<FinishedHook>,
    pub report: Option<ReportHook>,
}

struct CycleRecord {
    id: u64,
    spec: RunSpec,
    phase: String,
    t: f64,
    pushes: usize,
    events: Vec<TimedEvent>,
    live: Option<LiveSample>,
    next_push: Option<PushPlan>,
    timing: Option<Timing>,
    result: Option<serde_json::Value>,
    verdict: Option<String>,
    error: Option<String>,
    fault: Option<FaultInfo>,
    oracle: Vec<OracleSample>,
    estop_at: Option<f64>,
    stop_at: Option<f64>,
    done: bool,
    report: Option<Arc<str>>,
    roundness: Option<Arc<RoundnessSheet>>,
}

impl CycleRecord {
    fn view(&self) -> CycleView {
        CycleView {
            id: self.id,
            state: if self.done { CycleState::Done } else { CycleState::Running },
            part: self.spec.part.name.clone(),
            seed: self.spec.seed,
            initial_offset_mm: self.spec.offset * 1e3,
            initial_direction_deg: self.spec.direction.to_degrees(),
            tolerance_um: self.spec.config.tolerance * 1e6,
            roller_radius_mm: self.spec.config.roller_radius * 1e3,
            phase: self.phase.clone(),
            station_time_s: self.t,
            pushes: self.pushes,
            result: self.result.clone(),
            error: self.error.clone(),
            estop_at_s: self.estop_at,
            stop_at_s: self.stop_at,
            report: self.report.is_some(),
            roundness: self.roundness.is_some(),
        }
    }

    fn snapshot(&self) -> CycleSnapshot {
        // Every event but samples, and the samples of the last two revolutions.
        let newest = self.events.iter().rev().find_map(|e| match e.event {
            StreamEvent::Sample { theta_deg, .. } => Some(theta_deg),
            _ => None,
        });
        let events = self
            .events
            .iter()
            .filter(|e| match (&e.event, newest) {
                (StreamEvent::Sample { theta_deg, .. }, Some(n)) => (n - theta_deg).abs() <= 720.0,
                _ => true,
            })
            .cloned()
            .collect();
        CycleSnapshot { cycle: self.view(), events, live: self.live.clone(), next_push: self.next_push.clone() }
    }
}

struct Running {
    id: u64,
    commander: Commander,
}

struct State {
    phase: StationPhase,
    fault: Option<FaultInfo>,
    cycles: BTreeMap<u64, CycleRecord>,
    running: Option<Running>,
    last: Option<u64>,
    next_id: u64,
    /// client_id -> what its command did (cycle id for starts).
    cycle_clients: Recent<u64>,
    command_clients: Recent<CommandAccepted>,
    seq: u64,
}

/// The station service's host side.
pub struct Host {
    cfg: HostConfig,
    state: Mutex<State>,
    tx: broadcast::Sender<Arc<str>>,
}

impl Host {
    pub fn new(cfg: HostConfig) -> Arc<Host> {
        let (tx, _) = broadcast::channel(BROADCAST_CAPACITY);
        let state = State {
            phase: StationPhase::Idle,
            fault: None,
            cycles: BTreeMap::new(),
            running: None,
            last: None,
            next_id: 1,
            cycle_clients: Recent::new(),
            command_clients: Recent::new(),
            seq: 0,
        };
        Arc::new(Host { cfg, state: Mutex::new(state), tx })
    }

    fn lock(&self) -> MutexGuard<'_, State> {
        // A panic while the lock was held left the state as it was at the panic: still the
        // best account there is.
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Number the message, serialise it once, send it to every client. Called with the lock
    /// held, so a snapshot taken under the lock and the stream after it neither miss nor
    /// repeat a message.
    fn send(&self, st: &mut State, make: impl FnOnce(u64) -> StreamMessage) {
        st.seq += 1;
        let msg = make(st.seq);
        if let Ok(text) = serde_json::to_string(&msg) {
            // No receiver (no client) is no error.
            let _ = self.tx.send(text.into());
        }
    }

    fn status_of(&self, st: &State) -> Status {
        let current = st.running.as_ref().map(|r| r.id).or(st.last);
        let rec = current.and_then(|id| st.cycles.get(&id));
        Status {
            protocol_version: PROTOCOL_VERSION,
            software_version: env!("CARGO_PKG_VERSION").to_string(),
            station: self.cfg.station.name.clone(),
            phase: st.phase,
            cycle_id: current,
            cycle_phase: rec.map(|r| r.phase.clone()),
            station_time_s: rec.map_or(0.0, |r| r.t),
            fault: st.fault.clone().or_else(|| rec.and_then(|r| r.fault.clone())),
            speed: self.cfg.speed,
            realtime: self.cfg.realtime.clone(),
            timing: rec.and_then(|r| r.timing),
            parts: BUILTIN_PARTS.iter().map(|(n, _)| n.to_string()).collect(),
        }
    }

    fn now_of(st: &State) -> f64 {
        st.running.as_ref().map(|r| r.id).or(st.last).and_then(|id| st.cycles.get(&id)).map_or(0.0, |r| r.t)
    }

    pub fn status(&self) -> Status {
        self.status_of(&self.lock())
    }

    pub fn cycle(&self, id: u64) -> Result<CycleView, ApiError> {
        self.lock().cycles.get(&id).map(CycleRecord::view).ok_or_else(|| ApiError::not_found(format!("no cycle {id}")))
    }

    /// A finished cycle's HTML report (kept for the last few cycles).
    pub fn report(&self, id: u64) -> Result<Arc<str>, ApiError> {
        let st = self.lock();
        let rec = st.cycles.get(&id).ok_or_else(|| ApiError::not_found(format!("no cycle {id}")))?;
        rec.report.clone().ok_or_else(|| ApiError::not_found(format!("cycle {id} has no report (it runs, it is too old, or this service renders none)")))
    }

    /// A finished cycle's roundness sheet (kept for the last few cycles).
    pub fn roundness(&self, id: u64) -> Result<Arc<RoundnessSheet>, ApiError> {
        let st = self.lock();
        let rec = st.cycles.get(&id).ok_or_else(|| ApiError::not_found(format!("no cycle {id}")))?;
        rec.roundness.clone().ok_or_else(|| {
            ApiError::not_found(format!("cycle {id} has no roundness sheet (it runs, it is too old, or it ended without a full final revolution)"))
        })
    }

    /// The twin's truth of cycle `id`, tick by tick, when [`TestHooks::record_oracle`] is on.
    pub fn oracle_trace(&self, id: u64) -> Option<Vec<OracleSample>> {
        self.lock().cycles.get(&id).filter(|r| r.done).map(|r| r.oracle.clone())
    }

    /// A new client: the snapshot to send first and the stream after it.
    pub fn subscribe(&self) -> (String, broadcast::Receiver<Arc<str>>) {
        let st = self.lock();
        let rx = self.tx.subscribe();
        (self.snapshot_of(&st), rx)
    }

    fn snapshot_of(&self, st: &State) -> String {
        let current = st.running.as_ref().map(|r| r.id).or(st.last);
        let msg = StreamMessage::Snapshot {
            seq: st.seq,
            t: Self::now_of(st),
            status: self.status_of(st),
            cycle: current.and_then(|id| st.cycles.get(&id)).map(CycleRecord::snapshot),
        };
        serde_json::to_string(&msg).unwrap_or_default()
    }

    /// A message for one client only (pong, error, lagged): numbered like the others.
    pub fn reply(&self, make: impl FnOnce(u64, f64) -> StreamMessage) -> String {
        let mut st = self.lock();
        st.seq += 1;
        let t = Self::now_of(&st);
        serde_json::to_string(&make(st.seq, t)).unwrap_or_default()
    }

    /// The part of a request: a built-in preset's name or a preset's TOML text.
    fn part_of(text: &str) -> Result<PartPreset, ApiError> {
        let name = text.trim();
        if BUILTIN_PARTS.iter().any(|(n, _)| *n == name) {
            return load_part(name).map_err(|e| ApiError::bad_field("part", e.to_string()));
        }
        if !text.contains('=') {
            let names: Vec<&str> = BUILTIN_PARTS.iter().map(|(n, _)| *n).collect();
            return Err(ApiError::bad_field("part", format!("part '{name}' is neither a built-in preset ({}) nor a preset's TOML text", names.join(", "))));
        }
        let mut part = PartPreset::parse(text, "the request's part").map_err(|e| ApiError::bad_field("part", e.to_string()))?;
        if part.name.is_empty() {
            part.name = "inline".to_string();
        }
        Ok(part)
    }

    /// The run a request asks for, its every value checked as `ringcenter run` checks its flags.
    fn spec_of(&self, req: &StartCycle, id: u64) -> Result<RunSpec, ApiError> {
        let part = Self::part_of(&req.part)?;
        let station = self.cfg.station.clone();
        let config = CycleConfig::new(&station, &part);
        let seed = req.seed.unwrap_or(id);
        let (drawn_offset, drawn_dir) = random_offset(seed, 1e-3, 20e-3);
        let offset = match req.offset_mm {
            Some(x) if !(x.is_finite() && x >= 0.0) => return Err(ApiError::bad_field("offset_mm", format!("offset_mm {x} must be a number of 0 or more"))),
            Some(x) if x >= part.outer_diameter_mm / 2.0 => {
                return Err(ApiError::bad_field("offset_mm", format!("offset_mm {x} is not inside the part's radius ({} mm)", part.outer_diameter_mm / 2.0)))
            }
            Some(x) => x * 1e-3,
            None => drawn_offset,
        };
        if offset > config.max_offset {
            return Err(ApiError::bad_field(
                "offset_mm",
                format!("offset_mm {} is beyond the largest offset the cycle's approach allows ({} mm)", offset * 1e3, config.max_offset * 1e3),
            ));
        }
        let direction = match req.direction_deg {
            Some(d) if d.is_finite() && d.abs() <= 360.0 => d.to_radians(),
            Some(d) => return Err(ApiError::bad_field("direction_deg", format!("direction_deg {d} must be a number within +-360"))),
            None => drawn_dir,
        };
        if let Some(c) = &req.client_id {
            if c.is_empty() || c.len() > 128 {
                return Err(ApiError::bad_field("client_id", format!("client_id must be 1 to 128 characters (got {})", c.len())));
            }
        }
        Ok(RunSpec { station, part, true_part: None, config, seed, offset, direction, pacing: Default::default(), injections: Vec::new() })
    }

    /// `POST /api/cycles`.
    pub fn start_cycle(self: &Arc<Self>, req: StartCycle) -> Result<CycleCreated, ApiError> {
        let mut st = self.lock();
        if let Some(id) = req.client_id.as_ref().and_then(|c| st.cycle_clients.get(c)) {
            return Ok(CycleCreated { id, repeated: true });
        }
        if let Some(r) = &st.running {
            return Err(ApiError::conflict(format!("cycle {} is running; stop it or wait for its end", r.id)));
        }
        if st.phase == StationPhase::Faulted {
            let why = st.fault.as_ref().map_or("a fault".to_string(), |f| f.reason.clone());
            return Err(ApiError::conflict(format!("the station is faulted ({why}): POST /api/reset once it is safe")));
        }
        let id = st.next_id;
        let spec = self.spec_of(&req, id)?;
        let speed = self.cfg.speed;
        let (commander, ends, target) = link(spec.config.servo_rate, speed);
        let hooks = self.cfg.hooks;
        let opts = RtOptions { speed, fifo: true, model_stall: hooks.model_stall };
        let run_spec = spec.clone();
        let thread = std::thread::Builder::new().name(format!("cycle-{id}")).spawn(move || {
            let mut trace = Vec::new();
            let tap = |s: &ringcenter_sim::FaultInjector<ringcenter_sim::SimStation>| {
                if hooks.record_oracle {
                    let o = s.inner().oracle();
                    trace.push(OracleSample {
                        t: o.time,
                        slide_position: o.slide_position,
                        slide_velocity: o.slide_velocity,
                        part_centre: o.part_centre,
                        contact: o.contact,
                    });
                }
            };
            let run = run_cycle_rt(&run_spec, opts, target, tap);
            (run, trace)
        });
        let thread = thread.map_err(|e| ApiError::internal(format!("cannot start the cycle's thread: {e}")))?;
        st.next_id += 1;
        if let Some(c) = &req.client_id {
            st.cycle_clients.insert(c, id);
        }
        let record = CycleRecord {
            id,
            spec,
            phase: "idle".into(),
            t: 0.0,
            pushes: 0,
            events: Vec::new(),
            live: None,
            next_push: None,
            timing: None,
            result: None,
            verdict: None,
            error: None,
            fault: None,
            oracle: Vec::new(),
            estop_at: None,
            report: None,
            roundness: None,
            stop_at: None,
            done: false,
        };
        st.cycles.insert(id, record);
        st.running = Some(Running { id, commander });
        st.last = Some(id);
        st.phase = StationPhase::Running;
        st.fault = None;
        let status = self.status_of(&st);
        self.send(&mut st, |seq| StreamMessage::Status { seq, t: 0.0, status });
        drop(st);
        tokio::spawn(self.clone().communicate(id, ends, thread));
        Ok(CycleCreated { id, repeated: false })
    }

    fn repeated(st: &State, client: &Option<String>) -> Option<CommandAccepted> {
        client.as_ref().and_then(|c| st.command_clients.get(c)).map(|a| CommandAccepted { repeated: true, ..a })
    }

    fn remember(st: &mut State, client: &Option<String>, a: &CommandAccepted) {
        if let Some(c) = client {
            st.command_clients.insert(c, a.clone());
        }
    }

    /// `POST /api/stop` and `/api/estop`.
    pub fn command(&self, cmd: HostCommand, req: Command) -> Result<CommandAccepted, ApiError> {
        let mut st = self.lock();
        if let Some(a) = Self::repeated(&st, &req.client_id) {
            return Ok(a);
        }
        let name = if cmd == HostCommand::EStop { "estop" } else { "stop" };
        let cycle_id = match st.running.as_mut() {
            Some(r) => {
                if r.commander.push(cmd).is_err() {
                    // 64 commands queued and none taken: the target has stopped ticking.
                    return Err(ApiError::internal("the target does not take commands (its command ring is full)"));
                }
                Some(r.id)
            }
            None if cmd == HostCommand::EStop => {
                // No cycle: the E-stop still holds the station until it is reset.
                st.phase = StationPhase::Faulted;
                st.fault = Some(FaultInfo { reason: "estop".into(), stop_category: 1, detail: String::new() });
                let status = self.status_of(&st);
                let t = Self::now_of(&st);
                self.send(&mut st, |seq| StreamMessage::Status { seq, t, status });
                None
            }
            None => return Err(ApiError::conflict("no cycle is running")),
        };
        let a = CommandAccepted { command: name.into(), cycle_id, repeated: false, cleared: false };
        Self::remember(&mut st, &req.client_id, &a);
        Ok(a)
    }

    /// `POST /api/reset`.
    pub fn reset(&self, req: Command) -> Result<CommandAccepted, ApiError> {
        let mut st = self.lock();
        if let Some(a) = Self::repeated(&st, &req.client_id) {
            return Ok(a);
        }
        if let Some(r) = &st.running {
            return Err(ApiError::conflict(format!("cycle {} is still running: the station is not at rest yet", r.id)));
        }
        let cleared = st.phase == StationPhase::Faulted;
        if cleared {
            st.phase = StationPhase::Idle;
            st.fault = None;
            let status = self.status_of(&st);
            let t = Self::now_of(&st);
            self.send(&mut st, |seq| StreamMessage::Status { seq, t, status });
        }
        let a = CommandAccepted { command: "reset".into(), cycle_id: st.last, repeated: false, cleared };
        Self::remember(&mut st, &req.client_id, &a);
        Ok(a)
    }

    /// The communication task of cycle `id`: every 100 ms, read what the target wrote.
    async fn communicate(self: Arc<Self>, id: u64, mut ends: HostEnds, thread: std::thread::JoinHandle<CycleThreadResult>) {
        let mut tick = tokio::time::interval(COMM_PERIOD);
        tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
        let mut pump = Pump::new(self.cfg.speed);
        loop {
            tick.tick().await;
            let ended = thread.is_finished();
            self.pump(id, &mut ends, &mut pump, false);
            if ended {
                break;
            }
        }
        self.pump(id, &mut ends, &mut pump, true);
        let joined = thread.join();
        self.finish(id, joined);
    }

    fn pump(&self, id: u64, ends: &mut HostEnds, pump: &mut Pump, last: bool) {
        let mut events = Vec::new();
        while let Ok(e) = ends.events.pop() {
            if let Event::Sample(s) = &e.event {
                if (s.theta - pump.last_sample_theta).abs() < SAMPLE_SPACING {
                    continue;
                }
                pump.last_sample_theta = s.theta;
            }
            events.push(TimedEvent::from(&e));
        }
        let mut samples = Vec::new();
        let mut next_push = None;
        let mut newest = None;
        while let Ok(f) = ends.live.pop() {
            let pushing = matches!(f.phase, Phase::JumpIn | Phase::Pause | Phase::ControlledMove);
            if pushing || f.t - pump.last_live_t >= pump.live_spacing {
                pump.last_live_t = f.t;
                samples.push(LiveSample::from(&f));
            }
            next_push = f.next_push.as_ref().map(PushPlan::from);
            newest = Some(f);
        }
        let timing_due = last || pump.last_timing.elapsed() >= TIMING_PERIOD;
        let timing = timing_due.then(|| ends.timing());
        if timing_due {
            pump.last_timing = Instant::now();
        }
        let t = ends.station_time();
        let mut st = self.lock();
        let Some(rec) = st.cycles.get_mut(&id) else { return };
        rec.t = rec.t.max(t);
        for e in &events {
            match &e.event {
                StreamEvent::Phase { phase } => rec.phase = phase.clone(),
                StreamEvent::PushStarted { .. } => rec.pushes += 1,
                _ => {}
            }
        }
        rec.events.extend(events.iter().cloned());
        if let Some(f) = &newest {
            rec.live = Some(LiveSample::from(f));
            rec.next_push = next_push.clone();
        }
        if let Some(tm) = timing {
            rec.timing = Some(tm);
        }
        if !events.is_empty() {
            self.send(&mut st, |seq| StreamMessage::Events { seq, t, cycle_id: id, events });
        }
        if newest.is_some() {
            self.send(&mut st, |seq| StreamMessage::Live { seq, t, cycle_id: id, samples, next_push });
        }
        if let Some(timing) = timing {
            self.send(&mut st, |seq| StreamMessage::Timing { seq, t, cycle_id: id, timing });
        }
    }

    fn finish(&self, id: u64, joined: std::thread::Result<CycleThreadResult>) {
        let mut st = self.lock();
        st.running = None;
        let (outcome, trace) = match joined {
            Ok((r, trace)) => (r, trace),
            Err(_) => (Err("the cycle's thread panicked".to_string()), Vec::new()),
        };
        let Some(rec) = st.cycles.get_mut(&id) else { return };
        rec.done = true;
        rec.oracle = trace;
        let mut station_fault = None;
        match &outcome {
            Ok((out, run)) => {
                let doc = run_document(&rec.spec, out);
                rec.verdict = doc.get("verdict").and_then(|v| v.as_str()).map(str::to_string);
                rec.fault = out.result.fault.as_ref().map(FaultInfo::from);
                rec.phase = "done".into();
                rec.t = rec.t.max(out.result.total_time);
                (rec.estop_at, rec.stop_at) = (run.estop_at, run.stop_at);
                // A stop that took the drives' power (category 0 or 1) holds the station.
                station_fault = rec.fault.clone().filter(|f| f.stop_category <= 1);
                rec.result = Some(doc);
                rec.roundness = roundness_sheet(&rec.spec, out).map(Arc::new);
                rec.report = self.cfg.report.as_ref().map(|r| Arc::from(r(&rec.spec, out)));
            }
            Err(e) => {
                rec.error = Some(e.clone());
                rec.phase = "done".into();
            }
        }
        let (t, verdict, result, error) = (rec.t, rec.verdict.clone().unwrap_or_else(|| "not_ok".into()), rec.result.clone(), rec.error.clone());
        st.phase = if station_fault.is_some() { StationPhase::Faulted } else { StationPhase::Idle };
        st.fault = station_fault;
        self.send(&mut st, |seq| StreamMessage::CycleEnded { seq, t, cycle_id: id, verdict, result, error });
        let status = self.status_of(&st);
        self.send(&mut st, |seq| StreamMessage::Status { seq, t, status });
        Self::prune(&mut st);
        let (spec, doc) = st.cycles.get(&id).map_or((None, None), |r| (Some(r.spec.clone()), r.result.clone()));
        drop(st);
        // The hook may take its time (a database write): never under the lock.
        if let (Some(h), Some(spec), Ok((out, run)), Some(doc)) = (&self.cfg.on_finished, spec, &outcome, doc) {
            let alerts = h(&FinishedCycle { id, spec: &spec, outcome: out, run, document: &doc });
            if !alerts.is_empty() {
                let mut st = self.lock();
                for alert in alerts {
                    self.send(&mut st, |seq| StreamMessage::DriftAlert { seq, t, cycle_id: id, alert });
                }
            }
        }
    }

    /// Keep the events of the last few cycles and the results of the last many.
    fn prune(st: &mut State) {
        let ids: Vec<u64> = st.cycles.keys().rev().copied().collect();
        for (age, id) in ids.into_iter().enumerate() {
            if age >= CYCLES_KEPT {
                st.cycles.remove(&id);
            } else if age >= CYCLES_WITH_EVENTS {
                if let Some(r) = st.cycles.get_mut(&id) {
                    r.events = Vec::new();
                    r.oracle = Vec::new();
                    r.report = None;
                    r.roundness = None;
                }
            }
        }
    }

    /// Wait until no cycle runs (tests and shutdown), at most `limit`.
    pub async fn idle(&self, limit: Duration) -> bool {
        let until = Instant::now() + limit;
        while Instant::now() < until {
            if self.lock().running.is_none() {
                return true;
            }
            tokio::time::sleep(Duration::from_millis(20)).await;
        }
        false
    }
}

type CycleThreadResult = (Result<(RunOutcome, RtRun), String>, Vec<OracleSample>);

/// The communication task's memory between reads: decimation state and the timing's clock.
struct Pump {
    last_sample_theta: f64,
    last_live_t: f64,
    /// Station time between two live samples outside a push, s.
    live_spacing: f64,
    last_timing: Instant,
}

impl Pump {
    fn new(speed: f64) -> Pump {
        Pump { last_sample_theta: f64::NEG_INFINITY, last_live_t: f64::NEG_INFINITY, live_spacing: speed / LIVE_PER_SECOND, last_timing: Instant::now() }
    }
}
