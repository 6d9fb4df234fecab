//! A cache hint: asking the processor for memory that will be read soon.

/// Asks the processor to bring the line holding `*p` into its caches: a
/// hint that reads nothing and never faults (no effect off x86-64).
#[inline(always)]
pub fn prefetch<T>(p: *const T) {
    // SAFETY: a prefetch reads no memory and cannot fault, whatever the
    // address; SSE is part of every x86-64 processor.
    #[cfg(target_arch = "x86_64")]
    unsafe {
        core::arch::x86_64::_mm_prefetch::<{ core::arch::x86_64::_MM_HINT_T0 }>(p.cast())
    };
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}
