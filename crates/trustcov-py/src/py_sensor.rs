//! A sensor model written in Python: `sensor(robot, position, health, q) ->
//! reading`, called with the GIL held for every reading (the point law
//! (eq. 14) needs one per shared edge and robot; the boundary law (eq. 9)
//! integrates readings along edges with the core's 3-point Gauss-Legendre
//! rule, three calls per edge and robot).

use std::sync::Arc;

use pyo3::prelude::*;
use trustcov::model::{SensorContext, SensorModel};
use trustcov::Vec2;

use crate::callback::ErrorSlot;

/// A sensor model calling a Python function.
pub struct PySensor {
    func: Py<PyAny>,
    gain: f64,
    errors: Arc<ErrorSlot>,
}

impl std::fmt::Debug for PySensor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PySensor(gain {})", self.gain)
    }
}

impl PySensor {
    /// `func(robot, (px, py), health, (qx, qy))`; `gain` is the consensus
    /// gain (the quadratic model's alpha) that sizes the vanishing-cell
    /// limiter.
    pub fn new(func: Py<PyAny>, gain: f64, errors: Arc<ErrorSlot>) -> Self {
        PySensor { func, gain, errors }
    }
}

impl SensorModel for PySensor {
    fn reading(&self, ctx: &SensorContext, q: Vec2) -> f64 {
        if self.errors.is_set() {
            return 0.0;
        }
        let result = Python::attach(|py| -> PyResult<f64> {
            let args = (
                ctx.robot,
                (ctx.position.x, ctx.position.y),
                ctx.health,
                (q.x, q.y),
            );
            let value: f64 = self.func.call1(py, args)?.extract(py)?;
            if !value.is_finite() {
                return Err(pyo3::exceptions::PyValueError::new_err(format!(
                    "the sensor returned {value} for robot {} at ({}, {})",
                    ctx.robot, q.x, q.y
                )));
            }
            Ok(value)
        });
        result.unwrap_or_else(|e| {
            self.errors.set(e);
            0.0
        })
    }

    fn consensus_gain(&self) -> f64 {
        self.gain
    }
}
