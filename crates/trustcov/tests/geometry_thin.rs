//! Thin and tiny environments at both ends of the supported range: Q's
//! diameter over its width at most `MAX_ASPECT_RATIO` (1e6) and its width at
//! least `MIN_RELATIVE_WIDTH` (1e-6) of its largest coordinate. At the limits
//! the cells tile Q and every point lies in the cell of its nearest site (in
//! power distance); just past them Q is refused, by `validate_sites` and by
//! scenario validation. Random robots in a thin Q lie inside it.

mod common;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trustcov::geometry::{
    convex_contains, power_diagram, thin_environment, validate_sites, Site, SiteError,
};
use trustcov::limits::{MAX_ASPECT_RATIO, MIN_RELATIVE_WIDTH};
use trustcov::simulation::Scenario;
use trustcov::{ConvexPolygon, Vec2};

#[test]
fn the_width_is_the_least_distance_between_two_parallel_supporting_lines() {
    let rect = ConvexPolygon::rectangle(1.0, 2.0, 11.0, 5.0).unwrap();
    assert_eq!(rect.width(), 3.0);
    // The triangle (0, 0), (4, 0), (0, 3): its least height is the one onto
    // the hypotenuse, 3 * 4 / 5.
    let tri = common::convex(&[[0.0, 0.0], [4.0, 0.0], [0.0, 3.0]]);
    assert!((tri.width() - 2.4).abs() < 1e-15);
    // A regular hexagon of side 1: the distance between opposite sides.
    let hexagon: Vec<[f64; 2]> = (0..6)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 6.0;
            [a.cos(), a.sin()]
        })
        .collect();
    assert!((common::convex(&hexagon).width() - 3f64.sqrt()).abs() < 1e-14);
}

/// `n` random sites inside `q` (by rejection in its box) with weights `w0 +
/// spread * u`.
fn sites_in(q: &ConvexPolygon, n: usize, w0: f64, spread: f64, seed: u64) -> Vec<Site> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (lo, hi) = q.bounding_box();
    let mut sites = Vec::new();
    while sites.len() < n {
        let p = Vec2::new(rng.gen_range(lo.x..hi.x), rng.gen_range(lo.y..hi.y));
        if convex_contains(q.vertices(), p, 0.0) {
            sites.push(Site::new(p, w0 + spread * rng.gen::<f64>()));
        }
    }
    sites
}

/// The cells of `sites` tile `q` (areas sum to |Q| within `1e-12` of it),
/// and 2,000 random points of Q each lie in the cell of their site of least
/// power distance (the weights compared as differences from `w0`, exact).
fn assert_exact(q: &ConvexPolygon, sites: &[Site], w0: f64, what: &str) {
    validate_sites(sites, q).unwrap_or_else(|e| panic!("{what}: {e}"));
    let d = power_diagram(sites, q);
    let total: f64 = d.cells().map(|c| c.area()).sum();
    assert!(
        (total - q.area()).abs() <= 1e-12 * q.area(),
        "{what}: the cells cover {total} of {}",
        q.area()
    );
    let (lo, hi) = q.bounding_box();
    let scale = q.width().powi(2);
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let mut checked = 0;
    for _ in 0..2000 {
        let p = Vec2::new(rng.gen_range(lo.x..hi.x), rng.gen_range(lo.y..hi.y));
        if !convex_contains(q.vertices(), p, 0.0) {
            continue;
        }
        let power = |s: &Site| (p - s.position).norm_squared() - (s.weight - w0);
        let mut order: Vec<usize> = (0..sites.len()).collect();
        order.sort_by(|&a, &b| power(&sites[a]).total_cmp(&power(&sites[b])));
        let (best, second) = (power(&sites[order[0]]), power(&sites[order[1]]));
        if second - best < 1e-6 * scale {
            continue;
        }
        let cell = d.cell(order[0]);
        assert!(
            convex_contains(cell.vertices, p, 1e-9 * q.width()),
            "{what}: {p:?} is not in the cell of its site {}",
            order[0]
        );
        checked += 1;
    }
    assert!(checked > 500, "{what}: {checked} points checked");
}

#[test]
fn a_box_at_the_aspect_ratio_limit_is_tiled_exactly() {
    // 999.9 x 0.001: aspect ratio 999,900 (the limit 1e6), and a triangle
    // as thin.
    let boxed = ConvexPolygon::rectangle(0.0, 0.0, 999.9, 0.001).unwrap();
    assert!(boxed.diameter() / boxed.width() <= MAX_ASPECT_RATIO);
    assert_exact(&boxed, &sites_in(&boxed, 300, 0.0, 0.0, 1), 0.0, "box");
    assert_exact(
        &boxed,
        &sites_in(&boxed, 300, 0.0, 1e-7, 2),
        0.0,
        "weighted box",
    );
    let tri = common::convex(&[[0.0, 0.0], [999.0, 0.0], [999.0, 0.002]]);
    assert!(tri.diameter() / tri.width() <= MAX_ASPECT_RATIO);
    assert_exact(&tri, &sites_in(&tri, 200, 0.0, 0.0, 3), 0.0, "triangle");
}

#[test]
fn an_environment_past_the_aspect_ratio_limit_is_refused_naming_it() {
    for q in [
        ConvexPolygon::rectangle(0.0, 0.0, 1_000_000.0, 0.000_001).unwrap(),
        ConvexPolygon::rectangle(0.0, 0.0, 1000.1, 0.001).unwrap(),
        common::convex(&[[0.0, 0.0], [1000.0, 0.0], [1000.0, 0.00099]]),
    ] {
        let reason = thin_environment(&q).expect("refused");
        assert!(reason.contains("aspect ratio"), "{reason}");
        let site = Site::new(q.vertices()[0], 0.0);
        let err = validate_sites(&[site], &q).unwrap_err();
        assert!(
            matches!(err, SiteError::EnvironmentOutOfRange { .. }),
            "{err:?}"
        );
    }
}

#[test]
fn the_width_against_the_coordinates_is_checked_at_its_limit() {
    // Q 1 long and 1.1e-3 wide at x = 1000: width 1.1e-6 of the largest
    // coordinate 1001 (the limit 1e-6): exact; 0.9e-3 wide: refused.
    let inside = ConvexPolygon::rectangle(1000.0, 0.0, 1001.0, 1.1e-3).unwrap();
    assert!(inside.width() >= MIN_RELATIVE_WIDTH * 1001.0);
    assert_exact(
        &inside,
        &sites_in(&inside, 100, 0.0, 0.0, 4),
        0.0,
        "far box",
    );
    let past = ConvexPolygon::rectangle(1000.0, 0.0, 1001.0, 0.9e-3).unwrap();
    let reason = thin_environment(&past).expect("refused");
    assert!(reason.contains("largest coordinate"), "{reason}");
}

#[test]
fn a_box_of_1e_minus_6_with_weights_of_1_is_tiled_exactly() {
    // Weights of 1 are 5e11 squared diameters of this Q: without them
    // taken relative to the largest, the tiling was off by 1.9e-4.
    let q = ConvexPolygon::rectangle(0.0, 0.0, 1e-6, 1e-6).unwrap();
    assert_exact(&q, &sites_in(&q, 40, 1.0, 0.0, 5), 1.0, "equal weights");
    assert_exact(
        &q,
        &sites_in(&q, 40, 1.0, 1e-13, 6),
        1.0,
        "weights 1 + 1e-13 u",
    );
}

/// A scenario on `environment` (a TOML line) with `n` random robots.
fn scenario(environment: &str, n: usize) -> Result<trustcov::simulation::Setup, String> {
    let text = format!(
        "name = \"thin\"\nseed = 3\n[environment]\n{environment}\n[robots]\nn = {n}\nw0 = 1.0\nh = 1.0\n[integration]\ndt = 0.01\nt_end = 0.02\n"
    );
    Scenario::from_toml_str(&text, "thin.toml", None)
        .and_then(|s| s.prepare())
        .map_err(|e| e.to_string())
}

#[test]
fn scenarios_refuse_thin_environments_and_place_robots_inside_those_they_accept() {
    for environment in [
        "box = [0.0, 0.0, 1000000.0, 0.000001]",
        "polygon = [[0.0, 0.0], [1000.0, 0.0], [1000.0, 0.00099]]",
        "box = [1000.0, 0.0, 1001.0, 0.0009]",
    ] {
        let err = scenario(environment, 10).map(|_| ()).unwrap_err();
        assert!(err.contains("environment"), "{environment}: {err}");
        assert!(err.contains("width"), "{environment}: {err}");
    }
    for environment in [
        "polygon = [[0.0, 0.0], [999.0, 0.0], [999.0, 0.002]]",
        "box = [0.0, 0.0, 999.9, 0.001]",
        "box = [0.0, 0.0, 0.000001, 0.000001]",
    ] {
        let setup = scenario(environment, 50).unwrap();
        let q = &setup.environment;
        for p in &setup.initial.positions {
            assert!(
                convex_contains(q.vertices(), *p, 0.0),
                "{environment}: robot at {p:?} outside Q"
            );
        }
        let d = setup.simulator.evaluate(&setup.initial).diagram;
        let total: f64 = d.cells().map(|c| c.area()).sum();
        assert!(
            (total - q.area()).abs() <= 1e-12 * q.area(),
            "{environment}: the cells cover {total} of {}",
            q.area()
        );
    }
}
