//! What the real-time executor needs from the system and measures of itself: the monotonic
//! clock and absolute-deadline sleeps ([`clock`]), SCHED_FIFO priorities and locked memory
//! where the system permits them ([`privileges`]), latency histograms that never allocate
//! ([`histogram`]), and a count of the allocations a thread makes ([`alloc_count`]).

pub mod alloc_count;
pub mod clock;
pub mod histogram;
pub mod privileges;
