//! The TOML scenario format, its validation, and the built-in scenarios of the
//! paper (section 4).
//!
//! ```toml
//! name = "paper-a"                  # a plain file name: it names out/NAME
//! description = "..."
//! seed = 4                          # placement and drawn values (ChaCha8)
//! [environment]
//! box = [0.0, 0.0, 10.0, 10.0]      # or: polygon = [[x, y], ...] counter-clockwise
//! [density]
//! kind = "uniform"                  # or gaussian-mixture / raster (see DensitySpec)
//! [robots]
//! n = 10
//! positions = "random"              # or [[x, y], ...], "grid", { grid = [nx, ny] },
//!                                   # { cluster = [x, y], sigma = s }, { csv = "file.csv" }
//! w0 = 1.0                          # one value for all, n values, or a distribution
//! h = [1.0, 0.2, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
//! # h = { uniform = [0.2, 1.0] }    # or { normal = { mean = 0.6, sd = 0.2, min = 0.0 } }
//! [[robots.set]]                    # per-robot overrides; robots are numbered FROM 0
//! robot = 1                         # (the paper's "robot 2"); or robots = [1, 5],
//! h = 0.2                           # or robots = { first = 10, last = 19 }
//! [control]
//! law = "point"                     # point | boundary | fixed | oracle | resilient | heavy-ball
//! # momentum = 0.9                  # heavy-ball only: 0 <= beta < 1; Euler only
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
//! [output]
//! trajectory = "all"                # or "none", { sample = K }; default: all robots
//!                                   # when n <= 10000, else a sample of 1000
//! # [swarm] and [faults]: kept as written, read and validated by `trustcov swarm`
//! ```
//!
//! Unknown keys are errors. Syntax errors, type errors and lists of the wrong
//! length (`box` with 5 numbers, a position with 3) carry toml's line and
//! column; semantic errors (a vector of the wrong length, a robot outside Q,
//! `dt <= 0`, a robot index out of range, ...) name the field and the line
//! where the key is written. Numbers must lie in the ranges of [`limits`].
//!
//! Drawn values and positions come from `ChaCha8Rng` seeded with `seed`, one
//! stream per field ([`values`]), so adding a field changes nothing else.
//!
//! | module | holds |
//! |---|---|
//! | [`schema`] | the tables as types |
//! | [`values`] | per-robot values, distributions, `[[robots.set]]` |
//! | [`placement`] | initial positions |
//! | [`limits`] | the accepted ranges of numbers |
//! | [`mod@validate`] | the checks |
//! | [`lines`] | the line of a key, for messages |
//! | [`prepare`] | the [`Setup`] of a run, the files read once |
//! | [`builtin`] | `paper-a`, `paper-b`, `paper-c` |

pub mod builtin;
mod de;
pub mod error;
pub mod examples;
pub mod lines;
pub mod output_spec;
pub mod placement;
pub mod prepare;
pub mod schema;
pub mod sensor_spec;
pub mod validate;
pub mod values;

/// The accepted ranges of numbers, kept at [`crate::limits`] (the density and
/// geometry layers use them too); re-exported here for scenario code.
pub use crate::limits;
pub use builtin::{default_out_dir, BUILTINS};
pub use error::ScenarioError;
pub use output_spec::{OutputSpec, TrajectorySpec};
pub use placement::{random_positions, Positions};
pub use prepare::Setup;
pub use schema::{ControlSpec, EnvironmentSpec, IntegrationSpec, Overrides, RobotsSpec, Scenario};
pub use values::{Distribution, NormalSpec, RobotList, RobotSet, Values};

use crate::density::DensitySpec;
use crate::geometry::{ConvexPolygon, Vec2};
use std::path::Path;

impl Scenario {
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
                source: std::io::Error::new(std::io::ErrorKind::NotFound, "no such file"),
            })
        } else {
            Err(ScenarioError::Unknown {
                name: name_or_path.to_string(),
                available: Scenario::builtin_names().join(", "),
            })
        }
    }

    /// Reads and validates a scenario file; relative paths inside it (a raster
    /// density, a positions CSV) are made absolute (relative to the file's
    /// folder). Files it names are read here, once.
    pub fn from_file(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = crate::io::read_spec_text(path).map_err(|source| ScenarioError::Io {
            path: path.display().to_string(),
            source,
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
    /// `base_dir` resolves relative paths (raster density, positions CSV).
    pub fn from_toml_str(
        text: &str,
        origin: &str,
        base_dir: Option<&Path>,
    ) -> Result<Scenario, ScenarioError> {
        let mut s: Scenario = toml::from_str(text).map_err(|source| ScenarioError::Parse {
            origin: origin.to_string(),
            source: Box::new(source),
        })?;
        if let Some(base) = base_dir {
            if let DensitySpec::Raster { path, .. } = &mut s.density {
                if path.is_relative() {
                    *path = base.join(&*path);
                }
            }
            if let Positions::Csv(path) = &mut s.robots.positions {
                if path.is_relative() {
                    *path = base.join(&*path);
                }
            }
        }
        s.check_and_keep(origin, Some(text))?;
        Ok(s)
    }

    /// The scenario as a TOML document (parses back to an equal scenario).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a validated scenario serializes to TOML")
    }

    /// Applies command-line overrides and re-validates (files already read
    /// are not read again).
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
        self.check_and_keep("command line", None)
    }

    /// Checks every value (see the module documentation).
    pub fn validate(&self) -> Result<(), ScenarioError> {
        validate::check(self, &self.name, None).map(|_| ())
    }

    fn check_and_keep(&mut self, origin: &str, source: Option<&str>) -> Result<(), ScenarioError> {
        self.loaded = validate::check(self, origin, source)?.loaded;
        Ok(())
    }

    /// The number of steps a run of this scenario takes (`t_end / dt`
    /// rounded up), for callers that want to ask before a long run.
    pub fn steps(&self) -> u64 {
        self.integration.steps()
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

    /// Builds everything a run needs, reusing the files already read.
    pub fn prepare(&self) -> Result<Setup, ScenarioError> {
        prepare::prepare(self)
    }
}
