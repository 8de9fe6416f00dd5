//! Degenerate layouts of sites (in a row, on a circle, in a zig-zag, in two
//! tight clusters far apart): the diagram matches brute force (every site a
//! candidate of every cell), and the candidate search stays local: the
//! number of candidates examined per cell is bounded (a work count, not a
//! clock). Sites on a circle are certified with the relaxed tolerance of an
//! expensive search (docs/geometry.md, "Degenerate layouts"): they match
//! brute force to that tolerance, and non-degenerate inputs never take it.

mod common;

use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use trustcov::geometry::{
    convex_contains, power_cell, power_diagram, power_diagram_with_stats, PowerDiagram, Site,
};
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
        for (cell, area) in diagram.cells().zip(&truth) {
            prop_assert!((cell.area() - area).abs() <= 1e-9 * q.area(),
                "layout {kind}, n {n}: cell {} area {} vs brute force {area}", cell.site, cell.area());
        }
        prop_assert!((diagram.total_area() - q.area()).abs() <= 1e-9 * q.area());
        // Every neighbor relation is symmetric (not checked for the two
        // clusters: bisectors between the clusters are nearly parallel, and
        // an edge there can be seen from one side only, as before this
        // search; see docs/geometry.md).
        for cell in diagram.cells().filter(|_| kind != 3) {
            for e in cell.neighbors {
                prop_assert!(diagram.cell(e.site).neighbors.iter().any(|b| b.site == cell.site),
                    "edge {}-{} of length {} ({:?}) one-sided; other cell {:?}", cell.site, e.site, e.length(), e, diagram.cell(e.site));
            }
        }
    }
}

/// Candidates examined per cell, on average and at most.
fn work(kind: usize, n: usize) -> (f64, usize) {
    let sites = layout(kind, n, |_| 0.0);
    let (diagram, stats) = power_diagram_with_stats(&sites, &q());
    assert!((diagram.total_area() - 100.0).abs() < 1e-9 * 100.0);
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

#[test]
fn sites_on_a_circle_examine_a_bounded_number_of_candidates() {
    // Before the relaxed rule and the sector bound: mean 362, max 12,561
    // at n = 20,000, growing with n. Now about 45 at n = 2,000 and 110 from
    // n = 20,000 on (the budget of 128 exact candidates), max about 540.
    for n in [2_000, 5_000, 10_000, 20_000] {
        let (mean, max) = work(1, n);
        assert!(
            mean <= 130.0 && max <= 640,
            "n = {n}: mean {mean}, max {max}"
        );
    }
}

/// The cut depth a relaxed cell of `n` sites evenly on a circle of radius
/// `radius` may ignore, with room: twice the uncertainty of the vertex where
/// the bisectors of two neighbors meet near the centre, `4 e / alpha^2`
/// (`e = sqrt 2 h |p|_inf` the displacement of a site by half an ulp,
/// `alpha` the angle between neighbors), or the clipping tolerance.
fn circle_depth(n: usize, largest_coordinate: f64, q: &ConvexPolygon) -> f64 {
    let alpha = std::f64::consts::TAU / n as f64;
    let e = std::f64::consts::SQRT_2 * f64::EPSILON / 2.0 * largest_coordinate;
    (8.0 * e / (alpha * alpha)).max(1e-12 * q.diameter())
}

/// Checks `diagram` against brute force: every cell's area, their sum, and
/// sample points on a lattice, each in a cell whose power distance is the
/// least up to `2 diam(Q) depth + 4e-12 diam(Q)^2` (a cut of depth `depth`
/// ignored, plus the round-off of the bound and points within the clipping
/// tolerance outside a cell); neighbor edges symmetric.
fn check_against_brute_force(
    sites: &[Site],
    q: &ConvexPolygon,
    diagram: &PowerDiagram,
    depth: f64,
) -> Result<(), TestCaseError> {
    let truth = brute_force_areas(sites, q);
    for (cell, area) in diagram.cells().zip(&truth) {
        prop_assert!(
            (cell.area() - area).abs() <= 1e-9 * q.area(),
            "cell {} area {} vs brute force {area}",
            cell.site,
            cell.area()
        );
    }
    prop_assert!((diagram.total_area() - q.area()).abs() <= 1e-9 * q.area());
    let diam = q.diameter();
    let power_tolerance = 2.0 * diam * depth + 4e-12 * diam * diam;
    let (lo, hi) = trustcov::geometry::bounding_box(q.vertices());
    let steps = 40;
    for a in 0..steps {
        for b in 0..steps {
            let x = Vec2::new(
                lo.x + (hi.x - lo.x) * (a as f64 + 0.3137) / steps as f64,
                lo.y + (hi.y - lo.y) * (b as f64 + 0.577) / steps as f64,
            );
            if !q.contains(x) {
                continue;
            }
            let least = sites
                .iter()
                .map(|s| s.power_distance(x))
                .fold(f64::INFINITY, f64::min);
            let owners: Vec<usize> = diagram
                .cells()
                .filter(|c| !c.is_empty() && convex_contains(c.vertices, x, 1e-12 * diam))
                .map(|c| c.site)
                .collect();
            prop_assert!(!owners.is_empty(), "sample point {x:?} in no cell");
            for i in owners {
                prop_assert!(
                    sites[i].power_distance(x) <= least + power_tolerance,
                    "sample point {x:?} in cell {i}: power {} vs least {least}",
                    sites[i].power_distance(x)
                );
            }
        }
    }
    for cell in diagram.cells() {
        for e in cell.neighbors {
            prop_assert!(
                diagram
                    .cell(e.site)
                    .neighbors
                    .iter()
                    .any(|b| b.site == cell.site),
                "edge {}-{} one-sided",
                cell.site,
                e.site
            );
        }
    }
    Ok(())
}

#[test]
fn relaxed_cells_on_a_circle_match_brute_force_to_their_tolerance() {
    let q = q();
    let n = 3_000;
    let sites = layout(1, n, |_| 0.0);
    let (diagram, stats) = power_diagram_with_stats(&sites, &q);
    // The relaxed path is taken (else this test would check nothing new).
    assert!(stats.relaxed_cells > 0, "{stats:?}");
    check_against_brute_force(&sites, &q, &diagram, circle_depth(n, 9.0, &q)).unwrap();
}

#[test]
fn non_degenerate_inputs_are_never_relaxed() {
    // Uniform and clustered random sites, with and without weights, and
    // square lattices (co-circular sites in fours): no cell is certified
    // with the relaxed tolerance, so every cell is exact to the clipping
    // tolerance there, as before the relaxed rule.
    let unit = ConvexPolygon::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
    for n in [2_000, 20_000, 100_000] {
        for (clustered, weighted) in [(false, false), (false, true), (true, false), (true, true)] {
            let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
            let sites = common::random_sites(n, clustered, weighted, &mut rng);
            let (_, stats) = power_diagram_with_stats(&sites, &unit);
            assert_eq!(
                stats.relaxed_cells, 0,
                "n {n}, clustered {clustered}, weighted {weighted}: {stats:?}"
            );
        }
        let side = (n as f64).sqrt() as usize;
        let lattice = common::lattice_sites(side);
        let (_, stats) = power_diagram_with_stats(&lattice, &unit);
        assert_eq!(stats.relaxed_cells, 0, "lattice of {side}^2: {stats:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 12,
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    /// Sites on a circle or an arc of it, of random radius and centre in
    /// [0,10]^2, jittered radially by up to `jitter` times the radius:
    /// brute force up to the relaxed tolerance.
    #[test]
    fn circles_and_arcs_match_brute_force(
        n in 300..2_500usize,
        radius in 0.5..4.5f64,
        centre in (0.0..1.0f64, 0.0..1.0f64),
        arc in prop_oneof![Just(1.0), 0.1..1.0f64],
        jitter in prop_oneof![Just(0.0), Just(1e-12), Just(1e-9), Just(1e-6)],
        phase in 0.0..1.0f64,
    ) {
        let q = q();
        let c = Vec2::new(
            radius + 0.01 + centre.0 * (10.0 - 2.0 * radius - 0.02),
            radius + 0.01 + centre.1 * (10.0 - 2.0 * radius - 0.02),
        );
        let sites: Vec<Site> = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * (phase + arc * (k as f64 + 0.5) / n as f64);
                let r = radius * (1.0 + jitter * ((k as f64 * 0.618_034).fract() - 0.5));
                Site::new(Vec2::new(c.x + r * a.cos(), c.y + r * a.sin()), 0.0)
            })
            .collect();
        let diagram = power_diagram(&sites, &q);
        // Neighbors on the arc are `arc tau / n` apart.
        let spacing_n = (n as f64 / arc).ceil() as usize;
        check_against_brute_force(&sites, &q, &diagram, circle_depth(spacing_n, 10.0, &q))?;
    }
}

/// `n` sites on the circle of radius 4 about (5, 5) with `inside` added.
fn circle_with(n: usize, inside: &[Site]) -> Vec<Site> {
    let mut sites = layout(1, n, |_| 0.0);
    sites.extend_from_slice(inside);
    sites
}

/// The area of the regular `n`-gon of apothem `a`.
fn regular_polygon_area(n: usize, a: f64) -> f64 {
    n as f64 * a * a * (std::f64::consts::PI / n as f64).tan()
}

#[test]
fn a_site_at_the_centre_of_a_circle_costs_work_linear_in_n_not_quadratic() {
    // The centre's cell is an n-gon (its n neighbors are legitimate), and
    // clipping it by them one by one, each clip and node test visiting all
    // its vertices, cost O(n^2): 22.5 s at 40,000 + 1 sites. The vertices
    // examined over all cells now grow about as n (x4.9 from 10,001 to
    // 40,001 sites; x16 for O(n^2)). Each layout's cells are checked too:
    // the areas sum to |Q|, a centre's cell is the closed-form n-gon.
    let q = q();
    let centre = Vec2::new(5.0, 5.0);
    let siblings: [(&str, Vec<Site>); 3] = [
        ("centre", vec![Site::new(centre, 0.0)]),
        // Its cell's edges lie at 19/8 from the centre (2 d . x = 16 + 3).
        ("heavy centre", vec![Site::new(centre, 3.0)]),
        (
            "two near the centre",
            vec![
                Site::new(Vec2::new(4.9, 5.0), 0.0),
                Site::new(Vec2::new(5.1, 5.0), 0.0),
            ],
        ),
    ];
    for (name, inside) in &siblings {
        let mut work = Vec::new();
        for n in [10_000, 40_000] {
            let sites = circle_with(n, inside);
            let (d, stats) = power_diagram_with_stats(&sites, &q);
            assert!(
                (d.total_area() - 100.0).abs() < 1e-9 * 100.0,
                "{name}, n = {n}: areas sum to {}",
                d.total_area()
            );
            let centre_cells: f64 = (n..sites.len()).map(|i| d.cell(i).area()).sum();
            let apothem = if *name == "heavy centre" {
                19.0 / 8.0
            } else {
                2.0
            };
            let truth = regular_polygon_area(n, apothem);
            if *name != "two near the centre" {
                assert!(
                    (centre_cells - truth).abs() < 1e-9 * 100.0,
                    "{name}, n = {n}: the centre's cell {centre_cells}, the n-gon {truth}"
                );
                assert_eq!(d.cell(n).neighbors.len(), n, "{name}: one edge per site");
            }
            // (The two near the centre: against brute force below.)
            work.push(stats.vertices_examined as f64);
        }
        let ratio = work[1] / work[0];
        assert!(
            ratio < 6.0,
            "{name}: vertices examined x{ratio:.1} from n = 10,000 to 40,000 (quadratic: x16)"
        );
    }
}

#[test]
fn two_near_the_centre_of_a_circle_match_brute_force() {
    // The cells with thousands of neighbors, against every site a candidate.
    let q = q();
    let inside = [
        Site::new(Vec2::new(4.9, 5.0), 0.0),
        Site::new(Vec2::new(5.1, 5.0), 0.2),
        Site::new(Vec2::new(5.0, 5.3), 0.1),
    ];
    let sites = circle_with(6_000, &inside);
    let d = power_diagram(&sites, &q);
    let all: Vec<(usize, Site)> = sites.iter().copied().enumerate().collect();
    for (i, &site) in sites.iter().enumerate().skip(6_000) {
        let truth = power_cell(i, site, &all, &q);
        let cell = d.cell(i);
        assert!(
            cell.neighbors.len() > 1_000,
            "cell {i}: {} neighbors",
            cell.neighbors.len()
        );
        assert!(
            (cell.area() - truth.area()).abs() < 1e-10 * q.area(),
            "cell {i}: {} against {}",
            cell.area(),
            truth.area()
        );
        let mut a: Vec<usize> = cell.neighbors.sites().collect();
        let mut b: Vec<usize> = truth.neighbors.iter().map(|e| e.site).collect();
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(a, b, "cell {i}: neighbors");
    }
}

#[test]
fn concentric_circles_with_a_centre_tile_q_with_work_linear_in_n() {
    // Circles of radius 4 and 2 (n and n / 2 sites) and a site at their
    // centre: its cell is the (n / 2)-gon of apothem 1.
    let q = q();
    let mut work = Vec::new();
    for n in [8_000, 32_000] {
        let m = n / 2;
        let inner: Vec<Site> = (0..m)
            .map(|k| {
                let a = std::f64::consts::TAU * (k as f64 + 0.25) / m as f64;
                Site::new(Vec2::new(5.0 + 2.0 * a.cos(), 5.0 + 2.0 * a.sin()), 0.0)
            })
            .chain([Site::new(Vec2::new(5.0, 5.0), 0.0)])
            .collect();
        let sites = circle_with(n, &inner);
        let (d, stats) = power_diagram_with_stats(&sites, &q);
        assert!((d.total_area() - 100.0).abs() < 1e-9 * 100.0, "n = {n}");
        let centre = d.cell(sites.len() - 1).area();
        let truth = regular_polygon_area(m, 1.0);
        assert!(
            (centre - truth).abs() < 1e-9 * 100.0,
            "{centre} against {truth}"
        );
        work.push(stats.vertices_examined as f64);
    }
    let ratio = work[1] / work[0];
    assert!(
        ratio < 7.0,
        "vertices examined x{ratio:.1} for 4x the sites"
    );
}
