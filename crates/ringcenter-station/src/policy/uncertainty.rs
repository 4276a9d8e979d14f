//! The uncertainty of a model's centre, from what the station knows (issue 11, item 2; ISO
//! 14253-1 and the GUM: a budget of standard uncertainties combined in quadrature, expanded by
//! k = 2). It is computed per model, never a fixed guard band:
//!
//! - **fit**: the estimator's own covariance of the centre, its larger principal axis (on a
//!   short arc the centre is uncertain mostly across the offset direction, offset times the
//!   direction's standard deviation);
//! - **probe**: the probe's noise and quantization (station preset) over the points in;
//! - **form**: the part's form leaking into the centre over the fraction of a turn beyond the
//!   whole turns in the window: the whole learnt form if the window is uncorrected, else what
//!   the learnt map leaves (its interpolation error between bins);
//! - **surface**: the part's surface between the samples (roughness, form finer than the map)
//!   that the fit's covariance takes as independent from point to point, though the
//!   acquisition reads about the same angles every turn (100 Hz at 60 rpm: 100 points a turn,
//!   each on the last turn's angles): over T turns it weighs in the centre as over n / T
//!   points, not n. Measured on the validation bar (2 um roughness, 200 cycles): the centre's
//!   error stays at 0.26-0.29 um an axis from one turn to three, while the fit's sigma falls
//!   from 0.32 to 0.19 um (docs/cycle.md);
//! - **drift**: how far this model's centre lies from the window's half-turn model beyond what
//!   both their fits explain (three of their standard uncertainties): a part still moving after
//!   a push, or anything else the fits do not know of.
//!
//! Its calibration is a test (crates/ringcenter-runner/tests/verdict_uncertainty.rs): over
//! fresh seeds the stated U covers the error of the final offset against the twin's truth in at
//! least 95 % of the cycles.

use ringcenter_core::geometry::Estimate;
use serde::Serialize;
use std::f64::consts::{PI, TAU};

/// Coverage factor of the expanded uncertainty (about 95 % for a normal error).
pub const K: f64 = 2.0;

/// What the budget needs besides the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs {
    /// The probe's noise and resolution, m (station preset).
    pub probe_noise: f64,
    pub probe_resolution: f64,
    /// The form left in the window's data, m: what the learnt map leaves once subtracted, or,
    /// in a window that does not subtract one, the form itself, taken as sqrt(2) times the
    /// fit's residual RMS (a sinusoid's amplitude).
    pub form_error: f64,
    /// Whether the window's points have the learnt form subtracted: then the fit's residual
    /// beyond the probe's noise is the surface between the samples. In a window without it the
    /// residual is mostly the form's low orders, which the samples resolve (only orders near
    /// the points a turn alias into the centre) and the form term covers.
    pub form_subtracted: bool,
    /// The window's first model over half a turn or more, if it had one.
    pub half_turn: Option<Estimate>,
}

/// The budget of one model's centre, m (standard uncertainties per axis, then combined and
/// expanded).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct Uncertainty {
    pub fit: f64,
    pub probe: f64,
    pub form: f64,
    #[serde(default)]
    pub surface: f64,
    pub drift: f64,
    /// sqrt of the sum of squares.
    pub combined: f64,
    /// K times the combined: the expanded uncertainty U.
    pub expanded: f64,
}

/// The larger principal axis of the estimate's centre uncertainty, m.
pub fn centre_sigma(e: &Estimate) -> f64 {
    e.offset_std.max(e.offset * e.direction_std)
}

/// How much of the form left in the data a model over its arc takes into its centre: over
/// whole turns the form's harmonics (order 2 and up) are orthogonal to the centre; the
/// fraction f of a turn beyond them weighs by up to sin(pi f) / (pi T), T the turns covered
/// (the Dirichlet kernel's envelope near the first harmonic); on less than a turn, all of it.
pub fn form_leak(e: &Estimate) -> f64 {
    let turns = e.covered() / TAU;
    if turns < 1.0 {
        return 1.0;
    }
    (PI * (turns - turns.floor())).sin().abs() / (PI * turns)
}

/// The budget of `e`'s centre.
pub fn of(e: &Estimate, inputs: &Inputs) -> Uncertainty {
    let fit = centre_sigma(e);
    let n = e.points.max(1) as f64;
    // Each point's reading error, spread over a circle fit's two centre coordinates.
    let per_point = inputs.probe_noise.hypot(inputs.probe_resolution / 12f64.sqrt());
    let probe = per_point * (2.0 / n).sqrt();
    let form = form_leak(e) * inputs.form_error;
    // The fit states the surface's share as sigma^2 * 2 / n; on the same angles every turn it
    // is sigma^2 * 2 / (n / T): what the fit misses is the difference, 2 (T - 1) / n.
    let surface = if inputs.form_subtracted {
        let turns = (e.covered() / TAU).max(1.0);
        let surface_rms = (e.residual_rms * e.residual_rms - per_point * per_point).max(0.0).sqrt();
        surface_rms * (2.0 * (turns - 1.0) / n).sqrt()
    } else {
        0.0
    };
    let drift = match inputs.half_turn {
        Some(h) if h.points < e.points => {
            // What the two models' own budgets explain of the gap between their centres.
            let explained = centre_sigma(&h).hypot(form_leak(&h) * inputs.form_error).hypot(fit.hypot(form));
            let gap = (e.cx() - h.cx()).hypot(e.cy() - h.cy());
            (gap - 3.0 * explained).max(0.0) / 2.0
        }
        _ => 0.0,
    };
    let combined = (fit * fit + probe * probe + form * form + surface * surface + drift * drift).sqrt();
    Uncertainty { fit, probe, form, surface, drift, combined, expanded: K * combined }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::tests::model;

    fn inputs() -> Inputs {
        Inputs { probe_noise: 0.03e-6, probe_resolution: 0.05e-6, form_error: 0.2e-6, form_subtracted: true, half_turn: None }
    }

    #[test]
    fn whole_turns_take_no_form_and_a_fraction_of_a_turn_takes_some() {
        let whole = of(&model(1e-6, 1.0), &inputs());
        assert!(whole.form < 1e-12, "{whole:?}");
        let more = of(&model(1e-6, 1.5), &inputs());
        // sin(pi / 2) / (1.5 pi) of the 0.2 um left.
        assert!((more.form - 0.2e-6 / (1.5 * PI)).abs() < 1e-15);
        assert!((more.expanded - K * more.combined).abs() < 1e-18);
        assert!(more.combined >= more.fit && more.combined >= more.form);
    }

    #[test]
    fn the_surface_between_the_samples_does_not_average_over_repeated_turns() {
        // The bar: 2.3 um of residual after the map, 100 points a turn.
        let rough = |turns: f64| {
            let points = (100.0 * turns) as usize;
            let span = TAU * turns * (points - 1) as f64 / points as f64;
            Estimate { residual_rms: 2.3e-6, points, span, ..model(1e-6, turns) }
        };
        let i = inputs();
        // On one turn the fit's covariance already holds it.
        assert!(of(&rough(1.0), &i).surface < 1e-12);
        // Over two, the fit's sigma^2 (2 / 200) misses as much again: 2.3 um * sqrt(2 / 200).
        let u = of(&rough(2.0), &i);
        let expected = (2.3e-6f64.powi(2) - 0.03e-6f64.hypot(0.05e-6 / 12f64.sqrt()).powi(2)).sqrt() * (2.0f64 / 200.0).sqrt();
        assert!((u.surface - expected).abs() < 1e-12, "{u:?}");
        // A window without the map: its residual is the form, which the form term covers.
        assert_eq!(of(&rough(2.0), &Inputs { form_subtracted: false, ..i }).surface, 0.0);
    }

    #[test]
    fn a_half_turn_model_far_from_the_full_one_is_drift() {
        // A corrected window: 0.02 um of form left, all of it in the half-turn model's centre.
        let mut i = Inputs { form_error: 0.02e-6, ..inputs() };
        i.half_turn = Some(Estimate { points: 180, ..model(1e-6, 0.5) });
        assert_eq!(of(&model(1e-6, 1.0), &i).drift, 0.0);
        // Half a micrometre away, beyond the 0.22 um that three times their budgets explain.
        let moved = Estimate { offset: 1.5e-6, points: 180, ..model(1e-6, 0.5) };
        i.half_turn = Some(moved);
        let u = of(&model(1e-6, 1.0), &i);
        assert!(u.drift > 0.1e-6 && u.drift < 0.25e-6, "{u:?}");
    }
}
