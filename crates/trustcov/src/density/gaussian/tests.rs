//! Unit tests of the reductions against each other and against closed forms.

use super::{local::*, polar::*, slab::*, tables::*, whitened::*};

use crate::geometry::Vec2;

#[test]
fn radial_series_matches_closed_form_at_the_switch() {
    let r = 2.0;
    let s = radial(r);
    let e = (-0.5 * r * r).exp();
    let closed = [
        1.0 - e,
        SQRT_PI_2 * libm::erf(r / std::f64::consts::SQRT_2) - r * e,
        2.0 - (r * r + 2.0) * e,
    ];
    for k in 0..3 {
        assert!((s[k] - closed[k]).abs() < 1e-15 * closed[k], "{k}");
    }
    let t = radial_tail(r);
    assert!((s[0] + t[0] - 1.0).abs() < 1e-15);
    assert!((s[1] + t[1] - SQRT_PI_2).abs() < 1e-15);
    assert!((s[2] + t[2] - 2.0).abs() < 1e-15);
}

#[test]
fn local_and_polar_agree() {
    // A polygon where both reductions are valid.
    let u = [
        Vec2::new(0.3, -0.2),
        Vec2::new(1.1, 0.1),
        Vec2::new(0.9, 0.8),
        Vec2::new(0.2, 0.6),
    ];
    let uo = Vec2::new(0.4, 0.1);
    let a = local_moments(&u, uo);
    let p = whitened_polar_about(&u, uo, false);
    let q = whitened_polar_about(&u, uo, true);
    for (x, y) in [
        (a.mass, p.mass),
        (a.first.x, p.first.x),
        (a.first.y, p.first.y),
        (a.second[0], p.second[0]),
        (a.second[1], p.second[1]),
        (a.second[2], p.second[2]),
        (a.mass, q.mass),
        (a.second[2], q.second[2]),
    ] {
        assert!((x - y).abs() < 1e-13 * a.mass, "{x} vs {y}");
    }
}

fn whitened_polar_about(u: &[Vec2], uo: Vec2, tails: bool) -> WhiteMoments {
    let c = polar_moments(u, tails);
    let m = c.mass;
    let f = c.first;
    WhiteMoments {
        mass: m,
        first: f - uo * m,
        second: [
            c.second[0] - 2.0 * uo.x * f.x + uo.x * uo.x * m,
            c.second[1] - uo.x * f.y - uo.y * f.x + uo.x * uo.y * m,
            c.second[2] - 2.0 * uo.y * f.y + uo.y * uo.y * m,
        ],
    }
}

fn vertex_mean(u: &[Vec2]) -> Vec2 {
    u.iter().fold(Vec2::ZERO, |s, &v| s + v) / u.len() as f64
}

/// Largest deviation of `a` from `b`, the moments over the polygon `u`
/// about `uo`, relative to the natural scales `mass`, `mass * r` and
/// `mass * r^2` (`r` the polygon's farthest vertex from `uo`).
fn deviation(a: &WhiteMoments, b: &WhiteMoments, u: &[Vec2], uo: Vec2) -> f64 {
    let r = u.iter().map(|&v| (v - uo).norm()).fold(0.0, f64::max);
    let m = b.mass;
    let mut worst = (a.mass - b.mass).abs() / m;
    worst = worst.max((a.first - b.first).norm() / (m * r));
    for k in 0..3 {
        worst = worst.max((a.second[k] - b.second[k]).abs() / (m * r * r));
    }
    worst
}

/// A convex polygon: `k` sorted angles on an ellipse with half-axes
/// `ra`, `rb`, rotated by `rot`, centred at `c`.
fn ellipse_polygon(c: Vec2, ra: f64, rb: f64, rot: f64, mut ts: Vec<f64>) -> Vec<Vec2> {
    ts.sort_by(f64::total_cmp);
    ts.dedup_by(|a, b| (*a - *b).abs() < 0.01);
    let (s, co) = rot.sin_cos();
    ts.iter()
        .map(|t| {
            let a = 2.0 * std::f64::consts::PI * t;
            let (x, y) = (ra * a.cos(), rb * a.sin());
            c + Vec2::new(co * x - s * y, s * x + co * y)
        })
        .collect()
}

#[test]
fn slab_reduction_on_fixed_cases() {
    // A triangle, a sliver and a cell far out, each against the 16 x 16 rule.
    let cases: [(Vec<Vec2>, Vec2); 3] = [
        (
            vec![
                Vec2::new(0.3, -0.2),
                Vec2::new(1.1, 0.1),
                Vec2::new(0.2, 0.6),
            ],
            Vec2::new(0.4, 0.1),
        ),
        (
            vec![
                Vec2::new(-0.5, 0.0),
                Vec2::new(0.5, 0.001),
                Vec2::new(0.49, 0.002),
            ],
            Vec2::new(3.0, -1.0),
        ),
        (
            ellipse_polygon(
                Vec2::new(6.0, -4.0),
                0.2,
                0.1,
                0.4,
                vec![0.0, 0.15, 0.3, 0.55, 0.7, 0.9],
            ),
            Vec2::new(6.1, -4.0),
        ),
    ];
    for (k, (u, uo)) in cases.iter().enumerate() {
        let fast = slab_moments(u, vertex_mean(u), *uo).expect("slab path applies");
        let reference = local_moments(u, *uo);
        let dev = deviation(&fast, &reference, u, *uo);
        assert!(dev < 1e-13, "case {k}: {dev:e}");
    }
}

#[test]
fn chord_integrals_match_closed_forms() {
    for &(yl, yh) in &[
        (-1.0, 1.0),
        (-0.3, 0.7),
        (0.2, 0.2001),
        (-0.9, -0.85),
        (0.0, 1.0),
    ] {
        let got = chord_integrals(yl, yh, chord_terms(1.0));
        let g = |y: f64| {
            let e = (-0.5 * y * y).exp();
            let g0 = SQRT_PI_2 * libm::erf(y / std::f64::consts::SQRT_2);
            [g0, 1.0 - e, g0 - y * e]
        };
        let (a, b) = (g(yl), g(yh));
        for j in 0..3 {
            let want = b[j] - a[j];
            // The closed forms cancel on short chords: compare at their accuracy.
            let tol = 1e-15 * (1.0 + a[j].abs() + b[j].abs()) + 1e-15 * want.abs();
            assert!(
                (got[j] - want).abs() <= tol,
                "{yl} {yh} j={j}: {} vs {want}",
                got[j]
            );
        }
    }
}

#[test]
fn order_table_grows_with_both_parameters() {
    let [t0, t1] = order_table();
    for t in [t0, t1] {
        for i in 0..=ORDER_NA {
            for j in 0..=ORDER_NW {
                let m = t[i][j];
                if i < ORDER_NA && t[i + 1][j] != 0 {
                    assert!(m != 0 && m <= t[i + 1][j]);
                }
                if j < ORDER_NW && t[i][j + 1] != 0 {
                    assert!(m != 0 && m <= t[i][j + 1]);
                }
                // The wider bucket's bound is larger.
                assert!(t1[i][j] == 0 || (t0[i][j] != 0 && t0[i][j] <= t1[i][j]));
            }
        }
    }
    assert!(t0[0][0] >= 2 && t0[6][1] <= 12);
}

mod random {
    use super::*;
    use proptest::prelude::*;
    use proptest::test_runner::TestCaseError;

    /// `u`, unless it has fewer than 3 vertices or is a sliver seen from the
    /// centre (the polar fan's signed triangles then cancel: its error grows
    /// with the fan's total area over the polygon's).
    fn non_sliver(u: Vec<Vec2>) -> Result<Vec<Vec2>, TestCaseError> {
        prop_assume!(u.len() >= 3);
        let n = u.len();
        let area: f64 = (0..n).map(|k| u[k].cross(u[(k + 1) % n])).sum::<f64>() / 2.0;
        let fan: f64 = (0..n)
            .map(|k| u[k].cross(u[(k + 1) % n]).abs())
            .sum::<f64>()
            / 2.0;
        prop_assume!(area > 0.0 && fan <= 30.0 * area);
        Ok(u)
    }

    /// A slab reduction's moments `fast` (when it applied) against the polar
    /// reduction's over `u` about `uo`, at 1e-12 of the natural scales.
    fn against_polar(
        fast: Option<WhiteMoments>,
        u: &[Vec2],
        uo: Vec2,
    ) -> Result<(), TestCaseError> {
        prop_assume!(fast.is_some());
        let fast = fast.unwrap();
        let tails = distance_to_polygon(u) >= 1.0;
        let reference = whitened_polar_about(u, uo, tails);
        prop_assume!(reference.mass > 1e-250);
        let dev = deviation(&fast, &reference, u, uo);
        prop_assert!(dev < 1e-12, "{dev:e}");
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            max_global_rejects: 1 << 16,
            ..ProptestConfig::with_cases(256)
        })]

        /// Small whitened polygons anywhere within 8 of the centre: the
        /// slab reduction against the fixed 16 x 16 rule, at 1e-12 of
        /// the natural scales.
        #[test]
        fn slab_agrees_with_the_16x16_rule(
            rho in 0.0f64..8.0, phi in 0.0f64..6.3,
            fa in 0.01f64..1.0, fb in 0.01f64..1.0, rot in 0.0f64..3.2,
            ts in prop::collection::vec(0.0f64..1.0, 3..10),
            ox in -1.0f64..1.0, oy in -1.0f64..1.0,
        ) {
            // Sizes shrink with the distance, so that the 16 x 16 rule
            // stays exact (2 delta (rho + delta) <= 6).
            let lim = (1.0 / (rho + 0.3)).min(0.6);
            let c = Vec2::new(rho * phi.cos(), rho * phi.sin());
            let u = ellipse_polygon(c, fa * lim, fb * lim, rot, ts);
            prop_assume!(u.len() >= 3);
            let delta = u.iter().map(|&v| (v - vertex_mean(&u)).norm()).fold(0.0, f64::max);
            let rho_c = vertex_mean(&u).norm();
            prop_assume!(2.0 * delta * (rho_c + delta) <= 6.0);
            let uo = c + Vec2::new(ox, oy) * lim;
            let fast = slab_moments(&u, vertex_mean(&u), uo);
            prop_assert!(fast.is_some());
            let fast = fast.unwrap();
            let reference = local_moments(&u, uo);
            prop_assume!(reference.mass > 1e-250);
            let dev = deviation(&fast, &reference, &u, uo);
            prop_assert!(dev < 1e-12, "{dev:e}");
        }

        /// Larger whitened polygons (up to 2 across the axis, 6 along
        /// it), where the slab path still applies: against the polar
        /// reduction, at 1e-12. Polygons are kept away from slivers seen
        /// from the centre, where the polar fan's signed triangles cancel
        /// (its error grows with the fan's total area over the polygon's).
        #[test]
        fn slab_agrees_with_the_polar_reduction(
            cx in -6.0f64..6.0, cy in -6.0f64..6.0,
            ra in 0.05f64..3.0, rb in 0.05f64..3.0, rot in 0.0f64..3.2,
            ts in prop::collection::vec(0.0f64..1.0, 3..10),
            ox in -3.0f64..3.0, oy in -3.0f64..3.0,
        ) {
            let c = Vec2::new(cx, cy);
            let u = non_sliver(ellipse_polygon(c, ra, rb, rot, ts))?;
            let uo = c + Vec2::new(ox, oy);
            against_polar(slab_moments(&u, vertex_mean(&u), uo), &u, uo)?;
        }

        /// Big whitened polygons (up to 10 across) that need halving by
        /// lines through the centre: the split slab reduction against the
        /// polar one, at 1e-12 (non-slivers, as above).
        #[test]
        fn split_slab_agrees_with_the_polar_reduction(
            cx in -4.0f64..4.0, cy in -4.0f64..4.0,
            ra in 1.0f64..5.0, rb in 1.0f64..5.0, rot in 0.0f64..3.2,
            ts in prop::collection::vec(0.0f64..1.0, 3..10),
            ox in -3.0f64..3.0, oy in -3.0f64..3.0,
        ) {
            let c = Vec2::new(cx, cy);
            let u = non_sliver(ellipse_polygon(c, ra, rb, rot, ts))?;
            let uo = c + Vec2::new(ox, oy);
            against_polar(split_slab_moments(&u, vertex_mean(&u), uo, SPLIT_DEPTH), &u, uo)?;
        }
    }

    /// The case the issue-12 hunt found (proptest seed 192 of
    /// `split_slab_agrees_with_the_polar_reduction`): the polar reference's
    /// adaptive quadrature bisected without end on it before the integrator
    /// got its work budget. It must now finish. Its integrand is noisy here
    /// (that is why the bisection never met 1e-14), so the reference itself
    /// is good to about 4e-10 on this input, not to the 1e-12 the property
    /// test asks of typical cases: the agreement is checked at 1e-9.
    #[test]
    fn polar_reference_of_the_hunted_seed_192_case_finishes() {
        let c = Vec2::new(-2.164744841863273, -2.6486018977282577);
        let ts = vec![
            0.48095887631700657,
            0.33424662095932955,
            0.29503564889145223,
            0.9161794441000446,
            0.05455512154539958,
        ];
        let u = ellipse_polygon(
            c,
            4.161694615258561,
            3.3003417370473884,
            1.345267139721869,
            ts,
        );
        let uo = c + Vec2::new(1.4637702485936228, 1.687867967637609);
        let tails = distance_to_polygon(&u) >= 1.0;
        let reference = whitened_polar_about(&u, uo, tails);
        assert!(reference.mass.is_finite() && reference.mass > 0.0);
        if let Some(fast) = split_slab_moments(&u, vertex_mean(&u), uo, SPLIT_DEPTH) {
            let dev = deviation(&fast, &reference, &u, uo);
            assert!(dev < 1e-9, "{dev:e}");
        }
    }
}
