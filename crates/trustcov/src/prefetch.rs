//! Cache hints: asking the processor to start loading memory that will be
//! read soon, where the addresses follow no pattern its own prefetchers see
//! (robots' indices are in no spatial order, cells come in bucket order).

/// Asks the CPU to start loading the cache line holding `p` into its
/// caches. A hint: no effect on any result, and a no-op off x86-64.
#[inline(always)]
pub(crate) fn prefetch<T>(p: *const T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch never faults, whatever the address, and changes no
    // state the program can observe; SSE, which provides it, is part of
    // every x86-64 target.
    unsafe {
        core::arch::x86_64::_mm_prefetch::<{ core::arch::x86_64::_MM_HINT_T0 }>(p.cast())
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}

/// [`prefetch`] of every 64-byte cache line that holds part of `s` (a
/// slice need not start at a line: 24 bytes can span two).
#[inline(always)]
pub(crate) fn prefetch_slice<T>(s: &[T]) {
    let size = std::mem::size_of_val(s);
    if size == 0 {
        return;
    }
    let p = s.as_ptr().cast::<u8>();
    let into_line = p as usize % 64;
    let lines = (into_line + size).div_ceil(64);
    let first_line = p.wrapping_sub(into_line);
    for k in 0..lines {
        prefetch(first_line.wrapping_add(64 * k));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefetching_any_slice_is_only_a_hint() {
        // Empty, unaligned, spanning two lines, and long: nothing to
        // observe but that it neither faults nor changes the data.
        let data: Vec<f64> = (0..100).map(f64::from).collect();
        prefetch_slice(&data[..0]);
        prefetch_slice(&data[7..10]);
        prefetch_slice(&data[3..100]);
        prefetch(data.as_ptr().wrapping_add(1 << 40));
        assert!(data.iter().enumerate().all(|(k, &x)| x == k as f64));
    }
}
