//! Numerical quadrature used by the Gaussian integrals: Gauss–Legendre rules
//! (nodes computed by Newton's method on the Legendre recurrence), an adaptive
//! bisection integrator for smooth vector-valued functions of one variable and
//! a collapsed (Duffy) tensor rule on triangles.

use crate::geometry::Vec2;
use std::sync::OnceLock;

/// A Gauss–Legendre rule on `[0, 1]`: nodes and weights.
#[derive(Clone, Debug)]
pub(crate) struct GaussLegendre {
    /// Nodes in `(0, 1)`, increasing.
    pub nodes: Vec<f64>,
    /// Weights, summing to 1.
    pub weights: Vec<f64>,
}

impl GaussLegendre {
    /// The `n`-point rule on `[0, 1]`, exact for polynomials of degree `2n - 1`.
    pub fn new(n: usize) -> Self {
        assert!(n >= 1);
        let mut nodes = vec![0.0; n];
        let mut weights = vec![0.0; n];
        for i in 0..n.div_ceil(2) {
            // Initial guess (Tricomi), then Newton on P_n.
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (p, d) = legendre(n, x);
                dp = d;
                let dx = p / d;
                x -= dx;
                if dx.abs() <= 1e-17 {
                    break;
                }
            }
            let (_, d) = legendre(n, x);
            if d.is_finite() {
                dp = d;
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            // x is the i-th largest root on [-1, 1]; map to [0, 1].
            nodes[n - 1 - i] = 0.5 * (1.0 + x);
            weights[n - 1 - i] = 0.5 * w;
            nodes[i] = 0.5 * (1.0 - x);
            weights[i] = 0.5 * w;
        }
        GaussLegendre { nodes, weights }
    }
}

/// `(P_n(x), P_n'(x))` by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let mut p0 = 1.0;
    let mut p1 = x;
    for k in 2..=n {
        let k = k as f64;
        let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    let nf = n as f64;
    let d = nf * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

/// The 12-point rule used by the adaptive integrator.
pub(crate) fn gl12() -> &'static GaussLegendre {
    static RULE: OnceLock<GaussLegendre> = OnceLock::new();
    RULE.get_or_init(|| GaussLegendre::new(12))
}

/// The 16-point rule used on triangles.
pub(crate) fn gl16() -> &'static GaussLegendre {
    static RULE: OnceLock<GaussLegendre> = OnceLock::new();
    RULE.get_or_init(|| GaussLegendre::new(16))
}

fn apply<const N: usize>(f: &impl Fn(f64) -> [f64; N], a: f64, b: f64) -> ([f64; N], [f64; N]) {
    let rule = gl12();
    let h = b - a;
    let mut sum = [0.0; N];
    let mut abs = [0.0; N];
    for (&x, &w) in rule.nodes.iter().zip(&rule.weights) {
        let v = f(a + h * x);
        for c in 0..N {
            sum[c] += w * h * v[c];
            abs[c] += w * h * v[c].abs();
        }
    }
    (sum, abs)
}

/// Integrates the smooth `f: [a, b] -> R^N` by adaptive bisection with the
/// 12-point Gauss–Legendre rule: an interval is accepted when its estimate and
/// the sum of its halves' estimates agree, in every component, to `rel` times
/// the integral of `|f_c|` over the whole of `[a, b]` (the halves' value, far
/// more accurate than the tolerance, is kept). Depth is capped at 48.
pub(crate) fn integrate_adaptive<const N: usize>(
    f: &impl Fn(f64) -> [f64; N],
    a: f64,
    b: f64,
    rel: f64,
) -> [f64; N] {
    if a.is_nan() || b.is_nan() || b <= a {
        return [0.0; N];
    }
    let (whole, abs) = apply(f, a, b);
    let mut tol = [0.0; N];
    for c in 0..N {
        tol[c] = rel * abs[c] + f64::MIN_POSITIVE;
    }
    let mut out = [0.0; N];
    // Explicit stack: (a, b, estimate, depth).
    let mut stack = vec![(a, b, whole, 0u32)];
    while let Some((lo, hi, est, depth)) = stack.pop() {
        let mid = 0.5 * (lo + hi);
        let (left, _) = apply(f, lo, mid);
        let (right, _) = apply(f, mid, hi);
        let mut ok = depth >= 48 || !(mid > lo && hi > mid);
        if !ok {
            ok = (0..N).all(|c| {
                let d = (est[c] - left[c] - right[c]).abs();
                d <= tol[c] || !d.is_finite()
            });
        }
        if ok {
            for c in 0..N {
                out[c] += left[c] + right[c];
            }
        } else {
            stack.push((mid, hi, right, depth + 1));
            stack.push((lo, mid, left, depth + 1));
        }
    }
    out
}

/// Calls `visit(point, weight)` for the 16 x 16 collapsed Gauss–Legendre rule
/// on the triangle `(a, b, c)`; the weights sum to the triangle's signed area.
/// Exact for polynomials of total degree up to 30.
pub(crate) fn triangle_rule(a: Vec2, b: Vec2, c: Vec2, mut visit: impl FnMut(Vec2, f64)) {
    let rule = gl16();
    let ab = b - a;
    let bc = c - b;
    let twice_area = ab.cross(c - a);
    for (&s, &ws) in rule.nodes.iter().zip(&rule.weights) {
        let base = a + ab * s;
        let span = bc * s;
        let w_s = ws * s * twice_area;
        for (&t, &wt) in rule.nodes.iter().zip(&rule.weights) {
            visit(base + span * t, w_s * wt);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_legendre_is_exact_for_polynomials() {
        for n in [1, 2, 5, 12, 16] {
            let r = GaussLegendre::new(n);
            for deg in 0..(2 * n) {
                let s: f64 = r
                    .nodes
                    .iter()
                    .zip(&r.weights)
                    .map(|(x, w)| w * x.powi(deg as i32))
                    .sum();
                let exact = 1.0 / (deg as f64 + 1.0);
                assert!((s - exact).abs() < 1e-14, "n={n} deg={deg}: {s} vs {exact}");
            }
        }
    }

    #[test]
    fn adaptive_handles_a_peak() {
        // int_0^1 eps / (eps^2 + x^2) dx = atan(1/eps)
        let eps = 1e-6;
        let v = integrate_adaptive(&|x: f64| [eps / (eps * eps + x * x)], 0.0, 1.0, 1e-14);
        let exact = (1.0 / eps).atan();
        assert!((v[0] - exact).abs() < 1e-12 * exact, "{} vs {exact}", v[0]);
    }

    #[test]
    fn triangle_rule_moments() {
        let (a, b, c) = (
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(0.0, 3.0),
        );
        let mut m = [0.0; 3];
        triangle_rule(a, b, c, |p, w| {
            m[0] += w;
            m[1] += w * p.x;
            m[2] += w * p.x * p.x * p.y;
        });
        // area 3; int x = 3 * 2/3 = 2; int x^2 y over the triangle = a^3 b^2 / 60 = 8*9/60.
        assert!((m[0] - 3.0).abs() < 1e-14);
        assert!((m[1] - 2.0).abs() < 1e-14);
        assert!((m[2] - 8.0 * 9.0 / 60.0).abs() < 1e-14);
    }
}
