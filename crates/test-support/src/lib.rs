//! # plate-test-support
//!
//! Helpers for the workspace's tests (a dev-dependency only; nothing in a
//! product crate depends on it).
//!
//! [`CountingAllocator`] is the one counting global allocator of the
//! "allocates nothing" tests: it forwards every call to the system allocator
//! unchanged and, while counting is switched on *for the calling thread*,
//! counts each allocation and reallocation. Counting per thread keeps the
//! test harness's and helper threads' allocations out of the count.
//!
//! ```ignore
//! use plate_test_support::{CountingAllocator, allocations, set_counting};
//!
//! #[global_allocator]
//! static GLOBAL: CountingAllocator = CountingAllocator;
//!
//! set_counting(true);
//! let sp = controller.update(obs, &plate, tick); // the code under test
//! set_counting(false);
//! assert_eq!(allocations(), 0);
//! ```
#![allow(unsafe_code)] // a global allocator is an `unsafe impl`

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    // `const` initialisers: reading them never allocates (no lazy set-up),
    // which an allocator's own bookkeeping must not do.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<u64> = const { Cell::new(0) };
}

/// A global allocator that forwards to [`System`] and counts the calling
/// thread's allocations while [`set_counting`] is on. Install it in a test
/// binary with `#[global_allocator]`.
#[derive(Debug, Clone, Copy, Default)]
pub struct CountingAllocator;

#[inline]
fn bump() {
    if COUNTING.with(Cell::get) {
        COUNT.with(|c| c.set(c.get() + 1));
    }
}

// SAFETY: every method forwards to the system allocator with the caller's
// arguments unchanged; the only extra work is a thread-local counter that
// never allocates.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Switches counting on or off for the calling thread.
pub fn set_counting(on: bool) {
    COUNTING.with(|c| c.set(on));
}

/// The calling thread's count of allocations (and reallocations) made while
/// counting was on, since the last [`reset_allocations`].
pub fn allocations() -> u64 {
    COUNT.with(Cell::get)
}

/// Sets the calling thread's count back to zero.
pub fn reset_allocations() {
    COUNT.with(|c| c.set(0));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[global_allocator]
    static GLOBAL: CountingAllocator = CountingAllocator;

    #[test]
    fn counts_only_while_on_and_only_this_thread() {
        reset_allocations();
        set_counting(true);
        let v: Vec<u64> = Vec::with_capacity(8);
        set_counting(false);
        assert_eq!(allocations(), 1, "one Vec, one allocation");
        let w = String::from("not counted");
        assert_eq!(allocations(), 1, "counted while off");
        let other = std::thread::spawn(|| {
            set_counting(true);
            let x = String::from("counted there");
            set_counting(false);
            (allocations(), x.len())
        })
        .join()
        .unwrap();
        assert_eq!(other, (1, 13), "the other thread counts its own");
        assert_eq!(
            allocations(),
            1,
            "another thread's allocations counted here"
        );
        drop((v, w));
    }
}
