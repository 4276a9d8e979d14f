//! SCHED_FIFO priorities and locked memory, where the system permits them. Without the
//! privilege (no CAP_SYS_NICE or RLIMIT_RTPRIO, no CAP_IPC_LOCK) the calls fail and the loops
//! run the same at normal priority; the caller says so in one line.

/// The servo thread's SCHED_FIFO priority (1 to 99; the kernel's own threaded interrupts run
/// at 50, so the servo preempts them as a PREEMPT_RT set-up would have it).
pub const SERVO_PRIORITY: i32 = 80;
/// The modelling thread's: below the servo, above every normal thread.
pub const MODEL_PRIORITY: i32 = 70;

/// Put the calling thread under SCHED_FIFO at `priority`. The error is the system's.
pub fn set_fifo(priority: i32) -> Result<(), String> {
    let param = libc::sched_param { sched_priority: priority };
    // SAFETY: pthread_self is the calling thread; `param` is a valid sched_param.
    let r = unsafe { libc::pthread_setschedparam(libc::pthread_self(), libc::SCHED_FIFO, &param) };
    if r == 0 {
        Ok(())
    } else {
        Err(format!("SCHED_FIFO priority {priority}: {}", std::io::Error::from_raw_os_error(r)))
    }
}

/// Lock the process's present and future memory (no page faults on the servo's path).
pub fn lock_memory() -> Result<(), String> {
    // SAFETY: mlockall takes flags only.
    let r = unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) };
    if r == 0 {
        Ok(())
    } else {
        Err(format!("mlockall: {}", std::io::Error::last_os_error()))
    }
}

/// Can a thread of this process take SCHED_FIFO? Tried on a short-lived thread of its own.
pub fn fifo_permitted() -> Result<(), String> {
    std::thread::spawn(|| set_fifo(MODEL_PRIORITY)).join().unwrap_or_else(|_| Err("the probe thread panicked".into()))
}

/// Lock memory and check for SCHED_FIFO; the one warning line to print when either is
/// refused, None when both are granted.
pub fn prepare() -> Option<String> {
    let fifo = fifo_permitted();
    let mlock = lock_memory();
    match (fifo, mlock) {
        (Ok(()), Ok(())) => None,
        (f, m) => {
            let why: Vec<String> = [f.err(), m.err()].into_iter().flatten().collect();
            Some(format!("warning: real-time scheduling not permitted ({}); the loops run at normal priority and their timing shows it", why.join("; ")))
        }
    }
}
