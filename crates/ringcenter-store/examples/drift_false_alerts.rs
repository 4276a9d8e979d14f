//! How often the drift rules raise an alert on a process that does not drift: sequences drawn
//! at random (with replacement, seeded) from the cycles of stores recorded at one setting, each
//! charted by `drift::chart` with the default rules, and the alerts counted: the share of
//! sequences of `BASELINE + MONITORED` cycles with any alert, and the alerts per 1000 monitored
//! cycles per figure.
//!
//!     cargo run --release -p ringcenter-store --example drift_false_alerts -- BASELINE MONITORED TRIALS STORE...

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use ringcenter_store::drift::{chart, Metric, Rules, Signal};
use ringcenter_store::{CycleRow, Filter, Store};
use std::path::Path;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let baseline: usize = args[0].parse().unwrap();
    let monitored: usize = args[1].parse().unwrap();
    let trials: usize = args[2].parse().unwrap();
    let mut pool: Vec<CycleRow> = Vec::new();
    for path in &args[3..] {
        pool.extend(Store::open_existing(Path::new(path)).unwrap().cycles(&Filter::default()).unwrap());
    }
    let rules = Rules { baseline, ..Rules::default() };
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let mut with_alert = 0;
    let mut count = [[0usize; 2]; 4];
    for _ in 0..trials {
        let seq: Vec<&CycleRow> = (0..rules.baseline + monitored).map(|_| &pool[rng.gen_range(0..pool.len())]).collect();
        let mut any = false;
        for (m, metric) in Metric::ALL.iter().enumerate() {
            let series: Vec<(&str, f64)> = seq.iter().filter_map(|r| metric.of(r).map(|v| (r.id.as_str(), v))).collect();
            for a in chart("s", "p", *metric, &series, &rules).alerts {
                count[m][usize::from(a.signal == Signal::RunOnOneSide)] += 1;
                any = true;
            }
        }
        with_alert += usize::from(any);
    }
    let per_1000 = |n: usize| n as f64 / (trials * monitored) as f64 * 1000.0;
    println!(
        "{} cycles pooled; {trials} sequences of {} + {monitored} cycles: {:.1} % with an alert",
        pool.len(),
        rules.baseline,
        with_alert as f64 / trials as f64 * 100.0
    );
    for (m, metric) in Metric::ALL.iter().enumerate() {
        println!("  {:16} per 1000 monitored cycles: EWMA {:.2}, run {:.2}", metric.name(), per_1000(count[m][0]), per_1000(count[m][1]));
    }
    println!("  all figures      {:.2} per 1000 monitored cycles", per_1000(count.iter().flatten().sum()));
}
