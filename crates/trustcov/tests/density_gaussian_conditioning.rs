//! Nearly singular covariances: refused beyond the supported condition
//! number (a clear error instead of a quadrature that recurses for minutes),
//! and accurate up to it (against the erf closed form on a rectangle).

use trustcov::density::{GaussianComponent, GaussianError};
use trustcov::Vec2;

/// `int_a^b exp(-x^2 / (2 s^2)) dx`.
fn gauss_1d(a: f64, b: f64, s: f64) -> f64 {
    let k = s * std::f64::consts::SQRT_2;
    s * (std::f64::consts::PI / 2.0).sqrt() * (libm_erf(b / k) - libm_erf(a / k))
}

/// erf by its continued-fraction-free series / asymptotic (1e-15 accurate
/// for the arguments used here): Abramowitz-Stegun 7.1.26 is too coarse, so
/// sum the Taylor series for |x| < 3 and use erfc's asymptotic tail beyond.
fn libm_erf(x: f64) -> f64 {
    if x.abs() >= 6.0 {
        return x.signum();
    }
    // Taylor series of erf converges for all x; 200 terms at |x| < 6.
    let mut term = x;
    let mut sum = x;
    for n in 1..400 {
        term *= -x * x / n as f64;
        let add = term / (2 * n + 1) as f64;
        sum += add;
        if add.abs() < 1e-17 * sum.abs() {
            break;
        }
    }
    sum * 2.0 / std::f64::consts::PI.sqrt()
}

#[test]
fn ill_conditioned_covariances_are_refused_with_a_clear_error() {
    for cov in [
        [[1.0, 0.999_999_999_9], [0.999_999_999_9, 1.0]],
        [[1e4, 0.0], [0.0, 1e-6]],
    ] {
        let err = GaussianComponent::with_covariance(Vec2::new(5.0, 5.0), cov, 1.0).unwrap_err();
        assert!(matches!(err, GaussianError::Covariance(..)), "{err}");
        assert!(err.to_string().contains("condition number"), "{err}");
    }
}

#[test]
fn the_supported_condition_number_integrates_accurately() {
    // Axis-aligned, condition number 1e8 (the limit): the moments over a
    // rectangle are products of 1-D erf integrals.
    let (sx, sy) = (100.0, 0.01);
    let c = GaussianComponent::with_covariance(
        Vec2::new(5.0, 5.0),
        [[sx * sx, 0.0], [0.0, sy * sy]],
        1.0,
    )
    .unwrap();
    let (x0, x1, y0, y1) = (1.0, 9.0, 4.99, 5.02);
    let rect = [
        Vec2::new(x0, y0),
        Vec2::new(x1, y0),
        Vec2::new(x1, y1),
        Vec2::new(x0, y1),
    ];
    let m = c.moments(&rect, Vec2::new(5.0, 5.0));
    let truth = gauss_1d(x0 - 5.0, x1 - 5.0, sx) * gauss_1d(y0 - 5.0, y1 - 5.0, sy);
    assert!(
        (m.mass - truth).abs() <= 1e-9 * truth,
        "{} vs {truth}",
        m.mass
    );
}
