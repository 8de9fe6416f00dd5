//! Power diagrams checked against independent truths (and, for the index, against
//! the same clipper with every site as candidate): brute-force assignment
//! of points to the site of least power distance, the area of Q, the symmetry
//! of the neighbor relation, invariance under a common weight offset, the
//! per-cell function with every site as candidate (which checks the spatial
//! index and its stopping rule, for spread-out and clustered sites), and cases
//! worked out by hand.

mod common;

use proptest::prelude::*;
use trustcov::geometry::{
    power_cell, power_diagram, power_diagram_warm, power_diagram_warm_with_cells,
    power_diagram_with_cells, CellRef, PowerCell, PowerDiagram, Site,
};
use trustcov::{ConvexPolygon, Vec2};

fn unit_box(side: f64) -> ConvexPolygon {
    ConvexPolygon::rectangle(0.0, 0.0, side, side).unwrap()
}

/// Distance by which `q` lies outside the convex polygon (0 when inside).
fn outside_distance(vertices: &[Vec2], q: Vec2) -> f64 {
    let n = vertices.len();
    let mut worst: f64 = 0.0;
    for k in 0..n {
        let a = vertices[k];
        let b = vertices[(k + 1) % n];
        let e = b - a;
        let signed = e.cross(q - a) / e.norm();
        worst = worst.max(-signed);
    }
    worst
}

/// Sample points of Q on a lattice, skipping none.
fn sample_points(q: &ConvexPolygon, per_side: usize) -> Vec<Vec2> {
    let (lo, hi) = q.bounding_box();
    let mut points = Vec::new();
    for a in 0..per_side {
        for b in 0..per_side {
            let p = Vec2::new(
                lo.x + (hi.x - lo.x) * (a as f64 + 0.37) / per_side as f64,
                lo.y + (hi.y - lo.y) * (b as f64 + 0.61) / per_side as f64,
            );
            if q.contains(p) {
                points.push(p);
            }
        }
    }
    points
}

/// Checks every invariant that holds for any power diagram of `sites` in `q`.
fn check_diagram(sites: &[Site], q: &ConvexPolygon, diagram: &PowerDiagram) {
    let scale = q.diameter();
    assert_eq!(diagram.len(), sites.len());
    // Cells partition Q.
    let total = diagram.total_area();
    assert!(
        (total - q.area()).abs() <= 1e-12 * q.area() * sites.len().max(1) as f64,
        "areas sum to {total}, |Q| = {}",
        q.area()
    );
    for (i, cell) in diagram.cells().enumerate() {
        assert_eq!(cell.site, i);
        assert!(cell.vertices.iter().all(|v| v.is_finite()));
        if !cell.is_empty() {
            assert!(cell.area() > 0.0, "cell {i} has area {}", cell.area());
            // Counter-clockwise and convex.
            let n = cell.vertices.len();
            for k in 0..n {
                let a = cell.vertices[k];
                let b = cell.vertices[(k + 1) % n];
                let c = cell.vertices[(k + 2) % n];
                assert!(
                    (b - a).cross(c - b) >= -1e-12 * scale * scale,
                    "cell {i} not convex"
                );
            }
        }
        // Neighbor edges lie on the bisector, inside Q, and are not degenerate.
        for edge in cell.neighbors {
            assert_ne!(edge.site, i);
            assert!(edge.length() > 0.0);
            let j = edge.site;
            for point in [edge.start, edge.midpoint(), edge.end] {
                let gap = sites[i].power_distance(point) - sites[j].power_distance(point);
                let size = (point - sites[i].position).norm() + (point - sites[j].position).norm();
                assert!(
                    gap.abs() <= 1e-9 * (size * size + 1.0),
                    "edge {i}-{j} off the bisector by {gap}"
                );
                assert!(outside_distance(q.vertices(), point) <= 1e-9 * scale);
            }
            // Symmetric, with the same length.
            let back: Vec<_> = diagram
                .cell(j)
                .neighbors
                .iter()
                .filter(|e| e.site == i)
                .collect();
            assert_eq!(back.len(), 1, "edge {i}-{j} has no unique reverse");
            assert!((back[0].length() - edge.length()).abs() <= 1e-9 * scale);
        }
        // A site appears at most once in a neighbor list.
        let mut ids: Vec<usize> = cell.neighbors.iter().map(|e| e.site).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(
            ids.len(),
            cell.neighbors.len(),
            "cell {i} lists a neighbor twice"
        );
    }
    // Every sample point lies in the cell of a site of least power distance.
    for p in sample_points(q, 24) {
        let mut order: Vec<(f64, usize)> = sites
            .iter()
            .enumerate()
            .map(|(k, s)| (s.power_distance(p), k))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let best = order[0];
        if order.len() > 1 && order[1].0 - best.0 <= 1e-9 * (1.0 + best.0.abs()) {
            continue; // on (or too close to) a boundary
        }
        let cell = diagram.cell(best.1);
        assert!(
            !cell.is_empty(),
            "point {p:?} belongs to empty cell {}",
            best.1
        );
        assert!(
            outside_distance(cell.vertices, p) <= 1e-9 * scale,
            "point {p:?} not in the cell of its nearest site {}",
            best.1
        );
    }
}

/// The cell of site i clipped by every other site: no index, no stopping rule
/// (the same clipper, so this checks the index; `geometry_independent.rs`
/// checks the cells with an independent half-plane intersection).
fn all_candidates_cell(i: usize, sites: &[Site], q: &ConvexPolygon) -> PowerCell {
    let candidates: Vec<(usize, Site)> = sites.iter().copied().enumerate().collect();
    power_cell(i, sites[i], &candidates, q)
}

fn same_polygon(a: &[Vec2], b: &[Vec2], tol: f64) -> bool {
    if a.len() != b.len() {
        return false;
    }
    if a.is_empty() {
        return true;
    }
    (0..b.len()).any(|shift| (0..a.len()).all(|k| a[k].distance(b[(k + shift) % b.len()]) <= tol))
}

fn sites_strategy(max_n: usize, side: f64) -> impl Strategy<Value = Vec<Site>> {
    (
        1..=max_n,
        prop_oneof![Just(0.0), Just(0.1), Just(1.0), Just(10.0), Just(60.0)],
    )
        .prop_flat_map(move |(n, spread)| {
            prop::collection::vec(
                (0.0..=side, 0.0..=side, -1.0..=1.0f64)
                    .prop_map(move |(x, y, w)| Site::new(Vec2::new(x, y), w * spread)),
                n,
            )
        })
}

/// Sites on a coarse lattice: coincident, collinear and co-circular sites
/// (four cells meeting at a point) come up all the time.
fn lattice_sites_strategy(max_n: usize) -> impl Strategy<Value = Vec<Site>> {
    prop::collection::vec(
        (
            0..=5i32,
            0..=5i32,
            prop_oneof![Just(0.0), Just(0.5), Just(-0.5), Just(2.0)],
        )
            .prop_map(|(x, y, w)| Site::new(Vec2::new(2.0 * x as f64, 2.0 * y as f64), w)),
        1..=max_n,
    )
}

/// A convex polygon: a regular k-gon, slightly rotated, around (5, 5).
fn polygon_strategy() -> impl Strategy<Value = ConvexPolygon> {
    (3..=9usize, 0.0..1.0f64).prop_map(|(k, phase)| {
        let vertices = (0..k)
            .map(|m| {
                let a = (m as f64 + phase) * std::f64::consts::TAU / k as f64;
                Vec2::new(5.0 + 5.0 * a.cos(), 5.0 + 5.0 * a.sin())
            })
            .collect();
        ConvexPolygon::new(vertices).unwrap()
    })
}

proptest! {
    #![proptest_config(common::proptest_config(96))]

    #[test]
    fn random_diagrams_partition_q_and_match_brute_force_assignment(sites in sites_strategy(60, 10.0)) {
        let q = unit_box(10.0);
        let diagram = power_diagram(&sites, &q);
        check_diagram(&sites, &q, &diagram);
    }

    #[test]
    fn lattice_diagrams_with_degeneracies_are_valid(sites in lattice_sites_strategy(40)) {
        let q = unit_box(10.0);
        let diagram = power_diagram(&sites, &q);
        check_diagram(&sites, &q, &diagram);
    }

    #[test]
    fn diagrams_in_convex_polygons_are_valid(q in polygon_strategy(), raw in sites_strategy(40, 1.0)) {
        // Map the unit-square sites into the polygon's inscribed box.
        let sites: Vec<Site> = raw
            .iter()
            .map(|s| Site::new(Vec2::new(3.0 + 4.0 * s.position.x / 1.0, 3.0 + 4.0 * s.position.y), s.weight))
            .collect();
        let diagram = power_diagram(&sites, &q);
        check_diagram(&sites, &q, &diagram);
    }

    #[test]
    fn indexed_search_gives_the_all_candidates_cells(sites in sites_strategy(80, 10.0)) {
        let q = unit_box(10.0);
        let diagram = power_diagram(&sites, &q);
        for (i, cell) in diagram.cells().enumerate() {
            let brute = all_candidates_cell(i, &sites, &q);
            prop_assert!(
                same_polygon(cell.vertices, &brute.vertices, 1e-9),
                "cell {} differs from brute force:\n{:?}\n{:?}", i, cell.vertices, brute.vertices
            );
        }
    }

    #[test]
    fn indexed_search_gives_the_all_candidates_cells_for_clustered_sites(
        cluster in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64), 20..150),
        centre in (1.0..9.0f64, 1.0..9.0f64),
        spread in prop_oneof![Just(0.0), Just(0.01), Just(1.0)],
    ) {
        // Most sites in a blob of radius ~0.05 at `centre`, a few spread over
        // Q, weights up to `spread`: the hard case for the index's bounds.
        let q = unit_box(10.0);
        let sites: Vec<Site> = cluster
            .iter()
            .enumerate()
            .map(|(k, &(a, b, w))| {
                let position = if k % 8 == 0 {
                    Vec2::new(10.0 * a, 10.0 * b)
                } else {
                    let angle = std::f64::consts::TAU * b;
                    Vec2::new(centre.0 + 0.05 * a * angle.cos(), centre.1 + 0.05 * a * angle.sin())
                };
                Site::new(position, w * spread)
            })
            .collect();
        let diagram = power_diagram(&sites, &q);
        check_diagram(&sites, &q, &diagram);
        for (i, cell) in diagram.cells().enumerate() {
            let brute = all_candidates_cell(i, &sites, &q);
            prop_assert!(same_polygon(cell.vertices, &brute.vertices, 1e-9), "cell {}", i);
        }
    }

    #[test]
    fn adding_a_constant_to_all_weights_changes_nothing(sites in sites_strategy(40, 10.0), offset in -100.0..100.0f64) {
        let q = unit_box(10.0);
        let shifted: Vec<Site> = sites.iter().map(|s| Site::new(s.position, s.weight + offset)).collect();
        let a = power_diagram(&sites, &q);
        let b = power_diagram(&shifted, &q);
        for (ca, cb) in a.cells().zip(b.cells()) {
            // Exact bisectors are the same; round-off in w_i - w_j is ~1e-14 * |offset|.
            let tol = 1e-9 * (1.0 + offset.abs());
            if ca.area() > tol && cb.area() > tol {
                prop_assert!(same_polygon(ca.vertices, cb.vertices, tol));
            } else {
                prop_assert!(ca.area() <= tol && cb.area() <= tol);
            }
        }
    }

    #[test]
    fn equal_weights_give_the_ordinary_voronoi_diagram(sites in sites_strategy(50, 10.0), w in -5.0..5.0f64) {
        let q = unit_box(10.0);
        let equal: Vec<Site> = sites.iter().map(|s| Site::new(s.position, w)).collect();
        let diagram = power_diagram(&equal, &q);
        check_diagram(&equal, &q, &diagram);
        // Ordinary Voronoi: sample points belong to their Euclidean-nearest site,
        // and no cell is empty unless its site coincides with another.
        for p in sample_points(&q, 17) {
            let mut d: Vec<(f64, usize)> = equal.iter().enumerate().map(|(k, s)| (s.position.distance(p), k)).collect();
            d.sort_by(|a, b| a.0.total_cmp(&b.0));
            if d.len() > 1 && d[1].0 - d[0].0 < 1e-9 { continue; }
            prop_assert!(outside_distance(diagram.cell(d[0].1).vertices, p) <= 1e-9);
        }
        for (i, cell) in diagram.cells().enumerate() {
            let duplicate = equal[..i].iter().any(|s| s.position == equal[i].position);
            prop_assert_eq!(cell.is_empty(), duplicate, "cell {}", i);
        }
    }
}

#[test]
fn two_sites_split_the_box_at_the_power_bisector() {
    // Sites (2, 5) and (8, 5) in [0,10]^2 with w = (4, 0): the bisector is at
    // x with (x-2)^2 - 4 = (x-8)^2, i.e. 12 x = 64, x = 16/3.
    let q = unit_box(10.0);
    let sites = [
        Site::new(Vec2::new(2.0, 5.0), 4.0),
        Site::new(Vec2::new(8.0, 5.0), 0.0),
    ];
    let d = power_diagram(&sites, &q);
    let x = 16.0 / 3.0;
    assert!((d.cell(0).area() - 10.0 * x).abs() < 1e-12);
    assert!((d.cell(1).area() - 10.0 * (10.0 - x)).abs() < 1e-12);
    let edge = d.cell(0).neighbors.get(0).unwrap();
    assert_eq!(edge.site, 1);
    assert!((edge.length() - 10.0).abs() < 1e-12);
    assert!((edge.midpoint() - Vec2::new(x, 5.0)).norm() < 1e-12);
}

#[test]
fn three_sites_meet_at_the_power_centre() {
    // Sites at (1,1), (9,1), (5,9) in [0,10]^2, equal weights: the three
    // bisectors meet at the circumcentre (5, 4); with w_2 = 8 the centre moves
    // to where |q-p0|^2 = |q-p1|^2 = |q-p2|^2 - 8: x = 5 and
    // 16 + (y-1)^2 = (y-9)^2 - 8, so 16 y = 56, y = 3.5.
    let q = unit_box(10.0);
    for (w2, centre) in [(0.0, Vec2::new(5.0, 4.0)), (8.0, Vec2::new(5.0, 3.5))] {
        let sites = [
            Site::new(Vec2::new(1.0, 1.0), 0.0),
            Site::new(Vec2::new(9.0, 1.0), 0.0),
            Site::new(Vec2::new(5.0, 9.0), w2),
        ];
        let d = power_diagram(&sites, &q);
        check_diagram(&sites, &q, &d);
        for cell in d.cells() {
            assert_eq!(cell.neighbors.len(), 2);
            assert!(cell.vertices.iter().any(|v| v.distance(centre) < 1e-12));
        }
        // Cells 0 and 1 are mirror images: the lower edge is split at x = 5.
        assert!((d.cell(0).area() - d.cell(1).area()).abs() < 1e-12);
        // Cell 0 is the pentagon (0,0) (5,0) centre (0, y*) ... with the top
        // edge on the bisector of p0 and p2.
        let total: f64 = d.cells().map(|c| c.area()).sum();
        assert!((total - 100.0).abs() < 1e-12);
    }
}

#[test]
fn a_dominated_site_has_an_empty_cell_and_no_neighbors() {
    let q = unit_box(10.0);
    let sites = [
        Site::new(Vec2::new(2.0, 5.0), 0.0),
        Site::new(Vec2::new(5.0, 5.0), -20.0), // dominated: needs |q-p1|^2 + 20 smallest
        Site::new(Vec2::new(8.0, 5.0), 0.0),
    ];
    let d = power_diagram(&sites, &q);
    check_diagram(&sites, &q, &d);
    assert!(d.cell(1).is_empty());
    assert!(d.cell(1).neighbors.is_empty());
    assert!(d.cells().all(|c| c.neighbors.iter().all(|e| e.site != 1)));
    assert!((d.cell(0).area() - 50.0).abs() < 1e-12);
}

#[test]
fn a_site_can_lie_outside_its_own_cell() {
    // Site 0 at x = 1, site 1 at x = 2 with weight 3: the bisector is at
    // (x-1)^2 = (x-2)^2 - 3, x = 0; in [-5, 5] x [0, 1], cell 0 is [-5, 0].
    let q = ConvexPolygon::rectangle(-5.0, 0.0, 5.0, 1.0).unwrap();
    let sites = [
        Site::new(Vec2::new(1.0, 0.5), 0.0),
        Site::new(Vec2::new(2.0, 0.5), 3.0),
    ];
    let d = power_diagram(&sites, &q);
    check_diagram(&sites, &q, &d);
    assert!((d.cell(0).area() - 5.0).abs() < 1e-12);
    assert!(d.cell(0).vertices.iter().all(|v| v.x <= 1e-12));
}

#[test]
fn a_ten_by_ten_grid_of_equal_sites_gives_unit_squares() {
    let q = unit_box(10.0);
    let sites: Vec<Site> = (0..100)
        .map(|k| Site::new(Vec2::new((k % 10) as f64 + 0.5, (k / 10) as f64 + 0.5), 1.0))
        .collect();
    let d = power_diagram(&sites, &q);
    check_diagram(&sites, &q, &d);
    for (k, cell) in d.cells().enumerate() {
        let (cx, cy) = (k % 10, k / 10);
        assert_eq!(cell.vertices.len(), 4, "cell {k}: {:?}", cell.vertices);
        assert!((cell.area() - 1.0).abs() < 1e-12);
        let border = [cx == 0, cx == 9, cy == 0, cy == 9]
            .iter()
            .filter(|&&b| b)
            .count();
        assert_eq!(cell.neighbors.len(), 4 - border, "cell {k}");
        for edge in cell.neighbors {
            assert!(
                (edge.length() - 1.0).abs() < 1e-12,
                "cell {k}: diagonal or short edge"
            );
            let (nx, ny) = (edge.site % 10, edge.site / 10);
            assert_eq!(cx.abs_diff(nx) + cy.abs_diff(ny), 1);
        }
    }
}

#[test]
fn collinear_sites_cut_the_box_into_strips() {
    let q = ConvexPolygon::rectangle(0.0, 0.0, 10.0, 2.0).unwrap();
    let sites: Vec<Site> = (0..5)
        .map(|k| Site::new(Vec2::new(1.0 + 2.0 * k as f64, 1.0), 0.0))
        .collect();
    let d = power_diagram(&sites, &q);
    check_diagram(&sites, &q, &d);
    for (k, cell) in d.cells().enumerate() {
        assert!((cell.area() - 4.0).abs() < 1e-12);
        let expected = if k == 0 || k == 4 { 1 } else { 2 };
        assert_eq!(cell.neighbors.len(), expected);
    }
}

#[test]
fn coincident_sites_follow_the_documented_rule() {
    let q = unit_box(10.0);
    let p = Vec2::new(3.0, 3.0);
    // Equal weights: the lower index keeps the cell.
    let sites = [
        Site::new(p, 1.0),
        Site::new(Vec2::new(7.0, 7.0), 1.0),
        Site::new(p, 1.0),
    ];
    let d = power_diagram(&sites, &q);
    check_diagram(&sites, &q, &d);
    assert!(!d.cell(0).is_empty());
    assert!(d.cell(2).is_empty());
    // Different weights: the larger weight keeps it, whatever the index.
    let sites = [
        Site::new(p, 1.0),
        Site::new(Vec2::new(7.0, 7.0), 1.0),
        Site::new(p, 1.5),
    ];
    let d = power_diagram(&sites, &q);
    check_diagram(&sites, &q, &d);
    assert!(d.cell(0).is_empty());
    assert!(!d.cell(2).is_empty());
}

/// Many coincident pairs among enough sites for the parallel passes: every
/// edge names the owner of its cell (the lower index of an equal-weight
/// pair), never the empty twin, and the relation stays symmetric; with
/// equal weights (the grid search) and with weights spread widely enough
/// for the k-d tree, whose order of candidates can offer a twin first.
#[test]
fn coincident_pairs_in_a_large_diagram_point_to_their_owners() {
    for spread in [0.0, 3.0] {
        coincident_pairs_point_to_their_owners(spread);
    }
}

/// The values computed right after each cell (`power_diagram_with_cells`,
/// cold and warm-started) are those of mapping the function over the
/// finished diagram, for a function of the neighbor edges too: the cells
/// the consistency passes change (here: edges relabelled from empty twins
/// to their owners, with the k-d tree's order) are evaluated again.
#[test]
fn values_computed_with_the_cells_equal_a_map_over_the_diagram() {
    let q = unit_box(10.0);
    let sites = with_twins(spread_sites(3.0));
    let f = |cell: CellRef<'_>| -> (usize, Vec<usize>, u64) {
        let labels = cell.neighbors.iter().map(|e| e.site).collect();
        (cell.site, labels, cell.area().to_bits())
    };
    let (diagram, values) = power_diagram_with_cells(&sites, &q, f);
    assert_eq!(diagram, power_diagram(&sites, &q));
    let mapped: Vec<_> = diagram.cells().map(f).collect();
    assert_eq!(values, mapped);
    // The k-d tree offered some twin before its owner, so the relabelling
    // (and the second evaluation) did happen.
    let (_, first_values) = power_diagram_with_cells(&sites, &q, |cell| {
        cell.neighbors.iter().any(|e| e.site >= 400)
    });
    assert!(
        first_values.iter().all(|&to_twin| !to_twin),
        "values kept from before the relabelling"
    );
    // Warm-started from a shifted layout.
    let moved: Vec<Site> = sites
        .iter()
        .map(|s| Site::new(q_clamp(s.position + Vec2::new(0.01, -0.02)), s.weight))
        .collect();
    let (warm, warm_values) = power_diagram_warm_with_cells(&moved, &q, &diagram, f);
    assert_eq!(warm, power_diagram_warm(&moved, &q, &diagram));
    let mapped: Vec<_> = warm.cells().map(f).collect();
    assert_eq!(warm_values, mapped);
}

/// 400 sites spread evenly over [0, 10]^2 (a low-discrepancy sequence),
/// with weights `spread sin(2.3 k)`.
fn spread_sites(spread: f64) -> Vec<Site> {
    (0..400)
        .map(|k| {
            let t = k as f64;
            Site::new(
                Vec2::new(
                    (t * 0.754_877).fract() * 10.0,
                    (t * 0.569_84).fract() * 10.0,
                ),
                spread * (t * 2.3).sin(),
            )
        })
        .collect()
}

/// `sites` followed by an exact copy of every fifth one (sites 400..).
fn with_twins(mut sites: Vec<Site>) -> Vec<Site> {
    let twins: Vec<Site> = sites.iter().step_by(5).copied().collect();
    sites.extend(twins);
    sites
}

/// `p` moved into the box [0, 10]^2.
fn q_clamp(p: Vec2) -> Vec2 {
    Vec2::new(p.x.clamp(0.0, 10.0), p.y.clamp(0.0, 10.0))
}

fn coincident_pairs_point_to_their_owners(spread: f64) {
    let q = unit_box(10.0);
    let sites = spread_sites(spread);
    // Without the twins: an exact copy of a site changes no cell.
    let alone = power_diagram(&sites, &q);
    let sites = with_twins(sites);
    let d = power_diagram(&sites, &q);
    check_diagram(&sites, &q, &d);
    for twin in 400..sites.len() {
        assert!(d.cell(twin).is_empty(), "twin {twin} owns area");
    }
    for (with, without) in d.cells().zip(alone.cells()) {
        assert!(
            (with.area() - without.area()).abs() <= 1e-12 * q.area(),
            "cell {} changed with the twins",
            with.site
        );
    }
    for cell in d.cells() {
        assert!(
            cell.neighbors.iter().all(|e| e.site < 400),
            "cell {} has an edge to an empty twin",
            cell.site
        );
    }
}

#[test]
fn one_site_owns_the_whole_environment() {
    let q = unit_box(3.0);
    let d = power_diagram(&[Site::new(Vec2::new(1.0, 2.0), 0.3)], &q);
    assert!((d.cell(0).area() - 9.0).abs() < 1e-12);
    assert!(d.cell(0).neighbors.is_empty());
    assert!(power_diagram(&[], &q).is_empty());
}

#[test]
fn far_from_the_origin_cells_stay_accurate() {
    // The same configuration translated by 1e6: cells translate with it.
    let q0 = unit_box(10.0);
    let offset = Vec2::new(1e6, -2e6);
    let q1 = ConvexPolygon::rectangle(1e6, -2e6, 1e6 + 10.0, -2e6 + 10.0).unwrap();
    let sites0: Vec<Site> = (0..30)
        .map(|k| {
            let t = k as f64;
            Site::new(
                Vec2::new((t * 0.618).fract() * 10.0, (t * 0.414).fract() * 10.0),
                (t * 0.3).sin(),
            )
        })
        .collect();
    let sites1: Vec<Site> = sites0
        .iter()
        .map(|s| Site::new(s.position + offset, s.weight))
        .collect();
    let a = power_diagram(&sites0, &q0);
    let b = power_diagram(&sites1, &q1);
    for (ca, cb) in a.cells().zip(b.cells()) {
        let moved: Vec<Vec2> = ca.vertices.iter().map(|&v| v + offset).collect();
        assert!(same_polygon(&moved, cb.vertices, 1e-8));
    }
}

#[test]
fn a_thousand_random_sites_match_brute_force_in_count_and_area() {
    let q = unit_box(1.0);
    let n = 1000;
    let sites: Vec<Site> = (0..n)
        .map(|k| {
            let t = k as f64;
            Site::new(
                Vec2::new((t * 0.754_877_666).fract(), (t * 0.569_840_29).fract()),
                1e-4 * (t * 1.7).sin(),
            )
        })
        .collect();
    let d = power_diagram(&sites, &q);
    assert!((d.total_area() - 1.0).abs() < 1e-12);
    for i in (0..n).step_by(97) {
        let brute = all_candidates_cell(i, &sites, &q);
        assert!(same_polygon(d.cell(i).vertices, &brute.vertices, 1e-12));
    }
}
