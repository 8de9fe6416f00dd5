//! The per-step geometric pipeline: power diagram of n random sites with
//! random weights (all cells and neighbor edges), then mass, centroid and
//! second moment of every cell under the uniform density, on all cores; and
//! the cost of the moments alone under each kind of density; the diagram
//! warm-started from the previous step's against the cold one.
//!
//! `cargo bench -p trustcov --bench pipeline` (`-- warm` for the warm start
//! alone; `TRUSTCOV_BENCH_1E6=1` adds n = 1e6 to it)

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};

// The allocator the `trustcov` binary uses (docs/performance.md has the
// figures with the system allocator too).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use trustcov::density::{Density, GaussianComponent, GaussianMixture, Raster, Uniform};
use trustcov::geometry::{
    power_diagram, power_diagram_warm, power_diagram_with_values, PowerDiagram, Site,
};
use trustcov::model::cost::cost_h_warm;
use trustcov::model::cost_h;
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
                        .par_cells()
                        .zip(sites.par_iter())
                        .map(|(cell, site)| density.moments(cell.vertices, site.position))
                        .collect();
                    (diagram, moments)
                })
            },
        );
        // The same job with each cell's moments computed right after the
        // cell, on its thread (what the peer benchmark times).
        group.bench_with_input(
            BenchmarkId::new("diagram+moments-fused", n),
            &sites,
            |b, sites| {
                b.iter(|| {
                    power_diagram_with_values(sites, &q, |i, vertices| {
                        density.moments(vertices, sites[i].position)
                    })
                })
            },
        );
        group.bench_with_input(BenchmarkId::new("diagram", n), &sites, |b, sites| {
            b.iter(|| power_diagram(sites, &q))
        });
    }
    group.finish();
}

/// Sites scaled from the unit square to [0,10]^2 (weights scaled with the
/// squared length), and their diagram.
fn diagram_on_ten_box(n: usize, seed: u64) -> (Vec<Site>, PowerDiagram) {
    let q = ConvexPolygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap();
    let sites: Vec<Site> = random_sites(n, seed)
        .into_iter()
        .map(|s| Site::new(s.position * 10.0, s.weight * 100.0))
        .collect();
    let diagram = power_diagram(&sites, &q);
    (sites, diagram)
}

/// Scenario C's density: two Gaussians (sigma 1.5, peak 1) on a floor of 0.05.
fn two_gaussians() -> GaussianMixture {
    GaussianMixture::new(
        0.05,
        vec![
            GaussianComponent::isotropic(Vec2::new(7.5, 7.5), 1.5, 1.0).unwrap(),
            GaussianComponent::isotropic(Vec2::new(2.5, 2.5), 1.5, 1.0).unwrap(),
        ],
    )
    .unwrap()
}

/// Benchmarks the total mass of every cell under each density.
fn bench_cell_moments(
    c: &mut Criterion,
    group_name: &str,
    (sites, diagram): &(Vec<Site>, PowerDiagram),
    densities: &[(&str, &dyn Density)],
) {
    let mut group = c.benchmark_group(group_name);
    group.throughput(Throughput::Elements(sites.len() as u64));
    for &(name, density) in densities {
        group.bench_function(name, |b| {
            b.iter(|| {
                diagram
                    .cells()
                    .zip(sites)
                    .map(|(cell, site)| density.moments(cell.vertices, site.position).mass)
                    .sum::<f64>()
            })
        });
    }
    group.finish();
}

/// Moments of every cell of a 1,000-site diagram on [0,10]^2 under each
/// density kind (what one step of a simulation pays for integration), and of
/// the ten big cells (area ~10) of a 10-site diagram under the mixture (the
/// cells of a small swarm, where most cells take the polar reduction).
fn moments_by_density(c: &mut Criterion) {
    let mixture = two_gaussians();
    let values: Vec<f64> = (0..256 * 256).map(|k| 1.0 + (k % 7) as f64).collect();
    let raster = Raster::new(256, 256, Vec2::new(0.0, 0.0), Vec2::new(10.0, 10.0), values).unwrap();
    bench_cell_moments(
        c,
        "moments-1000-cells",
        &diagram_on_ten_box(1_000, 11),
        &[
            ("uniform", &Uniform::default()),
            ("gaussian-mixture-2", &mixture),
            ("raster-256", &raster),
        ],
    );
    bench_cell_moments(
        c,
        "moments-10-cells",
        &diagram_on_ten_box(10, 13),
        &[("gaussian-mixture-2", &mixture)],
    );
}

/// Where site k of a layout goes.
type Placement = Box<dyn Fn(usize) -> Vec2>;

/// 1e5 sites in degenerate layouts on [0,10]^2: in a row, on a circle, in
/// a zig-zag of two rows 0.1 apart, in two tight clusters in opposite
/// corners (before the search fix, a row of 1e4 sites took over 2 minutes).
fn degenerate_layouts(c: &mut Criterion) {
    let q = ConvexPolygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap();
    const N: usize = 100_000;
    let n = N;
    fn t(k: usize) -> f64 {
        (k as f64 + 0.5) / N as f64
    }
    let layouts: [(&str, Placement); 4] = [
        ("collinear", Box::new(|k| Vec2::new(10.0 * t(k), 5.0))),
        (
            "circle",
            Box::new(|k| {
                let a = std::f64::consts::TAU * t(k);
                Vec2::new(5.0 + 4.0 * a.cos(), 5.0 + 4.0 * a.sin())
            }),
        ),
        (
            "zigzag",
            Box::new(|k| Vec2::new(10.0 * t(k), 5.0 + 0.1 * (k % 2) as f64)),
        ),
        (
            "two-clusters",
            Box::new(|k| {
                let c = if k % 2 == 0 { 0.5 } else { 9.5 };
                let u = t(k);
                Vec2::new(
                    c + 1e-3 * (u * 7919.0).fract(),
                    c + 1e-3 * (u * 104_729.0).fract(),
                )
            }),
        ),
    ];
    let mut group = c.benchmark_group("degenerate");
    group.sample_size(10);
    group.throughput(Throughput::Elements(n as u64));
    for (name, place) in &layouts {
        let sites: Vec<Site> = (0..n).map(|k| Site::new(place(k), 0.0)).collect();
        group.bench_with_input(BenchmarkId::new(*name, n), &sites, |b, sites| {
            b.iter(|| power_diagram(sites, &q))
        });
    }
    group.finish();
}

/// The sites of [`random_sites`] after one simulator step: every site moved
/// by up to 1e-3 of the mean spacing in each coordinate, its weight by up to
/// 1e-3 of the mean cell area.
fn stepped(sites: &[Site], seed: u64) -> Vec<Site> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = sites.len() as f64;
    let step = 1e-3 / n.sqrt();
    sites
        .iter()
        .map(|s| {
            let p =
                s.position + Vec2::new(rng.gen_range(-step..=step), rng.gen_range(-step..=step));
            Site::new(
                Vec2::new(p.x.clamp(0.0, 1.0), p.y.clamp(0.0, 1.0)),
                s.weight + rng.gen_range(-1.0..=1.0) * 1e-3 / n,
            )
        })
        .collect()
}

/// One simulator step's two diagrams, cold and warm-started: the power
/// diagram of the moved sites (warm: from the diagram before the step) and
/// H's Voronoi cells (warm: from the power diagram of the same positions).
fn warm_start(c: &mut Criterion) {
    let q = ConvexPolygon::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
    let density = Uniform::default();
    let mut group = c.benchmark_group("warm");
    let mut sizes = vec![10_000usize, 100_000];
    if std::env::var_os("TRUSTCOV_BENCH_1E6").is_some() {
        sizes.push(1_000_000);
    }
    for n in sizes {
        let before = random_sites(n, 7);
        let after = stepped(&before, 8);
        let previous = power_diagram(&before, &q);
        let now = power_diagram(&after, &q);
        let positions: Vec<Vec2> = after.iter().map(|s| s.position).collect();
        group.throughput(Throughput::Elements(n as u64));
        group.sample_size(if n >= 100_000 { 10 } else { 20 });
        group.bench_function(BenchmarkId::new("diagram cold", n), |b| {
            b.iter(|| power_diagram(&after, &q))
        });
        group.bench_function(BenchmarkId::new("diagram warm", n), |b| {
            b.iter(|| power_diagram_warm(&after, &q, &previous))
        });
        group.bench_function(BenchmarkId::new("H cold", n), |b| {
            b.iter(|| cost_h(&positions, &q, &density))
        });
        group.bench_function(BenchmarkId::new("H warm", n), |b| {
            b.iter(|| cost_h_warm(&positions, &q, &density, &now))
        });
    }
    group.finish();
}

criterion_group!(
    benches,
    pipeline,
    moments_by_density,
    degenerate_layouts,
    warm_start
);
criterion_main!(benches);
