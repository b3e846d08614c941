//! Test support for the "the step does not allocate" tests: [`Counting`], a global allocator
//! that counts allocations and reallocations made by the current thread while
//! [`count`] runs, and passes everything to the system allocator.
//!
//! Layer: test support, a dev-dependency only; imports nothing. Counting is per thread, so
//! the other tests of a binary, which run on their own threads, do not disturb a count.
//!
//! ```
//! #[global_allocator]
//! static A: alloc_counter::Counting = alloc_counter::Counting;
//!
//! let (v, n) = alloc_counter::count(|| vec![1u8; 16]);
//! assert_eq!((v.len(), n), (16, 1));
//! let (sum, n) = alloc_counter::count(|| v.iter().map(|&b| u32::from(b)).sum::<u32>());
//! assert_eq!((sum, n), (16, 0));
//! ```

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

/// Counts this thread's allocations while [`count`] runs; install it as the test binary's
/// `#[global_allocator]`.
pub struct Counting;

fn note() {
    // `try_with`: the allocator is also called while thread-locals are torn down.
    if COUNTING.try_with(Cell::get).unwrap_or(false) {
        let _ = COUNT.try_with(|n| n.set(n.get() + 1));
    }
}

// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Runs `f` and returns its result with the number of allocations and reallocations this
/// thread made meanwhile (0 unless [`Counting`] is the global allocator).
pub fn count<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let before = COUNT.with(Cell::get);
    let was = COUNTING.with(|c| c.replace(true));
    let r = f();
    COUNTING.with(|c| c.set(was));
    (r, COUNT.with(Cell::get) - before)
}
