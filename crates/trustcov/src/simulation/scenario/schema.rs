//! The tables of a scenario file, as Rust types. Unknown keys are errors;
//! lists of fixed length (`box`, vertices, positions) refuse extra values.

use super::de;
use super::output_spec::OutputSpec;
use super::placement::Positions;
use super::prepare::Loaded;
use super::values::{RobotSet, Values};
use crate::density::DensitySpec;
use crate::model::{ControlParams, Quadratic, TrustLaw};
use crate::simulation::engine::Method;
use serde::{Deserialize, Serialize};

/// `[environment]`: a box or a convex polygon.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnvironmentSpec {
    /// `box = [x0, y0, x1, y1]`.
    #[serde(
        rename = "box",
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "de::box4"
    )]
    pub bbox: Option<[f64; 4]>,
    /// `polygon = [[x, y], ...]`, counter-clockwise and convex.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "de::polygon"
    )]
    pub polygon: Option<Vec<[f64; 2]>>,
}

/// `[robots]`: count, initial positions, initial weights, health, and
/// per-robot overrides.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotsSpec {
    /// Number of robots n (at least 1).
    pub n: usize,
    /// Initial positions (default `"random"`).
    #[serde(default)]
    pub positions: Positions,
    /// Initial trust weights: one value, n values or a distribution.
    pub w0: Values,
    /// Sensor health: one value, n values or a distribution.
    pub h: Values,
    /// `[[robots.set]]`: per-robot overrides, 0-based, applied in order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub set: Vec<RobotSet>,
}

/// `[control]`: law, gains, sensor scale, speed limit, limiter switch. A
/// missing key takes its value from [`ControlParams::default`] (and alpha from
/// [`Quadratic::default`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControlSpec {
    /// Trust law (default `point`).
    pub law: TrustLaw,
    /// Position gain k_p (default 1).
    pub k_p: f64,
    /// Weight gain k_w (default 1).
    pub k_w: f64,
    /// The quadratic sensor model's alpha (eq. 7; default 1). `[sensor]`
    /// `alpha` says the same; giving both with different values is an error.
    #[serde(skip_serializing_if = "super::sensor_spec::is_default_alpha")]
    pub alpha: f64,
    /// Optional speed limit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_speed: Option<f64>,
    /// The vanishing-cell limiter (default on; see [`crate::model::robot`]).
    pub mass_floor: bool,
    /// `law = "resilient"`: W-MSR's F, how many of the largest and of the
    /// smallest neighbor differences each robot may drop (default 1).
    pub resilient_f: usize,
    /// `law = "heavy-ball"`: the momentum beta, `0 <= beta < 1` (default
    /// [`crate::model::DEFAULT_MOMENTUM`]); written out only when changed.
    #[serde(skip_serializing_if = "is_default_momentum")]
    pub momentum: f64,
}

fn is_default_momentum(beta: &f64) -> bool {
    *beta == crate::model::DEFAULT_MOMENTUM
}

impl Default for ControlSpec {
    fn default() -> Self {
        let c = ControlParams::default();
        ControlSpec {
            law: c.law,
            k_p: c.k_p,
            k_w: c.k_w,
            alpha: Quadratic::default().alpha,
            max_speed: c.max_speed,
            mass_floor: c.mass_floor,
            resilient_f: c.resilient_f,
            momentum: c.momentum,
        }
    }
}

impl ControlSpec {
    /// The controller's parameters.
    pub fn params(&self) -> ControlParams {
        ControlParams {
            k_p: self.k_p,
            k_w: self.k_w,
            max_speed: self.max_speed,
            law: self.law,
            mass_floor: self.mass_floor,
            resilient_f: self.resilient_f,
            momentum: self.momentum,
        }
    }
}

/// `[integration]`: method, step, duration, recording, convergence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegrationSpec {
    /// Integrator (default `euler`).
    pub method: Method,
    /// Time step, seconds (default 0.01).
    pub dt: f64,
    /// End time, seconds (default 100).
    pub t_end: f64,
    /// Recording interval, seconds (default 0.1). States are recorded at t = 0,
    /// every `record_interval` (rounded to a whole number of steps) and at the
    /// end.
    pub record_interval: f64,
    /// Convergence tolerance on `max |p_i - C_Wi|` and, for the adaptive laws,
    /// on the spread of `w - h` (default 1e-3).
    pub tolerance: f64,
    /// Stop as soon as the tolerance is met (default false).
    pub stop_at_convergence: bool,
}

impl Default for IntegrationSpec {
    fn default() -> Self {
        IntegrationSpec {
            method: Method::Euler,
            dt: 0.01,
            t_end: 100.0,
            record_interval: 0.1,
            tolerance: 1e-3,
            stop_at_convergence: false,
        }
    }
}

impl IntegrationSpec {
    /// The number of steps a run takes: `t_end / dt` rounded up (at least 1).
    pub fn steps(&self) -> u64 {
        ((self.t_end / self.dt) - 1e-9).ceil().max(1.0) as u64
    }

    /// Record every this many steps (`record_interval / dt`, rounded, at
    /// least 1).
    pub fn record_stride(&self) -> u64 {
        ((self.record_interval / self.dt).round() as u64).max(1)
    }
}

/// A whole scenario file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The scenario's name: a plain file name (it names the default output
    /// folder).
    pub name: String,
    /// A one-line description.
    #[serde(default)]
    pub description: String,
    /// Seed of the random placement and the drawn values (default 0).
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
    /// `[sensor]`: the sensor model (default: eq. 7 with `control.alpha`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor: Option<super::sensor_spec::SensorSpec>,
    /// `[[adversary]]`: misbehaving robots (default none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub adversary: Vec<crate::simulation::adversary::AdversarySpec>,
    /// `[output]`: what the run records (default: see [`OutputSpec`]).
    #[serde(default, skip_serializing_if = "OutputSpec::is_default")]
    pub output: OutputSpec,
    /// `[swarm]`: kept as written; read and validated by `trustcov swarm`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub swarm: Option<toml::Table>,
    /// `[faults]`: kept as written; read and validated by `trustcov swarm`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub faults: Option<toml::Table>,
    /// Files already read (raster density, positions CSV), shared by clones.
    #[serde(skip)]
    pub(super) loaded: Loaded,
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
