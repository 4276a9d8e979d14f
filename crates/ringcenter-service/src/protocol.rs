//! The host protocol (docs/protocol.md): every request body, response and stream message as a
//! Rust type, from which the JSON Schemas are generated (`schemas`). Units are in the key
//! names (`offset_um`, `theta_deg`, `force_n`); times `t` are station time, the cycle's own
//! clock in seconds, which runs at `speed` times the wall clock on the twin.
//!
//! Versioned: [`PROTOCOL_VERSION`] rises when a key is removed, renamed or changes meaning;
//! keys may be added without it, so clients ignore keys they do not know.

use ringcenter_station::events::{Event, Fault, PushPlanRecord, Timed};
use ringcenter_station::executor_rt::{LiveFrame, Timing};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

pub const PROTOCOL_VERSION: u32 = 1;

/// `POST /api/cycles`: start a cycle.
#[derive(Debug, Clone, PartialEq, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct StartCycle {
    /// A built-in part preset's name (`thesis-part-1`), or a part preset's whole TOML text.
    /// File paths are not accepted.
    pub part: String,
    /// Seed of the offset draw, the part's surface and every sensor's noise (default: the
    /// cycle's id).
    pub seed: Option<u64>,
    /// Initial offset of the part's centre, mm (default: drawn from the seed, 1 to 20 mm).
    pub offset_mm: Option<f64>,
    /// Direction of that offset in the table frame, deg (default: drawn from the seed).
    pub direction_deg: Option<f64>,
    /// The client's own id for this command: a repeated POST with the same id answers with
    /// the cycle the first one started instead of starting another.
    pub client_id: Option<String>,
}

/// The answer to `POST /api/cycles`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct CycleCreated {
    pub id: u64,
    /// True when `client_id` repeated an earlier command: no new cycle was started.
    pub repeated: bool,
}

/// Body of `POST /api/stop`, `/api/estop` and `/api/reset` (may be empty).
#[derive(Debug, Clone, PartialEq, Default, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Command {
    /// The client's own id for this command (repeating it is harmless: the answer says so).
    pub client_id: Option<String>,
}

/// The answer to a stop, E-stop or reset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct CommandAccepted {
    /// stop, estop or reset.
    pub command: String,
    /// The cycle it acts on, if one runs.
    pub cycle_id: Option<u64>,
    /// True when `client_id` repeated an earlier command (nothing was done again).
    pub repeated: bool,
    /// reset: a fault was cleared (false: there was none).
    pub cleared: bool,
}

/// Every error answer: `error` is a stable word, `message` says what and where.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct ErrorBody {
    /// bad_request, unauthorized, not_found, conflict, payload_too_large, internal.
    pub error: String,
    pub message: String,
    /// The request field at fault, when there is one (`offset_mm`, `part`).
    pub field: Option<String>,
}

/// Where the station is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum StationPhase {
    /// Ready for a cycle.
    Idle,
    /// A cycle runs.
    Running,
    /// A fault stopped the drives (stop category 0 or 1, or an E-stop): `POST /api/reset`
    /// before the next cycle.
    Faulted,
}

/// A fault as the protocol reports it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct FaultInfo {
    /// The fault's stable name (docs/faults.md): estop, collision, deadline_missed, ...
    pub reason: String,
    /// Its IEC 60204-1 stop category: 0, 1 or 2.
    pub stop_category: u8,
    /// Its figures as the event stream records them (JSON text; empty when it has none).
    pub detail: String,
}

impl From<&Fault> for FaultInfo {
    fn from(f: &Fault) -> FaultInfo {
        let detail = match serde_json::to_value(f) {
            Ok(serde_json::Value::Object(mut m)) => {
                m.remove("reason");
                if m.is_empty() {
                    String::new()
                } else {
                    serde_json::Value::Object(m).to_string()
                }
            }
            _ => String::new(),
        };
        FaultInfo { reason: f.name().to_string(), stop_category: ringcenter_station::safety::stop_category(f).number(), detail }
    }
}

/// Whether the process got real-time scheduling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct Realtime {
    /// SCHED_FIFO is permitted and memory is locked.
    pub granted: bool,
    /// The one warning line when not.
    pub warning: Option<String>,
}

/// `GET /api/status`, and the `status` of a snapshot.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct Status {
    pub protocol_version: u32,
    pub software_version: String,
    /// The station preset behind the service.
    pub station: String,
    pub phase: StationPhase,
    /// The running cycle, or the last one.
    pub cycle_id: Option<u64>,
    /// The running cycle's phase (follow, wait_push_angle, jump_in, ...).
    pub cycle_phase: Option<String>,
    /// Station time of the running or last cycle, s.
    pub station_time_s: f64,
    /// The fault that holds the station (phase faulted), or ended the last cycle.
    pub fault: Option<FaultInfo>,
    /// Pacing: station seconds per wall second.
    pub speed: f64,
    pub realtime: Realtime,
    /// The real-time executor's timing in the running or last cycle.
    pub timing: Option<Timing>,
    /// The built-in part presets `POST /api/cycles` takes by name.
    pub parts: Vec<String>,
}

/// `GET /api/cycles/{id}`.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct CycleView {
    pub id: u64,
    /// running or done.
    pub state: CycleState,
    pub part: String,
    pub seed: u64,
    pub initial_offset_mm: f64,
    pub initial_direction_deg: f64,
    /// The part's centring tolerance (the verdict's limit on offset plus uncertainty), um.
    pub tolerance_um: f64,
    /// Radius of the probe's roller tip, mm (0: a point tip): a model's reading on the part
    /// is the circle seen through this tip.
    pub roller_radius_mm: f64,
    /// The cycle's phase now (done at the end).
    pub phase: String,
    pub station_time_s: f64,
    pub pushes: usize,
    /// At the end, the run document `ringcenter run --json` prints for the same cycle
    /// (verdict, final offset and its uncertainty, pushes, times); null while it runs.
    pub result: Option<serde_json::Value>,
    /// Why the cycle could not run, when it could not (the result is then null).
    pub error: Option<String>,
    /// Station time at which an E-stop, or a controlled stop, from the host reached the
    /// target (its first servo tick after the command), s.
    pub estop_at_s: Option<f64>,
    pub stop_at_s: Option<f64>,
    /// `GET /api/cycles/{id}/report` serves the cycle's HTML report (as `ringcenter run
    /// --report` writes it).
    pub report: bool,
    /// `GET /api/cycles/{id}/roundness` serves the roundness sheet of its final revolution.
    pub roundness: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CycleState {
    Running,
    Done,
}

/// `GET /api/cycles/{id}/roundness`: the roundness sheet of a finished cycle's final
/// revolution (the feed-forward record), with the charts the HTML reports draw.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct RoundnessSheet {
    /// The profile filter in words (`Gaussian low-pass, 50 UPR cut-off`).
    pub filter: String,
    /// The filter's cut-off, UPR (null: no filter).
    pub cutoff_upr: Option<f64>,
    /// Samples in the revolution, and the highest UPR they resolve.
    pub points: usize,
    pub nyquist_upr: usize,
    /// Largest radius about the table axis (the MMC radius), and about the part's centre, mm.
    pub mmc_radius_mm: f64,
    pub mmc_radius_about_centre_mm: f64,
    /// The roller-tip runout removed first, in words (null: none).
    pub runout: Option<String>,
    /// The reference circles' table: its column headers and one row per circle (LSC, MZC,
    /// MCC, MIC), with RONt.
    pub reference_headers: Vec<String>,
    pub references: Vec<Vec<String>>,
    /// The strongest harmonics, strongest first.
    pub harmonics: Vec<HarmonicRow>,
    /// The polar profile as deviation from the LSC, magnified, the four reference circles and
    /// their contact points (SVG, the report's chart).
    pub profile_svg: String,
    /// The harmonic spectrum with the filter's cut-off marked (SVG, the report's chart).
    pub spectrum_svg: String,
}

#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct HarmonicRow {
    pub upr: usize,
    pub amplitude_um: f64,
    pub phase_deg: f64,
}

/// A push as planned, before it starts (in `live`) and as it starts (`push_planned`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct PushPlan {
    pub number: usize,
    /// The policy rule that asked for the push.
    pub rule: String,
    /// The model it was planned from: offset and direction (table frame).
    pub offset_before_um: f64,
    pub direction_before_deg: f64,
    pub distance_mm: f64,
    pub velocity_mm_per_min: f64,
    pub lead_angle_deg: f64,
    /// Table angle at which the push starts.
    pub theta_start_deg: f64,
    pub jump_in_target_mm: f64,
    pub final_target_mm: f64,
    /// The running offset P the plan includes.
    pub adaptation_um: f64,
    /// The move points this far from straight at the axis (a heavy part's oblique push).
    pub aim_off_axis_deg: f64,
}

impl From<&PushPlanRecord> for PushPlan {
    fn from(p: &PushPlanRecord) -> PushPlan {
        PushPlan {
            number: p.number,
            rule: p.rule.name().to_string(),
            offset_before_um: p.offset * 1e6,
            direction_before_deg: p.direction.to_degrees(),
            distance_mm: p.distance * 1e3,
            velocity_mm_per_min: p.velocity * 6e4,
            lead_angle_deg: p.lead_angle.to_degrees(),
            theta_start_deg: p.theta_start.to_degrees(),
            jump_in_target_mm: p.jump_in_target * 1e3,
            final_target_mm: p.final_target * 1e3,
            adaptation_um: p.adaptation * 1e6,
            aim_off_axis_deg: p.aim_off_axis.to_degrees(),
        }
    }
}

/// One event of the cycle's event stream, in the protocol's units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum StreamEvent {
    /// The cycle entered a phase.
    Phase {
        phase: String,
    },
    /// One acquired probe point (decimated on the stream to one per degree of table angle).
    Sample {
        theta_deg: f64,
        r_mm: f64,
        slide_mm: f64,
        probe_mm: f64,
    },
    /// A model of the part's centre (table frame) and its validity.
    Model {
        offset_um: f64,
        direction_deg: f64,
        radius_mm: f64,
        offset_std_um: f64,
        residual_rms_um: f64,
        points: usize,
        span_deg: f64,
        valid: bool,
    },
    PushPlanned(PushPlan),
    PushStarted {
        number: usize,
    },
    PushDone {
        number: usize,
        peak_force_n: f64,
        remaining_gap_um: f64,
        stroke_error_um: f64,
    },
    /// The first valid model after a push.
    PushJudged {
        number: usize,
        offset_after_um: f64,
        direction_after_deg: f64,
        angular_error_deg: f64,
    },
    /// The running offset P after a push or a model (kind: missed, stroke, response,
    /// external_move, none).
    Adaptation {
        kind: String,
        running_offset_um: f64,
    },
    FrictionEstimated {
        number: usize,
        mu_static: f64,
        planning_mu_static: f64,
        free_slide_um: f64,
    },
    SpindleSpeed {
        speed_rpm: f64,
    },
    /// The verdict is ok: offset plus expanded uncertainty (k = 2) inside the tolerance.
    Centred {
        offset_um: f64,
        direction_deg: f64,
        uncertainty_um: f64,
        rule: String,
    },
    NotDecidable {
        offset_um: f64,
        uncertainty_um: f64,
        rule: String,
    },
    /// The cycle's result evaluation: ok, not_ok or not_decidable.
    Verdict {
        verdict: String,
        decided_by: String,
    },
    /// The policy's rule, when it changes.
    Decided {
        rule: String,
    },
    Fault(FaultInfo),
    /// A probe reading the plausibility check rejected as a spike (the cycle steered by its
    /// prediction), with the cycle's count so far.
    ProbeRejected {
        theta_deg: f64,
        extension_mm: f64,
        count: u32,
    },
    /// The plausibility check that found the fault that follows (docs/faults.md).
    Detected {
        check: String,
    },
    /// The stop commanded for a fault: IEC 60204-1 category "0", "1" or "2".
    Stop {
        category: String,
    },
}

fn word<T: Serialize>(v: &T) -> String {
    match serde_json::to_value(v) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(other) => other.to_string(),
        Err(_) => String::new(),
    }
}

impl From<&Event> for StreamEvent {
    fn from(e: &Event) -> StreamEvent {
        use ringcenter_core::planning::adaptation::AdaptationEvent as A;
        match e {
            Event::Phase { phase } => StreamEvent::Phase { phase: word(phase) },
            Event::Sample(s) => StreamEvent::Sample { theta_deg: s.theta.to_degrees(), r_mm: s.r * 1e3, slide_mm: s.slide * 1e3, probe_mm: s.extension * 1e3 },
            Event::Model { estimate: m, valid, .. } => StreamEvent::Model {
                offset_um: m.offset * 1e6,
                direction_deg: m.direction.to_degrees(),
                radius_mm: m.radius * 1e3,
                offset_std_um: m.offset_std * 1e6,
                residual_rms_um: m.residual_rms * 1e6,
                points: m.points,
                span_deg: m.span.to_degrees(),
                valid: *valid,
            },
            Event::PushPlanned(p) => StreamEvent::PushPlanned(p.into()),
            Event::PushStarted { number } => StreamEvent::PushStarted { number: *number },
            Event::PushDone(d) => StreamEvent::PushDone {
                number: d.number,
                peak_force_n: d.peak_force,
                remaining_gap_um: d.remaining_gap * 1e6,
                stroke_error_um: d.stroke_error * 1e6,
            },
            Event::PushJudged { number, offset_after, direction_after, angular_error } => StreamEvent::PushJudged {
                number: *number,
                offset_after_um: offset_after * 1e6,
                direction_after_deg: direction_after.to_degrees(),
                angular_error_deg: angular_error.to_degrees(),
            },
            Event::Adaptation(a) => {
                let (kind, p) = match a {
                    A::Missed { p, .. } => ("missed", p),
                    A::Stroke { p, .. } => ("stroke", p),
                    A::Response { p, .. } => ("response", p),
                    A::ExternalMove { p, .. } => ("external_move", p),
                    A::None { p } => ("none", p),
                };
                StreamEvent::Adaptation { kind: kind.to_string(), running_offset_um: p * 1e6 }
            }
            Event::FrictionEstimated(f) => StreamEvent::FrictionEstimated {
                number: f.number,
                mu_static: f.mu_static,
                planning_mu_static: f.planning_mu_static,
                free_slide_um: f.free_slide * 1e6,
            },
            Event::SpindleSpeed { speed } => StreamEvent::SpindleSpeed { speed_rpm: speed * 60.0 / std::f64::consts::TAU },
            Event::Centred { offset, direction, uncertainty, rule } => StreamEvent::Centred {
                offset_um: offset * 1e6,
                direction_deg: direction.to_degrees(),
                uncertainty_um: uncertainty * 1e6,
                rule: rule.name().to_string(),
            },
            Event::NotDecidable { offset, uncertainty, rule } => {
                StreamEvent::NotDecidable { offset_um: offset * 1e6, uncertainty_um: uncertainty * 1e6, rule: rule.name().to_string() }
            }
            Event::Verdict { verdict, decided_by } => StreamEvent::Verdict { verdict: word(verdict), decided_by: decided_by.to_string() },
            Event::Decided { rule } => StreamEvent::Decided { rule: rule.name().to_string() },
            Event::Fault(f) => StreamEvent::Fault(f.into()),
            Event::ProbeRejected { theta, extension, count } => {
                StreamEvent::ProbeRejected { theta_deg: theta.to_degrees(), extension_mm: extension * 1e3, count: *count }
            }
            Event::Detected { check } => StreamEvent::Detected { check: check.name().to_string() },
            Event::Stop { category } => StreamEvent::Stop { category: word(category) },
        }
    }
}

/// An event with its station time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct TimedEvent {
    /// Station time, s.
    pub t: f64,
    #[serde(flatten)]
    pub event: StreamEvent,
}

impl From<&Timed> for TimedEvent {
    fn from(e: &Timed) -> TimedEvent {
        TimedEvent { t: e.t, event: (&e.event).into() }
    }
}

/// The station's state at one servo tick, decimated for display.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct LiveSample {
    /// Station time, s.
    pub t: f64,
    pub phase: String,
    /// Table angle, deg (unwrapped: it keeps counting past 360).
    pub theta_deg: f64,
    /// Pusher face position (world x) and probe plunger extension, mm.
    pub slide_mm: f64,
    pub probe_mm: f64,
    pub touching: bool,
    /// Force sensor, N (the push's force trace: every servo tick of a push is sent).
    pub force_n: f64,
    pub slide_mode: String,
    pub estop: bool,
}

impl From<&LiveFrame> for LiveSample {
    fn from(f: &LiveFrame) -> LiveSample {
        LiveSample {
            t: f.t,
            phase: word(&f.phase),
            theta_deg: f.theta.to_degrees(),
            slide_mm: f.slide * 1e3,
            probe_mm: f.probe_extension * 1e3,
            touching: f.touching,
            force_n: f.force,
            slide_mode: word(&f.slide_mode),
            estop: f.estop,
        }
    }
}

/// A cycle as a client that (re)connects needs it to draw the page.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct CycleSnapshot {
    pub cycle: CycleView,
    /// The cycle's events so far as the stream sent them: every event but samples, and the
    /// samples of the last two revolutions.
    pub events: Vec<TimedEvent>,
    /// The newest live sample.
    pub live: Option<LiveSample>,
    /// The push planned and waiting for its start angle.
    pub next_push: Option<PushPlan>,
}

/// Messages on `GET /api/stream` (server to client). `seq` numbers every message the service
/// sends, across clients and cycles; a snapshot carries the `seq` of the last message it
/// includes, and the stream goes on from the next one.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case")]
// Each message is built and serialised at once; its size in memory does not matter.
#[allow(clippy::large_enum_variant)]
pub enum StreamMessage {
    /// First on every connection (and after `lagged`): the whole state.
    Snapshot { seq: u64, t: f64, status: Status, cycle: Option<CycleSnapshot> },
    /// The station's state changed (a cycle started or ended, a fault, a reset).
    Status { seq: u64, t: f64, status: Status },
    /// The cycle's new events since the last message (10 Hz).
    Events { seq: u64, t: f64, cycle_id: u64, events: Vec<TimedEvent> },
    /// Live samples since the last message (10 Hz), and the plan of the next push.
    Live { seq: u64, t: f64, cycle_id: u64, samples: Vec<LiveSample>, next_push: Option<PushPlan> },
    /// The executor's timing (1 Hz).
    Timing { seq: u64, t: f64, cycle_id: u64, timing: Timing },
    /// A cycle ended: its result, the document `run --json` prints.
    CycleEnded { seq: u64, t: f64, cycle_id: u64, verdict: String, result: Option<serde_json::Value>, error: Option<String> },
    /// The results store's drift tracking raised an alert at this cycle (docs/records.md):
    /// the figure (`friction`, `gap_calibration`, `pushes`, `cycle_time`), the rule that
    /// signalled, and what moved and what to check.
    DriftAlert { seq: u64, t: f64, cycle_id: u64, alert: DriftNotice },
    /// This client fell behind and missed `missed` messages; a snapshot follows.
    Lagged { seq: u64, t: f64, missed: u64 },
    /// The answer to a client's `ping`.
    Pong { seq: u64, t: f64 },
    /// The client sent a frame the service does not take.
    Error { seq: u64, t: f64, message: String },
}

/// A drift alert as the stream carries it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
pub struct DriftNotice {
    pub metric: String,
    pub signal: String,
    /// What moved, and what to check ("friction up 30 % over the last 12 cycles: clean the
    /// table or check the part's surface").
    pub message: String,
}

/// Messages a client may send on the stream.
#[derive(Debug, Clone, PartialEq, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ClientMessage {
    /// Answered by `pong` (a liveness check).
    Ping,
}

/// Every message's JSON Schema, by name: the document docs/protocol.md lists.
pub fn schemas() -> Vec<(&'static str, serde_json::Value)> {
    fn s<T: JsonSchema>() -> serde_json::Value {
        serde_json::to_value(schemars::schema_for!(T)).unwrap_or(serde_json::Value::Null)
    }
    vec![
        ("start_cycle", s::<StartCycle>()),
        ("cycle_created", s::<CycleCreated>()),
        ("command", s::<Command>()),
        ("command_accepted", s::<CommandAccepted>()),
        ("error", s::<ErrorBody>()),
        ("status", s::<Status>()),
        ("cycle", s::<CycleView>()),
        ("roundness_sheet", s::<RoundnessSheet>()),
        ("stream_message", s::<StreamMessage>()),
        ("client_message", s::<ClientMessage>()),
    ]
}

/// The schemas as docs/protocol.md holds them, between its markers (checked by a test;
/// `cargo run -p ringcenter-service --example protocol_schemas` prints it).
pub fn schemas_markdown() -> String {
    let mut out = String::from("<!-- schemas: generated from crates/ringcenter-service/src/protocol.rs -->\n");
    for (name, schema) in schemas() {
        out.push_str(&format!("\n### `{name}`\n\n```json\n{}\n```\n", serde_json::to_string_pretty(&schema).unwrap_or_default()));
    }
    out.push_str("<!-- end of schemas -->\n");
    out
}
