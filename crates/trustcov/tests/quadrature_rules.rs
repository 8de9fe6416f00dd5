//! The boundary law's edge quadrature: `gauss_legendre_segment` is the
//! 3-point Gauss-Legendre rule (exact for degree <= 5 along the segment, not
//! for degree 6, with the classical remainder for smooth readings), and
//! `SensorModel::edge_integral`'s default uses it, including inside the
//! boundary law (eq. 9).

use std::sync::Arc;
use trustcov::density::Uniform;
use trustcov::model::sensor::gauss_legendre_segment;
use trustcov::model::{ControlParams, Quadratic, SensorContext, SensorModel, TrustLaw};
use trustcov::simulation::{Method, Simulator};
use trustcov::{ConvexPolygon, Vec2};

mod common;

/// A polynomial in t, coefficients from degree 0 up.
#[derive(Clone, Debug)]
struct Poly(Vec<f64>);

impl Poly {
    fn mul(&self, o: &Poly) -> Poly {
        let mut c = vec![0.0; self.0.len() + o.0.len() - 1];
        for (i, a) in self.0.iter().enumerate() {
            for (j, b) in o.0.iter().enumerate() {
                c[i + j] += a * b;
            }
        }
        Poly(c)
    }
    fn pow(&self, k: u32) -> Poly {
        (0..k).fold(Poly(vec![1.0]), |acc, _| acc.mul(self))
    }
    /// `int_0^1 p(t) dt`.
    fn integral_01(&self) -> f64 {
        self.0
            .iter()
            .enumerate()
            .map(|(k, c)| c / (k as f64 + 1.0))
            .sum()
    }
}

/// `int_{[a,b]} x^i y^j ds` exactly: along `q(t) = a + t (b - a)` the monomial
/// is a polynomial of degree i + j in t.
fn exact_monomial(i: u32, j: u32, a: Vec2, b: Vec2) -> f64 {
    let x = Poly(vec![a.x, b.x - a.x]);
    let y = Poly(vec![a.y, b.y - a.y]);
    x.pow(i).mul(&y.pow(j)).integral_01() * a.distance(b)
}

fn segments() -> Vec<(Vec2, Vec2)> {
    vec![
        (Vec2::new(0.3, -1.2), Vec2::new(2.1, 0.7)),
        (Vec2::new(-1.0, 2.0), Vec2::new(-1.0, -0.5)), // vertical
        (Vec2::new(4.0, 1.5), Vec2::new(0.5, 1.5)),    // horizontal, reversed
    ]
}

fn rel_err(got: f64, want: f64) -> f64 {
    (got - want).abs() / want.abs().max(1e-300)
}

#[test]
fn exact_for_every_monomial_of_degree_up_to_5() {
    for (a, b) in segments() {
        for deg in 0..=5u32 {
            for i in 0..=deg {
                let j = deg - i;
                let want = exact_monomial(i, j, a, b);
                let got = gauss_legendre_segment(|q| q.x.powi(i as i32) * q.y.powi(j as i32), a, b);
                let scale: f64 = [a, b]
                    .iter()
                    .map(|p| p.x.abs().max(p.y.abs()).max(1.0).powi(deg as i32))
                    .fold(0.0, f64::max)
                    * a.distance(b);
                assert!(
                    (got - want).abs() <= 1e-14 * scale,
                    "x^{i} y^{j} on {a:?}-{b:?}: {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn exact_for_degree_4_and_5_polynomials_in_arc_length() {
    // f = s^4 and s^5 (s = distance from a along the segment): L^5/5, L^6/6.
    for (a, b) in segments() {
        let len = a.distance(b);
        let s = |q: Vec2| q.distance(a);
        let i4 = gauss_legendre_segment(|q| s(q).powi(4), a, b);
        let i5 = gauss_legendre_segment(|q| s(q).powi(5) - 3.0 * s(q).powi(2) + 1.0, a, b);
        assert!(rel_err(i4, len.powi(5) / 5.0) < 1e-14, "{i4}");
        let want5 = len.powi(6) / 6.0 - len.powi(3) + len;
        assert!(rel_err(i5, want5) < 1e-13, "{i5} vs {want5}");
    }
}

#[test]
fn not_exact_for_degree_6_with_the_3_point_error() {
    // On [-1, 1]: int x^6 = 2/7; the 3-point rule gives 2 (5/9)(3/5)^3 = 6/25
    // (the 2-point rule 2/27, the 4-point rule 2/7 exactly). Along a segment
    // of length L with u = (s - L/2) / (L/2), f = u^6 integrates to
    // (L/2) 2/7 and the rule gives (L/2) 6/25.
    for (a, b) in segments() {
        let len = a.distance(b);
        let u = |q: Vec2| (q.distance(a) - 0.5 * len) / (0.5 * len);
        let got = gauss_legendre_segment(|q| u(q).powi(6), a, b);
        let want_rule = 0.5 * len * 6.0 / 25.0;
        let exact = 0.5 * len * 2.0 / 7.0;
        assert!(rel_err(got, want_rule) < 1e-13, "{got} vs {want_rule}");
        assert!(rel_err(got, exact) > 0.1);
    }
}

#[test]
fn smooth_readings_obey_the_gauss_legendre_remainder() {
    // For n = 3 points on an interval of length L:
    // |E| <= L^7 (3!)^4 / (7 (6!)^3) max |f^(6)| = L^7 / 2_016_000 max |f^(6)|.
    // f(q) = exp(k u . q) along the unit direction u: f^(6) = k^6 f.
    let k = 1.7;
    for (a, b) in segments() {
        let len = a.distance(b);
        let dir = (b - a) / len;
        let f = |q: Vec2| (k * dir.dot(q)).exp();
        let (fa, fb) = (f(a), f(b));
        let exact = (fb - fa) / k;
        let got = gauss_legendre_segment(f, a, b);
        let bound = len.powi(7) / 2_016_000.0 * k.powi(6) * fa.max(fb);
        let err = (got - exact).abs();
        assert!(err <= bound, "error {err:e} above the bound {bound:e}");
        // And the rule is really used: the error is not round-off-small for the
        // long segments, so a higher-order rule would be visible too.
        if len > 3.0 {
            assert!(err > 1e-9 * exact.abs(), "error {err:e}");
        }
    }
    // A degenerate segment integrates to 0.
    let p = Vec2::new(1.0, 1.0);
    assert_eq!(gauss_legendre_segment(|_| 1.0, p, p), 0.0);
}

/// A sensor that does not override `edge_integral`: the quartic
/// `gamma(q) = -beta (|q - p|^2 - h)^2 + |q - p|^2` (degree 4 in q, so the
/// default rule is exact).
#[derive(Debug)]
struct Quartic {
    beta: f64,
}

impl SensorModel for Quartic {
    fn reading(&self, ctx: &SensorContext, q: Vec2) -> f64 {
        let d2 = (q - ctx.position).norm_squared();
        -self.beta * (d2 - ctx.health).powi(2) + d2
    }
    fn consensus_gain(&self) -> f64 {
        self.beta
    }
}

/// The quadratic sensor of eq. (7) without its closed-form edge integral.
#[derive(Debug)]
struct QuadraticByDefault(Quadratic);

impl SensorModel for QuadraticByDefault {
    fn reading(&self, ctx: &SensorContext, q: Vec2) -> f64 {
        self.0.reading(ctx, q)
    }
    fn consensus_gain(&self) -> f64 {
        self.0.consensus_gain()
    }
}

fn ctx(p: Vec2, h: f64) -> SensorContext {
    SensorContext {
        robot: 0,
        position: p,
        health: h,
        time: 0.0,
        step: 0,
    }
}

#[test]
fn the_default_edge_integral_is_exact_for_a_quartic_sensor() {
    let s = Quartic { beta: 0.8 };
    let p = Vec2::new(0.4, -0.3);
    let h = 0.7;
    for (a, b) in segments() {
        // Along q(t) = a + t e: |q - p|^2 = |u|^2 + 2 u.e t + |e|^2 t^2, u = a - p.
        let u = a - p;
        let e = b - a;
        let d2 = Poly(vec![u.norm_squared(), 2.0 * u.dot(e), e.norm_squared()]);
        let shifted = Poly(vec![d2.0[0] - h, d2.0[1], d2.0[2]]);
        let reading = Poly(
            shifted
                .mul(&shifted)
                .0
                .iter()
                .map(|c| -s.beta * c)
                .collect(),
        );
        let want = (reading.integral_01() + d2.integral_01()) * a.distance(b);
        let got = s.edge_integral(&ctx(p, h), a, b);
        assert!(rel_err(got, want) < 1e-13, "{got} vs {want}");
    }
}

#[test]
fn the_boundary_law_uses_the_sensors_edge_integral() {
    // The same swarm under eq. (9) with the closed-form quadratic sensor and
    // with the same readings integrated by the default rule: equal rates (the
    // rule is exact for the quadratic reading), and different from the point
    // law, so the boundary law is not reading midpoints only.
    let state = common::swarm_at_start(
        &[[1.0, 1.2], [4.0, 1.0], [2.5, 3.5], [4.2, 4.4]],
        &[0.3, 0.9, 0.1, 0.5],
        &[1.0, 0.2, 0.6, 0.4],
    );
    let sim = |sensor: Arc<dyn SensorModel>, law| Simulator {
        environment: ConvexPolygon::rectangle(0.0, 0.0, 5.0, 5.0).unwrap(),
        density: Arc::new(Uniform { value: 1.0 }),
        sensor,
        control: ControlParams {
            law,
            ..ControlParams::default()
        },
        method: Method::Euler,
        dt: 0.01,
        adversaries: Default::default(),
    };
    let closed = sim(Arc::new(Quadratic { alpha: 1.4 }), TrustLaw::Boundary).evaluate(&state);
    let generic = sim(
        Arc::new(QuadraticByDefault(Quadratic { alpha: 1.4 })),
        TrustLaw::Boundary,
    )
    .evaluate(&state);
    for (c, g) in closed.updates.iter().zip(&generic.updates) {
        assert!(
            (c.w_dot - g.w_dot).abs() <= 1e-12 * c.w_dot.abs().max(1.0),
            "{} vs {}",
            c.w_dot,
            g.w_dot
        );
    }
    let quartic = sim(Arc::new(Quartic { beta: 0.8 }), TrustLaw::Boundary).evaluate(&state);
    // Eq. (9) for the quartic sensor by hand, from the edges and the exact
    // integrals along them (the default rule is exact for degree 4).
    let s = Quartic { beta: 0.8 };
    for (i, u) in quartic.updates.iter().enumerate() {
        let cell = quartic.diagram.cell(i);
        let mut sum = 0.0;
        for e in cell.neighbors {
            let exact = |k: usize| {
                let p = state.positions[k];
                let hk = state.health[k];
                // Simpson would be exact only to degree 3; use a 2-panel
                // composite 5-point Newton-Cotes (Boole, exact to degree 5).
                let f = |t: f64| s.reading(&ctx(p, hk), e.start.lerp(e.end, t));
                (7.0 * f(0.0) + 32.0 * f(0.25) + 12.0 * f(0.5) + 32.0 * f(0.75) + 7.0 * f(1.0))
                    / 90.0
                    * e.length()
            };
            sum += exact(i) - exact(e.site);
        }
        let mass = u.moments.mass;
        let want = 1.0 / (2.0 * mass) * sum;
        assert!(
            (u.w_dot - want).abs() <= 1e-10 * want.abs().max(1.0),
            "robot {i}: {} vs {want}",
            u.w_dot
        );
    }
    let point = sim(Arc::new(Quartic { beta: 0.8 }), TrustLaw::Point).evaluate(&state);
    assert!(point
        .updates
        .iter()
        .zip(&quartic.updates)
        .any(|(p, b)| (p.w_dot - b.w_dot).abs() > 1e-3));
}
