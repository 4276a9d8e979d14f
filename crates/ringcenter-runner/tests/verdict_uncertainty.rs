//! The verdict's uncertainty is calibrated (issue 11, item 2): over fresh cycles of parts across
//! the range, the expanded uncertainty U (k = 2) the cycle states with its final offset covers
//! the error of that offset against the twin's truth at the cycle's end (what is handed
//! downstream) in at least 95 % of them (GUM: k = 2 is about 95 % for a normal error). The
//! budget (`policy::uncertainty`) is computed from what the station knows; this is its check.
//!
//! Measured when the budget was made (examples/uncertainty, 40-60 cycles a part): the final
//! estimate's error against the end truth, rms 0.035 um on thesis-part-1, 0.039 um on part 4,
//! 0.30 um on the validation bar (2 um roughness); the estimator's own sigma was 0.08-0.3 um.

mod common;

use ringcenter_runner::fresh_seeds::allowed_failures;

#[test]
fn the_stated_uncertainty_covers_the_final_offset_error() {
    let parts = ["thesis-part-1", "thesis-part-2", "thesis-part-4", "ring-0.5kg", "ring-70kg", "validation-bar-167"];
    let per_part = 10;
    let (mut n, mut uncovered) = (0, Vec::new());
    for name in parts {
        let part = common::part(name);
        let config = common::config(&part);
        let (seeds, fresh) = common::fresh(&format!("uncertainty_coverage_{name}"), per_part);
        let outs: Vec<_> = {
            use rayon::prelude::*;
            seeds.par_iter().map(|&s| (s, common::run_seed(&common::station(), &part, &part, &config, s))).collect()
        };
        for (seed, out) in outs {
            let (Some(d), Some(u)) = (out.result.final_offset_estimated, out.result.final_offset_uncertainty) else { continue };
            if !out.result.centered {
                continue;
            }
            n += 1;
            let error = (d - out.final_offset_true()).abs();
            if error > u {
                uncovered.push(format!("{name} seed {seed}: |{:.3} - {:.3}| um > U {:.3} um ({fresh})", d * 1e6, out.final_offset_true() * 1e6, u * 1e6));
            }
        }
    }
    assert!(n >= 50, "only {n} cycles reached a verdict");
    let k = allowed_failures(n, 0.95, 0.01);
    println!("U covered the final error in {} of {n} cycles (at most {k} may miss)", n - uncovered.len());
    assert!(uncovered.len() <= k, "{} of {n} not covered (claim 95 %, at most {k}): {uncovered:#?}", uncovered.len());
}
