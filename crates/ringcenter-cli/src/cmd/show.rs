//! `ringcenter show CYCLE_ID`: one recorded cycle in words (where it ran, the software and
//! configuration, the verdict and its rule, the offsets, the feed-forward figures, every push,
//! the phase timeline); `--report FILE.html` regenerates its HTML report from the record alone.

use super::history::short_time;
use super::store_flags::{store_error, DbArg};
use crate::exit::{bad_input, io, Finished, Outcome};
use crate::out::outln;
use clap::Args;
use ringcenter_store::StoredCycle;
use std::path::PathBuf;

/// Print one recorded cycle.
#[derive(Args)]
pub struct ShowArgs {
    /// The cycle's id, as `ringcenter history` lists it.
    pub id: String,
    #[command(flatten)]
    pub db: DbArg,
    /// Write the cycle's HTML report, made from the record (the same page `run --report` wrote).
    #[arg(long, value_name = "FILE.html")]
    pub report: Option<PathBuf>,
}

pub fn run(a: ShowArgs) -> Outcome {
    let store = a.db.open()?;
    let c = store.load(&a.id).map_err(store_error)?;
    if let Some(path) = &a.report {
        let (spec, out) = c
            .run()
            .ok_or_else(|| bad_input(format!("cycle {} ran on a real station: its report needs the run report of a station cycle, not built yet", c.row.id)))?;
        std::fs::write(path, super::run_report::render(&spec, &out)).map_err(|e| io("--report", path, e))?;
    }
    print(&c)?;
    if let Some(path) = &a.report {
        outln!("report written to {}", path.display())?;
    }
    Ok(Finished::Good)
}

fn um(v: Option<f64>) -> String {
    v.map_or("-".to_string(), |x| format!("{:.2}", x * 1e6))
}

fn print(c: &StoredCycle) -> anyhow::Result<()> {
    let r = &c.row;
    outln!("cycle {}", r.id)?;
    outln!("  station        {}", r.station)?;
    outln!("  part           {} ({} kg, OD {} mm), serial {}", r.part, c.part.mass_kg, c.part.outer_diameter_mm, r.serial.as_deref().unwrap_or("none"))?;
    outln!(
        "  time (UTC)     {} to {} (wall {:.2} s); station time {:.2} s to the verdict, {:.2} s in all",
        short_time(&r.started_utc),
        short_time(&r.ended_utc),
        r.wall_time,
        r.cycle_time,
        r.total_time
    )?;
    outln!("  software       {}; configuration {} (estimator {})", r.software, &r.config_hash[..12.min(r.config_hash.len())], c.config.method.name())?;
    match &c.simulation {
        Some(s) => outln!(
            "  source         digital twin, seed {}; placed {:.3} mm at {:.1} deg{}{}; true final offset {} um (simulated truth)",
            s.seed,
            s.offset * 1e3,
            s.direction.to_degrees(),
            s.true_part.as_ref().map_or(String::new(), |p| format!("; true part mu_s {}", p.mu_static)),
            if s.injections.is_empty() {
                String::new()
            } else {
                format!("; injected {}", s.injections.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" "))
            },
            um(r.final_offset_true)
        )?,
        None => outln!("  source         station")?,
    }
    outln!("  verdict        {}, decided by {}{}", r.verdict.name(), r.decided_by, r.fault.as_ref().map_or(String::new(), |f| format!(" (fault {f})")))?;
    outln!(
        "  offset         first model {} um (fit sigma {} um); final {} ± {} um (k = 2); tolerance {} um",
        um(r.initial_offset),
        um(r.initial_offset_std),
        um(r.final_offset),
        um(r.final_offset_u),
        r.tolerance * 1e6
    )?;
    outln!(
        "  feed-forward   MMC radius {} mm, RONt {} um (LSC, final revolution)",
        r.mmc_radius.map_or("-".to_string(), |m| format!("{:.5}", m * 1e3)),
        um(r.ront)
    )?;
    outln!("  drift figures  friction mu_s {}, adaptation offset P {} um", r.friction.map_or("-".to_string(), |f| format!("{f:.3}")), um(r.adaptation_p))?;
    outln!(" push  t [s]  rule                              before [um]  dir [deg]  travel [mm]  v [mm/min]  after [um]  mu_s   adaptation")?;
    for p in &c.pushes {
        outln!(
            " {:4}  {:5.2}  {:32}  {:11.1}  {:9.1}  {:11.3}  {:10.0}  {:>10}  {:>5}  {}",
            p.number,
            p.planned_t,
            p.rule,
            p.offset_before * 1e6,
            p.direction_before.to_degrees(),
            p.distance * 1e3,
            p.velocity * 6e4,
            p.offset_after.map_or("-".to_string(), |v| format!("{:.1}", v * 1e6)),
            p.mu_static.map_or("-".to_string(), |v| format!("{v:.3}")),
            match (&p.adaptation_event, p.adaptation_p) {
                (Some(e), Some(v)) => format!("{e}, P {:.2} um", v * 1e6),
                _ => "-".to_string(),
            }
        )?;
    }
    let timeline: Vec<String> = c.phases.iter().map(|(t, p)| format!("{p} {t:.2}")).collect();
    outln!(" phases [s]: {}", timeline.join(", "))?;
    Ok(())
}
