//! Transparent huge pages for large, freshly allocated buffers.
//!
//! A grid or mesh of a few megabytes is written once, straight after allocation, so each
//! 4 KiB page costs a page fault on first touch; on a shared Linux machine (memory cgroups)
//! that measured ~7 ms for 12 MB, against ~1 ms with 2 MiB pages. Where the kernel's
//! transparent huge pages are in `madvise` mode, [`advise_huge`] asks for them.

/// Huge page size on x86-64 and most arm64 kernels.
#[cfg(target_os = "linux")]
const HUGE: usize = 2 << 20;

/// Asks the kernel to back the whole 2 MiB-aligned pages inside `v`'s allocation (its
/// capacity, not only its length) with huge pages. Contents are unchanged; a no-op elsewhere
/// than Linux, for small buffers, or when the kernel refuses.
pub(crate) fn advise_huge<T>(v: &Vec<T>) {
    #[cfg(target_os = "linux")]
    {
        let start = v.as_ptr() as usize;
        let end = start + v.capacity() * std::mem::size_of::<T>();
        let (a, b) = (start.next_multiple_of(HUGE), end / HUGE * HUGE);
        if b > a {
            // SAFETY: [a, b) lies inside `v`'s allocation; MADV_HUGEPAGE only changes how
            // the kernel backs those pages, never their contents, and failure is harmless.
            unsafe {
                libc::madvise(a as *mut libc::c_void, b - a, libc::MADV_HUGEPAGE);
            }
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = v;
}
