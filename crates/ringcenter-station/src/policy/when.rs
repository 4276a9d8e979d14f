//! Is there enough data to push, and at what table speed? The conditions between a validated
//! model and a push (thesis ch. 3 and 4: a model may drive a push once enough of a revolution
//! is in; the table turns as fast as the centrifugal limit and the follower allow).

use super::uncertainty::Uncertainty;
use super::{Memory, Now, Rule};
use crate::config::CycleConfig;
use crate::events::Fault;
use ringcenter_core::geometry::Estimate;
use std::f64::consts::TAU;

/// A model whose offset is not inside its radius: the probe line misses the part's axis.
pub fn offset_beyond_radius(e: &Estimate) -> Option<Fault> {
    (e.offset >= 0.98 * e.radius)
        .then(|| Fault::NoPart { detail: format!("offset {:.3} mm is not inside the radius {:.3} mm", e.offset * 1e3, e.radius * 1e3) })
}

/// The rule that makes a push wait for more arc, if any.
pub fn wait_for_arc(cfg: &CycleConfig, memory: &Memory, e: &Estimate, window_corrected: bool) -> Option<Rule> {
    let (mut arc_needed, mut rule) =
        if window_corrected { (cfg.corrected_min_arc, Rule::WaitCorrectedArcBeforeSmallPush) } else { (TAU, Rule::WaitFullTurnBeforeSmallPush) };
    if let (Some(qp), Some(q)) = (cfg.quantum, super::endgame::quantum(cfg, memory)) {
        // Below a quantum the next push throws the part a quantum out again: from just
        // outside the tolerance, see the whole turn first (see `QuantumPush::confirm_margin`).
        if e.offset < cfg.tolerance + qp.confirm_margin && e.offset < 2.0 * q - cfg.tolerance {
            (arc_needed, rule) = (TAU, Rule::WaitFullTurnBeforeQuantum);
        }
    }
    if e.offset < cfg.full_revolution_below && e.covered() + 1e-9 < arc_needed {
        return Some(rule);
    }
    // The first window measures a whole turn, so the form is known for every push after (the
    // heavy family; light parts push at once, `CycleConfig::form_turn_before_first_push`).
    if cfg.learn_form && cfg.form_turn_before_first_push && memory.pushes == 0 && e.covered() + 1e-9 < TAU {
        return Some(Rule::WaitFirstTurnLearnsForm);
    }
    None
}

/// A push that lands where the model says (a heavy part's quantum push: the move is one
/// quantum, repeatable to a fraction of a micrometre on a standing table) lands off by the
/// model's own error: it waits for a model whose expanded uncertainty is within this share of
/// the tolerance. (The 70 kg ring's quantum pushed from a quarter turn's model, 0.5 um and
/// about 2 deg off, landed 2.9 um from the centre.)
const PRECISE_FOR_QUANTUM: f64 = 0.4;

/// Wait for a precise model before a quantum push.
pub fn wait_for_precision(cfg: &CycleConfig, uncertainty: &Uncertainty) -> Option<Rule> {
    (uncertainty.expanded > PRECISE_FOR_QUANTUM * cfg.tolerance).then_some(Rule::WaitPreciseModelBeforeQuantum)
}

/// A heavy part's second look at a model that straddles the limit turns the table this many
/// times slower than its top speed: the acquisition's fixed rate then reads three times the
/// points a turn, on angles between the first turn's. At the same speed it would read the same
/// angles again, and the surface between them (the rough bar's 2 um of roughness) would stay
/// in the centre as it was: on the bar the centre's error is 0.26-0.29 um an axis from one
/// turn to three at 60 rpm (docs/cycle.md).
const SECOND_LOOK_SLOWER: f64 = 3.0;

/// The table speed for a second look, rad/s, if the table turns faster than that now.
pub fn second_look_speed(now: &Now) -> Option<f64> {
    let slow = (now.spindle_max_speed / SECOND_LOOK_SLOWER).max(now.cfg.spindle_min_speed);
    (!now.replan && now.spindle_speed > 1.05 * slow).then_some(slow)
}

/// Fastest table speed at which the surface of a part at `offset` moves along the probe line
/// at most `follow_reach` of the slide's top speed, rad/s: a saturated follower loses its set
/// point, and the push timing (planned from the following velocity) with it.
pub fn follower_reach(cfg: &CycleConfig, slide_max_velocity: f64, offset: f64) -> f64 {
    cfg.follow_reach * slide_max_velocity / offset.max(1e-9)
}

/// A new table speed for the model's offset, if it should change: faster as the offset falls
/// (centrifugal limit, follower's reach), never slower (a push that needs the table still
/// stops it itself, `CycleConfig::still_table_below`).
pub fn spindle_speed(now: &Now, offset: f64) -> Option<(f64, Rule)> {
    // Below this the next push stops the table itself, and the table turns again at its speed
    // before the stop (or before a slower second look): a speed-up now would be undone.
    if now.cfg.still_table_below.is_some_and(|b| offset < b) {
        return None;
    }
    let c = now.spindle.choose(offset).ok()?;
    let speed = c.speed.min(follower_reach(now.cfg, now.slide_max_velocity, offset));
    if speed <= now.spindle_speed * 1.05 {
        return None;
    }
    let speed = speed.min(now.spindle_max_speed);
    ((speed - now.spindle_speed).abs() >= 1e-9).then_some((speed, Rule::SpindleFasterAsOffsetFalls))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::tests::{config, model};

    #[test]
    fn small_offsets_wait_for_their_arc_and_the_first_turn_learns_the_form() {
        // A light part pushes on its first partial-turn model; a heavy one sees the first turn.
        let cfg = config(0.77);
        let mut memory = Memory::new(&cfg);
        assert_eq!(wait_for_arc(&cfg, &memory, &model(5e-3, 0.5), false), None);
        let heavy = config(18.9);
        assert_eq!(wait_for_arc(&heavy, &Memory::new(&heavy), &model(5e-3, 0.5), false), Some(Rule::WaitFirstTurnLearnsForm));
        memory.pushes = 1;
        assert_eq!(wait_for_arc(&cfg, &memory, &model(5e-3, 0.5), false), None);
        assert_eq!(wait_for_arc(&cfg, &memory, &model(20e-6, 0.5), false), Some(Rule::WaitFullTurnBeforeSmallPush));
        assert_eq!(wait_for_arc(&cfg, &memory, &model(20e-6, 0.4), true), Some(Rule::WaitCorrectedArcBeforeSmallPush));
        assert_eq!(wait_for_arc(&cfg, &memory, &model(20e-6, 0.6), true), None);
    }

    #[test]
    fn beyond_the_radius_is_no_part() {
        assert!(offset_beyond_radius(&model(5e-3, 1.0)).is_none());
        let far = Estimate { offset: 0.074, ..model(0.0, 1.0) };
        assert!(matches!(offset_beyond_radius(&far), Some(Fault::NoPart { .. })));
    }

    #[test]
    fn a_heavy_part_straddling_the_limit_looks_again_three_times_slower() {
        use crate::policy::{decide, uncertainty::Uncertainty, Decision};
        use ringcenter_core::planning::spindle::SpindleRule;
        let heavy = config(18.9);
        let rpm = std::f64::consts::TAU / 60.0;
        let spindle = SpindleRule { mu_static: 0.15, safety_factor: 2.0, min_speed: 5.0 * rpm, max_speed: 60.0 * rpm };
        // 2.2 um with u = 0.15 um: inside at k = 2 (2.5 um), not within the 2.5 u guard band.
        let u = Uncertainty { fit: 0.15e-6, probe: 0.0, form: 0.0, surface: 0.0, drift: 0.0, combined: 0.15e-6, expanded: 0.3e-6 };
        let now = Now {
            cfg: &heavy,
            model: model(2.2e-6, 1.0),
            uncertainty: u,
            window_corrected: true,
            replan: false,
            spindle_speed: 60.0 * rpm,
            spindle_settled: true,
            spindle_max_speed: 60.0 * rpm,
            slide_max_velocity: 0.12,
            spindle: &spindle,
        };
        let memory = Memory::new(&heavy);
        match decide(&now, &memory) {
            Decision::Spindle { speed, rule } => {
                assert_eq!(rule, Rule::SpindleSlowerForSecondLook);
                assert!((speed - 20.0 * rpm).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        // At the slower speed it waits for the second turn; after it, the part is pushed, and
        // the table is not sped up first (the push stops it).
        let slow = Now { spindle_speed: 20.0 * rpm, ..now };
        assert_eq!(decide(&slow, &memory), Decision::Wait(Rule::WaitSecondRevolutionAmbiguous));
        let second = Now { model: model(2.2e-6, 2.0), ..slow };
        assert!(matches!(decide(&second, &memory), Decision::Push { .. }), "{:?}", decide(&second, &memory));
    }
}
