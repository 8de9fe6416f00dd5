//! One robot's update: from its own power cell and what its neighbors report,
//! its velocity (eq. 8) and its weight rate (eq. 9 or 14).
//!
//! [`robot_update`] is the whole decentralized controller of one robot. It
//! reads only
//! - the robot's own cell `W_i` (with its shared edges `b_ij`), which the robot
//!   computes from its neighbors' positions and weights
//!   ([`crate::geometry::power_cell`]);
//! - its own sensor readings;
//! - each neighbor's readings at the shared points, through [`Neighborhood`].
//!
//! The simulator implements [`Neighborhood`] by asking the neighbor's sensor
//! model directly; a distributed implementation implements it with messages.
//!
//! # The vanishing-cell limiter
//!
//! With the quadratic sensor (eq. 7), the point law (14) is a consensus on
//! `x = w - h`: `w_dot_i = c k_w / (2 M_i) sum_j (x_j - x_i)` (`c` = alpha),
//! and the boundary law (9) is the same with each term weighted by the edge
//! length `d_ij`. Its forward-Euler step
//! `x_i' = (1 - theta_i S_i) x_i + theta_i sum_j s_ij x_j`,
//! `theta_i = dt c k_w / (2 M_i)`, with `S_i = deg_i` (point) or
//! `S_i = sum_j d_ij` (boundary) and `s_ij = 1` or `d_ij`,
//! is a convex combination of the old values — a discrete maximum principle
//! that keeps every `w_i - h_i` inside its initial range — if and only if
//! `theta_i S_i <= 1`. When a cell shrinks, `M_i -> 0`, that bound is broken,
//! the weight overshoots, the cell empties or explodes, and one robot can end
//! up with the whole domain.
//!
//! The rule: the `1 / M_i` factor uses the effective mass
//! `M_eff,i = max(M_i, dt c k_w S_i)`, so that `theta_i S_i <= 1/2` always
//! (the diagonal coefficient stays at least 1/2: no oscillation either).
//! In normal runs the floor is far below the cell masses (paper-a:
//! `M_i ~ 10` against `dt c k_w deg_i ~ 0.05`) and changes nothing; it engages
//! only while a cell is collapsing. While it is active, `sum_i M_i w_dot_i` is
//! no longer zero, so the weight part `W_2` of dW/dt (the paper's proof of
//! Theorem 1) is no longer exactly zero. A robot whose cell is empty has no
//! neighbors and no centroid: it stays still and keeps its weight
//! (`p_dot = 0`, `w_dot = 0`). [`ControlParams::mass_floor`] `= false` turns
//! the limiter off, for experiments that show the instability.
//!
//! The maximum principle is a property of the Euler step. For Heun and RK4
//! the same floor bounds the consensus rates so that `dt |lambda| <= 1` for
//! every eigenvalue of the linearized weight dynamics (Gershgorin: row i of
//! `c k_w / (2 M_eff,i) L` has centre and radius `c k_w S_i / (2 M_eff,i)`),
//! well inside both methods' stability intervals, so they stay stable too,
//! though without the strict bound on each step.

use super::laws::{position_rate, ControlParams, TrustLaw};
use super::sensor::{SensorContext, SensorModel};
use crate::density::{Density, Moments};
use crate::geometry::{CellRef, Vec2};

/// What a robot learns from its neighbors: their sensor readings at points of
/// the shared boundaries.
pub trait Neighborhood {
    /// Neighbor j's reading `gamma_j(p_j, q)` at the point `q`.
    fn reading(&self, j: usize, q: Vec2) -> f64;
    /// Neighbor j's reading integrated along the segment from `a` to `b`.
    fn edge_integral(&self, j: usize, a: Vec2, b: Vec2) -> f64;
}

/// The result of one robot's update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotUpdate {
    /// Moments of phi over the robot's cell, about its position p_i.
    pub moments: Moments,
    /// The cell's centroid `C_Wi`, `None` when the cell is empty.
    pub centroid: Option<Vec2>,
    /// Velocity `p_dot_i` (eq. 8).
    pub p_dot: Vec2,
    /// Weight rate `w_dot_i` (eq. 9 or 14; 0 for `fixed` and `oracle`).
    pub w_dot: f64,
    /// The mass used in the `1/M` factor of the trust law (the cell's mass, or
    /// the limiter's floor when that is larger).
    pub effective_mass: f64,
    /// True when the vanishing-cell limiter changed the weight rate.
    pub limited: bool,
}

impl RobotUpdate {
    /// The update of a robot whose cell is empty: no motion, no weight change.
    pub const IDLE: RobotUpdate = RobotUpdate {
        moments: Moments::ZERO,
        centroid: None,
        p_dot: Vec2::ZERO,
        w_dot: 0.0,
        effective_mass: 0.0,
        limited: false,
    };
}

/// One robot's update: eq. (8) for the position, and eq. (14) (`point`) or
/// eq. (9) (`boundary`) for the weight, with the vanishing-cell limiter
/// described in the module documentation (`dt` is the integrator's step; it
/// only sizes the limiter).
///
/// `own` describes the robot (its health is passed to its own sensor model,
/// never read by the controller), `cell` is its power cell with its shared
/// edges, `neighbors` reports the neighbors' readings.
pub fn robot_update(
    own: &SensorContext,
    cell: CellRef<'_>,
    density: &dyn Density,
    sensor: &dyn SensorModel,
    neighbors: &dyn Neighborhood,
    params: &ControlParams,
    dt: f64,
) -> RobotUpdate {
    robot_update_with(own, cell, density, sensor, neighbors, params, dt)
}

/// [`robot_update`] for concrete sensor and neighborhood types: the same
/// code, compiled once per pair, so that a caller that knows its sensor model
/// (the simulator with the built-in quadratic one) gets the readings inlined
/// instead of two dynamic calls per neighbor. The result is the same to the
/// last bit as [`robot_update`]'s with the same model behind `dyn`.
pub(crate) fn robot_update_with<S, N>(
    own: &SensorContext,
    cell: CellRef<'_>,
    density: &dyn Density,
    sensor: &S,
    neighbors: &N,
    params: &ControlParams,
    dt: f64,
) -> RobotUpdate
where
    S: SensorModel + ?Sized,
    N: Neighborhood + ?Sized,
{
    if cell.is_empty() {
        return RobotUpdate::IDLE;
    }
    let p = own.position;
    let moments = density.moments(cell.vertices, p);
    let mass = moments.mass;
    if !(mass > 0.0 && mass.is_finite()) {
        return RobotUpdate::IDLE;
    }
    let centroid = moments.centroid(p);
    let p_dot = position_rate(params.k_p, params.max_speed, p, centroid);

    // Sum over neighbors of the reading differences, and the limiter's S_i.
    let (disagreement, stencil) = match params.law {
        // The heavy-ball law's rate is eq. (14)'s; its momentum is applied by
        // the integrator (`Simulator::advance`), which carries the flow.
        TrustLaw::Point | TrustLaw::HeavyBall => {
            let mut sum = 0.0;
            for e in cell.neighbors {
                let q = e.midpoint();
                sum += sensor.reading(own, q) - neighbors.reading(e.site, q);
            }
            (sum, cell.neighbors.len() as f64)
        }
        TrustLaw::Boundary => {
            let mut sum = 0.0;
            let mut total_length = 0.0;
            for e in cell.neighbors {
                let own_int = sensor.edge_integral(own, e.start, e.end);
                let their_int = neighbors.edge_integral(e.site, e.start, e.end);
                sum += own_int - their_int;
                total_length += e.length();
            }
            (sum, total_length)
        }
        TrustLaw::Resilient => {
            let diffs: Vec<f64> = cell
                .neighbors
                .iter()
                .map(|e| {
                    let q = e.midpoint();
                    sensor.reading(own, q) - neighbors.reading(e.site, q)
                })
                .collect();
            let kept = super::resilient::wmsr_sum(diffs, params.resilient_f);
            (kept.sum, kept.count as f64)
        }
        TrustLaw::Fixed | TrustLaw::Oracle => {
            return RobotUpdate {
                moments,
                centroid,
                p_dot,
                w_dot: 0.0,
                effective_mass: mass,
                limited: false,
            };
        }
    };

    let floor = if params.mass_floor {
        dt * sensor.consensus_gain() * params.k_w * stencil
    } else {
        0.0
    };
    let (effective_mass, limited) = if floor > mass {
        (floor, true)
    } else {
        (mass, false)
    };
    // Eq. (14): k_w / (2 M) sum_j (gamma_i(q_c) - gamma_j(q_c)); eq. (9) reduces
    // to the same form with the boundary integrals.
    let w_dot = params.k_w / (2.0 * effective_mass) * disagreement;
    RobotUpdate {
        moments,
        centroid,
        p_dot,
        w_dot,
        effective_mass,
        limited,
    }
}
