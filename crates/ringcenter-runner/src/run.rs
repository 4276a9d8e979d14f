//! One cycle on the twin.

use crate::safety::{SafetyRecord, SafetyWatch};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use ringcenter_hal::VirtualTime;
use ringcenter_presets::{PartPreset, StationPreset};
use ringcenter_sim::{FaultInjector, Injection, Oracle, SimOptions, SimStation};
use ringcenter_station::cycle::plausibility::Margins;
use ringcenter_station::events::Event;
use ringcenter_station::executor::{run_virtual, ExecutorStats, Pacing};
use ringcenter_station::executor_rt::{run_rt, RtOptions, RtRun, TargetEnds};
use ringcenter_station::form::FormMap;
use ringcenter_station::{Cycle, CycleConfig, CycleResult, EventLog};
use serde::{Deserialize, Serialize};

/// What to run.
#[derive(Debug, Clone)]
pub struct RunSpec {
    pub station: StationPreset,
    /// The part as the operator describes it (what the controller is told).
    pub part: PartPreset,
    /// The part as it really is, if it differs (true friction for robustness runs).
    pub true_part: Option<PartPreset>,
    pub config: CycleConfig,
    pub seed: u64,
    /// Initial offset and direction of the part's centre (table frame), m and rad.
    pub offset: f64,
    pub direction: f64,
    pub pacing: Pacing,
    /// Faults injected into the twin (`ringcenter run --inject`); empty for a clean run.
    pub injections: Vec<Injection>,
}

/// The truth about one push, from the oracle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PushTruth {
    pub number: usize,
    /// True centre before the push started and once the cycle judged it, m (table frame).
    pub before: [f64; 2],
    pub after: [f64; 2],
    /// The true centre passed beyond the rotation centre: it moved past the axis.
    pub overshoot: bool,
    /// Angle between the part's true move and the planned direction (toward the axis, or the
    /// planned oblique direction of a quantum push), rad.
    pub angular_error: f64,
}

/// Everything one run produced.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    pub result: CycleResult,
    pub log: EventLog,
    pub pushes: Vec<PushTruth>,
    pub initial: Oracle,
    pub last: Oracle,
    /// The part's form as the cycle learnt it (what its later models subtracted).
    pub form: FormMap,
    /// Wall time of the run, s.
    pub wall_time: f64,
    /// How the executor ran the cycle (read failures, overruns, its net).
    pub executor: ExecutorStats,
    /// With injections: what a safety reviewer asks of the run, from the oracle.
    pub safety: Option<SafetyRecord>,
    /// How close the readings came to each plausibility bound, and the probe readings rejected
    /// as spikes.
    pub plausibility: Margins,
    pub probe_spikes: u32,
}

impl RunOutcome {
    pub fn final_offset_true(&self) -> f64 {
        self.last.offset()
    }
    pub fn overshoots(&self) -> usize {
        self.pushes.iter().filter(|p| p.overshoot).count()
    }
}

/// A seeded random offset, uniform in [min, max], with a uniform direction.
pub fn random_offset(seed: u64, min: f64, max: f64) -> (f64, f64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(9);
    (min + (max - min) * rng.gen::<f64>(), rng.gen::<f64>() * std::f64::consts::TAU - std::f64::consts::PI)
}

/// The station with its slide at rest, at start-up, where a cycle of `part` parks it
/// (`CycleConfig::park_position`): the twin starts as the station does between parts of a
/// production run, instead of at the far home it rests at after switching on.
pub fn parked(station: &StationPreset, part: &PartPreset, config: &CycleConfig) -> StationPreset {
    let info = ringcenter_sim::SimParams::new(station, part).info();
    let mut s = station.clone();
    s.slide.home_position_mm = config.park_position(&info) * 1e3;
    s
}

pub fn run_cycle(spec: &RunSpec) -> Result<RunOutcome, String> {
    run_cycle_tapped(spec, |_| {})
}

/// `run_cycle`, with `tap` seeing the twin after every tick (tests read its oracle there: the
/// commanded motion of a clean run, say).
pub fn run_cycle_tapped(spec: &RunSpec, mut tap: impl FnMut(&FaultInjector<SimStation>)) -> Result<RunOutcome, String> {
    let (mut sim, mut cycle) = place(spec)?;
    let mut truth = Truth::new(spec, &sim);
    let wall = std::time::Instant::now();
    let observer = |s: &FaultInjector<SimStation>, events: &[ringcenter_station::Timed]| {
        truth.observe(s, events);
        tap(s);
    };
    let run = run_virtual(&mut sim, &mut cycle, spec.pacing, observer, |_| {}).map_err(|e| e.to_string())?;
    truth.outcome(spec, sim, &cycle, run.result, run.stats, wall.elapsed().as_secs_f64())
}

/// One cycle on the twin on the real-time executor: the twin stepped by the servo thread,
/// paced at `opts.speed` times real time, the host reading `target`'s other ends while it runs.
/// The outcome is the virtual run's, with the real-time run's own account beside it. `tap`
/// sees the twin after every tick on the servo thread (tests read its oracle there).
pub fn run_cycle_rt(
    spec: &RunSpec,
    opts: RtOptions,
    target: TargetEnds,
    mut tap: impl FnMut(&FaultInjector<SimStation>) + Send,
) -> Result<(RunOutcome, RtRun), String> {
    let (mut sim, mut cycle) = place(spec)?;
    let mut truth = Truth::new(spec, &sim);
    let wall = std::time::Instant::now();
    let t0 = sim.time();
    let plant = |s: &mut FaultInjector<SimStation>, t: f64| s.advance_to(t0 + t);
    let observer = |s: &FaultInjector<SimStation>, events: &[ringcenter_station::Timed]| {
        truth.observe(s, events);
        tap(s);
    };
    let run = run_rt(&mut sim, &mut cycle, opts, plant, observer, target).map_err(|e| e.to_string())?;
    let out = truth.outcome(spec, sim, &cycle, run.result.clone(), run.stats, wall.elapsed().as_secs_f64())?;
    Ok((out, run))
}

/// The twin with the part placed as `spec` says, behind the fault schedule (empty: everything
/// passes), and the cycle for it.
fn place(spec: &RunSpec) -> Result<(FaultInjector<SimStation>, Cycle), String> {
    let truth = spec.true_part.as_ref().unwrap_or(&spec.part);
    let opt = SimOptions { seed: spec.seed, part_centre: [spec.offset * spec.direction.cos(), spec.offset * spec.direction.sin()], ..SimOptions::default() };
    let sim = FaultInjector::new(SimStation::new(&spec.station, truth, &opt), &spec.injections);
    let info = ringcenter_hal::Station::info(&sim).clone();
    let cycle = Cycle::new(spec.config.clone(), info)?;
    Ok((sim, cycle))
}

/// What the runner records from the oracle beside the event stream, tick by tick: the truth
/// at the tick each push starts and at the tick the cycle judges it, and with injections what
/// a safety reviewer asks.
struct Truth {
    initial: Oracle,
    pushes: Vec<PushTruth>,
    started: Vec<(usize, [f64; 2])>,
    aims: Vec<(usize, f64)>,
    watch: Option<SafetyWatch>,
}

impl Truth {
    fn new(spec: &RunSpec, sim: &FaultInjector<SimStation>) -> Truth {
        Truth {
            initial: sim.inner().oracle(),
            pushes: Vec::new(),
            started: Vec::new(),
            aims: Vec::new(),
            watch: (!spec.injections.is_empty()).then(SafetyWatch::new),
        }
    }

    fn observe(&mut self, s: &FaultInjector<SimStation>, events: &[ringcenter_station::Timed]) {
        let o = s.inner().oracle();
        for e in events {
            match &e.event {
                Event::PushPlanned(p) => self.aims.push((p.number, p.aim_off_axis)),
                Event::PushStarted { number } => self.started.push((*number, o.part_centre)),
                Event::PushJudged { number, .. } => {
                    if let Some(i) = self.started.iter().position(|(n, _)| n == number) {
                        let (_, before) = self.started.remove(i);
                        self.pushes.push(truth_of(*number, before, o.part_centre, aim_of(&self.aims, *number)));
                    }
                }
                _ => {}
            }
        }
        if let Some(w) = &mut self.watch {
            w.observe(&o, s.first_effect(), events);
        }
    }

    fn outcome(
        mut self,
        spec: &RunSpec,
        mut sim: FaultInjector<SimStation>,
        cycle: &Cycle,
        result: CycleResult,
        executor: ExecutorStats,
        wall_time: f64,
    ) -> Result<RunOutcome, String> {
        let safety = match self.watch.take() {
            None => None,
            // The drives go on after the controller stops: watch the twin until the axes rest.
            Some(mut w) => {
                w.aftermath(&mut sim)?;
                Some(w.record(&spec.injections, &result, &spec.config, spec.station.safety.watchdog_ms * 1e-3, sim.inner().oracle().offset()))
            }
        };
        let last = sim.inner().oracle();
        // Pushes the cycle never judged (it ended first) are judged on the final truth.
        for (n, before) in std::mem::take(&mut self.started) {
            self.pushes.push(truth_of(n, before, last.part_centre, aim_of(&self.aims, n)));
        }
        self.pushes.sort_by_key(|p| p.number);
        Ok(RunOutcome {
            result,
            log: cycle.log().clone(),
            pushes: self.pushes,
            initial: self.initial,
            last,
            form: cycle.form().clone(),
            wall_time,
            executor,
            safety,
            plausibility: *cycle.plausibility().margins(),
            probe_spikes: cycle.plausibility().spikes(),
        })
    }
}

fn aim_of(aims: &[(usize, f64)], number: usize) -> f64 {
    aims.iter().rev().find(|(n, _)| *n == number).map_or(0.0, |(_, a)| *a)
}

/// The truth of a push whose planned move points `aim` (rad) from straight at the axis.
fn truth_of(number: usize, before: [f64; 2], after: [f64; 2], aim: f64) -> PushTruth {
    let mv = [after[0] - before[0], after[1] - before[1]];
    let (sa, ca) = aim.sin_cos();
    let planned = [-(before[0] * ca - before[1] * sa), -(before[0] * sa + before[1] * ca)];
    let angular_error = (planned[0] * mv[1] - planned[1] * mv[0]).atan2(planned[0] * mv[0] + planned[1] * mv[1]);
    PushTruth { number, before, after, overshoot: before[0] * after[0] + before[1] * after[1] < 0.0, angular_error }
}
