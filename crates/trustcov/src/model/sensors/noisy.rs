//! Eq. (7) plus zero-mean Gaussian noise of standard deviation `sigma` on
//! every reading.
//!
//! The noise is counter-based: the draw for a reading is a hash of
//! `(seed, robot, step, the query point's bits)` turned into a standard normal
//! by the Box-Muller transform. No random stream is shared, so the readings do
//! not depend on the order in which robots (or threads) ask for them, and a
//! robot asked twice for the same point in the same step gets the same value
//! (one physical measurement per point per step).

use crate::geometry::Vec2;
use crate::model::sensor::{gauss_legendre_segment, Quadratic, SensorContext, SensorModel};

/// The quadratic model (eq. 7) plus counter-based Gaussian noise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noisy {
    /// The noiseless model.
    pub base: Quadratic,
    /// Standard deviation of the noise (non-negative; 0 gives eq. 7 exactly).
    pub sigma: f64,
    /// Seed of the noise (the scenario's seed).
    pub seed: u64,
}

/// SplitMix64's finalizer: a bijective 64-bit mix.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A hash of the words, chained through [`mix`].
fn hash(words: &[u64]) -> u64 {
    words.iter().fold(0x9e37_79b9_7f4a_7c15, |h, &w| {
        mix(h ^ mix(w.wrapping_add(0x9e37_79b9_7f4a_7c15)))
    })
}

/// A uniform in (0, 1] from the top 53 bits of `x`.
fn unit_open(x: u64) -> f64 {
    ((x >> 11) as f64 + 1.0) / (1u64 << 53) as f64
}

/// A standard normal draw determined by `(seed, robot, step, q)` alone
/// (Box-Muller on two hashed uniforms).
pub fn standard_normal(seed: u64, robot: usize, step: u64, q: Vec2) -> f64 {
    let key = [seed, robot as u64, step, q.x.to_bits(), q.y.to_bits()];
    let h1 = hash(&key);
    let h2 = mix(h1 ^ 0x5851_f42d_4c95_7f2d);
    let u1 = unit_open(h1);
    let u2 = unit_open(h2);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

impl Noisy {
    /// The noise on robot `ctx.robot`'s reading at `q` in step `ctx.step`.
    pub fn noise(&self, ctx: &SensorContext, q: Vec2) -> f64 {
        self.sigma * standard_normal(self.seed, ctx.robot, ctx.step, q)
    }
}

impl SensorModel for Noisy {
    /// Eq. (7) plus `sigma z`, `z` the counter-based standard normal.
    fn reading(&self, ctx: &SensorContext, q: Vec2) -> f64 {
        self.base.reading(ctx, q) + self.noise(ctx, q)
    }

    /// Eq. (7)'s closed-form integral plus the 3-point Gauss-Legendre
    /// quadrature of the noise at its nodes (so `sigma = 0` gives exactly the
    /// quadratic model's integral).
    fn edge_integral(&self, ctx: &SensorContext, a: Vec2, b: Vec2) -> f64 {
        let clean = self.base.edge_integral(ctx, a, b);
        if self.sigma == 0.0 {
            return clean;
        }
        clean + gauss_legendre_segment(|q| self.noise(ctx, q), a, b)
    }

    fn consensus_gain(&self) -> f64 {
        self.base.alpha
    }
}
