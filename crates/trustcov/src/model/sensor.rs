//! Sensor models: the reading `gamma_i(p_i, q)` a robot at `p_i` gets when it
//! looks at a point `q` (section 2.2 of the paper).
//!
//! The controller only ever calls [`SensorModel::reading`] and
//! [`SensorModel::edge_integral`]; it never sees the health `h_i`. New models
//! (noise, time-varying health such as sensor creep, field-based sensors) are
//! new implementations of [`SensorModel`]: the [`SensorContext`] they receive
//! carries the robot's index, position, nominal health, the time and the step
//! index, which is enough for a creeping health `h_i(t)` or for deterministic,
//! counter-based noise.

use crate::geometry::Vec2;

/// What a sensor model knows about the robot taking a reading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorContext {
    /// The robot's index i (0-based).
    pub robot: usize,
    /// The robot's position p_i.
    pub position: Vec2,
    /// The robot's nominal sensor health h_i (the controller never reads it).
    pub health: f64,
    /// Simulation time, seconds.
    pub time: f64,
    /// Step index of the integrator.
    pub step: u64,
}

/// A model of the reading `gamma_i(p_i, q)`.
pub trait SensorModel: Send + Sync + std::fmt::Debug {
    /// The reading `gamma_i(p_i, q)` of the robot described by `ctx` at `q`.
    fn reading(&self, ctx: &SensorContext, q: Vec2) -> f64;

    /// The integral of the reading along the segment from `a` to `b` (the
    /// boundary integrals of eq. 9). The default is 3-point Gauss-Legendre
    /// quadrature, exact for readings that are polynomials of degree up to 5
    /// along the segment.
    fn edge_integral(&self, ctx: &SensorContext, a: Vec2, b: Vec2) -> f64 {
        gauss_legendre_segment(|q| self.reading(ctx, q), a, b)
    }

    /// The gain `c` with which two neighbors' readings disagree on their shared
    /// boundary, `gamma_i - gamma_j = -c ((w_i - h_i) - (w_j - h_j))` (the
    /// paper's alpha for the quadratic model). The controller does not need it;
    /// the simulator uses it only to size the vanishing-cell limiter (see
    /// [`crate::model::robot`]).
    fn consensus_gain(&self) -> f64;

    /// Robot `robot`'s true health at time `t` when the model changes it
    /// during the run (a drifting sensor); `None` (the default) keeps the
    /// health of the swarm state. The simulator writes it into the state after
    /// every step; the controller never reads it.
    fn health(&self, robot: usize, t: f64) -> Option<f64> {
        let _ = (robot, t);
        None
    }

    /// A quadratic model (eq. 7) whose [`reading`](Self::reading) and
    /// [`edge_integral`](Self::edge_integral) are this model's, to the last
    /// bit, for every context and point; `None` (the default) when there is
    /// none. The simulator then takes the readings from that [`Quadratic`]
    /// directly (inlined, no dynamic call per reading): a shortcut, never a
    /// change of results.
    fn as_quadratic(&self) -> Option<Quadratic> {
        None
    }
}

/// 3-point Gauss-Legendre quadrature of `f` along the segment from `a` to `b`
/// (length-weighted: the result approximates `int_{[a,b]} f ds`).
pub fn gauss_legendre_segment(f: impl Fn(Vec2) -> f64, a: Vec2, b: Vec2) -> f64 {
    const X: f64 = 0.774_596_669_241_483_4; // sqrt(3/5)
    let len = a.distance(b);
    if len == 0.0 {
        return 0.0;
    }
    let mid = a.lerp(b, 0.5);
    let half = (b - a) * 0.5;
    let s = (5.0 * f(mid - half * X) + 8.0 * f(mid) + 5.0 * f(mid + half * X)) / 18.0;
    s * len
}

/// The paper's quadratic sensor model (eq. 7):
/// `gamma_i(p_i, q) = -alpha (|q - p_i|^2 - h_i)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quadratic {
    /// The scaling factor alpha (positive).
    pub alpha: f64,
}

impl Default for Quadratic {
    fn default() -> Self {
        Quadratic { alpha: 1.0 }
    }
}

impl SensorModel for Quadratic {
    /// Eq. (7).
    #[inline]
    fn reading(&self, ctx: &SensorContext, q: Vec2) -> f64 {
        -self.alpha * ((q - ctx.position).norm_squared() - ctx.health)
    }

    /// Eq. (7) integrated along the segment in closed form:
    /// `int_0^1 |a + t (b - a) - p|^2 dt = |a - p|^2 + (a - p).(b - a) + |b - a|^2 / 3`.
    #[inline]
    fn edge_integral(&self, ctx: &SensorContext, a: Vec2, b: Vec2) -> f64 {
        let len = a.distance(b);
        let u = a - ctx.position;
        let e = b - a;
        let mean_sq = u.norm_squared() + u.dot(e) + e.norm_squared() / 3.0;
        -self.alpha * (mean_sq - ctx.health) * len
    }

    fn consensus_gain(&self) -> f64 {
        self.alpha
    }

    fn as_quadratic(&self) -> Option<Quadratic> {
        Some(*self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadratic_edge_integral_matches_quadrature() {
        let s = Quadratic { alpha: 1.7 };
        let ctx = SensorContext {
            robot: 0,
            position: Vec2::new(0.3, -1.2),
            health: 0.4,
            time: 0.0,
            step: 0,
        };
        let a = Vec2::new(1.0, 2.0);
        let b = Vec2::new(-0.5, 3.5);
        let closed = s.edge_integral(&ctx, a, b);
        let quad = gauss_legendre_segment(|q| s.reading(&ctx, q), a, b);
        assert!((closed - quad).abs() < 1e-12 * closed.abs().max(1.0));
    }
}
