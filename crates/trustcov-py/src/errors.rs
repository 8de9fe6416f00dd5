//! The exceptions the module raises, all `ValueError` subclasses, and the
//! conversions from the core's error types.

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use trustcov::simulation::ScenarioError as CoreScenarioError;

create_exception!(
    trustcov,
    TrustcovError,
    PyValueError,
    "Base class of trustcov's errors (a ValueError)."
);
create_exception!(
    trustcov,
    ScenarioError,
    TrustcovError,
    "A scenario that could not be read or is invalid; `.field` names the key (e.g. `robots.n`) when one is at fault."
);
create_exception!(
    trustcov,
    GeometryError,
    TrustcovError,
    "Bad sites or environment: a non-finite value, a site outside Q, a clockwise or non-convex polygon."
);
create_exception!(
    trustcov,
    DensityError,
    TrustcovError,
    "A density table that is invalid, or a Python density that returned a bad value."
);

/// A `ScenarioError` carrying `field`, `line` and `origin` attributes (None
/// when the core error has no such part).
pub fn scenario_error(py: Python<'_>, e: &CoreScenarioError) -> PyErr {
    scenario_error_with(py, e, true)
}

/// As [`scenario_error`]; `keep_line = false` drops the line number (for
/// scenarios built from a dict, where the TOML text is our own).
pub fn scenario_error_with(py: Python<'_>, e: &CoreScenarioError, keep_line: bool) -> PyErr {
    let (message, field, line) = match e {
        CoreScenarioError::Invalid {
            origin,
            line,
            field,
            message,
        } => {
            let line = line.filter(|_| keep_line);
            let at = line.map(|l| format!(", line {l}")).unwrap_or_default();
            (
                format!("{origin}{at}: `{field}` {message}"),
                Some(field.clone()),
                line,
            )
        }
        other => (other.to_string(), None, None),
    };
    let err = ScenarioError::new_err(message);
    let value = err.value(py);
    // Setting attributes on a fresh exception instance cannot fail.
    let _ = value.setattr("field", field);
    let _ = value.setattr("line", line);
    err
}

/// A `ScenarioError` with `message` and no key or line (`field` and `line`
/// None).
pub fn scenario_error_plain(py: Python<'_>, message: String) -> PyErr {
    let err = ScenarioError::new_err(message);
    let value = err.value(py);
    // Setting attributes on a fresh exception instance cannot fail.
    let _ = value.setattr("field", py.None());
    let _ = value.setattr("line", py.None());
    err
}

/// Registers the exception types on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("TrustcovError", py.get_type::<TrustcovError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("GeometryError", py.get_type::<GeometryError>())?;
    m.add("DensityError", py.get_type::<DensityError>())?;
    Ok(())
}
