//! The run folder of a swarm run, from the states the robots published: the
//! same `summary.json`, `trajectory.csv` and `metrics.csv` as `trustcov run`,
//! computed with the core's functions, plus a `swarm` object in
//! `summary.json` with the counters.

use crate::protocol::RejectCounts;
use crate::robot::RobotStats;
use serde::Serialize;
use std::path::Path;
use trustcov::geometry::{power_diagram, PowerCell, PowerDiagram};
use trustcov::model::{cost_h, RobotUpdate};
use trustcov::simulation::output::{
    write_json, write_run_files, Marker, OutputError, PendingFolder,
};
use trustcov::simulation::records::{MetricsRow, Snapshot, Summary, SummaryMetrics, TrajectoryRow};
use trustcov::simulation::{Evaluation, RunOutput, Setup, SwarmState};

/// The swarm's state at one step, as collected from the robots' messages.
#[derive(Clone, Debug, PartialEq)]
pub struct Collected {
    /// Positions, weights, health, time and step (a robot that is gone keeps
    /// its last published values).
    pub state: SwarmState,
    /// Which robots were alive (published this step).
    pub alive: Vec<bool>,
}

/// Per-robot counters of a swarm run.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RobotReport {
    /// The robot's id.
    pub robot: usize,
    /// Its message checks.
    #[serde(flatten)]
    pub counts: RejectCounts,
    /// Its cell and message statistics.
    #[serde(flatten)]
    pub stats: RobotStats,
    /// True when the robot's process was killed and not running at the end
    /// (never restarted, or killed again after its last restart).
    pub crashed: bool,
    /// When `crashed`: the time of the last state its killed process
    /// published (from then on the robot has no cell); `null` otherwise.
    pub crashed_at: Option<f64>,
    /// How many times the robot's process was started again after a crash
    /// (its counters are those of its last process).
    pub restarts: usize,
    /// The steps at which it was absent (killed, not yet back), as
    /// half-open ranges `[from, to)`; its rows there are marked as a
    /// crashed robot's (empty cell, no centroid).
    pub absent: Vec<[u64; 2]>,
    /// Wall-clock seconds of the robot's stepping loop (0 in memory).
    pub seconds: f64,
}

/// The `swarm` object of `summary.json`.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct SwarmReport {
    /// `sync` or `async`.
    pub mode: String,
    /// `memory` or `zenoh`.
    pub transport: String,
    /// The team name.
    pub team: String,
    /// Robots hosted by each robot process (1: one process per robot; 0 in
    /// memory).
    pub robots_per_process: usize,
    /// Totals over the robots (and, for forgery tests, only honest receivers
    /// count: every counter is a receiver's).
    #[serde(flatten)]
    pub total: RejectCounts,
    /// Total uncertified cells over robots and steps.
    pub uncertified_cells: u64,
    /// Total stale neighbor states used.
    pub stale_states: u64,
    /// Total shared edges dropped for a missing reading.
    pub missing_readings: u64,
    /// Per robot.
    pub robots: Vec<RobotReport>,
}

impl SwarmReport {
    /// Sums the per-robot counters into the totals.
    pub fn total_up(&mut self) {
        self.total = RejectCounts::default();
        self.uncertified_cells = 0;
        self.stale_states = 0;
        self.missing_readings = 0;
        for r in &self.robots {
            self.total.add(&r.counts);
            self.uncertified_cells += r.stats.uncertified_cells;
            self.stale_states += r.stats.stale_states;
            self.missing_readings += r.stats.missing_readings;
        }
    }
}

/// Evaluates the controller at a collected state over the robots that are
/// alive: the others get an empty cell and an idle update.
pub fn evaluate_alive(setup: &Setup, c: &Collected) -> Evaluation {
    let sim = &setup.simulator;
    if c.alive.iter().all(|&a| a) {
        return sim.evaluate(&c.state);
    }
    let ids: Vec<usize> = (0..c.state.len()).filter(|&i| c.alive[i]).collect();
    let sub = SwarmState {
        t: c.state.t,
        step: c.state.step,
        positions: ids.iter().map(|&i| c.state.positions[i]).collect(),
        weights: ids.iter().map(|&i| c.state.weights[i]).collect(),
        health: ids.iter().map(|&i| c.state.health[i]).collect(),
        flow: None,
    };
    let e = sim.evaluate(&sub);
    let n = c.state.len();
    let mut cells = vec![PowerCell::default(); n];
    let mut updates = vec![RobotUpdate::IDLE; n];
    for (k, &i) in ids.iter().enumerate() {
        let mut cell = e.diagram.cell(k).to_cell();
        cell.site = i;
        for edge in &mut cell.neighbors {
            edge.site = ids[edge.site];
        }
        cells[i] = cell;
        updates[i] = e.updates[k];
    }
    Evaluation {
        // The cells of a computed diagram, relabelled: their edges still
        // run between consecutive vertices, as `from_cells` requires.
        diagram: PowerDiagram::from_cells(cells)
            .expect("a computed cell's edges run between consecutive vertices"),
        updates,
    }
}

/// `max(w - h) - min(w - h)` over the alive robots.
pub fn spread_alive(c: &Collected) -> f64 {
    let xs: Vec<f64> = (0..c.state.len())
        .filter(|&i| c.alive[i])
        .map(|i| c.state.weights[i] - c.state.health[i])
        .collect();
    if xs.is_empty() {
        return 0.0;
    }
    xs.iter().copied().fold(f64::MIN, f64::max) - xs.iter().copied().fold(f64::MAX, f64::min)
}

/// The three records of a run from the states of every step (`steps[k]` at
/// step k, starting at 0), with the same formulas and recording rule as
/// `trustcov::simulation::run`.
pub fn run_output(setup: &Setup, steps: &[Collected]) -> RunOutput {
    let sim = &setup.simulator;
    let env = &sim.environment;
    let density = sim.density.as_ref();
    let mut trajectory = Vec::new();
    let mut metrics = Vec::new();
    let mut max_increase = 0.0f64;
    let mut w_prev = None;
    let mut empty_steps = 0;
    let mut first = None;
    let mut last = None;
    let positions_alive = |c: &Collected| -> Vec<trustcov::Vec2> {
        (0..c.state.len())
            .filter(|&i| c.alive[i])
            .map(|i| c.state.positions[i])
            .collect()
    };
    for (k, c) in steps.iter().enumerate() {
        let e = evaluate_alive(setup, c);
        let w = e.cost_w(&c.state.weights);
        if let Some(p) = w_prev {
            max_increase = max_increase.max(w - p);
        }
        w_prev = Some(w);
        let empty = (0..c.state.len())
            .filter(|&i| c.alive[i] && e.updates[i].centroid.is_none())
            .count();
        if empty > 0 {
            empty_steps += 1;
        }
        let is_last = k + 1 == steps.len();
        if k == 0 || is_last || k as u64 % setup.record_stride == 0 {
            let s = &c.state;
            for (i, p) in s.positions.iter().enumerate() {
                let u = &e.updates[i];
                trajectory.push(TrajectoryRow {
                    t: trustcov::io::round_time(s.t),
                    step: s.step,
                    robot: i,
                    x: p.x,
                    y: p.y,
                    w: s.weights[i],
                    h: s.health[i],
                    mass: u.moments.mass,
                    cx: u.centroid.map(|c| c.x),
                    cy: u.centroid.map(|c| c.y),
                });
            }
            metrics.push(MetricsRow {
                t: trustcov::io::round_time(s.t),
                step: s.step,
                cost_W: w,
                cost_H: cost_h(&positions_alive(c), env, density),
                sensing_cost: e.sensing_cost(&s.health),
                w_minus_h_spread: spread_alive(c),
                max_centroid_distance: e.max_centroid_distance(&s.positions),
                empty_cells: empty,
            });
        }
        if k == 0 {
            first = Some((Snapshot::of(&c.state, &e), w));
        }
        if is_last {
            last = Some((c, e, w));
        }
    }
    let (initial, cost_w_initial) = first.unwrap_or_else(|| {
        let c = Collected {
            state: setup.initial.clone(),
            alive: vec![true; setup.initial.len()],
        };
        let e = evaluate_alive(setup, &c);
        (Snapshot::of(&c.state, &e), e.cost_w(&c.state.weights))
    });
    let (final_state, metrics_final) = match &last {
        Some((c, e, w)) => {
            let tol = setup.scenario.integration.tolerance;
            let converged = e.max_centroid_distance(&c.state.positions) <= tol
                && (!sim.control.law.is_adaptive() || spread_alive(c) <= tol);
            (
                Snapshot::of(&c.state, e),
                SummaryMetrics {
                    cost_W_initial: cost_w_initial,
                    cost_W_final: *w,
                    cost_W_max_increase: max_increase,
                    cost_H_final: cost_h(&positions_alive(c), env, density),
                    sensing_cost_final: e.sensing_cost(&c.state.health),
                    w_minus_h_spread_final: spread_alive(c),
                    max_centroid_distance_final: e.max_centroid_distance(&c.state.positions),
                    empty_cell_steps: empty_steps,
                    converged,
                },
            )
        }
        None => unreachable_metrics(initial.clone(), cost_w_initial),
    };
    let summary = Summary {
        scenario: setup.scenario.name.clone(),
        n: setup.initial.len(),
        law: sim.control.law,
        dt: sim.dt,
        t_end: setup.scenario.integration.t_end,
        steps: last.as_ref().map(|(c, _, _)| c.state.step).unwrap_or(0),
        initial,
        final_state,
        metrics: metrics_final,
        environment: env.vertices().iter().map(|v| v.to_array()).collect(),
        scenario_toml: setup.scenario.to_toml(),
        trustcov_version: trustcov::simulation::records::TRUSTCOV_VERSION.to_string(),
        command: std::env::args()
            .map(|a| a.to_string())
            .collect::<Vec<_>>()
            .join(" "),
        files: Default::default(),
    };
    RunOutput {
        summary,
        trajectory,
        metrics,
    }
}

/// Metrics of a run that recorded nothing (only the initial state).
fn unreachable_metrics(s: Snapshot, w: f64) -> (Snapshot, SummaryMetrics) {
    (
        s,
        SummaryMetrics {
            cost_W_initial: w,
            cost_W_final: w,
            cost_W_max_increase: 0.0,
            cost_H_final: 0.0,
            sensing_cost_final: 0.0,
            w_minus_h_spread_final: 0.0,
            max_centroid_distance_final: 0.0,
            empty_cell_steps: 0,
            converged: false,
        },
    )
}

/// Writes the run folder `dest` atomically: the core's three records, with
/// the `swarm` object added to `summary.json`.
pub fn write_run_folder(
    dest: &Path,
    out: &RunOutput,
    report: &SwarmReport,
) -> Result<(), OutputError> {
    // The same rules as `trustcov run --out`: built in a temporary folder and
    // moved into place; a folder with files trustcov did not write, or another
    // scenario's outputs, is refused.
    let owner = Marker {
        scenario: out.summary.scenario.clone(),
        source: format!("swarm:{}", out.summary.scenario),
        kind: "run".into(),
    };
    let pending = PendingFolder::begin(dest, &owner, false)?;
    let dir = pending.path().to_path_buf();
    write_run_files(&dir, out)?;
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path).map_err(|e| OutputError::new(&path, e))?;
    let mut summary: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| OutputError::new(&path, e))?;
    let swarm = serde_json::to_value(report).map_err(|e| OutputError::new(&path, e))?;
    if let Some(obj) = summary.as_object_mut() {
        obj.insert("swarm".into(), swarm);
    }
    write_json(&path, &summary)?;
    pending.commit()
}

/// The diagram of the alive robots at a collected state (for area checks).
pub fn alive_diagram(setup: &Setup, c: &Collected) -> PowerDiagram {
    let sites: Vec<_> = (0..c.state.len())
        .filter(|&i| c.alive[i])
        .map(|i| trustcov::geometry::Site::new(c.state.positions[i], c.state.weights[i]))
        .collect();
    power_diagram(&sites, &setup.simulator.environment)
}
