//! Power diagram of n random weighted sites in the unit square, with the
//! statistics of its cells and the time per diagram.
//!
//! `cargo run --release -p trustcov --example random_diagram -- 100000 10`
//! (a third argument `clustered` puts 90% of the sites in a small Gaussian
//! blob; a fourth, `unweighted`, makes every weight 0).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::time::Instant;
use trustcov::density::{Density, Uniform};
use trustcov::geometry::power_diagram;
use trustcov::ConvexPolygon;

mod common;

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let repeats: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(5);
    let clustered = args.next().as_deref() == Some("clustered");
    let unweighted = args.next().as_deref() == Some("unweighted");
    let q = ConvexPolygon::rectangle(0.0, 0.0, 1.0, 1.0).expect("unit square");
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let sites = common::random_sites(n, clustered, !unweighted, &mut rng);
    let density = Uniform::default();
    let start = Instant::now();
    let mut diagram = power_diagram(&sites, &q);
    let mut mass = 0.0;
    for _ in 0..repeats {
        diagram = power_diagram(&sites, &q);
        mass = diagram
            .cells()
            .zip(&sites)
            .map(|(c, s)| density.moments(c.vertices, s.position).mass)
            .sum::<f64>();
    }
    let per = start.elapsed().as_secs_f64() / (repeats + 1) as f64;
    let vertices: usize = diagram.cells().map(|c| c.vertices.len()).sum();
    let edges: usize = diagram.cells().map(|c| c.neighbors.len()).sum();
    println!(
        "n = {n}: {:.4} s per diagram; {} empty cells; {:.2} vertices and {:.2} neighbors per cell; total mass {mass:.15}",
        per,
        diagram.empty_cell_count(),
        vertices as f64 / n as f64,
        edges as f64 / n as f64,
    );
}
