//! The real-time executor's deadline rule on the twin: a tick that begins more than one servo
//! period of station time late E-stops the station and ends the cycle with `deadline_missed`;
//! a late tick inside that limit is an overrun, counted, and the cycle goes on. And the push
//! planner runs on the modelling thread, not in the servo tick.

use ringcenter_hal::{Lifecycle, Station, VirtualTime};
use ringcenter_presets::{load_part, load_station};
use ringcenter_sim::{SimOptions, SimStation};
use ringcenter_station::events::Event;
use ringcenter_station::events::Fault;
use ringcenter_station::executor::{run_virtual, Pacing};
use ringcenter_station::executor_rt::{deadline_limit_ns, link, run_rt, HostCommand, RtOptions};
use ringcenter_station::{Cycle, CycleConfig};
use std::time::Duration;

/// One cycle at a time: two servo threads on two cores would take each other's time.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn twin() -> (SimStation, Cycle) {
    twin_of("thesis-part-4")
}

fn twin_of(part: &str) -> (SimStation, Cycle) {
    let station = load_station("thesis-prototype").unwrap();
    let part = load_part(part).unwrap();
    let opt = SimOptions { seed: 1, part_centre: [5e-3, 2e-3], ..SimOptions::default() };
    let sim = SimStation::new(&station, &part, &opt);
    let cycle = Cycle::new(CycleConfig::new(&station, &part), sim.info().clone()).unwrap();
    (sim, cycle)
}

/// The twin's step, with one tick (at cycle time `at`) held up for `hold` of wall time: a
/// servo thread the system did not run.
fn stepping(at: f64, hold: Duration) -> impl FnMut(&mut SimStation, f64) -> Result<(), ringcenter_hal::HalError> + Send {
    move |s: &mut SimStation, t: f64| {
        if (t - at).abs() < 1e-9 {
            std::thread::sleep(hold);
        }
        s.advance_to(t)
    }
}

#[test]
fn the_limit_is_one_period_of_station_time() {
    // Real time: the period. 50x on 10 ms: 20 ms - 0.2 ms. Half speed: the paced 20 ms.
    assert_eq!(deadline_limit_ns(0.01, 10_000_000), 10_000_000);
    assert_eq!(deadline_limit_ns(0.01, 200_000), 19_800_000);
    assert_eq!(deadline_limit_ns(0.01, 20_000_000), 20_000_000);
}

#[test]
fn a_tick_a_period_late_stops_the_station_with_deadline_missed() {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|p| p.into_inner());
    let (mut sim, mut cycle) = twin();
    let (_commands, _host, target) = link(100.0, 1.0);
    let run =
        run_rt(&mut sim, &mut cycle, RtOptions { speed: 1.0, ..RtOptions::default() }, stepping(0.3, Duration::from_millis(25)), |_, _| {}, target).unwrap();
    match &run.result.fault {
        Some(Fault::DeadlineMissed { late_s }) => assert!(*late_s > 0.010 && *late_s < 0.1, "late {late_s} s"),
        other => panic!("expected deadline_missed, got {other:?}"),
    }
    // The tick after the held one (0.31 s) found it, and the station was E-stopped.
    assert!((run.result.cycle_time - 0.31).abs() < 1e-9, "{}", run.result.cycle_time);
    sim.advance_to(sim.time() + 1.0).unwrap();
    assert_eq!(sim.lifecycle(), Lifecycle::Fault, "E-stopped");
}

#[test]
fn a_late_tick_inside_the_limit_is_an_overrun_and_the_cycle_goes_on() {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|p| p.into_inner());
    let (mut sim, mut cycle) = twin();
    let (mut commands, mut host, target) = link(100.0, 20.0);
    // Stop the cycle under control after 3 s of station time, before its first push.
    let stopper = std::thread::spawn(move || {
        std::thread::sleep(Duration::from_millis(150));
        commands.push(HostCommand::Stop).unwrap();
    });
    // 12 ms at 20x: 11.5 ms late, inside the 19.5 ms limit.
    let run =
        run_rt(&mut sim, &mut cycle, RtOptions { speed: 20.0, ..RtOptions::default() }, stepping(0.5, Duration::from_millis(12)), |_, _| {}, target).unwrap();
    stopper.join().unwrap();
    assert_eq!(run.result.fault, Some(Fault::StopRequested), "{:?}", run.result);
    assert!(run.stop_at.is_some());
    let timing = host.timing();
    assert!(timing.overruns >= 1, "{timing:?}");
    assert_eq!(timing.deadline_misses, 0, "{timing:?}");
    assert!(timing.lateness.max_us > 10_000.0, "{timing:?}");
    assert_eq!(timing.servo_allocations, None, "no counting allocator in this test binary");
}

#[test]
fn the_planner_runs_on_the_modelling_thread_and_the_cycle_ends_as_on_the_virtual_executor() {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|p| p.into_inner());
    // Part 1: its plans simulate the free slide under the probe's force, the costliest.
    let (mut sim, mut cycle) = twin_of("thesis-part-1");
    let virt = run_virtual(&mut sim, &mut cycle, Pacing::default(), |_, _| {}, |_| {}).unwrap();
    let plans = cycle.log().events.iter().filter(|e| matches!(e.event, Event::PushPlanned(_))).count();
    assert!(virt.result.centered && plans >= 2, "{:?}", virt.result);

    let (mut sim, mut cycle) = twin_of("thesis-part-1");
    let (_commands, mut host, target) = link(100.0, 20.0);
    let run =
        run_rt(&mut sim, &mut cycle, RtOptions { speed: 20.0, ..RtOptions::default() }, |s: &mut SimStation, t| s.advance_to(t), |_, _| {}, target).unwrap();
    let timing = host.timing();
    // Every push was planned by a job the modelling thread did (replans while waiting for the
    // push angle add more).
    assert!(timing.plan_task.count as usize >= plans, "{} plan jobs for {plans} pushes: {timing:?}", timing.plan_task.count);
    // The servo task stays a small part of the period (a plan takes 0.1 to 6 ms).
    assert!(timing.servo_task.p99_us < 1000.0, "{timing:?}");
    assert_eq!(timing.deadline_misses, 0, "{timing:?}");
    // The same tasks on the same twin: when a plan comes back is what may differ (the rates
    // over many cycles are tests/rates.rs's), the verdict of this 100 %-ok part may not.
    assert_eq!(run.result.verdict, virt.result.verdict, "{:?} against {:?}", run.result, virt.result);
}
