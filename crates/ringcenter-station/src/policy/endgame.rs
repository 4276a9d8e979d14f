//! How the last pushes of a heavy part are aimed (docs/cycle.md, "Part 4: the physics that
//! shapes its endgame"): a part that moves by breakaway quanta cannot be pushed by less than
//! one, so below two quanta it gets one quantum push aimed off the centre to land a quantum
//! from it, then one straight at it; an offset below the smallest breakaway move of a part
//! configured without quanta is overshot on purpose.

use super::{Memory, Rule};
use crate::config::CycleConfig;
use ringcenter_core::geometry::Estimate;

/// The quantum push's aim, rad off the centre direction, and its rule; None above two quanta.
/// Aimed beta off the centre the part lands one quantum from it (d^2 + q^2 - 2 d q cos beta =
/// q^2); straight at it when the offset is a quantum to within half the tolerance, for a
/// straight quantum lands |d - q| from the centre. (With a tenth of the quantum, as the 18.9 kg
/// part's endgame had it when its estimates were off by 0.4 um, the 70 kg ring's 90 um quanta
/// landed 5 um off.) A quantum push is made on a standing table (`CycleConfig::still_table_below`
/// spans the fine regime), so its direction is the encoder's angle and the aim is not corrected
/// by the turns measured on earlier pushes: that correction (their median) was model noise,
/// about 1 deg on the rough bar, up to 5.6 deg on one oblique push, and aimed the next
/// straight quantum past the centre: the bar's straight quanta landed 1.8-3.1 um off and 13 of
/// 1000 cycles timed out; without it none (docs/cycle.md).
pub fn quantum_aim(cfg: &CycleConfig, memory: &Memory, e: &Estimate) -> Option<(f64, Rule)> {
    let q = quantum(cfg, memory)?;
    if e.offset >= 2.0 * q - cfg.tolerance {
        return None;
    }
    let straight = (e.offset - q).abs() < STRAIGHT_WITHIN * cfg.tolerance;
    let beta = if straight { 0.0 } else { (e.offset / (2.0 * q)).clamp(-1.0, 1.0).acos() };
    let rule = if straight { Rule::PushQuantumStraight } else { Rule::PushQuantumOblique };
    Some((beta, rule))
}

/// A quantum push goes straight at the centre from within this share of the tolerance of one
/// quantum.
const STRAIGHT_WITHIN: f64 = 0.5;

/// The quantum push's travel past first contact, m: the breakaway compression F_s / k, then
/// `QuantumPush::past_breakaway` quanta further (the plateau's middle), F_s and the quantum as
/// measured (before the first breakaway, the nominal design's travel), moved by what the pushes
/// showed (`Memory::quantum_travel_factor` while nothing broke loose, `quantum_travel_shift`
/// after a partial or a double move). The true friction moves the plateau by up to two thirds
/// either way on the design range (a 22 kg ring's: 35-50 um of travel at mu_s 0.10, 60-95 um at
/// 0.24, for quanta of 35 and 51 um), so it is found from the pushes. (The live friction
/// estimate of the long pushes is too rough for it: it read mu_s 0.12-0.41 on the 70 kg ring
/// for a true 0.15, and every quantum push then moved it twice.)
pub fn quantum_travel(cfg: &CycleConfig, memory: &Memory) -> f64 {
    let (Some(q), Some(quantum)) = (cfg.quantum, quantum(cfg, memory)) else { return 0.0 };
    match breakaway_force(memory) {
        Some(f) => f / q.contact_stiffness + (q.past_breakaway + memory.quantum_travel_shift) * quantum,
        None => q.travel * memory.quantum_travel_factor,
    }
}

/// The quantum the endgame plans with, m: the largest single move of the quantum pushes once
/// one has been seen (those on the plateau agree within a few percent, those on its foot are
/// smaller), and from two on the second largest, so that one misjudged move does not set it
/// (the 70 kg ring, cycle 709 of `batch --seed 1000 --start-parked`: one push judged at 97.4 um
/// among ten of 89.3-90.4, truly all 89.8; planned with 97.4, every oblique push from d landed
/// sqrt(d^2 + m^2 - m d^2 / q) off, which is d again at d = sqrt(m q) = 93.5 um, until the
/// timeout); before that the planner model's guess, grown with the square root of the measured
/// breakaway force over the nominal (the carriage's compliance takes a share of the jump: on
/// the twin the quantum grows by 1.5-1.7 for 2.4 times the friction); None without quanta.
pub fn quantum(cfg: &CycleConfig, memory: &Memory) -> Option<f64> {
    let q = cfg.quantum?;
    let n = memory.quantum_seen.len();
    if n > 0 {
        return Some(memory.quantum_seen[n.saturating_sub(2)]);
    }
    let nominal = cfg.mu_static * cfg.part_mass * ringcenter_core::planning::G;
    Some(q.initial * breakaway_force(memory).map_or(1.0, |f| (f / nominal).sqrt()))
}

/// The breakaway force the quantum pushes measured, N: the median of their peaks. A slow push's
/// force rises at k v (0.6 N per ms at 30 mm/min) and peaks at F_s, so the servo-rate sample
/// of the peak is within a few newtons of it.
pub fn breakaway_force(memory: &Memory) -> Option<f64> {
    let n = memory.breakaway_forces.len();
    (n > 0).then(|| memory.breakaway_forces[n / 2])
}

/// The deliberate overshoot of a plain push, m: an offset below the smallest move (by more
/// than the tolerance) cannot be pushed to the centre, so overshoot it to where a push of
/// reachable size lands.
pub fn detour(cfg: &CycleConfig, memory: &Memory, e: &Estimate) -> f64 {
    match memory.min_move {
        Some(m) if e.offset < m - 0.8 * cfg.tolerance => cfg.detour_factor * m,
        _ => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::tests::{config, model};

    #[test]
    fn below_two_quanta_a_quantum_push_lands_one_quantum_from_the_centre() {
        let cfg = config(18.9);
        let memory = Memory::new(&cfg);
        let q = quantum(&cfg, &memory).unwrap();
        assert!(quantum_aim(&cfg, &memory, &model(2.0 * q, 1.0)).is_none());
        let d = 1.5 * q;
        let (beta, rule) = quantum_aim(&cfg, &memory, &model(d, 1.0)).unwrap();
        assert_eq!(rule, Rule::PushQuantumOblique);
        // The landing point d - q (cos beta, sin beta) is a quantum from the axis.
        let landing = (d - q * beta.cos()).hypot(q * beta.sin());
        assert!((landing - q).abs() < 1e-12, "{landing} vs {q}");
        assert_eq!(quantum_aim(&cfg, &memory, &model(q, 1.0)), Some((0.0, Rule::PushQuantumStraight)));
    }

    #[test]
    fn light_parts_have_no_quantum_and_no_detour() {
        let cfg = config(0.77);
        let memory = Memory::new(&cfg);
        assert!(quantum_aim(&cfg, &memory, &model(10e-6, 1.0)).is_none());
        assert_eq!(detour(&cfg, &memory, &model(3e-6, 1.0)), 0.0);
    }
}
