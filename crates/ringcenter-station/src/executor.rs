//! Executors drive the cycle's tasks (DESIGN.md seam 3). The virtual executor runs them on a
//! virtual clock, stepping a simulated station between ticks: as fast as possible for tests,
//! batches and reports, or paced to a real-time rate when asked. Each tick runs, in the
//! thesis's priority order: plant advance, heartbeat, read, servo and acquisition; the
//! modelling task when the table has turned `model_every`; the communication task at its rate.
//! Tasks never read the system clock; only the pacing here does.
//!
//! The executor's own safety duties (docs/faults.md), which the cycle cannot do for itself:
//! - the heartbeat, every tick on the cycle's behalf: a cycle that stops ticking (or a host
//!   that vanishes) stops beating, and the station's watchdog stops the drives;
//! - stale feedback: a failed read gets the cycle's stale tick ([`Cycle::servo_stale`]: no
//!   control on an old frame, the drives keep the last command) with how long reads have
//!   failed and whether the heartbeat still gets through; past [`stale_bound`] the cycle stops
//!   (`stale_feedback`, or `communication_loss` with the heartbeat refused too);
//! - deadlines: a tick whose work ([`VirtualTime::compute_cost`]) runs past the next period
//!   misses that deadline; missed by more than one period, the cycle stops with
//!   `deadline_missed`; a cost above [`TICK_BUDGET`] of the period is the cycle's
//!   `planning_overrun` ([`Cycle::tick_cost`]);
//! - the net: a cycle still running [`NET_MARGIN`] after its own timeout (its controlled stop
//!   did not end) is E-stopped and ended.

use crate::cycle::{Cycle, CycleResult};
use crate::events::{Fault, Timed};
use crate::safety::{self, StopCategory};
use ringcenter_hal::{HalError, Station, VirtualTime};
use serde::Serialize;

/// How long after the cycle's own timeout the executor's net fires, s: the controlled stop
/// that follows a timeout (slide stop, retract over the whole 400 mm travel at 120 mm/s in
/// 3.4 s, spin-down from 60 rpm at 60 rpm/s in 1 s) ends well within it.
pub const NET_MARGIN: f64 = 30.0;

/// The longest cycle timeout the executor accepts, s (the `--timeout-s` bound).
pub const MAX_TIMEOUT: f64 = 3600.0;

/// A task may use this fraction of the servo period; more is an overrun (counted).
pub const TICK_BUDGET: f64 = 0.5;

/// How the virtual executor paces itself.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pacing {
    /// None: as fast as possible. Some(k): k simulated seconds per wall second (1 = real time).
    pub realtime_factor: Option<f64>,
}

/// What the executor saw of its own timing and of the station's link.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, serde::Deserialize)]
pub struct ExecutorStats {
    pub ticks: u64,
    /// Reads that failed, and the longest run of them, s.
    pub read_failures: u64,
    pub longest_stale_s: f64,
    /// The cycle stopped because reads kept failing.
    pub feedback_lost: bool,
    /// Ticks whose work took more than [`TICK_BUDGET`] of the period, ticks skipped because
    /// the work ran past their start, and the largest cost of one tick, s.
    pub overruns: u64,
    pub missed_ticks: u64,
    pub worst_cost_s: f64,
    /// The net fired (the cycle ran [`NET_MARGIN`] past its timeout).
    pub net_fired: bool,
}

/// One cycle's end, and how the executor ran it.
#[derive(Debug, Clone, PartialEq)]
pub struct VirtualRun {
    pub result: CycleResult,
    pub stats: ExecutorStats,
}

/// Why the executor could not run a cycle.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExecutorError {
    #[error(transparent)]
    Station(#[from] HalError),
    #[error("the cycle's timeout {0} s must lie in (0, {MAX_TIMEOUT}]")]
    Timeout(f64),
    #[error("the station's watchdog time {watchdog_s} s is not above two servo periods ({period_s} s each): every tick would trip it")]
    Watchdog { watchdog_s: f64, period_s: f64 },
}

/// How long reads may keep failing before the executor stops the station, s: the station's
/// watchdog time, so the controller gives up on a silent station exactly when the station
/// gives up on a silent controller.
pub fn stale_bound(watchdog: f64) -> f64 {
    watchdog
}

/// What every executor checks before it runs a cycle: a timeout it accepts, a watchdog the
/// servo's beat can keep.
pub(crate) fn check(cycle: &Cycle, info: &ringcenter_hal::StationInfo) -> Result<(), ExecutorError> {
    let timeout = cycle.config().timeout;
    if !(timeout > 0.0 && timeout <= MAX_TIMEOUT) {
        return Err(ExecutorError::Timeout(timeout));
    }
    let dt = cycle.config().servo_period();
    if !(info.watchdog_timeout > 2.0 * dt) {
        return Err(ExecutorError::Watchdog { watchdog_s: info.watchdog_timeout, period_s: dt });
    }
    Ok(())
}

/// Run one cycle to its end on a station with virtual time. `observer` sees the station and
/// the events of each tick right after it (tests and reports read the simulator's oracle
/// there; the cycle never sees it); `sink` receives the events the communication task hands
/// over, at its rate.
pub fn run_virtual<S: Station + VirtualTime>(
    station: &mut S,
    cycle: &mut Cycle,
    pacing: Pacing,
    mut observer: impl FnMut(&S, &[Timed]),
    mut sink: impl FnMut(&Timed),
) -> Result<VirtualRun, ExecutorError> {
    check(cycle, station.info())?;
    let timeout = cycle.config().timeout;
    let dt = cycle.config().servo_period();
    let watchdog = station.info().watchdog_timeout;
    station.configure()?;
    station.activate()?;
    let comm_period = 1.0 / cycle.config().comm_rate;
    let net = timeout + NET_MARGIN;
    let stale_limit = stale_bound(watchdog);
    let t0 = station.time();
    let wall0 = std::time::Instant::now();
    let mut stats = ExecutorStats::default();
    let mut k: u64 = 0;
    let mut next_comm = 0.0;
    let mut seen = 0;
    // Time of the first failed read of the present run of failures.
    let mut stale_since: Option<f64> = None;
    while !cycle.finished() {
        k += 1;
        stats.ticks += 1;
        let t = k as f64 * dt;
        station.advance_to(t0 + t)?;
        // A beat that does not get through is for the station's watchdog to notice, and tells
        // the cycle the link is down when reads fail too.
        let link_down = matches!(station.heartbeat(), Err(HalError::Communication(_)));
        match station.read() {
            Ok(fb) => {
                stale_since = None;
                cycle.servo(t, &fb, station);
                if cycle.model_due(&fb) {
                    cycle.model(t, &fb);
                }
            }
            Err(_) => {
                // No control on an old frame: the cycle's stale tick holds the last commands
                // and stops once the stale bound has passed.
                stats.read_failures += 1;
                let since = *stale_since.get_or_insert(t);
                let stale_for = t - since + dt;
                stats.longest_stale_s = stats.longest_stale_s.max(stale_for);
                cycle.servo_stale(t, stale_for, link_down, station);
                stats.feedback_lost |= stale_for > stale_limit * (1.0 + 1e-9);
            }
        }
        if t >= next_comm {
            cycle.comm(&mut sink);
            next_comm += comm_period;
        }
        let events = &cycle.log().events;
        observer(station, &events[seen..]);
        seen = events.len();
        if t > net && !stats.net_fired {
            stats.net_fired = true;
            let _ = safety::stop(StopCategory::EStopThenOff, station);
            cycle.abort(t, Fault::Timeout { after_s: t });
        }
        // The tick's work ran this long: the next tick starts at the first period boundary
        // after it, as a real-time thread that overran would.
        let cost = station.compute_cost(t);
        if cost.is_finite() && cost > 0.0 {
            stats.worst_cost_s = stats.worst_cost_s.max(cost);
            if cost > TICK_BUDGET * dt {
                stats.overruns += 1;
            }
            let skipped = (cost / dt).floor() as u64;
            if skipped > 0 {
                stats.missed_ticks += skipped;
                k += skipped;
            }
            if !cycle.finished() {
                // The controller finds out when its work ends, and acts then.
                station.advance_to(t0 + t + cost)?;
                if skipped > 1 {
                    cycle.fault(t + cost, Fault::DeadlineMissed { late_s: skipped as f64 * dt }, station);
                } else {
                    cycle.tick_cost(t + cost, cost, station);
                }
            }
        }
        if let Some(f) = pacing.realtime_factor {
            if let Ok(due) = std::time::Duration::try_from_secs_f64(t / f) {
                let el = wall0.elapsed();
                if due > el {
                    std::thread::sleep(due - el);
                }
            }
        }
    }
    // Events logged after the tick's observer (a fault at the end of a late tick's work) are
    // seen too.
    let events = &cycle.log().events;
    if seen < events.len() {
        observer(station, &events[seen..]);
    }
    cycle.comm(&mut sink);
    let result = cycle.result().cloned().expect("a finished cycle has a result");
    Ok(VirtualRun { result, stats })
}
