//! Weights at both ends of the supported range (`|w| <= MAX_WEIGHT = 1e18`):
//! a common offset does not change a power diagram, so weights of 1e18 whose
//! differences are ordinary numbers give the cells of those differences,
//! exactly (to round-off), in the whole diagram, in one cell computed on its
//! own and in a run; just past the limit they are refused.

mod common;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trustcov::geometry::{
    convex_contains, power_cell, power_diagram, power_diagram_warm, validate_sites, PowerDiagram,
    Site, SiteError,
};
use trustcov::limits::MAX_WEIGHT;
use trustcov::simulation::Scenario;
use trustcov::{ConvexPolygon, Vec2};

fn q(size: f64) -> ConvexPolygon {
    ConvexPolygon::rectangle(0.0, 0.0, size, size).unwrap()
}

/// The site of least power distance at `point`, the weights given as
/// `(base, offsets)`: site k weighs `base + offsets[k]`, and since every
/// weight is compared with the same `base`, only the offsets (small,
/// exact numbers) enter the comparison.
fn owner(positions: &[Vec2], offsets: &[f64], point: Vec2) -> (usize, f64, f64) {
    let power = |k: usize| (point - positions[k]).norm_squared() - offsets[k];
    let mut order: Vec<usize> = (0..positions.len()).collect();
    order.sort_by(|&a, &b| power(a).total_cmp(&power(b)));
    (order[0], power(order[0]), power(order[1]))
}

/// Checks `diagram` (of sites at `positions` with weights `base +
/// offsets[k]`) against the brute-force owner of 4,000 random points of Q:
/// each point away from a boundary (power margin above `1e-9 diam^2`) lies
/// in the cell of its owner; the areas sum to |Q|.
fn check_against_brute_force(
    diagram: &PowerDiagram,
    positions: &[Vec2],
    offsets: &[f64],
    environment: &ConvexPolygon,
    seed: u64,
) {
    let total: f64 = diagram.cells().map(|c| c.area()).sum();
    assert!(
        (total - environment.area()).abs() <= 1e-11 * environment.area(),
        "the areas sum to {total}, not {}",
        environment.area()
    );
    let (lo, hi) = environment.bounding_box();
    let margin = 1e-9 * environment.diameter().powi(2);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut checked = 0;
    for _ in 0..4000 {
        let p = Vec2::new(rng.gen_range(lo.x..hi.x), rng.gen_range(lo.y..hi.y));
        let (k, best, second) = owner(positions, offsets, p);
        if second - best < margin {
            continue;
        }
        let cell = diagram.cell(k);
        assert!(
            convex_contains(cell.vertices, p, 1e-9 * environment.diameter()),
            "point {p:?} belongs to site {k}, whose cell {:?} does not hold it",
            cell.vertices
        );
        checked += 1;
    }
    assert!(checked > 3000, "{checked} points checked");
}

#[test]
fn three_sites_of_equal_weight_1e18_give_the_ordinary_voronoi_cells() {
    // The bisectors x = 5 and those of (2, 5)-(5, 9) and (8, 5)-(5, 9),
    // which meet at (5, 5.875): the lower cells are 5 x 10 less the
    // triangles above their bisectors; the closed forms 38.75, 38.75, 22.5.
    let q = q(10.0);
    for w in [MAX_WEIGHT, -MAX_WEIGHT, 1e15, 1e6] {
        let sites = [
            Site::new(Vec2::new(2.0, 5.0), w),
            Site::new(Vec2::new(8.0, 5.0), w),
            Site::new(Vec2::new(5.0, 9.0), w),
        ];
        validate_sites(&sites, &q).unwrap();
        let d = power_diagram(&sites, &q);
        for (cell, truth) in d.cells().zip([38.75, 38.75, 22.5]) {
            assert!(
                (cell.area() - truth).abs() < 1e-12 * 100.0,
                "w = {w:e}: cell {} has area {}, not {truth}",
                cell.site,
                cell.area()
            );
        }
    }
}

/// `n` random sites in `[0, size]^2`, as positions and weight offsets of
/// up to `spread` squared diameters of Q (multiples of 256, which
/// weights near 1e18 hold exactly: their unit in the last place is 128).
fn random_sites(n: usize, size: f64, spread: f64, seed: u64) -> (Vec<Vec2>, Vec<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let span = spread * 2.0 * size * size;
    let positions = (0..n)
        .map(|_| Vec2::new(rng.gen_range(0.0..size), rng.gen_range(0.0..size)))
        .collect();
    let offsets = (0..n)
        .map(|_| 256.0 * (rng.gen_range(0.0..span) / 256.0).round())
        .collect();
    (positions, offsets)
}

#[test]
fn weights_of_1e18_differing_by_squared_distances_give_the_cells_of_their_differences() {
    // Q = [0, 400]^2 (squared diameter 3.2e5), 300 sites weighing 1e18 less
    // up to 0.3 squared diameters (some cells empty, most not), on the grid
    // and on the tree (the larger spread), cold and warm-started; one
    // cell computed on its own (`power_cell`) too. Truth: brute force on
    // the differences.
    let q = q(400.0);
    for (spread, seed) in [(1e-4, 1), (0.3, 2)] {
        let (positions, offsets) = random_sites(300, 400.0, spread, seed);
        for base in [MAX_WEIGHT, -MAX_WEIGHT + 1e6, 0.75 * MAX_WEIGHT] {
            let sites: Vec<Site> = positions
                .iter()
                .zip(&offsets)
                .map(|(&p, &o)| Site::new(p, base - o))
                .collect();
            // The weights really are 1e18 less the offsets, to the bit.
            assert!(sites
                .iter()
                .zip(&offsets)
                .all(|(s, &o)| base - s.weight == o));
            validate_sites(&sites, &q).unwrap();
            let minus: Vec<f64> = offsets.iter().map(|o| -o).collect();
            let cold = power_diagram(&sites, &q);
            check_against_brute_force(&cold, &positions, &minus, &q, seed);
            let previous = power_diagram(&sites[..250], &q);
            let warm = power_diagram_warm(&sites, &q, &previous);
            check_against_brute_force(&warm, &positions, &minus, &q, seed + 10);
            let all: Vec<(usize, Site)> = sites.iter().copied().enumerate().collect();
            for i in [0, 17, 150] {
                let alone = power_cell(i, sites[i], &all, &q);
                assert!(
                    (alone.area() - cold.cell(i).area()).abs() <= 1e-9 * q.area(),
                    "cell {i}: {} alone, {} in the diagram",
                    alone.area(),
                    cold.cell(i).area()
                );
            }
        }
    }
}

#[test]
fn a_site_heavier_by_1e18_owns_all_of_q_and_the_others_are_empty() {
    let q = q(10.0);
    let mut sites: Vec<Site> = (0..40)
        .map(|k| Site::new(Vec2::new(0.2 + 0.24 * k as f64, 5.0 + (k % 3) as f64), 0.0))
        .collect();
    sites[13].weight = MAX_WEIGHT;
    for s in sites.iter_mut().skip(20) {
        s.weight = -MAX_WEIGHT;
    }
    let d = power_diagram(&sites, &q);
    assert!((d.cell(13).area() - 100.0).abs() < 1e-12 * 100.0);
    assert!(d.cells().filter(|c| c.site != 13).all(|c| c.is_empty()));
}

#[test]
fn a_weight_just_past_1e18_is_refused_naming_it() {
    let q = q(10.0);
    let past = f64::from_bits(MAX_WEIGHT.to_bits() + 1);
    for w in [past, -past] {
        let sites = [
            Site::new(Vec2::new(1.0, 1.0), 0.0),
            Site::new(Vec2::new(2.0, 2.0), w),
        ];
        let err = validate_sites(&sites, &q).unwrap_err();
        assert!(
            matches!(err, SiteError::WeightOutOfRange { index: 1, .. }),
            "{err:?}"
        );
        assert!(err.to_string().contains("1e18"), "{err}");
    }
}

/// paper-a with every `w0` (and `h`) set to `w`, prepared.
fn paper_a_with(w: &str) -> Result<trustcov::simulation::Setup, String> {
    let text = Scenario::builtin_toml("paper-a")
        .unwrap()
        .lines()
        .map(|line| {
            if line.starts_with("w0 =") {
                format!("w0 = {w}")
            } else {
                line.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    Scenario::from_toml_str(&text, "paper-a-heavy.toml", None)
        .and_then(|s| s.prepare())
        .map_err(|e| e.to_string())
}

#[test]
fn paper_a_with_w0_of_1e18_covers_q_with_its_voronoi_cells() {
    // Equal weights: the cells are the ordinary Voronoi cells of the
    // positions, whatever the weight; truth: the same positions with w0 = 1.
    let ordinary = paper_a_with("1.0").unwrap();
    let truth = ordinary.simulator.evaluate(&ordinary.initial).diagram;
    for w in ["1e18", "1e15", "-1e18"] {
        let setup = paper_a_with(w).unwrap();
        assert_eq!(setup.initial.positions, ordinary.initial.positions);
        let d = setup.simulator.evaluate(&setup.initial).diagram;
        let total: f64 = d.cells().map(|c| c.area()).sum();
        assert!(
            (total - 100.0).abs() < 1e-10,
            "w0 = {w}: the cells cover {total}"
        );
        for (a, b) in d.cells().zip(truth.cells()) {
            assert!(
                (a.area() - b.area()).abs() < 1e-10,
                "w0 = {w}: cell {} has area {}, its Voronoi cell {}",
                a.site,
                a.area(),
                b.area()
            );
        }
    }
}

#[test]
fn paper_a_with_w0_just_past_1e18_is_refused() {
    let err = paper_a_with("1.0000000000000002e18").unwrap_err();
    assert!(err.contains("w0"), "{err}");
    assert!(err.contains("1e18"), "{err}");
}
