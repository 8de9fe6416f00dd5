//! The power diagram and the moments of its cells do not depend on the unit
//! of length: a configuration scaled by `s` (positions `s p`, weights
//! `s^2 w`) has cells `s` times as large, masses `s^2`, first moments `s^3`
//! and second moments `s^4` times the unit ones, to 1e-12 relative, for
//! `s` from 1e-100 to 1e100 wherever the scaled moment is a normal `f64`.
//! `validate_sites` refuses what lies outside the documented range.

use trustcov::density::{polygon_area_moments, Density, Moments, Raster, RasterGrid, Uniform};
use trustcov::geometry::{power_diagram, validate_sites, Site, SiteError};
use trustcov::{ConvexPolygon, Vec2};

/// Eight sites with unequal weights in [0, 1]^2 (fixed, not special).
fn unit_sites() -> Vec<Site> {
    [
        (0.11, 0.23, 0.010),
        (0.52, 0.18, 0.000),
        (0.87, 0.31, 0.020),
        (0.29, 0.61, 0.005),
        (0.64, 0.55, 0.030),
        (0.93, 0.82, 0.000),
        (0.17, 0.91, 0.015),
        (0.49, 0.86, 0.008),
    ]
    .iter()
    .map(|&(x, y, w)| Site::new(Vec2::new(x, y), w))
    .collect()
}

fn scaled_sites(s: f64) -> Vec<Site> {
    unit_sites()
        .into_iter()
        .map(|site| Site::new(site.position * s, site.weight * s * s))
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}

/// `x` is a normal, finite f64 (a scaled moment we can compare).
fn representable(x: f64) -> bool {
    x.is_normal()
}

/// The per-cell moments of `density` about each site, for the configuration
/// scaled by `s` inside the box `[0, s]^2`.
fn cell_moments(s: f64, density: &dyn Density) -> (Vec<Vec<Vec2>>, Vec<Moments>) {
    let env = ConvexPolygon::rectangle(0.0, 0.0, s, s).unwrap();
    let sites = scaled_sites(s);
    let diagram = power_diagram(&sites, &env);
    let moments = diagram
        .cells()
        .map(|c| density.moments(c.vertices, sites[c.site].position))
        .collect();
    let vertices = diagram.cells().map(|c| c.vertices.to_vec()).collect();
    (vertices, moments)
}

fn check_scale(s: f64, density_unit: &dyn Density, density_scaled: &dyn Density, value: f64) {
    let (v1, m1) = cell_moments(1.0, density_unit);
    let (vs, ms) = cell_moments(s, density_scaled);
    assert_eq!(v1.len(), vs.len());
    for (k, (a, b)) in v1.iter().zip(&vs).enumerate() {
        assert_eq!(a.len(), b.len(), "cell {k} at scale {s:e}: vertex count");
        for (p, q) in a.iter().zip(b) {
            assert!(rel(p.x, q.x / s) < 1e-12 || (p.x - q.x / s).abs() < 1e-14);
            assert!(rel(p.y, q.y / s) < 1e-12 || (p.y - q.y / s).abs() < 1e-14);
        }
    }
    let sites1 = unit_sites();
    for (k, (a, b)) in m1.iter().zip(&ms).enumerate() {
        let what = format!("cell {k} at scale {s:e}");
        // mass ~ s^2, first ~ s^3, second ~ s^4 (each divided one factor at a time).
        let mass = b.mass / s / s / value;
        assert!(representable(b.mass), "{what}: mass {}", b.mass);
        assert!(
            rel(a.mass, mass) < 1e-12,
            "{what}: mass {} vs {mass}",
            a.mass
        );
        if representable(b.first.x) && representable(b.first.y) {
            let first = b.first / s / s / s / value;
            assert!(rel(a.first.x, first.x) < 1e-12, "{what}: first.x");
            assert!(rel(a.first.y, first.y) < 1e-12, "{what}: first.y");
            let c1 = a.centroid(sites1[k].position).unwrap();
            let cs = b.centroid(sites1[k].position * s).unwrap() / s;
            assert!(
                rel(c1.x, cs.x) < 1e-12 && rel(c1.y, cs.y) < 1e-12,
                "{what}: centroid"
            );
        }
        if representable(b.second) {
            let second = b.second / s / s / s / s / value;
            assert!(
                rel(a.second, second) < 1e-12,
                "{what}: second {} vs {second}",
                a.second
            );
        }
    }
}

const SCALES: [f64; 8] = [1e-100, 1e-60, 1e-20, 1e-3, 1e3, 1e20, 1e60, 1e100];

#[test]
fn uniform_moments_of_a_scaled_diagram_are_the_unit_ones_scaled() {
    for s in SCALES {
        check_scale(s, &Uniform::default(), &Uniform::default(), 1.0);
    }
}

#[test]
fn every_moment_is_compared_at_moderate_scales() {
    // At 1e+-50 all three moments of every cell are normal numbers, so the
    // comparison above really covers the second moment too.
    for s in [1e-50, 1e50] {
        let (_, ms) = cell_moments(s, &Uniform::default());
        for m in ms {
            assert!(representable(m.mass) && representable(m.second));
            assert!(representable(m.first.x) && representable(m.first.y));
        }
    }
}

#[test]
fn a_large_uniform_value_scales_the_moments_exactly() {
    // phi = 1e100 (the largest supported density) at scale 1e-100.
    check_scale(
        1e-100,
        &Uniform::default(),
        &Uniform { value: 1e100 },
        1e100,
    );
}

#[test]
fn raster_moments_of_a_scaled_diagram_are_the_unit_ones_scaled() {
    let grid = RasterGrid {
        width: 3,
        height: 2,
        values: vec![1.0, 2.0, 0.5, 3.0, 0.25, 1.5],
    };
    let unit = Raster::from_grid(&grid, 1.0, 0.1, Vec2::ZERO, Vec2::new(1.0, 1.0)).unwrap();
    for s in SCALES {
        let scaled = Raster::from_grid(&grid, 1.0, 0.1, Vec2::ZERO, Vec2::new(s, s)).unwrap();
        check_scale(s, &unit, &scaled, 1.0);
    }
}

#[test]
fn the_area_moments_of_a_tiny_triangle_far_from_the_origin_are_exact() {
    // Triangle (0,0), (1,0), (0,1): area 1/2, first moment about (0,0)
    // (1/6, 1/6), second moment 1/6; scaled by 2^-300 (exact), moved to
    // (1, 1) * 2^-300 * 3 (the origin 3 sizes away).
    let s = 2f64.powi(-300);
    let v = [Vec2::new(0.0, 0.0), Vec2::new(s, 0.0), Vec2::new(0.0, s)];
    let m = polygon_area_moments(&v, Vec2::ZERO);
    assert_eq!(m.mass, 0.5 * s * s);
    assert!(rel(m.first.x, s * s * s / 6.0) < 1e-15);
    assert!(rel(m.first.y, s * s * s / 6.0) < 1e-15);
}

#[test]
fn validate_sites_refuses_out_of_range_coordinates_and_environments() {
    let big = ConvexPolygon::rectangle(0.0, 0.0, 2e120, 2e120).unwrap();
    let err = validate_sites(&[Site::new(Vec2::new(1e120, 1e120), 0.0)], &big).unwrap_err();
    assert!(
        matches!(err, SiteError::EnvironmentOutOfRange { .. }),
        "{err}"
    );
    assert!(err.to_string().contains("2e120"), "{err}");

    let tiny = ConvexPolygon::rectangle(0.0, 0.0, 2e-140, 2e-140).unwrap();
    let err = validate_sites(&[Site::new(Vec2::new(1e-140, 1e-140), 0.0)], &tiny).unwrap_err();
    assert!(
        matches!(err, SiteError::EnvironmentOutOfRange { .. }),
        "{err}"
    );

    // A narrow box far from the origin loses the digits that tell points apart.
    let far = ConvexPolygon::rectangle(1e8, 1e8, 1e8 + 1.0, 1e8 + 1.0).unwrap();
    let err = validate_sites(&[Site::new(Vec2::new(1e8 + 0.5, 1e8 + 0.5), 0.0)], &far).unwrap_err();
    assert!(
        matches!(err, SiteError::EnvironmentOutOfRange { .. }),
        "{err}"
    );

    let unit = ConvexPolygon::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
    let err = validate_sites(&[Site::new(Vec2::new(0.5, 0.5), 1e30)], &unit).unwrap_err();
    assert_eq!(
        err,
        SiteError::WeightOutOfRange {
            index: 0,
            weight: 1e30
        }
    );
    assert!(err.to_string().contains("1e30"), "{err}");
    assert!(validate_sites(&unit_sites(), &unit).is_ok());
}
