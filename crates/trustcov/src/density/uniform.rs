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
        polygon_area_moments(vertices, origin) * self.value
    }
}

/// Area, first and second moments of the area of a polygon about `origin`, in
/// closed form (the shoelace formula and its moment analogues, summed over the
/// triangles of a fan from the first vertex, then moved to `origin` by the
/// parallel-axis theorem, which keeps full accuracy for origins far from the
/// polygon).
///
/// The sums are taken in coordinates divided by a power of two `s` near the
/// polygon's size about its first vertex, and multiplied back (`mass * s^2`,
/// `first * s^3`, `second * s^4`). Scaling by a power of two is exact, so the
/// result is the same to the last bit as the unscaled formula wherever that
/// one neither overflows nor underflows, and stays right for polygons as small
/// as `1e-100` or as large as `1e100` as long as the moment itself is a
/// normal `f64` (`second ~ L^4` is the first to leave the range).
pub fn polygon_area_moments(vertices: &[Vec2], origin: Vec2) -> Moments {
    let n = vertices.len();
    if n < 3 {
        return Moments::ZERO;
    }
    let base = vertices[0];
    // Comparisons, not `f64::max` (which spends more on NaN, in a function
    // called for every cell). A vertex with a NaN coordinate does not enter
    // the size; the moments are then NaN (or zero, a NaN first vertex), as
    // with `f64::max`.
    let size = vertices.iter().fold(0.0, |size: f64, v| {
        let d = *v - base;
        let (x, y) = (d.x.abs(), d.y.abs());
        let extent = if y > x { y } else { x };
        if extent > size {
            extent
        } else {
            size
        }
    });
    if !(size.is_finite() && size > 0.0) {
        return Moments::ZERO;
    }
    let s = power_of_two_near(size);
    let inv = 1.0 / s;
    let mut twice_area = 0.0;
    let mut first = Vec2::ZERO;
    let mut second = 0.0;
    for k in 1..n - 1 {
        let a = (vertices[k] - base) * inv;
        let b = (vertices[k + 1] - base) * inv;
        let c = a.cross(b);
        twice_area += c;
        first += (a + b) * c;
        second += c * (a.norm_squared() + a.dot(b) + b.norm_squared());
    }
    let mass = 0.5 * twice_area;
    let first = first / 6.0;
    let second = second / 12.0;
    // Move from `base` to `origin`: q - o = (q - base) + d with d = base - o.
    let d = (base - origin) * inv;
    let scaled = Moments {
        mass,
        first: first + d * mass,
        second: second + 2.0 * d.dot(first) + mass * d.norm_squared(),
    };
    // Multiply back one factor of `s` at a time, so that an intermediate
    // power of `s` cannot overflow or underflow before the moment does.
    Moments {
        mass: scaled.mass * s * s,
        first: scaled.first * s * s * s,
        second: scaled.second * s * s * s * s,
    }
}

/// The power of two `2^k` with `2^k <= x < 2^(k+1)`, for a positive finite
/// normal or subnormal `x`. For a normal `x` that is `x` with its mantissa
/// bits cleared (the same value as the general form, without its call to
/// `powi`).
fn power_of_two_near(x: f64) -> f64 {
    if x.is_normal() {
        return f64::from_bits(x.to_bits() & EXPONENT_BITS);
    }
    let (_, exp) = frexp(x);
    2f64.powi(exp - 1)
}

/// The exponent field of an `f64`.
const EXPONENT_BITS: u64 = 0x7ff << 52;

/// `x = m * 2^e` with `0.5 <= m < 1`, for a positive finite `x`.
fn frexp(x: f64) -> (f64, i32) {
    let bits = x.to_bits();
    let raw = ((bits >> 52) & 0x7ff) as i32;
    if raw == 0 {
        // Subnormal: normalise by 2^64 first.
        let (m, e) = frexp(x * 2f64.powi(64));
        return (m, e - 64);
    }
    let e = raw - 1022;
    let m = f64::from_bits((bits & !(0x7ff << 52)) | (1022 << 52));
    (m, e)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `2^k <= x < 2^(k+1)` with a power of two, and the same bits as the
    /// general form (frexp and powi), across the normal range.
    #[test]
    fn power_of_two_near_brackets_x() {
        let mut xs = vec![f64::MIN_POSITIVE, f64::MAX, 1.0, 1.5, 0.75, 3162.0, 1e-100];
        let mut x = 1.234e-300;
        while x < 1e300 {
            xs.push(x);
            x *= 7.77;
        }
        for x in xs {
            let p = power_of_two_near(x);
            assert!(p <= x && x < 2.0 * p, "{x:e}: {p:e}");
            assert_eq!(p.to_bits() & ((1 << 52) - 1), 0, "{x:e}: {p:e}");
            let (_, exp) = frexp(x);
            assert_eq!(p.to_bits(), 2f64.powi(exp - 1).to_bits(), "{x:e}");
        }
    }
}
