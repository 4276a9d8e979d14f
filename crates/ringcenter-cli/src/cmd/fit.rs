//! `ringcenter fit FILE.csv`: fit a part's centre to recorded probe data with any estimator
//! (SEED-NOTES section 3), optionally with robust reweighting and the confidence-based validity
//! rule streamed through the points in file order.

use crate::exit::{bad_input, Finished, Outcome};
use crate::out::outln;
use crate::probe_csv::{self, Layout};
use clap::Args;
use ringcenter_core::geometry::decidable;
use ringcenter_core::geometry::robust::Robust;
use ringcenter_core::geometry::validity::{Band, Decision, Validity};
use ringcenter_core::geometry::{AnyEstimator, Estimate, Estimator, EstimatorConfig, Method, ProbeLine};
use ringcenter_runner::output::{SCHEMA_VERSION, SOFTWARE_VERSION};
use schemars::JsonSchema;
use serde::Serialize;
use std::path::PathBuf;

/// Fit the part's centre to probe data.
///
/// The CSV's header names its columns: `angle_deg,radius_mm` (probe readings along a line
/// through the spindle axis, in acquisition order; a `run --trace` file is one) or `x_mm,y_mm`
/// (points of a circle; only the circle fits apply); other columns are read past. Offsets and
/// directions are in the table frame. Exit code 1 when --validity never validated a model by
/// the configured band.
#[derive(Args)]
pub struct FitArgs {
    /// CSV file with the columns `angle_deg,radius_mm` or `x_mm,y_mm`.
    pub file: PathBuf,
    /// Fit only the final revolution: the rows within one turn of the last angle (the part as
    /// a cycle left it, from a `run --trace` file, whose angles are unwrapped).
    #[arg(long)]
    pub last_revolution: bool,
    /// Estimator: lsq, kalman, rls, prls, kasa, pratt, taubin, hyper or geometric.
    #[arg(long, default_value = "lsq")]
    pub method: Method,
    /// Iteratively reweighted fit (Tukey biweight on MAD-scaled residuals) against dust spikes
    /// and probe glitches; RLS instead skips points whose innovation exceeds 4.685 sigma. Not for kalman.
    #[arg(long)]
    pub robust: bool,
    /// Stream the points in file order through the validity rule and report the span at which
    /// the first valid model arose, by the thesis's SEM band and by the covariance band.
    #[arg(long)]
    pub validity: bool,
    /// Two-sided confidence J of the validity band, 0 < J < 1.
    #[arg(long, default_value_t = 0.999, allow_negative_numbers = true)]
    pub confidence: f64,
    /// Relative threshold epsilon: the band may be this fraction of the offset.
    #[arg(long, default_value_t = 0.03, allow_negative_numbers = true)]
    pub epsilon: f64,
    /// Floor of the validity threshold, um.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub floor_um: f64,
    /// Minimum angle of data before any model is valid, deg (0 to 720).
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    pub min_span_deg: f64,
    /// Sideways offset of the probe line from the spindle axis (world y), mm.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub probe_offset_mm: f64,
    /// Report the limacon fits' radius as fitted, without the eq. 4.22 correction.
    #[arg(long)]
    pub no_radius_correction: bool,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

fn push(est: &mut AnyEstimator, layout: Layout, v: [f64; 2]) -> Result<(), String> {
    let r = match (layout, est) {
        (Layout::Polar, est) => est.push(v[0].to_radians(), v[1] * 1e-3),
        (Layout::Cartesian, AnyEstimator::Circle(c)) => c.push_point([v[0] * 1e-3, v[1] * 1e-3]),
        (Layout::Cartesian, _) => unreachable!("checked before streaming"),
    };
    r.map_err(|e| e.to_string())
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The fit of `ringcenter fit --json`. Offsets and directions are in the table frame.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct FitDocument {
    /// Version of this document's shape (see `ringcenter schema fit`).
    pub schema_version: u32,
    /// The software that made the document: version and, built from a checkout, git commit.
    pub software_version: String,
    /// The CSV file fitted.
    pub file: String,
    /// The rows fitted: `all`, or `last_revolution` (--last-revolution).
    pub rows: RowsUsed,
    /// Estimator.
    pub method: String,
    /// Points fitted.
    pub points: usize,
    /// Angle the points cover, deg.
    pub span_deg: f64,
    /// Offset of the centre from the axis, um.
    pub offset_um: f64,
    /// Direction of the offset, deg.
    pub direction_deg: f64,
    /// Part radius, mm (limacon fits: with the eq. 4.22 correction unless switched off).
    pub radius_mm: f64,
    /// Centre, mm.
    pub center_x_mm: f64,
    pub center_y_mm: f64,
    /// One-sigma uncertainty of the offset, um; null where the estimator gives none.
    pub offset_uncertainty_um: Option<f64>,
    /// RMS of the fit's residuals, um.
    pub residual_rms_um: f64,
    /// With --validity: where the first valid model arose, streaming the points in file order.
    #[serde(flatten)]
    pub validity: Option<FitValidity>,
}

/// Which rows of the file were used.
#[derive(Clone, Copy, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum RowsUsed {
    All,
    LastRevolution,
}

/// The first valid model by the thesis's SEM band and by the covariance band.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct FitValidity {
    /// Span at which the SEM band first validated a model, deg; null if none ever was.
    pub valid_after_deg: Option<f64>,
    /// The SEM band then, um.
    pub band_um: Option<f64>,
    /// Span at which the covariance band first validated a model, deg; null if none ever was.
    pub valid_after_deg_covariance: Option<f64>,
    /// The covariance band then, um.
    pub band_um_covariance: Option<f64>,
}

pub fn run(args: FitArgs) -> Outcome {
    let name = args.file.display().to_string();
    let data = probe_csv::read(&args.file, &[Layout::Polar, Layout::Cartesian])?;
    let layout = data.layout;
    if layout == Layout::Cartesian && args.last_revolution {
        return Err(bad_input(format!("{name}: --last-revolution takes angle_deg,radius_mm data, not x_mm,y_mm")));
    }
    let rows = if args.last_revolution { probe_csv::last_revolution(&data.rows) } else { &data.rows[..] };
    if layout == Layout::Cartesian && !args.method.is_circle_fit() {
        return Err(bad_input(format!("{name}: x_mm,y_mm data take a circle fit (kasa, pratt, taubin, hyper, geometric), not {}", args.method)));
    }
    // Probe readings that cannot decide a centre are refused with the reason, never fitted into
    // a confident offset (a dead sensor's zeros read as perfectly centred).
    if layout == Layout::Polar {
        let readings: Vec<[f64; 2]> = rows.iter().map(|r| [r.values[0].to_radians(), r.values[1] * 1e-3]).collect();
        decidable::check_readings(&readings).map_err(|why| bad_input(format!("{name}: not decidable: {why}")))?;
    }
    if !(0.0..=720.0).contains(&args.min_span_deg) {
        return Err(bad_input(format!("--min-span-deg {} must lie between 0 and 720", args.min_span_deg)));
    }
    for (flag, v) in [("--floor-um", args.floor_um), ("--probe-offset-mm", args.probe_offset_mm)] {
        if !v.is_finite() {
            return Err(bad_input(format!("{flag} {v} must be a finite number")));
        }
    }
    let config = EstimatorConfig {
        capacity: rows.len().max(3),
        probe_line: ProbeLine { offset: args.probe_offset_mm * 1e-3 },
        correct_radius: !args.no_radius_correction,
        robust: args.robust.then(Robust::tukey),
        ..EstimatorConfig::default()
    };
    let validity = Validity {
        confidence: args.confidence,
        epsilon: args.epsilon,
        floor: args.floor_um * 1e-6,
        min_span: args.min_span_deg.to_radians(),
        ..Validity::default()
    };
    validity.check().map_err(|e| bad_input(format!("--confidence / --epsilon / --floor-um / --min-span-deg: {e}")))?;
    let mut est = args.method.build(&config).map_err(|e| bad_input(e.to_string()))?;
    // First valid decisions by the SEM band and by the covariance band.
    let mut first: [Option<Decision>; 2] = [None, None];
    for row in rows {
        push(&mut est, layout, row.values).map_err(|e| bad_input(format!("{name} line {}: {e}", row.line)))?;
        if args.validity && first.iter().any(Option::is_none) {
            if let Ok(e) = est.estimate() {
                let (sem, cov) = validity.both(&e);
                for (slot, d) in first.iter_mut().zip([sem, cov]) {
                    if slot.is_none() && d.valid {
                        *slot = Some(Decision { span: e.covered(), ..d });
                    }
                }
            }
        }
    }
    let e: Estimate = est.estimate().map_err(|why| bad_input(format!("{name}: {} cannot answer: {why}", args.method)))?;
    if layout == Layout::Polar {
        decidable::check_estimate(&e).map_err(|why| bad_input(format!("{name}: {} is not decidable: {why}", args.method)))?;
    }
    let [sem, cov] = first;
    let doc = FitDocument {
        schema_version: SCHEMA_VERSION,
        software_version: SOFTWARE_VERSION.to_string(),
        file: name,
        rows: if args.last_revolution { RowsUsed::LastRevolution } else { RowsUsed::All },
        method: args.method.name().to_string(),
        points: e.points,
        span_deg: e.span.to_degrees(),
        offset_um: e.offset * 1e6,
        direction_deg: e.direction.to_degrees(),
        radius_mm: e.radius * 1e3,
        center_x_mm: e.cx() * 1e3,
        center_y_mm: e.cy() * 1e3,
        offset_uncertainty_um: finite(e.offset_std * 1e6),
        residual_rms_um: e.residual_rms * 1e6,
        validity: args.validity.then(|| FitValidity {
            valid_after_deg: sem.and_then(|d| finite(d.span.to_degrees())),
            band_um: sem.and_then(|d| finite(d.band * 1e6)),
            valid_after_deg_covariance: cov.and_then(|d| finite(d.span.to_degrees())),
            band_um_covariance: cov.and_then(|d| finite(d.band * 1e6)),
        }),
    };
    if args.json {
        outln!("{}", serde_json::to_string(&doc)?)?;
    } else {
        print_human(&doc)?;
    }
    // Not decidable: the band the cycle would use never validated a model.
    let decided = match validity.band {
        Band::Sem => sem.is_some(),
        Band::Covariance => cov.is_some(),
    };
    Ok(Finished::good_if(!args.validity || decided))
}

/// `key: value` lines of the figures, sorted by key (the document without its provenance keys).
fn print_human(doc: &FitDocument) -> anyhow::Result<()> {
    let serde_json::Value::Object(map) = serde_json::to_value(doc)? else { unreachable!("a struct serialises to an object") };
    for (k, v) in map.iter().filter(|(k, _)| !matches!(k.as_str(), "schema_version" | "software_version" | "file" | "rows")) {
        let text = match v {
            serde_json::Value::Number(n) if n.is_u64() => n.to_string(),
            serde_json::Value::Number(n) => format!("{:.4}", n.as_f64().unwrap_or(f64::NAN)),
            serde_json::Value::Null => "none".into(),
            serde_json::Value::String(s) => s.clone(),
            other => other.to_string(),
        };
        outln!("{k}: {text}")?;
    }
    Ok(())
}
