//! The TOML scenario format, its validation, and the built-in scenarios of the
//! paper (section 4).
//!
//! ```toml
//! name = "paper-a"
//! description = "..."
//! seed = 4
//! [environment]
//! box = [0.0, 0.0, 10.0, 10.0]     # or: polygon = [[x, y], ...] counter-clockwise
//! [density]
//! kind = "uniform"                  # or gaussian-mixture / raster (see DensitySpec)
//! [robots]
//! n = 10
//! positions = "random"              # or [[x, y], ...]
//! w0 = [1.0, ...]                   # n values
//! h = [1.0, 0.2, ...]               # n values
//! [control]
//! law = "point"                     # point | boundary | fixed | oracle
//! k_p = 1.0
//! k_w = 1.0
//! alpha = 1.0                       # the quadratic sensor model's alpha (eq. 7)
//! # max_speed = 0.5                 # optional speed limit
//! mass_floor = true                 # the vanishing-cell limiter (default on)
//! [integration]
//! method = "euler"                  # euler | heun | rk4
//! dt = 0.01
//! t_end = 100.0
//! record_interval = 0.1
//! tolerance = 1e-3                  # convergence tolerance
//! stop_at_convergence = false
//! ```
//!
//! Unknown keys are errors. Syntax errors and type errors carry toml's line
//! and column; semantic errors (a vector of the wrong length, a robot outside
//! Q, `dt <= 0`, ...) name the field and the line where the key is written.
//!
//! Random placement: a `rand_chacha::ChaCha8Rng` seeded with `seed`, points
//! drawn uniformly in Q's bounding box and kept when they fall inside Q.

use super::engine::{Method, Simulator, SwarmState};
use crate::density::{DensityError, DensitySpec};
use crate::geometry::{ConvexPolygon, Vec2};
use crate::model::{ControlParams, Quadratic, TrustLaw};
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Why a scenario could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// Neither a built-in name nor an existing file.
    #[error("unknown scenario `{name}`: not a built-in ({available}) and no such file")]
    Unknown {
        /// What was asked for.
        name: String,
        /// The built-in names, comma-separated.
        available: String,
    },
    /// The file could not be read.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// TOML syntax, a type error or an unknown key (toml's message has the
    /// line and column).
    #[error("{origin}: {message}")]
    Parse {
        /// The file or built-in name.
        origin: String,
        /// toml's message.
        message: String,
    },
    /// A value that parses but is not acceptable.
    #[error("{origin}{}: `{field}` {message}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    Invalid {
        /// The file or built-in name.
        origin: String,
        /// The line where the key is written, when it could be found.
        line: Option<usize>,
        /// The field, as `table.key`.
        field: String,
        /// What is wrong with it.
        message: String,
    },
}

/// Robots' initial positions: random from the scenario's seed, or explicit.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum Positions {
    /// Uniform in Q from the scenario's seed (`positions = "random"`).
    #[default]
    Random,
    /// Explicit positions `[[x, y], ...]`.
    Explicit(Vec<[f64; 2]>),
}

impl Serialize for Positions {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Positions::Random => s.serialize_str("random"),
            Positions::Explicit(v) => v.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for Positions {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Positions;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("\"random\" or a list of [x, y] positions")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Positions, E> {
                if v == "random" {
                    Ok(Positions::Random)
                } else {
                    Err(E::custom(format!(
                        "positions must be \"random\" or a list of [x, y] positions, got \"{v}\""
                    )))
                }
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<Positions, A::Error> {
                let mut out = Vec::new();
                while let Some(p) = seq.next_element::<[f64; 2]>()? {
                    out.push(p);
                }
                Ok(Positions::Explicit(out))
            }
        }
        d.deserialize_any(V)
    }
}

/// `[environment]`: a box or a convex polygon.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// `box = [x0, y0, x1, y1]`.
    #[serde(rename = "box", default, skip_serializing_if = "Option::is_none")]
    pub bbox: Option<[f64; 4]>,
    /// `polygon = [[x, y], ...]`, counter-clockwise and convex.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygon: Option<Vec<[f64; 2]>>,
}

/// `[robots]`: count, initial positions, initial weights, health.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotsSpec {
    /// Number of robots n (at least 1).
    pub n: usize,
    /// Initial positions (default `"random"`).
    #[serde(default)]
    pub positions: Positions,
    /// Initial trust weights, n values.
    pub w0: Vec<f64>,
    /// Sensor health, n values.
    pub h: Vec<f64>,
}

fn one() -> f64 {
    1.0
}

fn yes() -> bool {
    true
}

/// `[control]`: law, gains, sensor scale, speed limit, limiter switch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControlSpec {
    /// Trust law (default `point`).
    #[serde(default = "default_law")]
    pub law: TrustLaw,
    /// Position gain k_p (default 1).
    #[serde(default = "one")]
    pub k_p: f64,
    /// Weight gain k_w (default 1).
    #[serde(default = "one")]
    pub k_w: f64,
    /// The quadratic sensor model's alpha (eq. 7; default 1).
    #[serde(default = "one")]
    pub alpha: f64,
    /// Optional speed limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_speed: Option<f64>,
    /// The vanishing-cell limiter (default on; see [`crate::model::robot`]).
    #[serde(default = "yes")]
    pub mass_floor: bool,
}

fn default_law() -> TrustLaw {
    TrustLaw::Point
}

impl Default for ControlSpec {
    fn default() -> Self {
        ControlSpec {
            law: TrustLaw::Point,
            k_p: 1.0,
            k_w: 1.0,
            alpha: 1.0,
            max_speed: None,
            mass_floor: true,
        }
    }
}

/// `[integration]`: method, step, duration, recording, convergence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegrationSpec {
    /// Integrator (default `euler`).
    #[serde(default)]
    pub method: Method,
    /// Time step, seconds (default 0.01).
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// End time, seconds (default 100).
    #[serde(default = "default_t_end")]
    pub t_end: f64,
    /// Recording interval, seconds (default 0.1). States are recorded at t = 0,
    /// every `record_interval` (rounded to a whole number of steps) and at the
    /// end.
    #[serde(default = "default_record")]
    pub record_interval: f64,
    /// Convergence tolerance on `max |p_i - C_Wi|` and, for the adaptive laws,
    /// on the spread of `w - h` (default 1e-3).
    #[serde(default = "default_tol")]
    pub tolerance: f64,
    /// Stop as soon as the tolerance is met (default false).
    #[serde(default)]
    pub stop_at_convergence: bool,
}

fn default_dt() -> f64 {
    0.01
}
fn default_t_end() -> f64 {
    100.0
}
fn default_record() -> f64 {
    0.1
}
fn default_tol() -> f64 {
    1e-3
}

impl Default for IntegrationSpec {
    fn default() -> Self {
        IntegrationSpec {
            method: Method::Euler,
            dt: default_dt(),
            t_end: default_t_end(),
            record_interval: default_record(),
            tolerance: default_tol(),
            stop_at_convergence: false,
        }
    }
}

/// A whole scenario file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The scenario's name (used for the default output folder).
    pub name: String,
    /// A one-line description.
    #[serde(default)]
    pub description: String,
    /// Seed of the random placement (default 0).
    #[serde(default)]
    pub seed: u64,
    /// The environment Q.
    pub environment: EnvironmentSpec,
    /// The importance density phi (default uniform 1).
    #[serde(default)]
    pub density: DensitySpec,
    /// The robots.
    pub robots: RobotsSpec,
    /// The controller.
    #[serde(default)]
    pub control: ControlSpec,
    /// The integrator.
    #[serde(default)]
    pub integration: IntegrationSpec,
}

/// Command-line overrides of a scenario's values.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overrides {
    /// `--law`.
    pub law: Option<TrustLaw>,
    /// `--t-end`.
    pub t_end: Option<f64>,
    /// `--dt`.
    pub dt: Option<f64>,
    /// `--seed`.
    pub seed: Option<u64>,
}

/// The built-in scenarios: `(name, TOML text)`; the files are in
/// `src/simulation/builtin/`.
pub const BUILTINS: [(&str, &str); 3] = [
    ("paper-a", include_str!("builtin/paper-a.toml")),
    ("paper-b", include_str!("builtin/paper-b.toml")),
    ("paper-c", include_str!("builtin/paper-c.toml")),
];

/// The line (1-based) where `key` is assigned inside `[table]` (`table = ""`
/// for top-level keys), found by scanning the text.
fn find_line(source: &str, table: &str, key: &str) -> Option<usize> {
    let mut current = String::new();
    for (k, raw) in source.lines().enumerate() {
        let line = raw.trim();
        if let Some(rest) = line.strip_prefix('[') {
            if !rest.starts_with('[') {
                if let Some(name) = rest.split(']').next() {
                    current = name.trim().to_string();
                    continue;
                }
            }
        }
        if current == table {
            if let Some(rest) = line.strip_prefix(key) {
                if rest.trim_start().starts_with('=') {
                    return Some(k + 1);
                }
            }
        }
    }
    None
}

/// A scenario made ready to run: the environment, density, initial state and
/// simulator.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The scenario (with every override applied).
    pub scenario: Scenario,
    /// The environment Q.
    pub environment: ConvexPolygon,
    /// The state at t = 0 (for `oracle`, the weights are the health values).
    pub initial: SwarmState,
    /// The simulator.
    pub simulator: Simulator,
    /// Number of steps to take.
    pub steps: u64,
    /// Record every this many steps.
    pub record_stride: u64,
}

impl Scenario {
    /// The names of the built-in scenarios.
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTINS.iter().map(|(n, _)| *n).collect()
    }

    /// The TOML text of a built-in scenario.
    pub fn builtin_toml(name: &str) -> Option<&'static str> {
        BUILTINS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
    }

    /// A built-in scenario by name.
    pub fn builtin(name: &str) -> Result<Scenario, ScenarioError> {
        let text = Scenario::builtin_toml(name).ok_or_else(|| ScenarioError::Unknown {
            name: name.to_string(),
            available: Scenario::builtin_names().join(", "),
        })?;
        Scenario::from_toml_str(text, name, None)
    }

    /// A built-in name, or else the path of a TOML file.
    pub fn load(name_or_path: &str) -> Result<Scenario, ScenarioError> {
        if Scenario::builtin_toml(name_or_path).is_some() {
            return Scenario::builtin(name_or_path);
        }
        let path = Path::new(name_or_path);
        if path.exists() {
            return Scenario::from_file(path);
        }
        let looks_like_file = name_or_path.ends_with(".toml")
            || name_or_path.contains('/')
            || name_or_path.contains(std::path::MAIN_SEPARATOR);
        if looks_like_file {
            Err(ScenarioError::Io {
                path: name_or_path.to_string(),
                message: "no such file".into(),
            })
        } else {
            Err(ScenarioError::Unknown {
                name: name_or_path.to_string(),
                available: Scenario::builtin_names().join(", "),
            })
        }
    }

    /// Reads and validates a scenario file; a raster density's relative path is
    /// made absolute (relative to the file's folder).
    pub fn from_file(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let base = path
            .parent()
            .map(|p| {
                if p.as_os_str().is_empty() {
                    Path::new(".")
                } else {
                    p
                }
            })
            .map(|p| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf()));
        Scenario::from_toml_str(&text, &path.display().to_string(), base.as_deref())
    }

    /// Parses and validates scenario text. `origin` names it in errors;
    /// `base_dir` resolves a raster density's relative path.
    pub fn from_toml_str(
        text: &str,
        origin: &str,
        base_dir: Option<&Path>,
    ) -> Result<Scenario, ScenarioError> {
        let mut s: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            origin: origin.to_string(),
            message: e.to_string(),
        })?;
        if let DensitySpec::Raster { path, .. } = &mut s.density {
            if path.is_relative() {
                if let Some(base) = base_dir {
                    *path = base.join(&*path);
                }
            }
        }
        s.validate_with(origin, Some(text))?;
        Ok(s)
    }

    /// The scenario as a TOML document (parses back to an equal scenario).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a validated scenario serializes to TOML")
    }

    /// Applies command-line overrides and re-validates.
    pub fn apply_overrides(&mut self, o: &Overrides) -> Result<(), ScenarioError> {
        if let Some(law) = o.law {
            self.control.law = law;
        }
        if let Some(t) = o.t_end {
            self.integration.t_end = t;
        }
        if let Some(dt) = o.dt {
            self.integration.dt = dt;
        }
        if let Some(seed) = o.seed {
            self.seed = seed;
        }
        self.validate_with("command line", None)
    }

    /// Checks every value (see the module documentation).
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.validate_with(&self.name, None)
    }

    fn validate_with(&self, origin: &str, source: Option<&str>) -> Result<(), ScenarioError> {
        let err = |table: &str, key: &str, message: String| {
            let line = source.and_then(|s| find_line(s, table, key));
            let field = if table.is_empty() {
                key.to_string()
            } else {
                format!("{table}.{key}")
            };
            ScenarioError::Invalid {
                origin: origin.to_string(),
                line,
                field,
                message,
            }
        };
        if self.name.trim().is_empty() {
            return Err(err("", "name", "must not be empty".into()));
        }
        if self.seed > i64::MAX as u64 {
            return Err(err("", "seed", format!("must be at most {}", i64::MAX)));
        }
        let env = self
            .environment_polygon()
            .map_err(|(key, m)| err("environment", key, m))?;

        let r = &self.robots;
        if r.n == 0 {
            return Err(err("robots", "n", "must be at least 1, got 0".into()));
        }
        for (key, v) in [("w0", &r.w0), ("h", &r.h)] {
            if v.len() != r.n {
                return Err(err(
                    "robots",
                    key,
                    format!("has {} values, expected n = {}", v.len(), r.n),
                ));
            }
            if let Some(k) = v.iter().position(|x| !x.is_finite()) {
                return Err(err("robots", key, format!("value {k} is not finite")));
            }
        }
        if let Positions::Explicit(ps) = &r.positions {
            if ps.len() != r.n {
                return Err(err(
                    "robots",
                    "positions",
                    format!("has {} positions, expected n = {}", ps.len(), r.n),
                ));
            }
            for (k, p) in ps.iter().enumerate() {
                let v = Vec2::from(*p);
                if !v.is_finite() || !env.contains(v) {
                    return Err(err(
                        "robots",
                        "positions",
                        format!(
                            "position {k} = [{}, {}] is outside the environment Q",
                            p[0], p[1]
                        ),
                    ));
                }
            }
        }

        let c = &self.control;
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !positive(c.k_p) {
            return Err(err(
                "control",
                "k_p",
                format!("must be positive, got {}", c.k_p),
            ));
        }
        if !(c.k_w.is_finite() && c.k_w >= 0.0) {
            return Err(err(
                "control",
                "k_w",
                format!("must be non-negative, got {}", c.k_w),
            ));
        }
        if !positive(c.alpha) {
            return Err(err(
                "control",
                "alpha",
                format!("must be positive, got {}", c.alpha),
            ));
        }
        if let Some(s) = c.max_speed {
            if !positive(s) {
                return Err(err(
                    "control",
                    "max_speed",
                    format!("must be positive, got {s}"),
                ));
            }
        }

        let i = &self.integration;
        if !positive(i.dt) {
            return Err(err(
                "integration",
                "dt",
                format!("must be positive, got {}", i.dt),
            ));
        }
        if !positive(i.t_end) {
            return Err(err(
                "integration",
                "t_end",
                format!("must be positive, got {}", i.t_end),
            ));
        }
        if !positive(i.record_interval) {
            return Err(err(
                "integration",
                "record_interval",
                format!("must be positive, got {}", i.record_interval),
            ));
        }
        if !positive(i.tolerance) {
            return Err(err(
                "integration",
                "tolerance",
                format!("must be positive, got {}", i.tolerance),
            ));
        }
        if c.k_p * i.dt > 1.0 {
            return Err(err(
                "integration",
                "dt",
                format!(
                    "is too large: k_p * dt = {} must be at most 1 (so that each step stays inside Q)",
                    c.k_p * i.dt
                ),
            ));
        }
        let steps = i.t_end / i.dt;
        if steps > 1e9 {
            return Err(err(
                "integration",
                "dt",
                format!(
                    "gives {steps:.3e} steps for t_end = {}; at most 1e9",
                    i.t_end
                ),
            ));
        }
        if let Err(e) = self.density.build(&env, None) {
            return Err(match e {
                DensityError::Field { field, message } => {
                    // `density.components[1].sigma` is written on the line of
                    // `components`; `density.value` on the line of `value`.
                    let key = field
                        .strip_prefix("density.")
                        .unwrap_or("kind")
                        .split(['.', '['])
                        .next()
                        .unwrap_or("kind")
                        .to_string();
                    let mut e = err("density", &key, message);
                    if let ScenarioError::Invalid { field: f, .. } = &mut e {
                        *f = field;
                    }
                    e
                }
                other => err("density", "path", other.to_string()),
            });
        }
        Ok(())
    }

    /// The environment polygon Q; the error names the key at fault.
    pub fn environment_polygon(&self) -> Result<ConvexPolygon, (&'static str, String)> {
        match (&self.environment.bbox, &self.environment.polygon) {
            (Some(b), None) => {
                ConvexPolygon::rectangle(b[0], b[1], b[2], b[3]).map_err(|e| ("box", e.to_string()))
            }
            (None, Some(p)) => ConvexPolygon::new(p.iter().map(|&v| Vec2::from(v)).collect())
                .map_err(|e| ("polygon", e.to_string())),
            (Some(_), Some(_)) => Err(("box", "and `polygon` are both given; give one".into())),
            (None, None) => Err(("box", "is missing: give `box` or `polygon`".into())),
        }
    }

    /// Builds everything a run needs. The scenario must be valid.
    pub fn prepare(&self) -> Result<Setup, ScenarioError> {
        self.validate()?;
        let environment =
            self.environment_polygon()
                .map_err(|(key, message)| ScenarioError::Invalid {
                    origin: self.name.clone(),
                    line: None,
                    field: format!("environment.{key}"),
                    message,
                })?;
        let density =
            self.density
                .build(&environment, None)
                .map_err(|e| ScenarioError::Invalid {
                    origin: self.name.clone(),
                    line: None,
                    field: "density".into(),
                    message: e.to_string(),
                })?;
        let positions = match &self.robots.positions {
            Positions::Explicit(ps) => ps.iter().map(|&p| Vec2::from(p)).collect(),
            Positions::Random => random_positions(&environment, self.robots.n, self.seed),
        };
        let health = self.robots.h.clone();
        let weights = if self.control.law == TrustLaw::Oracle {
            health.clone()
        } else {
            self.robots.w0.clone()
        };
        let initial = SwarmState {
            t: 0.0,
            step: 0,
            positions,
            weights,
            health,
        };
        let i = &self.integration;
        let c = &self.control;
        let simulator = Simulator {
            environment: environment.clone(),
            density,
            sensor: Arc::new(Quadratic { alpha: c.alpha }),
            control: ControlParams {
                k_p: c.k_p,
                k_w: c.k_w,
                max_speed: c.max_speed,
                law: c.law,
                mass_floor: c.mass_floor,
            },
            method: i.method,
            dt: i.dt,
        };
        let steps = ((i.t_end / i.dt) - 1e-9).ceil().max(1.0) as u64;
        let record_stride = ((i.record_interval / i.dt).round() as u64).max(1);
        Ok(Setup {
            scenario: self.clone(),
            environment,
            initial,
            simulator,
            steps,
            record_stride,
        })
    }
}

/// `n` points uniform in `env`: a `ChaCha8Rng` from `seed`, uniform in the
/// bounding box, kept when inside.
pub fn random_positions(env: &ConvexPolygon, n: usize, seed: u64) -> Vec<Vec2> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (lo, hi) = env.bounding_box();
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let x = lo.x + (hi.x - lo.x) * rng.gen::<f64>();
        let y = lo.y + (hi.y - lo.y) * rng.gen::<f64>();
        let p = Vec2::new(x, y);
        if env.contains(p) {
            out.push(p);
        }
    }
    out
}

/// The default output folder of a scenario: `out/NAME`.
pub fn default_out_dir(name: &str) -> PathBuf {
    PathBuf::from("out").join(name)
}
