//! One Gaussian component: its parameters, validation (including the
//! conditioning limit) and the whitening map `u = L^-1 (q - m)` under which
//! its moments are taken.

use super::whitened::{whitened_moments, INLINE, MAX_DIST};
use crate::density::Moments;
use crate::geometry::Vec2;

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

    pub(super) fn build(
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

    pub(super) fn whiten(&self, q: Vec2) -> Vec2 {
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
    pub(super) fn moments_above(&self, vertices: &[Vec2], origin: Vec2, cutoff: f64) -> Moments {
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
