//! What a push did, judged on the first valid model after it, and what it teaches: its
//! angular error, whether the part runs away from the pushes, the heavy part's quantum and
//! aim, and the smallest breakaway move.

use super::{insert_sorted, Memory, Rule};
use crate::config::CycleConfig;
use crate::events::Fault;
use ringcenter_core::geometry::Estimate;

/// A push being judged: the model it was planned from, the move it asked for (m), and its kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Judged {
    pub number: usize,
    pub before: Estimate,
    pub asked: f64,
    pub quantum: bool,
    /// The planned move's angle from straight at the axis, rad (oblique quantum pushes).
    pub beta: f64,
    /// The largest contact force the push showed, N (sampled at the servo rate).
    pub peak_force: f64,
}

/// Angle between the part's measured move and the planned one, rad: toward the axis, turned
/// by beta for an oblique quantum push (the part is pushed when the table is at phi + beta,
/// along -(phi + beta)).
pub fn angular_error(before: &Estimate, after: &Estimate, beta: f64) -> f64 {
    let mv = [after.cx() - before.cx(), after.cy() - before.cy()];
    let (sb, cb) = beta.sin_cos();
    let planned = [-(before.cx() * cb - before.cy() * sb), -(before.cx() * sb + before.cy() * cb)];
    let cross = planned[0] * mv[1] - planned[1] * mv[0];
    let dot = planned[0] * mv[0] + planned[1] * mv[1];
    cross.atan2(dot)
}

/// The distance the part moved between the two models, m.
pub fn moved(before: &Estimate, after: &Estimate) -> f64 {
    (after.cx() - before.cx()).hypot(after.cy() - before.cy())
}

/// A part its friction cannot stop against the probe's force either runs further off than it
/// was, or, pushed again and again, lands the same millimetres past the centre whatever the
/// push asked. Both signs are only credible where the probe can drive the part at all: its
/// nominal kinetic friction within a factor two of the probe's force at the pusher face (and
/// the probe not lifted for the push). A part the probe cannot drive that one push left further
/// off (planned on a friction far above its own: a 53 kg ring at mu_s 0.10, the planner's 0.15,
/// was thrown from 10.0 to 11.3 mm) is the live friction estimate's to correct; the second such
/// push in a row faults. Counts the crossings and growths in `memory`.
pub fn runs_away(cfg: &CycleConfig, memory: &mut Memory, push: &Judged, e: &Estimate) -> Option<(Fault, Rule)> {
    let before = &push.before;
    let probe = cfg.reaction.bias_force;
    let mg = cfg.part_mass * ringcenter_core::planning::G;
    let probe_can_drive = cfg.mu_kinetic * mg < 2.0 * probe;
    let across = e.cx() * before.cx() + e.cy() * before.cy() < 0.0 && e.offset > cfg.runaway_growth;
    memory.thrown_across = if across && probe_can_drive { memory.thrown_across + 1 } else { 0 };
    let grew = e.offset > before.offset + cfg.runaway_growth;
    memory.grown = if grew { memory.grown + 1 } else { 0 };
    let runs = grew && (probe_can_drive || memory.grown >= 2);
    if !runs && memory.thrown_across < 3 {
        return None;
    }
    let probe_hint = if probe_can_drive {
        format!(", or too low to stop it against the probe's {probe:.2} N at the pusher face (that needs mu_k above {:.3})", probe / mg)
    } else {
        String::new()
    };
    let detail = format!(
        "push {} found the part {:.3} mm off centre and left it {:.3} mm off{}: it slides on far beyond the plan; its \
         friction may be far below the planner's mu_s {:.3}{}{probe_hint}{}",
        push.number,
        before.offset * 1e3,
        e.offset * 1e3,
        // It fires on the third crossing or the second growth in a row, so the counts are those.
        if memory.thrown_across >= 3 {
            ", the 3rd push in a row to throw it across the centre"
        } else if memory.grown >= 2 {
            ", the 2nd push in a row to leave it further off"
        } else {
            ""
        },
        cfg.mu_static,
        if cfg.friction_estimation { "" } else { " (live friction estimation, off here, learns it from the pushes)" },
        if cfg.compensation { "" } else { "; free-slide compensation is off" }
    );
    let rule = if memory.thrown_across >= 3 { Rule::FaultThrownAcrossThreeTimes } else { Rule::FaultPartRunsAway };
    Some((Fault::PartRunsAway { detail }, rule))
}

/// What the move teaches. A quantum push that broke the part loose measures its breakaway force
/// (pushed this slowly, the force peaks at F_s); one that moved it by something like a quantum
/// measures the quantum; one that did not break it
/// loose (presliding only), one that stopped short of a quantum and one that moved it twice
/// move the travel (`endgame::quantum_travel`). A plain push asked for less than the smallest
/// move believed that broke the part loose and threw it further than asked by more than the
/// tolerance, and further than that belief, shows the smallest move (learnt up, never down).
pub fn learn(cfg: &CycleConfig, memory: &mut Memory, push: &Judged, moved: f64) {
    if let (true, Some(q)) = (push.quantum, super::endgame::quantum(cfg, memory)) {
        if moved < QUANTUM_NONE * q {
            // Presliding only: the travel fell short of the breakaway.
            if memory.breakaway_forces.is_empty() {
                memory.quantum_travel_factor *= QUANTUM_TRAVEL_UP;
            } else {
                memory.quantum_travel_shift += QUANTUM_SHIFT_UP;
            }
            return;
        }
        // It broke the part loose: pushed this slowly, its force peaked at the breakaway F_s.
        insert_sorted(&mut memory.breakaway_forces, push.peak_force);
        if moved >= QUANTUM_MANY * q {
            memory.quantum_travel_shift -= QUANTUM_SHIFT_DOWN;
        } else {
            // One quantum, or less when the travel ended on the plateau's steep foot, where the
            // move climbs from the breakaway to the quantum: the quantum is the largest single
            // move seen (those on the plateau agree within a few percent; the foot's are
            // smaller; the model's guess runs 10-15 % short), and a move short of it asks for
            // more travel and measures nothing.
            let largest = memory.quantum_seen.last().copied().unwrap_or(0.0).max(q);
            if moved < QUANTUM_PARTIAL * largest {
                // Two short moves in a row that agree, the second after more travel, are on the
                // plateau: they are the quantum, and the sighting they fall short of was judged
                // long (on the foot the move climbs with the travel). Without this the bar's
                // first sighting, judged 24.1 um for a true 21.4 (`batch --seed 7000
                // --start-parked` cycle 888), made every true quantum look short, the travel
                // grew, and moves of 1.2-1.6 quanta were taken for quanta, until the timeout.
                if let Some(prev) = memory.quantum_short.filter(|&p| (p - moved).abs() <= QUANTUM_AGREE * p.max(moved)) {
                    let plateau = prev.max(moved);
                    memory.quantum_seen.retain(|&s| s * QUANTUM_PARTIAL <= plateau);
                    insert_sorted(&mut memory.quantum_seen, prev);
                    insert_sorted(&mut memory.quantum_seen, moved);
                    // The first short move's extra travel was asked for a move the plateau
                    // already gave.
                    memory.quantum_travel_shift -= QUANTUM_SHIFT_UP;
                    memory.quantum_short = None;
                } else {
                    memory.quantum_short = Some(moved);
                    memory.quantum_travel_shift += QUANTUM_SHIFT_UP;
                }
                return;
            }
            insert_sorted(&mut memory.quantum_seen, moved);
        }
        memory.quantum_short = None;
    }
    if let (false, Some(m)) = (push.quantum, memory.min_move) {
        // Only a push asked for less than the smallest move is evidence of it: one asked for
        // more that went further is the push's own error, which grows with its size. Learning
        // from those (asked up to 1.5 m, as before) fed the detour, which is 1.5 m: the push
        // back from the detour overshot by some micrometres, the smallest move grew, the
        // detour with it, and a 5.2 kg sweep part at mu_s 0.22 (`range_sweep` part 2269) swung
        // from 4 to 112 um and back until the timeout (docs/cycle.md).
        if push.asked < m && moved > push.asked + cfg.tolerance && moved > m {
            memory.min_move = Some(0.5 * (m + moved));
        }
    }
}

/// Count a push to the centre that stalled: it pressed without breaking the part loose, so
/// the offset fell by less than a quarter and the part moved less than half of it (a
/// model's direction on a few micrometres is good to tens of degrees, so the move alone is no
/// measure of so small a push; the half keeps a push that threw the part across to as far
/// off from counting).
pub fn count_stall(memory: &mut Memory, push: &Judged, after: &Estimate, moved: f64) {
    if push.quantum {
        return;
    }
    let d = push.before.offset;
    memory.stalled = if after.offset > 0.75 * d && moved < 0.5 * d { memory.stalled + 1 } else { 0 };
}

/// The least running offset a push to the centre from offset `d` is planned with, m. The
/// running offset (thesis ch. 6) shortens pushes that the earlier ones showed sliding on, but by
/// at most half the offset, so that a push still reaches the part; after a push that stalled
/// it may not shorten at all, and every further stall in a row asks half the offset more. A
/// running offset learnt on long pushes at low friction is far too short for the last
/// micrometres: a 1.45 kg sweep part at mu_s 0.10 (`range_sweep` part 2079) carried -142 um
/// into its pushes from 2.6 um, each asked half the offset, pressed 1.8 um without breaking the
/// part loose (0.3 um moves), and the same push repeated 23 times to the timeout. Lengthening
/// after stalls is learning from the pushes: with the adaptation off it is off too.
pub fn least_running_offset(cfg: &CycleConfig, memory: &Memory, d: f64) -> f64 {
    match memory.stalled {
        n if n == 0 || !cfg.adaptation => -0.5 * d,
        n => 0.5 * (n - 1) as f64 * d,
    }
}

/// A quantum push's move below the first share of the quantum broke nothing loose; below the
/// second share of the largest move seen it stopped short (the plateau's foot, where the move
/// climbs from the breakaway to the quantum over about a fifth of a quantum of travel, against
/// the plateau's scatter of a few percent); at or above the third it was two quanta. The
/// plateau is about two thirds of a quantum wide: a fifth of a quantum up or a third down
/// brings the travel back onto it in a push or two.
const QUANTUM_NONE: f64 = 0.3;
const QUANTUM_PARTIAL: f64 = 0.9;
const QUANTUM_MANY: f64 = 1.6;
/// Two moves within this share of each other are the same move (the plateau's scatter and a
/// half-turn model's error on the move are a few percent each).
const QUANTUM_AGREE: f64 = 0.1;
const QUANTUM_TRAVEL_UP: f64 = 1.3;
const QUANTUM_SHIFT_UP: f64 = 0.2;
const QUANTUM_SHIFT_DOWN: f64 = 0.3;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::tests::{at, config};

    fn push(before: Estimate, quantum: bool) -> Judged {
        Judged { number: 1, before, asked: before.offset, quantum, beta: 0.0, peak_force: 30.0 }
    }

    #[test]
    fn a_move_straight_to_the_axis_has_no_angular_error() {
        let before = at(1e-3, 0.3);
        assert!(angular_error(&before, &at(0.1e-3, 0.3), 0.0).abs() < 1e-12);
        // Pushed toward the axis but landing 0.1 mm to the side, a quarter turn counter-clockwise
        // of the start: the move (-1, 0.1) mm against the planned (-1, 0) in the start's frame.
        let after = Estimate { offset: 0.1e-3, direction: 0.3 + std::f64::consts::FRAC_PI_2, ..before };
        assert!((angular_error(&before, &after, 0.0) - (-0.1f64).atan2(1.0)).abs() < 1e-12);
    }

    #[test]
    fn a_part_that_grows_its_offset_runs_away() {
        // The probe can drive it (no lift-off): at once.
        let mut cfg = config(0.77);
        cfg.lift_probe = false;
        cfg.reaction.bias_force = cfg.probe_force_at_face;
        let mut memory = Memory::new(&cfg);
        let p = push(at(5e-3, 0.0), false);
        assert!(runs_away(&cfg, &mut memory, &p, &at(5.5e-3, 0.1)).is_none());
        let (_, rule) = runs_away(&cfg, &mut memory, &p, &at(6.5e-3, 0.1)).unwrap();
        assert_eq!(rule, Rule::FaultPartRunsAway);
        // It cannot (a heavy part): on the second push in a row that leaves it further off.
        let heavy = config(18.9);
        let mut memory = Memory::new(&heavy);
        assert!(runs_away(&heavy, &mut memory, &p, &at(6.5e-3, 0.1)).is_none());
        assert!(runs_away(&heavy, &mut memory, &p, &at(4.0e-3, 0.1)).is_none());
        assert!(runs_away(&heavy, &mut memory, &p, &at(6.5e-3, 0.1)).is_none());
        let (f, _) = runs_away(&heavy, &mut memory, &p, &at(6.5e-3, 0.1)).unwrap();
        assert!(matches!(f, Fault::PartRunsAway { detail } if detail.contains("2nd push in a row")));
    }

    #[test]
    fn a_light_part_thrown_across_three_times_runs_away() {
        // On a station without a probe lift-off, whose plunger presses on the sliding part.
        let mut cfg = config(0.77);
        cfg.lift_probe = false;
        cfg.reaction.bias_force = cfg.probe_force_at_face;
        let mut memory = Memory::new(&cfg);
        let p = push(at(5e-3, 0.0), false);
        let across = at(4e-3, std::f64::consts::PI);
        assert!(runs_away(&cfg, &mut memory, &p, &across).is_none());
        assert!(runs_away(&cfg, &mut memory, &p, &across).is_none());
        assert_eq!(runs_away(&cfg, &mut memory, &p, &across).map(|f| f.1), Some(Rule::FaultThrownAcrossThreeTimes));
        // With the probe lifted, or a heavy part whose nominal friction is far beyond the
        // probe's force, crossings are not counted.
        let lifted = config(0.77);
        let mut memory = Memory::new(&lifted);
        for _ in 0..5 {
            assert!(runs_away(&lifted, &mut memory, &p, &across).is_none());
        }
        let heavy = config(18.9);
        let mut memory = Memory::new(&heavy);
        for _ in 0..5 {
            assert!(runs_away(&heavy, &mut memory, &p, &across).is_none());
        }
    }

    #[test]
    fn the_quantum_is_the_largest_single_move_then_the_second_largest() {
        let cfg = config(18.9);
        let mut memory = Memory::new(&cfg);
        let quantum = |m: &Memory| crate::policy::endgame::quantum(&cfg, m);
        let q0 = quantum(&memory).unwrap();
        let p = push(at(1.5 * q0, 0.0), true);
        // The model's guess runs short: the first sighting replaces it (the push's 30 N peak
        // is taken as the breakaway force, which scales the guess no more: it is seen).
        learn(&cfg, &mut memory, &p, 1.1 * q0);
        assert_eq!(quantum(&memory), Some(1.1 * q0));
        // A shorter one stopped on the plateau's foot and asks for more travel; one within a
        // few percent joins the sightings, and from two on the quantum is the second largest.
        learn(&cfg, &mut memory, &p, 0.8 * q0);
        assert_eq!((quantum(&memory), memory.quantum_travel_shift), (Some(1.1 * q0), QUANTUM_SHIFT_UP));
        learn(&cfg, &mut memory, &p, 1.05 * q0);
        assert_eq!(quantum(&memory), Some(1.05 * q0));
        assert_eq!(memory.quantum_seen.len(), 2);
        // One move judged 20 % long (not two quanta) does not set the quantum.
        learn(&cfg, &mut memory, &p, 1.3 * q0);
        assert_eq!(quantum(&memory), Some(1.1 * q0));
    }

    #[test]
    fn a_push_that_stalled_is_not_shortened_and_further_stalls_lengthen_the_next() {
        let cfg = config(1.45);
        let mut memory = Memory::new(&cfg);
        let d = 2.6e-6;
        let p = push(at(d, 0.3), false);
        // Before any stall the running offset may shorten a push by half its offset.
        assert_eq!(least_running_offset(&cfg, &memory, d), -0.5 * d);
        // The part stayed where it was: a stall, and the next push asks the whole offset.
        let after = at(2.5e-6, 0.5);
        count_stall(&mut memory, &p, &after, moved(&p.before, &after));
        assert_eq!((memory.stalled, least_running_offset(&cfg, &memory, d)), (1, 0.0));
        count_stall(&mut memory, &p, &after, moved(&p.before, &after));
        assert_eq!(least_running_offset(&cfg, &memory, d), 0.5 * d);
        // A push that moved the part (here across the centre, to as far off) is no stall.
        let across = at(2.5e-6, 0.3 + std::f64::consts::PI);
        count_stall(&mut memory, &p, &across, moved(&p.before, &across));
        assert_eq!(memory.stalled, 0);
        // Quantum pushes are judged by their own rules: one that stalled is not counted.
        count_stall(&mut memory, &p, &after, moved(&p.before, &after));
        count_stall(&mut memory, &push(at(d, 0.3), true), &after, 0.0);
        assert_eq!(memory.stalled, 1);
    }

    #[test]
    fn only_a_push_asked_below_the_smallest_move_teaches_it() {
        let cfg = config(5.2);
        let mut memory = Memory::new(&cfg);
        let m = memory.min_move.expect("a 5.2 kg part's breakaway jump exceeds the tolerance");
        // Asked for more than the smallest move and thrown further: the push's error, not the
        // smallest move.
        let long = push(at(1.2 * m, 0.3), false);
        learn(&cfg, &mut memory, &long, 1.2 * m + 3.0 * cfg.tolerance);
        assert_eq!(memory.min_move, Some(m));
        // Asked for less and thrown beyond it: the part cannot move less; the belief moves up
        // halfway to what it showed.
        let short = push(at(0.8 * m, 0.3), false);
        let jump = 0.8 * m + 2.0 * cfg.tolerance;
        learn(&cfg, &mut memory, &short, jump);
        assert_eq!(memory.min_move, Some(0.5 * (m + jump)));
    }

    #[test]
    fn two_short_moves_that_agree_are_the_quantum_and_replace_a_long_sighting() {
        let cfg = config(18.9);
        let mut memory = Memory::new(&cfg);
        let quantum = |m: &Memory| crate::policy::endgame::quantum(&cfg, m);
        let q0 = quantum(&memory).unwrap();
        let p = push(at(1.5 * q0, 0.0), true);
        // The first sighting judged 15 % long; the true quanta then look short.
        learn(&cfg, &mut memory, &p, 1.15 * q0);
        learn(&cfg, &mut memory, &p, 0.97 * q0);
        assert_eq!((memory.quantum_seen.len(), memory.quantum_travel_shift), (1, QUANTUM_SHIFT_UP));
        // The next, after more travel, moves the same: the plateau. The long sighting goes, the
        // two short ones are the quantum, and the travel is back where it was.
        learn(&cfg, &mut memory, &p, 1.0 * q0);
        assert_eq!(memory.quantum_seen, vec![0.97 * q0, 1.0 * q0]);
        assert_eq!(quantum(&memory), Some(0.97 * q0));
        assert!(memory.quantum_travel_shift.abs() < 1e-12);
        // On the foot the move climbs with the travel: short moves that differ teach nothing
        // of the quantum and each asks for more travel.
        let mut memory = Memory::new(&cfg);
        learn(&cfg, &mut memory, &p, 1.0 * q0);
        learn(&cfg, &mut memory, &p, 0.5 * q0);
        learn(&cfg, &mut memory, &p, 0.8 * q0);
        assert_eq!(memory.quantum_seen, vec![1.0 * q0]);
        assert!((memory.quantum_travel_shift - 2.0 * QUANTUM_SHIFT_UP).abs() < 1e-12);
    }

    #[test]
    fn a_quantum_push_that_missed_the_plateau_moves_the_travel() {
        let cfg = config(18.9);
        let mut memory = Memory::new(&cfg);
        let q0 = crate::policy::endgame::quantum(&cfg, &memory).unwrap();
        let p = push(at(1.5 * q0, 0.0), true);
        // Presliding only: no breakaway, more travel; nothing learnt of the quantum.
        learn(&cfg, &mut memory, &p, 0.1 * q0);
        assert_eq!(memory.quantum_travel_factor, QUANTUM_TRAVEL_UP);
        assert!(memory.quantum_seen.is_empty());
        // Broken loose: the peak force is the breakaway, and the travel follows it.
        let q = crate::policy::endgame::quantum(&cfg, &memory).unwrap();
        learn(&cfg, &mut memory, &p, 0.5 * q);
        assert_eq!(memory.breakaway_forces, vec![30.0]);
        assert_eq!(memory.quantum_travel_shift, QUANTUM_SHIFT_UP);
        let travel = crate::policy::endgame::quantum_travel(&cfg, &memory);
        let qp = cfg.quantum.unwrap();
        let q = crate::policy::endgame::quantum(&cfg, &memory).unwrap();
        assert!((travel - (30.0 / qp.contact_stiffness + (qp.past_breakaway + QUANTUM_SHIFT_UP) * q)).abs() < 1e-15);
        // Two quanta: less travel.
        learn(&cfg, &mut memory, &p, 2.0 * q);
        assert!((memory.quantum_travel_shift - (QUANTUM_SHIFT_UP - QUANTUM_SHIFT_DOWN)).abs() < 1e-12);
        assert!(memory.quantum_seen.is_empty());
    }
}
