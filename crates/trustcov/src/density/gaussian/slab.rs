//! The slab reduction: trapezoidal slabs along a line through the centre,
//! chord series across, Gauss–Legendre of proven order along.

use super::tables::{order_table, CHORD_COEF, CHORD_TERMS, INV, ORDER_GRID, ORDER_NA, ORDER_NW};
use super::whitened::{WhiteMoments, INLINE};
use crate::density::quadrature::gauss_legendre;
use crate::geometry::Vec2;

/// Whitened polygons whose distance from the line through the Gaussian's
/// centre and their vertex mean is at most this take the slab reduction.
pub(super) const SLAB_Y_MAX: f64 = 2.0;
/// ... provided they also reach at most this far along that line from their
/// vertex mean.
pub(super) const SLAB_X_MAX: f64 = 6.0;
/// The bound on the relative quadrature error of each slab.
pub(super) const SLAB_EPS: f64 = 1e-15;
/// The bound on the relative truncation error of each chord series.
pub(super) const CHORD_EPS: f64 = 1e-16;

/// The number of terms of the series of `exp(-y^2/2)` that makes the chord
/// integrals exact to `CHORD_EPS` relative for `|y| <= dy <= 2`: the series
/// alternates with decreasing terms, so the remainder after `K` terms is at
/// most `z^K / K!`, `z = dy^2 / 2`, while the integrand is at least `exp(-z)`.
pub(super) fn chord_terms(dy: f64) -> usize {
    let z = 0.5 * dy * dy;
    let tol = CHORD_EPS * (-z).exp();
    let mut term = 1.0; // z^k / k!
    for (k, inv) in INV.iter().enumerate().take(CHORD_TERMS).skip(1) {
        term *= z * inv;
        if term <= tol {
            return k;
        }
    }
    CHORD_TERMS
}

/// `[int_{yl}^{yh} y^j exp(-y^2/2) dy]_{j = 0, 1, 2}` for `|yl|, |yh| <= dy`
/// from the first `terms` terms of the series of `exp(-y^2/2)`. The powers
/// enter through the divided differences `D_n = (yh^n - yl^n) / (yh - yl)`,
/// by `D_{n+2} = yh^2 D_n + yl^n (yh + yl)`, which never subtract nearly
/// equal numbers when the chord is short.
#[inline]
pub(super) fn chord_integrals(yl: f64, yh: f64, terms: usize) -> [f64; 3] {
    let width = yh - yl;
    let sum = yh + yl;
    let h2 = yh * yh;
    let l2 = yl * yl;
    let (mut d_odd, mut d_even) = (1.0, sum); // D_{2k+1}, D_{2k+2}
    let (mut p_odd, mut p_even) = (yl, l2); // yl^(2k+1), yl^(2k+2)
    let (mut i0, mut i1, mut i2) = (0.0, 0.0, 0.0);
    let terms = terms.min(CHORD_TERMS);
    let coef = CHORD_COEF[0][..terms]
        .iter()
        .zip(&CHORD_COEF[1][..terms])
        .zip(&CHORD_COEF[2][..terms]);
    for ((&q0, &q1), &q2) in coef {
        let next_odd = h2 * d_odd + p_odd * sum; // D_{2k+3}
        i0 += q0 * d_odd;
        i1 += q1 * d_even;
        i2 += q2 * next_odd;
        d_even = h2 * d_even + p_even * sum;
        d_odd = next_odd;
        p_odd *= l2;
        p_even *= l2;
    }
    [width * i0, width * i1, width * i2]
}

/// The Gauss–Legendre order for the slab `|x - x_m| <= h` (local coordinates,
/// `b = |rho + x_m|` the distance of its middle from the Gaussian's centre
/// along the axis), whose chord ends stay within `|y| <= dy <= 2` and move by
/// at most `y1` from the middle: `None` when more than `GL_MAX` points would
/// be needed.
///
/// With `x = x_m + h xi`, the integrand is `exp(-b^2/2) G(xi) Y(xi) P(xi)`:
/// `G = exp(-b h xi - h^2 xi^2 / 2)`, the chord integral `Y`, which is
/// `int_0^1 width(xi) exp(-y(xi, s)^2 / 2) ds` with `y = y0 + y1' xi`,
/// `|y0| <= dy`, `|y1'| <= y1` and a linear `width <= c0 (1 + xi)`
/// (coefficientwise), and a weight `P` (`1`, `x`, `x^2`, `y`, ...) at most
/// `scale^j (1 + xi)^j`, `j <= 2`. Coefficientwise the product is at most
/// `c0 scale^j sum_n f_n xi^n`, the series of
/// `(1 + xi)^3 exp(a xi + w xi^2 / 2)` with `a = b h + dy y1`,
/// `w = h^2 + y1^2`, while the integral is at least
/// `2 c0 exp(-(b h + h^2/2 + dy^2/2)) >= 2 c0 exp(-(a + w/2 + D))`, with
/// `D = 1/2` when `dy <= 1` and `D = 2` when `dy <= 2`.
/// The `m`-point rule errs on `xi^n` by at most
/// `gamma(m, n) = min(4, K_m n! / (n - 2m)!)` (its remainder
/// `K_m f^(2m)(zeta)`, `K_m = 2^(2m+1) (m!)^4 / ((2m+1) ((2m)!)^3)`; zero for
/// `n < 2m`), so the relative error is at most
/// `exp(a + w/2 + D) / 2 * sum_{n >= 2m} f_n gamma(m, n)`. The smallest `m`
/// making that at most `SLAB_EPS` is tabulated (once) on a grid of `(a, w)`
/// for both `D` and read at the grid point above `(a, w)` (the bound grows
/// with both).
pub(super) fn slab_order(b: f64, h: f64, dy: f64, y1: f64) -> Option<usize> {
    let a = b * h + dy * y1;
    let w = h * h + y1 * y1;
    let i = (a.sqrt() * ORDER_GRID).ceil();
    let j = (w.sqrt() * ORDER_GRID).ceil();
    if !(i <= ORDER_NA as f64 && j <= ORDER_NW as f64) {
        return None;
    }
    let bucket = usize::from(dy > 1.0);
    let m = order_table()[bucket][i as usize][j as usize];
    (m > 0).then_some(m as usize)
}

/// Moments about `uo` of `exp(-|u|^2/2)` over the whitened polygon `u` with
/// vertex mean `mean`, by the slab reduction, or `None` when the polygon does
/// not qualify (see the module documentation).
///
/// In the frame `u = c + x e1 + y e2`, `e1 = c / |c|` (or, when the polygon
/// strays more than `SLAB_Y_MAX` from that axis, the axis through the centre
/// along a vertex or an edge that keeps it closest, `c` then being the foot
/// of the vertex mean on it, `rho = c . e1` signed), the integrand is
/// `exp(-(rho + x)^2 / 2) exp(-y^2 / 2)`. The polygon is cut into slabs at its
/// vertices' `x`; on each, the chord `[y_lo(x), y_hi(x)]` has linear ends,
/// its integrals `int y^j exp(-y^2/2) dy` (j = 0, 1, 2) come from
/// [`chord_integrals`], and the `x` integral is a
/// Gauss–Legendre rule of the order [`slab_order`] guarantees.
pub(super) fn slab_moments(u: &[Vec2], mean: Vec2, uo: Vec2) -> Option<WhiteMoments> {
    let n = u.len();
    if n > INLINE {
        return None;
    }
    let rho_m = mean.norm();
    let mut e1 = if rho_m > 0.0 {
        mean / rho_m
    } else {
        Vec2::new(1.0, 0.0)
    };
    // Largest distance of the polygon from the axis through the centre along e.
    let spread = |e: Vec2| {
        let p = e.perp();
        u.iter().map(|&q| p.dot(q).abs()).fold(0.0, f64::max)
    };
    let mut dy = spread(e1);
    if dy > SLAB_Y_MAX {
        // Another axis through the centre may hug the polygon closer: along
        // one of its vertices or parallel to one of its edges.
        for k in 0..n {
            for cand in [u[k], u[(k + 1) % n] - u[k]] {
                let len = cand.norm();
                if len > 0.0 {
                    let e = cand / len;
                    let d = spread(e);
                    if d < dy {
                        dy = d;
                        e1 = e;
                    }
                }
            }
        }
        if dy.is_nan() || dy > SLAB_Y_MAX {
            return None;
        }
    }
    // The frame's origin: the foot of the vertex mean on the axis (the mean
    // itself for the default axis); rho is signed.
    let rho = mean.dot(e1);
    let c = e1 * rho;
    let e2 = e1.perp();
    let mut v = [Vec2::ZERO; INLINE];
    let mut dx = 0.0f64;
    for (p, &q) in v.iter_mut().zip(u) {
        let d = q - c;
        *p = Vec2::new(e1.dot(d), e2.dot(d));
        dx = dx.max(p.x.abs());
    }
    let v = &v[..n];
    if dx.is_nan() || dx > SLAB_X_MAX {
        return None;
    }
    let terms = chord_terms(dy);
    // Edge slopes (lower edges run towards +x, upper ones towards -x).
    let mut slope = [0.0f64; INLINE];
    for k in 0..n {
        let (p, q) = (v[k], v[(k + 1) % n]);
        let ddx = q.x - p.x;
        slope[k] = if ddx != 0.0 { (q.y - p.y) / ddx } else { 0.0 };
    }
    let mut xs = [0.0f64; INLINE];
    for (x, p) in xs.iter_mut().zip(v) {
        *x = p.x;
    }
    let xs = &mut xs[..n];
    xs.sort_unstable_by(f64::total_cmp);
    let mut acc = [0.0f64; 6];
    for i in 0..n - 1 {
        let (xa, xb) = (xs[i], xs[i + 1]);
        if xb <= xa {
            continue;
        }
        let xm = 0.5 * (xa + xb);
        // The bounding lines at the slab's middle: (y at xm, slope).
        let mut lo = (f64::NEG_INFINITY, 0.0);
        let mut hi = (f64::INFINITY, 0.0);
        for k in 0..n {
            let (p, q) = (v[k], v[(k + 1) % n]);
            if p.x < q.x && p.x <= xm && xm <= q.x {
                let y = p.y + slope[k] * (xm - p.x);
                if y > lo.0 {
                    lo = (y, slope[k]);
                }
            } else if q.x < p.x && q.x <= xm && xm <= p.x {
                let y = p.y + slope[k] * (xm - p.x);
                if y < hi.0 {
                    hi = (y, slope[k]);
                }
            }
        }
        if !(lo.0.is_finite() && hi.0.is_finite() && hi.0 > lo.0) {
            continue;
        }
        let line_dy = (lo.1.abs()).max(hi.1.abs());
        // Sub-slabs, halved until the order bound is met.
        let mut stack = [(0.0f64, 0.0f64, 0u32); 16];
        stack[0] = (xa, xb, 0);
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let (sa, sb, depth) = stack[top];
            let h = 0.5 * (sb - sa);
            let sm = 0.5 * (sa + sb);
            let corner = |x: f64| {
                let t = x - xm;
                (lo.0 + lo.1 * t).abs().max((hi.0 + hi.1 * t).abs())
            };
            let dys = corner(sa).max(corner(sb)).min(dy);
            let order = slab_order((rho + sm).abs(), h, dys, line_dy * h);
            let Some(m) = order else {
                if depth >= 6 || top + 2 > stack.len() {
                    return None;
                }
                stack[top] = (sm, sb, depth + 1);
                stack[top + 1] = (sa, sm, depth + 1);
                top += 2;
                continue;
            };
            let rule = gauss_legendre(m);
            #[cfg(test)]
            crate::density::quadrature::work::add_nodes(m);
            let len = sb - sa;
            for (&t, &wt) in rule.nodes.iter().zip(&rule.weights) {
                let x = sa + len * t;
                let yl = lo.0 + lo.1 * (x - xm);
                let yh = hi.0 + hi.1 * (x - xm);
                if yh <= yl {
                    continue;
                }
                let bx = rho + x;
                let g = len * wt * (-0.5 * bx * bx).exp();
                let [c0, c1, c2] = chord_integrals(yl, yh, terms);
                let s0 = g * c0;
                let s1 = g * c1;
                let s2 = g * c2;
                acc[0] += s0;
                acc[1] += x * s0;
                acc[2] += s1;
                acc[3] += x * x * s0;
                acc[4] += x * s1;
                acc[5] += s2;
            }
        }
    }
    // Back to the whitened frame, about c, then about uo.
    let [m, fx, fy, sxx, sxy, syy] = acc;
    let f = e1 * fx + e2 * fy;
    let txx = e1.x * e1.x * sxx + 2.0 * e1.x * e2.x * sxy + e2.x * e2.x * syy;
    let txy = e1.x * e1.y * sxx + (e1.x * e2.y + e2.x * e1.y) * sxy + e2.x * e2.y * syy;
    let tyy = e1.y * e1.y * sxx + 2.0 * e1.y * e2.y * sxy + e2.y * e2.y * syy;
    let d = c - uo;
    Some(WhiteMoments {
        mass: m,
        first: f + d * m,
        second: [
            txx + 2.0 * d.x * f.x + d.x * d.x * m,
            txy + d.x * f.y + d.y * f.x + d.x * d.y * m,
            tyy + 2.0 * d.y * f.y + d.y * d.y * m,
        ],
    })
}
