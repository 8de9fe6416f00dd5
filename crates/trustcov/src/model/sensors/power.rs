//! A distance-power sensor, `gamma_i(p_i, q) = -alpha (|q - p_i|^e - h_i)`.
//!
//! For `e = 2` this is eq. (7). For any other exponent the reading difference
//! of two neighbors along their shared edge,
//! `gamma_i - gamma_j = -alpha (|q - p_i|^e - |q - p_j|^e - (h_i - h_j))`,
//! varies along the edge (on a power-diagram edge only
//! `|q - p_i|^2 - |q - p_j|^2 = w_i - w_j` is constant), so the point law
//! (14), which samples the edge midpoint, and the boundary law (9), which
//! integrates along the edge, differ.

use crate::geometry::Vec2;
use crate::model::sensor::{gauss_legendre_segment, SensorContext, SensorModel};

/// `-alpha (|q - p|^exponent - h)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Power {
    /// The scaling factor alpha (positive).
    pub alpha: f64,
    /// The distance exponent e (positive).
    pub exponent: f64,
}

impl SensorModel for Power {
    fn reading(&self, ctx: &SensorContext, q: Vec2) -> f64 {
        -self.alpha * ((q - ctx.position).norm().powf(self.exponent) - ctx.health)
    }

    /// Composite 3-point Gauss-Legendre over 4 equal pieces (the reading is
    /// not a polynomial along the segment).
    fn edge_integral(&self, ctx: &SensorContext, a: Vec2, b: Vec2) -> f64 {
        const PIECES: usize = 4;
        (0..PIECES)
            .map(|k| {
                let s = a.lerp(b, k as f64 / PIECES as f64);
                let e = a.lerp(b, (k + 1) as f64 / PIECES as f64);
                gauss_legendre_segment(|q| self.reading(ctx, q), s, e)
            })
            .sum()
    }

    /// alpha: the limiter's scale. It is exact only for `e = 2`; for other
    /// exponents the reading difference per unit of `w - h` varies with the
    /// distance, and alpha is the value at the quadratic model.
    fn consensus_gain(&self) -> f64 {
        self.alpha
    }
}
