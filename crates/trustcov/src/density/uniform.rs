//! The uniform density, integrated in closed form.

use super::{Density, Moments};
use crate::geometry::Vec2;

/// A constant density `phi(q) = value`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Uniform {
    /// The constant value (positive).
    pub value: f64,
}

impl Default for Uniform {
    fn default() -> Self {
        Uniform { value: 1.0 }
    }
}

impl Density for Uniform {
    fn value(&self, _q: Vec2) -> f64 {
        self.value
    }

    fn moments(&self, vertices: &[Vec2], origin: Vec2) -> Moments {
        let m = polygon_area_moments(vertices, origin);
        Moments {
            mass: self.value * m.mass,
            first: m.first * self.value,
            second: self.value * m.second,
        }
    }
}

/// Area, first and second moments of the area of a polygon about `origin`, in
/// closed form (the shoelace formula and its moment analogues, summed over the
/// triangles of a fan from the origin).
pub fn polygon_area_moments(vertices: &[Vec2], origin: Vec2) -> Moments {
    let n = vertices.len();
    if n < 3 {
        return Moments::ZERO;
    }
    let mut twice_area = 0.0;
    let mut first = Vec2::ZERO;
    let mut second = 0.0;
    for k in 0..n {
        let a = vertices[k] - origin;
        let b = vertices[(k + 1) % n] - origin;
        let c = a.cross(b);
        twice_area += c;
        first += (a + b) * c;
        second += c * (a.norm_squared() + a.dot(b) + b.norm_squared());
    }
    Moments {
        mass: 0.5 * twice_area,
        first: first / 6.0,
        second: second / 12.0,
    }
}
