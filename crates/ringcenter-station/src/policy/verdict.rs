//! Is the part centred? A conformance decision in the sense of ISO 14253-1: the estimated
//! offset plus its expanded uncertainty (k = 2, [`super::uncertainty`]) must lie within the
//! tolerance, on a model of at least a full revolution (so form harmonics cannot pass for a
//! small offset). The three outcomes are OPC 40001-101's ResultEvaluation: `ok` (conforms),
//! `not_ok` (a fault, a timeout, a part that cannot be centred) and `not_decidable` (the
//! station cannot resolve the tolerance on this part: its uncertainty is too large a share of
//! it, so the cycle says so instead of passing a part or pushing until it times out).
//!
//! The guard band is [`GUARD`] combined standard uncertainties (JCGM 106:2012, guarded
//! acceptance), wider than the stated U (k = 2): at the acceptance limit U lets a part outside
//! through with a specific risk of 2.3 % (a normal error), 2.5 u with 0.6 %. The station's
//! charge is no false "centred" in 10,000 cycles; the rough validation bar, whose final error
//! is 0.28 um an axis, passed one part in 1000 outside at k = 2 (2.67 um true for 1.82 + U 0.63
//! um stated, docs/cycle.md). 2.5 and not 3: at 3 u two light parts of the design-range sweep
//! with 9 um of form no longer pass (296 -> 294 of 300), at 2.5 u none is lost, and the bar's
//! largest true offset among its `ok` cycles is 2.07 um (2.34 um at k = 2).

use super::uncertainty::Uncertainty;
use super::Rule;
use crate::config::CycleConfig;
use ringcenter_core::geometry::Estimate;
use serde::Serialize;
use std::f64::consts::TAU;

/// A cycle's result evaluation (OPC 40001-101).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Evaluation {
    Ok,
    NotOk,
    NotDecidable,
}

impl Evaluation {
    pub fn name(self) -> &'static str {
        match self {
            Evaluation::Ok => "ok",
            Evaluation::NotOk => "not_ok",
            Evaluation::NotDecidable => "not_decidable",
        }
    }
}

/// The verdict on one model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Conforms: end the cycle `ok`.
    Centred(Rule),
    /// The station cannot resolve the tolerance: end the cycle `not_decidable`.
    NotDecidable(Rule),
    /// Not decided on this model: measure on.
    Wait(Rule),
    /// Does not conform: push.
    Outside,
}

/// Combined standard uncertainties between the estimated offset and the tolerance for a
/// "centred" (the acceptance limit; U, k = 2, is what the cycle states).
pub const GUARD: f64 = 2.5;

/// The verdict on model `e` with the budget `u` of its centre.
pub fn verdict(cfg: &CycleConfig, e: &Estimate, u: &Uncertainty) -> Verdict {
    let (tol, big_u) = (cfg.tolerance, u.expanded);
    let turns = e.covered() / TAU + 1e-9 / TAU;
    // Could the part be within the tolerance at all, as far as this model can tell?
    let maybe_in = e.offset - big_u < tol;
    if turns < 1.0 {
        // Perhaps inside on a partial turn: the verdict waits for the full revolution rather
        // than push a part that may be centred.
        return if maybe_in { Verdict::Wait(Rule::WaitFullRevolutionToConfirm) } else { Verdict::Outside };
    }
    if maybe_in && big_u > cfg.max_uncertainty_fraction * tol {
        // More data shrinks the fit's share; a second revolution decides it. The drift term is
        // the moment's (a part still settling after its push), not the part's: if the rest
        // would resolve the tolerance, the part is pushed or measured again, not given up on
        // (the Rondcom ring, cycle 592 of `batch --seed 3000 --start-parked`: 3.6 um, U 1.5 um
        // of which 0.6 um drift, ended `not_decidable`).
        if turns < 2.0 {
            return Verdict::Wait(Rule::WaitSecondRevolutionUncertain);
        }
        let of_the_part = super::uncertainty::K * (u.combined * u.combined - u.drift * u.drift).max(0.0).sqrt();
        if of_the_part > cfg.max_uncertainty_fraction * tol {
            return Verdict::NotDecidable(Rule::NotDecidableUncertaintyTooLarge);
        }
        return Verdict::Outside;
    }
    if e.offset + GUARD * u.combined <= tol {
        return Verdict::Centred(Rule::CentredWithinTolerance);
    }
    if maybe_in && turns < 2.0 && cfg.quantum.is_some() {
        // Inside and outside within U of each other: a heavy part's next push throws it a
        // breakaway quantum out and costs at least two more, so look once more first.
        return Verdict::Wait(Rule::WaitSecondRevolutionAmbiguous);
    }
    Verdict::Outside
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::tests::{config, model};

    fn budget(expanded: f64) -> Uncertainty {
        Uncertainty { fit: expanded / 2.0, probe: 0.0, form: 0.0, surface: 0.0, drift: 0.0, combined: expanded / 2.0, expanded }
    }

    #[test]
    fn centred_needs_the_offset_plus_its_guard_band_inside_on_a_full_revolution() {
        let light = config(0.77);
        assert_eq!(verdict(&light, &model(2.1e-6, 1.0), &budget(0.2e-6)), Verdict::Centred(Rule::CentredWithinTolerance));
        // Within U (k = 2) but not within the guard band of 2.5 u: 2.3 + 0.25 > 2.5.
        assert_eq!(verdict(&light, &model(2.3e-6, 1.0), &budget(0.2e-6)), Verdict::Outside);
        assert_eq!(verdict(&light, &model(2.4e-6, 1.0), &budget(0.2e-6)), Verdict::Outside);
        assert_eq!(verdict(&light, &model(1.0e-6, 0.5), &budget(0.2e-6)), Verdict::Wait(Rule::WaitFullRevolutionToConfirm));
        // Perhaps inside: 2.6 um less its 0.2 um is inside.
        assert_eq!(verdict(&light, &model(2.6e-6, 0.5), &budget(0.2e-6)), Verdict::Wait(Rule::WaitFullRevolutionToConfirm));
        assert_eq!(verdict(&light, &model(2.8e-6, 0.5), &budget(0.2e-6)), Verdict::Outside);
    }

    #[test]
    fn an_uncertainty_over_half_the_tolerance_is_not_decidable_after_two_turns() {
        let cfg = config(0.77);
        assert_eq!(verdict(&cfg, &model(0.5e-6, 1.0), &budget(1.5e-6)), Verdict::Wait(Rule::WaitSecondRevolutionUncertain));
        assert_eq!(verdict(&cfg, &model(0.5e-6, 2.0), &budget(1.5e-6)), Verdict::NotDecidable(Rule::NotDecidableUncertaintyTooLarge));
        // A large U that is the part still settling (drift) is no verdict on the part: push.
        let settling = Uncertainty { fit: 0.3e-6, drift: 0.7e-6, combined: 0.3e-6f64.hypot(0.7e-6), expanded: 2.0 * 0.3e-6f64.hypot(0.7e-6), ..budget(0.6e-6) };
        assert_eq!(verdict(&cfg, &model(0.5e-6, 2.0), &settling), Verdict::Outside);
        // Far outside, the uncertainty does not matter yet: push.
        assert_eq!(verdict(&cfg, &model(50e-6, 2.0), &budget(1.5e-6)), Verdict::Outside);
    }

    #[test]
    fn a_heavy_part_straddling_the_limit_looks_a_second_revolution() {
        let heavy = config(18.9);
        assert_eq!(verdict(&heavy, &model(2.45e-6, 1.0), &budget(0.2e-6)), Verdict::Wait(Rule::WaitSecondRevolutionAmbiguous));
        assert_eq!(verdict(&heavy, &model(2.45e-6, 2.0), &budget(0.2e-6)), Verdict::Outside);
        assert_eq!(verdict(&config(0.77), &model(2.45e-6, 1.0), &budget(0.2e-6)), Verdict::Outside);
    }
}
