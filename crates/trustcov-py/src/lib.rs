//! Python bindings of trustcov: the native module `trustcov._native`, wrapped
//! by the pure-Python package in `python/trustcov` (argument normalisation,
//! `Diagram` and `RunResult`, pandas conversions, sweeps).
//!
//! | module | holds |
//! |---|---|
//! | [`errors`] | the exception types (`ValueError` subclasses) |
//! | [`args`] | keyword arguments checked, and errors worded for them |
//! | [`convert`] | Python objects <-> TOML values |
//! | [`callback`] | errors from Python callables, stopping a run, the sequential fallback |
//! | [`environment`] | Q from `box` or `polygon` |
//! | [`py_density`] | `density=`: uniform, a `[density]` dict, or a Python callable with a quadrature rule |
//! | [`py_sensor`] | a Python sensor model |
//! | [`diagram`] | `power_diagram` as flat numpy arrays |
//! | [`scenario`] | `Scenario` |
//! | [`setup`] | overrides and callables shared by `run` and `Simulator` |
//! | [`mod@run`] | `run` and its records |
//! | [`simulator`] | the step-by-step `Simulator` |

#![warn(missing_docs)]

use pyo3::prelude::*;

pub mod args;
pub mod callback;
pub mod convert;
pub mod diagram;
pub mod environment;
pub mod errors;
pub mod py_density;
pub mod py_sensor;
pub mod run;
pub mod scenario;
pub mod setup;
pub mod simulator;

/// The native module `trustcov._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(m)?;
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<run::NativeRun>()?;
    m.add_class::<simulator::PySimulator>()?;
    m.add_function(wrap_pyfunction!(diagram::power_diagram, m)?)?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
