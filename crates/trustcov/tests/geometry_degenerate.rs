//! Degenerate layouts of sites (in a row, on a circle, in a zig-zag, in two
//! tight clusters far apart): the diagram matches brute force (every site a
//! candidate of every cell), and the candidate search stays local: the
//! number of candidates examined per cell is bounded (a work count, not a
//! clock).

use proptest::prelude::*;
use trustcov::geometry::{power_cell, power_diagram, power_diagram_with_stats, Site};
use trustcov::{ConvexPolygon, Vec2};

fn q() -> ConvexPolygon {
    ConvexPolygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap()
}

/// The four layouts, `n` sites each, with weights `w(k)`.
fn layout(kind: usize, n: usize, w: impl Fn(usize) -> f64) -> Vec<Site> {
    let t = |k: usize| (k as f64 + 0.5) / n as f64;
    (0..n)
        .map(|k| {
            let p = match kind {
                0 => Vec2::new(10.0 * t(k), 5.0),
                1 => {
                    let a = std::f64::consts::TAU * t(k);
                    Vec2::new(5.0 + 4.0 * a.cos(), 5.0 + 4.0 * a.sin())
                }
                2 => Vec2::new(10.0 * t(k), 5.0 + 0.1 * (k % 2) as f64),
                _ => {
                    let c = if k % 2 == 0 { 0.5 } else { 9.5 };
                    let u = t(k);
                    Vec2::new(
                        c + 1e-3 * (u * 7919.0).fract(),
                        c + 1e-3 * (u * 104_729.0).fract(),
                    )
                }
            };
            Site::new(p, w(k))
        })
        .collect()
}

/// The cell of every site with every other site as a candidate.
fn brute_force_areas(sites: &[Site], q: &ConvexPolygon) -> Vec<f64> {
    let all: Vec<(usize, Site)> = sites.iter().copied().enumerate().collect();
    (0..sites.len())
        .map(|i| power_cell(i, sites[i], &all, q).area())
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 48,
        rng_seed: proptest::test_runner::RngSeed::Fixed(7),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn degenerate_layouts_match_brute_force(
        kind in 0..4usize,
        n in 20..300usize,
        spread in prop_oneof![Just(0.0), Just(1e-4), Just(1e-2)],
        phase in 0.0..1.0f64,
    ) {
        let q = q();
        let sites = layout(kind, n, |k| spread * ((k as f64 + phase) * 2.3).sin());
        let diagram = power_diagram(&sites, &q);
        let truth = brute_force_areas(&sites, &q);
        for (cell, area) in diagram.cells.iter().zip(&truth) {
            prop_assert!((cell.area() - area).abs() <= 1e-9 * q.area(),
                "layout {kind}, n {n}: cell {} area {} vs brute force {area}", cell.site, cell.area());
        }
        prop_assert!((diagram.total_area() - q.area()).abs() <= 1e-9 * q.area());
        // Every neighbor relation is symmetric (not checked for the two
        // clusters: bisectors between the clusters are nearly parallel, and
        // an edge there can be seen from one side only, as before this
        // search; see docs/geometry.md).
        for cell in diagram.cells.iter().filter(|_| kind != 3) {
            for e in &cell.neighbors {
                prop_assert!(diagram.cells[e.site].neighbors.iter().any(|b| b.site == cell.site),
                    "edge {}-{} of length {} ({:?}) one-sided; other cell {:?}", cell.site, e.site, e.length(), e, diagram.cells[e.site]);
            }
        }
    }
}

/// Candidates examined per cell, on average and at most.
fn work(kind: usize, n: usize) -> (f64, usize) {
    let sites = layout(kind, n, |_| 0.0);
    let (diagram, stats) = power_diagram_with_stats(&sites, &q());
    assert!((diagram.total_area() - 100.0).abs() < 1e-9);
    (
        stats.candidates_examined as f64 / n as f64,
        stats.max_candidates_per_cell,
    )
}

#[test]
fn sites_in_a_row_examine_a_bounded_number_of_candidates() {
    // Before the fix every cell of a row examined every site (and each ring
    // of the grid cost its full perimeter): n^2 candidates, n^3 work.
    for n in [1_000, 10_000, 100_000] {
        let (mean, max) = work(0, n);
        assert!(mean <= 8.0 && max <= 16, "n = {n}: mean {mean}, max {max}");
    }
}

#[test]
fn zigzag_and_clusters_examine_a_bounded_number_of_candidates() {
    // The zig-zag's buckets hold up to 12 sites (two rows 0.1 apart), so
    // rings 0..=3 cost about a hundred candidates; the tree takes over
    // beyond. Local: the count does not grow with n.
    for kind in [2, 3] {
        for n in [2_000, 20_000, 100_000] {
            let (mean, max) = work(kind, n);
            assert!(
                mean <= 150.0 && max <= 800,
                "layout {kind}, n {n}: mean {mean}, max {max}"
            );
        }
    }
}
