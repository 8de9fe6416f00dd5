//! The work and the accuracy of a rotated covariance near the supported
//! condition number: every adaptive integral converges within its bisection
//! budget, and the moments over polygons cutting the ridge agree with an
//! independent reduction in the covariance's eigenframe.

use super::{GaussianComponent, MAX_CONDITION};
use crate::density::quadrature::{gauss_legendre, work, MAX_BISECTIONS};
use crate::density::Moments;
use crate::geometry::Vec2;
use std::f64::consts::PI;

/// `sqrt(3)` to 26 bits: `K / 2^25`. Its square is exact in `f64`.
const K: f64 = 58_117_981.0;
/// `2^25`.
const TWO_25: f64 = 33_554_432.0;
/// `syy = 1 + J / 2^40`: tunes the determinant (and so the condition number)
/// in steps of `3 / 2^40`.
const J: f64 = 63_525.0;

/// `[[3, s], [s, syy]]` with `s = K / 2^25` just below `sqrt(3)` and `syy`
/// just above 1: eigenvalues near 4 and `det / 4` (condition number 0.9e8),
/// eigenvector of the large one at 30 degrees (`tan 2 theta = 2 s / (3 -
/// syy) ~ sqrt(3)`). Every product in `sxx syy - sxy^2` is exact and the
/// difference of the two is exact (Sterbenz), so the determinant is exact
/// too: `(3 * 2^50 + 3 J 2^10 - K^2) / 2^50`.
fn rotated() -> ([[f64; 2]; 2], f64) {
    let s = K / TWO_25;
    let syy = 1.0 + J / (1024.0 * 1024.0 * 1024.0 * 1024.0);
    let two_50 = TWO_25 * TWO_25;
    let det = (3.0 * two_50 + 3.0 * J * 1024.0 - K * K) / two_50;
    assert_eq!(det, 3.0 * syy - s * s, "the determinant is exact");
    ([[3.0, s], [s, syy]], det)
}

/// The covariance's eigenvalues (large, small) and unit eigenvectors.
struct Eigen {
    large: f64,
    small: f64,
    e1: Vec2,
    e2: Vec2,
}

fn eigen(cov: [[f64; 2]; 2], det: f64) -> Eigen {
    let [[a, b], [_, d]] = cov;
    let half = 0.5 * (a + d);
    let gap = (0.25 * (a - d) * (a - d) + b * b).sqrt();
    let large = half + gap;
    // (Sigma - large) e1 = 0: e1 ~ (b, large - a); large - a ~ 1, no cancellation.
    let e1 = Vec2::new(b, large - a);
    let e1 = e1 * (1.0 / e1.norm());
    Eigen {
        large,
        small: det / large,
        e1,
        e2: Vec2::new(-e1.y, e1.x),
    }
}

/// `int_lo^hi exp(-t^2 / (2 v)) dt` without cancellation in the tails.
fn gauss_chord(lo: f64, hi: f64, v: f64) -> f64 {
    let k = (2.0 * v).sqrt();
    let (a, b) = (lo / k, hi / k);
    let diff = if a >= 0.0 {
        libm::erfc(a) - libm::erfc(b)
    } else if b <= 0.0 {
        libm::erfc(-b) - libm::erfc(-a)
    } else {
        libm::erf(b) - libm::erf(a)
    };
    (PI * v / 2.0).sqrt() * diff
}

/// Mass and first moment about the mean `m` of `exp(-1/2 q^T Sigma^-1 q)`
/// over the convex polygon `poly`, by a different reduction than the
/// crate's: in eigen-coordinates `(s, t)` the density factors, the `t`
/// integral over each chord is an erf difference, and the `s` integral is a
/// 20-point Gauss–Legendre rule on pieces cut at the vertices, every 0.25 in
/// `s`, and wherever an edge crosses `t = j sigma_small / 4` (`|j| <= 64`), so
/// that no piece sees more than a quarter of the ridge's width pass by.
fn eigenframe_moments(poly: &[Vec2], m: Vec2, e: &Eigen) -> (f64, Vec2) {
    let st: Vec<(f64, f64)> = poly
        .iter()
        .map(|&v| ((v - m).dot(e.e1), (v - m).dot(e.e2)))
        .collect();
    let n = st.len();
    let sigma = e.small.sqrt();
    let (s_lo, s_hi) = st
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.0), hi.max(p.0))
        });
    let mut cuts: Vec<f64> = st.iter().map(|p| p.0).collect();
    let mut s = s_lo;
    while s < s_hi {
        cuts.push(s);
        s += 0.25;
    }
    for k in 0..n {
        let (p, q) = (st[k], st[(k + 1) % n]);
        for j in -64..=64 {
            let t = f64::from(j) * sigma / 4.0;
            if (p.1 - t) * (q.1 - t) < 0.0 {
                cuts.push(p.0 + (q.0 - p.0) * (t - p.1) / (q.1 - p.1));
            }
        }
    }
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    // The chord of the polygon at abscissa s.
    let chord = |s: f64| {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for k in 0..n {
            let (p, q) = (st[k], st[(k + 1) % n]);
            if (p.0 - s) * (q.0 - s) <= 0.0 && p.0 != q.0 {
                let t = p.1 + (q.1 - p.1) * (s - p.0) / (q.0 - p.0);
                lo = lo.min(t);
                hi = hi.max(t);
            }
        }
        (lo, hi)
    };
    let rule = gauss_legendre(20);
    let (mut mass, mut first_s, mut first_t) = (0.0, 0.0, 0.0);
    for w in cuts.windows(2) {
        let len = w[1] - w[0];
        for (&x, &wt) in rule.nodes.iter().zip(&rule.weights) {
            let s = w[0] + len * x;
            let (lo, hi) = chord(s);
            if hi <= lo {
                continue;
            }
            let g = len * wt * (-0.5 * s * s / e.large).exp();
            let c0 = gauss_chord(lo, hi, e.small);
            // int t exp(-t^2 / 2v) dt = v (exp(-lo^2 / 2v) - exp(-hi^2 / 2v)).
            let c1 =
                e.small * ((-0.5 * lo * lo / e.small).exp() - (-0.5 * hi * hi / e.small).exp());
            mass += g * c0;
            first_s += g * s * c0;
            first_t += g * c1;
        }
    }
    (mass, e.e1 * first_s + e.e2 * first_t)
}

/// The moments of `c` over `poly` about `origin`, and the work they took.
fn moments_with_work(c: &GaussianComponent, poly: &[Vec2], origin: Vec2) -> (Moments, work::Work) {
    work::take();
    let m = c.moments(poly, origin);
    (m, work::take())
}

/// The work of one polygon's moments is bounded: no adaptive integral spends
/// its bisection budget (so each met its tolerance), a polar pass takes at
/// most two adaptive integrals per edge (split at the foot of the
/// perpendicular), each bisects no more than a smooth integrand does (a few
/// dozen times, not thousands), and all rules together evaluate fewer nodes
/// than a sixteenth of what one adaptive integral may spend.
fn assert_work_bounded(w: &work::Work, edges: usize, what: &str) {
    assert!(
        w.most_bisections < MAX_BISECTIONS,
        "{what}: an adaptive integral spent its whole budget ({w:?})"
    );
    assert!(w.most_bisections <= 64, "{what}: {w:?}");
    assert!(w.adaptive_calls <= 2 * edges as u64, "{what}: {w:?}");
    let one_budget = 12 * (2 * u64::from(MAX_BISECTIONS) + 1);
    assert!(w.nodes <= one_budget / 16, "{what}: {w:?}");
}

#[test]
fn a_rotated_covariance_at_nine_tenths_of_the_limit_is_cheap_and_exact() {
    let (cov, det) = rotated();
    let e = eigen(cov, det);
    let condition = e.large / e.small;
    assert!(
        (0.85 * MAX_CONDITION..0.95 * MAX_CONDITION).contains(&condition),
        "condition {condition:e}"
    );
    let angle = e.e1.y.atan2(e.e1.x).to_degrees();
    assert!((angle - 30.0).abs() < 1e-3, "{angle}");
    let mean = Vec2::new(0.5, -0.25);
    let c = GaussianComponent::with_covariance(mean, cov, 1.0).unwrap();
    let total = 2.0 * PI * det.sqrt();

    // (1) A box holding all the mass (its edges are 50 sigma_large away):
    // the closed forms over the plane.
    let o = Vec2::new(3.0, 1.0);
    let big = [
        Vec2::new(-100.0, -100.0),
        Vec2::new(100.0, -100.0),
        Vec2::new(100.0, 100.0),
        Vec2::new(-100.0, 100.0),
    ];
    let (m, w) = moments_with_work(&c, &big, o);
    assert_work_bounded(&w, 4, "box");
    let d = mean - o;
    assert!(
        (m.mass - total).abs() <= 1e-12 * total,
        "{} vs {total}",
        m.mass
    );
    assert!((m.first - d * total).norm() <= 1e-12 * total * d.norm());
    let second = total * (cov[0][0] + cov[1][1] + d.norm_squared());
    assert!((m.second - second).abs() <= 1e-12 * second);

    // (2) Polygons cutting across the ridge (width sigma_small ~ 2.1e-4):
    // an eigen-aligned rectangle, an oblique hexagon through the mean, a
    // quadrilateral holding a stretch of the ridge away from the mean and a
    // triangle that only reaches into one flank. Tolerance: the vertices'
    // rounding moves them by ~1e-15, 5e-12 of sigma_small.
    let at = |s: f64, t: f64| mean + e.e1 * s + e.e2 * (t * e.small.sqrt());
    let polygons: Vec<(&str, Vec<Vec2>)> = vec![
        (
            "rectangle",
            vec![at(-3.0, -1.5), at(2.0, -1.5), at(2.0, 2.5), at(-3.0, 2.5)],
        ),
        (
            "hexagon",
            vec![
                Vec2::new(-1.0, -2.0),
                Vec2::new(1.5, -1.5),
                Vec2::new(2.5, 0.5),
                Vec2::new(1.0, 2.0),
                Vec2::new(-1.5, 1.0),
                Vec2::new(-2.0, -0.5),
            ],
        ),
        (
            "stretch",
            vec![at(1.0, -40.0), at(4.0, -30.0), at(5.0, 50.0), at(1.5, 20.0)],
        ),
        ("flank", vec![at(-1.0, 0.5), at(1.0, 1.0), at(0.0, 6.0)]),
    ];
    // The reference itself gives the whole mass on the big box.
    let (mass, first) = eigenframe_moments(&big, mean, &e);
    assert!((mass - total).abs() <= 1e-12 * total, "{mass} vs {total}");
    assert!(first.norm() <= 1e-12 * total);
    for (what, poly) in &polygons {
        let (m, w) = moments_with_work(&c, poly, mean);
        assert_work_bounded(&w, poly.len(), what);
        let (mass, first) = eigenframe_moments(poly, mean, &e);
        assert!(mass > 1e-6 * total, "{what}: the polygon misses the ridge");
        assert!(
            (m.mass - mass).abs() <= 1e-10 * mass,
            "{what}: {} vs {mass} ({:e})",
            m.mass,
            (m.mass - mass) / mass
        );
        let r = poly.iter().map(|&v| (v - mean).norm()).fold(0.0, f64::max);
        assert!(
            (m.first - first).norm() <= 1e-10 * mass * r,
            "{what}: {:?} vs {first:?}",
            m.first
        );
        eprintln!("{what}: {w:?}, mass {:e} relative", (m.mass - mass) / mass);
    }
}
