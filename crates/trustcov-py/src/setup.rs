//! A prepared run from a `Scenario` and the keyword arguments shared by
//! `run` and `Simulator`: overrides, and Python sensor and density callables
//! in place of the scenario's.

use std::sync::Arc;

use pyo3::prelude::*;
use trustcov::simulation::{Overrides, Setup};

use crate::args::keyword_error;
use crate::callback::ErrorSlot;
use crate::errors::scenario_error;
use crate::py_density::density_from_py;
use crate::py_sensor::PySensor;
use crate::scenario::{parse_law, PyScenario};

/// The keyword arguments of `run` and `Simulator`.
pub struct RunOptions<'py> {
    /// `--law`.
    pub law: Option<String>,
    /// `--t-end`.
    pub t_end: Option<f64>,
    /// `--dt`.
    pub dt: Option<f64>,
    /// `--seed`.
    pub seed: Option<u64>,
    /// A Python sensor `sensor(robot, position, health, q)`.
    pub sensor: Option<Bound<'py, PyAny>>,
    /// The consensus gain of that sensor (default: the scenario's alpha).
    pub sensor_gain: Option<f64>,
    /// A Python density `density(x, y)` (or a `[density]` dict).
    pub density: Option<Bound<'py, PyAny>>,
    /// Gauss-Legendre points per direction for a Python density.
    pub order: usize,
}

/// A prepared setup and the error slots of its Python callables.
pub struct Prepared {
    /// The core's setup.
    pub setup: Setup,
    /// One slot per Python callable (empty when there are none).
    pub slots: Vec<Arc<ErrorSlot>>,
}

impl Prepared {
    /// Whether Python callables are in the loop (the sequential fallback).
    pub fn sequential(&self) -> bool {
        !self.slots.is_empty()
    }

    /// The first error a Python callable raised, if any.
    pub fn take_error(&self) -> Option<PyErr> {
        self.slots.iter().find_map(|s| s.take())
    }

    /// Whether a Python callable has raised.
    pub fn failed(&self) -> bool {
        self.slots.iter().any(|s| s.is_set())
    }
}

/// Applies the overrides, prepares the scenario and puts the Python
/// callables in.
pub fn prepare(py: Python<'_>, scenario: &PyScenario, o: RunOptions<'_>) -> PyResult<Prepared> {
    let mut s = scenario.inner.clone();
    let overrides = Overrides {
        law: o.law.as_deref().map(parse_law).transpose()?,
        t_end: o.t_end,
        dt: o.dt,
        seed: o.seed,
    };
    s.apply_overrides(&overrides)
        .map_err(|e| keyword_error(py, &e, &overrides))?;
    let mut setup = s.prepare().map_err(|e| scenario_error(py, &e))?;
    let mut slots = Vec::new();
    if let Some(f) = o.sensor.filter(|f| !f.is_none()) {
        if !f.is_callable() {
            return Err(pyo3::exceptions::PyTypeError::new_err(
                "sensor: expected a callable sensor(robot, position, health, q)",
            ));
        }
        let slot = Arc::new(ErrorSlot::default());
        let gain = o.sensor_gain.unwrap_or(s.control.alpha);
        setup.simulator.sensor = Arc::new(PySensor::new(f.unbind(), gain, slot.clone()));
        slots.push(slot);
    }
    if o.density.as_ref().is_some_and(|d| !d.is_none()) {
        let choice = density_from_py(o.density.as_ref(), &setup.environment, o.order)?;
        setup.simulator.density = choice.density;
        slots.extend(choice.errors);
    }
    Ok(Prepared { setup, slots })
}
