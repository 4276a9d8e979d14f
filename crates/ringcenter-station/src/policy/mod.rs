//! The cycle's decisions, apart from its sequencing (issue 11, "the decisions in plain
//! sight"; the model is Nav2's behaviour trees: small named conditions, each with its reason
//! and its test). The state machine in [`crate::cycle`] sequences phases and commands; at
//! every fresh valid model it asks this policy what to do and does it. The policy is pure: it
//! sees the newest model, the cycle's [`Memory`] and its configuration, and returns a
//! [`Decision`] with the [`Rule`] that made it.
//!
//! One module per concern: [`judge`] (what a push did, and what it teaches), [`slip`] (did the
//! part move by itself), [`verdict`] (is it centred), [`when`] (is there enough data, at what
//! table speed, to push now) and [`endgame`] (how a heavy part's last pushes are aimed). No
//! rule keys on a preset's name or a seed: what the controller knows of a part is its mass
//! and diameter (in [`CycleConfig`]) and what it measures.

pub mod endgame;
pub mod judge;
pub mod slip;
pub mod uncertainty;
pub mod verdict;
pub mod when;

use crate::config::CycleConfig;
use crate::events::Fault;
use ringcenter_core::geometry::Estimate;
use ringcenter_core::planning::spindle::SpindleRule;
use serde::Serialize;

/// The named rules. Each variant's comment is its reason; its module holds its code and test.
/// A record reads a rule back by its name, which is the variant's snake case (as [`Rule::name`]
/// writes it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Rule {
    /// [`verdict`]: the offset plus its guard band (2.5 u) is inside the tolerance on a
    /// model of a full revolution or more.
    CentredWithinTolerance,
    /// [`verdict`]: inside the tolerance on a partial turn; the verdict waits for the full
    /// revolution, so form harmonics cannot pass for a small offset.
    WaitFullRevolutionToConfirm,
    /// [`verdict`]: the uncertainty is over its share of the tolerance on one revolution; a
    /// second revolution shrinks the fit's part of it.
    WaitSecondRevolutionUncertain,
    /// [`verdict`]: the station cannot resolve the tolerance on this part: even two
    /// revolutions leave the uncertainty over its share of it.
    NotDecidableUncertaintyTooLarge,
    /// [`verdict`]: a heavy part within its uncertainty of the limit, either way: its next
    /// push would throw it a quantum out, so look a second revolution first.
    WaitSecondRevolutionAmbiguous,
    /// [`when`]: a small offset on a window without the learnt form: on a short arc the
    /// part's form can pass for offset of this size.
    WaitFullTurnBeforeSmallPush,
    /// [`when`]: a small offset with the form subtracted still waits for the corrected arc.
    WaitCorrectedArcBeforeSmallPush,
    /// [`when`]: just above the tolerance a quantum push throws the part a quantum out; see
    /// the whole turn first, it may be centred already.
    WaitFullTurnBeforeQuantum,
    /// [`when`]: the first window measures a whole turn, so the form is known for every push
    /// (the heavy family: `CycleConfig::form_turn_before_first_push`).
    WaitFirstTurnLearnsForm,
    /// [`when`]: a quantum push lands off by its model's error: wait for a precise model.
    WaitPreciseModelBeforeQuantum,
    /// [`when`]: the table is still changing speed; pushes are planned against a steady speed.
    WaitSpindleSettling,
    /// [`when`]: a heavy part's second look at a model straddling the limit is taken at a
    /// third of the top speed: new angles between the first turn's, three times as many.
    SpindleSlowerForSecondLook,
    /// [`when`]: turn as fast as the new offset allows (centrifugal limit, follower's reach).
    SpindleFasterAsOffsetFalls,
    /// [`endgame`]: the energy-balance push toward the axis (thesis eq. 5.18-5.25).
    PushTowardCentre,
    /// [`endgame`]: an offset below the smallest breakaway move is overshot on purpose to an
    /// offset a push can reach.
    PushDetourBelowSmallestMove,
    /// [`endgame`]: below two quanta, one quantum push aimed off the centre so the part lands
    /// one quantum from it.
    PushQuantumOblique,
    /// [`endgame`]: the offset is one quantum: a quantum push straight at the centre.
    PushQuantumStraight,
    /// While a planned quantum push waits for its angle, its plan is kept.
    ReplanKeepsQuantumPlan,
    /// [`judge`]: a push left the part further off than it found it by more than the runaway
    /// growth: friction cannot stop it against the probe's force.
    FaultPartRunsAway,
    /// [`judge`]: the third push in a row threw the part across the centre.
    FaultThrownAcrossThreeTimes,
    /// [`slip`]: successive models without a push disagree beyond their bands.
    FaultModelJumpedWithoutPush,
    /// [`when`]: the model's offset is not inside its radius.
    FaultOffsetBeyondRadius,
    /// [`when`]: the configured limit of pushes per cycle is reached.
    FaultTooManyPushes,
}

impl Rule {
    /// The rule's name as the event stream and reports write it.
    pub fn name(self) -> &'static str {
        match self {
            Rule::CentredWithinTolerance => "centred_within_tolerance",
            Rule::WaitFullRevolutionToConfirm => "wait_full_revolution_to_confirm",
            Rule::WaitSecondRevolutionUncertain => "wait_second_revolution_uncertain",
            Rule::NotDecidableUncertaintyTooLarge => "not_decidable_uncertainty_too_large",
            Rule::WaitSecondRevolutionAmbiguous => "wait_second_revolution_ambiguous",
            Rule::WaitFullTurnBeforeSmallPush => "wait_full_turn_before_small_push",
            Rule::WaitCorrectedArcBeforeSmallPush => "wait_corrected_arc_before_small_push",
            Rule::WaitFullTurnBeforeQuantum => "wait_full_turn_before_quantum",
            Rule::WaitFirstTurnLearnsForm => "wait_first_turn_learns_form",
            Rule::WaitPreciseModelBeforeQuantum => "wait_precise_model_before_quantum",
            Rule::WaitSpindleSettling => "wait_spindle_settling",
            Rule::SpindleSlowerForSecondLook => "spindle_slower_for_second_look",
            Rule::SpindleFasterAsOffsetFalls => "spindle_faster_as_offset_falls",
            Rule::PushTowardCentre => "push_toward_centre",
            Rule::PushDetourBelowSmallestMove => "push_detour_below_smallest_move",
            Rule::PushQuantumOblique => "push_quantum_oblique",
            Rule::PushQuantumStraight => "push_quantum_straight",
            Rule::ReplanKeepsQuantumPlan => "replan_keeps_quantum_plan",
            Rule::FaultPartRunsAway => "fault_part_runs_away",
            Rule::FaultThrownAcrossThreeTimes => "fault_thrown_across_three_times",
            Rule::FaultModelJumpedWithoutPush => "fault_model_jumped_without_push",
            Rule::FaultOffsetBeyondRadius => "fault_offset_beyond_radius",
            Rule::FaultTooManyPushes => "fault_too_many_pushes",
        }
    }
}

impl Serialize for Rule {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// What the cycle remembers between models: its pushes and what they taught.
#[derive(Debug, Clone, PartialEq)]
pub struct Memory {
    /// Pushes started so far.
    pub pushes: usize,
    /// The smallest move a breakaway makes, as learnt (see `CycleConfig::min_move`).
    pub min_move: Option<f64>,
    /// Every quantum push's move that was one quantum, sorted: the quantum is the largest, from
    /// two sightings on the second largest (`endgame::quantum`).
    pub quantum_seen: Vec<f64>,
    /// What the quantum pushes' moves taught their travel: a factor on it while no push has
    /// broken the part loose, and quanta added past the breakaway compression after a partial
    /// move or a double one.
    pub quantum_travel_factor: f64,
    pub quantum_travel_shift: f64,
    /// Pushes to the centre in a row that stalled (`judge::count_stall`), which lengthen the
    /// next (`judge::least_running_offset`).
    pub stalled: usize,
    /// The last quantum push's move, if it stopped short of the largest seen (`judge::learn`).
    pub quantum_short: Option<f64>,
    /// The peak forces of quantum pushes that broke the part loose, N, sorted: its breakaway
    /// force as measured.
    pub breakaway_forces: Vec<f64>,
    /// Consecutive pushes that threw the part more than `runaway_growth` past the centre, and
    /// that left it more than that further off than they found it.
    pub thrown_across: usize,
    pub grown: usize,
    /// The newest model of a quarter turn or more since the last push (the slip check's
    /// reference).
    pub last_model_without_push: Option<Estimate>,
}

impl Memory {
    pub fn new(cfg: &CycleConfig) -> Memory {
        Memory {
            pushes: 0,
            min_move: cfg.min_move,
            quantum_seen: Vec::with_capacity(cfg.max_pushes),
            quantum_travel_factor: 1.0,
            quantum_travel_shift: 0.0,
            quantum_short: None,
            stalled: 0,
            breakaway_forces: Vec::with_capacity(cfg.max_pushes),
            thrown_across: 0,
            grown: 0,
            last_model_without_push: None,
        }
    }
}

/// What a push the policy asks for is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PushKind {
    /// Toward the axis, lengthened by a deliberate overshoot `detour` (m, 0 for none).
    Plain { detour: f64 },
    /// One breakaway quantum, aimed `beta` (rad) off the centre direction.
    Quantum { beta: f64 },
}

impl PushKind {
    pub fn is_quantum(self) -> bool {
        matches!(self, PushKind::Quantum { .. })
    }
    /// The deliberate overshoot, m (0 for a quantum push).
    pub fn detour(self) -> f64 {
        match self {
            PushKind::Plain { detour } => detour,
            PushKind::Quantum { .. } => 0.0,
        }
    }
    /// The aim off the centre direction, rad (0 for a plain push).
    pub fn beta(self) -> f64 {
        match self {
            PushKind::Plain { .. } => 0.0,
            PushKind::Quantum { beta } => beta,
        }
    }
}

/// What to do with a fresh valid model.
#[derive(Debug, Clone, PartialEq)]
pub enum Decision {
    /// Nothing yet: wait for more data.
    Wait(Rule),
    /// The part is centred: end the cycle `ok`.
    Centred(Rule),
    /// The station cannot resolve the tolerance on this part: end the cycle `not_decidable`.
    NotDecidable(Rule),
    /// Change the table's speed first (then wait for it to settle).
    Spindle { speed: f64, rule: Rule },
    /// Plan and make a push.
    Push { kind: PushKind, rule: Rule },
    /// Stop the cycle.
    Fault { fault: Fault, rule: Rule },
}

/// What the policy sees of the station at a decision, besides the model and its memory.
#[derive(Debug, Clone, Copy)]
pub struct Now<'a> {
    pub cfg: &'a CycleConfig,
    /// The model and the budget of its centre's uncertainty.
    pub model: Estimate,
    pub uncertainty: uncertainty::Uncertainty,
    /// The model's window reaches the estimator with the learnt form subtracted.
    pub window_corrected: bool,
    /// A push is planned and waits for its start angle: this decision may only refresh it.
    pub replan: bool,
    /// The table's commanded speed, rad/s, and whether it has reached it.
    pub spindle_speed: f64,
    pub spindle_settled: bool,
    /// The station's limits that enter the spindle rule: spindle speed, rad/s; slide speed, m/s.
    pub spindle_max_speed: f64,
    pub slide_max_velocity: f64,
    pub spindle: &'a SpindleRule,
}

/// The decision on a fresh valid model, after its push (if any) was judged and the slip check
/// passed: in order, is the part still on the axis, is it centred, is there enough data to
/// push, at what table speed, and which push.
pub fn decide(now: &Now, memory: &Memory) -> Decision {
    let (cfg, e) = (now.cfg, &now.model);
    if let Some(fault) = when::offset_beyond_radius(e) {
        return Decision::Fault { fault, rule: Rule::FaultOffsetBeyondRadius };
    }
    match verdict::verdict(cfg, e, &now.uncertainty) {
        verdict::Verdict::Centred(rule) => return Decision::Centred(rule),
        verdict::Verdict::NotDecidable(rule) => return Decision::NotDecidable(rule),
        verdict::Verdict::Wait(rule) => {
            return match when::second_look_speed(now).filter(|_| rule == Rule::WaitSecondRevolutionAmbiguous) {
                Some(speed) => Decision::Spindle { speed, rule: Rule::SpindleSlowerForSecondLook },
                None => Decision::Wait(rule),
            };
        }
        verdict::Verdict::Outside => {}
    }
    if let Some(rule) = when::wait_for_arc(cfg, memory, e, now.window_corrected) {
        return Decision::Wait(rule);
    }
    if !now.replan && memory.pushes >= cfg.max_pushes {
        return Decision::Fault { fault: Fault::TooManyPushes { pushes: memory.pushes }, rule: Rule::FaultTooManyPushes };
    }
    if !now.replan && cfg.spindle_override.is_none() {
        if let Some((speed, rule)) = when::spindle_speed(now, e.offset) {
            return Decision::Spindle { speed, rule };
        }
    }
    if !now.spindle_settled {
        return Decision::Wait(Rule::WaitSpindleSettling);
    }
    match endgame::quantum_aim(cfg, memory, e) {
        Some(_) if now.replan => Decision::Wait(Rule::ReplanKeepsQuantumPlan),
        Some((beta, rule)) => match when::wait_for_precision(cfg, &now.uncertainty) {
            Some(wait) => Decision::Wait(wait),
            None => Decision::Push { kind: PushKind::Quantum { beta }, rule },
        },
        None => {
            let detour = endgame::detour(cfg, memory, e);
            let rule = if detour > 0.0 { Rule::PushDetourBelowSmallestMove } else { Rule::PushTowardCentre };
            Decision::Push { kind: PushKind::Plain { detour }, rule }
        }
    }
}

/// Insert `x` into the sorted `v` (its capacity is reserved for the cycle's pushes).
pub(crate) fn insert_sorted(v: &mut Vec<f64>, x: f64) {
    let i = v.partition_point(|&y| y < x);
    v.insert(i, x);
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The default configuration for a part of `mass_kg` (OD 150 mm) on the thesis prototype.
    pub fn config(mass_kg: f64) -> CycleConfig {
        let station = ringcenter_presets::load_station("thesis-prototype").unwrap();
        let text = format!("mass_kg = {mass_kg}\nouter_diameter_mm = 150\nmu_static = 0.15\n");
        let part = ringcenter_presets::PartPreset::parse(&text, "test").unwrap();
        CycleConfig::new(&station, &part)
    }

    /// A model at `offset` (direction 0.4 rad) over `turns` revolutions of 360 points each.
    pub fn model(offset: f64, turns: f64) -> Estimate {
        let points = (360.0 * turns).round() as usize;
        let span = std::f64::consts::TAU * turns * (points as f64 - 1.0) / points as f64;
        Estimate { offset, direction: 0.4, radius: 0.075, offset_std: 0.05e-6, direction_std: 0.01, residual_rms: 0.1e-6, points, span }
    }

    /// A full-revolution model at `offset` in `direction`.
    pub fn at(offset: f64, direction: f64) -> Estimate {
        Estimate { direction, ..model(offset, 1.0) }
    }

    #[test]
    fn rule_names_are_unique_snake_case() {
        let all = [
            Rule::CentredWithinTolerance,
            Rule::WaitFullRevolutionToConfirm,
            Rule::WaitSecondRevolutionUncertain,
            Rule::NotDecidableUncertaintyTooLarge,
            Rule::WaitSecondRevolutionAmbiguous,
            Rule::WaitFullTurnBeforeSmallPush,
            Rule::WaitCorrectedArcBeforeSmallPush,
            Rule::WaitFullTurnBeforeQuantum,
            Rule::WaitFirstTurnLearnsForm,
            Rule::WaitPreciseModelBeforeQuantum,
            Rule::WaitSpindleSettling,
            Rule::SpindleSlowerForSecondLook,
            Rule::SpindleFasterAsOffsetFalls,
            Rule::PushTowardCentre,
            Rule::PushDetourBelowSmallestMove,
            Rule::PushQuantumOblique,
            Rule::PushQuantumStraight,
            Rule::ReplanKeepsQuantumPlan,
            Rule::FaultPartRunsAway,
            Rule::FaultThrownAcrossThreeTimes,
            Rule::FaultModelJumpedWithoutPush,
            Rule::FaultOffsetBeyondRadius,
            Rule::FaultTooManyPushes,
        ];
        let mut names: Vec<&str> = all.iter().map(|r| r.name()).collect();
        assert!(names.iter().all(|n| n.chars().all(|c| c.is_ascii_lowercase() || c == '_')));
        names.sort();
        names.dedup();
        assert_eq!(names.len(), all.len());
        assert_eq!(serde_json::to_string(&Rule::PushQuantumOblique).unwrap(), "\"push_quantum_oblique\"");
    }
}
