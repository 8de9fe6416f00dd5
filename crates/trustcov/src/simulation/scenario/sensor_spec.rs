//! `[sensor]`: which sensor model the robots have, and the checks of the
//! robustness tables (`[sensor]`, `[[adversary]]`, `control.resilient_f`).
//!
//! ```toml
//! [sensor]
//! model = "quadratic"     # quadratic (eq. 7, default) | noisy | drift | power
//! alpha = 1.0             # eq. 7's alpha (or control.alpha; not both, different)
//! # sigma = 0.1           # noisy: standard deviation of the reading noise
//! # exponent = 3.0        # power: gamma = -alpha (|q - p|^exponent - h)
//! [[sensor.drift]]        # drift: one entry per drifting robot
//! robot = 1
//! step = { t = 30.0, h = 0.2 }
//! # creep = { rate = -0.01, from = 10.0, min = 0.0 }
//! ```

use super::error::ScenarioError;
use super::limits::{fmt_num, MAX_WEIGHT};
use super::lines::find_line;
use super::schema::Scenario;
use crate::model::sensors::{Drift, HealthSchedule, Noisy, Power};
use crate::model::{Quadratic, SensorModel, TrustLaw};
use crate::simulation::adversary::{self, Adversaries};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// The sensor models a scenario can choose.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SensorKind {
    /// Eq. (7).
    #[default]
    Quadratic,
    /// Eq. (7) plus Gaussian noise ([`Noisy`]).
    Noisy,
    /// Eq. (7) with health schedules ([`Drift`]).
    Drift,
    /// `-alpha (|q - p|^e - h)` ([`Power`]).
    Power,
}

impl SensorKind {
    /// The model's name as written in files.
    pub fn name(self) -> &'static str {
        match self {
            SensorKind::Quadratic => "quadratic",
            SensorKind::Noisy => "noisy",
            SensorKind::Drift => "drift",
            SensorKind::Power => "power",
        }
    }
}

/// `[sensor]` as written.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSpec {
    /// The model (default `quadratic`).
    #[serde(default)]
    pub model: SensorKind,
    /// Eq. (7)'s alpha (default `control.alpha`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// `noisy`: the noise's standard deviation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<f64>,
    /// `power`: the distance exponent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub exponent: Option<f64>,
    /// `drift`: `[[sensor.drift]]`, the drifting robots.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub drift: Vec<DriftSpec>,
}

/// One `[[sensor.drift]]` entry: a robot and its schedule (`step` or `creep`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriftSpec {
    /// The robot (0-based).
    pub robot: usize,
    /// `step = { t, h }`: health `h` from time `t` on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step: Option<StepSpec>,
    /// `creep = { rate, from, min }`: linear change from `from` on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub creep: Option<CreepSpec>,
}

/// `step = { t = 30.0, h = 0.2 }`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepSpec {
    /// Switching time, seconds.
    pub t: f64,
    /// Health from then on.
    pub h: f64,
}

/// `creep = { rate = -0.01, from = 10.0, min = 0.0 }`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CreepSpec {
    /// Health change per second.
    pub rate: f64,
    /// Start time, seconds (default 0).
    #[serde(default)]
    pub from: f64,
    /// Floor of the health (default 0).
    #[serde(default)]
    pub min: f64,
}

/// A creep's health at the end of the run must stay within
/// [`MAX_WEIGHT`], like every other health: a rising creep has no ceiling of
/// its own, so the end value is checked against the run's `t_end`.
fn creep_stays_in_range(robot: usize, h0: f64, c: CreepSpec, t_end: f64) -> Result<(), String> {
    let end = (h0 + c.rate * (t_end - c.from).max(0.0)).max(c.min);
    if end.is_finite() && end.abs() <= MAX_WEIGHT {
        return Ok(());
    }
    Err(format!(
        "takes robot {robot}'s health from {} to {} by t_end = {}; |h| must stay at most {} \
         (lower `rate` or the run's t_end)",
        fmt_num(h0),
        fmt_num(end),
        fmt_num(t_end),
        fmt_num(MAX_WEIGHT)
    ))
}

/// True when `alpha` is the default (1): `control.alpha` is then not written
/// when a scenario is serialized.
pub fn is_default_alpha(alpha: &f64) -> bool {
    *alpha == Quadratic::default().alpha
}

/// Largest accepted noise sigma.
const MAX_SIGMA: f64 = 1e6;

/// Largest F the resilient law accepts on any neighbor graph: W-MSR needs
/// every honest robot to have at least `2F + 1` neighbors, and the neighbor
/// graph of a power diagram is planar, so some robot has at most 5.
pub const MAX_RESILIENT_F: usize = 2;

/// What the robustness tables build.
pub struct Robust {
    /// The sensor model.
    pub sensor: Arc<dyn SensorModel>,
    /// The misbehaving robots.
    pub adversaries: Adversaries,
}

/// Checks `[sensor]`, `[[adversary]]` and `control.resilient_f` of `s`
/// (whose resolved health values are `h`) and builds the sensor model and
/// the adversaries. Errors name the field and, when `source` is known, its
/// line.
pub fn check(
    s: &Scenario,
    h: &[f64],
    origin: &str,
    source: Option<&str>,
) -> Result<Robust, ScenarioError> {
    let invalid = |table: &str, key: &str, message: String| ScenarioError::Invalid {
        origin: origin.to_string(),
        line: source
            .and_then(|src| find_line(src, table, key).or_else(|| find_line(src, table, ""))),
        field: format!("{table}.{key}"),
        message,
    };
    let n = h.len();
    if s.control.law == TrustLaw::Resilient {
        let f = s.control.resilient_f;
        if f > MAX_RESILIENT_F || 2 * f + 1 > n.saturating_sub(1) {
            return Err(invalid(
                "control",
                "resilient_f",
                format!(
                    "is {f}: the resilient law needs every robot to have at least 2F + 1 = {} neighbors, \
                     impossible with {n} robots{}; use F <= {}",
                    2 * f + 1,
                    if f > MAX_RESILIENT_F { " (a power diagram's neighbor graph is planar: some robot has at most 5 neighbors)" } else { "" },
                    MAX_RESILIENT_F.min(n.saturating_sub(2) / 2)
                ),
            ));
        }
    }
    let adversaries = adversary::check(&s.adversary, n, origin, source)?;
    let spec = s.sensor.clone().unwrap_or_default();
    let alpha = match spec.alpha {
        Some(a) => {
            let control_written = source
                .is_some_and(|src| find_line(src, "control", "alpha").is_some())
                || !is_default_alpha(&s.control.alpha);
            if control_written && a != s.control.alpha {
                return Err(invalid(
                    "sensor",
                    "alpha",
                    format!(
                        "is {a} but `control.alpha` is {}; give alpha in one place",
                        s.control.alpha
                    ),
                ));
            }
            a
        }
        None => s.control.alpha,
    };
    if !(alpha.is_finite() && alpha > 0.0) {
        return Err(invalid(
            "sensor",
            "alpha",
            format!("must be positive, got {alpha}"),
        ));
    }
    let base = Quadratic { alpha };
    let not_for = |key: &str, given: bool| -> Result<(), ScenarioError> {
        if given {
            Err(invalid(
                "sensor",
                key,
                format!("does not apply to model = \"{}\"", spec.model.name()),
            ))
        } else {
            Ok(())
        }
    };
    let needs = |key: &str| {
        invalid(
            "sensor",
            "model",
            format!("\"{}\" needs `{key}`", spec.model.name()),
        )
    };
    if spec.model != SensorKind::Noisy {
        not_for("sigma", spec.sigma.is_some())?;
    }
    if spec.model != SensorKind::Power {
        not_for("exponent", spec.exponent.is_some())?;
    }
    if spec.model != SensorKind::Drift && !spec.drift.is_empty() {
        return Err(invalid(
            "sensor.drift[0]",
            "robot",
            format!(
                "[[sensor.drift]] does not apply to model = \"{}\" (use model = \"drift\")",
                spec.model.name()
            ),
        ));
    }
    let sensor: Arc<dyn SensorModel> = match spec.model {
        SensorKind::Quadratic => Arc::new(base),
        SensorKind::Noisy => {
            let sigma = spec.sigma.ok_or_else(|| needs("sigma"))?;
            if !(sigma.is_finite() && (0.0..=MAX_SIGMA).contains(&sigma)) {
                return Err(invalid(
                    "sensor",
                    "sigma",
                    format!("must be between 0 and {MAX_SIGMA:e}, got {sigma}"),
                ));
            }
            Arc::new(Noisy {
                base,
                sigma,
                seed: s.seed,
            })
        }
        SensorKind::Power => {
            let e = spec.exponent.ok_or_else(|| needs("exponent"))?;
            if !(e.is_finite() && e > 0.0 && e <= 16.0) {
                return Err(invalid(
                    "sensor",
                    "exponent",
                    format!("must be in (0, 16], got {e}"),
                ));
            }
            Arc::new(Power { alpha, exponent: e })
        }
        SensorKind::Drift => {
            if spec.drift.is_empty() {
                return Err(needs("[[sensor.drift]] entries"));
            }
            let mut schedules = Vec::new();
            for (k, d) in spec.drift.iter().enumerate() {
                let table = format!("sensor.drift[{k}]");
                if d.robot >= n {
                    return Err(invalid(
                        &table,
                        "robot",
                        format!(
                            "is {}, but the scenario has {n} robots (numbered 0 to {})",
                            d.robot,
                            n - 1
                        ),
                    ));
                }
                if schedules.iter().any(|(r, _)| *r == d.robot) {
                    return Err(invalid(
                        &table,
                        "robot",
                        format!("robot {} already drifts", d.robot),
                    ));
                }
                let finite = |key: &str, x: f64, nonneg: bool| {
                    if x.is_finite() && x.abs() <= MAX_WEIGHT && (!nonneg || x >= 0.0) {
                        Ok(())
                    } else {
                        Err(invalid(
                            &table,
                            key,
                            format!(
                                "must be finite{}, got {x}",
                                if nonneg { " and non-negative" } else { "" }
                            ),
                        ))
                    }
                };
                let schedule = match (d.step, d.creep) {
                    (Some(st), None) => {
                        finite("step", st.t, true)?;
                        finite("step", st.h, true)?;
                        HealthSchedule::Step { t: st.t, h: st.h }
                    }
                    (None, Some(c)) => {
                        finite("creep", c.rate, false)?;
                        finite("creep", c.from, true)?;
                        finite("creep", c.min, true)?;
                        creep_stays_in_range(d.robot, h[d.robot], c, s.integration.t_end)
                            .map_err(|m| invalid(&table, "creep", m))?;
                        HealthSchedule::Creep {
                            rate: c.rate,
                            from: c.from,
                            min: c.min,
                        }
                    }
                    _ => return Err(invalid(
                        &table,
                        "robot",
                        "needs exactly one of `step = { t, h }` and `creep = { rate, from, min }`"
                            .into(),
                    )),
                };
                schedules.push((d.robot, schedule));
            }
            Arc::new(Drift {
                base,
                initial: h.to_vec(),
                schedules,
            })
        }
    };
    Ok(Robust {
        sensor,
        adversaries,
    })
}
