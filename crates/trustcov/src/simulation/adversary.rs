//! Robots that misbehave (`[[adversary]]` in a scenario file).
//!
//! An adversary is an ordinary robot running the ordinary controller, except
//! from its `start` time on:
//! - `inflate`: the readings it reports to its neighbors are
//!   `factor * gamma + offset` (its own controller uses its true readings);
//! - `constant`: it reports `value` at every point, whatever it measures;
//! - `weight-grab`: it adds `rate` to its own weight rate `w_dot`, so its cell
//!   grows at its neighbors' expense.
//!
//! The simulator applies the first two in its neighbor reports
//! ([`crate::simulation::engine`]) and the third to the robot's update.
//!
//! ```toml
//! [[adversary]]
//! robot = 3                # 0-based
//! kind = "inflate"         # inflate | constant | weight-grab
//! offset = 0.5             # inflate: offset and/or factor (default 0 and 1)
//! # factor = 2.0
//! # value = 5.0            # constant: the reported value (required, no default)
//! # rate = 0.05            # weight-grab: per second (required, no default)
//! start = 10.0             # seconds (default 0)
//! ```

use super::scenario::lines::find_line;
use super::scenario::ScenarioError;
use serde::{Deserialize, Serialize};

/// What an adversary does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AdversaryKind {
    /// Reports `factor * gamma + offset`.
    Inflate,
    /// Reports a fixed value.
    Constant,
    /// Adds `rate` to its own weight rate.
    WeightGrab,
}

impl AdversaryKind {
    /// The kind's name as written in files.
    pub fn name(self) -> &'static str {
        match self {
            AdversaryKind::Inflate => "inflate",
            AdversaryKind::Constant => "constant",
            AdversaryKind::WeightGrab => "weight-grab",
        }
    }
}

/// One `[[adversary]]` entry as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdversarySpec {
    /// The misbehaving robot (0-based).
    pub robot: usize,
    /// What it does.
    pub kind: AdversaryKind,
    /// When it starts, seconds (default 0).
    #[serde(default)]
    pub start: f64,
    /// `inflate`: added to every reported reading (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub offset: Option<f64>,
    /// `inflate`: multiplies every reported reading (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub factor: Option<f64>,
    /// `constant`: the value reported (required for that kind).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    /// `weight-grab`: added to its own `w_dot`, per second.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate: Option<f64>,
}

/// What a misbehaving robot does, once validated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Behavior {
    /// Reports `factor * gamma + offset`.
    Inflate {
        /// Multiplies the reading.
        factor: f64,
        /// Added to the reading.
        offset: f64,
    },
    /// Reports `value`.
    Constant {
        /// The value reported.
        value: f64,
    },
    /// Adds `rate` to its own weight rate.
    WeightGrab {
        /// Per second.
        rate: f64,
    },
}

/// One misbehaving robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Adversary {
    /// The robot (0-based).
    pub robot: usize,
    /// From this time on, seconds.
    pub start: f64,
    /// What it does.
    pub behavior: Behavior,
}

/// The misbehaving robots of a run (empty: everybody is honest).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Adversaries(pub Vec<Adversary>);

impl Adversaries {
    /// True when nobody misbehaves.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    fn active(&self, robot: usize, t: f64) -> Option<&Adversary> {
        self.0.iter().find(|a| a.robot == robot && t >= a.start)
    }

    /// True when `robot` is listed as an adversary (at any time).
    pub fn contains(&self, robot: usize) -> bool {
        self.0.iter().any(|a| a.robot == robot)
    }

    /// The reading robot `robot` reports at time `t` when it measured `r`.
    pub fn report(&self, robot: usize, t: f64, r: f64) -> f64 {
        match self.active(robot, t).map(|a| a.behavior) {
            Some(Behavior::Inflate { factor, offset }) => factor * r + offset,
            Some(Behavior::Constant { value }) => value,
            _ => r,
        }
    }

    /// The edge integral robot `robot` reports at time `t` when it measured
    /// `integral` along a segment of length `len`.
    pub fn report_integral(&self, robot: usize, t: f64, integral: f64, len: f64) -> f64 {
        match self.active(robot, t).map(|a| a.behavior) {
            Some(Behavior::Inflate { factor, offset }) => factor * integral + offset * len,
            Some(Behavior::Constant { value }) => value * len,
            _ => integral,
        }
    }

    /// The extra weight rate robot `robot` gives itself at time `t`.
    pub fn weight_grab(&self, robot: usize, t: f64) -> f64 {
        match self.active(robot, t).map(|a| a.behavior) {
            Some(Behavior::WeightGrab { rate }) => rate,
            _ => 0.0,
        }
    }
}

/// Largest accepted magnitude of an adversary's numbers.
const MAX_VALUE: f64 = 1e6;

/// Checks the `[[adversary]]` entries of a scenario with `n` robots and
/// builds them; errors name the field and the line (`adversary[k]`).
pub fn check(
    specs: &[AdversarySpec],
    n: usize,
    origin: &str,
    source: Option<&str>,
) -> Result<Adversaries, ScenarioError> {
    let mut out = Vec::new();
    for (k, a) in specs.iter().enumerate() {
        let table = format!("adversary[{k}]");
        let err = |key: &str, message: String| ScenarioError::Invalid {
            origin: origin.to_string(),
            line: source
                .and_then(|s| find_line(s, &table, key).or_else(|| find_line(s, &table, ""))),
            field: format!("{table}.{key}"),
            message,
        };
        if a.robot >= n {
            return Err(err(
                "robot",
                format!(
                    "is {}, but the scenario has {n} robots (numbered 0 to {})",
                    a.robot,
                    n - 1
                ),
            ));
        }
        if specs[..k].iter().any(|b| b.robot == a.robot) {
            return Err(err(
                "robot",
                format!("robot {} is already an adversary", a.robot),
            ));
        }
        if !(a.start.is_finite() && a.start >= 0.0) {
            return Err(err(
                "start",
                format!("must be a non-negative time, got {}", a.start),
            ));
        }
        let number = |key: &str, v: Option<f64>| -> Result<Option<f64>, ScenarioError> {
            match v {
                Some(x) if !(x.is_finite() && x.abs() <= MAX_VALUE) => Err(err(
                    key,
                    format!("must be finite and at most {MAX_VALUE:e} in magnitude, got {x}"),
                )),
                _ => Ok(v),
            }
        };
        let offset = number("offset", a.offset)?;
        let factor = number("factor", a.factor)?;
        let value = number("value", a.value)?;
        let rate = number("rate", a.rate)?;
        // The keys each kind reads; any other one given is an error.
        let uses: &[&str] = match a.kind {
            AdversaryKind::Inflate => &["offset", "factor"],
            AdversaryKind::Constant => &["value"],
            AdversaryKind::WeightGrab => &["rate"],
        };
        let given = [
            ("offset", offset),
            ("factor", factor),
            ("value", value),
            ("rate", rate),
        ];
        if let Some((key, _)) = given
            .iter()
            .find(|(key, v)| v.is_some() && !uses.contains(key))
        {
            return Err(err(
                key,
                format!("does not apply to kind = \"{}\"", a.kind.name()),
            ));
        }
        let needs = |v: Option<f64>, what: &str| {
            v.ok_or_else(|| err("kind", format!("\"{}\" needs {what}", a.kind.name())))
        };
        let behavior = match a.kind {
            AdversaryKind::Inflate => {
                needs(offset.or(factor), "`offset` and/or `factor`")?;
                Behavior::Inflate {
                    factor: factor.unwrap_or(1.0),
                    offset: offset.unwrap_or(0.0),
                }
            }
            AdversaryKind::Constant => Behavior::Constant {
                value: needs(value, "`value`")?,
            },
            AdversaryKind::WeightGrab => Behavior::WeightGrab {
                rate: needs(rate, "`rate`")?,
            },
        };
        out.push(Adversary {
            robot: a.robot,
            start: a.start,
            behavior,
        });
    }
    Ok(Adversaries(out))
}
