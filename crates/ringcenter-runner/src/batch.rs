//! Monte Carlo batches: seeded cycles per part in parallel, summarised like thesis Table 5.4.

use crate::run::{random_offset, run_cycle, RunOutcome, RunSpec};
use ringcenter_presets::{PartPreset, StationPreset};
use ringcenter_station::executor::Pacing;
use ringcenter_station::policy::verdict::Evaluation;
use ringcenter_station::CycleConfig;
use serde::Serialize;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// A batch over one or more parts.
#[derive(Debug, Clone)]
pub struct BatchSpec {
    pub station: StationPreset,
    /// Each part with the cycle configuration to use for it.
    pub parts: Vec<(PartPreset, CycleConfig)>,
    pub cycles: usize,
    pub seed: u64,
    /// Offsets are drawn uniformly from [min, max], m, with a uniform direction.
    pub offset_min: f64,
    pub offset_max: f64,
    /// Every cycle starts with the slide parked where the previous part's retract leaves it
    /// ([`crate::run::parked`]), as in production; false: from the station's home, as the
    /// first part after start-up.
    pub start_parked: bool,
}

/// Statistics of a time distribution, s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TimeStats {
    pub mean: f64,
    pub median: f64,
    pub p95: f64,
    pub max: f64,
}

impl TimeStats {
    pub fn of(values: &[f64]) -> TimeStats {
        if values.is_empty() {
            return TimeStats { mean: 0.0, median: 0.0, p95: 0.0, max: 0.0 };
        }
        let mut v = values.to_vec();
        v.sort_by(|a, b| a.total_cmp(b));
        let q = |p: f64| {
            let x = p * (v.len() - 1) as f64;
            let (i, f) = (x.floor() as usize, x - x.floor());
            if i + 1 < v.len() {
                v[i] * (1.0 - f) + v[i + 1] * f
            } else {
                v[i]
            }
        };
        TimeStats { mean: v.iter().sum::<f64>() / v.len() as f64, median: q(0.5), p95: q(0.95), max: v[v.len() - 1] }
    }
}

/// How many cycles ended with each result evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct Verdicts {
    pub ok: usize,
    pub not_ok: usize,
    pub not_decidable: usize,
}

/// One part's row of the table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PartStats {
    pub part: String,
    pub cycles: usize,
    /// Cycles that ended `ok` with the true final offset within the tolerance.
    pub centered: usize,
    pub success_rate: f64,
    pub verdicts: Verdicts,
    /// Cycles the station passed as `ok` whose true final offset (the twin's truth, which the
    /// controller never sees) is outside the tolerance: the worst outcome a station has.
    pub false_accepts: usize,
    pub cycle_time_s: TimeStats,
    pub pushes_mean: f64,
    pub overshoots_per_cycle: f64,
    /// Mean absolute angular error of pushes, deg, below 1 mm offset and overall (true moves).
    pub angular_error_below_1mm_deg: f64,
    pub angular_error_deg: f64,
    pub final_offset_true_um: TimeStats,
    pub faults: BTreeMap<String, usize>,
    pub wall_time_s: f64,
}

/// The seed of cycle `k` of `part` (its preset name) in a batch seeded `seed`: the same
/// whatever other parts the batch holds and in whatever order, so a part's figures reproduce
/// alone. The name enters through FNV-1a, which is stable across platforms and Rust versions
/// (std's hasher is not).
pub fn cycle_seed(seed: u64, part: &str, k: usize) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in part.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    (seed.wrapping_mul(1_000_003) ^ h).wrapping_add(k as u64)
}

/// Cycle `k` of `part` in a batch seeded `seed`, as the batch runs it: its seed
/// ([`cycle_seed`]), an offset drawn from `offsets` (min, max; m) in a uniform direction, from
/// the station's home or parked ([`crate::run::parked`]).
pub fn cycle_spec(station: &StationPreset, part: &PartPreset, config: &CycleConfig, seed: u64, k: usize, offsets: (f64, f64), start_parked: bool) -> RunSpec {
    let seed = cycle_seed(seed, &part.name, k);
    let (offset, direction) = random_offset(seed, offsets.0, offsets.1);
    RunSpec {
        station: if start_parked { crate::run::parked(station, part, config) } else { station.clone() },
        part: part.clone(),
        true_part: None,
        config: config.clone(),
        seed,
        offset,
        direction,
        pacing: Pacing::default(),
        injections: Vec::new(),
    }
}

/// The seed of a cycle of the batches before seeds followed part names (row `part_index` of
/// the batch's `--part` list): regression tests keep the cycles they were found on.
pub fn legacy_cycle_seed(seed: u64, part_index: usize, k: usize) -> u64 {
    seed.wrapping_mul(1_000_003).wrapping_add((part_index as u64) << 32).wrapping_add(k as u64)
}

/// One cycle of a batch, as a per-cycle table or the batch report needs it (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct CycleRecord {
    /// The cycle's seed and initial offset (m) and direction (rad, table frame): `ringcenter
    /// run --seed --offset-mm --direction-deg` runs the same cycle again.
    pub seed: u64,
    pub offset: f64,
    pub direction: f64,
    /// The cycle's verdict, and whether it decided it was centred (verdict `ok`).
    pub verdict: Evaluation,
    pub centered: bool,
    /// ... and the truth agrees (true final offset within the tolerance): what
    /// `PartStats::centered` counts.
    pub centered_within_tolerance: bool,
    /// The fault's short name, if one stopped the cycle.
    pub fault: Option<String>,
    pub cycle_time: f64,
    pub pushes: usize,
    pub overshoots: usize,
    pub final_offset_true: f64,
    pub final_offset_estimated: Option<f64>,
}

impl CycleRecord {
    pub fn of(run: &RunSpec, out: &RunOutcome) -> CycleRecord {
        CycleRecord {
            seed: run.seed,
            offset: run.offset,
            direction: run.direction,
            verdict: out.result.verdict,
            centered: out.result.centered,
            centered_within_tolerance: centred_within_tolerance(&run.config, out),
            fault: out.result.fault.as_ref().map(|f| f.name().to_string()),
            cycle_time: out.result.cycle_time,
            pushes: out.result.pushes,
            overshoots: out.overshoots(),
            final_offset_true: out.final_offset_true(),
            final_offset_estimated: out.result.final_offset_estimated,
        }
    }
}

/// One part's statistics and its cycles, in batch order.
#[derive(Debug, Clone, PartialEq)]
pub struct PartBatch {
    pub stats: PartStats,
    pub cycles: Vec<CycleRecord>,
}

/// The cycle ended centred and the truth agrees.
fn centred_within_tolerance(config: &CycleConfig, o: &RunOutcome) -> bool {
    o.result.centered && o.final_offset_true() <= config.tolerance
}

/// Run the batch; `progress` is called once per finished cycle (from worker threads).
pub fn run_batch(spec: &BatchSpec, progress: &(dyn Fn() + Sync)) -> Result<Vec<PartStats>, String> {
    Ok(run_batch_cycles(spec, progress)?.into_iter().map(|p| p.stats).collect())
}

/// [`run_batch`] with every cycle's record beside each part's statistics.
pub fn run_batch_cycles(spec: &BatchSpec, progress: &(dyn Fn() + Sync)) -> Result<Vec<PartBatch>, String> {
    run_batch_cycles_keeping(spec, progress, &|_, _| Ok(()))
}

/// [`run_batch_cycles`], handing each finished cycle to `keep` on the worker thread that ran it
/// (`batch --db` records it there, one transaction per cycle); an error from `keep` stops the
/// batch.
pub fn run_batch_cycles_keeping(
    spec: &BatchSpec,
    progress: &(dyn Fn() + Sync),
    keep: &(dyn Fn(&RunSpec, &RunOutcome) -> Result<(), String> + Sync),
) -> Result<Vec<PartBatch>, String> {
    // One flat queue over every part's cycles, so no thread waits at the end of one part for
    // another's last cycle, and the cycles likely to take longest first (the heaviest parts,
    // the largest offsets), so the batch does not end on one long cycle. Every cycle's seed
    // depends only on its part and index, so the order changes no result; the records are put
    // back in batch order.
    let mut jobs: Vec<(usize, usize, RunSpec)> = Vec::with_capacity(spec.parts.len() * spec.cycles);
    for (i, (part, config)) in spec.parts.iter().enumerate() {
        for k in 0..spec.cycles {
            jobs.push((i, k, cycle_spec(&spec.station, part, config, spec.seed, k, (spec.offset_min, spec.offset_max), spec.start_parked)));
        }
    }
    jobs.sort_by(|a, b| b.2.part.mass_kg.total_cmp(&a.2.part.mass_kg).then(b.2.offset.total_cmp(&a.2.offset)));
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let done: Mutex<Vec<(usize, usize, Result<(CycleRecord, RunOutcome), String>)>> = Mutex::new(Vec::with_capacity(jobs.len()));
    rayon::scope(|s| {
        for _ in 0..rayon::current_num_threads().min(jobs.len()) {
            s.spawn(|_| {
                // The first error stops the workers taking new cycles.
                while !failed.load(Ordering::Relaxed) {
                    let Some((i, k, run)) = jobs.get(next.fetch_add(1, Ordering::Relaxed)) else { break };
                    let out = run_cycle(run).and_then(|o| keep(run, &o).map(|()| (CycleRecord::of(run, &o), o)));
                    progress();
                    if out.is_err() {
                        failed.store(true, Ordering::Relaxed);
                    }
                    done.lock().unwrap_or_else(|e| e.into_inner()).push((*i, *k, out));
                }
            });
        }
    });
    let mut done = done.into_inner().unwrap_or_else(|e| e.into_inner());
    done.sort_by_key(|&(i, k, _)| (i, k));
    let mut per_part: Vec<Vec<(CycleRecord, RunOutcome)>> = spec.parts.iter().map(|_| Vec::with_capacity(spec.cycles)).collect();
    for (i, _, out) in done {
        per_part[i].push(out?);
    }
    let mut rows = Vec::new();
    for ((part, config), outcomes) in spec.parts.iter().zip(per_part) {
        let (cycles, outcomes): (Vec<CycleRecord>, Vec<RunOutcome>) = outcomes.into_iter().unzip();
        rows.push(PartBatch { stats: summarise(&part.name, config, &outcomes), cycles });
    }
    Ok(rows)
}

pub fn summarise(name: &str, config: &CycleConfig, outcomes: &[RunOutcome]) -> PartStats {
    let n = outcomes.len();
    let ok = |o: &RunOutcome| centred_within_tolerance(config, o);
    let centered = outcomes.iter().filter(|o| ok(o)).count();
    let mut verdicts = Verdicts::default();
    for o in outcomes {
        match o.result.verdict {
            Evaluation::Ok => verdicts.ok += 1,
            Evaluation::NotOk => verdicts.not_ok += 1,
            Evaluation::NotDecidable => verdicts.not_decidable += 1,
        }
    }
    let false_accepts = outcomes.iter().filter(|o| o.result.centered && !ok(o)).count();
    let times: Vec<f64> = outcomes.iter().map(|o| o.result.cycle_time).collect();
    let mut faults = BTreeMap::new();
    for o in outcomes {
        if let Some(f) = &o.result.fault {
            *faults.entry(f.name().to_string()).or_insert(0) += 1;
        } else if o.result.verdict == Evaluation::NotDecidable {
            *faults.entry("not_decidable".to_string()).or_insert(0) += 1;
        } else if o.result.centered && !ok(o) {
            *faults.entry("false_accept".to_string()).or_insert(0) += 1;
        }
    }
    let mut small = Vec::new();
    let mut all = Vec::new();
    for o in outcomes {
        for p in &o.pushes {
            let e = p.angular_error.abs().to_degrees();
            // Pushes that hardly moved the part have no meaningful direction.
            let moved = (p.after[0] - p.before[0]).hypot(p.after[1] - p.before[1]);
            let d = p.before[0].hypot(p.before[1]);
            if moved < 0.2 * d {
                continue;
            }
            all.push(e);
            if d < 1e-3 {
                small.push(e);
            }
        }
    }
    let mean = |v: &[f64]| if v.is_empty() { 0.0 } else { v.iter().sum::<f64>() / v.len() as f64 };
    PartStats {
        part: name.to_string(),
        cycles: n,
        centered,
        success_rate: if n > 0 { centered as f64 / n as f64 } else { 0.0 },
        verdicts,
        false_accepts,
        cycle_time_s: TimeStats::of(&times),
        pushes_mean: mean(&outcomes.iter().map(|o| o.result.pushes as f64).collect::<Vec<_>>()),
        overshoots_per_cycle: mean(&outcomes.iter().map(|o| o.overshoots() as f64).collect::<Vec<_>>()),
        angular_error_below_1mm_deg: mean(&small),
        angular_error_deg: mean(&all),
        final_offset_true_um: TimeStats::of(&outcomes.iter().map(|o| o.final_offset_true() * 1e6).collect::<Vec<_>>()),
        faults,
        wall_time_s: outcomes.iter().map(|o| o.wall_time).sum(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cycle_seed_follows_the_part_name_not_its_place() {
        assert_eq!(cycle_seed(1000, "thesis-part-4", 7), cycle_seed(1000, "thesis-part-4", 7));
        assert_ne!(cycle_seed(1000, "thesis-part-4", 7), cycle_seed(1000, "thesis-part-1", 7));
        assert_ne!(cycle_seed(1000, "thesis-part-4", 7), cycle_seed(1001, "thesis-part-4", 7));
        // FNV-1a of "a" is 0xaf63dc4c8601ec8c: the hash is the published one, stable everywhere.
        assert_eq!(cycle_seed(0, "a", 0), 0xaf63_dc4c_8601_ec8c);
    }
}
