//! Numerical quadrature used by the Gaussian integrals: Gauss–Legendre rules
//! (nodes computed by Newton's method on the Legendre recurrence), an adaptive
//! bisection integrator for smooth vector-valued functions of one variable and
//! a collapsed (Duffy) tensor rule on triangles.

use crate::geometry::Vec2;
use std::sync::OnceLock;

/// Work counters of this thread's quadrature, for the tests that bound the
/// work of an integral (compiled into unit tests only).
#[cfg(test)]
pub(crate) mod work {
    use std::cell::Cell;

    /// The work done since the last [`take`].
    #[derive(Clone, Copy, Debug, Default)]
    pub struct Work {
        /// Integrand evaluations at quadrature nodes, over all rules.
        pub nodes: u64,
        /// Calls of the adaptive integrator.
        pub adaptive_calls: u64,
        /// Bisections of the busiest adaptive call.
        pub most_bisections: u32,
    }

    thread_local! {
        static WORK: Cell<Work> = Cell::new(Work::default());
    }

    /// Counts `n` evaluations at quadrature nodes.
    pub fn add_nodes(n: usize) {
        WORK.with(|w| {
            let mut v = w.get();
            v.nodes += n as u64;
            w.set(v);
        });
    }

    /// Records one adaptive call that bisected `bisections` intervals.
    pub fn adaptive_call(bisections: u32) {
        WORK.with(|w| {
            let mut v = w.get();
            v.adaptive_calls += 1;
            v.most_bisections = v.most_bisections.max(bisections);
            w.set(v);
        });
    }

    /// The work since the last call, and a fresh count.
    pub fn take() -> Work {
        WORK.with(|w| w.replace(Work::default()))
    }
}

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

/// The largest order served by [`gauss_legendre`].
pub(crate) const GL_MAX: usize = 24;

/// The `m`-point rule on `[0, 1]`, `1 <= m <= GL_MAX`, computed once.
pub(crate) fn gauss_legendre(m: usize) -> &'static GaussLegendre {
    static RULES: OnceLock<Vec<GaussLegendre>> = OnceLock::new();
    let rules = RULES.get_or_init(|| (1..=GL_MAX).map(GaussLegendre::new).collect());
    &rules[m.clamp(1, GL_MAX) - 1]
}

fn apply<const N: usize>(f: &impl Fn(f64) -> [f64; N], a: f64, b: f64) -> ([f64; N], [f64; N]) {
    let rule = gl12();
    #[cfg(test)]
    work::add_nodes(rule.nodes.len());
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

/// The 12-point estimate of `int_a^b f`.
fn apply_sum<const N: usize>(f: &impl Fn(f64) -> [f64; N], a: f64, b: f64) -> [f64; N] {
    let rule = gl12();
    #[cfg(test)]
    work::add_nodes(rule.nodes.len());
    let h = b - a;
    let mut sum = [0.0; N];
    for (&x, &w) in rule.nodes.iter().zip(&rule.weights) {
        let v = f(a + h * x);
        for c in 0..N {
            sum[c] += w * h * v[c];
        }
    }
    sum
}

/// The deepest bisection level of [`integrate_adaptive`].
const MAX_DEPTH: u32 = 48;

/// The most intervals [`integrate_adaptive`] bisects in one call (each costs
/// two 12-point estimates). A smooth integrand needs a few dozen; an integrand
/// whose evaluation carries round-off noise above the tolerance (cancellation
/// in erf differences far out in a Gaussian's tails) would otherwise be
/// bisected everywhere down to `MAX_DEPTH`: 2^48 intervals, a hang (the
/// issue-12 hunt found one at proptest seed 192). Once the budget is spent,
/// every remaining interval is accepted with its halves' estimate, which is
/// then as accurate as the integrand's own noise allows.
pub(crate) const MAX_BISECTIONS: u32 = 4096;

/// Integrates the smooth `f: [a, b] -> R^N` by adaptive bisection with the
/// 12-point Gauss–Legendre rule: an interval is accepted when its estimate and
/// the sum of its halves' estimates agree, in every component, to `rel` times
/// the integral of `|f_c|` over the whole of `[a, b]` (the halves' value, far
/// more accurate than the tolerance, is kept). Depth is capped at `MAX_DEPTH`.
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
    let mut budget = MAX_BISECTIONS;
    refine(f, a, b, whole, 0, &tol, &mut budget, &mut out);
    #[cfg(test)]
    work::adaptive_call(MAX_BISECTIONS - budget);
    out
}

/// One bisection step of [`integrate_adaptive`]: accepts `[lo, hi]` (adding
/// the halves' estimates to `out`) or recurses into its halves, left first.
/// `budget` counts the bisections left (see [`MAX_BISECTIONS`]).
#[allow(clippy::too_many_arguments)]
fn refine<const N: usize>(
    f: &impl Fn(f64) -> [f64; N],
    lo: f64,
    hi: f64,
    est: [f64; N],
    depth: u32,
    tol: &[f64; N],
    budget: &mut u32,
    out: &mut [f64; N],
) {
    let mid = 0.5 * (lo + hi);
    let left = apply_sum(f, lo, mid);
    let right = apply_sum(f, mid, hi);
    *budget = budget.saturating_sub(1);
    let mut ok = depth >= MAX_DEPTH || *budget == 0 || !(mid > lo && hi > mid);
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
        refine(f, lo, mid, left, depth + 1, tol, budget, out);
        refine(f, mid, hi, right, depth + 1, tol, budget, out);
    }
}

/// Calls `visit(point, weight)` for the 16 x 16 collapsed Gauss–Legendre rule
/// on the triangle `(a, b, c)`; the weights sum to the triangle's signed area.
/// Exact for polynomials of total degree up to 30.
pub(crate) fn triangle_rule(a: Vec2, b: Vec2, c: Vec2, mut visit: impl FnMut(Vec2, f64)) {
    let rule = gl16();
    #[cfg(test)]
    work::add_nodes(rule.nodes.len() * rule.nodes.len());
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
        for n in [1, 2, 5, 12, 16, 20, GL_MAX] {
            let r = GaussLegendre::new(n);
            assert_eq!(gauss_legendre(n).nodes, r.nodes);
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
    fn adaptive_work_is_bounded_for_a_noisy_integrand() {
        // int_0^1 (1 + x) dx = 1.5, evaluated with a deterministic relative
        // noise of 1e-6 (as cancellation gives far out in a Gaussian's
        // tails): no tolerance of 1e-14 can be met, and without the budget
        // the bisection would run to depth 48 everywhere (a hang).
        let calls = std::cell::Cell::new(0u64);
        let f = |x: f64| {
            calls.set(calls.get() + 1);
            let noise = ((x * 1e6).sin() * 43758.5453).fract() * 1e-6;
            [(1.0 + x) * (1.0 + noise)]
        };
        let v = integrate_adaptive(&f, 0.0, 1.0, 1e-14);
        // Each bisection costs two 12-point estimates, plus the first one;
        // when the budget runs out, the intervals still pending on the
        // recursion stack (at most MAX_DEPTH) are each bisected once more.
        assert!(
            calls.get() <= 12 * (2 * u64::from(MAX_BISECTIONS + MAX_DEPTH) + 1),
            "{} evaluations",
            calls.get()
        );
        assert!((v[0] - 1.5).abs() < 2e-6, "{}", v[0]);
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
