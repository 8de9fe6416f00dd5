//! The grid Riemann-sum reference converges to the exact cell integrals.

use trustcov::density::{
    riemann_diagram_moments, riemann_moments, Density, GaussianComponent, GaussianMixture, Moments,
    Uniform,
};
use trustcov::geometry::{power_diagram, Site};
use trustcov::{ConvexPolygon, Vec2};

mod common;
use common::rel;

/// Sum over cells of the relative errors of mass, first and second moments.
fn diagram_error(phi: &dyn Density, env: &ConvexPolygon, sites: &[Site], n: usize) -> f64 {
    let diagram = power_diagram(sites, env);
    let grid = riemann_diagram_moments(phi, env, sites, n);
    let mut err = 0.0;
    for (cell, g) in diagram.cells().zip(&grid) {
        let exact = phi.moments(cell.vertices, sites[cell.site].position);
        err += rel(g.mass, exact.mass)
            + (g.first - exact.first).norm() / (exact.first.norm() + exact.mass)
            + rel(g.second, exact.second);
    }
    err
}

#[test]
fn riemann_error_decreases_with_resolution() {
    let env = common::convex(&[
        [0.0, 0.0],
        [10.0, 0.0],
        [10.0, 8.0],
        [4.0, 10.0],
        [0.0, 7.0],
    ]);
    let sites = [
        Site::new(Vec2::new(2.0, 2.0), 0.0),
        Site::new(Vec2::new(7.5, 1.5), 1.0),
        Site::new(Vec2::new(6.0, 6.5), -0.5),
        Site::new(Vec2::new(2.5, 6.0), 0.3),
        Site::new(Vec2::new(5.0, 4.0), 2.0),
    ];
    let uniform = Uniform { value: 1.0 };
    let mixture = GaussianMixture::new(
        0.05,
        vec![
            GaussianComponent::isotropic(Vec2::new(7.0, 7.0), 1.5, 1.0).unwrap(),
            GaussianComponent::with_covariance(Vec2::new(3.0, 3.0), [[2.0, 0.8], [0.8, 1.0]], 0.7)
                .unwrap(),
        ],
    )
    .unwrap();
    for phi in [&uniform as &dyn Density, &mixture] {
        let errors: Vec<f64> = [50, 100, 200, 400]
            .iter()
            .map(|&n| diagram_error(phi, &env, &sites, n))
            .collect();
        // First-order convergence: each doubling cuts the error, overall by
        // well over a factor of 4 from N = 50 to N = 400.
        for w in errors.windows(2) {
            assert!(w[1] < 0.85 * w[0], "{phi:?}: {errors:?}");
        }
        assert!(errors[3] < errors[0] / 4.0, "{phi:?}: {errors:?}");
        assert!(errors[0] < 0.5, "{phi:?}: {errors:?}");
    }
}

#[test]
fn riemann_masses_cover_the_environment() {
    // Every grid point inside Q goes to exactly one site.
    let env = ConvexPolygon::rectangle(0.0, 0.0, 4.0, 2.0).unwrap();
    let sites = [
        Site::new(Vec2::new(1.0, 1.0), 0.0),
        Site::new(Vec2::new(3.0, 1.0), 0.0),
    ];
    let m = riemann_diagram_moments(&Uniform { value: 2.0 }, &env, &sites, 40);
    // The bisector x = 2 falls between grid columns: each site gets half.
    assert!((m[0].mass - 8.0).abs() < 1e-12 && (m[1].mass - 8.0).abs() < 1e-12);
    // Ties go to the lowest index: identical sites.
    let same = [
        Site::new(Vec2::new(1.0, 1.0), 0.0),
        Site::new(Vec2::new(1.0, 1.0), 0.0),
    ];
    let m = riemann_diagram_moments(&Uniform { value: 1.0 }, &env, &same, 10);
    assert!((m[0].mass - 8.0).abs() < 1e-12);
    assert_eq!(m[1], Moments::ZERO);
    assert!(riemann_diagram_moments(&Uniform::default(), &env, &[], 10).is_empty());
}

#[test]
fn riemann_moments_of_a_rectangle_are_exact_for_uniform_mass() {
    let v = [
        Vec2::new(1.0, 1.0),
        Vec2::new(3.0, 1.0),
        Vec2::new(3.0, 2.0),
        Vec2::new(1.0, 2.0),
    ];
    let o = Vec2::new(0.0, 0.0);
    let m = riemann_moments(&Uniform { value: 3.0 }, &v, o, 64);
    assert!((m.mass - 6.0).abs() < 1e-12);
    // Midpoint rule: exact for linear integrands.
    assert!((m.first - Vec2::new(12.0, 9.0)).norm() < 1e-11);
    let exact = Uniform { value: 3.0 }.moments(&v, o).second;
    assert!(rel(m.second, exact) < 1e-3);
    assert_eq!(
        riemann_moments(&Uniform::default(), &v[..2], o, 10),
        Moments::ZERO
    );
}
