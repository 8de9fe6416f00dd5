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
/// triangles of a fan from the first vertex, then moved to `origin` by the
/// parallel-axis theorem, which keeps full accuracy for origins far from the
/// polygon).
pub fn polygon_area_moments(vertices: &[Vec2], origin: Vec2) -> Moments {
    let n = vertices.len();
    if n < 3 {
        return Moments::ZERO;
    }
    let base = vertices[0];
    let mut twice_area = 0.0;
    let mut first = Vec2::ZERO;
    let mut second = 0.0;
    for k in 1..n - 1 {
        let a = vertices[k] - base;
        let b = vertices[k + 1] - base;
        let c = a.cross(b);
        twice_area += c;
        first += (a + b) * c;
        second += c * (a.norm_squared() + a.dot(b) + b.norm_squared());
    }
    let mass = 0.5 * twice_area;
    let first = first / 6.0;
    let second = second / 12.0;
    // Move from `base` to `origin`: q - o = (q - base) + d with d = base - o.
    let d = base - origin;
    Moments {
        mass,
        first: first + d * mass,
        second: second + 2.0 * d.dot(first) + mass * d.norm_squared(),
    }
}
