//! What several examples share: the test sites of the diagram benchmarks
//! and a CPU clock. (Not an example itself: Cargo only builds
//! `examples/*.rs` and `examples/*/main.rs`.)
#![allow(dead_code)] // each example uses part of it

#[path = "../../tests/common/sites.rs"]
mod sites;
#[allow(unused_imports)] // each example or test uses part of it
pub use sites::{lattice_sites, random_sites};

/// User + system CPU seconds of this process so far (Linux; 0 elsewhere).
pub fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the parenthesized command name; utime and stime are the
    // 14th and 15th fields of the line (the 12th and 13th after it).
    let rest = stat.rsplit_once(')').map(|(_, r)| r).unwrap_or("");
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |k: usize| {
        fields
            .get(k)
            .and_then(|f| f.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    (ticks(11) + ticks(12)) / 100.0
}

/// Configures mimalloc as the `trustcov` binary does (freed memory stays
/// mapped: `mi_option_purge_delay`, index 15, set to -1), so that a step
/// measured here costs what it costs in `trustcov run`.
pub fn keep_freed_memory() {
    // SAFETY: a plain setter of a global option, before any thread starts.
    unsafe { libmimalloc_sys::mi_option_set(15, -1) }
}
