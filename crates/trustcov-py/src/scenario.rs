//! `trustcov.Scenario`: a validated scenario (built-in, TOML text or file, or
//! a dict with the same tables), with the CLI's validation and errors.

use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use trustcov::model::TrustLaw;
use trustcov::simulation::scenario::examples::{examples, is_plain_name};
use trustcov::simulation::{Overrides, Scenario};

use crate::args::{keyword_error, seed_arg};
use crate::convert::{from_toml, to_toml};
use crate::errors::{scenario_error, scenario_error_plain, scenario_error_with, ScenarioError};

/// A validated scenario: environment, density, robots, controller and
/// integrator, as in a scenario TOML file.
#[pyclass(name = "Scenario", module = "trustcov", frozen)]
#[derive(Clone)]
pub struct PyScenario {
    /// The core scenario.
    pub inner: Scenario,
}

/// The error for a name that is neither a built-in nor an example file.
fn unknown_name(name: &str) -> String {
    let examples: Vec<String> = examples().into_iter().map(|(n, _)| n).collect();
    let listed = if examples.is_empty() {
        "none found (they are the *.toml files of ./scenarios)".to_string()
    } else {
        examples.join(", ")
    };
    format!(
        "unknown scenario `{name}`: the built-in scenarios are {}; example files: {listed}; or give a TOML file's path, TOML text or a dict",
        Scenario::builtin_names().join(", ")
    )
}

/// A law name as a [`TrustLaw`], with the CLI's error.
pub fn parse_law(name: &str) -> PyResult<TrustLaw> {
    name.parse::<TrustLaw>()
        .map_err(|e| ScenarioError::new_err(format!("law: {e}")))
}

#[pymethods]
impl PyScenario {
    /// A built-in scenario: "paper-a", "paper-b" or "paper-c".
    #[staticmethod]
    fn builtin(py: Python<'_>, name: &str) -> PyResult<Self> {
        Scenario::builtin(name)
            .map(|inner| PyScenario { inner })
            .map_err(|e| scenario_error(py, &e))
    }

    /// The names of the built-in scenarios.
    #[staticmethod]
    fn builtin_names() -> Vec<&'static str> {
        Scenario::builtin_names()
    }

    /// The names of the example files that `load` finds by name (`*.toml`
    /// under `./scenarios` and the trustcov repository's `scenarios/`).
    #[staticmethod]
    fn example_names() -> Vec<String> {
        examples().into_iter().map(|(n, _)| n).collect()
    }

    /// A scenario by name, as `trustcov run NAME` finds it: a built-in
    /// ("paper-a"), an existing TOML file, or the name of an example file
    /// ("swarm-100" for `scenarios/swarm-100.toml`, in the current folder or
    /// in the trustcov repository). An unknown name is a `ScenarioError`
    /// listing the known ones.
    #[staticmethod]
    fn load(py: Python<'_>, name: &str) -> PyResult<Self> {
        if Scenario::builtin_toml(name).is_some() {
            return Self::builtin(py, name);
        }
        let path = Path::new(name);
        let file = if path.exists() {
            Some(path.to_path_buf())
        } else if is_plain_name(name) {
            examples()
                .into_iter()
                .find(|(n, _)| n == name)
                .map(|(_, p)| p)
        } else {
            None
        };
        match file {
            Some(f) => Scenario::from_file(&f)
                .map(|inner| PyScenario { inner })
                .map_err(|e| scenario_error(py, &e)),
            None if is_plain_name(name) => Err(scenario_error_plain(py, unknown_name(name))),
            None => Scenario::from_file(path)
                .map(|inner| PyScenario { inner })
                .map_err(|e| scenario_error(py, &e)),
        }
    }

    /// A scenario from TOML text, or from a file when given a path
    /// (`pathlib.Path`, or a str naming an existing file or ending in `.toml`).
    #[staticmethod]
    fn from_toml(py: Python<'_>, source: &Bound<'_, PyAny>) -> PyResult<Self> {
        let fspath = py.import("os")?.getattr("fspath")?;
        let text: String = fspath.call1((source,))?.extract()?;
        let is_pathlike = !source.is_instance_of::<pyo3::types::PyString>();
        let looks_like_path = is_pathlike
            || Path::new(&text).is_file()
            || (!text.contains('\n') && !text.contains('=') && text.ends_with(".toml"));
        let result = if looks_like_path {
            Scenario::from_file(&PathBuf::from(&text))
        } else {
            Scenario::from_toml_str(&text, "<string>", None)
        };
        result
            .map(|inner| PyScenario { inner })
            .map_err(|e| scenario_error(py, &e))
    }

    /// A scenario from a dict with the TOML file's tables (`{"name": ...,
    /// "environment": {"box": [...]}, "robots": {...}, ...}`); numpy arrays
    /// are accepted where lists are. Errors name the field.
    #[staticmethod]
    fn from_dict(py: Python<'_>, d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let value = to_toml(d.as_any(), "")?;
        let text =
            toml::to_string(&value).map_err(|e| ScenarioError::new_err(format!("<dict>: {e}")))?;
        Scenario::from_toml_str(&text, "<dict>", None)
            .map(|inner| PyScenario { inner })
            .map_err(|e| scenario_error_with(py, &e, false))
    }

    /// The scenario as TOML text (parses back to an equal scenario).
    fn to_toml(&self) -> String {
        self.inner.to_toml()
    }

    /// The scenario as a dict (the TOML file's tables).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let value: toml::Value = toml::from_str(&self.inner.to_toml())
            .map_err(|e| ScenarioError::new_err(e.to_string()))?;
        from_toml(py, &value)
    }

    /// A copy with the CLI's overrides applied (`--law`, `--t-end`, `--dt`,
    /// `--seed`), re-validated.
    #[pyo3(signature = (*, law=None, t_end=None, dt=None, seed=None))]
    fn with_overrides(
        &self,
        py: Python<'_>,
        law: Option<&str>,
        t_end: Option<f64>,
        dt: Option<f64>,
        seed: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let mut inner = self.inner.clone();
        let overrides = Overrides {
            law: law.map(parse_law).transpose()?,
            t_end,
            dt,
            seed: seed_arg(seed.as_ref())?,
        };
        inner
            .apply_overrides(&overrides)
            .map_err(|e| keyword_error(py, &e, &overrides))?;
        Ok(PyScenario { inner })
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The number of robots.
    #[getter]
    fn n(&self) -> usize {
        self.inner.robots.n
    }

    /// The trust law.
    #[getter]
    fn law(&self) -> &'static str {
        self.inner.control.law.name()
    }

    /// The seed of the random placement.
    #[getter]
    fn seed(&self) -> u64 {
        self.inner.seed
    }

    /// The time step.
    #[getter]
    fn dt(&self) -> f64 {
        self.inner.integration.dt
    }

    /// The end time.
    #[getter]
    fn t_end(&self) -> f64 {
        self.inner.integration.t_end
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyScenario>()
            .map(|o| o.get().inner == self.inner)
            .unwrap_or(false)
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?}, n={}, law={:?}, seed={}, t_end={})",
            self.inner.name,
            self.inner.robots.n,
            self.inner.control.law.name(),
            self.inner.seed,
            self.inner.integration.t_end
        )
    }

    /// Pickling (Dask, multiprocessing): rebuilt from its TOML text.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let ctor = py.get_type::<PyScenario>().getattr("from_toml")?;
        Ok((ctor, PyTuple::new(py, [self.inner.to_toml()])?))
    }
}
