//! The HTML report of one cycle (`ringcenter run --report`): what a person wants to read after
//! a run. The header and verdict; the centering history as thesis Fig 5.22 (log-radius polar)
//! and against push number; the last revolution of probe data with the cycle's last model,
//! its form included; the feed-forward roundness record; the push table. A view of the
//! cycle's event stream plus the simulator's truth, with the numbers `run --json` prints.
//! docs/reports.md says what each chart shows.

use super::run::pushes_log;
use ringcenter_report::html::{Figure, Page, Tone};
use ringcenter_report::plot::Plot;
use ringcenter_report::polar::{HistoryPoint, OffsetHistory, MODEL_COLOUR, TOLERANCE_COLOUR, TRUTH_COLOUR};
use ringcenter_report::roundness::{filter_words, reference_table, spectrum_chart, RoundnessChart};
use ringcenter_report::svg::{Dash, Shape};
use ringcenter_runner::run::{RunOutcome, RunSpec};
use ringcenter_station::events::Event;
use ringcenter_station::policy::verdict::Evaluation;
use ringcenter_station::Cycle;
use std::f64::consts::TAU;

/// The report's date: `SOURCE_DATE_EPOCH` (seconds since 1970, UTC) when it is set, as
/// reproducible builds do; never the wall clock, so a report from a seed is the same bytes
/// whenever it is made.
pub(super) fn report_date() -> String {
    match std::env::var("SOURCE_DATE_EPOCH").ok().and_then(|s| s.trim().parse::<i64>().ok()) {
        Some(secs) => civil_date(secs),
        None => "not recorded (set SOURCE_DATE_EPOCH)".into(),
    }
}

/// YYYY-MM-DD of a Unix time, UTC (H. Hinnant's days-to-civil algorithm).
fn civil_date(secs: i64) -> String {
    let z = secs.div_euclid(86_400) + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}")
}

/// The verdict in words (as `run` prints it) and its tone.
fn verdict(out: &RunOutcome) -> (String, Tone) {
    match (out.result.verdict, &out.result.fault) {
        (Evaluation::Ok, _) => ("ok: centred".into(), Tone::Good),
        (Evaluation::NotDecidable, _) => ("not decidable".into(), Tone::Negative),
        (Evaluation::NotOk, Some(f)) => (format!("not ok: fault {}", f.name()), Tone::Fault),
        (Evaluation::NotOk, None) => ("not ok: not centred".into(), Tone::Negative),
    }
}

pub fn render(spec: &RunSpec, out: &RunOutcome) -> String {
    let res = &out.result;
    let tol = spec.config.tolerance;
    let (word, tone) = verdict(out);
    let final_est = match (res.final_offset_estimated, res.final_offset_uncertainty) {
        (Some(d), Some(u)) => format!("{:.2} ± {:.2} µm (k = 2)", d * 1e6, u * 1e6),
        (Some(d), None) => format!("{:.2} µm", d * 1e6),
        (None, _) => "none".into(),
    };
    let mut page = Page::new(&format!("Centering cycle: {}", spec.part.name))
        .header(&[
            ("part", format!("{} ({} kg, OD {} mm)", spec.part.name, spec.part.mass_kg, spec.part.outer_diameter_mm)),
            ("station", spec.station.name.clone()),
            ("source", format!("digital twin, seed {}", spec.seed)),
            ("start (true)", format!("{:.3} mm at {:.1}°", spec.offset * 1e3, spec.direction.to_degrees())),
            ("tolerance", format!("{} µm", tol * 1e6)),
            ("estimator", spec.config.method.name().to_string()),
            ("date", report_date()),
            ("software", format!("ringcenter {}", ringcenter_runner::output::software_version())),
        ])
        .verdict(
            &format!(
                "{} — final offset {} (model), {:.2} µm (true); {} pushes in {:.2} s",
                word.to_uppercase(),
                final_est,
                out.final_offset_true() * 1e6,
                res.pushes,
                res.cycle_time
            ),
            tone,
        )
        .kv(&[
            ("verdict", word.clone()),
            ("decided by", res.decided_by.to_string()),
            ("cycle time (simulated, to the verdict)", format!("{:.2} s", res.cycle_time)),
            ("with retract and spin-down", format!("{:.2} s", res.total_time)),
            ("pushes", res.pushes.to_string()),
            ("overshoots (true centre passed the axis)", out.overshoots().to_string()),
            ("final offset, model", final_est.clone()),
            ("final offset, true", format!("{:.2} µm", out.final_offset_true() * 1e6)),
        ]);
    if let Some(f) = &res.fault {
        page = page.text(&format!("Fault: {}", serde_json::to_string(f).unwrap_or_default()));
    }

    let history = history(out);
    page = page.heading("Centering history").figures(vec![
        Figure::new(
            OffsetHistory::new("Part centre after each push (log radius)", history.clone(), tol).to_svg(),
            "Where the part's centre was, in the table frame, before the first push (0) and after each push: the station's model \
             (ring, what it planned the next push from) and the simulator's truth (dot). The radius is logarithmic, so the first \
             millimetres and the last micrometres both read; the dashed red circle is the tolerance.",
        ),
        Figure::new(
            offset_against_push(&history, tol, res.pushes),
            "The same offsets against the number of pushes made: each push should take the part down the log scale, \
             until the model is inside the tolerance.",
        ),
    ]);
    page = last_revolution(page, spec, out);
    page = feedforward_section(page, spec, out);
    let log = pushes_log(out);
    let page = page.heading("Pushes");
    if log.is_empty() {
        return page.text("No pushes.").render();
    }
    let rule_of = |number: &serde_json::Value| {
        out.log.iter().find_map(|e| match &e.event {
            Event::PushPlanned(p) if serde_json::Value::from(p.number) == *number => Some(p.rule.name().to_string()),
            _ => None,
        })
    };
    let rows = log
        .iter()
        .map(|r| {
            let f = |k: &str, p: usize| r[k].as_f64().map_or("-".to_string(), |v| format!("{v:.p$}"));
            vec![
                r["push"].to_string(),
                f("t_s", 2),
                f("offset_before_um", 1),
                f("direction_before_deg", 1),
                f("planned_distance_mm", 3),
                f("velocity_mm_per_min", 0),
                f("lead_angle_deg", 1),
                f("offset_after_um", 1),
                f("offset_after_true_um", 1),
                f("angular_error_true_deg", 1),
                r["overshoot"].as_bool().map_or("-", |o| if o { "yes" } else { "no" }).to_string(),
                rule_of(&r["push"]).unwrap_or_else(|| "-".into()),
            ]
        })
        .collect();
    page.text(
        "Offsets before a push and after it as the model measured them, the truth after it from the simulator; the angular error is the true \
         move's angle from the planned one; the rule is the cycle's policy rule that asked for the push.",
    )
    .table(
        &[
            "push",
            "t (s)",
            "offset before (µm)",
            "direction (°)",
            "slide travel (mm)",
            "velocity (mm/min)",
            "lead (°)",
            "offset after, model (µm)",
            "offset after, true (µm)",
            "angular error (°)",
            "overshoot",
            "rule",
        ],
        rows,
    )
    .render()
}

/// The history as the log-polar chart draws it: point k is the centre after push k (0: the
/// first measurement). Its model is the estimate push k + 1 was planned from, or after the
/// last push the last valid model (the one that decided centred, or the last before a fault);
/// its truth the oracle's centre once the cycle judged push k.
fn history(out: &RunOutcome) -> Vec<HistoryPoint> {
    let mut models: Vec<(usize, (f64, f64))> = out
        .log
        .iter()
        .filter_map(|e| match &e.event {
            Event::PushPlanned(p) => Some((p.number - 1, (p.direction, p.offset))),
            _ => None,
        })
        .collect();
    let last_push_t = out.log.events.iter().rev().find_map(|e| matches!(e.event, Event::PushDone(_)).then_some(e.t)).unwrap_or(f64::NEG_INFINITY);
    let after_last = out.log.events.iter().rev().take_while(|e| e.t > last_push_t).find_map(|e| match &e.event {
        Event::Model { estimate, valid: true, .. } => Some((estimate.direction, estimate.offset)),
        _ => None,
    });
    if let Some(m) = after_last {
        models.push((out.result.pushes, m));
    }
    let polar = |c: [f64; 2]| (c[1].atan2(c[0]), c[0].hypot(c[1]));
    (0..=out.result.pushes)
        .map(|k| HistoryPoint {
            number: k,
            model: models.iter().find(|(n, _)| *n == k).map(|m| m.1),
            truth: if k == 0 { Some(polar(out.initial.part_centre)) } else { out.pushes.iter().find(|p| p.number == k).map(|p| polar(p.after)) },
        })
        .collect()
}

fn offset_against_push(history: &[HistoryPoint], tol: f64, pushes: usize) -> String {
    let um = |p: Option<(f64, f64)>, k: usize| p.map(|(_, r)| (k as f64, r * 1e6));
    let model: Vec<(f64, f64)> = history.iter().filter_map(|h| um(h.model, h.number)).collect();
    let truth: Vec<(f64, f64)> = history.iter().filter_map(|h| um(h.truth, h.number)).collect();
    let plot = Plot::new("Offset against push number", "pushes made", "offset (µm, log scale)").log_y().integer_x().size(620.0, 400.0);
    if pushes == 0 {
        let first = model.first().or(truth.first()).map_or(String::new(), |p| format!(" ({:.2} µm)", p.1));
        return plot.empty_message(&format!("No pushes: the first measurement was within tolerance{first}")).to_svg();
    }
    plot.line("", &model)
        .colour("#999")
        .markers("truth (simulator)", &truth)
        .colour(TRUTH_COLOUR)
        .markers("model", &model)
        .colour(MODEL_COLOUR)
        .shape(Shape::Ring)
        .hline(tol * 1e6, &format!("tolerance {} µm", tol * 1e6), TOLERANCE_COLOUR, Dash::Dashed)
        .to_svg()
}

/// The samples the last model was fitted to: acquired after the last push, up to the model.
fn last_window(out: &RunOutcome, model_t: f64) -> Vec<(f64, f64)> {
    let last_push_t = out.log.events.iter().rev().find_map(|e| matches!(e.event, Event::PushDone(_)).then_some(e.t)).unwrap_or(f64::NEG_INFINITY);
    out.log
        .iter()
        .filter(|e| e.t > last_push_t && e.t <= model_t)
        .filter_map(|e| match &e.event {
            Event::Sample(s) => Some((s.theta, s.r)),
            _ => None,
        })
        .collect()
}

/// The last revolution: the probe's radius with the last model over it, on the angle of the
/// turn, and the residual about that model, the form the model subtracted included.
fn last_revolution(page: Page, spec: &RunSpec, out: &RunOutcome) -> Page {
    let page = page.heading("Last revolution: probe data and the last model");
    let Some((model_t, m, valid)) = out.log.events.iter().rev().find_map(|e| match &e.event {
        Event::Model { estimate, valid, .. } => Some((e.t, *estimate, *valid)),
        _ => None,
    }) else {
        return page.text("The cycle made no model.");
    };
    let samples = last_window(out, model_t);
    // A window subtracts the learnt form if the map was complete when it began
    // (`Cycle::start_window`, at the end of a push): the cycle's first valid full-turn model
    // completes it. A light part may push before any window has covered a turn (issue 13,
    // lever 2), so the last window can be the one that teaches the map and is then fitted to the
    // samples as measured.
    let window_start = out.log.events.iter().rev().find_map(|e| matches!(e.event, Event::PushDone(_)).then_some(e.t));
    let taught_at = out.log.events.iter().find_map(|e| match &e.event {
        Event::Model { estimate, valid: true, .. } if estimate.covered() + 1e-9 >= TAU => Some(e.t),
        _ => None,
    });
    let with_form = spec.config.learn_form && out.form.complete() && matches!((taught_at, window_start), (Some(a), Some(b)) if a <= b);
    let rt = spec.config.roller_radius;
    let model_at = |theta: f64| -> f64 {
        let circle = Cycle::reading_of(rt, &m, theta);
        let form = if with_form { out.form.at(Cycle::outline_angle(&m, theta, circle)).unwrap_or(0.0) } else { 0.0 };
        circle + form
    };
    // One line per turn: a jump back in the angle of the turn breaks the line.
    let mut measured = Vec::new();
    let mut model = Vec::new();
    let mut residual = Vec::new();
    let mut prev = f64::NAN;
    let mut sum_sq = 0.0;
    for &(theta, r) in &samples {
        let deg = theta.rem_euclid(TAU).to_degrees();
        if deg < prev {
            for v in [&mut measured, &mut model, &mut residual] {
                v.push((f64::NAN, f64::NAN));
            }
        }
        prev = deg;
        let fit = model_at(theta);
        measured.push((deg, (r - m.radius) * 1e6));
        model.push((deg, (fit - m.radius) * 1e6));
        residual.push((deg, (r - fit) * 1e6));
        sum_sq += (r - fit).powi(2);
    }
    let rms = (sum_sq / samples.len().max(1) as f64).sqrt();
    let what_model = if with_form { "circle + form" } else { "circle" };
    let turns = samples.first().zip(samples.last()).map_or(0.0, |(a, b)| (b.0 - a.0).abs() / TAU);
    let about = format!(
        "The cycle's last model ({}, {} points over {:.0}° of table angle, {:.1} turns, after push {}): offset {:.2} µm at {:.1}°, \
         radius {:.4} mm. The cycle fitted it to the samples {}; its fit states a residual RMS of {:.2} µm.",
        if valid { "valid" } else { "not valid" },
        m.points,
        m.covered().to_degrees(),
        turns,
        out.result.pushes,
        m.offset * 1e6,
        m.direction.to_degrees(),
        m.radius * 1e3,
        if with_form { "with the part's form, learnt from the first revolution, subtracted" } else { "as measured (no form learnt when this window began)" },
        m.residual_rms * 1e6,
    );
    let r_plot = Plot::new("Probe radius and the model", "angle of the turn, table frame (°)", "r − R (µm)")
        .line("measured", &measured)
        .colour("#1f77b4")
        .line(&format!("model: {what_model}"), &model)
        .colour("#d62728")
        .x_range(0.0, 360.0)
        .x_step(60.0)
        .size(620.0, 340.0);
    let e_plot = Plot::new("Residual about the model", "angle of the turn, table frame (°)", "measured − model (µm)")
        .line("residual", &residual)
        .colour("#555")
        .hline(rms * 1e6, &format!("± RMS {:.2} µm", rms * 1e6), "#2ca02c", Dash::Dashed)
        .hline(-rms * 1e6, "", "#2ca02c", Dash::Dashed)
        .x_range(0.0, 360.0)
        .x_step(60.0)
        .size(620.0, 340.0);
    page.text(&about).figures(vec![
        Figure::new(
            r_plot.to_svg(),
            &format!("The probe's radius r less the model's radius R on the angle of the turn (0–360°), and the model ({what_model}) over it: the swing is the part's form{} and the offset left.", if with_form { " (learnt from the first revolution)" } else { "" }),
        ),
        Figure::new(
            e_plot.to_svg(),
            &format!(
                "What the model does not explain: measured minus model ({what_model}), µm. RMS {:.2} µm over these {} samples (the cycle's fit: {:.2} µm).",
                rms * 1e6,
                samples.len(),
                m.residual_rms * 1e6
            ),
        ),
    ])
}

/// The feed-forward record: the final revolution's roundness with the four reference circles
/// (thesis Fig 6.13) and its spectrum (Fig 6.14).
fn feedforward_section(page: Page, spec: &RunSpec, out: &RunOutcome) -> Page {
    let roller = spec.station.probe.roller_radius_mm * 1e-3;
    let options = ringcenter_core::roundness::Options::default();
    let page = page.heading("Feed-forward record: roundness of the final revolution");
    let f = match ringcenter_station::feedforward::record(&out.log, roller, super::run::radius_bias(spec), &options) {
        Ok(Some(f)) => f,
        Ok(None) => return page.text("No full final revolution: no record."),
        Err(e) => return page.text(&format!("The final revolution could not be analysed: {e}.")),
    };
    let a = &f.analysis;
    let marks: Vec<(f64, String)> = a.runout.iter().map(|r| (r.expected_upr, format!("roller runout {:.1} UPR (removed)", r.expected_upr))).collect();
    let (headers, rows) = reference_table(a);
    page.kv(&[
        ("filter", filter_words(a.filter.as_ref())),
        ("points", format!("{} ({} UPR resolvable)", a.points, a.nyquist_upr)),
        ("MMC radius about the axis", format!("{:.4} mm", a.mmc_radius * 1e3)),
        ("MMC radius about the part's centre", format!("{:.4} mm", f.mmc_about_centre * 1e3)),
        ("true largest radius (simulator)", format!("{:.4} mm", out.last.max_radius * 1e3)),
        ("removed roller runout", a.runout.as_ref().map_or("-".into(), |r| format!("{:.3} µm at {:.2} UPR", r.amplitude * 1e6, r.expected_upr))),
    ])
    .figures(vec![
        Figure::new(
            RoundnessChart::new("Roundness profile, deviation from the LSC", a).to_svg(),
            "The final revolution's profile (roller runout removed, filtered) as deviation from its least-squares circle, magnified, \
             with the minimum zone, minimum circumscribed and maximum inscribed circles and the points that hold them.",
        ),
        Figure::new(spectrum_chart(a, &marks), "Amplitude of each harmonic of the evaluated profile; the filter passes what lies left of its cut-off."),
    ])
    .table(&headers, rows)
}

#[cfg(test)]
mod tests {
    use super::civil_date;

    #[test]
    fn civil_dates() {
        assert_eq!(civil_date(0), "1970-01-01");
        assert_eq!(civil_date(951_782_400), "2000-02-29");
        assert_eq!(civil_date(1_797_465_600), "2026-12-17");
    }
}
