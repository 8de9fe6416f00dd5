//! The test sites of the diagram benchmarks, shared by the examples
//! (`examples/common`) and the integration tests (`tests/common`), which
//! include this file by path, as does the peer benchmark
//! (`bench/peers/trustcov-peer`).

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

/// A `side` x `side` lattice of unweighted sites at the centres of the
/// cells of the unit square's grid (four cells meet at every interior
/// vertex).
pub fn lattice_sites(side: usize) -> Vec<Site> {
    (0..side * side)
        .map(|k| {
            let (a, b) = ((k % side) as f64, (k / side) as f64);
            Site::new(
                Vec2::new((a + 0.5) / side as f64, (b + 0.5) / side as f64),
                0.0,
            )
        })
        .collect()
}
