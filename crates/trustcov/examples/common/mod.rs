//! What several examples share: the test sites of the diagram benchmarks
//! and a CPU clock. (Not an example itself: Cargo only builds
//! `examples/*.rs` and `examples/*/main.rs`.)
#![allow(dead_code)] // each example uses part of it

use rand::Rng;
use trustcov::geometry::Site;
use trustcov::Vec2;

/// `n` sites in the unit square: uniform, or (`clustered`) nine in ten in a
/// Gaussian blob around (0.3, 0.6) of sigma 0.02 (Box-Muller, clamped into
/// the square); weights uniform in [0, 0.5 / n) when `weighted`, else 0.
/// The draws come from `rng` in the same order either way.
pub fn random_sites(n: usize, clustered: bool, weighted: bool, rng: &mut impl Rng) -> Vec<Site> {
    (0..n)
        .map(|k| {
            let position = if clustered && k % 10 != 0 {
                let (u, v): (f64, f64) = (rng.gen::<f64>().max(1e-300), rng.gen());
                let r = 0.02 * (-2.0 * u.ln()).sqrt();
                let a = std::f64::consts::TAU * v;
                Vec2::new(
                    (0.3 + r * a.cos()).clamp(0.0, 1.0),
                    (0.6 + r * a.sin()).clamp(0.0, 1.0),
                )
            } else {
                Vec2::new(rng.gen(), rng.gen())
            };
            let w = rng.gen::<f64>() * 0.5 / n as f64;
            Site::new(position, if weighted { w } else { 0.0 })
        })
        .collect()
}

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
