//! `ringcenter sim ...`: the plant alone, without the centering controller.

use crate::exit::{bad_input, io, Finished, Outcome};
use crate::out::outln;
use clap::{Args, Subcommand};
use ringcenter_presets::{FrictionDrop, FrictionModel};
use ringcenter_runner::output::{SCHEMA_VERSION, SOFTWARE_VERSION};
use ringcenter_sim::push::{run_push, PushOutcome, PushSpec};
use ringcenter_sim::{SimOptions, SimStation};
use schemars::JsonSchema;
use serde::Serialize;

#[derive(Subcommand)]
pub enum SimCommand {
    /// Push a resting part on a still table at constant velocity over a distance, then stop
    /// (the thesis's pushing experiment, ch. 5 and Table 5.1). Reports free sliding, contact
    /// losses, peak force and the stick-slip ("stiction resonance") frequency.
    Push(PushArgs),
}

#[derive(Args)]
pub struct PushArgs {
    /// Part preset name (e.g. thesis-part-4) or path to a part TOML file.
    #[arg(long, default_value = "thesis-part-4")]
    part: String,
    /// Station preset name or path to a station TOML file.
    #[arg(long, default_value = "thesis-prototype")]
    station: String,
    /// Push velocity, mm/min (the slide's limit is 7200 mm/min).
    #[arg(long, allow_negative_numbers = true, default_value_t = 600.0)]
    velocity_mm_per_min: f64,
    /// Distance the slide travels beyond first touching the part, mm.
    #[arg(long, allow_negative_numbers = true, default_value_t = 2.0)]
    distance_mm: f64,
    /// Rigid stick/slip friction instead of the presliding model (the thesis's reaction model).
    #[arg(long)]
    no_presliding: bool,
    /// Abrupt drop from static to kinetic friction instead of the Stribeck curve.
    #[arg(long)]
    no_stribeck: bool,
    /// The slide follows its reference exactly, without servo compliance (as the thesis's
    /// reaction model assumes).
    #[arg(long)]
    ideal_slide: bool,
    /// Shape the push's velocity through a 3rd-order Butterworth bandstop around the stiction
    /// resonance (thesis ch. 5): `LOW,HIGH` in Hz, or `auto` for the band the planner would
    /// choose for this part (centred on its reaction model's resonance, width ratio 4). The
    /// whole move is filtered from its start, so a shaped push starts at the part (the
    /// thesis's simulation: --gap-um defaults to 0 with this flag). The swing, fluctuation and
    /// contact-loss figures end where the unshaped move would decelerate.
    #[arg(long, value_name = "LOW,HIGH|auto")]
    bandstop_hz: Option<String>,
    /// Gap between the pusher and the part when the push starts, um (0: touching, at rest).
    /// Default 200, or 0 with --bandstop-hz.
    #[arg(long, allow_negative_numbers = true)]
    gap_um: Option<f64>,
    /// Seed of the part's surface and the sensor noise.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true, value_parser = crate::values::seed)]
    seed: u64,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    json: bool,
    /// Write the time series (every servo period) to this CSV file.
    #[arg(long, value_name = "FILE")]
    csv: Option<std::path::PathBuf>,
}

/// `ringcenter sim push --json`: the push and what it did.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct SimPushDocument {
    /// Version of this document's shape (see `ringcenter schema sim-push`).
    pub schema_version: u32,
    /// The software that made the document: version and, built from a checkout, git commit.
    pub software_version: String,
    /// Part preset name.
    pub part: String,
    /// Station preset name.
    pub station: String,
    /// Seed of the part's surface and the sensor noise.
    pub seed: u64,
    /// Push velocity, mm/min.
    pub velocity_mm_per_min: f64,
    /// Slide travel beyond first touching the part, mm.
    pub distance_mm: f64,
    /// Gap between pusher and part at the start, um.
    pub gap_um: f64,
    /// The bandstop [LOW, HIGH] the push was shaped through, Hz; null for a plain push.
    pub bandstop_hz: Option<[f64; 2]>,
    /// Largest distance the part travelled in one spell out of contact after first touch, while
    /// the slide pushed (before its final deceleration), um.
    pub max_free_sliding_um: f64,
    /// Part travel after the slide stopped, um.
    pub final_free_sliding_um: f64,
    /// Every contact loss of the run, the final separation after the slide stops included.
    pub contact_losses: u32,
    /// Contact losses after the first contact while the slide pushed (before its final
    /// deceleration): 0 means the force never returned to zero during the push.
    pub contact_losses_after_first_contact: u32,
    /// Largest contact force, N.
    pub peak_force_n: f64,
    /// Dominant frequency of the contact force while pushing, Hz; 0 if the force is steady.
    pub force_dominant_hz: f64,
    /// Peak-to-peak contact force after the first 0.05 s of contact, until the slide stops, N.
    pub force_swing_n: f64,
    /// Part displacement over the run, um.
    pub part_displacement_um: f64,
    /// Largest displacement within one slip (breakaway to rest), um.
    pub max_slip_um: f64,
    /// Peak-to-peak of part position minus commanded slide position over the second half of
    /// the push, um.
    pub position_fluctuation_um: f64,
    /// Largest following error of the slide while pushing (reference minus actual), um.
    pub max_following_error_um: f64,
    /// What the run's flags may have got wrong, each naming the flag; empty when nothing.
    pub warnings: Vec<String>,
}

impl SimPushDocument {
    fn new(a: &PushArgs, part: &str, station: &str, gap_um: f64, band: Option<(f64, f64)>, o: &PushOutcome, warnings: Vec<String>) -> SimPushDocument {
        SimPushDocument {
            schema_version: SCHEMA_VERSION,
            software_version: SOFTWARE_VERSION.to_string(),
            part: part.to_string(),
            station: station.to_string(),
            seed: a.seed,
            velocity_mm_per_min: o.velocity_mm_per_min,
            distance_mm: o.distance_mm,
            gap_um,
            bandstop_hz: band.map(|(lo, hi)| [lo, hi]),
            max_free_sliding_um: o.max_free_sliding_um,
            final_free_sliding_um: o.final_free_sliding_um,
            contact_losses: o.contact_losses,
            contact_losses_after_first_contact: o.contact_losses_after_first_contact,
            peak_force_n: o.peak_force_n,
            force_dominant_hz: o.force_dominant_hz,
            force_swing_n: o.force_swing_n,
            part_displacement_um: o.part_displacement_um,
            max_slip_um: o.max_slip_um,
            position_fluctuation_um: o.position_fluctuation_um,
            max_following_error_um: o.max_following_error_um,
            warnings,
        }
    }
}

pub fn run(cmd: SimCommand) -> Outcome {
    match cmd {
        SimCommand::Push(a) => push(a),
    }
}

fn push(a: PushArgs) -> Outcome {
    let mut station = crate::values::station(&a.station)?;
    let part = crate::values::part(&a.part)?;
    if !(a.velocity_mm_per_min.is_finite() && a.velocity_mm_per_min > 0.0) {
        return Err(bad_input(format!("--velocity-mm-per-min {} must be a positive number", a.velocity_mm_per_min)));
    }
    if !(a.distance_mm.is_finite() && a.distance_mm > 0.0) {
        return Err(bad_input(format!("--distance-mm {} must be a positive number", a.distance_mm)));
    }
    let vmax = station.slide.max_velocity_mm_per_s * 60.0;
    if a.velocity_mm_per_min > vmax {
        return Err(bad_input(format!(
            "--velocity-mm-per-min {} is above the station's slide limit of {vmax} mm/min ({})",
            a.velocity_mm_per_min, station.name
        )));
    }
    let reach = part.outer_diameter_mm / 2.0 - station.slide.min_position_mm;
    if a.distance_mm > reach {
        return Err(bad_input(format!("--distance-mm {} would drive the slide past its travel (at most {reach:.1} mm for this part)", a.distance_mm)));
    }
    if a.no_presliding {
        station.table.friction_model = FrictionModel::StickSlip;
    }
    if a.no_stribeck {
        station.table.friction_drop = FrictionDrop::Abrupt;
    }
    let opt = SimOptions { seed: a.seed, ideal_slide: a.ideal_slide, ..SimOptions::default() };
    let mut sim = SimStation::new(&station, &part, &opt);
    let mut spec = PushSpec::new(a.velocity_mm_per_min / 6e4, a.distance_mm * 1e-3);
    let gap_um = a.gap_um.unwrap_or(if a.bandstop_hz.is_some() { 0.0 } else { 200.0 });
    if !(gap_um.is_finite() && (0.0..=5000.0).contains(&gap_um)) {
        return Err(bad_input(format!("--gap-um {gap_um} must lie in [0, 5000]")));
    }
    spec.gap = gap_um * 1e-6;
    let mut warnings = Vec::new();
    if let (Some(b), true) = (&a.bandstop_hz, gap_um > 0.0) {
        warnings.push(format!(
            "--bandstop-hz {b} with --gap-um {gap_um}: the filter shapes the move from its start, so the pusher meets the part after the filter's transient and the shaping fades (20 um already costs half of it); drop --gap-um to push from the part"
        ));
    }
    let mut band = None;
    if let Some(b) = &a.bandstop_hz {
        let (shaped, lo, hi) = shaped_push(b, &station, &part, &spec)?;
        spec = shaped;
        band = Some((lo, hi));
    }
    let (out, trace) = run_push(&mut sim, &spec).map_err(|e| bad_input(format!("the station refused the push: {e}")))?;
    if let Some(path) = &a.csv {
        let failed = |e: &dyn std::fmt::Display| io("--csv", path, e);
        let mut w = csv::Writer::from_path(path).map_err(|e| failed(&e))?;
        w.write_record(["time_s", "slide_mm", "part_mm", "force_n", "mode"]).map_err(|e| failed(&e))?;
        for s in &trace {
            w.write_record([
                format!("{:.6}", s.time_s),
                format!("{:.6}", s.slide_mm),
                format!("{:.6}", s.part_mm),
                format!("{:.4}", s.force_n),
                s.mode.to_string(),
            ])
            .map_err(|e| failed(&e))?;
        }
        w.flush().map_err(|e| failed(&e))?;
    }
    if a.json {
        let doc = SimPushDocument::new(&a, &part.name, &station.name, gap_um, band, &out, warnings);
        outln!("{}", serde_json::to_string(&doc)?)?;
    } else {
        warnings.iter().for_each(|w| crate::exit::warn(w));
        outln!(
            "push of {} ({} kg) at {} mm/min over {} mm on {}{}",
            part.name,
            part.mass_kg,
            a.velocity_mm_per_min,
            a.distance_mm,
            station.name,
            band.map_or(String::new(), |(lo, hi)| format!(", shaped by a {lo:.1}-{hi:.1} Hz bandstop"))
        )?;
        outln!("  max free sliding      {:10.1} um", out.max_free_sliding_um)?;
        outln!("  final free sliding    {:10.1} um", out.final_free_sliding_um)?;
        outln!("  contact losses        {:10}", out.contact_losses)?;
        outln!("  peak force            {:10.1} N", out.peak_force_n)?;
        outln!("  force frequency       {:10.1} Hz", out.force_dominant_hz)?;
        outln!("  part displacement     {:10.1} um", out.part_displacement_um)?;
        outln!("  max following error   {:10.1} um", out.max_following_error_um)?;
        outln!("  force swing           {:10.1} N (after the first 0.05 s of contact)", out.force_swing_n)?;
        outln!("  position fluctuation  {:10.1} um", out.position_fluctuation_um)?;
    }
    Ok(Finished::Good)
}

/// The push shaped through the bandstop `band` names ("LOW,HIGH" or "auto"), and the band used.
fn shaped_push(
    band: &str,
    station: &ringcenter_presets::StationPreset,
    part: &ringcenter_presets::PartPreset,
    push: &PushSpec,
) -> anyhow::Result<(PushSpec, f64, f64)> {
    use ringcenter_core::filter::{band_around, bandstop};
    let period = station.slide.stream_period_ms * 1e-3;
    let fs = 1.0 / period;
    let (lo, hi) = if band.trim() == "auto" {
        let cfg = ringcenter_station::CycleConfig::new(station, part);
        let table = ringcenter_core::planning::reaction::ReactionTable::build(&cfg.reaction, &ringcenter_core::planning::reaction::TableConfig::DEFAULT)
            .map_err(|e| bad_input(format!("--bandstop-hz auto: the planner's model of {} failed: {e}", part.name)))?;
        let Some(f) = table.resonance() else {
            return Err(bad_input(format!(
                "--bandstop-hz auto: the planner predicts no stiction resonance for {} (it never loses contact): nothing to shape; give LOW,HIGH",
                part.name
            )));
        };
        band_around(f, 4.0, fs).map_err(|e| bad_input(format!("--bandstop-hz auto around {f:.1} Hz: {e}")))?
    } else {
        let parts: Vec<&str> = band.split(',').collect();
        let parse = |s: &str| s.trim().parse::<f64>().ok().filter(|v| v.is_finite() && *v > 0.0);
        match parts.as_slice() {
            [l, h] => match (parse(l), parse(h)) {
                (Some(l), Some(h)) if l < h => (l, h),
                _ => return Err(bad_input(format!("--bandstop-hz {band}: want LOW,HIGH with 0 < LOW < HIGH, in Hz"))),
            },
            _ => return Err(bad_input(format!("--bandstop-hz {band}: want LOW,HIGH in Hz, or auto"))),
        }
    };
    let filter = bandstop(3, lo, hi, fs).map_err(|e| bad_input(format!("--bandstop-hz {lo},{hi}: {e}")))?;
    let amax = station.slide.max_accel_mm_per_s2 * 1e-3;
    let (spec, summary) = PushSpec::shaped(push.velocity, push.distance, push.gap, amax, &filter)
        .map_err(|e| bad_input(format!("shaping the push through {lo:.1}-{hi:.1} Hz: {e}")))?;
    if summary.max_accel > amax {
        return Err(bad_input(format!(
            "the {lo:.1}-{hi:.1} Hz shaped profile needs {:.0} mm/s^2, beyond the slide's {:.0} mm/s^2: lower the velocity or widen the band",
            summary.max_accel * 1e3,
            amax * 1e3
        )));
    }
    Ok((spec, lo, hi))
}
