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
//! Two reductions are used, chosen per polygon:
//!
//! * **Local** (the whitened polygon is small, `delta <= 2.5` and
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
//! nothing (`exp(-800)` underflows).

use super::quadrature::{integrate_adaptive, triangle_rule};
use super::{polygon_area_moments, Density, Moments};
use crate::geometry::Vec2;

/// One component `a exp(-1/2 (q - m)^T Sigma^-1 (q - m))` of a mixture, with its
/// Cholesky factor precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaussianComponent {
    mean: Vec2,
    covariance: [[f64; 2]; 2],
    amplitude: f64,
    // Cholesky factor L = [[l11, 0], [l21, l22]], Sigma = L L^T.
    l11: f64,
    l21: f64,
    l22: f64,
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
    /// definite) and peak value `amplitude`.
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
        let ux = d.x / self.l11;
        let uy = (d.y - self.l21 * ux) / self.l22;
        Vec2::new(ux, uy)
    }

    /// The component's value at `q`.
    pub fn value(&self, q: Vec2) -> f64 {
        self.amplitude * (-0.5 * self.whiten(q).norm_squared()).exp()
    }

    /// Mass, first and second moment about `origin` of this component over the
    /// convex polygon `vertices` (counter-clockwise).
    pub fn moments(&self, vertices: &[Vec2], origin: Vec2) -> Moments {
        if vertices.len() < 3 || self.amplitude == 0.0 {
            return Moments::ZERO;
        }
        let u: Vec<Vec2> = vertices.iter().map(|&v| self.whiten(v)).collect();
        let uo = self.whiten(origin);
        let Some(w) = whitened_moments(&u, uo) else {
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

fn whitened_moments(u: &[Vec2], uo: Vec2) -> Option<WhiteMoments> {
    let n = u.len();
    let mean = u.iter().fold(Vec2::ZERO, |s, &v| s + v) / n as f64;
    let delta = u.iter().map(|&v| (v - mean).norm()).fold(0.0, f64::max);
    let rho_c = mean.norm();
    if !(delta.is_finite() && rho_c.is_finite()) {
        return None;
    }
    let dist = distance_to_polygon(u);
    if dist > 40.0 {
        return None;
    }
    if delta <= 2.5 && 2.0 * delta * (rho_c + delta) <= 12.0 {
        return Some(local_moments(u, uo));
    }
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
            let nn = 2.0 * n as f64;
            s[0] += term / (nn + 2.0);
            s[1] += term / (nn + 3.0);
            s[2] += term / (nn + 4.0);
            term *= -x / (n as f64 + 1.0);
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
        let mut m = Moments {
            mass: self.floor * area.mass,
            first: area.first * self.floor,
            second: self.floor * area.second,
        };
        for c in &self.components {
            m += c.moments(vertices, origin);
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
}
