//! Moments of `exp(-|u|^2/2)` over a whitened polygon: the choice between
//! the slab, local and polar reductions (see the parent module).

use super::local::local_moments;
use super::polar::polar_moments;
use super::slab::slab_moments;
use crate::geometry::Vec2;

/// Moments of `exp(-|u|^2/2)` over a polygon, about a point `u_o`, with the
/// full second-moment tensor `[xx, xy, yy]`.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct WhiteMoments {
    pub(super) mass: f64,
    pub(super) first: Vec2,
    pub(super) second: [f64; 3],
}

/// Polygons with at most this many vertices are handled without allocating.
pub(super) const INLINE: usize = 24;

/// Components farther than this (whitened) from a polygon contribute nothing:
/// `exp(-800)` underflows.
pub(super) const MAX_DIST: f64 = 40.0;

pub(super) fn whitened_moments(u: &[Vec2], uo: Vec2, max_dist: f64) -> Option<WhiteMoments> {
    let n = u.len();
    let mean = u.iter().fold(Vec2::ZERO, |s, &v| s + v) / n as f64;
    let delta = u
        .iter()
        .map(|&v| (v - mean).norm_squared())
        .fold(0.0, f64::max)
        .sqrt();
    let rho_c = mean.norm();
    if !(delta.is_finite() && rho_c.is_finite()) {
        return None;
    }
    // The distance from the centre to the polygon lies in
    // [rho_c - delta, rho_c + delta]; compute it only when that matters.
    if rho_c - delta > max_dist {
        return None;
    }
    let mut dist = None;
    if rho_c + delta > max_dist {
        let d = distance_to_polygon(u);
        if d > max_dist {
            return None;
        }
        dist = Some(d);
    }
    if let Some(m) = split_slab_moments(u, mean, uo, SPLIT_DEPTH) {
        return Some(m);
    }
    if delta <= 2.5 && 2.0 * delta * (rho_c + delta) <= 12.0 {
        return Some(local_moments(u, uo));
    }
    let dist = dist.unwrap_or_else(|| distance_to_polygon(u));
    let about_centre = polar_moments(u, dist >= 1.0);
    // Shift the moments from the centre to uo.
    let m = about_centre.mass;
    let f = about_centre.first;
    let [sxx, sxy, syy] = about_centre.second;
    Some(WhiteMoments {
        mass: m,
        first: f - uo * m,
        second: [
            sxx - 2.0 * uo.x * f.x + uo.x * uo.x * m,
            sxy - uo.x * f.y - uo.y * f.x + uo.x * uo.y * m,
            syy - 2.0 * uo.y * f.y + uo.y * uo.y * m,
        ],
    })
}

/// How many times [`split_slab_moments`] may halve a polygon.
pub(super) const SPLIT_DEPTH: u32 = 2;

/// [`slab_moments`], or, when the polygon strays too far from every axis it
/// tries, the sum over the two halves cut off by the line through the centre
/// and the vertex mean (each half sees a narrower angle from the centre, so
/// an axis hugs it closer), halving at most `depth` times. `None` when some
/// piece still does not qualify.
pub(super) fn split_slab_moments(
    u: &[Vec2],
    mean: Vec2,
    uo: Vec2,
    depth: u32,
) -> Option<WhiteMoments> {
    if let Some(m) = slab_moments(u, mean, uo) {
        return Some(m);
    }
    let n = u.len();
    if depth == 0 || n + 1 > INLINE {
        return None;
    }
    let rho = mean.norm();
    let axis = if rho > 0.0 {
        mean / rho
    } else {
        Vec2::new(1.0, 0.0)
    };
    let normal = axis.perp();
    let mut total = WhiteMoments::default();
    for side in [1.0, -1.0] {
        // The part with side * (normal . p) <= 0.
        let mut piece = [Vec2::ZERO; INLINE];
        let mut len = 0;
        for k in 0..n {
            let (a, b) = (u[k], u[(k + 1) % n]);
            let (da, db) = (side * normal.dot(a), side * normal.dot(b));
            if da <= 0.0 {
                piece[len] = a;
                len += 1;
            }
            if (da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0) {
                piece[len] = a + (b - a) * (da / (da - db));
                len += 1;
            }
            if len + 1 >= INLINE {
                return None;
            }
        }
        if len < 3 {
            continue;
        }
        let piece = &piece[..len];
        let pm = piece.iter().fold(Vec2::ZERO, |s, &v| s + v) / len as f64;
        let m = split_slab_moments(piece, pm, uo, depth - 1)?;
        total.mass += m.mass;
        total.first += m.first;
        for k in 0..3 {
            total.second[k] += m.second[k];
        }
    }
    Some(total)
}

/// Distance from the whitened centre (the origin) to the polygon; 0 inside.
pub(super) fn distance_to_polygon(u: &[Vec2]) -> f64 {
    let n = u.len();
    let mut inside = true;
    let mut best = f64::INFINITY;
    for k in 0..n {
        let a = u[k];
        let b = u[(k + 1) % n];
        if a.cross(b) < 0.0 {
            inside = false;
        }
        let ab = b - a;
        let len2 = ab.norm_squared();
        let t = if len2 > 0.0 {
            (-a.dot(ab) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        best = best.min((a + ab * t).norm());
    }
    if inside {
        0.0
    } else {
        best
    }
}
