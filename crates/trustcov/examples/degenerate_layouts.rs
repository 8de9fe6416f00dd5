//! Times the power diagram of degenerate site layouts (sites in a row, on a
//! circle, in a zig-zag, in two tight clusters far apart) and reports the
//! work of its candidate search: candidates per cell (mean, max), index
//! regions per cell, and the cells certified with the relaxed tolerance of
//! an expensive search (`DiagramStats::relaxed_cells`). Then the same for
//! non-degenerate controls (uniform and clustered random sites, with and
//! without weights; a square lattice), where no cell may be relaxed.
//!
//! `cargo run --release -p trustcov --example degenerate_layouts -- 100000`

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::time::Instant;
use trustcov::geometry::{power_diagram_with_stats, Site};
use trustcov::{ConvexPolygon, Vec2};

mod common;

/// Prints one line: time, area, work counts.
fn report(name: &str, sites: &[Site], q: &ConvexPolygon) {
    let n = sites.len();
    let start = Instant::now();
    let (d, stats) = power_diagram_with_stats(sites, q);
    println!(
        "{name:>18} n={n}: {:.3} s, total area / |Q| - 1 = {:.1e}, candidates per cell {:.1} (max {}), regions per cell {:.1}, vertices examined per cell {:.0}, relaxed cells {}",
        start.elapsed().as_secs_f64(),
        d.total_area() / q.area() - 1.0,
        stats.candidates_examined as f64 / n as f64,
        stats.max_candidates_per_cell,
        stats.regions_examined as f64 / n as f64,
        stats.vertices_examined as f64 / n as f64,
        stats.relaxed_cells,
    );
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10_000);
    let q = ConvexPolygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap();
    let t = |k: usize| (k as f64 + 0.5) / n as f64;
    let layouts: Vec<(&str, Vec<Site>)> = vec![
        (
            "collinear",
            (0..n)
                .map(|k| Site::new(Vec2::new(10.0 * t(k), 5.0), 0.0))
                .collect(),
        ),
        (
            "circle",
            (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * t(k);
                    Site::new(Vec2::new(5.0 + 4.0 * a.cos(), 5.0 + 4.0 * a.sin()), 0.0)
                })
                .collect(),
        ),
        (
            "zigzag",
            (0..n)
                .map(|k| Site::new(Vec2::new(10.0 * t(k), 5.0 + 0.1 * (k % 2) as f64), 0.0))
                .collect(),
        ),
        (
            "two-clusters",
            (0..n)
                .map(|k| {
                    let c = if k % 2 == 0 { 0.5 } else { 9.5 };
                    let u = t(k);
                    Site::new(
                        Vec2::new(
                            c + 1e-3 * (u * 7919.0).fract(),
                            c + 1e-3 * (u * 104729.0).fract(),
                        ),
                        0.0,
                    )
                })
                .collect(),
        ),
    ];
    for (name, sites) in &layouts {
        report(name, sites, &q);
    }
    // The circle with sites inside it: one at its centre (whose cell is an
    // n-gon), two near it, one heavy one, and a second circle of half the
    // radius around it.
    let circle = &layouts[1].1;
    let centre = Site::new(Vec2::new(5.0, 5.0), 0.0);
    let with = |extra: &[Site]| -> Vec<Site> { circle.iter().chain(extra).copied().collect() };
    let inner: Vec<Site> = (0..n / 2)
        .map(|k| {
            let a = std::f64::consts::TAU * (k as f64 + 0.25) / (n / 2) as f64;
            Site::new(Vec2::new(5.0 + 2.0 * a.cos(), 5.0 + 2.0 * a.sin()), 0.0)
        })
        .chain([centre])
        .collect();
    for (name, sites) in [
        ("circle + centre", with(&[centre])),
        (
            "circle + 2 near",
            with(&[
                Site::new(Vec2::new(4.9, 5.0), 0.0),
                Site::new(Vec2::new(5.1, 5.0), 0.0),
            ]),
        ),
        (
            "circle + heavy",
            with(&[Site::new(Vec2::new(5.0, 5.0), 3.0)]),
        ),
        ("two circles + c", with(&inner)),
    ] {
        report(name, &sites, &q);
    }
    // Controls in the unit square (seed 7).
    let unit = ConvexPolygon::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
    for (name, clustered, weighted) in [
        ("uniform", false, false),
        ("uniform weighted", false, true),
        ("clustered", true, false),
        ("clustered weighted", true, true),
    ] {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let sites = common::random_sites(n, clustered, weighted, &mut rng);
        report(name, &sites, &unit);
    }
    let lattice = common::lattice_sites((n as f64).sqrt().ceil() as usize);
    report("lattice", &lattice, &unit);
}
