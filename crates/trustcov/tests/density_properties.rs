//! Polygon moments against closed forms, and properties every density must
//! have: additivity under splitting and the parallel-axis theorem.

mod common;
use common::rel;

use proptest::prelude::*;
use std::f64::consts::PI;
use trustcov::density::{
    polygon_area_moments, Density, GaussianComponent, GaussianMixture, Moments, Raster, Uniform,
};
use trustcov::Vec2;

#[test]
fn rectangle_moments_about_any_origin() {
    for &(x0, y0, a, b) in &[
        (0.0, 0.0, 1.0, 1.0),
        (-3.0, 2.0, 5.0, 0.5),
        (1e3, -2e3, 7.0, 3.0),
    ] {
        let v = [
            Vec2::new(x0, y0),
            Vec2::new(x0 + a, y0),
            Vec2::new(x0 + a, y0 + b),
            Vec2::new(x0, y0 + b),
        ];
        let c = Vec2::new(x0 + a / 2.0, y0 + b / 2.0);
        for o in [Vec2::ZERO, c, Vec2::new(-10.0, 4.0), Vec2::new(x0, y0)] {
            let m = polygon_area_moments(&v, o);
            let area = a * b;
            assert!(rel(m.mass, area) < 1e-14);
            let want_first = (c - o) * area;
            assert!((m.first - want_first).norm() <= 1e-13 * (want_first.norm() + area * (a + b)));
            let want = (a * a + b * b) / 12.0 * area + area * (c - o).norm_squared();
            assert!(rel(m.second, want) < 1e-13, "{} vs {want}", m.second);
        }
    }
}

#[test]
fn right_triangle_moments() {
    let (a, b) = (3.0, 2.0);
    let v = [
        Vec2::new(1.0, 1.0),
        Vec2::new(1.0 + a, 1.0),
        Vec2::new(1.0, 1.0 + b),
    ];
    let c = Vec2::new(1.0 + a / 3.0, 1.0 + b / 3.0);
    let area = a * b / 2.0;
    let o = Vec2::new(-2.0, 5.0);
    let m = polygon_area_moments(&v, o);
    assert!(rel(m.mass, area) < 1e-15);
    assert!((m.first - (c - o) * area).norm() < 1e-13);
    // Polar moment about the centroid: a b (a^2 + b^2) / 36.
    let want = a * b * (a * a + b * b) / 36.0 + area * (c - o).norm_squared();
    assert!(rel(m.second, want) < 1e-14);
    assert_eq!(m.centroid(o).map(|p| (p - c).norm() < 1e-14), Some(true));
}

#[test]
fn regular_polygon_moments() {
    for n in 3..12 {
        let r = 2.0;
        let centre = Vec2::new(0.5, -1.5);
        let v: Vec<Vec2> = (0..n)
            .map(|k| {
                let t = 2.0 * PI * k as f64 / n as f64 + 0.3;
                centre + Vec2::new(r * t.cos(), r * t.sin())
            })
            .collect();
        let side = 2.0 * r * (PI / n as f64).sin();
        let area = 0.5 * n as f64 * r * r * (2.0 * PI / n as f64).sin();
        let m = polygon_area_moments(&v, centre);
        assert!(rel(m.mass, area) < 1e-14);
        assert!(m.first.norm() < 1e-13);
        // J = A (6 R^2 - s^2) / 12.
        let want = area * (6.0 * r * r - side * side) / 12.0;
        assert!(rel(m.second, want) < 1e-13, "n={n}");
    }
    assert_eq!(
        polygon_area_moments(&[Vec2::ZERO, Vec2::new(1.0, 0.0)], Vec2::ZERO),
        Moments::ZERO
    );
}

/// Keeps the part of `poly` with `n . x <= c`.
fn clip(poly: &[Vec2], n: Vec2, c: f64) -> Vec<Vec2> {
    let mut out = vec![];
    for k in 0..poly.len() {
        let a = poly[k];
        let b = poly[(k + 1) % poly.len()];
        let (da, db) = (n.dot(a) - c, n.dot(b) - c);
        if da <= 0.0 {
            out.push(a);
        }
        if (da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0) {
            out.push(a + (b - a) * (da / (da - db)));
        }
    }
    out
}

fn densities() -> Vec<(&'static str, Box<dyn Density>, f64)> {
    let mix = GaussianMixture::new(
        1e-3,
        vec![
            GaussianComponent::isotropic(Vec2::new(2.0, 3.0), 0.8, 1.0).unwrap(),
            GaussianComponent::with_covariance(
                Vec2::new(6.0, 5.0),
                [[3.0, -1.0], [-1.0, 1.0]],
                2.0,
            )
            .unwrap(),
            GaussianComponent::isotropic(Vec2::new(5.0, 1.0), 0.05, 1.0).unwrap(),
        ],
    )
    .unwrap();
    let values: Vec<f64> = (0..7 * 5)
        .map(|k| ((k * 37) % 11) as f64 * 0.3 + 0.1)
        .collect();
    let raster = Raster::new(7, 5, Vec2::new(0.0, 0.0), Vec2::new(10.0, 10.0), values).unwrap();
    vec![
        ("uniform", Box::new(Uniform { value: 2.5 }), 1e-12),
        ("raster", Box::new(raster), 1e-12),
        ("mixture", Box::new(mix), 1e-10),
    ]
}

fn convex_polygon() -> impl Strategy<Value = Vec<Vec2>> {
    (
        0.5f64..9.5,
        0.5f64..9.5,
        0.05f64..4.0,
        0.05f64..4.0,
        0.0f64..PI,
        prop::collection::vec(0.0f64..1.0, 3..9),
    )
        .prop_map(|(cx, cy, ra, rb, rot, mut ts)| {
            ts.sort_by(|a, b| a.partial_cmp(b).unwrap());
            ts.dedup_by(|a, b| (*a - *b).abs() < 0.02);
            let (s, c) = rot.sin_cos();
            ts.iter()
                .map(|t| {
                    let a = 2.0 * PI * t;
                    let (x, y) = (ra * a.cos(), rb * a.sin());
                    Vec2::new(cx + c * x - s * y, cy + s * x + c * y)
                })
                .collect()
        })
        .prop_filter("a proper polygon", |v: &Vec<Vec2>| {
            v.len() >= 3 && polygon_area_moments(v, Vec2::ZERO).mass > 1e-3
        })
}

fn scale_of(m: &Moments, o: Vec2, poly: &[Vec2]) -> (f64, f64, f64) {
    let _ = o;
    let diam = poly
        .iter()
        .flat_map(|a| poly.iter().map(move |b| (*a - *b).norm()))
        .fold(0.0, f64::max);
    (
        m.mass.abs(),
        m.first.norm() + m.mass.abs() * diam,
        m.second.abs(),
    )
}

proptest! {
    #![proptest_config(common::proptest_config(64))]

    #[test]
    fn moments_are_additive_under_splitting(
        poly in convex_polygon(),
        angle in 0.0f64..PI,
        offset in -0.8f64..0.8,
        ox in -5.0f64..15.0,
        oy in -5.0f64..15.0,
    ) {
        let o = Vec2::new(ox, oy);
        let n = Vec2::new(angle.cos(), angle.sin());
        let c0 = poly.iter().fold(Vec2::ZERO, |s, &v| s + v) / poly.len() as f64;
        let spread = poly.iter().map(|v| n.dot(*v - c0).abs()).fold(0.0, f64::max);
        let c = n.dot(c0) + offset * spread;
        let left = clip(&poly, n, c);
        let right = clip(&poly, -n, -c);
        for (name, phi, tol) in densities() {
            let whole = phi.moments(&poly, o);
            let parts = phi.moments(&left, o) + phi.moments(&right, o);
            let (sm, sf, ss) = scale_of(&whole, o, &poly);
            prop_assert!((parts.mass - whole.mass).abs() <= tol * sm, "{}: mass {} vs {}", name, parts.mass, whole.mass);
            prop_assert!((parts.first - whole.first).norm() <= tol * sf, "{}: first {:?} vs {:?}", name, parts.first, whole.first);
            prop_assert!((parts.second - whole.second).abs() <= tol * ss, "{}: second {} vs {}", name, parts.second, whole.second);
        }
    }

    #[test]
    fn moments_obey_the_parallel_axis_theorem(
        poly in convex_polygon(),
        o1x in -5.0f64..15.0, o1y in -5.0f64..15.0,
        o2x in -5.0f64..15.0, o2y in -5.0f64..15.0,
    ) {
        let (o1, o2) = (Vec2::new(o1x, o1y), Vec2::new(o2x, o2y));
        for (name, phi, tol) in densities() {
            let a = phi.moments(&poly, o1);
            let b = phi.moments(&poly, o2);
            let d = o1 - o2;
            prop_assert!(rel(b.mass, a.mass) <= tol, "{}", name);
            let first = a.first + d * a.mass;
            prop_assert!((b.first - first).norm() <= tol * (a.first.norm() + a.mass * d.norm() + b.first.norm()), "{}", name);
            let second = a.second + 2.0 * d.dot(a.first) + a.mass * d.norm_squared();
            let scale = a.second + 2.0 * (d.dot(a.first)).abs() + a.mass * d.norm_squared();
            prop_assert!((b.second - second).abs() <= tol * scale, "{}: {} vs {}", name, b.second, second);
            prop_assert!(b.second >= 0.0 && b.mass > 0.0);
        }
    }
}
