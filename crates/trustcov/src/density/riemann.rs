//! Grid Riemann sums: the way the paper's Matlab code integrates, kept as a
//! reference to compare the exact integrals against.

use super::{Density, Moments};
use crate::geometry::{bounding_box, convex_contains, ConvexPolygon, Site, Vec2};

/// The pixel-centre points of an `n x n` grid over the box `[lo, hi]` and the
/// pixel area: point `(i, j)` is `lo + ((i + 1/2) dx, (j + 1/2) dy)`.
fn grid_point(lo: Vec2, hi: Vec2, n: usize, i: usize, j: usize) -> Vec2 {
    let t = |k: usize| (k as f64 + 0.5) / n as f64;
    Vec2::new(lo.x + (hi.x - lo.x) * t(i), lo.y + (hi.y - lo.y) * t(j))
}

/// Riemann-sum moments of `density` over the convex polygon `vertices` about
/// `origin`: an `n x n` grid of pixels over the polygon's bounding box, each
/// pixel centre inside the (closed) polygon contributing `phi(q) dA`,
/// `(q - o) phi(q) dA` and `|q - o|^2 phi(q) dA`. Cost `O(n^2 V)` for a
/// polygon of V vertices. Fewer than three vertices or `n = 0` give zero.
pub fn riemann_moments(
    density: &dyn Density,
    vertices: &[Vec2],
    origin: Vec2,
    n: usize,
) -> Moments {
    if vertices.len() < 3 || n == 0 {
        return Moments::ZERO;
    }
    let (lo, hi) = bounding_box(vertices);
    let da = (hi.x - lo.x) * (hi.y - lo.y) / (n * n) as f64;
    let mut total = Moments::ZERO;
    for j in 0..n {
        let mut row = Moments::ZERO;
        for i in 0..n {
            let q = grid_point(lo, hi, n, i, j);
            if convex_contains(vertices, q, 0.0) {
                add_point(&mut row, density.value(q), q - origin);
            }
        }
        total += row * da;
    }
    total
}

fn add_point(m: &mut Moments, phi: f64, d: Vec2) {
    m.mass += phi;
    m.first += d * phi;
    m.second += d.norm_squared() * phi;
}

/// Riemann-sum moments of `density` over every cell of the power diagram
/// (eq. 1) of `sites` in `environment`, each about its own site's position —
/// exactly how the paper's Matlab code computes the cell integrals.
///
/// An `n x n` grid of pixels is laid over the environment's bounding box; each
/// pixel centre inside Q is given to the site of least power distance
/// `|q - p_i|^2 - w_i` (ties go to the lowest index) and contributes
/// `phi(q) dA`, `(q - p_i) phi(q) dA`, `|q - p_i|^2 phi(q) dA` to that site's
/// moments. Entry i of the result belongs to site i (zero for a site that owns
/// no grid point). The assignment is by brute force, `O(n^2 N)` for N sites:
/// a reference for tests and comparisons, not the hot path. Deterministic
/// (sequential, rows summed separately then added in order).
pub fn riemann_diagram_moments(
    density: &dyn Density,
    environment: &ConvexPolygon,
    sites: &[Site],
    n: usize,
) -> Vec<Moments> {
    let mut total = vec![Moments::ZERO; sites.len()];
    if sites.is_empty() || n == 0 {
        return total;
    }
    let (lo, hi) = environment.bounding_box();
    let vertices = environment.vertices();
    let da = (hi.x - lo.x) * (hi.y - lo.y) / (n * n) as f64;
    let mut row = vec![Moments::ZERO; sites.len()];
    for j in 0..n {
        row.iter_mut().for_each(|m| *m = Moments::ZERO);
        for i in 0..n {
            let q = grid_point(lo, hi, n, i, j);
            if !convex_contains(vertices, q, 0.0) {
                continue;
            }
            let mut best = 0;
            let mut best_d = sites[0].power_distance(q);
            for (k, s) in sites.iter().enumerate().skip(1) {
                let d = s.power_distance(q);
                if d < best_d {
                    best = k;
                    best_d = d;
                }
            }
            add_point(&mut row[best], density.value(q), q - sites[best].position);
        }
        for (t, r) in total.iter_mut().zip(&row) {
            *t += *r * da;
        }
    }
    total
}
