//! The per-step geometric pipeline: power diagram of n random sites with
//! random weights (all cells and neighbour edges), then mass, centroid and
//! second moment of every cell under the uniform density, on all cores.
//!
//! `cargo bench -p trustcov --bench pipeline`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use trustcov::density::{Density, Uniform};
use trustcov::geometry::{power_diagram, Site};
use trustcov::{ConvexPolygon, Vec2};

/// n sites uniform in the unit square, with weights uniform in
/// [0, 0.5 / n] (half the mean cell area: the weights reshape cells without
/// emptying most of them, as trust weights do in a running swarm).
fn random_sites(n: usize, seed: u64) -> Vec<Site> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            Site::new(
                Vec2::new(rng.gen::<f64>(), rng.gen::<f64>()),
                rng.gen::<f64>() * 0.5 / n as f64,
            )
        })
        .collect()
}

fn pipeline(c: &mut Criterion) {
    let q = ConvexPolygon::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
    let density = Uniform::default();
    let mut group = c.benchmark_group("pipeline");
    for n in [1_000usize, 10_000, 100_000] {
        let sites = random_sites(n, 7);
        group.throughput(Throughput::Elements(n as u64));
        if n >= 100_000 {
            group.sample_size(20);
        }
        group.bench_with_input(
            BenchmarkId::new("diagram+moments", n),
            &sites,
            |b, sites| {
                b.iter(|| {
                    let diagram = power_diagram(sites, &q);
                    let moments: Vec<_> = diagram
                        .cells
                        .par_iter()
                        .zip(sites.par_iter())
                        .map(|(cell, site)| density.moments(&cell.vertices, site.position))
                        .collect();
                    (diagram, moments)
                })
            },
        );
        group.bench_with_input(BenchmarkId::new("diagram", n), &sites, |b, sites| {
            b.iter(|| power_diagram(sites, &q))
        });
    }
    group.finish();
}

criterion_group!(benches, pipeline);
criterion_main!(benches);
