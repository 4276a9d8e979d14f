//! Drift tracking across cycles, per station and part (a part family here is the parts of one
//! preset, one part number): the live friction estimate, the adaptation's offset P (the probe's
//! gap calibration as the pushes measure it), pushes per cycle and cycle time, each charted as
//! an EWMA against control limits learnt from a baseline, with the Western Electric run rule,
//! and an alert that says what to check.
//!
//! The statistics (docs/records.md has the false-alert rates and detection delays behind the
//! defaults, measured on the twin):
//! - Baseline: the first [`Rules::baseline`] cycles of the station and part that carry the
//!   figure; its mean is the centre line, its spread the moving-range estimate MR/d2 (d2 =
//!   1.128), which a slow trend inside the baseline inflates less than the standard deviation
//!   does, floored at the figure's resolution (a push count's is 1/sqrt(12)).
//! - EWMA z = lambda x + (1 - lambda) z, started at the centre line. Its limits are the exact
//!   ones widened by the baseline mean's own uncertainty: centre +- L sigma sqrt(lambda / (2 -
//!   lambda) (1 - (1 - lambda)^(2i)) + 1 / n), n the baseline's cycles; without that term a
//!   30-cycle baseline, whose mean is off by sigma / sqrt(30), about the EWMA's own spread,
//!   made the chart alarm 5 to 13 times as often. Each value enters
//!   clipped at centre +- [`Rules::clip`] sigma, so one wild cycle moves the EWMA by at most
//!   lambda clip sigma, under the limit, while a lasting shift still crosses it.
//! - Run rule: [`Rules::run`] values in a row on one side of the baseline's median (Western
//!   Electric's and Nelson's rule of a run on one side, about the median because pushes per
//!   cycle and cycle times are skewed, and longer than their 8 or 9 because a median from 30
//!   cycles is itself off: at 9 the rule alone gave a false alert every 260 to 900 cycles per
//!   figure).
//!
//! Each stretch of cycles a rule signals on is one alert, raised at its first cycle.

use crate::store::{CycleRow, Filter, Store};
use crate::StoreError;
use serde::{Deserialize, Serialize};

/// The figures drift tracking follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Metric {
    /// The mean of a cycle's live friction estimates (mu_s).
    Friction,
    /// The adaptation's offset P after a cycle's last judged push: what the pushes say the
    /// probe's reading at the pusher face is off by, m.
    GapCalibration,
    /// Pushes per cycle (cycles without a fault).
    Pushes,
    /// Cycle time to the verdict, s (cycles without a fault).
    CycleTime,
}

impl Metric {
    pub const ALL: [Metric; 4] = [Metric::Friction, Metric::GapCalibration, Metric::Pushes, Metric::CycleTime];

    pub fn name(self) -> &'static str {
        match self {
            Metric::Friction => "friction",
            Metric::GapCalibration => "gap_calibration",
            Metric::Pushes => "pushes",
            Metric::CycleTime => "cycle_time",
        }
    }

    /// The figure of one cycle, if it has one.
    pub fn of(self, r: &CycleRow) -> Option<f64> {
        match self {
            Metric::Friction => r.friction,
            Metric::GapCalibration => r.adaptation_p,
            Metric::Pushes => r.fault.is_none().then_some(r.pushes as f64),
            Metric::CycleTime => r.fault.is_none().then_some(r.cycle_time),
        }
    }

    /// The smallest spread the baseline may claim: the figure's resolution as a standard
    /// uncertainty (a count's 1/sqrt(12)); for the continuous figures a value far below their
    /// cycle-to-cycle scatter, so that only a baseline of identical values is held by it.
    fn sigma_floor(self) -> f64 {
        match self {
            Metric::Friction => 1e-4,
            Metric::GapCalibration => 1e-8,
            Metric::Pushes => 1.0 / 12f64.sqrt(),
            Metric::CycleTime => 1e-3,
        }
    }

    /// How the figure reads at the edges: its unit, the factor from SI, decimals.
    pub fn display(self) -> (&'static str, f64, usize) {
        match self {
            Metric::Friction => ("", 1.0, 3),
            Metric::GapCalibration => ("um", 1e6, 2),
            Metric::Pushes => ("", 1.0, 2),
            Metric::CycleTime => ("s", 1.0, 2),
        }
    }

    /// A sentence on the change: the figure's level against its baseline.
    fn change(self, from: f64, to: f64, over: usize) -> String {
        let (unit, k, p) = self.display();
        let up = if to > from { "up" } else { "down" };
        let v = |x: f64| format!("{:.p$}{}{unit}", x * k, if unit.is_empty() { "" } else { " " });
        match self {
            Metric::GapCalibration => {
                format!(
                    "gap calibration off by {:+.2} um over the last {over} cycles (adaptation offset P {} against a baseline of {})",
                    (to - from) * k,
                    v(to),
                    v(from)
                )
            }
            Metric::Friction => format!(
                "friction {up} {:.0} % over the last {over} cycles (mu_s {} against a baseline of {})",
                ((to - from) / from * 100.0).abs(),
                v(to),
                v(from)
            ),
            Metric::Pushes => format!("pushes per cycle {up} from {} to {} over the last {over} cycles", v(from), v(to)),
            Metric::CycleTime => {
                format!("cycle time {up} {:.0} % over the last {over} cycles ({} against a baseline of {})", ((to - from) / from * 100.0).abs(), v(to), v(from))
            }
        }
    }

    /// What to check when the figure moved this way.
    fn advice(self, up: bool) -> &'static str {
        match (self, up) {
            (Metric::Friction, true) => "clean the table or check the part's surface (dirt, dried coolant, burrs)",
            (Metric::Friction, false) => "check for oil or coolant on the table or the part: the parts slide further than planned",
            (Metric::GapCalibration, _) => {
                "re-zero the probe's reading at the pusher face and check the probe and pusher mounting: the pushes land off by the calibration error"
            }
            (Metric::Pushes, true) => "check the friction and gap calibration trends and how far off the parts are loaded",
            (Metric::Pushes, false) => "the parts centre in fewer pushes than in the baseline: if it lasts, learn a new baseline",
            (Metric::CycleTime, true) => "check the spindle and slide (speeds, following errors), the pushes per cycle and the loading",
            (Metric::CycleTime, false) => "the cycles are shorter than in the baseline: if it lasts, learn a new baseline",
        }
    }
}

/// The chart's settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Rules {
    /// Cycles in the baseline.
    pub baseline: usize,
    /// EWMA weight of the newest cycle.
    pub lambda: f64,
    /// Control limits at this many standard deviations of the EWMA.
    pub limit: f64,
    /// A value enters the EWMA clipped at this many baseline standard deviations.
    pub clip: f64,
    /// This many values in a row on one side of the baseline's median signal.
    pub run: usize,
}

impl Default for Rules {
    fn default() -> Rules {
        Rules { baseline: 30, lambda: 0.1, limit: 3.5, clip: 4.0, run: 12 }
    }
}

/// Which rule signalled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Signal {
    /// The EWMA beyond its control limit.
    EwmaBeyondLimit,
    /// [`Rules::run`] values in a row on one side of the baseline's median.
    RunOnOneSide,
}

/// One alert: a stretch of cycles a rule signalled on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Alert {
    /// Station and part preset names.
    pub station: String,
    pub part: String,
    /// The figure, and the rule that signalled.
    pub metric: Metric,
    pub signal: Signal,
    /// The figure moved up (true) or down.
    pub up: bool,
    /// The cycle the alert was raised at, and its place among the cycles after the baseline
    /// that carry the figure (1: the first one).
    pub raised_at: String,
    pub after_baseline: usize,
    /// The rule still signals at the newest cycle.
    pub active: bool,
    /// The EWMA at the raising cycle and the baseline mean (SI units). The message's level is
    /// the mean of the last few values instead.
    pub level: f64,
    pub baseline_mean: f64,
    /// What moved, and what to check.
    pub message: String,
}

/// One figure's chart for a station and part.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct Trend {
    /// The figure (SI units: friction mu_s, gap calibration m, pushes, cycle time s).
    pub metric: Metric,
    /// Cycles that carry the figure.
    pub cycles: usize,
    /// The baseline's mean and spread, once it is complete.
    pub baseline_mean: Option<f64>,
    pub baseline_sigma: Option<f64>,
    /// The newest value and EWMA, and the EWMA's asymptotic limits.
    pub latest: Option<f64>,
    pub level: Option<f64>,
    pub lower_limit: Option<f64>,
    pub upper_limit: Option<f64>,
    /// Every alert the chart raised, oldest first.
    pub alerts: Vec<Alert>,
}

impl Trend {
    /// `learning` (the baseline is not complete), `alert` (a rule signals at the newest cycle)
    /// or `in_control`.
    pub fn status(&self) -> &'static str {
        if self.baseline_mean.is_none() {
            "learning"
        } else if self.alerts.iter().any(|a| a.active) {
            "alert"
        } else {
            "in_control"
        }
    }
}

/// The charts of one station and part.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
pub struct GroupDrift {
    /// Station and part preset names.
    pub station: String,
    pub part: String,
    /// Cycles recorded of them.
    pub cycles: usize,
    /// One chart per figure: friction, gap_calibration, pushes, cycle_time.
    pub trends: Vec<Trend>,
}

/// Cycles an alert's message averages the figure over.
const RECENT: usize = 5;

/// The chart of one figure over `series` (cycle id and value, oldest first).
pub fn chart(station: &str, part: &str, metric: Metric, series: &[(&str, f64)], rules: &Rules) -> Trend {
    let mut trend = Trend {
        metric,
        cycles: series.len(),
        baseline_mean: None,
        baseline_sigma: None,
        latest: series.last().map(|s| s.1),
        level: None,
        lower_limit: None,
        upper_limit: None,
        alerts: Vec::new(),
    };
    let b = rules.baseline.max(2);
    if series.len() < b {
        return trend;
    }
    let base: Vec<f64> = series[..b].iter().map(|s| s.1).collect();
    let mean = base.iter().sum::<f64>() / b as f64;
    let mr = base.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>() / (b - 1) as f64;
    let sigma = (mr / 1.128).max(metric.sigma_floor());
    let (lam, l) = (rules.lambda, rules.limit);
    let estimated = 1.0 / b as f64;
    let asymptotic = l * sigma * (lam / (2.0 - lam) + estimated).sqrt();
    let mut sorted = base.clone();
    sorted.sort_by(f64::total_cmp);
    let median = if b % 2 == 1 { sorted[b / 2] } else { 0.5 * (sorted[b / 2 - 1] + sorted[b / 2]) };
    trend.baseline_mean = Some(mean);
    trend.baseline_sigma = Some(sigma);
    trend.lower_limit = Some(mean - asymptotic);
    trend.upper_limit = Some(mean + asymptotic);
    let mut z = mean;
    // Where the EWMA last sat at or across the centre line, per side (at first the baseline's
    // last cycle): the start of the move an alert reports.
    let mut since_up = b - 1;
    let mut since_down = b - 1;
    let mut run_side = 0i8;
    let mut run_len = 0usize;
    let mut open: [Option<usize>; 2] = [None, None];
    for (i, &(id, x)) in series.iter().enumerate().skip(b) {
        let k = i - b + 1;
        let clipped = x.clamp(mean - rules.clip * sigma, mean + rules.clip * sigma);
        z = lam * clipped + (1.0 - lam) * z;
        if z <= mean {
            since_up = i;
        }
        if z >= mean {
            since_down = i;
        }
        let width = l * sigma * (lam / (2.0 - lam) * (1.0 - (1.0 - lam).powi(2 * k as i32)) + estimated).sqrt();
        let side = if x > median {
            1
        } else if x < median {
            -1
        } else {
            0
        };
        if side != 0 && side == run_side {
            run_len += 1;
        } else {
            run_side = side;
            run_len = usize::from(side != 0);
        }
        let signals = [(Signal::EwmaBeyondLimit, (z - mean).abs() > width, z > mean), (Signal::RunOnOneSide, run_len >= rules.run, run_side > 0)];
        for (slot, (signal, on, up)) in signals.into_iter().enumerate() {
            match (on, open[slot]) {
                (true, None) => {
                    let over = i - if up { since_up } else { since_down };
                    // The level in words is the raw values' mean over the last few cycles of the
                    // move: the EWMA lags a trend and its clipped inputs cap how far it goes.
                    let recent = &series[i + 1 - over.min(RECENT)..=i];
                    let now = recent.iter().map(|s| s.1).sum::<f64>() / recent.len() as f64;
                    let message = format!("{}: {}", metric.change(mean, now, over), metric.advice(up));
                    trend.alerts.push(Alert {
                        station: station.to_string(),
                        part: part.to_string(),
                        metric,
                        signal,
                        up,
                        raised_at: id.to_string(),
                        after_baseline: k,
                        active: true,
                        level: z,
                        baseline_mean: mean,
                        message,
                    });
                    open[slot] = Some(trend.alerts.len() - 1);
                }
                (false, Some(a)) => {
                    trend.alerts[a].active = false;
                    open[slot] = None;
                }
                _ => {}
            }
        }
    }
    trend.level = Some(z);
    trend
}

/// The charts of every station and part among `rows` (oldest first).
pub fn analyse(rows: &[CycleRow], rules: &Rules) -> Vec<GroupDrift> {
    let mut groups: Vec<((String, String), Vec<&CycleRow>)> = Vec::new();
    for r in rows {
        let key = (r.station.clone(), r.part.clone());
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, v)) => v.push(r),
            None => groups.push((key, vec![r])),
        }
    }
    groups
        .into_iter()
        .map(|((station, part), members)| {
            let trends = Metric::ALL
                .iter()
                .map(|&m| {
                    let series: Vec<(&str, f64)> = members.iter().filter_map(|r| m.of(r).filter(|v| v.is_finite()).map(|v| (r.id.as_str(), v))).collect();
                    chart(&station, &part, m, &series, rules)
                })
                .collect();
            GroupDrift { cycles: members.len(), station, part, trends }
        })
        .collect()
}

/// The alerts cycle `id` raised (for a station service to send as events once it recorded the
/// cycle): the charts of its station and part up to it, and the alerts that start there.
pub fn alerts_raised_by(store: &Store, id: &str, rules: &Rules) -> Result<Vec<Alert>, StoreError> {
    let cycle = store.load_row(id)?;
    let filter = Filter { station: Some(cycle.station.clone()), part: Some(cycle.part.clone()), ..Filter::default() };
    let rows: Vec<CycleRow> = store.cycles(&filter)?.into_iter().take_while(|r| r.id <= cycle.id).collect();
    Ok(analyse(&rows, rules).into_iter().flat_map(|g| g.trends).flat_map(|t| t.alerts).filter(|a| a.raised_at == cycle.id).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A baseline alternating around 1.0 by +-0.1 (MR/d2 = 0.177), then `after`.
    fn series(after: &[f64]) -> Vec<(String, f64)> {
        (0..30).map(|i| if i % 2 == 0 { 0.9 } else { 1.1 }).chain(after.iter().copied()).enumerate().map(|(i, v)| (format!("c{i:03}"), v)).collect()
    }

    fn chart_of(after: &[f64]) -> Trend {
        let s = series(after);
        let refs: Vec<(&str, f64)> = s.iter().map(|(i, v)| (i.as_str(), *v)).collect();
        chart("st", "pt", Metric::CycleTime, &refs, &Rules::default())
    }

    #[test]
    fn a_step_of_two_sigma_raises_an_ewma_alert_at_the_cycle_it_crosses() {
        let sigma = 0.2 / 1.128;
        let t = chart_of(&[1.0 + 2.0 * sigma; 20]);
        assert_eq!(t.baseline_mean, Some(1.0));
        let a = &t.alerts[0];
        assert_eq!((a.signal, a.up, a.active), (Signal::EwmaBeyondLimit, true, true));
        // z_k - 1 = 2 sigma (1 - 0.9^k) against 3.5 sigma sqrt(0.1/1.9 (1 - 0.81^k) + 1/30): first
        // above it at k = 6 (0.937 > 0.933 sigma; k = 5 gives 0.819 against 0.910).
        assert_eq!((a.after_baseline, a.raised_at.as_str()), (6, "c035"));
        assert!(a.message.starts_with("cycle time up 35 % over the last 6 cycles"), "{}", a.message);
        assert_eq!(t.status(), "alert");
    }

    #[test]
    fn twelve_in_a_row_above_the_median_raise_a_run_alert_and_one_wild_cycle_none() {
        let t = chart_of(&[1.01; 12]);
        assert_eq!(t.alerts.iter().map(|a| (a.signal, a.after_baseline)).collect::<Vec<_>>(), [(Signal::RunOnOneSide, 12)]);
        let t = chart_of(&[1.0, 1.0, 1000.0, 1.0, 1.0]);
        assert!(t.alerts.is_empty(), "{:?}", t.alerts);
        assert_eq!(t.status(), "in_control");
    }

    #[test]
    fn before_the_baseline_is_complete_the_chart_is_learning() {
        let s = series(&[]);
        let refs: Vec<(&str, f64)> = s[..29].iter().map(|(i, v)| (i.as_str(), *v)).collect();
        let t = chart("st", "pt", Metric::Pushes, &refs, &Rules::default());
        assert_eq!((t.status(), t.baseline_mean, t.alerts.len(), t.latest), ("learning", None, 0, Some(0.9)));
    }
}
