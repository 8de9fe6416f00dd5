//! Keyword arguments checked the Python way: integers out of range are a
//! `ValueError` naming the argument (not a bare `OverflowError`), errors the
//! core words for the command line (`--dt`, `--force`, "command line:") are
//! worded for the keyword arguments instead.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyInt;
use trustcov::simulation::{Overrides, ScenarioError as CoreScenarioError};

use crate::errors::ScenarioError;

/// The largest `order` of the Gauss-Legendre rule for a Python density
/// (`order^2` calls per triangle; far past what any smooth density needs).
pub const MAX_ORDER: u64 = 64;

/// A whole number from `lo` to `hi` named `name`, or a `ValueError` naming
/// it (a `TypeError` for something that is not an integer).
fn int_in(name: &str, v: &Bound<'_, PyAny>, lo: u64, hi: u64) -> PyResult<u64> {
    if !v.is_instance_of::<PyInt>() {
        return Err(PyTypeError::new_err(format!(
            "{name}: expected an integer, got {}",
            v.get_type().name()?
        )));
    }
    match v.extract::<u64>() {
        Ok(x) if (lo..=hi).contains(&x) => Ok(x),
        _ => Err(PyValueError::new_err(format!(
            "{name} = {}: must be a whole number from {lo} to {hi}",
            v.repr()?
        ))),
    }
}

/// `seed=`: `None`, or a whole number from 0 to 2^63 - 1 (the largest
/// integer a scenario file can hold, which the scenario's checks enforce).
pub fn seed_arg(v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<u64>> {
    match v.filter(|v| !v.is_none()) {
        Some(v) => int_in("seed", v, 0, i64::MAX as u64).map(Some),
        None => Ok(None),
    }
}

/// `order=`: the points per direction of a Python density's rule, from 1 to
/// [`MAX_ORDER`] (default [`crate::py_density::DEFAULT_ORDER`]).
pub fn order_arg(v: Option<&Bound<'_, PyAny>>) -> PyResult<usize> {
    match v.filter(|v| !v.is_none()) {
        Some(v) => int_in("order", v, 1, MAX_ORDER).map(|x| x as usize),
        None => Ok(crate::py_density::DEFAULT_ORDER),
    }
}

/// The keyword argument that sets the scenario key `field`, with its value
/// as Python writes it, when that argument was given.
fn keyword_of(field: &str, o: &Overrides) -> Option<(&'static str, String)> {
    match field {
        "integration.dt" => o.dt.map(|v| ("dt", py_float(v))),
        "integration.t_end" => o.t_end.map(|v| ("t_end", py_float(v))),
        "seed" => o.seed.map(|v| ("seed", v.to_string())),
        "control.law" => o.law.map(|v| ("law", format!("'{}'", v.name()))),
        _ => None,
    }
}

/// A float as Python's `repr` writes the common cases (`nan`, `inf`, `-0.1`).
fn py_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{v:?}")
    }
}

/// All the keyword arguments given, as `dt=0.1, seed=3`.
fn given(o: &Overrides) -> String {
    let mut parts = Vec::new();
    for field in ["control.law", "integration.t_end", "integration.dt", "seed"] {
        if let Some((k, v)) = keyword_of(field, o) {
            parts.push(format!("{k}={v}"));
        }
    }
    parts.join(", ")
}

/// A `ScenarioError` for an error of [`trustcov::simulation::Scenario::apply_overrides`]
/// (which the core words for the command line): it names the keyword
/// argument at fault, or the keyword arguments given when the key at fault
/// is not one of theirs.
pub fn keyword_error(py: Python<'_>, e: &CoreScenarioError, o: &Overrides) -> PyErr {
    let CoreScenarioError::Invalid { field, message, .. } = e else {
        return crate::errors::scenario_error(py, e);
    };
    let head = match keyword_of(field, o) {
        Some((k, v)) => format!("keyword argument {k}={v}"),
        None => format!("with the keyword arguments {}", given(o)),
    };
    let err = ScenarioError::new_err(format!("{head}: `{field}` {message}"));
    let value = err.value(py);
    // Setting attributes on a fresh exception instance cannot fail.
    let _ = value.setattr("field", field.as_str());
    let _ = value.setattr("line", py.None());
    err
}

/// A message of the output-folder rules, with the command-line advice
/// (`--force`, `--out`) replaced by the Python API's (`force=True`, another
/// directory).
pub fn python_advice(message: &str) -> String {
    message
        .replace("use --force to replace it", "pass force=True to replace it")
        .replace(
            "choose another folder with --out",
            "choose another directory",
        )
        .replace("(e.g. --out out/run1)", "(e.g. \"out/run1\")")
        .replace("--force", "force=True")
        .replace("--out", "another directory")
}
