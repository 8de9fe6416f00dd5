//! `run(scenario, ...)`: a whole run with the GIL released, Ctrl-C checked
//! every [`CHECK_EVERY`], and its records as numpy arrays.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trustcov::simulation::output::{write_run_files, Marker, OutputError, PendingFolder};
use trustcov::simulation::{run as core_run, RunOutput};

use crate::args::{order_arg, python_advice, seed_arg};
use crate::callback::{abort, guarded, with_threads};
use crate::scenario::PyScenario;
use crate::setup::{prepare, RunOptions};

/// How often a run takes the GIL to check for Ctrl-C and to report progress.
pub const CHECK_EVERY: Duration = Duration::from_millis(50);

/// The records of a finished run (wrapped by `trustcov.RunResult`).
#[pyclass(name = "NativeRun", module = "trustcov._native", frozen)]
pub struct NativeRun {
    out: RunOutput,
}

fn os_error(e: OutputError) -> PyErr {
    PyOSError::new_err(python_advice(&e.to_string()))
}

/// Writes the run's files into `dir` under the same rules as `trustcov run`:
/// built in a temporary folder and moved into place, and a folder that holds
/// files trustcov did not write (or another scenario's outputs) is refused
/// unless `force` (as `--force`).
fn write_run_folder(
    out: &RunOutput,
    dir: &std::path::Path,
    force: bool,
) -> Result<(), OutputError> {
    let owner = Marker {
        scenario: out.summary.scenario.clone(),
        source: format!("python:{}", out.summary.scenario),
        kind: "run".into(),
    };
    let pending = PendingFolder::begin(dir, &owner, force)?;
    write_run_files(pending.path(), out)?;
    pending.commit()
}

#[pymethods]
impl NativeRun {
    /// `summary.json` of `trustcov run`, as JSON text.
    fn summary_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.out.summary)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    }

    /// `trajectory.csv` as columns (`cx`, `cy` NaN for empty cells).
    fn trajectory<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let rows = &self.out.trajectory;
        let d = PyDict::new(py);
        let col = |f: &dyn Fn(&trustcov::simulation::records::TrajectoryRow) -> f64| {
            rows.iter().map(f).collect::<Vec<f64>>()
        };
        d.set_item("t", col(&|r| r.t).into_pyarray(py))?;
        d.set_item(
            "robot",
            PyArray1::from_iter(py, rows.iter().map(|r| r.robot as i64)),
        )?;
        d.set_item("x", col(&|r| r.x).into_pyarray(py))?;
        d.set_item("y", col(&|r| r.y).into_pyarray(py))?;
        d.set_item("w", col(&|r| r.w).into_pyarray(py))?;
        d.set_item("h", col(&|r| r.h).into_pyarray(py))?;
        d.set_item("mass", col(&|r| r.mass).into_pyarray(py))?;
        d.set_item("cx", col(&|r| r.cx.unwrap_or(f64::NAN)).into_pyarray(py))?;
        d.set_item("cy", col(&|r| r.cy.unwrap_or(f64::NAN)).into_pyarray(py))?;
        Ok(d)
    }

    /// `metrics.csv` as columns.
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let rows = &self.out.metrics;
        let d = PyDict::new(py);
        let col = |f: &dyn Fn(&trustcov::simulation::records::MetricsRow) -> f64| {
            rows.iter().map(f).collect::<Vec<f64>>()
        };
        d.set_item("t", col(&|r| r.t).into_pyarray(py))?;
        d.set_item(
            "step",
            PyArray1::from_iter(py, rows.iter().map(|r| r.step as i64)),
        )?;
        d.set_item("cost_W", col(&|r| r.cost_W).into_pyarray(py))?;
        d.set_item("cost_H", col(&|r| r.cost_H).into_pyarray(py))?;
        d.set_item("sensing_cost", col(&|r| r.sensing_cost).into_pyarray(py))?;
        d.set_item(
            "w_minus_h_spread",
            col(&|r| r.w_minus_h_spread).into_pyarray(py),
        )?;
        d.set_item(
            "max_centroid_distance",
            col(&|r| r.max_centroid_distance).into_pyarray(py),
        )?;
        d.set_item(
            "empty_cells",
            PyArray1::from_iter(py, rows.iter().map(|r| r.empty_cells as i64)),
        )?;
        Ok(d)
    }

    /// Writes `summary.json`, `trajectory.csv` and `metrics.csv` into the
    /// folder `dir` (replaced atomically, as `trustcov run --no-plots`;
    /// `force` as `--force`).
    #[pyo3(signature = (dir, force=false))]
    fn write(&self, py: Python<'_>, dir: PathBuf, force: bool) -> PyResult<()> {
        py.detach(|| write_run_folder(&self.out, &dir, force))
            .map_err(os_error)
    }

    /// Writes the run folder and its figures, animation and report (as
    /// `trustcov run`; `force` as `--force`); returns the paths of the files
    /// drawn.
    #[pyo3(signature = (dir, force=false))]
    fn plot(&self, py: Python<'_>, dir: PathBuf, force: bool) -> PyResult<Vec<PathBuf>> {
        py.detach(|| {
            write_run_folder(&self.out, &dir, force).map_err(|e| python_advice(&e.to_string()))?;
            trustcov_viz::plot_run(&dir).map_err(|e| e.to_string())
        })
        .map_err(PyOSError::new_err)
    }
}

/// The native `run`; see `trustcov.run` for the arguments.
#[pyfunction]
#[pyo3(signature = (scenario, law=None, t_end=None, dt=None, seed=None, progress=None, sensor=None, sensor_gain=None, density=None, order=None))]
#[allow(clippy::too_many_arguments)]
pub fn run(
    py: Python<'_>,
    scenario: PyRef<'_, PyScenario>,
    law: Option<String>,
    t_end: Option<f64>,
    dt: Option<f64>,
    seed: Option<Bound<'_, PyAny>>,
    progress: Option<Py<PyAny>>,
    sensor: Option<Bound<'_, PyAny>>,
    sensor_gain: Option<f64>,
    density: Option<Bound<'_, PyAny>>,
    order: Option<Bound<'_, PyAny>>,
) -> PyResult<NativeRun> {
    let prepared = prepare(
        py,
        &scenario,
        RunOptions {
            law,
            t_end,
            dt,
            seed: seed_arg(seed.as_ref())?,
            sensor,
            sensor_gain,
            density,
            order: order_arg(order.as_ref())?,
        },
    )?;
    let progress = progress.filter(|p| !p.is_none(py));
    let mut stopped: Option<PyErr> = None;
    let out = py.detach(|| {
        with_threads(prepared.sequential(), || {
            guarded(|| {
                let mut last = Instant::now();
                let mut check = |step: u64, total: u64| {
                    if prepared.failed() {
                        abort();
                    }
                    if step == total || last.elapsed() >= CHECK_EVERY {
                        last = Instant::now();
                        let r = Python::attach(|py| -> PyResult<()> {
                            py.check_signals()?;
                            if let Some(p) = &progress {
                                p.call1(py, (step, total))?;
                            }
                            Ok(())
                        });
                        if let Err(e) = r {
                            stopped = Some(e);
                            abort();
                        }
                    }
                };
                core_run(&prepared.setup, &mut check)
            })
        })
    });
    if let Some(e) = prepared.take_error().or(stopped) {
        return Err(e);
    }
    match out {
        Some(out) => Ok(NativeRun { out }),
        None => Err(pyo3::exceptions::PyRuntimeError::new_err(
            "the run was stopped",
        )),
    }
}
