//! The result of a finished cycle: the document `ringcenter run --json` prints. The one place
//! the service builds it, so that when the run document becomes a typed struct in the runner
//! (`ringcenter_runner::output::RunDocument`), this function becomes `to_value(RunDocument::new(spec, out))`.
//! Until then it carries the keys of main's `run --json` that the station's outcome gives;
//! `feedforward` (the final revolution's roundness record, built by the CLI today) is null.

use ringcenter_runner::run::{RunOutcome, RunSpec};
use ringcenter_station::events::Event;
use serde_json::{json, Value};

pub fn run_document(spec: &RunSpec, out: &RunOutcome) -> Value {
    json!({
        "feedforward": Value::Null,
        "part": spec.part.name,
        "seed": spec.seed,
        "initial_offset_um": spec.offset * 1e6,
        "initial_direction_deg": spec.direction.to_degrees(),
        "verdict": out.result.verdict,
        "decided_by": out.result.decided_by,
        "centered": out.result.centered,
        "fault": out.result.fault.as_ref().map(fault_record),
        "final_offset_uncertainty_um": out.result.final_offset_uncertainty.map(|u| u * 1e6),
        "final_offset_true_um": out.final_offset_true() * 1e6,
        "final_offset_estimated_um": out.result.final_offset_estimated.map(|d| d * 1e6),
        "cycle_time_s": out.result.cycle_time,
        "total_time_s": out.result.total_time,
        "pushes": out.result.pushes,
        "overshoots": out.overshoots(),
        "wall_time_s": out.wall_time,
        "pushes_log": pushes_log(out),
        "safety": out.safety,
    })
}

/// A fault as the run document records it: `reason` its stable name (`Fault::name`), beside
/// its figures.
fn fault_record(f: &ringcenter_station::events::Fault) -> Value {
    let mut v = serde_json::to_value(f).unwrap_or(Value::Null);
    if let Some(m) = v.as_object_mut() {
        m.insert("reason".into(), json!(f.name()));
    }
    v
}

/// One object per push, as `run --json`'s `pushes_log`.
fn pushes_log(out: &RunOutcome) -> Vec<Value> {
    let mut rows: Vec<Value> = Vec::new();
    for e in out.log.iter() {
        match &e.event {
            Event::PushPlanned(p) => rows.push(json!({
                "push": p.number,
                "t_s": e.t,
                "rule": p.rule.name(),
                "offset_before_um": p.offset * 1e6,
                "direction_before_deg": p.direction.to_degrees(),
                "planned_distance_mm": p.distance * 1e3,
                "velocity_mm_per_min": p.velocity * 6e4,
                "lead_angle_deg": p.lead_angle.to_degrees(),
                "adaptation_um": p.adaptation * 1e6,
            })),
            Event::PushDone(d) => {
                if let Some(r) = rows.iter_mut().find(|r| r["push"] == d.number) {
                    r["peak_force_n"] = json!(d.peak_force);
                }
            }
            Event::PushJudged { number, offset_after, angular_error, .. } => {
                if let Some(r) = rows.iter_mut().find(|r| r["push"] == *number) {
                    r["offset_after_um"] = json!(offset_after * 1e6);
                    r["angular_error_deg"] = json!(angular_error.to_degrees());
                }
            }
            _ => {}
        }
    }
    for t in &out.pushes {
        if let Some(r) = rows.iter_mut().find(|r| r["push"] == t.number) {
            r["offset_after_true_um"] = json!(t.after[0].hypot(t.after[1]) * 1e6);
            r["angular_error_true_deg"] = json!(t.angular_error.to_degrees());
            r["overshoot"] = json!(t.overshoot);
        }
    }
    rows
}
