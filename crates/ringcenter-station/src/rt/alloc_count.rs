//! Counting the heap allocations a thread makes: the check that the servo thread does not
//! allocate. A binary installs [`CountingAllocator`] as its global allocator (the `ringcenter`
//! binary and the executor's tests do); a thread marks the stretches it wants counted with
//! [`counting`], which counts per thread. Without the allocator installed, [`installed`] is false and nothing is counted.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicBool, Ordering};

static INSTALLED: AtomicBool = AtomicBool::new(false);

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

/// The system allocator, counting allocations (and reallocations) made while the calling
/// thread is inside [`counting`].
pub struct CountingAllocator;

unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        System.alloc(layout)
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        System.alloc_zeroed(layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        System.realloc(ptr, layout, new_size)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
}

fn note() {
    INSTALLED.store(true, Ordering::Relaxed);
    // `try_with`: during thread teardown the flag is gone, and nothing is counted then.
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        let _ = COUNT.try_with(|c| c.set(c.get() + 1));
    }
}

/// Run `f` with this thread's allocations counted; returns its result and how many it made.
pub fn counting<R>(f: impl FnOnce() -> R) -> (R, u64) {
    let before = COUNT.with(Cell::get);
    let was = COUNTING.with(|c| c.replace(true));
    let r = f();
    COUNTING.with(|c| c.set(was));
    (r, COUNT.with(Cell::get) - before)
}

/// Run `f` with this thread's allocations not counted (a test harness inside a counted stretch).
pub fn not_counting<R>(f: impl FnOnce() -> R) -> R {
    let was = COUNTING.with(|c| c.replace(false));
    let r = f();
    COUNTING.with(|c| c.set(was));
    r
}

/// Has the counting allocator served any allocation (is it the global allocator)?
pub fn installed() -> bool {
    // Make sure at least one allocation has gone through whatever allocator is installed.
    drop(std::hint::black_box(Box::new(0u8)));
    INSTALLED.load(Ordering::Relaxed)
}
