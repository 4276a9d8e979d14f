//! Drift alerts on sequences of real cycles on the twin, recorded into a store and charted from
//! it: a stationary sequence raises no alert; a sequence whose true friction rises, and one
//! whose probe calibration drifts, raise the matching alert within a stated number of cycles.
//!
//! The sequences: 30 baseline cycles of thesis-part-1 at nominal (the defaults' baseline),
//! then 25 more, each its own seed. Stationary: the 25 at nominal too. Friction: the true
//! static friction rises 2 % of nominal a cycle from the first cycle after the baseline
//! (+50 % at the end; thesis ch. 6 has 0.15 nominal). Gap: the probe's reading at the pusher
//! face drifts 0.8 um a cycle (20 um at the end; the calibration error `--following-gap-error-um`
//! sets). The three share their baseline cycles (same seeds, same inputs), run once.
//!
//! The bounds are what a plant needs, not what the chart happens to give: the friction alert
//! before the true friction is 30 % up (cycle 15 of the drift: the README's "+30 %" alert
//! text), the calibration alert before the error reaches twice the 2.5 um tolerance (cycle 6).

mod common;

use rayon::prelude::*;
use ringcenter_runner::run::RunSpec;
use ringcenter_store::drift::{alerts_raised_by, analyse, Metric, Rules};
use ringcenter_store::{Filter, NewCycle, Store};

const BASELINE: usize = 30;
const DRIFTING: usize = 25;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Drift {
    None,
    Friction,
    Gap,
}

/// Cycle `k` of a sequence drifting by `d`.
fn cycle(k: usize, d: Drift) -> RunSpec {
    let seed = ringcenter_runner::batch::cycle_seed(2027, "thesis-part-1", k);
    let mut spec = common::spec("thesis-part-1", seed);
    let step = k.saturating_sub(BASELINE - 1) as f64; // 1 at the first cycle after the baseline
    match d {
        Drift::None => {}
        Drift::Friction => {
            let mut truth = spec.part.clone();
            truth.mu_static *= 1.0 + 0.02 * step;
            spec.true_part = Some(truth);
        }
        Drift::Gap => spec.config.face_extension += 0.8e-6 * step,
    }
    spec
}

#[test]
fn drift_alerts_fire_on_drifting_friction_and_gap_and_never_on_a_stationary_sequence() {
    let runs: Vec<(usize, Drift, RunSpec)> = (0..BASELINE)
        .map(|k| (k, Drift::None, cycle(k, Drift::None)))
        .chain([Drift::None, Drift::Friction, Drift::Gap].into_iter().flat_map(|d| (BASELINE..BASELINE + DRIFTING).map(move |k| (k, d, cycle(k, d)))))
        .collect();
    let outs: Vec<_> = runs.par_iter().map(|(_, _, s)| common::run(s)).collect();
    let dir = common::scratch();
    let rules = Rules::default();
    assert_eq!(rules.baseline, BASELINE);
    for d in [Drift::None, Drift::Friction, Drift::Gap] {
        let mut store = Store::open(&dir.path().join(format!("{d:?}.sqlite"))).unwrap();
        for ((k, kind, spec), out) in runs.iter().zip(&outs) {
            if *kind == d || (*k < BASELINE && *kind == Drift::None) {
                // One cycle a minute from a fixed clock: ids and order are the sequence's.
                store.record(&NewCycle::of_run(spec, out, None, 1_797_465_600_000 + 60_000 * *k as i64)).unwrap();
            }
        }
        let rows = store.cycles(&Filter::default()).unwrap();
        assert_eq!(rows.len(), BASELINE + DRIFTING);
        let groups = analyse(&rows, &rules);
        let trends = &groups[0].trends;
        for t in trends {
            eprintln!(
                "{d:?} {}: baseline {:?} ± {:?}, level {:?}, alerts {:?}",
                t.metric.name(),
                t.baseline_mean,
                t.baseline_sigma,
                t.level,
                t.alerts.iter().map(|a| (a.after_baseline, a.signal, a.up)).collect::<Vec<_>>()
            );
            for a in &t.alerts {
                eprintln!("  {}", a.message);
            }
        }
        let first = |m: Metric| trends.iter().find(|t| t.metric == m).and_then(|t| t.alerts.iter().filter(|a| a.up).map(|a| a.after_baseline).min());
        match d {
            Drift::None => assert!(trends.iter().all(|t| t.alerts.is_empty()), "a stationary sequence raised an alert"),
            Drift::Friction => {
                let at = first(Metric::Friction).expect("no friction alert");
                assert!(at <= 15, "friction alert at drift cycle {at}, after the friction was 30 % up");
            }
            Drift::Gap => {
                let at = first(Metric::GapCalibration).expect("no gap calibration alert");
                assert!(at <= 6, "gap calibration alert at drift cycle {at}, after the error reached 5 um");
                // What a station service raises once it recorded that cycle: the alert, there.
                let id = &rows[BASELINE + at - 1].id;
                let raised = alerts_raised_by(&store, id, &rules).unwrap();
                assert!(raised.iter().any(|a| a.metric == Metric::GapCalibration && a.up), "{raised:?}");
                assert!(alerts_raised_by(&store, &rows[BASELINE + at - 2].id, &rules).unwrap().iter().all(|a| a.metric != Metric::GapCalibration));
            }
        }
    }
}
