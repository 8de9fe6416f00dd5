//! One robot's step, from what it has heard: its cell (eq. 1) from the
//! received states, certified; its readings for each neighbor; its update
//! (eqs. 8 and 9/14) with the neighbors' readings; the Euler step.
//!
//! The same code runs in every mode and over every transport; the callers
//! decide when a round is over (sync) or when the clock ticks (async).

use crate::config::SwarmScenario;
use crate::protocol::{Body, Envelope, Sealer, Verifier};
use crate::transport::Transport;
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use trustcov::geometry::project_into;
use trustcov::geometry::{certified_power_cell, PowerCell, Site};
use trustcov::model::{robot_update, Neighborhood, RobotUpdate, SensorContext, TrustLaw};
use trustcov::Vec2;

/// The last state heard from a robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeardState {
    /// Its step.
    pub step: u64,
    /// Its time.
    pub t: f64,
    /// Its position.
    pub position: Vec2,
    /// Its weight.
    pub weight: f64,
}

/// What happened to a robot over a run (written to `summary.json`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RobotStats {
    /// Steps whose cell was not certified exact (some unheard robot could cut
    /// it, or a neighbor's state for this step was missing and an older one
    /// was used).
    pub uncertified_cells: u64,
    /// The largest radius a certificate needed.
    pub max_required_radius: f64,
    /// Neighbor states missing for their step (an older state was used).
    pub stale_states: u64,
    /// Shared edges dropped for a step because the neighbor's reading did not
    /// arrive.
    pub missing_readings: u64,
    /// Steps taken.
    pub steps: u64,
    /// The area of the robot's last cell.
    pub cell_area: f64,
}

/// One robot: its own state, what it has heard, its keys.
#[derive(Debug)]
pub struct Robot {
    /// Robot id i (0-based).
    pub id: usize,
    scenario: Arc<SwarmScenario>,
    /// Position p_i.
    pub position: Vec2,
    /// Weight w_i.
    pub weight: f64,
    health: f64,
    /// Time t.
    pub t: f64,
    /// Step k.
    pub step: u64,
    sealer: Sealer,
    /// The signature and replay checks, with their counters.
    pub verifier: Verifier,
    /// The last few states heard from each robot, by step (own slot unused).
    pub heard: Vec<Vec<HeardState>>,
    /// Robots declared gone (silent past the timeout, or liveliness lost).
    pub gone: Vec<bool>,
    /// Robots that came back after being gone and whose state of a step at
    /// or before this robot's has not been heard yet: in sync mode they are
    /// not used (nor waited for readings) until then, so a robot rejoining
    /// at step k+1 does not enter the cells of step k.
    joining: Vec<bool>,
    readings: Vec<Option<(u64, Option<Reading>)>>,
    /// The last step at which this robot sent robot j a reading (not `None`).
    last_sent: Vec<Option<u64>>,
    cell: PowerCell,
    /// The counters.
    pub stats: RobotStats,
    /// The last update (moments, centroid).
    pub last_update: RobotUpdate,
    /// Whether the last cell built was certified exact.
    pub last_certified: bool,
}

/// How many past states of each robot are kept (and for how many steps a
/// robot that got a reading still gets a `None` once it is no neighbor).
const HISTORY: usize = 8;

/// How close (relative to the diameter of Q) a power line must pass to a
/// cell for its robot to get a `None` reading: far above the clipping
/// tolerance (1e-12), so that any edge another robot can see numerically is
/// announced.
pub const NEAR_EDGE: f64 = 1e-6;

/// True when the power line of `me` and `other` passes within `near` of
/// `cell` (or the cell is empty, when the line is not tested): `other` may
/// see an edge with `me` that `me` does not.
fn nearly_neighbors(cell: &PowerCell, me: Site, other: Site, near: f64) -> bool {
    if cell.is_empty() {
        return true;
    }
    let d = me.position.distance(other.position);
    if d == 0.0 {
        return true;
    }
    // Signed distance of a vertex to the power line, positive on `other`'s side.
    cell.vertices
        .iter()
        .map(|&v| (me.power_distance(v) - other.power_distance(v)) / (2.0 * d))
        .fold(f64::NEG_INFINITY, f64::max)
        >= -near
}

/// A neighbor's reading and the shared edge as the neighbor computed it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Reading {
    value: f64,
    start: Vec2,
    end: Vec2,
}

/// The neighbors' readings, moved to this robot's points: `robot_update`
/// compares `gamma_i(q)` with `reading(j, q)`, and this returns
/// `gamma_j(q_j) + gamma_i(q) - gamma_i(q_j)`, so the comparison is
/// `gamma_i(q_j) - gamma_j(q_j)`: both readings at the neighbor's point
/// `q_j`. In sync mode `q_j = q` up to round-off; in async mode or with
/// stale states the two robots' edges differ, and comparing readings taken
/// at different points would bias the consensus (with the quadratic sensor
/// the difference grows with the squared distance between the points).
struct HeardReadings<'a> {
    values: &'a [Option<(u64, Option<Reading>)>],
    own: &'a SensorContext,
    sensor: &'a dyn trustcov::model::SensorModel,
}

impl HeardReadings<'_> {
    fn get(&self, j: usize) -> Option<Reading> {
        self.values[j].and_then(|(_, v)| v)
    }
}

impl Neighborhood for HeardReadings<'_> {
    fn reading(&self, j: usize, q: Vec2) -> f64 {
        let Some(r) = self.get(j) else {
            return f64::NAN;
        };
        let qj = r.start.lerp(r.end, 0.5);
        if qj == q {
            return r.value;
        }
        r.value + self.sensor.reading(self.own, q) - self.sensor.reading(self.own, qj)
    }
    fn edge_integral(&self, j: usize, a: Vec2, b: Vec2) -> f64 {
        let Some(r) = self.get(j) else {
            return f64::NAN;
        };
        r.value + self.sensor.edge_integral(self.own, a, b)
            - self.sensor.edge_integral(self.own, r.start, r.end)
    }
}

impl Robot {
    /// Robot `id` at its initial state, signing with `sealer`, checking with
    /// `verifier`.
    pub fn new(
        id: usize,
        scenario: Arc<SwarmScenario>,
        sealer: Sealer,
        verifier: Verifier,
    ) -> Self {
        let s = &scenario.setup.initial;
        let n = s.len();
        Robot {
            id,
            position: s.positions[id],
            weight: s.weights[id],
            health: s.health[id],
            t: s.t,
            step: s.step,
            scenario,
            sealer,
            verifier,
            heard: vec![Vec::new(); n],
            gone: vec![false; n],
            joining: vec![false; n],
            readings: vec![None; n],
            last_sent: vec![None; n],
            cell: PowerCell::default(),
            stats: RobotStats::default(),
            last_update: RobotUpdate::IDLE,
            last_certified: false,
        }
    }

    /// Resumes a restarted robot from its last published state: `position`
    /// and `weight` (where it physically stopped), at `step` (the team's
    /// current step; the time follows from it).
    pub fn resume(&mut self, position: Vec2, weight: f64, step: u64) {
        let total = self.scenario.setup.steps;
        let step = step.min(total);
        self.position = position;
        self.weight = weight;
        self.step = step;
        self.t = self.step_time(step);
    }

    /// The time of step k: the simulator's schedule ([`Setup::time_of_step`]).
    ///
    /// [`Setup::time_of_step`]: trustcov::simulation::Setup::time_of_step
    fn step_time(&self, k: u64) -> f64 {
        self.scenario.setup.time_of_step(k)
    }

    /// Robot `j` is back (its liveliness token reappeared after it was gone):
    /// forget what was heard from its previous life and take it as a
    /// candidate again once it publishes.
    pub fn rejoin(&mut self, j: usize) {
        self.gone[j] = false;
        self.joining[j] = true;
        self.heard[j].clear();
        self.readings[j] = None;
        self.last_sent[j] = None;
    }

    /// The newest step heard from any other robot.
    pub fn newest_heard_step(&self) -> Option<u64> {
        self.heard
            .iter()
            .filter_map(|h| h.last().map(|s| s.step))
            .max()
    }

    /// True once every step of the scenario is taken.
    pub fn finished(&self) -> bool {
        self.step >= self.scenario.setup.steps
    }

    /// The signed state message of the current step.
    pub fn state_message(&mut self) -> Vec<u8> {
        self.sealer.seal(Body::State {
            step: self.step,
            t: self.t,
            position: self.position.to_array(),
            weight: self.weight,
        })
    }

    /// Checks and stores one received message; returns the sender when it
    /// was accepted.
    pub fn receive(&mut self, bytes: &[u8]) -> Option<usize> {
        let e = self.verifier.check(bytes).ok()?;
        self.accept(e)
    }

    /// Checks a batch of received messages (signatures verified together,
    /// see [`Verifier::check_batch`]) and stores the accepted ones in order.
    pub fn receive_batch(&mut self, batch: &[Vec<u8>]) {
        for e in self.verifier.check_batch(batch).into_iter().flatten() {
            self.accept(e);
        }
    }

    /// Stores a verified message; returns the sender when it was used.
    fn accept(&mut self, e: Envelope) -> Option<usize> {
        let j = e.sender as usize;
        if j == self.id {
            return None;
        }
        match e.body {
            Body::State {
                step,
                t,
                position,
                weight,
            } => {
                let p = Vec2::new(position[0], position[1]);
                if !(p.is_finite() && weight.is_finite() && t.is_finite()) {
                    return None;
                }
                let history = &mut self.heard[j];
                if !history.iter().any(|h| h.step == step) {
                    history.push(HeardState {
                        step,
                        t,
                        position: p,
                        weight,
                    });
                    history.sort_by_key(|h| h.step);
                    if history.len() > HISTORY {
                        history.remove(0);
                    }
                }
            }
            Body::Readings { step, entries } => {
                let me = self.id as u32;
                let (_, value) = entries.into_iter().find(|(to, _)| *to == me)?;
                if value.is_some_and(|(v, e)| !v.is_finite() || e.iter().any(|x| !x.is_finite())) {
                    return None;
                }
                if self.readings[j].map_or(true, |(s, _)| step >= s) {
                    let value = value.map(|(value, e)| Reading {
                        value,
                        start: Vec2::new(e[0], e[1]),
                        end: Vec2::new(e[2], e[3]),
                    });
                    self.readings[j] = Some((step, value));
                }
            }
        }
        Some(j)
    }

    /// Receives everything the transport holds now, checking the
    /// signatures as one batch.
    pub fn drain(&mut self, transport: &mut dyn Transport) {
        let mut batch = Vec::new();
        while let Some(m) = transport.receive(None) {
            batch.push(m);
        }
        self.receive_batch(&batch);
    }

    /// The robots (not gone) whose state for the current step has not
    /// arrived.
    pub fn missing_states(&self) -> Vec<usize> {
        (0..self.heard.len())
            .filter(|&j| {
                j != self.id && !self.gone[j] && !self.heard[j].iter().any(|h| h.step >= self.step)
            })
            .collect()
    }

    /// The neighbors of the current cell whose reading for this step has not
    /// arrived.
    pub fn missing_readings(&self) -> Vec<usize> {
        self.cell
            .neighbors
            .iter()
            .map(|e| e.site)
            .filter(|&j| !self.gone[j] && self.readings[j].map_or(true, |(s, _)| s < self.step))
            .collect()
    }

    /// The cell built at the current step (before edges without readings
    /// are dropped).
    pub fn cell(&self) -> &PowerCell {
        &self.cell
    }

    fn context(&self) -> SensorContext {
        SensorContext {
            robot: self.id,
            position: self.position,
            health: self.health,
            time: self.t,
            step: self.step,
        }
    }

    /// The state of robot j to use at the current step: the one of this step
    /// if heard, else the latest older one (stale), else the oldest newer one
    /// (`latest`: simply the newest, as async mode does).
    fn state_for_step(&self, j: usize, latest: bool) -> Option<HeardState> {
        let h = &self.heard[j];
        if latest {
            return h.last().copied();
        }
        h.iter()
            .rev()
            .find(|s| s.step <= self.step)
            .or_else(|| h.first())
            .copied()
    }

    /// Builds the cell from the heard states within the communication range
    /// (of each robot not gone: its state of this step, or the latest with
    /// `latest`), certifies it, and returns the addressees and the one
    /// signed readings message to deliver to each of them: an entry with the
    /// reading on the shared edge for every neighbor of the cell, and `None`
    /// for every heard robot that is not a neighbor but nearly is (its power
    /// line passes within [`NEAR_EDGE`] times the diameter of Q of the cell;
    /// every robot whose cell is empty), or that got a reading in the last
    /// few steps. So a robot whose own view has an edge with this one that
    /// this one does not see learns it at once and drops the edge (the global
    /// diagram's rule for one-sided edges) instead of waiting for the round
    /// timeout, and robots far from each other exchange no readings at all.
    pub fn build_cell(&mut self, latest: bool) -> (Vec<u32>, Vec<u8>) {
        let range = self.scenario.comm_range();
        let mut stale = 0u64;
        let mut heard: Vec<(usize, Site)> = Vec::new();
        for j in (0..self.heard.len()).filter(|&j| j != self.id && !self.gone[j]) {
            let Some(h) = self.state_for_step(j, latest) else {
                continue;
            };
            if self.joining[j] {
                if !latest && h.step > self.step {
                    // It rejoins at a later step: not in this step's cells.
                    continue;
                }
                self.joining[j] = false;
            }
            if h.position.distance(self.position) <= range {
                if h.step != self.step && !latest {
                    stale += 1;
                }
                heard.push((j, Site::new(h.position, h.weight)));
            }
        }
        self.stats.stale_states += stale;
        let c = certified_power_cell(
            self.id,
            Site::new(self.position, self.weight),
            &heard,
            &self.scenario.setup.environment,
            range,
            self.scenario.w_max(),
        );
        self.last_certified = c.certified && stale == 0;
        if !self.last_certified {
            self.stats.uncertified_cells += 1;
        }
        self.stats.max_required_radius = self.stats.max_required_radius.max(c.required_radius);
        self.cell = c.cell;
        self.stats.cell_area = self.cell.area().max(0.0);
        let ctx = self.context();
        let sensor = self.scenario.setup.simulator.sensor.clone();
        let law = self.scenario.setup.simulator.control.law;
        let step = self.step;
        let me = Site::new(self.position, self.weight);
        let near = NEAR_EDGE * self.scenario.setup.environment.diameter();
        let mut entries = Vec::new();
        for &(j, other) in &heard {
            let value = self.cell.neighbors.iter().find(|e| e.site == j).map(|e| {
                let v = match law {
                    TrustLaw::Boundary => sensor.edge_integral(&ctx, e.start, e.end),
                    _ => sensor.reading(&ctx, e.midpoint()),
                };
                (v, [e.start.x, e.start.y, e.end.x, e.end.y])
            });
            let recent = self.last_sent[j].is_some_and(|s| s + HISTORY as u64 >= step);
            if value.is_some() {
                self.last_sent[j] = Some(step);
            } else if !(recent || nearly_neighbors(&self.cell, me, other, near)) {
                continue;
            }
            entries.push((j as u32, value));
        }
        let to: Vec<u32> = entries.iter().map(|e| e.0).collect();
        if to.is_empty() {
            return (to, Vec::new());
        }
        (to, self.sealer.seal(Body::Readings { step, entries }))
    }

    /// The update (eq. 8 and eq. 9/14) on the current cell, keeping the
    /// shared edges whose neighbor reported a reading (`fresh_only`: for this
    /// step), then one Euler step. An edge the neighbor did not see is
    /// dropped, as the global diagram drops one-sided edges.
    pub fn finish_step(&mut self, fresh_only: bool) {
        let step = self.step;
        let readings = &self.readings;
        let mut missing = 0u64;
        self.cell.neighbors.retain(|e| match readings[e.site] {
            Some((s, v)) if !fresh_only || s == step => v.is_some(),
            _ => {
                missing += 1;
                false
            }
        });
        self.stats.missing_readings += missing;
        let sim = &self.scenario.setup.simulator;
        let own = self.context();
        let u = robot_update(
            &own,
            self.cell.view(),
            sim.density.as_ref(),
            sim.sensor.as_ref(),
            &HeardReadings {
                values: &self.readings,
                own: &own,
                sensor: sim.sensor.as_ref(),
            },
            &sim.control,
            sim.dt,
        );
        self.last_update = u;
        let t_next = self.step_time(self.step + 1);
        let h = t_next - self.t;
        self.position = project_into(&sim.environment, self.position + u.p_dot * h);
        self.weight += u.w_dot * h;
        self.t = t_next;
        self.step += 1;
        self.stats.steps += 1;
    }
}
