//! The records a run writes to its output folder, and reads back for plotting:
//! `summary.json`, `trajectory.csv` (a row per robot per recorded step) and
//! `metrics.csv` (a row per recorded step).
//!
//! Field names are part of the file formats: add fields, never rename them.

use crate::io::FileDigest;
use crate::model::TrustLaw;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The version of trustcov that writes the records (`trustcov_version` in
/// `summary.json` and `compare.json`).
pub const TRUSTCOV_VERSION: &str = env!("CARGO_PKG_VERSION");

/// The data files of a run folder whose digests `summary.json` records.
pub const RUN_DATA_FILES: [&str; 2] = ["trajectory.csv", "metrics.csv"];

/// Up to this many robots `summary.json` holds every robot's initial and
/// final state (the `initial` and `final` arrays). Beyond, it holds their
/// times only, the final state of every robot goes to [`FINAL_STATE_FILE`]
/// (`final.robots_file` names it) and the initial state is not written (the
/// scenario in `scenario_toml` reproduces it; `trajectory.csv` holds the
/// recorded robots at t = 0): `summary.json` stays a few kilobytes at any n.
pub const SUMMARY_MAX_ROBOTS: usize = 10_000;

/// The file holding every robot's final state in runs of more than
/// [`SUMMARY_MAX_ROBOTS`] robots: a [`FinalStateRow`] per robot, in index
/// order.
pub const FINAL_STATE_FILE: &str = "final_state.csv";

/// The state of the swarm at one instant, as written in `summary.json`.
///
/// The per-robot arrays are all empty in a `summary.json` of more than
/// [`SUMMARY_MAX_ROBOTS`] robots (and then left out of the file).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// Time, seconds.
    pub t: f64,
    /// Positions `[[x, y], ...]`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub p: Vec<[f64; 2]>,
    /// Trust weights.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub w: Vec<f64>,
    /// Sensor health values.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub h: Vec<f64>,
    /// `w - h` per robot.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub w_minus_h: Vec<f64>,
    /// Mass `M_Wi` of each power cell.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub mass: Vec<f64>,
    /// Area of each power cell.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub area: Vec<f64>,
    /// Centroid `C_Wi` of each power cell, `null` when the cell is empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub centroid: Vec<Option<[f64; 2]>>,
    /// The file of the run folder holding the per-robot arrays when
    /// `summary.json` does not ([`FINAL_STATE_FILE`] for the final state of
    /// runs of more than [`SUMMARY_MAX_ROBOTS`] robots); absent otherwise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robots_file: Option<String>,
}

/// One row of [`FINAL_STATE_FILE`]: one robot's final state, the per-robot
/// values of the `final` object of a small run's `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FinalStateRow {
    /// Robot index (0-based); the rows are in index order.
    pub robot: usize,
    /// Position x.
    pub x: f64,
    /// Position y.
    pub y: f64,
    /// Trust weight.
    pub w: f64,
    /// Sensor health.
    pub h: f64,
    /// `w - h`.
    pub w_minus_h: f64,
    /// Mass `M_Wi` of the robot's power cell.
    pub mass: f64,
    /// Area of the robot's power cell.
    pub area: f64,
    /// Centroid x (empty field when the cell is empty).
    pub cx: Option<f64>,
    /// Centroid y (empty field when the cell is empty).
    pub cy: Option<f64>,
}

impl Snapshot {
    /// The snapshot of `state` with the cells, masses and centroids of its
    /// evaluation `e` (the `initial` and `final` objects of `summary.json`).
    pub fn of(state: &super::SwarmState, e: &super::Evaluation) -> Snapshot {
        Snapshot {
            t: state.t,
            p: state.positions.iter().map(|p| p.to_array()).collect(),
            w: state.weights.clone(),
            h: state.health.clone(),
            w_minus_h: state
                .weights
                .iter()
                .zip(&state.health)
                .map(|(w, h)| w - h)
                .collect(),
            mass: e.updates.iter().map(|u| u.moments.mass).collect(),
            area: e.diagram.cells().map(|c| c.area().max(0.0)).collect(),
            centroid: e
                .updates
                .iter()
                .map(|u| u.centroid.map(|c| c.to_array()))
                .collect(),
            robots_file: None,
        }
    }

    /// Whether the snapshot holds no per-robot array (as read from a large
    /// run's `summary.json`).
    pub fn has_no_robots(&self) -> bool {
        self.p.is_empty()
            && self.w.is_empty()
            && self.h.is_empty()
            && self.w_minus_h.is_empty()
            && self.mass.is_empty()
            && self.area.is_empty()
            && self.centroid.is_empty()
    }

    /// Moves the per-robot arrays out into a snapshot of their own (same
    /// time), leaving `self` with its time and `robots_file` only; see
    /// [`Snapshot::restore_robots`].
    pub fn take_robots(&mut self) -> Snapshot {
        Snapshot {
            t: self.t,
            p: std::mem::take(&mut self.p),
            w: std::mem::take(&mut self.w),
            h: std::mem::take(&mut self.h),
            w_minus_h: std::mem::take(&mut self.w_minus_h),
            mass: std::mem::take(&mut self.mass),
            area: std::mem::take(&mut self.area),
            centroid: std::mem::take(&mut self.centroid),
            robots_file: None,
        }
    }

    /// Puts back the arrays [`Snapshot::take_robots`] moved out.
    pub fn restore_robots(&mut self, robots: Snapshot) {
        self.p = robots.p;
        self.w = robots.w;
        self.h = robots.h;
        self.w_minus_h = robots.w_minus_h;
        self.mass = robots.mass;
        self.area = robots.area;
        self.centroid = robots.centroid;
    }

    /// Robot `i`'s row of [`FINAL_STATE_FILE`] (the arrays must hold it).
    pub fn row(&self, i: usize) -> FinalStateRow {
        let [x, y] = self.p[i];
        let c = self.centroid[i];
        FinalStateRow {
            robot: i,
            x,
            y,
            w: self.w[i],
            h: self.h[i],
            w_minus_h: self.w_minus_h[i],
            mass: self.mass[i],
            area: self.area[i],
            cx: c.map(|c| c[0]),
            cy: c.map(|c| c[1]),
        }
    }

    /// Appends a row of [`FINAL_STATE_FILE`] to the arrays (rows in index
    /// order rebuild the snapshot a large run's `summary.json` leaves out).
    pub fn push_row(&mut self, r: &FinalStateRow) {
        self.p.push([r.x, r.y]);
        self.w.push(r.w);
        self.h.push(r.h);
        self.w_minus_h.push(r.w_minus_h);
        self.mass.push(r.mass);
        self.area.push(r.area);
        self.centroid.push(match (r.cx, r.cy) {
            (Some(x), Some(y)) => Some([x, y]),
            _ => None,
        });
    }
}

/// The end-of-run figures written under `metrics` in `summary.json`.
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SummaryMetrics {
    /// Cost W (eq. 4) at t = 0.
    pub cost_W_initial: f64,
    /// Cost W (eq. 4) at the end.
    pub cost_W_final: f64,
    /// The largest single-step increase of W over the run (0 when W never
    /// increased).
    pub cost_W_max_increase: f64,
    /// Cost H (eq. 2, ordinary Voronoi cells) at the end.
    pub cost_H_final: f64,
    /// Sensing cost `S = sum_i int_{W_i} 1/2 (|q - p_i|^2 - h_i) phi dq` at the end.
    pub sensing_cost_final: f64,
    /// `max(w - h) - min(w - h)` at the end.
    pub w_minus_h_spread_final: f64,
    /// `max_i |p_i - C_Wi|` over the non-empty cells at the end.
    pub max_centroid_distance_final: f64,
    /// Number of steps at which at least one cell was empty.
    pub empty_cell_steps: u64,
    /// Whether the run met its convergence tolerance at the end.
    pub converged: bool,
}

impl SummaryMetrics {
    /// What `converged` means for a run of `law`, in words: the adaptive laws
    /// converge when the robots sit at their centroids and `w - h` agrees;
    /// `fixed` and `oracle` never adapt the weights, so only the positions
    /// can converge, and their `w - h` spread is whatever the weights were
    /// given (the fixed law's never reaches a consensus).
    pub fn convergence_text(&self, law: TrustLaw) -> String {
        let positions = format!("max |p - C| = {:.2e}", self.max_centroid_distance_final);
        let weights = match law {
            TrustLaw::Fixed => Some("weights fixed: w - h never reaches a consensus"),
            TrustLaw::Oracle => {
                Some("weights set from the true health: w - h equal by construction")
            }
            _ => None,
        };
        match (weights, self.converged) {
            (None, true) => "yes".into(),
            (None, false) => format!(
                "no ({positions}, w - h spread = {:.2e})",
                self.w_minus_h_spread_final
            ),
            (Some(w), true) => format!("positions yes; {w}"),
            (Some(w), false) => format!("positions no ({positions}); {w}"),
        }
    }
}

/// The whole of `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Number of robots.
    pub n: usize,
    /// Trust law (written as its name: `point`, `boundary`, `fixed`, `oracle`).
    pub law: TrustLaw,
    /// Time step, seconds.
    pub dt: f64,
    /// End time, seconds.
    pub t_end: f64,
    /// Number of steps taken.
    pub steps: u64,
    /// The state at t = 0.
    pub initial: Snapshot,
    /// The state at the end.
    #[serde(rename = "final")]
    pub final_state: Snapshot,
    /// End-of-run metrics.
    pub metrics: SummaryMetrics,
    /// The environment Q's vertices, counter-clockwise.
    pub environment: Vec<[f64; 2]>,
    /// The complete scenario that was run, as a TOML document, so that any
    /// output folder can be re-run and re-plotted on its own.
    pub scenario_toml: String,
    /// The trustcov version that wrote the run (empty in folders written
    /// before it was recorded).
    #[serde(default)]
    pub trustcov_version: String,
    /// The command line that produced the run, as typed (arguments quoted
    /// where the shell needs it); empty when not run from the command line.
    #[serde(default)]
    pub command: String,
    /// Byte length and hash of each data file ([`RUN_DATA_FILES`], and
    /// [`FINAL_STATE_FILE`] in runs of more than [`SUMMARY_MAX_ROBOTS`]
    /// robots) as the run wrote it, so that files of different runs are not mixed up.
    /// Empty in folders written before it was recorded (nothing is checked).
    #[serde(default)]
    pub files: BTreeMap<String, FileDigest>,
}

/// One row of `trajectory.csv`: one robot at one recorded step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryRow {
    /// Time, seconds (`step * dt` rounded to 12 significant digits).
    pub t: f64,
    /// Robot index (0-based).
    pub robot: usize,
    /// Position x.
    pub x: f64,
    /// Position y.
    pub y: f64,
    /// Trust weight.
    pub w: f64,
    /// Sensor health.
    pub h: f64,
    /// Mass of the robot's power cell.
    pub mass: f64,
    /// Centroid x (empty field when the cell is empty).
    pub cx: Option<f64>,
    /// Centroid y (empty field when the cell is empty).
    pub cy: Option<f64>,
    /// Step index (0 at t = 0); the last column, so that the earlier columns
    /// keep their places. Absent in files written before it was added.
    #[serde(default)]
    pub step: u64,
}

/// One row of `metrics.csv`: the swarm at one recorded step.
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MetricsRow {
    /// Time, seconds (`step * dt` rounded to 12 significant digits).
    pub t: f64,
    /// Step index.
    pub step: u64,
    /// Cost W (eq. 4).
    pub cost_W: f64,
    /// Cost H (eq. 2) on the ordinary Voronoi cells.
    pub cost_H: f64,
    /// Sensing cost S with the robots' true health.
    pub sensing_cost: f64,
    /// `max(w - h) - min(w - h)`.
    pub w_minus_h_spread: f64,
    /// `max_i |p_i - C_Wi|`.
    pub max_centroid_distance: f64,
    /// Number of empty cells.
    pub empty_cells: usize,
}

/// One law's line of `compare.json`.
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CompareEntry {
    /// Trust law name.
    pub law: String,
    /// The run's subfolder, relative to the compare folder.
    pub dir: String,
    /// Final sensing cost S.
    pub sensing_cost_final: f64,
    /// Final cost W (eq. 4).
    pub cost_W_final: f64,
    /// Final spread of w - h.
    pub w_minus_h_spread_final: f64,
}

/// The whole of `compare.json`, written by `trustcov compare`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CompareSummary {
    /// Scenario name.
    pub scenario: String,
    /// One entry per law, in the order they were run.
    pub runs: Vec<CompareEntry>,
    /// The trustcov version that wrote the comparison.
    #[serde(default)]
    pub trustcov_version: String,
    /// The command line that produced it (see [`Summary::command`]).
    #[serde(default)]
    pub command: String,
    /// Byte length and hash of each run's `summary.json`
    /// (`"point/summary.json"`, ...), as written.
    #[serde(default)]
    pub files: BTreeMap<String, FileDigest>,
}
