//! `Simulator`: the controller one step at a time, for loops that belong to
//! the caller (a Robotarium script, a Gymnasium environment). Steps follow
//! the same time grid as `run` (`t_k = k dt`), so stepping k times gives the
//! state `run` records at step k.

use std::time::Instant;

use numpy::ndarray::Array2;
use numpy::{
    IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trustcov::density::Moments;
use trustcov::simulation::{Evaluation, SwarmState};
use trustcov::Vec2;

use crate::callback::{abort, guarded, with_threads};
use crate::diagram::diagram_dict;
use crate::errors::GeometryError;
use crate::run::CHECK_EVERY;
use crate::scenario::PyScenario;
use crate::setup::{prepare, Prepared, RunOptions};

/// The adaptive-trust controller as a state machine.
#[pyclass(name = "Simulator", module = "trustcov._native")]
pub struct PySimulator {
    prepared: Prepared,
    state: SwarmState,
    eval: Evaluation,
}

fn vec2_array<'py>(
    py: Python<'py>,
    v: impl ExactSizeIterator<Item = Vec2>,
) -> Bound<'py, PyArray2<f64>> {
    let n = v.len();
    let flat: Vec<f64> = v.flat_map(|p| [p.x, p.y]).collect();
    Array2::from_shape_vec((n, 2), flat)
        .expect("n x 2")
        .into_pyarray(py)
}

impl PySimulator {
    /// Re-evaluates the controller at the current state.
    fn evaluate(&mut self, py: Python<'_>) -> PyResult<()> {
        let (prepared, state) = (&self.prepared, &self.state);
        let eval = py.detach(|| {
            with_threads(prepared.sequential(), || {
                prepared.setup.simulator.evaluate(state)
            })
        });
        if let Some(e) = self.prepared.take_error() {
            return Err(e);
        }
        self.eval = eval;
        Ok(())
    }
}

#[pymethods]
impl PySimulator {
    #[new]
    #[pyo3(signature = (scenario, law=None, dt=None, seed=None, sensor=None, sensor_gain=None, density=None, order=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        scenario: PyRef<'_, PyScenario>,
        law: Option<String>,
        dt: Option<f64>,
        seed: Option<Bound<'_, PyAny>>,
        sensor: Option<Bound<'_, PyAny>>,
        sensor_gain: Option<f64>,
        density: Option<Bound<'_, PyAny>>,
        order: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let prepared = prepare(
            py,
            &scenario,
            RunOptions {
                law,
                t_end: None,
                dt,
                seed: crate::args::seed_arg(seed.as_ref())?,
                sensor,
                sensor_gain,
                density,
                order: crate::args::order_arg(order.as_ref())?,
            },
        )?;
        let state = prepared.setup.initial.clone();
        let mut sim = PySimulator {
            prepared,
            state,
            eval: Evaluation {
                diagram: Default::default(),
                updates: Vec::new(),
            },
        };
        sim.evaluate(py)?;
        Ok(sim)
    }

    /// Advances `n` steps of length dt (GIL released; Ctrl-C is checked
    /// every 50 ms and raises KeyboardInterrupt, leaving the state at the
    /// last whole step).
    #[pyo3(signature = (n=1))]
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        let prepared = &self.prepared;
        let state = &mut self.state;
        let eval = &mut self.eval;
        let mut stopped: Option<PyErr> = None;
        py.detach(|| {
            with_threads(prepared.sequential(), || {
                guarded(|| {
                    let sim = &prepared.setup.simulator;
                    let mut last = Instant::now();
                    for _ in 0..n {
                        let t_next = (state.step + 1) as f64 * sim.dt;
                        let mut next = state.clone();
                        sim.advance(&mut next, eval, t_next - state.t);
                        next.t = t_next;
                        let e = sim.evaluate(&next);
                        if prepared.failed() {
                            abort();
                        }
                        *state = next;
                        *eval = e;
                        if last.elapsed() >= CHECK_EVERY {
                            last = Instant::now();
                            if let Err(e) = Python::attach(|py| py.check_signals()) {
                                stopped = Some(e);
                                abort();
                            }
                        }
                    }
                })
            })
        });
        if let Some(e) = self.prepared.take_error().or(stopped) {
            return Err(e);
        }
        Ok(())
    }

    /// The time t.
    #[getter]
    fn time(&self) -> f64 {
        self.state.t
    }

    /// The number of steps taken.
    #[getter]
    fn steps(&self) -> u64 {
        self.state.step
    }

    /// The time step dt.
    #[getter]
    fn dt(&self) -> f64 {
        self.prepared.setup.simulator.dt
    }

    /// The number of robots.
    #[getter]
    fn n(&self) -> usize {
        self.state.len()
    }

    /// Positions p_i, shape (n, 2).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vec2_array(py, self.state.positions.iter().copied())
    }

    /// Trust weights w_i, shape (n,).
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.state.weights)
    }

    /// Sensor health h_i, shape (n,).
    #[getter]
    fn health<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.state.health)
    }

    /// Velocities p_dot_i commanded at the current state (eq. 8), (n, 2).
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vec2_array(py, self.eval.updates.iter().map(|u| u.p_dot))
    }

    /// Weight rates w_dot_i at the current state (eq. 9 or 14), (n,).
    #[getter]
    fn weight_rates<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_iter(py, self.eval.updates.iter().map(|u| u.w_dot))
    }

    /// The cost W (eq. 4) at the current state.
    #[getter]
    fn cost_w(&self) -> f64 {
        self.eval.cost_w(&self.state.weights)
    }

    /// The current power diagram with masses and centroids under the
    /// scenario's density, as the arrays of `trustcov.Diagram`.
    fn cells<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let sites = self.state.sites();
        let moments: Vec<Moments> = self.eval.updates.iter().map(|u| u.moments).collect();
        diagram_dict(py, &self.eval.diagram, &sites, &moments)
    }

    /// Replaces the positions (e.g. with the robots' measured ones) and
    /// re-evaluates; every position must be finite and inside Q.
    fn set_positions(
        &mut self,
        py: Python<'_>,
        positions: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<()> {
        let n = self.state.len();
        if positions.shape() != [n, 2] {
            return Err(GeometryError::new_err(format!(
                "positions: expected shape ({n}, 2), got {:?}",
                positions.shape()
            )));
        }
        let env = &self.prepared.setup.environment;
        let mut new = Vec::with_capacity(n);
        for (i, r) in positions.as_array().rows().into_iter().enumerate() {
            let p = Vec2::new(r[0], r[1]);
            if !p.is_finite() || !env.contains(p) {
                return Err(GeometryError::new_err(format!(
                    "positions[{i}] = ({}, {}) is not a finite point inside the environment",
                    p.x, p.y
                )));
            }
            new.push(p);
        }
        self.state.positions = new;
        self.evaluate(py)
    }

    /// Replaces the trust weights and re-evaluates; all must be finite.
    fn set_weights(&mut self, py: Python<'_>, weights: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        let n = self.state.len();
        let w = weights.as_array().to_vec();
        if w.len() != n {
            return Err(GeometryError::new_err(format!(
                "weights: expected {n} values, got {}",
                w.len()
            )));
        }
        if let Some(i) = w.iter().position(|v| !v.is_finite()) {
            return Err(GeometryError::new_err(format!(
                "weights[{i}] = {} is not finite",
                w[i]
            )));
        }
        self.state.weights = w;
        self.evaluate(py)
    }
}
