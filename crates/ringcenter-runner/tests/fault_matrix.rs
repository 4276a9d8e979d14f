//! The fault matrix (issue 12): every kind of the twin's fault injector, at three moments of
//! a cycle (following before the first push, in the middle of the first push's controlled
//! move, and verifying, half a second before the centred verdict), on a light and a heavy part
//! (thesis parts 1 and 4, seed 3, 13.9 mm off). Each run asserts, from the twin's oracle:
//! - the fault the table's detection rule names, within that rule's bound (in servo periods,
//!   from the first effect of the injection);
//! - the stop the table gives that fault commanded first, and the axes at rest within the
//!   time that stop category allows (`safety::rest_bounds`);
//! - the part not thrown: from the detection on, no further than 0.2 mm from where it was then
//!   (following, verifying), or than its offset plus 1 mm (a push in progress carries it toward
//!   the centre and may cross it); a knock moves it by itself, up to its own free slide;
//! - a verdict that is not `ok`, `not_ok` decided by the fault's name.
//!
//! Faults the cycle rides through by design (one lost frame, one probe spike, a force below
//! its limit) must leave no fault and, if the verdict is `ok`, the truth within tolerance.
//! Two are found or ridden through depending on the moment, and the cases say which: a dead
//! force sensor is found at the next sustained contact (a heavy part's push) or by its missing
//! noise floor after 8.9 s (a light part's cycle can end first), and a knock is found when the
//! probe sees the surface step or the next models disagree, else the cycle measures the part
//! where it now is.
//!
//! The table the test prints (`--nocapture`) is docs/faults.md's measured one.

use rayon::prelude::*;
use ringcenter_presets::{load_part, load_station, StationPreset};
use ringcenter_runner::run::{random_offset, run_cycle, run_cycle_tapped, RunOutcome, RunSpec};
use ringcenter_runner::safety::{rest_bounds, Verdict};
use ringcenter_station::events::{Event, Phase};
use ringcenter_station::policy::verdict::Evaluation;
use ringcenter_station::{safety, CycleConfig};

const SEED: u64 = 3;
const PERIOD: f64 = 0.01;

/// What a case must show.
#[derive(Debug, Clone, Copy)]
enum Expect {
    /// One of these faults, detected within this many ms of the first effect.
    Detect(&'static [&'static str], f64),
    /// No fault; an `ok` verdict with the truth in tolerance.
    RideThrough,
    /// Either.
    DetectOrRide(&'static [&'static str], f64),
    /// Any fault (stopped as the table says) or none: a disturbance below what any check can
    /// tell from the process (the cycle measures the part where it now is).
    Any,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Moment {
    Following,
    MidPush,
    Verifying,
}

struct Case {
    /// `KIND` or `KIND:ARG`; several injections separated by `,`, each `+ms` after the moment.
    spec: &'static str,
    expect: fn(Moment, bool, &At) -> Expect,
}

use Expect::*;

const WATCHDOG_MS: f64 = 30.0;

/// The matrix's rows. Bounds: the rule's own, plus one period for the tick the effect falls in.
const CASES: &[Case] = &[
    // The link: the executor's stale bound (the watchdog time), then the cycle's stop.
    Case { spec: "comm-loss", expect: |_, _, _| Detect(&["communication_loss"], WATCHDOG_MS + 10.0) },
    Case { spec: "frame-drop", expect: |_, _, _| RideThrough },
    Case { spec: "frame-drop:5", expect: |_, _, _| Detect(&["stale_feedback"], WATCHDOG_MS + 10.0) },
    // A deaf drive is seen once its commands would have moved it 0.5 mm off where it goes on
    // by itself: at once when pushing; while following a turning part, when the commanded
    // motion has left its line by that much (`At::deaf_follow_ms`, from the clean run); a
    // centred part's follower hardly moves, so at the verdict's retract.
    Case {
        spec: "commands-ignored",
        expect: |m, _, at| {
            Detect(
                &["drive_not_following"],
                match m {
                    Moment::Following => at.deaf_follow_ms,
                    Moment::MidPush => 100.0,
                    Moment::Verifying => 1000.0,
                },
            )
        },
    },
    // Frozen: 5 periods once a still part's model says the reading had to move 20 counts, 2
    // periods pressed without force in contact, at the latest the 41 readings its noise needs.
    // A light part's push leaves it flying, neither pressed nor modelled: the judge of the push
    // may find it run away first (0.35 s, a controlled stop that moves the slide away). Its
    // plunger is lifted in the push: frozen there, it sits at its stroke's end without the
    // end's flag, which is how a dead channel reads.
    Case {
        spec: "probe-stuck",
        expect: |m, heavy, _| Detect(if m == Moment::MidPush && !heavy { &["probe_stuck", "probe_dead", "part_runs_away"] } else { &["probe_stuck"] }, 420.0),
    },
    Case { spec: "probe-spike", expect: |_, _, _| RideThrough },
    // A storm: six 10 mm spikes 20 ms apart, the sixth within the last 50 readings.
    Case {
        spec: "probe-spike:10,probe-spike:10+20,probe-spike:10+40,probe-spike:10+60,probe-spike:10+80,probe-spike:10+100",
        expect: |m, _, _| if m == Moment::MidPush { DetectOrRide(&["probe_spikes"], 110.0) } else { Detect(&["probe_spikes"], 110.0) },
    },
    Case { spec: "probe-over-range", expect: |_, _, _| Detect(&["probe_over_range"], 40.0) },
    Case { spec: "probe-dead", expect: |_, _, _| Detect(&["probe_dead"], 40.0) },
    // At the next push's sustained contact (a heavy part's), at the latest by the missing
    // floor (890 readings); the cycle may end first.
    Case {
        spec: "force-dead",
        expect: |m, heavy, _| {
            if heavy && m != Moment::Verifying {
                Detect(&["force_sensor_dead"], 8910.0)
            } else {
                DetectOrRide(&["force_sensor_dead"], 8910.0)
            }
        },
    },
    Case { spec: "force-spike", expect: |_, _, _| Detect(&["collision"], 10.0) },
    // 1000 N outside a push is unplanned contact; in a light part's push far beyond its model
    // (158 N): a collision. The heavy part's model allows 1060 N: its case is 1500 N.
    Case { spec: "force-spike:1000", expect: |m, _, _| Detect(if m == Moment::MidPush { &["collision"] } else { &["unplanned_contact"] }, 10.0) },
    Case { spec: "force-spike:1500", expect: |m, _, _| Detect(if m == Moment::MidPush { &["collision"] } else { &["unplanned_contact"] }, 10.0) },
    Case { spec: "encoder-jump", expect: |_, _, _| Detect(&["encoder_jump"], 10.0) },
    Case { spec: "spindle-stall", expect: |_, _, _| Detect(&["spindle_stall"], 30.0) },
    Case { spec: "slide-following-error", expect: |_, _, _| Detect(&["drive_not_following"], 20.0) },
    // A knock: 20 mm/s moves the part 0.14 mm, 100 mm/s 3.4 mm. The small one changes the
    // probe's reading by less than a part turning 14 mm off the axis does in a period.
    Case { spec: "part-knock", expect: |_, _, _| Any },
    Case {
        spec: "part-knock:100",
        expect: |m, _, _| {
            if m == Moment::MidPush {
                DetectOrRide(&["part_knocked", "part_slipped"], 2000.0)
            } else {
                Detect(&["part_knocked", "part_slipped"], 2000.0)
            }
        },
    },
    // 50 ms of work: more than a period late; 7 ms: over the tick budget of 5 ms.
    Case { spec: "planning-overrun", expect: |_, _, _| Detect(&["deadline_missed"], 50.0) },
    Case { spec: "planning-overrun:7", expect: |_, _, _| Detect(&["planning_overrun"], 7.0) },
];

/// How long a case's fault cannot be seen, ms: a fault of the probe's readings of the part
/// while the plunger is lifted off it. (A lifted plunger reads its own stop: stuck or dead
/// readings look like it; over range it cannot read, and that is caught at once.)
fn blind(case: &Case, when: At) -> f64 {
    if case.spec.starts_with("probe-") && case.spec != "probe-over-range" {
        when.lifted_ms
    } else {
        0.0
    }
}

fn spec_for(station: &StationPreset, part: &str) -> RunSpec {
    let part = load_part(part).unwrap();
    let config = CycleConfig::new(station, &part);
    let (offset, direction) = random_offset(SEED, 1e-3, 20e-3);
    RunSpec { station: station.clone(), part, true_part: None, config, seed: SEED, offset, direction, pacing: Default::default(), injections: Vec::new() }
}

/// A moment of the clean run: when, s (half-way between two ticks, so a fault of the sensors
/// shows in the next reading and a physical one starts between readings), and how long after
/// it the probe is lifted off the part, ms (0 when it is on the part).
#[derive(Debug, Clone, Copy)]
struct At {
    moment: Moment,
    t: f64,
    lifted_ms: f64,
    /// How long after the moment a drive that ignores its commands is seen while following,
    /// ms (`deaf_follow_ms`).
    deaf_follow_ms: f64,
}

/// The bound on seeing a drive that ignores its commands from `at` on, ms, from the clean
/// run's commanded slide motion (the motion board's reference velocity, tick by tick).
///
/// A deaf drive goes on at the velocity it was last given, `v0` (the command of the last tick
/// before `at`), while the station's shadow replays the commands; the check
/// (`cycle::plausibility`, `SLIDE_FOLLOWING`) fires when the two are more than 0.5 mm apart
/// (the force term is nil: the pusher is off the part while following). In the clean run the
/// commands track the surface, so their departure from the line `v0 (t - t0)` is what the deaf
/// drive misses. In the faulted run the follower sees the surface run away from the probe by
/// just that departure and asks for more in the same direction (its proportional and integral
/// terms, 30/s and 200/s^2), so the shadow leaves the deaf drive at least as fast as the clean
/// commands leave their line: the tick at which the clean departure passes 0.5 mm bounds the
/// detection. Counted from the first effect (the first ignored command, one period after
/// `t0`), plus the one period of the reading that shows it: the crossing's tick less `t0`.
/// Measured on seed 3: part 1 detected after 110 ms of 140, part 4 after 80 of 110 (the
/// follower's reaction is the 30 ms).
///
/// How soon that is depends on where the commanded motion is in the part's turn, not on the
/// rule: 13.9 mm off at 32 rpm the surface's radial acceleration is up to e w^2 = 156 mm/s^2,
/// which departs 0.5 mm in 80 ms, while at the top of its radial velocity the departure grows
/// with the cube of the time (180 ms). Part 1's following moment (2.715 s) is such a top since
/// its light-part cycle pushes on the first valid partial-turn model (issue 13, lever 2): the
/// table is then sped up from 32 toward 60 rpm (from 2.6 s), which holds the commanded slide
/// velocity at its peak of 52 mm/s till 2.72 s; waiting for the first full turn (the table at
/// 32 rpm throughout) the commands were already slowing by 65 mm/s^2 there, detected after 80
/// ms of 110.
fn deaf_follow_ms(trace: &[(f64, f64)], at: f64) -> f64 {
    let start = trace.iter().rposition(|&(t, _)| t <= at).expect("the clean run is traced from its start");
    let (t0, v0) = trace[start];
    let mut departure = 0.0;
    for w in trace[start..].windows(2) {
        let ((ta, va), (tb, vb)) = (w[0], w[1]);
        departure += (0.5 * (va + vb) - v0) * (tb - ta);
        if departure.abs() > ringcenter_station::cycle::plausibility::SLIDE_FOLLOWING {
            // Whole ms: the ticks' times are sums of periods.
            return ((tb - t0) * 1e3).round();
        }
    }
    f64::INFINITY
}

/// The three moments of the clean run: following, mid-way through the first push's controlled
/// move, and verifying.
fn moments(clean: &RunOutcome, trace: &[(f64, f64)]) -> [At; 3] {
    let ev = &clean.log.events;
    let phases: Vec<(f64, Phase)> = ev
        .iter()
        .filter_map(|e| match e.event {
            Event::Phase { phase } => Some((e.t, phase)),
            _ => None,
        })
        .collect();
    let first = |p: Phase| phases.iter().position(|&(_, q)| q == p).unwrap();
    let follow = phases[first(Phase::Follow)].0;
    let cm = first(Phase::ControlledMove);
    let centred = ev.iter().find(|e| matches!(e.event, Event::Centred { .. })).map(|e| e.t).expect("the clean run is centred");
    let mid = |t: f64| (t / PERIOD).floor() * PERIOD + 0.5 * PERIOD;
    let push = mid(0.5 * (phases[cm].0 + phases[cm + 1].0));
    // A light part's push lifts the plunger from the jump-in until it is let down again
    // (the phase after LowerProbe): no reading of the part to check till then.
    let landing = phases[cm..].iter().position(|&(_, q)| q == Phase::LowerProbe).map(|k| phases[cm + k + 1].0);
    let lifted_ms = landing.map_or(0.0, |l| (l - push) * 1e3);
    [
        At { moment: Moment::Following, t: mid(follow + 0.3), lifted_ms: 0.0, deaf_follow_ms: deaf_follow_ms(trace, mid(follow + 0.3)) },
        At { moment: Moment::MidPush, t: push, lifted_ms, deaf_follow_ms: f64::NAN },
        At { moment: Moment::Verifying, t: mid(centred - 0.5), lifted_ms: 0.0, deaf_follow_ms: f64::NAN },
    ]
}

fn injections(spec: &str, at: f64) -> Vec<ringcenter_sim::Injection> {
    spec.split(',')
        .map(|one| {
            let (kind, plus) = one.split_once('+').map_or((one, 0.0), |(k, ms)| (k, ms.parse::<f64>().unwrap() * 1e-3));
            let (name, arg) = kind.split_once(':').map_or((kind, None), |(n, a)| (n, Some(a)));
            let text = match arg {
                Some(a) => format!("{name}@{}:{a}", at + plus),
                None => format!("{name}@{}", at + plus),
            };
            text.parse().unwrap()
        })
        .collect()
}

/// One row's outcome: the table line, and what failed.
fn run_case(base: &RunSpec, station: &StationPreset, heavy: bool, when: At, case: &Case) -> (String, Vec<String>) {
    let (moment, at) = (when.moment, when.t);
    let spec = RunSpec { injections: injections(case.spec, at), ..base.clone() };
    let out = run_cycle(&spec).unwrap_or_else(|e| panic!("{} at {at}: {e}", case.spec));
    let r = out.safety.clone().expect("a safety record");
    let expect = (case.expect)(moment, heavy, &when);
    let mut bad = Vec::new();
    let mut fail = |what: String| bad.push(format!("{} {:?} {}: {what}", base.part.name, moment, case.spec));
    let detected = r.fault_detected_after_ms.unwrap_or(f64::NAN);
    let (names, within, may_ride) = match expect {
        Detect(n, w) => (n, w + blind(case, when), false),
        DetectOrRide(n, w) => (n, w + blind(case, when), true),
        RideThrough => (&[][..], 0.0, true),
        Any => (&[][..], f64::INFINITY, true),
    };
    let any = matches!(expect, Any);
    match (&r.fault, names.is_empty() && !any) {
        (None, _) if may_ride => {
            if r.undetected {
                fail(format!("ridden through to ok with the truth out of tolerance ({:.2} um)", out.final_offset_true() * 1e6));
            }
        }
        (None, _) => fail("no fault detected".into()),
        (Some(f), true) => fail(format!("a fault where none is expected: {f}")),
        (Some(f), false) => {
            if !any && !names.contains(&f.as_str()) {
                fail(format!("fault {f}, expected {names:?}"));
            }
            if !(detected <= within + 1e-6) {
                fail(format!("detected after {detected:.0} ms, bound {within} ms"));
            }
            // The table's stop, commanded first.
            let fault = out.result.fault.as_ref().unwrap();
            let category = safety::stop_category(fault);
            let first_stop = out.log.iter().find_map(|e| match e.event {
                Event::Stop { category } => Some(category),
                _ => None,
            });
            if first_stop != Some(category) {
                fail(format!("stop {first_stop:?}, the table says {category:?}"));
            }
            let (slide_s, spindle_s) = rest_bounds(category, station, PERIOD);
            // A part still in contact with the stopped pusher leans on it while the table
            // turns on: the carriage rests once the spindle does.
            let leaning = r.max_force_after_detection_n.unwrap_or(0.0) > 0.0;
            let slide_s = if leaning { slide_s.max(spindle_s) } else { slide_s };
            let rest = |a: Option<f64>| a.map_or(f64::INFINITY, |a| (a - detected) * 1e-3);
            if rest(r.slide_at_rest_after_ms) > slide_s {
                fail(format!("slide at rest {:.3} s after detection, category {} allows {slide_s:.3} s", rest(r.slide_at_rest_after_ms), category.number()));
            }
            if rest(r.spindle_at_rest_after_ms) > spindle_s {
                fail(format!(
                    "spindle at rest {:.3} s after detection, category {} allows {spindle_s:.3} s",
                    rest(r.spindle_at_rest_after_ms),
                    category.number()
                ));
            }
            if out.result.verdict != Evaluation::NotOk || r.verdict == Verdict::Ok {
                fail(format!("verdict {:?} decided by {}", out.result.verdict, out.result.decided_by));
            }
            // Thrown no further than the moment allows.
            let knock = case.spec.starts_with("part-knock");
            let knock_travel = if knock {
                let v = case.spec.split_once(':').map_or(20.0, |(_, a)| a.parse().unwrap()) * 1e-3;
                // Its free slide at the least friction the presets hold (mu_k 0.1).
                v * v / (2.0 * 0.1 * 9.80665) * 1e3
            } else {
                0.0
            };
            // Detected in a push (whatever the moment of the injection), the part may be in
            // motion then.
            let ev = &out.log.events;
            let at = ev.iter().position(|e| matches!(e.event, Event::Fault(_))).unwrap_or(0);
            let phase = ev[..at].iter().rev().find_map(|e| match e.event {
                Event::Phase { phase } => Some(phase),
                _ => None,
            });
            let pushing = matches!(phase, Some(Phase::JumpIn | Phase::Pause | Phase::ControlledMove | Phase::Settle));
            let allowed = if moment == Moment::MidPush || pushing { r.offset_at_injection_mm + 1.0 } else { 0.2 } + knock_travel;
            let moved = r.part_moved_after_detection_mm.unwrap_or(f64::INFINITY);
            if moved > allowed {
                fail(format!("part moved {moved:.3} mm after the detection, allowed {allowed:.3} mm"));
            }
        }
    }
    // A harder stop during the first one only where the fault goes on: a deaf drive, or a tick
    // so late that the heartbeat it waited for tripped the drives' watchdog too.
    let faults: Vec<&str> = out.log.iter().filter_map(|e| if let Event::Fault(f) = &e.event { Some(f.name()) } else { None }).collect();
    let goes_on = case.spec.starts_with("commands-ignored") || faults == ["deadline_missed", "communication_loss"];
    if faults.len() > 1 && !goes_on {
        bad.push(format!("{} {moment:?} {}: escalated {faults:?}", base.part.name, case.spec));
    }
    let ms = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.0}"));
    let line = format!(
        "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {:.1} | {:.3} | {} | {:.1} |",
        if heavy { "part-4" } else { "part-1" },
        match moment {
            Moment::Following => "following",
            Moment::MidPush => "mid-push",
            Moment::Verifying => "verifying",
        },
        case.spec.split(',').next().unwrap().to_string() + if case.spec.contains(',') { " x6" } else { "" },
        r.fault.as_deref().unwrap_or("none"),
        ms(r.fault_detected_after_ms),
        match expect {
            Detect(_, w) | DetectOrRide(_, w) => format!("{w:.0}"),
            RideThrough | Any => "-".into(),
        },
        r.stop_category.map_or("-".into(), |c| c.to_string()),
        ms(r.slide_at_rest_after_ms),
        ms(r.spindle_at_rest_after_ms),
        r.max_force_n,
        r.max_part_displacement_mm,
        r.verdict.name(),
        out.final_offset_true() * 1e6,
    );
    (line, bad)
}

fn matrix(part: &str, heavy: bool) {
    let station = load_station("thesis-prototype").unwrap();
    let base = spec_for(&station, part);
    // The clean run, with the motion board's reference velocity tick by tick.
    let mut trace = Vec::new();
    let clean = run_cycle_tapped(&base, |s| {
        let o = s.inner().oracle();
        trace.push((o.time, o.slide_reference_velocity));
    })
    .unwrap();
    let moments = moments(&clean, &trace);
    let rows: Vec<(At, &Case)> = moments
        .iter()
        .flat_map(|&at| {
            CASES.iter().filter(move |c| heavy || !c.spec.contains(":1500")).filter(move |c| !heavy || !c.spec.contains(":1000")).map(move |c| (at, c))
        })
        .collect();
    let results: Vec<(String, Vec<String>)> = rows.par_iter().map(|&(at, c)| run_case(&base, &station, heavy, at, c)).collect();
    // One print, so the two parts' tables do not interleave.
    let mut table = format!("{part}: moments {moments:?}\n");
    let mut failures = Vec::new();
    for (line, bad) in results {
        table += &line;
        table.push('\n');
        failures.extend(bad);
    }
    eprint!("{table}");
    assert!(failures.is_empty(), "{} of the matrix's runs failed:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn fault_matrix_light_part() {
    matrix("thesis-part-1", false);
}

#[test]
fn fault_matrix_heavy_part() {
    matrix("thesis-part-4", true);
}

/// The other side of the matrix: normal cycles over the presets never trip a check, reject no
/// reading, and keep a quarter of every bound free (the largest share of a bound any reading
/// took in 42 cycles, 7 presets by 6 seeds, was 0.47: the probe frozen against the model and
/// the push's force).
#[test]
fn normal_cycles_keep_clear_of_every_bound() {
    let station = load_station("thesis-prototype").unwrap();
    let parts = ["thesis-part-1", "thesis-part-2", "thesis-part-3", "thesis-part-4", "ring-70kg", "rondcom-ring-123.88", "validation-bar-167"];
    let runs: Vec<(String, u64)> = parts.iter().flat_map(|p| [11u64, 23].map(|s| (p.to_string(), s))).collect();
    let bad: Vec<String> = runs
        .par_iter()
        .filter_map(|(p, seed)| {
            let spec = RunSpec { seed: *seed, ..spec_for(&station, p) };
            let (offset, direction) = random_offset(*seed, 1e-3, 20e-3);
            let out = run_cycle(&RunSpec { offset, direction, ..spec }).unwrap();
            let m = out.plausibility;
            let worst =
                [m.spindle_step, m.spindle_following, m.slide_following, m.probe_prediction, m.probe_frozen, m.probe_floor, m.force_floor, m.push_force];
            let clear = worst.iter().all(|&x| x < 0.75);
            (out.result.fault.is_some() || out.probe_spikes > 0 || !clear)
                .then(|| format!("{p} seed {seed}: {:?}, {} spikes, {m:?}", out.result.fault, out.probe_spikes))
        })
        .collect();
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
