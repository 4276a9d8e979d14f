//! What a finished cycle leaves in the store, and how it is taken from the cycle's event stream
//! (DESIGN.md seam 4: the store is one more view of it). [`NewCycle`] borrows what the cycle
//! produced; [`Prepared`] is every row, encoded and compressed, ready for one transaction, so a
//! batch's workers do the encoding in parallel and hold the store's lock only to write.

use crate::codec;
use crate::utc::UnixMs;
use ringcenter_core::roundness::Options;
use ringcenter_presets::{PartPreset, StationPreset};
use ringcenter_runner::{PushTruth, RunOutcome, RunSpec, SafetyRecord};
use ringcenter_sim::{Injection, Oracle};
use ringcenter_station::cycle::plausibility::Margins;
use ringcenter_station::events::Event;
use ringcenter_station::executor::ExecutorStats;
use ringcenter_station::form::FormMap;
use ringcenter_station::{feedforward, CycleConfig, CycleResult, EventLog};
use sha2::{Digest, Sha256};

/// Longest part serial kept, characters (Q-DAS K0014 holds 40).
pub const MAX_SERIAL: usize = 40;

/// A part serial the store keeps: 1 to [`MAX_SERIAL`] printable characters.
pub fn check_serial(s: &str) -> Result<(), String> {
    if s.is_empty() || s.chars().count() > MAX_SERIAL || s.chars().any(char::is_control) {
        return Err(format!("part serial {s:?} must be 1 to {MAX_SERIAL} printable characters"));
    }
    Ok(())
}

/// One finished cycle, as the station ran it.
#[derive(Debug, Clone, Copy)]
pub struct NewCycle<'a> {
    pub station: &'a StationPreset,
    /// The part as the operator described it (what the controller was told).
    pub part: &'a PartPreset,
    pub config: &'a CycleConfig,
    pub result: &'a CycleResult,
    pub log: &'a EventLog,
    pub form: &'a FormMap,
    pub executor: &'a ExecutorStats,
    pub plausibility: Plausibility,
    /// The part's serial number, if the line gives one.
    pub serial: Option<&'a str>,
    /// Wall clock when the cycle ended, ms since 1970 UTC; it started `wall_time` s before.
    pub ended: UnixMs,
    pub wall_time: f64,
    /// The twin's truth and what placed the part, for a simulated cycle.
    pub simulation: Option<Simulation<'a>>,
}

/// How close a cycle's readings came to each plausibility bound (1 would have tripped) and how
/// many probe readings it rejected as spikes.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Plausibility {
    pub margins: Margins,
    pub probe_spikes: u32,
}

/// A simulated cycle's inputs and truth: what `replay` needs and what reports set beside the
/// station's own figures. Kept apart from the record, marked as simulated truth.
#[derive(Debug, Clone, Copy)]
pub struct Simulation<'a> {
    pub seed: u64,
    /// Where the part was placed: offset (m) and direction (rad, table frame).
    pub offset: f64,
    pub direction: f64,
    /// The part as it really was, when it differs from the description.
    pub true_part: Option<&'a PartPreset>,
    pub injections: &'a [Injection],
    pub initial: &'a Oracle,
    pub last: &'a Oracle,
    pub pushes: &'a [PushTruth],
    pub safety: Option<&'a SafetyRecord>,
}

impl<'a> NewCycle<'a> {
    /// A cycle run on the twin (`ringcenter_runner::run_cycle`), ended at wall clock `ended`.
    pub fn of_run(spec: &'a RunSpec, out: &'a RunOutcome, serial: Option<&'a str>, ended: UnixMs) -> NewCycle<'a> {
        NewCycle {
            station: &spec.station,
            part: &spec.part,
            config: &spec.config,
            result: &out.result,
            log: &out.log,
            form: &out.form,
            executor: &out.executor,
            plausibility: Plausibility { margins: out.plausibility, probe_spikes: out.probe_spikes },
            serial,
            ended,
            wall_time: out.wall_time,
            simulation: Some(Simulation {
                seed: spec.seed,
                offset: spec.offset,
                direction: spec.direction,
                true_part: spec.true_part.as_ref(),
                injections: &spec.injections,
                initial: &out.initial,
                last: &out.last,
                pushes: &out.pushes,
                safety: out.safety.as_ref(),
            }),
        }
    }
}

/// A preset as kept: its canonical TOML (every value as the cycle used it) and the SHA-256 of
/// that text, which the cycles refer to.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PresetRow {
    pub hash: String,
    pub kind: &'static str,
    pub name: String,
    pub toml: String,
}

impl PresetRow {
    fn of<T: serde::Serialize>(kind: &'static str, name: &str, preset: &T) -> Result<PresetRow, String> {
        let toml = toml::to_string(preset).map_err(|e| format!("cannot write the {kind} preset {name} as TOML: {e}"))?;
        Ok(PresetRow { hash: sha256_hex(toml.as_bytes()), kind, name: name.to_string(), toml })
    }
}

/// One push: the plan, what the controller measured of it, and what it taught.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PushRow {
    pub number: usize,
    pub rule: String,
    pub planned_t: f64,
    pub offset_before: f64,
    pub direction_before: f64,
    pub distance: f64,
    pub velocity: f64,
    pub lead_angle: f64,
    pub aim_off_axis: f64,
    pub detour: f64,
    /// The adaptation's offset P the push was planned with, m.
    pub adaptation_planned: f64,
    pub done_t: Option<f64>,
    pub peak_force: Option<f64>,
    pub remaining_gap: Option<f64>,
    pub stroke_error: Option<f64>,
    /// The observed landing: the first valid model after the push.
    pub judged_t: Option<f64>,
    pub offset_after: Option<f64>,
    pub direction_after: Option<f64>,
    pub angular_error: Option<f64>,
    /// This push's live friction estimate and the value the next push is planned with.
    pub mu_static: Option<f64>,
    pub mu_static_planning: Option<f64>,
    pub free_slide: Option<f64>,
    /// What the adaptation did with the push, and its offset P after it, m.
    pub adaptation_event: Option<String>,
    pub adaptation_p: Option<f64>,
}

/// The pushes of an event stream, one row per push number (a re-planned push keeps its last
/// plan, the one it was made with).
pub fn push_rows(log: &EventLog) -> Vec<PushRow> {
    let mut rows: Vec<PushRow> = Vec::new();
    let mut judged_last: Option<usize> = None;
    for e in log.iter() {
        let row = |rows: &mut Vec<PushRow>, n: usize| rows.iter().position(|r| r.number == n);
        match &e.event {
            Event::PushPlanned(p) => {
                let plan = PushRow {
                    number: p.number,
                    rule: p.rule.name().to_string(),
                    planned_t: e.t,
                    offset_before: p.offset,
                    direction_before: p.direction,
                    distance: p.distance,
                    velocity: p.velocity,
                    lead_angle: p.lead_angle,
                    aim_off_axis: p.aim_off_axis,
                    detour: p.detour,
                    adaptation_planned: p.adaptation,
                    ..PushRow::default()
                };
                match row(&mut rows, p.number) {
                    Some(i) => rows[i] = plan,
                    None => rows.push(plan),
                }
                judged_last = None;
            }
            Event::PushDone(d) => {
                if let Some(i) = row(&mut rows, d.number) {
                    let r = &mut rows[i];
                    (r.done_t, r.peak_force, r.remaining_gap, r.stroke_error) = (Some(e.t), Some(d.peak_force), Some(d.remaining_gap), Some(d.stroke_error));
                }
            }
            Event::PushJudged { number, offset_after, direction_after, angular_error } => {
                if let Some(i) = row(&mut rows, *number) {
                    let r = &mut rows[i];
                    (r.judged_t, r.offset_after, r.direction_after, r.angular_error) =
                        (Some(e.t), Some(*offset_after), Some(*direction_after), Some(*angular_error));
                }
                judged_last = Some(*number);
            }
            Event::FrictionEstimated(f) => {
                if let Some(i) = row(&mut rows, f.number) {
                    let r = &mut rows[i];
                    (r.mu_static, r.mu_static_planning, r.free_slide) = (Some(f.mu_static), Some(f.planning_mu_static), Some(f.free_slide));
                }
            }
            // The adaptation's update right after a push's judgement is that push's.
            Event::Adaptation(a) => {
                if let Some(i) = judged_last.take().and_then(|n| row(&mut rows, n)) {
                    let (kind, p) = adaptation_kind(a);
                    rows[i].adaptation_event = Some(kind.to_string());
                    rows[i].adaptation_p = Some(p);
                }
            }
            _ => {}
        }
    }
    rows
}

fn adaptation_kind(a: &ringcenter_core::planning::adaptation::AdaptationEvent) -> (&'static str, f64) {
    use ringcenter_core::planning::adaptation::AdaptationEvent as A;
    match *a {
        A::Missed { p, .. } => ("missed", p),
        A::Stroke { p, .. } => ("stroke", p),
        A::Response { p, .. } => ("response", p),
        A::ExternalMove { p, .. } => ("external_move", p),
        A::None { p } => ("none", p),
    }
}

/// The phase timeline: (cycle time entered, phase).
pub fn phases(log: &EventLog) -> Vec<(f64, String)> {
    log.iter()
        .filter_map(|e| match &e.event {
            Event::Phase { phase } => Some((e.t, serde_name(phase))),
            _ => None,
        })
        .collect()
}

/// A unit enum's serde name (`snake_case`).
fn serde_name<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_value(v).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default()
}

/// The first valid model of the cycle: its offset (m), direction (rad) and the fit's standard
/// uncertainty of the offset (m).
pub fn initial_estimate(log: &EventLog) -> Option<(f64, f64, f64)> {
    log.iter().find_map(|e| match &e.event {
        Event::Model { estimate, valid: true, .. } => Some((estimate.offset, estimate.direction, estimate.offset_std)),
        _ => None,
    })
}

/// The feed-forward record as `ringcenter run` computes it: the final revolution, the probe's
/// deflection of the part added back (`runner::output::radius_bias_of`), the roller's runout
/// removed, default roundness options.
pub fn feedforward_of(config: &CycleConfig, station: &StationPreset, log: &EventLog) -> Result<Option<feedforward::Feedforward>, String> {
    let bias = ringcenter_runner::output::radius_bias_of(config, station);
    feedforward::record(log, station.probe.roller_radius_mm * 1e-3, bias, &Options::default()).map_err(|e| e.to_string())
}

pub(crate) struct FeedforwardRows {
    pub error: Option<String>,
    pub points: Option<usize>,
    pub filter: Option<String>,
    pub mmc_radius: Option<f64>,
    pub mmc_about_centre: Option<f64>,
    pub runout_amplitude: Option<f64>,
    pub runout_upr: Option<f64>,
    /// (reference, centre x, centre y, radius, RONt, RONp, RONv, RONq), m.
    pub roundness: Vec<(&'static str, [f64; 7])>,
    /// (UPR, amplitude m, phase rad), every harmonic the analysis resolves.
    pub harmonics: Vec<(usize, f64, f64)>,
}

fn feedforward_rows(ff: Result<Option<feedforward::Feedforward>, String>) -> Option<FeedforwardRows> {
    let empty = |error| FeedforwardRows {
        error,
        points: None,
        filter: None,
        mmc_radius: None,
        mmc_about_centre: None,
        runout_amplitude: None,
        runout_upr: None,
        roundness: Vec::new(),
        harmonics: Vec::new(),
    };
    match ff {
        Err(e) => Some(empty(Some(e))),
        Ok(None) => None,
        Ok(Some(f)) => {
            let a = &f.analysis;
            let refs = [("LSC", &a.lsc), ("MZC", &a.mzc), ("MCC", &a.mcc), ("MIC", &a.mic)];
            Some(FeedforwardRows {
                points: Some(a.points),
                filter: a.filter.as_ref().and_then(|f| serde_json::to_string(f).ok()),
                mmc_radius: Some(a.mmc_radius),
                mmc_about_centre: Some(f.mmc_about_centre),
                runout_amplitude: a.runout.as_ref().map(|r| r.amplitude),
                runout_upr: a.runout.as_ref().map(|r| r.expected_upr),
                roundness: refs
                    .iter()
                    .map(|(n, ev)| {
                        let (c, p) = (&ev.circle, &ev.parameters);
                        (*n, [c.centre[0], c.centre[1], c.radius, p.ront, p.ronp, p.ronv, p.ronq])
                    })
                    .collect(),
                harmonics: a.spectrum.iter().map(|h| (h.upr, h.amplitude, h.phase)).collect(),
                ..empty(None)
            })
        }
    }
}

/// The truth rows of a simulated cycle.
pub(crate) struct TruthRows {
    pub true_part: Option<PresetRow>,
    pub placed_offset: f64,
    pub placed_direction: f64,
    pub injections: String,
    pub final_offset_true: f64,
    pub max_radius_true: f64,
    pub overshoots: usize,
    pub initial_oracle: Vec<u8>,
    pub last_oracle: Vec<u8>,
    pub safety: Option<Vec<u8>>,
    pub pushes: Vec<PushTruth>,
}

/// Every row of one cycle, encoded, before it has an id.
pub struct Prepared {
    pub(crate) station: PresetRow,
    pub(crate) part: PresetRow,
    pub(crate) serial: Option<String>,
    pub(crate) ended: UnixMs,
    pub(crate) started: UnixMs,
    pub(crate) cycle_time: f64,
    pub(crate) total_time: f64,
    pub(crate) wall_time: f64,
    pub(crate) software: String,
    pub(crate) config_hash: String,
    pub(crate) config: Vec<u8>,
    pub(crate) tolerance: f64,
    pub(crate) part_radius: f64,
    pub(crate) timeout: f64,
    pub(crate) max_pushes: usize,
    pub(crate) seed: Option<u64>,
    pub(crate) verdict: &'static str,
    pub(crate) decided_by: String,
    pub(crate) fault: Option<String>,
    pub(crate) initial: Option<(f64, f64, f64)>,
    pub(crate) final_offset: Option<f64>,
    pub(crate) final_direction: Option<f64>,
    pub(crate) final_u: Option<f64>,
    pub(crate) pushes: usize,
    pub(crate) result: Vec<u8>,
    pub(crate) form: Vec<u8>,
    pub(crate) executor: Vec<u8>,
    pub(crate) plausibility: Vec<u8>,
    pub(crate) push_rows: Vec<PushRow>,
    pub(crate) phases: Vec<(f64, String)>,
    pub(crate) feedforward: Option<FeedforwardRows>,
    pub(crate) events: Vec<u8>,
    pub(crate) event_count: usize,
    pub(crate) events_raw_bytes: usize,
    pub(crate) truth: Option<TruthRows>,
    /// 64 bits of the SHA-256 of the record's content, for its id.
    pub(crate) content_hash: u64,
}

pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

impl Prepared {
    /// Encode one cycle. The serial must be printable text of at most [`MAX_SERIAL`]
    /// characters; the end time between 1970 and the year 9999.
    pub fn new(c: &NewCycle) -> Result<Prepared, String> {
        if let Some(s) = c.serial {
            check_serial(s)?;
        }
        if !(0..=253_402_300_799_999).contains(&c.ended) {
            return Err(format!("the cycle's end time {} ms is not between 1970 and 9999", c.ended));
        }
        if !(c.wall_time.is_finite() && c.wall_time >= 0.0) {
            return Err(format!("the cycle's wall time {} s is not a duration", c.wall_time));
        }
        let config = codec::to_cbor(c.config)?;
        let raw_events = codec::to_cbor(c.log)?;
        let events = codec::compress(&raw_events)?;
        let r = c.result;
        let truth = match &c.simulation {
            None => None,
            Some(s) => Some(TruthRows {
                true_part: s.true_part.map(|p| PresetRow::of("part", &p.name, p)).transpose()?,
                placed_offset: s.offset,
                placed_direction: s.direction,
                injections: s.injections.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" "),
                final_offset_true: s.last.offset(),
                max_radius_true: s.last.max_radius,
                overshoots: s.pushes.iter().filter(|p| p.overshoot).count(),
                initial_oracle: codec::to_cbor(s.initial)?,
                last_oracle: codec::to_cbor(s.last)?,
                safety: s.safety.map(codec::to_cbor).transpose()?,
                pushes: s.pushes.to_vec(),
            }),
        };
        let started = c.ended - (c.wall_time * 1e3).round() as i64;
        let mut content = Sha256::new();
        for part in [&events[..], &config[..], c.station.name.as_bytes(), c.part.name.as_bytes(), c.serial.unwrap_or("").as_bytes()] {
            content.update((part.len() as u64).to_le_bytes());
            content.update(part);
        }
        let digest = content.finalize();
        Ok(Prepared {
            station: PresetRow::of("station", &c.station.name, c.station)?,
            part: PresetRow::of("part", &c.part.name, c.part)?,
            serial: c.serial.map(str::to_string),
            ended: c.ended,
            started: started.max(0),
            cycle_time: r.cycle_time,
            total_time: r.total_time,
            wall_time: c.wall_time,
            software: ringcenter_runner::output::software_version().to_string(),
            config_hash: sha256_hex(&config),
            config,
            tolerance: c.config.tolerance,
            part_radius: c.config.part_radius,
            timeout: c.config.timeout,
            max_pushes: c.config.max_pushes,
            seed: c.simulation.map(|s| s.seed),
            verdict: r.verdict.name(),
            decided_by: r.decided_by.to_string(),
            fault: r.fault.as_ref().map(|f| f.name().to_string()),
            initial: initial_estimate(c.log),
            final_offset: r.final_offset_estimated,
            final_direction: r.final_direction_estimated,
            final_u: r.final_offset_uncertainty,
            pushes: r.pushes,
            result: codec::to_cbor(r)?,
            form: codec::to_cbor(c.form)?,
            executor: codec::to_cbor(c.executor)?,
            plausibility: codec::to_cbor(&c.plausibility)?,
            push_rows: push_rows(c.log),
            phases: phases(c.log),
            feedforward: feedforward_rows(feedforward_of(c.config, c.station, c.log)),
            event_count: c.log.events.len(),
            events_raw_bytes: raw_events.len(),
            events,
            truth,
            content_hash: u64::from_be_bytes(digest[..8].try_into().map_err(|_| "a SHA-256 has 32 bytes".to_string())?),
        })
    }
}
