//! Gaussian-mixture densities `phi(q) = floor + sum_k a_k exp(-1/2 (q - m_k)^T
//! Sigma_k^-1 (q - m_k))`, integrated over convex polygons to about 1e-13
//! relative accuracy.
//!
//! # Method
//!
//! Each component is integrated in *whitened* coordinates `u = L^-1 (q - m)`,
//! where `Sigma = L L^T` is the Cholesky factorisation: the map is affine with
//! positive Jacobian `det L`, so the polygon stays a counter-clockwise convex
//! polygon and the integrand becomes the isotropic `exp(-|u|^2 / 2)`. The
//! moments are then transformed back exactly: with `d = m - o`,
//! `int (q - o) = det L * L int (u - u_o)` and
//! `int |q - o|^2 = det L * tr(L J L^T)` where `J = int (u - u_o)(u - u_o)^T`
//! is the full second-moment tensor about the whitened origin `u_o`.
//!
//! Three reductions are used, chosen per polygon:
//!
//! * **Slab** (the usual one for cells much smaller than the Gaussian: the
//!   whitened polygon lies within 2 of the line through the centre and its
//!   vertex mean `c` — or of the line through the centre along one of its
//!   vertices or edges — and within 6 of `c` along it). In the frame
//!   `u = c + x e1 + y e2` (`e1` along that line, `c` the foot of the vertex
//!   mean on it, `rho = c . e1`), the integrand factors as
//!   `exp(-(rho + x)^2 / 2) exp(-y^2 / 2)`. The polygon is cut at its
//!   vertices' `x` into trapezoidal slabs; on each, the `y` integrals over the
//!   chord (`int y^j exp(-y^2/2)`, j = 0, 1, 2) are summed from the Taylor
//!   series of `exp(-y^2/2)` (`|y| <= 2`, alternating, truncated at 1e-16
//!   relative) through divided differences of the chord's ends, so short
//!   chords cancel nothing, and the `x` integral takes a Gauss–Legendre rule
//!   of the smallest order whose *proven* error bound (Taylor majorants of
//!   the integrand, exact remainder constants of the rule; see `slab_order`)
//!   is below 1e-15 relative, halving slabs that would need more than 24
//!   points. One `exp` per node; about 30 nodes for a small power cell.
//!   A polygon that strays farther than 2 from every such line is cut in two
//!   by the line through the centre and its vertex mean, and each half is
//!   tried again (at most twice), which brings most cells of a 10-robot
//!   swarm to this reduction too.
//! * **Local** (otherwise, if the whitened polygon is small, `delta <= 2.5` and
//!   `2 delta (rho_c + delta) <= 12`, with `delta` its radius about its vertex
//!   mean and `rho_c` the distance of that mean from the Gaussian's centre):
//!   over such a polygon the integrand is an entire function that varies by a
//!   bounded factor, and a 16 x 16 collapsed Gauss–Legendre rule per fan
//!   triangle is exact to far below 1e-16 (its error term scales like
//!   `kappa^32 / 32!` with `kappa <= 12`). The moments about `u_o` are summed
//!   directly, so nothing cancels.
//! * **Polar** (otherwise): the signed triangle fan from the Gaussian's centre.
//!   Along each ray the radial integrals `R_k(r) = int_0^r s^(k+1) e^(-s^2/2) ds`
//!   (k = 0, 1, 2) are closed forms in `exp` and `erf` (power series for
//!   `r <= 2`, where the closed forms cancel), leaving a smooth integral over
//!   the angle per edge, done by adaptive Gauss–Legendre bisection to 1e-14.
//!   Each edge is split at the foot of the perpendicular from the centre and
//!   parametrised by the angle measured from its point nearest the centre, so
//!   the integrand's peak sits at an end of the interval where the rule's
//!   nodes cluster and angles stay accurate near collinearity. When the centre
//!   is farther than 1 from the polygon the tails `T_k = R_k(inf) - R_k` are
//!   integrated instead (the constants cancel because the winding number is 0),
//!   which avoids subtracting nearly equal numbers.
//!
//! Components farther than 40 whitened units from a polygon contribute
//! nothing (`exp(-800)` underflows). [`GaussianMixture`] also skips a
//! component whose largest value on the polygon is below 1e-17 of the floor:
//! it changes no moment of the mixture by more than 1e-17 relative (the
//! moments of a single [`GaussianComponent`] are never cut off that way).

use super::quadrature::{gauss_legendre, integrate_adaptive, triangle_rule, GL_MAX};
use super::{polygon_area_moments, Density, Moments};
use crate::geometry::Vec2;
use std::sync::OnceLock;

/// One component `a exp(-1/2 (q - m)^T Sigma^-1 (q - m))` of a mixture, with its
/// Cholesky factor precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaussianComponent {
    mean: Vec2,
    covariance: [[f64; 2]; 2],
    amplitude: f64,
    // Cholesky factor L = [[l11, 0], [l21, l22]], Sigma = L L^T, and the
    // reciprocals of its diagonal (whitening multiplies instead of divides).
    l11: f64,
    l21: f64,
    l22: f64,
    inv_l11: f64,
    inv_l22: f64,
}

/// Why a Gaussian component could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GaussianError {
    /// A mean coordinate is NaN or infinite.
    #[error("mean must be finite, got [{0}, {1}]")]
    Mean(f64, f64),
    /// The standard deviation is not positive and finite.
    #[error("sigma must be positive and finite, got {0}")]
    Sigma(f64),
    /// The covariance is not symmetric positive definite.
    #[error("covariance must be symmetric positive definite, got {0:?}: {1}")]
    Covariance([[f64; 2]; 2], &'static str),
    /// The amplitude is negative or not finite.
    #[error("amplitude must be non-negative and finite, got {0}")]
    Amplitude(f64),
}

/// The largest supported condition number of a covariance (ratio of its
/// eigenvalues): a standard deviation ratio of 1e4.
pub const MAX_CONDITION: f64 = 1e8;

impl GaussianComponent {
    /// An isotropic component with standard deviation `sigma` and peak value
    /// `amplitude`.
    pub fn isotropic(mean: Vec2, sigma: f64, amplitude: f64) -> Result<Self, GaussianError> {
        if !(sigma.is_finite() && sigma > 0.0) {
            return Err(GaussianError::Sigma(sigma));
        }
        let v = sigma * sigma;
        if !(v.is_finite() && v > 0.0) {
            return Err(GaussianError::Sigma(sigma));
        }
        Self::build(mean, [[v, 0.0], [0.0, v]], amplitude, (sigma, 0.0, sigma))
    }

    /// A component with a general covariance matrix (symmetric positive
    /// definite, condition number at most [`MAX_CONDITION`]) and peak value
    /// `amplitude`.
    pub fn with_covariance(
        mean: Vec2,
        covariance: [[f64; 2]; 2],
        amplitude: f64,
    ) -> Result<Self, GaussianError> {
        let [[s11, s12], [s21, s22]] = covariance;
        if ![s11, s12, s21, s22].iter().all(|v| v.is_finite()) {
            return Err(GaussianError::Covariance(
                covariance,
                "entries must be finite",
            ));
        }
        if s12 != s21 {
            let scale = s12.abs().max(s21.abs());
            if (s12 - s21).abs() > 1e-12 * scale {
                return Err(GaussianError::Covariance(covariance, "not symmetric"));
            }
        }
        let s12 = 0.5 * (s12 + s21);
        let det = s11 * s22 - s12 * s12;
        if !(s11 > 0.0 && s22 > 0.0 && det > 1e-14 * s11 * s22) {
            return Err(GaussianError::Covariance(
                covariance,
                "not positive definite (need sxx > 0, syy > 0, sxx syy - sxy^2 > 0)",
            ));
        }
        // Eigenvalues of Sigma: beyond MAX_CONDITION, whitening maps a cell
        // to a needle the quadrature must resolve at ever finer depths.
        let half_trace = 0.5 * (s11 + s22);
        let gap = (0.25 * (s11 - s22) * (s11 - s22) + s12 * s12).sqrt();
        let (large, small) = (half_trace + gap, det / (half_trace + gap));
        if large > MAX_CONDITION * small {
            return Err(GaussianError::Covariance(
                covariance,
                "condition number (largest / smallest eigenvalue) above 1e8: \
                 the density is nearly degenerate along one direction",
            ));
        }
        let l11 = s11.sqrt();
        let l21 = s12 / l11;
        let l22 = (det / s11).sqrt();
        Self::build(mean, [[s11, s12], [s12, s22]], amplitude, (l11, l21, l22))
    }

    fn build(
        mean: Vec2,
        covariance: [[f64; 2]; 2],
        amplitude: f64,
        (l11, l21, l22): (f64, f64, f64),
    ) -> Result<Self, GaussianError> {
        if !mean.is_finite() {
            return Err(GaussianError::Mean(mean.x, mean.y));
        }
        if !(amplitude.is_finite() && amplitude >= 0.0) {
            return Err(GaussianError::Amplitude(amplitude));
        }
        Ok(GaussianComponent {
            mean,
            covariance,
            amplitude,
            l11,
            l21,
            l22,
            inv_l11: 1.0 / l11,
            inv_l22: 1.0 / l22,
        })
    }

    /// The mean (peak location).
    pub fn mean(&self) -> Vec2 {
        self.mean
    }

    /// The covariance matrix.
    pub fn covariance(&self) -> [[f64; 2]; 2] {
        self.covariance
    }

    /// The peak value.
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }

    /// The integral over the whole plane, `amplitude * 2 pi sqrt(det Sigma)`.
    pub fn total_mass(&self) -> f64 {
        self.amplitude * 2.0 * std::f64::consts::PI * self.l11 * self.l22
    }

    fn whiten(&self, q: Vec2) -> Vec2 {
        let d = q - self.mean;
        let ux = d.x * self.inv_l11;
        let uy = (d.y - self.l21 * ux) * self.inv_l22;
        Vec2::new(ux, uy)
    }

    /// The component's value at `q`.
    #[inline]
    pub fn value(&self, q: Vec2) -> f64 {
        let r2 = self.whiten(q).norm_squared();
        if r2 > 1500.0 {
            // exp(-750) underflows to zero.
            return 0.0;
        }
        self.amplitude * (-0.5 * r2).exp()
    }

    /// Mass, first and second moment about `origin` of this component over the
    /// convex polygon `vertices` (counter-clockwise).
    pub fn moments(&self, vertices: &[Vec2], origin: Vec2) -> Moments {
        self.moments_above(vertices, origin, 0.0)
    }

    /// [`Self::moments`], or zero when the component's largest value on the
    /// polygon, `amplitude * exp(-dist^2 / 2)` with `dist` the whitened
    /// distance from its mean, is below `cutoff` (its moments are then below
    /// `cutoff` times those of the constant `1` over the polygon).
    fn moments_above(&self, vertices: &[Vec2], origin: Vec2, cutoff: f64) -> Moments {
        let n = vertices.len();
        if n < 3 || self.amplitude == 0.0 {
            return Moments::ZERO;
        }
        let mut max_dist = MAX_DIST;
        if cutoff > 0.0 {
            let ratio = self.amplitude / cutoff;
            if ratio <= 1.0 {
                return Moments::ZERO;
            }
            max_dist = max_dist.min((2.0 * ratio.ln()).sqrt());
        }
        let mut buf = [Vec2::ZERO; INLINE];
        let mut heap = Vec::new();
        let u: &mut [Vec2] = if n <= INLINE {
            &mut buf[..n]
        } else {
            heap.resize(n, Vec2::ZERO);
            &mut heap
        };
        for (w, &v) in u.iter_mut().zip(vertices) {
            *w = self.whiten(v);
        }
        let uo = self.whiten(origin);
        let Some(w) = whitened_moments(u, uo, max_dist) else {
            return Moments::ZERO;
        };
        let jac = self.amplitude * self.l11 * self.l22;
        let (l11, l21, l22) = (self.l11, self.l21, self.l22);
        let first = Vec2::new(l11 * w.first.x, l21 * w.first.x + l22 * w.first.y);
        let [jxx, jxy, jyy] = w.second;
        let second = (l11 * l11 + l21 * l21) * jxx + 2.0 * l21 * l22 * jxy + l22 * l22 * jyy;
        Moments {
            mass: jac * w.mass,
            first: first * jac,
            second: jac * second.max(0.0),
        }
    }
}

/// Moments of `exp(-|u|^2/2)` over a polygon, about a point `u_o`, with the
/// full second-moment tensor `[xx, xy, yy]`.
#[derive(Clone, Copy, Debug, Default)]
struct WhiteMoments {
    mass: f64,
    first: Vec2,
    second: [f64; 3],
}

/// Polygons with at most this many vertices are handled without allocating.
const INLINE: usize = 24;

/// Components farther than this (whitened) from a polygon contribute nothing:
/// `exp(-800)` underflows.
const MAX_DIST: f64 = 40.0;

fn whitened_moments(u: &[Vec2], uo: Vec2, max_dist: f64) -> Option<WhiteMoments> {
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
const SPLIT_DEPTH: u32 = 2;

/// [`slab_moments`], or, when the polygon strays too far from every axis it
/// tries, the sum over the two halves cut off by the line through the centre
/// and the vertex mean (each half sees a narrower angle from the centre, so
/// an axis hugs it closer), halving at most `depth` times. `None` when some
/// piece still does not qualify.
fn split_slab_moments(u: &[Vec2], mean: Vec2, uo: Vec2, depth: u32) -> Option<WhiteMoments> {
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
fn distance_to_polygon(u: &[Vec2]) -> f64 {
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

/// Whitened polygons whose distance from the line through the Gaussian's
/// centre and their vertex mean is at most this take the slab reduction.
const SLAB_Y_MAX: f64 = 2.0;
/// ... provided they also reach at most this far along that line from their
/// vertex mean.
const SLAB_X_MAX: f64 = 6.0;
/// The bound on the relative quadrature error of each slab.
const SLAB_EPS: f64 = 1e-15;
/// The bound on the relative truncation error of each chord series.
const CHORD_EPS: f64 = 1e-16;

/// `1 / k` for `k = 1..128` (entry 0 unused).
const INV: [f64; 128] = {
    let mut t = [0.0; 128];
    let mut k = 1;
    while k < 128 {
        t[k] = 1.0 / k as f64;
        k += 1;
    }
    t
};

/// Most terms of `exp(-y^2/2) = sum_k (-1/2)^k y^(2k) / k!` the chord
/// integrals use.
const CHORD_TERMS: usize = 40;

/// `(-1/2)^k / (k! (2k + j + 1))` for `j = 0, 1, 2`: the coefficients of
/// `int_0^y s^j exp(-s^2/2) ds = sum_k q_jk y^(2k + j + 1)`.
const CHORD_COEF: [[f64; CHORD_TERMS]; 3] = {
    let mut t = [[0.0; CHORD_TERMS]; 3];
    let mut c = 1.0; // (-1/2)^k / k!
    let mut k = 0;
    while k < CHORD_TERMS {
        let mut j = 0;
        while j < 3 {
            t[j][k] = c / (2 * k + j + 1) as f64;
            j += 1;
        }
        c *= -0.5 / (k + 1) as f64;
        k += 1;
    }
    t
};

/// The number of terms of the series of `exp(-y^2/2)` that makes the chord
/// integrals exact to `CHORD_EPS` relative for `|y| <= dy <= 2`: the series
/// alternates with decreasing terms, so the remainder after `K` terms is at
/// most `z^K / K!`, `z = dy^2 / 2`, while the integrand is at least `exp(-z)`.
fn chord_terms(dy: f64) -> usize {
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
fn chord_integrals(yl: f64, yh: f64, terms: usize) -> [f64; 3] {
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
fn slab_order(b: f64, h: f64, dy: f64, y1: f64) -> Option<usize> {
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

/// Grid of [`slab_order`]'s table: `a = (i / ORDER_GRID)^2`,
/// `w = (j / ORDER_GRID)^2`.
const ORDER_GRID: f64 = 16.0;
const ORDER_NA: usize = 56;
const ORDER_NW: usize = 32;
/// Series terms kept by the table's bound (the rest is bounded as a tail).
const ORDER_TERMS: usize = 100;

/// The smallest order meeting [`slab_order`]'s bound at each grid point, 0
/// when it exceeds `GL_MAX`.
type OrderTable = [[[u8; ORDER_NW + 1]; ORDER_NA + 1]; 2];
fn order_table() -> &'static OrderTable {
    static TABLE: OnceLock<OrderTable> = OnceLock::new();
    TABLE.get_or_init(|| {
        // gamma(m, n) for n >= 2m: K_m (2m)! binom(n, 2m), capped at 4.
        let mut gamma = vec![[0.0f64; ORDER_TERMS + 1]; GL_MAX + 1];
        for (m, row) in gamma.iter_mut().enumerate().skip(1) {
            // K_m (2m)! = 2^(2m+1) (m!)^4 / ((2m+1) ((2m)!)^2), as a product.
            let mut k = 2.0 / 3.0; // m = 1: 2^3 / (3 * 2^2)
            for i in 2..=m {
                let i = i as f64;
                // ratio of consecutive m: 4 i^4 (2i - 1) / ((2i + 1) (2i (2i - 1))^2)
                k *= 4.0 * i.powi(4) * (2.0 * i - 1.0)
                    / ((2.0 * i + 1.0) * (2.0 * i * (2.0 * i - 1.0)).powi(2));
            }
            let mut binom = 1.0; // binom(n, 2m)
            for (n, slot) in row.iter_mut().enumerate().skip(2 * m) {
                if n > 2 * m {
                    binom *= n as f64 / (n - 2 * m) as f64;
                }
                *slot = (k * binom).min(4.0);
            }
        }
        let mut t = [[[0u8; ORDER_NW + 1]; ORDER_NA + 1]; 2];
        let mut e = [0.0f64; ORDER_TERMS + 1];
        let mut f = [0.0f64; ORDER_TERMS + 1];
        for (bucket, table) in t.iter_mut().enumerate() {
            let d = [0.5, 2.0][bucket];
            for (i, row) in table.iter_mut().enumerate() {
                for (j, slot) in row.iter_mut().enumerate() {
                    let a = (i as f64 / ORDER_GRID).powi(2);
                    let w = (j as f64 / ORDER_GRID).powi(2);
                    // e_n: coefficients of exp(a xi + w xi^2 / 2).
                    e[0] = 1.0;
                    e[1] = a;
                    for n in 1..ORDER_TERMS {
                        e[n + 1] = (a * e[n] + w * e[n - 1]) / (n + 1) as f64;
                    }
                    for n in 0..=ORDER_TERMS {
                        let at = |k: usize| if n >= k { e[n - k] } else { 0.0 };
                        f[n] = at(0) + 3.0 * at(1) + 3.0 * at(2) + at(3);
                    }
                    // Beyond the last term N, e_{n+1} <= (a + w) / (n + 1)
                    // max(e_n, e_{n-1}) halves every two steps, so
                    // sum_{n > N} e_n <= 2 max(e_N, e_{N-1}); the f_n with n > N
                    // involve e_{N-2} on, and gamma <= 4.
                    let last = ORDER_TERMS;
                    let tail = 4.0
                        * 8.0
                        * (e[last - 2] + e[last - 1] + e[last] + 2.0 * e[last].max(e[last - 1]));
                    if a + w > 0.5 * ORDER_TERMS as f64 {
                        continue;
                    }
                    let scale = 0.5 * (a + 0.5 * w + d).exp();
                    for (m, g) in gamma.iter().enumerate().skip(1) {
                        let err: f64 =
                            (2 * m..=ORDER_TERMS).map(|n| f[n] * g[n]).sum::<f64>() + tail;
                        if scale * err <= SLAB_EPS {
                            *slot = m as u8;
                            break;
                        }
                    }
                }
            }
        }
        t
    })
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
fn slab_moments(u: &[Vec2], mean: Vec2, uo: Vec2) -> Option<WhiteMoments> {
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

fn local_moments(u: &[Vec2], uo: Vec2) -> WhiteMoments {
    let mut acc = [0.0f64; 6];
    let a = u[0];
    for k in 1..u.len() - 1 {
        triangle_rule(a, u[k], u[k + 1], |p, w| {
            let g = w * (-0.5 * p.norm_squared()).exp();
            let d = p - uo;
            acc[0] += g;
            acc[1] += g * d.x;
            acc[2] += g * d.y;
            acc[3] += g * d.x * d.x;
            acc[4] += g * d.x * d.y;
            acc[5] += g * d.y * d.y;
        });
    }
    WhiteMoments {
        mass: acc[0],
        first: Vec2::new(acc[1], acc[2]),
        second: [acc[3], acc[4], acc[5]],
    }
}

const SQRT_PI_2: f64 = 1.253_314_137_315_500_3; // sqrt(pi / 2)

/// `[R_0, R_1, R_2](r)` with `R_k(r) = int_0^r s^(k+1) exp(-s^2/2) ds`.
fn radial(r: f64) -> [f64; 3] {
    if r <= 2.0 {
        // R_k = r^(k+2) sum_n (-x)^n / n! / (2n + k + 2), x = r^2/2.
        let x = 0.5 * r * r;
        let mut s = [0.0f64; 3];
        let mut term = 1.0; // (-x)^n / n!
        for n in 0..60 {
            s[0] += term * INV[2 * n + 2];
            s[1] += term * INV[2 * n + 3];
            s[2] += term * INV[2 * n + 4];
            term *= -x * INV[n + 1];
            if term.abs() < 1e-18 * s[2] {
                break;
            }
        }
        let r2 = r * r;
        [s[0] * r2, s[1] * r2 * r, s[2] * r2 * r2]
    } else {
        let e = (-0.5 * r * r).exp();
        [
            1.0 - e,
            SQRT_PI_2 * libm::erf(r / std::f64::consts::SQRT_2) - r * e,
            2.0 - (r * r + 2.0) * e,
        ]
    }
}

/// `[T_0, T_1, T_2](r)` with `T_k(r) = int_r^inf s^(k+1) exp(-s^2/2) ds`.
fn radial_tail(r: f64) -> [f64; 3] {
    let e = (-0.5 * r * r).exp();
    [
        e,
        r * e + SQRT_PI_2 * libm::erfc(r / std::f64::consts::SQRT_2),
        (r * r + 2.0) * e,
    ]
}

/// Moments of `exp(-|u|^2/2)` over the polygon about the centre (the origin),
/// by the signed triangle fan from the centre in polar coordinates.
fn polar_moments(u: &[Vec2], tails: bool) -> WhiteMoments {
    let n = u.len();
    let mut acc = [0.0f64; 6];
    for k in 0..n {
        let a = u[k];
        let b = u[(k + 1) % n];
        let c = a.cross(b);
        let ab = b - a;
        let len = ab.norm();
        if c == 0.0 || len == 0.0 {
            continue;
        }
        let dhat = ab / len;
        let sa = a.dot(dhat);
        let sb = b.dot(dhat);
        let foot = a - dhat * sa;
        let h = foot.norm();
        if h == 0.0 {
            continue;
        }
        let sign = if c > 0.0 { 1.0 } else { -1.0 };
        // Pieces from the point nearest the centre outwards.
        let mut pieces: [(Vec2, f64, Vec2); 2] = [(foot, 0.0, foot); 2];
        let mut count = 0;
        if sa < 0.0 && sb > 0.0 {
            pieces[0] = (foot, 0.0, a);
            pieces[1] = (foot, 0.0, b);
            count = 2;
        } else if sb <= 0.0 {
            pieces[0] = (b, sb.abs(), a);
            count = 1;
        } else if sa >= 0.0 {
            pieces[0] = (a, sa.abs(), b);
            count = 1;
        }
        for &(p, sp, q) in &pieces[..count] {
            let piece = polar_piece(p, sp, q, h, tails);
            for i in 0..6 {
                acc[i] += sign * piece[i];
            }
        }
    }
    if tails {
        for v in &mut acc {
            *v = -*v;
        }
    }
    WhiteMoments {
        mass: acc[0],
        first: Vec2::new(acc[1], acc[2]),
        second: [acc[3], acc[4], acc[5]],
    }
}

/// The unsigned polar integral over the wedge from the centre to the segment
/// `p -> q` of a line at distance `h` from the centre, `p` being the segment's
/// point nearest the centre and `sp` its distance from the foot of the
/// perpendicular. Returns `int dtheta [R_0, R_1 e, R_2 e e^T]` (or the tails).
fn polar_piece(p: Vec2, sp: f64, q: Vec2, h: f64, tails: bool) -> [f64; 6] {
    let rho_p = p.norm();
    let cr = p.cross(q);
    let span = cr.abs().atan2(p.dot(q));
    if span.is_nan() || span <= 0.0 {
        return [0.0; 6];
    }
    let ep = p / rho_p;
    let np = if cr > 0.0 { ep.perp() } else { -ep.perp() };
    let f = |alpha: f64| -> [f64; 6] {
        let (s, c) = alpha.sin_cos();
        let denom = h * c - sp * s;
        let rho = if denom > 0.0 {
            h * rho_p / denom
        } else {
            f64::INFINITY
        };
        let e = ep * c + np * s;
        let r = if tails {
            if rho.is_finite() {
                radial_tail(rho)
            } else {
                [0.0; 3]
            }
        } else if rho.is_finite() {
            radial(rho)
        } else {
            [1.0, SQRT_PI_2, 2.0]
        };
        [
            r[0],
            r[1] * e.x,
            r[1] * e.y,
            r[2] * e.x * e.x,
            r[2] * e.x * e.y,
            r[2] * e.y * e.y,
        ]
    };
    integrate_adaptive(&f, 0.0, span, 1e-14)
}

/// A Gaussian mixture `phi(q) = floor + sum_k a_k exp(-1/2 (q - m_k)^T
/// Sigma_k^-1 (q - m_k))`, with moments over convex polygons accurate to about
/// 1e-13 relative (see the module documentation for the method).
///
/// ```
/// use trustcov::density::{Density, GaussianComponent, GaussianMixture};
/// use trustcov::Vec2;
/// let g = GaussianComponent::isotropic(Vec2::new(0.0, 0.0), 1.0, 1.0).unwrap();
/// let phi = GaussianMixture::new(1e-3, vec![g]).unwrap();
/// let big = [Vec2::new(-50.0, -50.0), Vec2::new(50.0, -50.0),
///            Vec2::new(50.0, 50.0), Vec2::new(-50.0, 50.0)];
/// let m = phi.moments(&big, Vec2::ZERO);
/// let expected = 1e-3 * 1e4 + 2.0 * std::f64::consts::PI;
/// assert!((m.mass - expected).abs() < 1e-10 * expected);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct GaussianMixture {
    floor: f64,
    components: Vec<GaussianComponent>,
}

/// Components whose largest value over a polygon is below this fraction of the
/// floor are skipped by [`GaussianMixture`]'s moments.
const FLOOR_CUTOFF: f64 = 1e-17;

/// Why a mixture could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("floor must be positive and finite, got {0}")]
pub struct FloorError(pub f64);

impl GaussianMixture {
    /// A mixture from its positive floor and its components.
    pub fn new(floor: f64, components: Vec<GaussianComponent>) -> Result<Self, FloorError> {
        if !(floor.is_finite() && floor > 0.0) {
            return Err(FloorError(floor));
        }
        Ok(GaussianMixture { floor, components })
    }

    /// The floor.
    pub fn floor(&self) -> f64 {
        self.floor
    }

    /// The components.
    pub fn components(&self) -> &[GaussianComponent] {
        &self.components
    }
}

impl Density for GaussianMixture {
    fn value(&self, q: Vec2) -> f64 {
        self.floor + self.components.iter().map(|c| c.value(q)).sum::<f64>()
    }

    fn moments(&self, vertices: &[Vec2], origin: Vec2) -> Moments {
        if vertices.len() < 3 {
            return Moments::ZERO;
        }
        let area = polygon_area_moments(vertices, origin);
        let mut m = area * self.floor;
        // A component whose peak over the polygon is below 1e-17 of the floor
        // changes no moment by more than 1e-17 relative: skip it.
        let cutoff = FLOOR_CUTOFF * self.floor;
        for c in &self.components {
            m += c.moments_above(vertices, origin, cutoff);
        }
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    /// Largest deviation of `a` from `b`, relative to the natural scales
    /// `mass`, `mass * r` and `mass * r^2` (`r` the polygon's farthest vertex
    /// from the origin of the moments).
    fn deviation(a: &WhiteMoments, b: &WhiteMoments, r: f64) -> f64 {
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
            let r = u.iter().map(|&v| (v - *uo).norm()).fold(0.0, f64::max);
            let dev = deviation(&fast, &reference, r);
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
                let r = u.iter().map(|&v| (v - uo).norm()).fold(0.0, f64::max);
                let dev = deviation(&fast, &reference, r);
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
                let u = ellipse_polygon(c, ra, rb, rot, ts);
                prop_assume!(u.len() >= 3);
                let n = u.len();
                let area: f64 = (0..n).map(|k| u[k].cross(u[(k + 1) % n])).sum::<f64>() / 2.0;
                let fan: f64 = (0..n).map(|k| u[k].cross(u[(k + 1) % n]).abs()).sum::<f64>() / 2.0;
                prop_assume!(area > 0.0 && fan <= 30.0 * area);
                let uo = c + Vec2::new(ox, oy);
                let fast = slab_moments(&u, vertex_mean(&u), uo);
                prop_assume!(fast.is_some());
                let fast = fast.unwrap();
                let tails = distance_to_polygon(&u) >= 1.0;
                let reference = whitened_polar_about(&u, uo, tails);
                prop_assume!(reference.mass > 1e-250);
                let r = u.iter().map(|&v| (v - uo).norm()).fold(0.0, f64::max);
                let dev = deviation(&fast, &reference, r);
                prop_assert!(dev < 1e-12, "{dev:e}");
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
                let u = ellipse_polygon(c, ra, rb, rot, ts);
                prop_assume!(u.len() >= 3);
                let n = u.len();
                let area: f64 = (0..n).map(|k| u[k].cross(u[(k + 1) % n])).sum::<f64>() / 2.0;
                let fan: f64 = (0..n).map(|k| u[k].cross(u[(k + 1) % n]).abs()).sum::<f64>() / 2.0;
                prop_assume!(area > 0.0 && fan <= 30.0 * area);
                let uo = c + Vec2::new(ox, oy);
                let fast = split_slab_moments(&u, vertex_mean(&u), uo, SPLIT_DEPTH);
                prop_assume!(fast.is_some());
                let fast = fast.unwrap();
                let tails = distance_to_polygon(&u) >= 1.0;
                let reference = whitened_polar_about(&u, uo, tails);
                prop_assume!(reference.mass > 1e-250);
                let r = u.iter().map(|&v| (v - uo).norm()).fold(0.0, f64::max);
                let dev = deviation(&fast, &reference, r);
                prop_assert!(dev < 1e-12, "{dev:e}");
            }
        }
    }
}
