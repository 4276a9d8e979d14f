//! The monotonic clock in nanoseconds and a periodic loop on absolute deadlines
//! (`clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)`): each deadline is the start plus a whole
//! number of periods, so a late wake-up never shifts the ones after it (no drift).

/// Nanoseconds on `CLOCK_MONOTONIC`.
pub fn now_ns() -> u64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `ts` is a valid timespec to write; CLOCK_MONOTONIC always exists on Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// Sleep until `deadline_ns` on `CLOCK_MONOTONIC` (returns at once if it has passed). Signals
/// that interrupt the sleep resume it: the deadline is absolute.
pub fn sleep_until_ns(deadline_ns: u64) {
    let ts = libc::timespec { tv_sec: (deadline_ns / 1_000_000_000) as libc::time_t, tv_nsec: (deadline_ns % 1_000_000_000) as libc::c_long };
    loop {
        // SAFETY: `ts` is a valid timespec; the remaining-time pointer may be null with TIMER_ABSTIME.
        let r = unsafe { libc::clock_nanosleep(libc::CLOCK_MONOTONIC, libc::TIMER_ABSTIME, &ts, std::ptr::null_mut()) };
        if r != libc::EINTR {
            return;
        }
    }
}

/// A loop of fixed period on absolute deadlines.
#[derive(Debug, Clone, Copy)]
pub struct Periodic {
    start_ns: u64,
    period_ns: u64,
    /// Index of the next deadline.
    k: u64,
}

impl Periodic {
    /// Deadlines at start + k * period for k = 1, 2, ...; the start is now. A period under
    /// 1 ns is 1 ns.
    pub fn new(period_ns: u64) -> Periodic {
        Periodic { start_ns: now_ns(), period_ns: period_ns.max(1), k: 0 }
    }

    pub fn period_ns(&self) -> u64 {
        self.period_ns
    }

    /// The deadline of the next wake-up.
    pub fn next_deadline_ns(&self) -> u64 {
        self.start_ns + (self.k + 1) * self.period_ns
    }

    /// Sleep until the next deadline; returns how late the thread runs after it.
    pub fn wait(&mut self) -> Wake {
        let deadline = self.next_deadline_ns();
        self.k += 1;
        let slept = now_ns() < deadline;
        sleep_until_ns(deadline);
        Wake { late_ns: now_ns().saturating_sub(deadline), slept }
    }
}

/// One wake-up of a [`Periodic`] loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Wake {
    /// How late after the deadline the thread runs, ns.
    pub late_ns: u64,
    /// The deadline was still ahead when the loop went to sleep: `late_ns` is the system's
    /// wake-up latency. Otherwise the loop's own work ran past it (an overrun) and `late_ns`
    /// is that overrun's debt.
    pub slept: bool,
}
