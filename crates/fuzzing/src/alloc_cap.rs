//! A global allocator that refuses to hold more than a fixed number of live bytes, so that an
//! input which makes a reader allocate far beyond what it contains fails loudly — Rust aborts
//! with "memory allocation of N bytes failed", which libFuzzer records as a crash and saves —
//! instead of passing unnoticed because the peak was brief. (libFuzzer's own `-malloc_limit_mb`
//! needs a sanitizer's allocator hooks, and `-rss_limit_mb` samples the RSS once a second.)
//! It also keeps the peak of live bytes, which the corpus replay test checks per input.
//!
//! Install it in a binary or test crate with
//! `#[global_allocator] static ALLOC: CappedAllocator = CappedAllocator::new(LIMIT);`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The system allocator with a cap on live bytes and a record of their peak.
pub struct CappedAllocator {
    limit: usize,
    live: AtomicUsize,
    peak: AtomicUsize,
}

impl CappedAllocator {
    pub const fn new(limit: usize) -> Self {
        Self {
            limit,
            live: AtomicUsize::new(0),
            peak: AtomicUsize::new(0),
        }
    }

    /// Bytes allocated and not yet freed.
    pub fn live(&self) -> usize {
        self.live.load(Ordering::Relaxed)
    }

    /// The largest `live()` since the last `reset_peak`.
    pub fn peak(&self) -> usize {
        self.peak.load(Ordering::Relaxed)
    }

    /// Starts a new peak measurement from the bytes live now.
    pub fn reset_peak(&self) {
        self.peak.store(self.live(), Ordering::Relaxed);
    }

    /// Reserves `size` more live bytes, or refuses when that would pass the limit.
    fn reserve(&self, size: usize) -> bool {
        let before = self.live.fetch_add(size, Ordering::Relaxed);
        let after = before.saturating_add(size);
        if after > self.limit {
            self.live.fetch_sub(size, Ordering::Relaxed);
            return false;
        }
        self.peak.fetch_max(after, Ordering::Relaxed);
        true
    }

    /// Reserves `size` bytes and allocates them with `allocate`, or returns null (releasing the
    /// reservation) when either refuses.
    fn counted(&self, size: usize, allocate: impl FnOnce() -> *mut u8) -> *mut u8 {
        if !self.reserve(size) {
            return std::ptr::null_mut();
        }
        let p = allocate();
        if p.is_null() {
            self.release(size);
        }
        p
    }

    fn release(&self, size: usize) {
        self.live.fetch_sub(size, Ordering::Relaxed);
    }
}

// SAFETY: every call is forwarded to `System` with the caller's layout and pointer unchanged;
// refusing an allocation returns null, which `GlobalAlloc` permits.
unsafe impl GlobalAlloc for CappedAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: forwarded with the caller's layout (non-zero size, as `alloc` requires).
        self.counted(layout.size(), || unsafe { System.alloc(layout) })
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as in `alloc`.
        self.counted(layout.size(), || unsafe { System.alloc_zeroed(layout) })
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by `System` with `layout` (through this allocator).
        unsafe { System.dealloc(ptr, layout) };
        self.release(layout.size());
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let old = layout.size();
        if new_size > old && !self.reserve(new_size - old) {
            return std::ptr::null_mut();
        }
        // SAFETY: `ptr` and `layout` come from this allocator, as `realloc` requires.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if p.is_null() {
            if new_size > old {
                self.release(new_size - old);
            }
        } else if new_size < old {
            self.release(old - new_size);
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A second block that would pass the cap is refused (null), freeing makes room again, and
    /// the peak remembers the most live at once; growing by realloc counts against the cap too.
    #[test]
    fn refuses_beyond_the_cap_and_tracks_the_peak() {
        let cap = CappedAllocator::new(1000);
        let layout = Layout::from_size_align(600, 8).unwrap();
        // SAFETY: each pointer is freed once with the layout it was allocated with.
        unsafe {
            let a = cap.alloc(layout);
            assert!(!a.is_null());
            assert!(
                cap.alloc(layout).is_null(),
                "1200 bytes live would pass the cap"
            );
            assert_eq!(cap.live(), 600);
            assert!(cap.realloc(a, layout, 1001).is_null());
            let a = cap.realloc(a, layout, 900);
            assert!(!a.is_null());
            assert_eq!((cap.live(), cap.peak()), (900, 900));
            cap.dealloc(a, Layout::from_size_align(900, 8).unwrap());
            assert_eq!(cap.live(), 0);
            cap.reset_peak();
            let b = cap.alloc_zeroed(layout);
            assert!(!b.is_null() && *b == 0);
            assert_eq!(cap.peak(), 600);
            cap.dealloc(b, layout);
        }
    }
}
