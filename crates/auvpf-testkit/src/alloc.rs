//! A per-thread counting allocator: install it as the test binary's global allocator
//! and count what one thread allocates.
//!
//! ```ignore
//! #[global_allocator]
//! static GLOBAL: auvpf_testkit::alloc::Counting = auvpf_testkit::alloc::Counting;
//! let before = auvpf_testkit::alloc::thread_allocations();
//! // ... the code under test, on this thread ...
//! assert_eq!(auvpf_testkit::alloc::thread_allocations() - before, 0);
//! ```
//!
//! Only the current thread's allocations are counted: the test harness runs other
//! threads (its bookkeeping, output capture, other tests) whose allocations must not be
//! blamed on the code under test (a process-wide counter made the core's test flaky).
#![allow(unsafe_code)] // GlobalAlloc is an unsafe trait; this module only forwards to System.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// Forwards to [`System`], counting allocations and reallocations per thread.
pub struct Counting;

thread_local! {
    // `const` initialisation and no destructor: touching these never allocates, so the
    // allocator may use them.
    static THREAD_ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count_one() {
    // `try_with` fails only while the thread is being torn down; nothing is measured then.
    let _ = THREAD_ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

/// Allocations (and reallocations) made so far by the current thread.
pub fn thread_allocations() -> usize {
    THREAD_ALLOCATIONS.with(Cell::get)
}

/// Allocations the current thread makes while running `f`.
pub fn allocations_during<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = thread_allocations();
    let r = f();
    (thread_allocations() - before, r)
}

// SAFETY: every method forwards to System with the caller's arguments unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count_one();
        // SAFETY: forwarded (the caller's contract).
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count_one();
        // SAFETY: forwarded.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count_one();
        // SAFETY: forwarded.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}
