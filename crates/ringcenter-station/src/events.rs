//! The one record of what happened in a cycle (DESIGN.md seam 4): a time-stamped event
//! stream and the final result. Summaries, JSON, traces, reports and (later) the results
//! store and the dashboard are views of it.

use crate::policy::verdict::Evaluation;
use crate::policy::Rule;
use ringcenter_core::geometry::validity::Decision;
use ringcenter_core::geometry::Estimate;
use ringcenter_core::planning::adaptation::AdaptationEvent;
use serde::{Deserialize, Serialize};

/// States of the cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    Idle,
    SpinUp,
    Approach,
    Search,
    Follow,
    WaitPushAngle,
    /// The table decelerates to stand still at the push angle (a heavy part's quantum push).
    StopForPush,
    JumpIn,
    Pause,
    ControlledMove,
    /// After a push with the probe lifted: the slide backs off to where the plunger will land
    /// at its following extension.
    BackOff,
    /// The lift-off lets the plunger back down onto the part.
    LowerProbe,
    Settle,
    Retract,
    SpinDown,
    Done,
    Faulted,
}

/// Why a cycle stopped short of centring.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum Fault {
    Timeout {
        after_s: f64,
    },
    Collision {
        force_n: f64,
    },
    UnplannedContact {
        force_n: f64,
    },
    EStop,
    NoPart {
        detail: String,
    },
    PartSlipped {
        detail: String,
    },
    /// A push left the part much further off centre than it found it: friction could not stop
    /// it against the probe's gauging force (the station's envelope, thesis ch. 3).
    PartRunsAway {
        detail: String,
    },
    ProbeOverRange,
    SensorFault {
        detail: String,
    },
    TooManyPushes {
        pushes: usize,
    },
    Planning {
        detail: String,
    },
    /// The link to the station is down (commands, heartbeat or reads do not get through), or
    /// the drives report their watchdog tripped.
    CommunicationLoss {
        detail: String,
    },
    /// Reads kept failing or returned the same frame for longer than the bound.
    StaleFeedback {
        for_s: f64,
    },
    /// An axis does not do what it is commanded: commands ignored, a following error beyond
    /// its bound.
    DriveNotFollowing {
        axis: String,
        detail: String,
    },
    /// The probe reads the same counts while the surface under it must move.
    ProbeStuck {
        detail: String,
    },
    /// More probe readings faster than the part can move than the model can reject.
    ProbeSpikes {
        count: usize,
    },
    /// The probe shows no noise at all: a dead channel.
    ProbeDead {
        detail: String,
    },
    /// The force sensor shows no noise floor, or no force where contact is certain.
    ForceSensorDead {
        detail: String,
    },
    /// The spindle encoder moved by more than the table can turn in one period.
    EncoderJump {
        counts: i64,
    },
    /// The spindle is commanded to turn and its encoder stands still.
    SpindleStall {
        detail: String,
    },
    /// A servo deadline was missed by more than one period.
    DeadlineMissed {
        late_s: f64,
    },
    /// A task took longer than its budget in the servo tick.
    PlanningOverrun {
        cost_s: f64,
    },
    /// The measurement cannot decide the part's centre (too short an arc, a dead signal, an
    /// estimate beyond the radius).
    NotDecidable {
        detail: String,
    },
    /// The part was moved by something else than a push (a knock, an external force).
    PartKnocked {
        detail: String,
    },
    /// A controlled stop was asked from outside the cycle (the operator).
    StopRequested,
}

impl Fault {
    /// Short name, for tables and exit messages.
    pub fn name(&self) -> &'static str {
        match self {
            Fault::Timeout { .. } => "timeout",
            Fault::Collision { .. } => "collision",
            Fault::UnplannedContact { .. } => "unplanned_contact",
            Fault::EStop => "estop",
            Fault::NoPart { .. } => "no_part",
            Fault::PartSlipped { .. } => "part_slipped",
            Fault::PartRunsAway { .. } => "part_runs_away",
            Fault::ProbeOverRange => "probe_over_range",
            Fault::SensorFault { .. } => "sensor_fault",
            Fault::TooManyPushes { .. } => "too_many_pushes",
            Fault::Planning { .. } => "planning",
            Fault::CommunicationLoss { .. } => "communication_loss",
            Fault::StaleFeedback { .. } => "stale_feedback",
            Fault::DriveNotFollowing { .. } => "drive_not_following",
            Fault::ProbeStuck { .. } => "probe_stuck",
            Fault::ProbeSpikes { .. } => "probe_spikes",
            Fault::ProbeDead { .. } => "probe_dead",
            Fault::ForceSensorDead { .. } => "force_sensor_dead",
            Fault::EncoderJump { .. } => "encoder_jump",
            Fault::SpindleStall { .. } => "spindle_stall",
            Fault::DeadlineMissed { .. } => "deadline_missed",
            Fault::PlanningOverrun { .. } => "planning_overrun",
            Fault::NotDecidable { .. } => "not_decidable",
            Fault::PartKnocked { .. } => "part_knocked",
            Fault::StopRequested => "stop_requested",
        }
    }
}

/// One acquired point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Table angle, rad (unwrapped).
    pub theta: f64,
    /// Radius along the probe line, m.
    pub r: f64,
    /// Slide position and probe extension it came from, m.
    pub slide: f64,
    pub extension: f64,
}

/// A planned push, as logged.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PushPlanRecord {
    pub number: usize,
    pub offset: f64,
    pub direction: f64,
    pub radius: f64,
    pub velocity: f64,
    pub distance: f64,
    pub lead_angle: f64,
    pub theta_start: f64,
    pub jump_in_target: f64,
    pub final_target: f64,
    pub adaptation: f64,
    pub pushes_needed: usize,
    /// Deliberate overshoot added to the move (offset below the smallest move), m.
    pub detour: f64,
    /// The planned move points this far (rad, counter-clockwise) from straight at the axis:
    /// 0 except for a heavy part's oblique quantum push.
    pub aim_off_axis: f64,
    /// The policy's rule that asked for this push.
    pub rule: Rule,
    /// How far off the axis's direction the planar model of the part on the turning table
    /// expects the part's move to point, rad, counter-clockwise (`planning::table_slide`; 0 on
    /// a standing table). Logged, not yet aimed for: docs/cycle.md, "The push's timing".
    #[serde(default)]
    pub predicted_deflection: f64,
}

/// What a finished push did, as the controller measures it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PushOutcome {
    pub number: usize,
    pub peak_force: f64,
    /// Probe extension at the end of the stroke minus the reading at the pusher face, m
    /// (positive: the pusher stopped short of the part, eq. 6.17).
    pub remaining_gap: f64,
    /// Encoder position at the end against the commanded final target, m.
    pub stroke_error: f64,
}

/// One push's friction estimate and the value the next push is planned with.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrictionRecord {
    pub number: usize,
    /// This push's combined mu_s, and each estimator's (None: not measured or no information).
    pub mu_static: f64,
    pub from_force: Option<f64>,
    pub from_slide: Option<f64>,
    pub force_weight: f64,
    pub slide_weight: f64,
    /// Inputs: peak force sampled by the cycle, N; free slide measured (model move minus the
    /// planned travel past contact), m; contact velocity, m/s.
    pub peak_force: Option<f64>,
    pub free_slide: f64,
    pub velocity: f64,
    /// Running estimate the planner now uses (mean of this cycle's estimates).
    pub planning_mu_static: f64,
}

/// Something that happened, with the cycle time it happened at.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum Event {
    Phase {
        phase: Phase,
    },
    Sample(Sample),
    Model {
        estimate: Estimate,
        sem: Decision,
        covariance: Decision,
        valid: bool,
    },
    PushPlanned(PushPlanRecord),
    PushStarted {
        number: usize,
    },
    PushDone(PushOutcome),
    /// The first valid model after a push: the estimated offset it left.
    PushJudged {
        number: usize,
        offset_after: f64,
        direction_after: f64,
        angular_error: f64,
    },
    Adaptation(AdaptationEvent),
    /// Live friction estimate from a judged push (thesis eq. 6.12-6.15).
    FrictionEstimated(FrictionRecord),
    SpindleSpeed {
        speed: f64,
    },
    /// The verdict is ok: the offset plus its guard band (`policy::verdict::GUARD` combined
    /// standard uncertainties) is inside the tolerance; `uncertainty` is the expanded U (k = 2), m.
    Centred {
        offset: f64,
        direction: f64,
        uncertainty: f64,
        rule: Rule,
    },
    /// The station cannot resolve the tolerance on this part (its expanded uncertainty, m).
    NotDecidable {
        offset: f64,
        uncertainty: f64,
        rule: Rule,
    },
    /// The cycle's result evaluation and the rule or fault that decided it, at its end.
    Verdict {
        verdict: Evaluation,
        #[serde(deserialize_with = "static_name")]
        decided_by: StaticName,
    },
    /// The policy's rule for what the cycle does with its models now (waiting for data, a
    /// table speed change, a fault), logged when it changes; pushes carry theirs in
    /// `PushPlanned` and the verdict in `Centred`.
    Decided {
        rule: Rule,
    },
    Fault(Fault),
    /// A probe reading the plausibility checks rejected (it left the surface's predicted path
    /// by more than the part can move): not used for the model or the follower. `count` is the
    /// cycle's total so far.
    ProbeRejected {
        theta: f64,
        extension: f64,
        count: u32,
    },
    /// The plausibility check that found the fault logged next.
    Detected {
        check: crate::cycle::plausibility::Check,
    },
    /// The stop commanded for a fault (IEC 60204-1 category, from `safety::RULES`); a second
    /// one is a fault during a stop that needed a harder one.
    Stop {
        category: crate::safety::StopCategory,
    },
}

/// A rule's or a fault's name as the cycle writes it. The alias keeps serde from taking the
/// `&'static str` for a string borrowed from the input: a record read back goes through
/// [`static_name`].
pub type StaticName = &'static str;

/// Reads back a rule's or a fault's name (`decided_by`) as the `&'static str` the cycle wrote:
/// each distinct name read from a record (the results store) is kept once for the life of the
/// process, so reading many records costs no more than the names they hold.
pub fn static_name<'de, D: serde::Deserializer<'de>>(d: D) -> Result<&'static str, D::Error> {
    static NAMES: std::sync::Mutex<Vec<&'static str>> = std::sync::Mutex::new(Vec::new());
    let name = String::deserialize(d)?;
    let mut names = NAMES.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(known) = names.iter().find(|n| **n == name) {
        return Ok(known);
    }
    let kept: &'static str = Box::leak(name.into_boxed_str());
    names.push(kept);
    Ok(kept)
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Timed {
    pub t: f64,
    #[serde(flatten)]
    pub event: Event,
}

/// The event stream of one cycle.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EventLog {
    pub events: Vec<Timed>,
}

impl EventLog {
    pub fn push(&mut self, t: f64, event: Event) {
        self.events.push(Timed { t, event });
    }
    pub fn iter(&self) -> impl Iterator<Item = &Timed> {
        self.events.iter()
    }
}
