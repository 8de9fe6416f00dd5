//! The sweep file.
//!
//! ```toml
//! base = "paper-a"                 # built-in name or scenario file (relative to this file)
//! seeds = { from = 1, to = 100 }   # or a list: [1, 2, 3]
//! [set]                            # optional: values every run takes
//! t_end = 60.0
//! [grid]                           # every combination (keys in alphabetical order,
//! law = ["point", "resilient"]     # the first varying slowest)
//! sensor = ["quadratic", "noisy:0.05"]
//! adversary = ["none", "constant"]
//! [[case]]                         # and/or explicit conditions, each crossed
//! sensor = "drift"                 # with every grid combination
//! ```
//!
//! Parameters: `scenario` (a built-in name or file: replaces `base`), `law`,
//! `sensor` (`quadratic`, `noisy:SIGMA`, `power:EXPONENT`, `drift`), `sigma`
//! (the same as `noisy:SIGMA`), `adversary` (`none`, `inflate`, `constant`,
//! `weight-grab`: robot 3, see [`super::plan`]), `t_end`, `resilient_f`,
//! `momentum` (the `heavy-ball` law's beta).

use super::SweepError;
use crate::simulation::scenario::lines::find_line;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// `seeds = { from, to }` or a list.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Seeds {
    /// Every seed from `from` to `to`, both included.
    Range {
        /// First seed.
        from: u64,
        /// Last seed.
        to: u64,
    },
    /// These seeds, in this order.
    List(Vec<u64>),
}

impl Seeds {
    /// The seeds, in order.
    pub fn list(&self) -> Vec<u64> {
        match self {
            Seeds::Range { from, to } => (*from..=*to).collect(),
            Seeds::List(v) => v.clone(),
        }
    }
}

/// A sweep file as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// The base scenario: a built-in name or a file.
    pub base: String,
    /// The seeds of every configuration.
    pub seeds: Seeds,
    /// Values every run takes.
    #[serde(default)]
    pub set: BTreeMap<String, toml::Value>,
    /// Every combination of these values.
    #[serde(default)]
    pub grid: BTreeMap<String, Vec<toml::Value>>,
    /// Explicit configurations.
    #[serde(default)]
    pub case: Vec<BTreeMap<String, toml::Value>>,
}

/// The parameter names a sweep may vary.
pub const PARAMETERS: [&str; 8] = [
    "scenario",
    "law",
    "sensor",
    "sigma",
    "adversary",
    "t_end",
    "resilient_f",
    "momentum",
];

/// A parsed sweep file and where it was read from.
#[derive(Clone, Debug)]
pub struct LoadedSpec {
    /// The spec.
    pub spec: SweepSpec,
    /// The file's text (for line numbers and the spec's hash).
    pub text: String,
    /// The file (for messages).
    pub origin: String,
    /// The folder relative scenario paths are resolved in.
    pub base_dir: PathBuf,
}

impl LoadedSpec {
    /// Reads and parses a sweep file; unknown keys and parameters are errors
    /// naming the line.
    pub fn read(path: &Path) -> Result<LoadedSpec, SweepError> {
        let text = crate::io::read_spec_text(path).map_err(|e| SweepError::Input {
            origin: path.display().to_string(),
            line: None,
            message: e.to_string(),
        })?;
        let base_dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_path_buf();
        LoadedSpec::parse(&text, &path.display().to_string(), base_dir)
    }

    /// Parses sweep text.
    pub fn parse(text: &str, origin: &str, base_dir: PathBuf) -> Result<LoadedSpec, SweepError> {
        let spec: SweepSpec = toml::from_str(text).map_err(|e| SweepError::Input {
            origin: origin.to_string(),
            line: None,
            message: e.to_string(),
        })?;
        let bad = |table: &str, key: &str, message: String| SweepError::Input {
            origin: origin.to_string(),
            line: find_line(text, table, key),
            message: format!(
                "`{}{key}` {message}",
                if table.is_empty() {
                    String::new()
                } else {
                    format!("{table}.")
                }
            ),
        };
        let check_key = |table: &str, key: &str| {
            if PARAMETERS.contains(&key) {
                Ok(())
            } else {
                Err(bad(
                    table,
                    key,
                    format!(
                        "is not a sweep parameter (expected one of {})",
                        PARAMETERS.join(", ")
                    ),
                ))
            }
        };
        for k in spec.set.keys() {
            check_key("set", k)?;
        }
        for (k, v) in &spec.grid {
            check_key("grid", k)?;
            if v.is_empty() {
                return Err(bad("grid", k, "has no values".into()));
            }
        }
        for (i, c) in spec.case.iter().enumerate() {
            for k in c.keys() {
                check_key(&format!("case[{i}]"), k)?;
            }
        }
        if spec.seeds.list().is_empty() {
            return Err(bad("", "seeds", "is empty".into()));
        }
        Ok(LoadedSpec {
            spec,
            text: text.to_string(),
            origin: origin.to_string(),
            base_dir,
        })
    }

    /// A hash of the spec's content (not of its formatting): run files carry
    /// it, so that a changed spec never reuses stale runs.
    pub fn hash(&self) -> String {
        let canonical = toml::to_string(&self.spec).unwrap_or_default();
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for b in canonical.bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        format!("{h:016x}")
    }

    /// The line of `key` in `table`, for messages.
    pub fn line(&self, table: &str, key: &str) -> Option<usize> {
        find_line(&self.text, table, key)
    }
}
