//! Gaussian-mixture moments against independent closed forms and references.

use std::f64::consts::{PI, SQRT_2};
use trustcov::density::{Density, GaussianComponent, GaussianMixture, Moments};
use trustcov::Vec2;

mod common;
use common::{rect, rel};

/// erf(b) - erf(a) without cancellation in the tails.
fn erf_diff(a: f64, b: f64) -> f64 {
    if a >= 0.0 {
        libm::erfc(a) - libm::erfc(b)
    } else if b <= 0.0 {
        libm::erfc(-b) - libm::erfc(-a)
    } else {
        libm::erf(b) - libm::erf(a)
    }
}

/// 20-point Gauss–Legendre nodes and weights on [0, 1], by Newton's method on
/// the Legendre recurrence (independent of the crate's rules).
fn gl20() -> Vec<(f64, f64)> {
    let n = 20;
    let mut nodes = vec![];
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        nodes.push((0.5 * (1.0 + x), 1.0 / ((1.0 - x * x) * dp * dp)));
    }
    nodes
}

/// 1-D integrals of exp(-(x - m)^2 / (2 s^2)) over [x0, x1]: returns
/// (int 1, int (x - o), int (x - o)^2). Closed forms in erf/exp when the
/// interval is long compared with s; direct 20-point Gauss–Legendre on 8
/// subintervals when it is short (where the closed forms cancel and the
/// integrand is nearly polynomial).
fn gauss_1d(m: f64, s: f64, x0: f64, x1: f64, o: f64) -> (f64, f64, f64) {
    let (z0, z1) = ((x0 - m) / s, (x1 - m) / s);
    if z1 - z0 <= 2.0 {
        let mut acc = (0.0, 0.0, 0.0);
        let sub = 8;
        for j in 0..sub {
            let a = x0 + (x1 - x0) * j as f64 / sub as f64;
            let b = x0 + (x1 - x0) * (j + 1) as f64 / sub as f64;
            for (t, w) in gl20() {
                let x = a + (b - a) * t;
                let g = w * (b - a) * (-0.5 * ((x - m) / s).powi(2)).exp();
                acc.0 += g;
                acc.1 += g * (x - o);
                acc.2 += g * (x - o) * (x - o);
            }
        }
        return acc;
    }
    let (e0, e1) = ((-0.5 * z0 * z0).exp(), (-0.5 * z1 * z1).exp());
    let g0 = s * (PI / 2.0).sqrt() * erf_diff(z0 / SQRT_2, z1 / SQRT_2);
    let g1 = s * s * (e0 - e1); // int (x - m)
    let g2 = s * s * (s * (z0 * e0 - z1 * e1) + g0); // int (x - m)^2
    let d = m - o;
    (g0, g1 + d * g0, g2 + 2.0 * d * g1 + d * d * g0)
}

fn check(got: Moments, want: Moments, tol: f64, what: &str) {
    assert!(
        rel(got.mass, want.mass) < tol,
        "{what}: mass {} vs {}",
        got.mass,
        want.mass
    );
    let fe = (got.first - want.first).norm() / want.first.norm();
    assert!(
        fe < tol,
        "{what}: first {:?} vs {:?} ({fe:e})",
        got.first,
        want.first
    );
    assert!(
        rel(got.second, want.second) < tol,
        "{what}: second {} vs {} ({:e})",
        got.second,
        want.second,
        rel(got.second, want.second)
    );
}

#[test]
fn axis_aligned_gaussian_on_rectangles_matches_erf_products() {
    let floor = 1e-12;
    // (mean, sx, sy, amplitude, rectangle, origin)
    let cases = [
        (
            (0.0, 0.0),
            1.0,
            1.0,
            1.0,
            (-1.0, -1.0, 1.0, 1.0),
            (0.3, -0.2),
        ),
        ((0.0, 0.0), 1.0, 2.0, 2.5, (-0.5, 0.1, 3.0, 4.0), (5.0, 5.0)),
        (
            (2.0, 1.0),
            0.01,
            0.02,
            1.0,
            (0.0, 0.0, 10.0, 10.0),
            (2.0, 1.0),
        ), // narrow
        (
            (2.0, 1.0),
            0.001,
            0.001,
            1.0,
            (0.0, 0.0, 10.0, 10.0),
            (7.0, 3.0),
        ), // very narrow
        (
            (0.0, 0.0),
            1000.0,
            500.0,
            1.0,
            (1.0, 2.0, 2.0, 2.5),
            (0.0, 2.2),
        ), // wide
        ((0.0, 0.0), 1.0, 1.0, 1.0, (6.0, -1.0, 9.0, 2.0), (7.0, 0.0)), // far
        (
            (0.0, 0.0),
            1.0,
            1.0,
            1.0,
            (12.0, 12.0, 14.0, 13.0),
            (0.0, 0.0),
        ), // very far
        (
            (0.0, 0.0),
            1.0,
            1.5,
            1.0,
            (-0.01, -0.02, 0.0, 0.01),
            (0.0, 0.0),
        ), // tiny, at the mean
        ((0.0, 0.0), 1.0, 1.0, 1.0, (0.5, 0.5, 4.0, 0.7), (1.0, 0.3)),  // sliver-ish
        (
            (3.0, 3.0),
            2.0,
            0.5,
            1.0,
            (0.0, 0.0, 15.0, 15.0),
            (1.0, 14.0),
        ), // environment
        ((0.0, 0.0), 1.0, 1.0, 1.0, (-3.0, 0.0, 3.0, 5.0), (0.0, 0.0)), // mean on an edge
        ((0.0, 0.0), 1.0, 1.0, 1.0, (0.0, 0.0, 5.0, 5.0), (2.0, 2.0)),  // mean at a vertex
    ];
    for (k, &((mx, my), sx, sy, a, (x0, y0, x1, y1), (ox, oy))) in cases.iter().enumerate() {
        let c = GaussianComponent::with_covariance(
            Vec2::new(mx, my),
            [[sx * sx, 0.0], [0.0, sy * sy]],
            a,
        )
        .unwrap();
        let phi = GaussianMixture::new(floor, vec![c]).unwrap();
        let got = phi.moments(&rect(x0, y0, x1, y1), Vec2::new(ox, oy));
        let (ex0, ex1, ex2) = gauss_1d(mx, sx, x0, x1, ox);
        let (ey0, ey1, ey2) = gauss_1d(my, sy, y0, y1, oy);
        // The floor's exact contribution.
        let area = (x1 - x0) * (y1 - y0);
        let (cx, cy) = (0.5 * (x0 + x1) - ox, 0.5 * (y0 + y1) - oy);
        let fl_second =
            area * ((x1 - x0).powi(2) + (y1 - y0).powi(2)) / 12.0 + area * (cx * cx + cy * cy);
        let want = Moments {
            mass: a * ex0 * ey0 + floor * area,
            first: Vec2::new(
                a * ex1 * ey0 + floor * area * cx,
                a * ex0 * ey1 + floor * area * cy,
            ),
            second: a * (ex2 * ey0 + ex0 * ey2) + floor * fl_second,
        };
        check(got, want, 1e-10, &format!("case {k}"));
    }
}

#[test]
fn isotropic_and_covariance_forms_agree() {
    let iso = GaussianComponent::isotropic(Vec2::new(1.0, 2.0), 0.7, 1.3).unwrap();
    let cov =
        GaussianComponent::with_covariance(Vec2::new(1.0, 2.0), [[0.49, 0.0], [0.0, 0.49]], 1.3)
            .unwrap();
    let tri = [
        Vec2::new(0.0, 0.0),
        Vec2::new(3.0, 1.0),
        Vec2::new(1.0, 3.0),
    ];
    let a = iso.moments(&tri, Vec2::new(0.5, 0.5));
    let b = cov.moments(&tri, Vec2::new(0.5, 0.5));
    check(a, b, 1e-13, "iso vs cov");
    assert!((iso.value(Vec2::new(1.7, 2.0)) - 1.3 * (-0.5f64).exp()).abs() < 1e-15);
}

/// Independent reference for a general Gaussian over a triangle: outer
/// Gauss–Legendre in x on many subintervals, inner integral in y in closed form.
fn reference_triangle(
    mean: Vec2,
    cov: [[f64; 2]; 2],
    amp: f64,
    tri: [Vec2; 3],
    o: Vec2,
) -> Moments {
    let det = cov[0][0] * cov[1][1] - cov[0][1] * cov[1][0];
    let (p11, p12, p22) = (cov[1][1] / det, -cov[0][1] / det, cov[0][0] / det);
    let s = 1.0 / p22.sqrt();
    let cc = p11 - p12 * p12 / p22;
    let nodes = gl20();
    // y-limits at x from the triangle's edges.
    let limits = |x: f64| -> (f64, f64) {
        let mut ys = vec![];
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            if (a.x - x) * (b.x - x) <= 0.0 && a.x != b.x {
                let t = (x - a.x) / (b.x - a.x);
                ys.push(a.y + t * (b.y - a.y));
            }
        }
        let lo = ys.iter().cloned().fold(f64::INFINITY, f64::min);
        let hi = ys.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    };
    let mut xs: Vec<f64> = tri.iter().map(|v| v.x).collect();
    xs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let mut acc = [0.0f64; 4];
    for piece in 0..2 {
        let (xa, xb) = (xs[piece], xs[piece + 1]);
        let sub = 200;
        for j in 0..sub {
            let (a, b) = (
                xa + (xb - xa) * j as f64 / sub as f64,
                xa + (xb - xa) * (j + 1) as f64 / sub as f64,
            );
            for &(t, w) in &nodes {
                let x = a + (b - a) * t;
                let w = w * (b - a);
                let (y1, y2) = limits(x);
                let mu = mean.y - p12 * (x - mean.x) / p22;
                let (z1, z2) = ((y1 - mu) / s, (y2 - mu) / s);
                let (e1, e2) = ((-0.5 * z1 * z1).exp(), (-0.5 * z2 * z2).exp());
                let g0 = (PI / 2.0).sqrt() * erf_diff(z1 / SQRT_2, z2 / SQRT_2);
                let g1 = e1 - e2;
                let g2 = z1 * e1 - z2 * e2 + g0;
                let outer = amp * (-0.5 * cc * (x - mean.x).powi(2)).exp() * s;
                let dy = mu - o.y;
                let dx = x - o.x;
                acc[0] += w * outer * g0;
                acc[1] += w * outer * dx * g0;
                acc[2] += w * outer * (dy * g0 + s * g1);
                acc[3] +=
                    w * outer * (dx * dx * g0 + dy * dy * g0 + 2.0 * dy * s * g1 + s * s * g2);
            }
        }
    }
    Moments {
        mass: acc[0],
        first: Vec2::new(acc[1], acc[2]),
        second: acc[3],
    }
}

#[test]
fn rotated_covariance_on_triangles_matches_reference() {
    let cov = [[2.0, 1.2], [1.2, 1.0]];
    let mean = Vec2::new(1.0, 0.5);
    let c = GaussianComponent::with_covariance(mean, cov, 0.8).unwrap();
    let tris = [
        [
            Vec2::new(0.0, 0.0),
            Vec2::new(3.0, 0.5),
            Vec2::new(1.0, 2.5),
        ], // contains mean
        [
            Vec2::new(3.0, -1.0),
            Vec2::new(6.0, 1.0),
            Vec2::new(4.0, 3.0),
        ], // outside
        [
            Vec2::new(0.9, 0.4),
            Vec2::new(1.1, 0.45),
            Vec2::new(1.0, 0.6),
        ], // small
        [
            Vec2::new(-8.0, -6.0),
            Vec2::new(9.0, -5.0),
            Vec2::new(0.0, 9.0),
        ], // large
        [
            Vec2::new(5.0, 5.0),
            Vec2::new(8.0, 4.0),
            Vec2::new(7.0, 7.0),
        ], // far
    ];
    for (k, tri) in tris.iter().enumerate() {
        for o in [Vec2::new(0.0, 0.0), Vec2::new(2.0, -3.0), tri[1]] {
            let got = c.moments(tri, o);
            let want = reference_triangle(mean, cov, 0.8, *tri, o);
            check(got, want, 1e-10, &format!("triangle {k}, origin {o:?}"));
        }
    }
}

#[test]
fn mass_over_a_huge_polygon_is_the_full_gaussian_mass() {
    let comps = vec![
        GaussianComponent::isotropic(Vec2::new(10.0, -20.0), 1.5, 1.0).unwrap(),
        GaussianComponent::with_covariance(Vec2::new(-30.0, 5.0), [[4.0, -1.5], [-1.5, 2.0]], 2.0)
            .unwrap(),
        GaussianComponent::isotropic(Vec2::new(0.0, 0.0), 0.01, 3.0).unwrap(),
    ];
    let floor = 0.01;
    let phi = GaussianMixture::new(floor, comps.clone()).unwrap();
    // A hexagon of radius 1e4 around the origin.
    let poly: Vec<Vec2> = (0..6)
        .map(|k| {
            let t = PI / 3.0 * k as f64 + 0.1;
            Vec2::new(1e4 * t.cos(), 1e4 * t.sin())
        })
        .collect();
    let area = 1.5 * 3f64.sqrt() * 1e8;
    let gauss: f64 = comps
        .iter()
        .map(|c| {
            let s = c.covariance();
            c.amplitude() * 2.0 * PI * (s[0][0] * s[1][1] - s[0][1] * s[1][0]).sqrt()
        })
        .sum();
    let m = phi.moments(&poly, Vec2::ZERO);
    let want = floor * area + gauss;
    assert!(rel(m.mass, want) < 1e-10, "{} vs {want}", m.mass);
    // The Gaussian part alone (floor subtracted exactly).
    let g_only: f64 = comps
        .iter()
        .map(|c| c.moments(&poly, Vec2::ZERO).mass)
        .sum();
    assert!(rel(g_only, gauss) < 1e-12, "{g_only} vs {gauss}");
    // Its first moment is sum of masses times means.
    let first: Vec2 = comps
        .iter()
        .map(|c| c.moments(&poly, Vec2::ZERO).first)
        .fold(Vec2::ZERO, |a, b| a + b);
    let want_first = comps
        .iter()
        .map(|c| c.mean() * c.total_mass())
        .fold(Vec2::ZERO, |a, b| a + b);
    assert!((first - want_first).norm() < 1e-11 * want_first.norm());
    // Second moment about the origin: mass (|m|^2 + tr Sigma).
    for c in &comps {
        let s = c.covariance();
        let want = c.total_mass() * (c.mean().norm_squared() + s[0][0] + s[1][1]);
        let got = c.moments(&poly, Vec2::ZERO).second;
        assert!(rel(got, want) < 1e-11, "{got} vs {want}");
    }
}

#[test]
fn values_and_validation() {
    let c = GaussianComponent::with_covariance(Vec2::new(0.0, 0.0), [[2.0, 1.0], [1.0, 2.0]], 2.0)
        .unwrap();
    // Sigma^-1 = [[2, -1], [-1, 2]] / 3; at q = (1, 1): q^T Sigma^-1 q = 2/3.
    assert!((c.value(Vec2::new(1.0, 1.0)) - 2.0 * (-1.0f64 / 3.0).exp()).abs() < 1e-15);
    assert!(GaussianComponent::isotropic(Vec2::ZERO, 0.0, 1.0).is_err());
    assert!(GaussianComponent::isotropic(Vec2::ZERO, f64::NAN, 1.0).is_err());
    assert!(GaussianComponent::isotropic(Vec2::ZERO, 1.0, -1.0).is_err());
    assert!(GaussianComponent::isotropic(Vec2::new(f64::INFINITY, 0.0), 1.0, 1.0).is_err());
    assert!(GaussianComponent::with_covariance(Vec2::ZERO, [[1.0, 2.0], [2.0, 1.0]], 1.0).is_err());
    assert!(GaussianComponent::with_covariance(Vec2::ZERO, [[1.0, 0.5], [0.4, 1.0]], 1.0).is_err());
    assert!(GaussianMixture::new(0.0, vec![c]).is_err());
    assert!(GaussianMixture::new(f64::NAN, vec![]).is_err());
    let phi = GaussianMixture::new(0.5, vec![c]).unwrap();
    assert!((phi.value(Vec2::new(100.0, 0.0)) - 0.5).abs() < 1e-15);
    assert_eq!(phi.moments(&[], Vec2::ZERO), Moments::ZERO);
}

mod random {
    use super::common;
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(common::proptest_config(48))]

        /// Random covariances, triangles and origins against the semi-analytic
        /// reference: mass and second moment to 1e-10 relative, the first
        /// moment to 1e-10 of its natural scale sqrt(mass * second).
        #[test]
        fn random_gaussians_on_random_triangles(
            s1 in 0.05f64..3.0, s2 in 0.05f64..3.0, rot in 0.0f64..PI,
            mx in -2.0f64..2.0, my in -2.0f64..2.0,
            pts in prop::collection::vec((-6.0f64..6.0, -6.0f64..6.0), 3),
            ox in -6.0f64..6.0, oy in -6.0f64..6.0,
        ) {
            let (s, c) = rot.sin_cos();
            // Sigma = R diag(s1^2, s2^2) R^T
            let (a, b) = (s1 * s1, s2 * s2);
            let cov = [[c * c * a + s * s * b, c * s * (a - b)], [c * s * (a - b), s * s * a + c * c * b]];
            let mut tri = [Vec2::new(pts[0].0, pts[0].1), Vec2::new(pts[1].0, pts[1].1), Vec2::new(pts[2].0, pts[2].1)];
            let area2 = (tri[1] - tri[0]).cross(tri[2] - tri[0]);
            prop_assume!(area2.abs() > 0.5);
            if area2 < 0.0 {
                tri.swap(1, 2);
            }
            let mean = Vec2::new(mx, my);
            let comp = GaussianComponent::with_covariance(mean, cov, 1.0).unwrap();
            let o = Vec2::new(ox, oy);
            let got = comp.moments(&tri, o);
            let want = reference_triangle(mean, cov, 1.0, tri, o);
            prop_assume!(want.mass > 1e-200);
            prop_assert!(rel(got.mass, want.mass) < 1e-10, "mass {} vs {}", got.mass, want.mass);
            prop_assert!(rel(got.second, want.second) < 1e-10, "second {} vs {}", got.second, want.second);
            let scale = want.mass.sqrt() * want.second.sqrt();
            prop_assert!((got.first - want.first).norm() < 1e-10 * scale, "first {:?} vs {:?}", got.first, want.first);
        }
    }

    proptest! {
        #![proptest_config(common::proptest_config(48))]

        /// Random convex polygons from cell-sized (0.05) to environment-sized
        /// (6) under random Gaussians, against the semi-analytic reference
        /// summed over a fan of triangles: exercises every reduction (slab,
        /// local, polar) through the public API, at 1e-10. (Centres stay
        /// within 6 whitened units of the polygon's middle: farther out, the
        /// reference's closed forms on short chords lose more than 1e-10.)
        #[test]
        fn random_gaussians_on_random_convex_polygons(
            s1 in 0.5f64..2.0, s2 in 0.5f64..2.0, rot in 0.0f64..PI,
            cx in -3.0f64..3.0, cy in -3.0f64..3.0,
            size in prop::sample::select(vec![0.05f64, 0.3, 1.0, 3.0, 6.0]),
            aspect in 0.1f64..1.0, tilt in 0.0f64..PI,
            ts in prop::collection::vec(0.0f64..1.0, 3..9),
            ox in -1.0f64..1.0, oy in -1.0f64..1.0,
        ) {
            let (s, c) = rot.sin_cos();
            let (a, b) = (s1 * s1, s2 * s2);
            let cov = [[c * c * a + s * s * b, c * s * (a - b)], [c * s * (a - b), s * s * a + c * c * b]];
            let comp = GaussianComponent::with_covariance(Vec2::ZERO, cov, 1.0).unwrap();
            let mut ts = ts;
            ts.sort_by(|x, y| x.partial_cmp(y).unwrap());
            ts.dedup_by(|x, y| (*x - *y).abs() < 0.03);
            prop_assume!(ts.len() >= 3);
            let (st, ct) = tilt.sin_cos();
            let centre = Vec2::new(cx, cy);
            let poly: Vec<Vec2> = ts
                .iter()
                .map(|t| {
                    let ang = 2.0 * PI * t;
                    let (x, y) = (size * ang.cos(), size * aspect * ang.sin());
                    centre + Vec2::new(ct * x - st * y, st * x + ct * y)
                })
                .collect();
            let o = centre + Vec2::new(ox, oy) * size;
            let got = comp.moments(&poly, o);
            let mut want = Moments::ZERO;
            for k in 1..poly.len() - 1 {
                let tri = [poly[0], poly[k], poly[k + 1]];
                prop_assume!((tri[1] - tri[0]).cross(tri[2] - tri[0]) > 1e-9 * size * size);
                want += reference_triangle(Vec2::ZERO, cov, 1.0, tri, o);
            }
            prop_assume!(want.mass > 1e-200);
            prop_assert!(rel(got.mass, want.mass) < 1e-10, "mass {} vs {}", got.mass, want.mass);
            prop_assert!(rel(got.second, want.second) < 1e-10, "second {} vs {}", got.second, want.second);
            let scale = want.mass.sqrt() * want.second.sqrt();
            prop_assert!((got.first - want.first).norm() < 1e-10 * scale, "first {:?} vs {:?}", got.first, want.first);
        }
    }
}
