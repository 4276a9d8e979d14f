//! The documents a run and a batch leave: typed, with units in the key names, every key
//! documented (the doc comments are the JSON Schema's descriptions, `ringcenter schema run`),
//! and stamped with the shape's version and the software that made them. `ringcenter run
//! --json` and `batch --json` print these; the station service and the results store reuse them.
//!
//! A document is a view of the cycle's event stream and the simulator's truth (DESIGN.md, "one
//! record of what happened"). Figures that may be absent are `null`, never missing: every push
//! record carries every key.

use crate::batch::{BatchSpec, PartStats, TimeStats};
use crate::run::{RunOutcome, RunSpec};
use crate::safety::SafetyRecord;
use ringcenter_core::roundness::{Analysis, Evaluation, FilterKind, Options, Sampling};
use ringcenter_station::events::{Event, Fault, Phase};
use ringcenter_station::policy::verdict::Evaluation as Verdict;
use ringcenter_station::EventLog;
use schemars::JsonSchema;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt;

/// Version of the documents' shape. Raised when a key is removed, renamed or changes meaning;
/// keys may be added without raising it, so readers should ignore keys they do not know.
pub const SCHEMA_VERSION: u32 = 1;

/// The software that made a document: the package version and, when built from a git checkout,
/// the commit (`0.1.0 (git 8ff691b4c2d1)`). What `ringcenter --version` prints after the name.
pub const SOFTWARE_VERSION: &str = env!("RINGCENTER_SOFTWARE_VERSION");

/// [`SOFTWARE_VERSION`], for reports and other documents to print.
pub fn software_version() -> &'static str {
    SOFTWARE_VERSION
}

/// One centering cycle on the twin (`ringcenter run --json`).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct RunDocument {
    /// Version of this document's shape (see `ringcenter schema run`).
    pub schema_version: u32,
    /// The software that made the document: version and, built from a checkout, git commit.
    pub software_version: String,
    /// Part preset name (or the TOML file's stem).
    pub part: String,
    /// Station preset name (or the TOML file's stem).
    pub station: String,
    /// Seed of the offset draw, the part's surface and every sensor's noise.
    pub seed: u64,
    /// True initial offset of the part's centre from the axis, um.
    pub initial_offset_um: f64,
    /// Direction of the initial offset in the table frame, deg.
    pub initial_direction_deg: f64,
    /// Centred when the validated offset is within this, um.
    pub tolerance_um: f64,
    /// The result evaluation (OPC 40001-101): ok only when the offset plus its expanded
    /// uncertainty is inside the tolerance on a full revolution.
    pub verdict: VerdictName,
    /// The policy rule or the fault that ended the cycle.
    pub decided_by: String,
    /// The verdict is ok.
    pub centered: bool,
    /// Why the cycle stopped short of centring; null when it did not fault.
    pub fault: Option<FaultRecord>,
    /// Expanded uncertainty (k = 2) of the final estimated offset, um; null without a model.
    pub final_offset_uncertainty_um: Option<f64>,
    /// The simulator's true offset at the end, um.
    pub final_offset_true_um: f64,
    /// The last validated model's offset, um; null if no model was ever validated.
    pub final_offset_estimated_um: Option<f64>,
    /// Simulated time to the verdict or the fault, s.
    pub cycle_time_s: f64,
    /// Simulated time until retracted and spun down, s.
    pub total_time_s: f64,
    /// Pushes started.
    pub pushes: usize,
    /// Pushes whose true move carried the centre past the axis.
    pub overshoots: usize,
    /// Wall-clock time of the simulation, s (the one figure that differs between runs of one seed).
    pub wall_time_s: f64,
    /// One record per push, in order.
    pub pushes_log: Vec<PushRecord>,
    /// Every phase the cycle went through, in order, to the end of its spin-down (where its
    /// time went: approach, search, following, waiting for the push angle, the push's moves,
    /// settling, retract).
    pub phases: Vec<PhaseSpan>,
    /// What the next machine is told (thesis ch. 6): the final revolution's roundness, runout
    /// removed; null when the cycle ended without a full final revolution.
    pub feedforward: Option<FeedforwardRecord>,
    /// Why the final revolution could not be analysed; null when the record is there or there was
    /// no full final revolution to analyse.
    pub feedforward_error: Option<String>,
    /// With injected faults (`--inject`): what a safety reviewer asks of the run, from the twin's
    /// truth (docs/faults.md); null without injections.
    pub safety: Option<SafetyRecord>,
}

impl RunDocument {
    pub fn new(spec: &RunSpec, out: &RunOutcome) -> RunDocument {
        let (feedforward, feedforward_error) = match feedforward(spec, out) {
            Ok(f) => (f, None),
            Err(e) => (None, Some(e)),
        };
        RunDocument {
            schema_version: SCHEMA_VERSION,
            software_version: SOFTWARE_VERSION.to_string(),
            part: spec.part.name.clone(),
            station: spec.station.name.clone(),
            seed: spec.seed,
            initial_offset_um: spec.offset * 1e6,
            initial_direction_deg: spec.direction.to_degrees(),
            tolerance_um: spec.config.tolerance * 1e6,
            verdict: VerdictName::from(out.result.verdict),
            decided_by: out.result.decided_by.to_string(),
            centered: out.result.centered,
            fault: out.result.fault.as_ref().map(FaultRecord::from),
            final_offset_uncertainty_um: out.result.final_offset_uncertainty.map(|u| u * 1e6),
            final_offset_true_um: out.final_offset_true() * 1e6,
            final_offset_estimated_um: out.result.final_offset_estimated.map(|d| d * 1e6),
            cycle_time_s: out.result.cycle_time,
            total_time_s: out.result.total_time,
            pushes: out.result.pushes,
            overshoots: out.overshoots(),
            wall_time_s: out.wall_time,
            pushes_log: pushes_log(out),
            phases: phase_spans(&out.log, out.result.total_time),
            feedforward,
            feedforward_error,
            safety: out.safety.clone(),
        }
    }
}

/// One phase of a cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct PhaseSpan {
    pub phase: Phase,
    /// When it began, s of cycle time.
    pub start_s: f64,
    /// How long it lasted, s.
    pub duration_s: f64,
}

/// The phases of a cycle's event stream, in order, the last one ending at `end` (s).
pub fn phase_spans(log: &EventLog, end: f64) -> Vec<PhaseSpan> {
    let mut spans: Vec<PhaseSpan> = Vec::new();
    for e in log.iter() {
        if let Event::Phase { phase } = e.event {
            if let Some(last) = spans.last_mut() {
                last.duration_s = e.t - last.start_s;
            }
            spans.push(PhaseSpan { phase, start_s: e.t, duration_s: 0.0 });
        }
    }
    if let Some(last) = spans.last_mut() {
        last.duration_s = (end - last.start_s).max(0.0);
    }
    spans
}

/// The time a cycle spent in each phase to `end` (s), summed over its visits.
pub fn phase_durations(log: &EventLog, end: f64) -> BTreeMap<Phase, f64> {
    let mut time = BTreeMap::new();
    for s in phase_spans(log, end) {
        *time.entry(s.phase).or_default() += s.duration_s;
    }
    time
}

/// A cycle's result evaluation (OPC 40001-101's ResultEvaluation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum VerdictName {
    /// The part conforms: centred within tolerance, uncertainty included.
    Ok,
    /// A fault, a timeout, a part that cannot be centred.
    NotOk,
    /// The station cannot resolve the tolerance on this part.
    NotDecidable,
}

impl From<Verdict> for VerdictName {
    fn from(v: Verdict) -> VerdictName {
        match v {
            Verdict::Ok => VerdictName::Ok,
            Verdict::NotOk => VerdictName::NotOk,
            Verdict::NotDecidable => VerdictName::NotDecidable,
        }
    }
}

/// A fault: `reason` is its stable name, the other keys its figures as the event stream records
/// them (`after_s` of a `timeout`, `force_n` of a `collision`, `detail` of a `part_slipped`, ...).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct FaultRecord {
    /// timeout, collision, unplanned_contact, estop, no_part, part_slipped, part_runs_away,
    /// probe_over_range, sensor_fault, too_many_pushes or planning.
    pub reason: String,
    /// The fault's figures.
    #[serde(flatten)]
    pub detail: BTreeMap<String, serde_json::Value>,
}

impl From<&Fault> for FaultRecord {
    fn from(f: &Fault) -> FaultRecord {
        let mut detail: BTreeMap<String, serde_json::Value> = match serde_json::to_value(f) {
            Ok(serde_json::Value::Object(map)) => map.into_iter().collect(),
            _ => BTreeMap::new(),
        };
        detail.remove("reason");
        FaultRecord { reason: f.name().to_string(), detail }
    }
}

impl fmt::Display for FaultRecord {
    /// `timeout (after_s 60)`: the name and its figures, for one line of text.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.reason)?;
        let figures: Vec<String> = self
            .detail
            .iter()
            .map(|(k, v)| match v {
                serde_json::Value::String(s) => format!("{k}: {s}"),
                v => format!("{k} {v}"),
            })
            .collect();
        if !figures.is_empty() {
            write!(f, " ({})", figures.join(", "))?;
        }
        Ok(())
    }
}

/// One push: what the cycle planned and measured, and the simulator's truth. Every record has
/// every key; a figure not measured for this push is null.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct PushRecord {
    /// Push number, from 1.
    pub push: usize,
    /// Cycle time the push started, s.
    pub t_s: f64,
    /// The policy rule that asked for the push (push_toward_centre, push_quantum_oblique, ...).
    pub rule: String,
    /// The model's offset the push was planned on, um.
    pub offset_before_um: f64,
    /// The model's offset direction in the table frame, deg.
    pub direction_before_deg: f64,
    /// Planned slide travel of the push, mm.
    pub planned_distance_mm: f64,
    /// Contact velocity of the controlled move, mm/min.
    pub velocity_mm_per_min: f64,
    /// Lead angle: the table turn between the push's start and its aim, deg.
    pub lead_angle_deg: f64,
    /// Travel the discrete adaptation added to the plan (thesis eq. 6.16-6.18), um.
    pub adaptation_um: f64,
    /// Peak pusher force the cycle sampled, N; null until the push is done.
    pub peak_force_n: Option<f64>,
    /// This push's combined static friction estimate (thesis eq. 6.12-6.15); null when the push
    /// gave none (quantum and fine pushes, estimation off).
    pub mu_static_estimate: Option<f64>,
    /// The force estimator's mu_s; null when not measured or without information.
    pub mu_static_from_force: Option<f64>,
    /// The free-slide estimator's mu_s; null when not measured or without information.
    pub mu_static_from_slide: Option<f64>,
    /// Free slide measured (the models' centre move minus the commanded travel past contact), um;
    /// null when no estimate was made.
    pub free_slide_measured_um: Option<f64>,
    /// The running mu_s the next pushes are planned with; null when no estimate was made.
    pub mu_static_planning: Option<f64>,
    /// Offset of the first valid model after the push, um; null if the cycle ended first.
    pub offset_after_um: Option<f64>,
    /// Angle between the modelled move and the planned direction, deg; null if not judged.
    pub angular_error_deg: Option<f64>,
    /// True offset once the push was judged (or at the end), um.
    pub offset_after_true_um: Option<f64>,
    /// Angle between the true move and the planned direction, deg.
    pub angular_error_true_deg: Option<f64>,
    /// The true centre passed beyond the axis.
    pub overshoot: Option<bool>,
}

/// The push records of a run, from its event stream and the truth beside it.
pub fn pushes_log(out: &RunOutcome) -> Vec<PushRecord> {
    let mut rows: Vec<PushRecord> = Vec::new();
    for e in out.log.iter() {
        match &e.event {
            Event::PushPlanned(p) => rows.push(PushRecord {
                push: p.number,
                t_s: e.t,
                rule: p.rule.name().to_string(),
                offset_before_um: p.offset * 1e6,
                direction_before_deg: p.direction.to_degrees(),
                planned_distance_mm: p.distance * 1e3,
                velocity_mm_per_min: p.velocity * 6e4,
                lead_angle_deg: p.lead_angle.to_degrees(),
                adaptation_um: p.adaptation * 1e6,
                peak_force_n: None,
                mu_static_estimate: None,
                mu_static_from_force: None,
                mu_static_from_slide: None,
                free_slide_measured_um: None,
                mu_static_planning: None,
                offset_after_um: None,
                angular_error_deg: None,
                offset_after_true_um: None,
                angular_error_true_deg: None,
                overshoot: None,
            }),
            Event::PushDone(d) => {
                if let Some(r) = rows.iter_mut().find(|r| r.push == d.number) {
                    r.peak_force_n = Some(d.peak_force);
                }
            }
            Event::FrictionEstimated(f) => {
                if let Some(r) = rows.iter_mut().find(|r| r.push == f.number) {
                    r.mu_static_estimate = Some(f.mu_static);
                    r.mu_static_from_force = f.from_force;
                    r.mu_static_from_slide = f.from_slide;
                    r.free_slide_measured_um = Some(f.free_slide * 1e6);
                    r.mu_static_planning = Some(f.planning_mu_static);
                }
            }
            Event::PushJudged { number, offset_after, angular_error, .. } => {
                if let Some(r) = rows.iter_mut().find(|r| r.push == *number) {
                    r.offset_after_um = Some(offset_after * 1e6);
                    r.angular_error_deg = Some(angular_error.to_degrees());
                }
            }
            _ => {}
        }
    }
    for t in &out.pushes {
        if let Some(r) = rows.iter_mut().find(|r| r.push == t.number) {
            r.offset_after_true_um = Some(t.after[0].hypot(t.after[1]) * 1e6);
            r.angular_error_true_deg = Some(t.angular_error.to_degrees());
            r.overshoot = Some(t.overshoot);
        }
    }
    rows
}

/// The probe's deflection of the part that the feed-forward record corrects, m, with the
/// preset default presliding range as the controller's nominal belief.
pub fn radius_bias(spec: &RunSpec) -> f64 {
    radius_bias_of(&spec.config, &spec.station)
}

/// [`radius_bias`] of a cycle's configuration and station (the results store's record).
pub fn radius_bias_of(config: &ringcenter_station::CycleConfig, station: &ringcenter_presets::StationPreset) -> f64 {
    ringcenter_station::feedforward::probe_deflection(config, station, ringcenter_presets::PartPreset::DEFAULT_PRESLIDING_UM * 1e-6)
}

/// The feed-forward record of a finished cycle; `Ok(None)` without a full final revolution.
fn feedforward(spec: &RunSpec, out: &RunOutcome) -> Result<Option<FeedforwardRecord>, String> {
    let roller = spec.station.probe.roller_radius_mm * 1e-3;
    let rec = ringcenter_station::feedforward::record(&out.log, roller, radius_bias(spec), &Options::default())
        .map_err(|e| format!("feed-forward analysis of the final revolution: {e}"))?;
    Ok(rec.map(|f| FeedforwardRecord {
        roundness: RoundnessRecord::from(&f.analysis),
        mmc_radius_about_centre_mm: f.mmc_about_centre * 1e3,
        mmc_radius_true_mm: out.last.max_radius * 1e3,
    }))
}

/// The feed-forward record (thesis ch. 6): the final revolution's roundness analysis with the
/// roller runout removed, as `ringcenter roundness --json` gives it, plus the maximum material
/// radius about the part's own centre and the simulator's truth beside it.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct FeedforwardRecord {
    #[serde(flatten)]
    pub roundness: RoundnessRecord,
    /// Largest radius about the part's own least-squares centre, runout removed, unfiltered, mm:
    /// the maximum material condition once the part is centred.
    pub mmc_radius_about_centre_mm: f64,
    /// The simulator's true largest radius of the part, mm.
    pub mmc_radius_true_mm: f64,
}

/// The ISO 12181 evaluation of one revolution. Centres are in the table frame about the axis of
/// rotation; a harmonic's phase phi means A cos(n theta - phi).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct RoundnessRecord {
    /// Samples in the revolution.
    pub points: usize,
    /// uniform (equal steps: the FFT) or non_uniform (least squares of the harmonics).
    pub sampling: SamplingName,
    /// Highest UPR the sampling resolves (n / 2 for n uniform samples).
    pub nyquist_upr: usize,
    /// Highest UPR in the harmonic analysis (the Nyquist limit, capped for non-uniform sampling).
    pub analysis_upr: usize,
    /// The profile filter applied before the reference circles and harmonics.
    pub filter: FilterRecord,
    /// The roller-tip runout removed first; null when not asked for.
    pub runout: Option<RunoutRecord>,
    /// Largest radius about the axis after runout removal and before filtering, mm.
    pub mmc_radius_mm: f64,
    /// Least-squares circle.
    pub lsc: ReferenceRecord,
    /// Minimum zone circles (their mean radius).
    pub mzc: ReferenceRecord,
    /// Minimum circumscribed circle.
    pub mcc: ReferenceRecord,
    /// Maximum inscribed circle.
    pub mic: ReferenceRecord,
    /// The strongest form harmonics (2 UPR and up), strongest first.
    pub harmonics: Vec<HarmonicRecord>,
}

impl From<&Analysis> for RoundnessRecord {
    fn from(a: &Analysis) -> RoundnessRecord {
        RoundnessRecord {
            points: a.points,
            sampling: match a.sampling {
                Sampling::Uniform { .. } => SamplingName::Uniform,
                Sampling::NonUniform { .. } => SamplingName::NonUniform,
            },
            nyquist_upr: a.nyquist_upr,
            analysis_upr: a.analysis_upr,
            filter: FilterRecord::of(a),
            runout: a.runout.as_ref().map(|r| RunoutRecord {
                expected_upr: r.expected_upr,
                peak_upr: r.peak_upr,
                peak_agrees: r.peak_agrees,
                amplitude_um: r.amplitude * 1e6,
                phase_deg: r.phase.to_degrees(),
                excluded_upr: r.excluded_upr.clone(),
            }),
            mmc_radius_mm: a.mmc_radius * 1e3,
            lsc: ReferenceRecord::from(&a.lsc),
            mzc: ReferenceRecord::from(&a.mzc),
            mcc: ReferenceRecord::from(&a.mcc),
            mic: ReferenceRecord::from(&a.mic),
            harmonics: a.harmonics.iter().map(|h| HarmonicRecord { upr: h.upr, amplitude_um: h.amplitude * 1e6, phase_deg: h.phase.to_degrees() }).collect(),
        }
    }
}

/// How the samples are spread over the revolution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SamplingName {
    Uniform,
    NonUniform,
}

/// A closed-profile filter: `kind` with a low-pass `cutoff_upr`, or a band-pass `band_upr`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct FilterRecord {
    /// gaussian (ISO 16610-21), 2cr, 2cr-pc (phase-corrected 2CR) or none.
    pub kind: FilterName,
    /// Low-pass cut-off, UPR; null for a band-pass or no filter.
    pub cutoff_upr: Option<f64>,
    /// Band-pass [LOW, HIGH], UPR; null for a low-pass or no filter.
    pub band_upr: Option<[f64; 2]>,
}

impl FilterRecord {
    pub fn of(a: &Analysis) -> FilterRecord {
        match &a.filter {
            None => FilterRecord { kind: FilterName::None, cutoff_upr: None, band_upr: None },
            Some(f) => {
                let kind = match f.kind {
                    FilterKind::Gaussian => FilterName::Gaussian,
                    FilterKind::TwoCr => FilterName::TwoCr,
                    FilterKind::TwoCrPc => FilterName::TwoCrPc,
                };
                match f.low_cutoff_upr {
                    Some(low) => FilterRecord { kind, cutoff_upr: None, band_upr: Some([low, f.cutoff_upr]) },
                    None => FilterRecord { kind, cutoff_upr: Some(f.cutoff_upr), band_upr: None },
                }
            }
        }
    }
}

impl fmt::Display for FilterRecord {
    /// `Gaussian 50 UPR`, `2CR band 15-150 UPR`, `none`: for a person.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = match self.kind {
            FilterName::Gaussian => "Gaussian",
            FilterName::TwoCr => "2CR",
            FilterName::TwoCrPc => "2CR-PC",
            FilterName::None => return f.write_str("none"),
        };
        match (self.cutoff_upr, self.band_upr) {
            (_, Some([low, high])) => write!(f, "{name} band {low}-{high} UPR"),
            (Some(c), None) => write!(f, "{name} {c} UPR"),
            (None, None) => f.write_str(name),
        }
    }
}

/// The filter's characteristic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
pub enum FilterName {
    #[serde(rename = "gaussian")]
    Gaussian,
    #[serde(rename = "2cr")]
    TwoCr,
    #[serde(rename = "2cr-pc")]
    TwoCrPc,
    #[serde(rename = "none")]
    None,
}

/// The roller-tip runout fitted and removed (thesis ch. 6).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct RunoutRecord {
    /// R / R_tip, UPR.
    pub expected_upr: f64,
    /// Peak of the spectrum within 2 UPR of the expected frequency, UPR.
    pub peak_upr: f64,
    /// The peak lies within 0.5 UPR of the expected frequency.
    pub peak_agrees: bool,
    /// Fitted runout amplitude, um.
    pub amplitude_um: f64,
    /// Fitted runout phase, deg.
    pub phase_deg: f64,
    /// Whole harmonics left out of the part's model, UPR.
    pub excluded_upr: Vec<usize>,
}

/// A reference circle and the roundness parameters about it.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ReferenceRecord {
    /// Centre in the table frame about the axis, um.
    pub center_x_um: f64,
    pub center_y_um: f64,
    /// Radius, mm.
    pub radius_mm: f64,
    /// Peak-to-valley deviation RONp + RONv, um.
    pub ront_um: f64,
    /// Largest deviation outside the circle, um.
    pub ronp_um: f64,
    /// Largest deviation inside the circle, um.
    pub ronv_um: f64,
    /// RMS deviation from the circle, um.
    pub ronq_um: f64,
    /// Profile points that define the circle.
    pub contacts: usize,
}

impl From<&Evaluation> for ReferenceRecord {
    fn from(e: &Evaluation) -> ReferenceRecord {
        ReferenceRecord {
            center_x_um: e.circle.centre[0] * 1e6,
            center_y_um: e.circle.centre[1] * 1e6,
            radius_mm: e.circle.radius * 1e3,
            ront_um: e.parameters.ront * 1e6,
            ronp_um: e.parameters.ronp * 1e6,
            ronv_um: e.parameters.ronv * 1e6,
            ronq_um: e.parameters.ronq * 1e6,
            contacts: e.circle.contacts.len(),
        }
    }
}

/// One harmonic A cos(n theta - phi).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct HarmonicRecord {
    /// n, undulations per revolution.
    pub upr: usize,
    /// A, um.
    pub amplitude_um: f64,
    /// phi, deg.
    pub phase_deg: f64,
}

/// A Monte Carlo batch (`ringcenter batch --json`).
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct BatchDocument {
    /// Version of this document's shape (see `ringcenter schema batch`).
    pub schema_version: u32,
    /// The software that made the document: version and, built from a checkout, git commit.
    pub software_version: String,
    /// Station preset name.
    pub station: String,
    /// Seed of the whole batch (each cycle's seed derives from it).
    pub seed: u64,
    /// Cycles per part.
    pub cycles: usize,
    /// Initial offsets are drawn uniformly from this range, mm, in a uniform direction.
    pub offset_mm_min: f64,
    pub offset_mm_max: f64,
    /// One row per part, in the order given.
    pub parts: Vec<PartRecord>,
    /// Wall-clock time of the whole batch, s.
    pub wall_time_s: f64,
}

impl BatchDocument {
    pub fn new(spec: &BatchSpec, rows: &[PartStats], wall_time_s: f64) -> BatchDocument {
        BatchDocument {
            schema_version: SCHEMA_VERSION,
            software_version: SOFTWARE_VERSION.to_string(),
            station: spec.station.name.clone(),
            seed: spec.seed,
            cycles: spec.cycles,
            offset_mm_min: spec.offset_min * 1e3,
            offset_mm_max: spec.offset_max * 1e3,
            parts: rows.iter().map(PartRecord::from).collect(),
            wall_time_s,
        }
    }
}

/// One part's cycles, summarised like a row of thesis Table 5.4.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct PartRecord {
    /// Part preset name.
    pub part: String,
    /// Cycles run.
    pub cycles: usize,
    /// Cycles that ended ok with the true final offset within the tolerance.
    pub centered: usize,
    /// centered / cycles.
    pub success_rate: f64,
    /// Cycles per verdict.
    pub verdicts: VerdictCounts,
    /// Cycles the station passed as ok whose true final offset (the twin's truth, which the
    /// controller never sees) is outside the tolerance: the worst outcome a station has.
    pub false_accepts: usize,
    /// Simulated cycle time (to the centred decision or the fault), s.
    pub cycle_time_s: Distribution,
    /// Mean pushes per cycle.
    pub pushes_mean: f64,
    /// Mean overshoots (true centre carried past the axis) per cycle.
    pub overshoots_per_cycle: f64,
    /// Cycles per fault name.
    pub faults: BTreeMap<String, usize>,
    /// Mean absolute true angular error of the pushes that moved the part, deg.
    pub angular_error_deg: AngularErrors,
    /// The true final offset, um.
    pub final_offset_true_um: Distribution,
}

impl From<&PartStats> for PartRecord {
    fn from(r: &PartStats) -> PartRecord {
        PartRecord {
            part: r.part.clone(),
            cycles: r.cycles,
            centered: r.centered,
            success_rate: r.success_rate,
            verdicts: VerdictCounts { ok: r.verdicts.ok, not_ok: r.verdicts.not_ok, not_decidable: r.verdicts.not_decidable },
            false_accepts: r.false_accepts,
            cycle_time_s: Distribution::from(&r.cycle_time_s),
            pushes_mean: r.pushes_mean,
            overshoots_per_cycle: r.overshoots_per_cycle,
            faults: r.faults.clone(),
            angular_error_deg: AngularErrors { below_1mm: r.angular_error_below_1mm_deg, overall: r.angular_error_deg },
            final_offset_true_um: Distribution::from(&r.final_offset_true_um),
        }
    }
}

/// Cycles per verdict (OPC 40001-101).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct VerdictCounts {
    pub ok: usize,
    pub not_ok: usize,
    pub not_decidable: usize,
}

/// Mean, median, 95th percentile and largest value of a figure over the cycles.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct Distribution {
    pub mean: f64,
    pub median: f64,
    pub p95: f64,
    pub max: f64,
}

impl From<&TimeStats> for Distribution {
    fn from(t: &TimeStats) -> Distribution {
        Distribution { mean: t.mean, median: t.median, p95: t.p95, max: t.max }
    }
}

/// Mean absolute angular error of pushes, deg.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct AngularErrors {
    /// Of pushes from below 1 mm offset.
    pub below_1mm: f64,
    /// Of all pushes.
    pub overall: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fault_keeps_its_name_and_figures() {
        let r = FaultRecord::from(&Fault::Timeout { after_s: 60.0 });
        assert_eq!(serde_json::to_string(&r).unwrap(), r#"{"reason":"timeout","after_s":60.0}"#);
        assert_eq!(r.to_string(), "timeout (after_s 60.0)");
        assert_eq!(FaultRecord::from(&Fault::EStop).to_string(), "estop");
    }

    #[test]
    fn the_software_version_starts_with_the_package_version() {
        assert!(software_version().starts_with(env!("CARGO_PKG_VERSION")), "{}", software_version());
    }
}
