//! The swarm state, one evaluation of every robot's controller over the power
//! diagram, and the time integrators.

use super::adversary::Adversaries;
use crate::density::Density;
use crate::geometry::{
    power_diagram, power_diagram_warm, project_into, CellRef, ConvexPolygon, PowerDiagram, Site,
    Vec2,
};
use crate::model::robot::robot_update_with;
use crate::model::{
    robot_update, ControlParams, Neighborhood, Quadratic, RobotUpdate, SensorContext, SensorModel,
    TrustLaw,
};
use crate::prefetch::{prefetch, prefetch_slice};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Below this many robots the per-robot updates run sequentially (the rayon
/// overhead would dominate); the results are identical either way.
const PARALLEL_THRESHOLD: usize = 64;

/// The integrator's per-robot arithmetic (the rates, the Euler update) is
/// split between threads in pieces of at least this many robots (smaller
/// swarms stay in one piece); each robot's result is the same either way.
const PARALLEL_STEP_MIN_ROBOTS: usize = 4096;

/// From this many robots on, a step's diagrams are warm-started from the
/// previous evaluation's ([`Simulator::evaluate_warm`]). The cells are the
/// same as cold ones, their vertices to round-off rather than bit for bit,
/// so below it (where the diagram is a small part of a step anyway) runs
/// keep exactly the numbers of the cold search: the paper's scenarios and
/// every run of up to a few thousand robots are unchanged to the last bit.
pub const WARM_START_MIN_ROBOTS: usize = 10_000;

/// How many cells ahead [`Simulator::updates`] starts loading a cell's
/// vertices and edges, and how many ahead its neighbors' positions and
/// health (from the edges loaded by then). These lie at unrelated addresses
/// (the robots' indices are in no spatial order), so without the hints every
/// robot waits for each of them in turn.
const CELL_LOOKAHEAD: usize = 16;
const NEIGHBOR_LOOKAHEAD: usize = 8;

/// The time integrator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Forward Euler, as in the paper (first order). With `k_p dt <= 1`, each
    /// step never increases W beyond round-off while the vanishing-cell limiter
    /// is inactive, for any density and any sensor model: W is at most the
    /// cost of the old partition at the new state, in which each robot is
    /// nearer its old centroid (`|p' - C| = (1 - k_p dt) |p - C|`), and the
    /// weight term changes by `-1/2 sum_i M_i dw_i = 0` because the trust
    /// laws are antisymmetric across each shared edge. `fixed` and `oracle`
    /// satisfy this trivially.
    #[default]
    Euler,
    /// Heun's method (explicit trapezoid, second order).
    Heun,
    /// The classical fourth-order Runge-Kutta method.
    Rk4,
}

impl Method {
    /// The method's name as written in files.
    pub fn name(self) -> &'static str {
        match self {
            Method::Euler => "euler",
            Method::Heun => "heun",
            Method::Rk4 => "rk4",
        }
    }
}

/// The state of the swarm: positions, trust weights, health, time.
#[derive(Clone, Debug, PartialEq)]
pub struct SwarmState {
    /// Time, seconds.
    pub t: f64,
    /// Step index.
    pub step: u64,
    /// Positions p_i.
    pub positions: Vec<Vec2>,
    /// Trust weights w_i.
    pub weights: Vec<f64>,
    /// Sensor health h_i: read by the sensor model and by the reports, never by
    /// the controller.
    pub health: Vec<f64>,
    /// `heavy-ball` only: each robot's flow `z_i = M_i dw_i` of the last step
    /// (`M_i` the cell's effective mass), the momentum it carries into the
    /// next. `None` before the first step (zero flow) and always for the
    /// other laws.
    pub flow: Option<Vec<f64>>,
}

impl SwarmState {
    /// Number of robots.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// True when there are no robots.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// The power-diagram sites `(p_i, w_i)`.
    pub fn sites(&self) -> Vec<Site> {
        self.positions
            .iter()
            .zip(&self.weights)
            .map(|(&p, &w)| Site::new(p, w))
            .collect()
    }

    /// The sensor context of robot i.
    #[inline]
    pub fn sensor_context(&self, i: usize) -> SensorContext {
        SensorContext {
            robot: i,
            position: self.positions[i],
            health: self.health[i],
            time: self.t,
            step: self.step,
        }
    }

    /// `max(w - h) - min(w - h)`.
    pub fn w_minus_h_spread(&self) -> f64 {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for (w, h) in self.weights.iter().zip(&self.health) {
            let x = w - h;
            lo = lo.min(x);
            hi = hi.max(x);
        }
        if self.is_empty() {
            0.0
        } else {
            hi - lo
        }
    }
}

/// The simulator's [`Neighborhood`]: neighbor j's readings come from its own
/// sensor model at its own position and health.
struct SwarmNeighborhood<'a> {
    state: &'a SwarmState,
    sensor: &'a dyn SensorModel,
    /// Liars' reports go through their adversary behavior.
    adversaries: &'a Adversaries,
}

impl Neighborhood for SwarmNeighborhood<'_> {
    fn reading(&self, j: usize, q: Vec2) -> f64 {
        let r = self.sensor.reading(&self.state.sensor_context(j), q);
        self.adversaries.report(j, self.state.t, r)
    }
    fn edge_integral(&self, j: usize, a: Vec2, b: Vec2) -> f64 {
        let r = self
            .sensor
            .edge_integral(&self.state.sensor_context(j), a, b);
        self.adversaries
            .report_integral(j, self.state.t, r, a.distance(b))
    }
}

/// The simulator's [`Neighborhood`] when the sensor model is the quadratic one
/// (eq. 7, [`SensorModel::as_quadratic`]) and nobody lies: neighbor j's
/// readings are the model's at j's position and health, as
/// [`SwarmNeighborhood`] gives them, computed inline (no dynamic call, no
/// adversary lookup per reading).
struct QuadraticNeighborhood<'a> {
    sensor: Quadratic,
    state: &'a SwarmState,
}

impl Neighborhood for QuadraticNeighborhood<'_> {
    #[inline]
    fn reading(&self, j: usize, q: Vec2) -> f64 {
        self.sensor.reading(&self.state.sensor_context(j), q)
    }
    #[inline]
    fn edge_integral(&self, j: usize, a: Vec2, b: Vec2) -> f64 {
        self.sensor
            .edge_integral(&self.state.sensor_context(j), a, b)
    }
}

/// How the neighbors' readings are taken in one evaluation: through the
/// built-in quadratic model inline, or through the scenario's model and the
/// adversaries' reports.
enum Hood<'a> {
    Quadratic(QuadraticNeighborhood<'a>),
    Generic(SwarmNeighborhood<'a>),
}

/// Starts loading the positions and health of the cell's neighbors, which
/// their readings will read.
#[inline]
fn prefetch_neighbors(state: &SwarmState, cell: CellRef<'_>) {
    for e in cell.neighbors {
        if let (Some(p), Some(h)) = (state.positions.get(e.site), state.health.get(e.site)) {
            prefetch(p);
            prefetch(h);
        }
    }
}

/// The controller evaluated at one state: the power diagram and every robot's
/// update.
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// The power diagram of the state's sites.
    pub diagram: PowerDiagram,
    /// Robot i's update, in index order.
    pub updates: Vec<RobotUpdate>,
}

impl Evaluation {
    /// Cost W (eq. 4) at this state.
    pub fn cost_w(&self, weights: &[f64]) -> f64 {
        crate::model::cost::cost_w_of(self.updates.iter().map(|u| &u.moments), weights)
    }

    /// The sensing cost S (the cost W with the true health for weights).
    pub fn sensing_cost(&self, health: &[f64]) -> f64 {
        self.cost_w(health)
    }

    /// Number of cells with no mass (no area, or phi zero on them): the
    /// robots without a centroid.
    pub fn massless_cell_count(&self) -> usize {
        self.updates.iter().filter(|u| u.centroid.is_none()).count()
    }

    /// `max_i |p_i - C_Wi|` over the non-empty cells (0 when all are empty).
    pub fn max_centroid_distance(&self, positions: &[Vec2]) -> f64 {
        self.updates
            .iter()
            .zip(positions)
            .filter_map(|(u, &p)| u.centroid.map(|c| c.distance(p)))
            .fold(0.0, f64::max)
    }

    /// Number of robots whose weight rate the vanishing-cell limiter changed.
    pub fn limited_count(&self) -> usize {
        self.updates.iter().filter(|u| u.limited).count()
    }
}

/// The adaptive-trust coverage simulator: environment, density, sensor model,
/// controller parameters and integrator.
#[derive(Clone, Debug)]
pub struct Simulator {
    /// The environment Q.
    pub environment: ConvexPolygon,
    /// The importance density phi.
    pub density: Arc<dyn Density>,
    /// The sensor model gamma (eq. 7 by default).
    pub sensor: Arc<dyn SensorModel>,
    /// Gains, law, speed limit, limiter switch.
    pub control: ControlParams,
    /// The time integrator.
    pub method: Method,
    /// The nominal time step; it also sizes the vanishing-cell limiter.
    pub dt: f64,
    /// Misbehaving robots (empty by default; [`crate::simulation::adversary`]).
    pub adversaries: Adversaries,
}

impl Simulator {
    /// Evaluates every robot's controller at `state`: the power diagram, then
    /// [`robot_update`] for each robot ([`updates`](Self::updates); the
    /// results do not depend on the number of threads).
    ///
    /// The updates are a second pass over the finished diagram. Computing
    /// each right after its cell, on the thread that computed it
    /// ([`power_diagram_with_cells`](crate::geometry::power_diagram_with_cells), the same numbers bit for bit), was
    /// measured slower at a million robots numbered along a Hilbert curve
    /// (1.03 s against 0.78 + 0.11 s for the warm-started step,
    /// docs/performance.md): the 96-byte updates then travel with the cells
    /// through the gather into robot order, where the second pass reads
    /// cells that sit in robot order already.
    pub fn evaluate(&self, state: &SwarmState) -> Evaluation {
        let diagram = power_diagram(&state.sites(), &self.environment);
        let updates = self.updates(state, &diagram);
        Evaluation { diagram, updates }
    }

    /// [`evaluate`](Self::evaluate) with the power diagram warm-started from
    /// `previous` (an evaluation of the same robots, typically one step
    /// earlier: [`power_diagram_warm`]) when there are at least
    /// [`WARM_START_MIN_ROBOTS`] robots; below that, exactly `evaluate`.
    /// The cells are the cold ones (vertices to round-off).
    pub fn evaluate_warm(&self, state: &SwarmState, previous: &Evaluation) -> Evaluation {
        if state.len() < WARM_START_MIN_ROBOTS {
            return self.evaluate(state);
        }
        let diagram = power_diagram_warm(&state.sites(), &self.environment, &previous.diagram);
        let updates = self.updates(state, &diagram);
        Evaluation { diagram, updates }
    }

    /// Every robot's update on a given diagram of the state's sites.
    pub fn updates(&self, state: &SwarmState, diagram: &PowerDiagram) -> Vec<RobotUpdate> {
        let hood = self.neighborhood(state);
        let one = |i: usize| {
            if let Some(c) = diagram.get(i + CELL_LOOKAHEAD) {
                prefetch_slice(c.vertices);
                c.neighbors.prefetch();
            }
            if let Some(c) = diagram.get(i + NEIGHBOR_LOOKAHEAD) {
                prefetch_neighbors(state, c);
            }
            self.robot_update(state, &hood, diagram.cell(i))
        };
        let n = state.len();
        let mut updates: Vec<RobotUpdate> = if n >= PARALLEL_THRESHOLD {
            (0..n).into_par_iter().map(one).collect()
        } else {
            (0..n).map(one).collect()
        };
        self.add_weight_grabs(state, &mut updates);
        updates
    }

    /// How robot i's neighbors report to it in this simulator: inline through
    /// the quadratic model when it is the sensor model and nobody lies.
    fn neighborhood<'a>(&'a self, state: &'a SwarmState) -> Hood<'a> {
        match self.sensor.as_quadratic() {
            Some(sensor) if self.adversaries.is_empty() => {
                Hood::Quadratic(QuadraticNeighborhood { sensor, state })
            }
            _ => Hood::Generic(SwarmNeighborhood {
                state,
                sensor: self.sensor.as_ref(),
                adversaries: &self.adversaries,
            }),
        }
    }

    /// [`robot_update`] of the robot owning `cell` (with the quadratic
    /// model's readings inlined when the neighborhood allows it: the same
    /// code, the same result).
    fn robot_update(&self, state: &SwarmState, hood: &Hood<'_>, cell: CellRef<'_>) -> RobotUpdate {
        let own = state.sensor_context(cell.site);
        let density = self.density.as_ref();
        let (control, dt) = (&self.control, self.dt);
        match hood {
            Hood::Quadratic(hood) => {
                robot_update_with(&own, cell, density, &hood.sensor, hood, control, dt)
            }
            Hood::Generic(hood) => {
                robot_update(&own, cell, density, hood.sensor, hood, control, dt)
            }
        }
    }

    /// Adds each weight-grabbing adversary's extra rate to its update.
    fn add_weight_grabs(&self, state: &SwarmState, updates: &mut [RobotUpdate]) {
        for a in &self.adversaries.0 {
            if let Some(u) = updates.get_mut(a.robot) {
                u.w_dot += self.adversaries.weight_grab(a.robot, state.t);
            }
        }
    }

    /// Advances `state` by one step of length `dt`, with `base` the evaluation
    /// at `state` (the first stage of every method); `state.t` grows by `dt`
    /// and `state.step` by one. With the `heavy-ball` law the Euler step
    /// carries the momentum ([`heavy_ball_step`]); the scenario refuses
    /// that law with Heun and RK4 (which would apply plain eq. 14 here). Positions that an
    /// intermediate or final stage would put outside Q (possible only with the
    /// higher-order methods or round-off) are projected back onto Q.
    pub fn advance(&self, state: &mut SwarmState, base: &Evaluation, dt: f64) {
        match self.method {
            Method::Euler if self.control.law == TrustLaw::HeavyBall => {
                heavy_ball_step(state, base, self.control.momentum, dt, &self.environment);
            }
            Method::Euler => {
                apply(state, &rates(base), dt, &self.environment);
            }
            Method::Heun => {
                let k1 = rates(base);
                let mut s2 = state.clone();
                apply(&mut s2, &k1, dt, &self.environment);
                s2.t = state.t + dt;
                let k2 = rates(&self.evaluate_warm(&s2, base));
                let k = combine(&[(&k1, 0.5), (&k2, 0.5)]);
                apply(state, &k, dt, &self.environment);
            }
            Method::Rk4 => {
                let k1 = rates(base);
                let stage = |k: &Rates, c: f64| {
                    let mut s = state.clone();
                    apply(&mut s, k, c * dt, &self.environment);
                    s.t = state.t + c * dt;
                    rates(&self.evaluate_warm(&s, base))
                };
                let k2 = stage(&k1, 0.5);
                let k3 = stage(&k2, 0.5);
                let k4 = stage(&k3, 1.0);
                let k = combine(&[
                    (&k1, 1.0 / 6.0),
                    (&k2, 2.0 / 6.0),
                    (&k3, 2.0 / 6.0),
                    (&k4, 1.0 / 6.0),
                ]);
                apply(state, &k, dt, &self.environment);
            }
        }
        state.step += 1;
        state.t += dt;
        // A drifting sensor's true health (the controller never reads it).
        for i in 0..state.len() {
            if let Some(hi) = self.sensor.health(i, state.t) {
                state.health[i] = hi;
            }
        }
    }
}

/// The rates `(p_dot, w_dot)` of every robot.
type Rates = Vec<(Vec2, f64)>;

fn rates(e: &Evaluation) -> Rates {
    e.updates
        .par_iter()
        .with_min_len(PARALLEL_STEP_MIN_ROBOTS)
        .map(|u| (u.p_dot, u.w_dot))
        .collect()
}

fn combine(parts: &[(&Rates, f64)]) -> Rates {
    let n = parts[0].0.len();
    (0..n)
        .map(|i| {
            let mut v = Vec2::ZERO;
            let mut w = 0.0;
            for (k, c) in parts {
                v += k[i].0 * *c;
                w += k[i].1 * c;
            }
            (v, w)
        })
        .collect()
}

/// One Euler step of the `heavy-ball` law: positions as in eq. (8), and each
/// robot's weight moved by its flow `z_i = M_i dw_i`,
///
/// `dw_i = dt w_dot_i + beta z_i,prev / M_i`, i.e. `z_i = beta z_i,prev + dt M_i w_dot_i`,
///
/// with `M_i` the effective mass of eq. (14)'s `1 / M_i` factor at this
/// step. Since `dt M_i w_dot_i = dt k_w / 2 sum_j (gamma_i - gamma_j)` is
/// antisymmetric across each shared edge, `sum_i z_i = 0` on every step by
/// induction (while no adversary adds to a rate), and so does
/// `sum_i M_i dw_i`: W, concave in w, does not increase through the weights.
/// A robot with an empty cell keeps its weight and drops its flow. With
/// `beta = 0`, `dw_i = dt w_dot_i + 0`: the point law's step, bit for bit.
pub fn heavy_ball_step(
    state: &mut SwarmState,
    base: &Evaluation,
    beta: f64,
    dt: f64,
    env: &ConvexPolygon,
) {
    let n = state.len();
    let previous = state.flow.take().unwrap_or_else(|| vec![0.0; n]);
    let mut flow = vec![0.0; n];
    for (i, u) in base.updates.iter().enumerate() {
        let p = state.positions[i] + u.p_dot * dt;
        state.positions[i] = project_into(env, p);
        let m = u.effective_mass;
        if m > 0.0 {
            let dw = u.w_dot * dt + beta * previous[i] / m;
            state.weights[i] += dw;
            flow[i] = m * dw;
        }
    }
    state.flow = Some(flow);
}

fn apply(state: &mut SwarmState, k: &Rates, dt: f64, env: &ConvexPolygon) {
    state
        .positions
        .par_iter_mut()
        .zip(state.weights.par_iter_mut())
        .zip(k.par_iter())
        .with_min_len(PARALLEL_STEP_MIN_ROBOTS)
        .for_each(|((p, w), &(v, wd))| {
            *p = project_into(env, *p + v * dt);
            *w += wd * dt;
        });
}
