//! A mixture of Gaussian components over a positive floor.

use super::component::GaussianComponent;
use crate::density::{polygon_area_moments, Density, Moments};
use crate::geometry::Vec2;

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
pub(super) const FLOOR_CUTOFF: f64 = 1e-17;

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
