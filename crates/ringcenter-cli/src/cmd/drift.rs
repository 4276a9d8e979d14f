//! `ringcenter drift`: per station and part, the trends of the live friction estimate, the
//! adaptation's offset P (the probe's gap calibration), pushes per cycle and cycle time against
//! control limits learnt from a baseline, and the alerts with what to check (docs/records.md).

use super::store_flags::{store_error, DbArg};
use crate::exit::{bad_input, Finished, Outcome};
use crate::out::outln;
use clap::Args;
use ringcenter_runner::output::{SCHEMA_VERSION, SOFTWARE_VERSION};
use ringcenter_store::drift::{analyse, GroupDrift, Rules, Signal, Trend};
use ringcenter_store::Filter;
use schemars::JsonSchema;
use serde::Serialize;

/// Trends and drift alerts across recorded cycles.
#[derive(Args)]
pub struct DriftArgs {
    #[command(flatten)]
    pub db: DbArg,
    /// Only this station preset's cycles.
    #[arg(long)]
    pub station: Option<String>,
    /// Only this part preset's cycles.
    #[arg(long)]
    pub part: Option<String>,
    /// Cycles in the baseline the limits are learnt from (10 to 100000; default 30).
    #[arg(long, value_name = "N")]
    pub baseline: Option<usize>,
    /// Print one JSON object: {"schema_version", "software_version", "rules", "groups": [...]}.
    #[arg(long)]
    pub json: bool,
}

/// `ringcenter drift --json`.
#[derive(Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct DriftDocument {
    /// Version of this document's shape (see `ringcenter schema drift`).
    pub schema_version: u32,
    /// The software that made the document.
    pub software_version: String,
    /// The charts' settings.
    pub rules: Rules,
    /// The charts of each station and part.
    pub groups: Vec<GroupDrift>,
}

pub fn run(a: DriftArgs) -> Outcome {
    let mut rules = Rules::default();
    if let Some(n) = a.baseline {
        if !(10..=100_000).contains(&n) {
            return Err(bad_input(format!("--baseline {n} must lie between 10 and 100000 cycles")));
        }
        rules.baseline = n;
    }
    let store = a.db.open()?;
    let rows = store.cycles(&Filter { station: a.station.clone(), part: a.part.clone(), ..Filter::default() }).map_err(store_error)?;
    let groups = analyse(&rows, &rules);
    if a.json {
        let doc = DriftDocument { schema_version: SCHEMA_VERSION, software_version: SOFTWARE_VERSION.to_string(), rules, groups };
        outln!("{}", serde_json::to_string(&doc)?)?;
        return Ok(Finished::Good);
    }
    outln!(
        "drift in {}: baseline {} cycles, EWMA lambda {}, limits ±{} sigma, run of {} on one side of the median",
        store.path().display(),
        rules.baseline,
        rules.lambda,
        rules.limit,
        rules.run
    )?;
    if groups.is_empty() {
        outln!("no cycles")?;
    }
    for g in &groups {
        outln!("{} / {}: {} cycles", g.station, g.part, g.cycles)?;
        outln!("  {:16} {:>6}  {:>22}  {:>9}  {:>9}  {:>20}  status", "figure", "cycles", "baseline mean ± sigma", "latest", "EWMA", "EWMA limits")?;
        for t in &g.trends {
            outln!("  {}", trend_line(t, &rules))?;
        }
        for t in &g.trends {
            for al in &t.alerts {
                let rule = match al.signal {
                    Signal::EwmaBeyondLimit => format!("EWMA beyond its {} limit", if al.up { "upper" } else { "lower" }),
                    Signal::RunOnOneSide => format!("{} in a row {} the baseline median", rules.run, if al.up { "above" } else { "below" }),
                };
                outln!(
                    "  ALERT {} at cycle {} ({} after the baseline; {rule}){}: {}",
                    al.metric.name(),
                    al.raised_at,
                    al.after_baseline,
                    if al.active { "" } else { ", cleared since" },
                    al.message
                )?;
            }
        }
    }
    Ok(Finished::Good)
}

fn trend_line(t: &Trend, rules: &Rules) -> String {
    let (unit, k, p) = t.metric.display();
    let v = |x: Option<f64>| x.map_or("-".to_string(), |x| format!("{:.p$}", x * k));
    let base = match (t.baseline_mean, t.baseline_sigma) {
        (Some(m), Some(s)) => format!("{} ± {} {unit}", v(Some(m)), v(Some(s))),
        _ => format!("learning ({} of {})", t.cycles, rules.baseline),
    };
    let limits = match (t.lower_limit, t.upper_limit) {
        (Some(l), Some(u)) => format!("{} .. {}", v(Some(l)), v(Some(u))),
        _ => "-".to_string(),
    };
    format!("{:16} {:>6}  {:>22}  {:>9}  {:>9}  {:>20}  {}", t.metric.name(), t.cycles, base, v(t.latest), v(t.level), limits, t.status())
}
