//! Large lookup tables backed by transparent huge pages where the kernel offers them.
//!
//! An environment map's tables are read at random (one cell per light sample), so nearly every
//! access misses the TLB as well as the caches; with 4 KiB pages a 2048 × 1024 map spans tens of
//! thousands of pages, and under virtualisation each page walk is itself a chain of memory
//! accesses. With 2 MiB pages the same tables fit a few dozen TLB entries. Linux's
//! `transparent_hugepage=madvise` (a common default) grants huge pages only to regions marked
//! `MADV_HUGEPAGE`, which is what [`vec_with`] does before the table is first written. Elsewhere
//! (other systems, THP disabled, small tables) it is an ordinary `Vec`.

/// Tables smaller than this stay on ordinary pages.
const MIN_BYTES: usize = 4 << 20;
const HUGE_PAGE: usize = 2 << 20;

/// A vector of `n` elements made by `f(k)` for k = 0 … n − 1, its storage marked for huge
/// pages first when it is large.
pub fn vec_with<T>(n: usize, f: impl FnMut(usize) -> T) -> Vec<T> {
    let mut v = with_capacity(n);
    v.extend((0..n).map(f));
    v
}

/// An empty vector with room for `n` elements, its storage marked for huge pages when large
/// (fill it without growing past `n`, or the storage moves to ordinary pages).
pub fn with_capacity<T>(n: usize) -> Vec<T> {
    let mut v: Vec<T> = Vec::with_capacity(n);
    advise(v.as_mut_ptr().cast(), n * std::mem::size_of::<T>());
    v
}

#[cfg(target_os = "linux")]
fn advise(ptr: *mut u8, bytes: usize) {
    if bytes < MIN_BYTES {
        return;
    }
    let start = (ptr as usize).next_multiple_of(HUGE_PAGE);
    let end = (ptr as usize + bytes) & !(HUGE_PAGE - 1);
    if end > start {
        // SAFETY: the range lies inside this vector's own allocation; MADV_HUGEPAGE only
        // changes how the kernel backs it (contents are untouched, nothing is written yet), and
        // a failure (e.g. THP unavailable) leaves ordinary pages.
        unsafe {
            libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
        }
    }
}

#[cfg(not(target_os = "linux"))]
fn advise(_ptr: *mut u8, _bytes: usize) {}

/// Asks the CPU to start loading the cache line of `r` (no effect off x86-64).
#[inline(always)]
pub fn prefetch<T>(r: &T) {
    // SAFETY: a prefetch is a hint that never faults nor changes memory (and the pointer comes
    // from a reference); SSE, the intrinsic's target feature, is part of every x86-64 CPU.
    #[cfg(target_arch = "x86_64")]
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
            (r as *const T).cast::<i8>(),
        );
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = r;
}

#[cfg(test)]
mod tests {
    #[test]
    fn contents_are_the_generator_values() {
        for n in [0usize, 3, 1 << 21] {
            let v = super::vec_with(n, |k| k as u32 * 3);
            assert_eq!(v.len(), n);
            assert!(v.iter().enumerate().all(|(k, &x)| x == k as u32 * 3));
        }
    }
}
