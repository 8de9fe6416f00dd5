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
//!
//! Limits: seeds are whole numbers from 0 to 2^63 - 1 (`from <= to`), no
//! list (`seeds`, a `[grid]` list, the `[[case]]` tables) repeats a value,
//! and a sweep has at most [`MAX_RUNS`] runs.

use super::SweepError;
use crate::simulation::scenario::lines::find_line;
use serde::{Deserialize, Deserializer, Serialize};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// The most runs one sweep may have (configurations x seeds): a larger
/// sweep is refused before anything is listed or allocated; split it into
/// several sweeps.
pub const MAX_RUNS: u64 = 1_000_000;

/// `seeds = { from, to }` or a list.
#[derive(Clone, Debug, PartialEq, Serialize)]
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
    /// The seeds, in order (call only after [`LoadedSpec::parse`] has
    /// bounded their number).
    pub fn list(&self) -> Vec<u64> {
        match self {
            Seeds::Range { from, to } => (*from..=*to).collect(),
            Seeds::List(v) => v.clone(),
        }
    }

    /// The number of seeds, computed without listing them.
    pub fn count(&self) -> u64 {
        match self {
            Seeds::Range { from, to } => to.saturating_sub(*from).saturating_add(1),
            Seeds::List(v) => v.len() as u64,
        }
    }

    /// Reads `seeds` from its TOML value, with messages for the user.
    fn from_value(v: &toml::Value) -> Result<Seeds, String> {
        let shape = "must be a list of seeds (`[1, 2, 3]`) or a range (`{ from = 1, to = 100 }`)";
        match v {
            toml::Value::Array(items) => items
                .iter()
                .map(seed_of)
                .collect::<Result<Vec<u64>, String>>()
                .map(Seeds::List),
            toml::Value::Table(t) => {
                if let Some(k) = t.keys().find(|k| *k != "from" && *k != "to") {
                    return Err(format!("`seeds.{k}` is not a range key: {shape}"));
                }
                let end = |key: &str| {
                    t.get(key)
                        .ok_or_else(|| format!("`seeds.{key}` is missing: {shape}"))
                        .and_then(seed_of)
                };
                let (from, to) = (end("from")?, end("to")?);
                if from > to {
                    return Err(format!(
                        "`seeds`: from = {from} is greater than to = {to}; a range lists the seeds from `from` up to `to`"
                    ));
                }
                Ok(Seeds::Range { from, to })
            }
            _ => Err(format!("`seeds` {shape}")),
        }
    }
}

/// One seed of `seeds`: a whole number from 0 to 2^63 - 1 (TOML's integers).
fn seed_of(v: &toml::Value) -> Result<u64, String> {
    match v {
        toml::Value::Integer(i) => u64::try_from(*i).map_err(|_| {
            format!(
                "`seeds`: {i} is negative; seeds are whole numbers from 0 to {}",
                i64::MAX
            )
        }),
        other => Err(format!(
            "`seeds`: `{other}` is not a seed; seeds are whole numbers from 0 to {}",
            i64::MAX
        )),
    }
}

impl<'de> Deserialize<'de> for Seeds {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Seeds, D::Error> {
        let v = toml::Value::deserialize(d)?;
        Seeds::from_value(&v).map_err(serde::de::Error::custom)
    }
}

/// A parameter value as the plan and the CSV write it (`point`, `0.05`).
pub(crate) fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// The first value of `values` that repeats an earlier one (by its text),
/// with the positions (0-based) of both.
fn first_repeat<T, K: std::hash::Hash + Eq>(
    values: &[T],
    key: impl Fn(&T) -> K,
) -> Option<(usize, usize)> {
    let mut seen: HashMap<K, usize> = HashMap::new();
    for (i, v) in values.iter().enumerate() {
        if let Some(&j) = seen.get(&key(v)) {
            return Some((j, i));
        }
        seen.insert(key(v), i);
    }
    None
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
                "`{}` {message}",
                [table, key]
                    .into_iter()
                    .filter(|s| !s.is_empty())
                    .collect::<Vec<_>>()
                    .join(".")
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
        const REPEAT: &str =
            "each value may appear once, or its runs would be counted as separate samples";
        for (k, v) in &spec.grid {
            check_key("grid", k)?;
            if v.is_empty() {
                return Err(bad("grid", k, "has no values".into()));
            }
            if let Some((_, i)) = first_repeat(v, value_text) {
                let value = value_text(&v[i]);
                return Err(bad("grid", k, format!("lists `{value}` twice; {REPEAT}")));
            }
        }
        for (i, c) in spec.case.iter().enumerate() {
            for k in c.keys() {
                check_key(&format!("case[{i}]"), k)?;
            }
        }
        let case_text = |c: &BTreeMap<String, toml::Value>| -> Vec<(String, String)> {
            c.iter().map(|(k, v)| (k.clone(), value_text(v))).collect()
        };
        if let Some((j, i)) = first_repeat(&spec.case, case_text) {
            return Err(bad(
                &format!("case[{i}]"),
                "",
                format!("repeats `case[{j}]` (the same values); {REPEAT}"),
            ));
        }
        if let Seeds::List(list) = &spec.seeds {
            if let Some((_, i)) = first_repeat(list, |s| *s) {
                return Err(bad(
                    "",
                    "seeds",
                    format!("lists {} twice; {REPEAT}", list[i]),
                ));
            }
        }
        let seeds = spec.seeds.count();
        if seeds == 0 {
            return Err(bad("", "seeds", "is empty".into()));
        }
        let configs = configuration_count(&spec);
        match configs.and_then(|c| c.checked_mul(seeds)) {
            Some(total) if total <= MAX_RUNS => {}
            total => {
                let total = total.map_or_else(|| "more than 2^64".to_string(), |t| t.to_string());
                let configs =
                    configs.map_or_else(|| "more than 2^64".to_string(), |c| c.to_string());
                return Err(bad(
                    "",
                    "seeds",
                    format!(
                        "would give {total} runs ({configs} configurations x {seeds} seeds); a sweep has at most {MAX_RUNS} runs: split it into several sweeps"
                    ),
                ));
            }
        }
        Ok(LoadedSpec {
            spec,
            text: text.to_string(),
            origin: origin.to_string(),
            base_dir,
        })
    }

    /// The spec's content in a canonical form (not its formatting): what
    /// [`LoadedSpec::hash`] hashes, and what `plan.json` records.
    pub fn canonical(&self) -> String {
        toml::to_string(&self.spec).unwrap_or_default()
    }

    /// A hash of the spec's content (not of its formatting): run files carry
    /// it, so that a changed spec never reuses stale runs.
    pub fn hash(&self) -> String {
        text_hash(&self.canonical())
    }

    /// The line of `key` in `table`, for messages.
    pub fn line(&self, table: &str, key: &str) -> Option<usize> {
        find_line(&self.text, table, key)
    }
}

/// The FNV-1a hash of `text`, as 16 hex digits: the spec hash of a
/// canonical spec text.
pub fn text_hash(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The number of configurations (grid combinations x cases), `None` past
/// `u64`: computed from the lists' lengths, nothing is expanded.
pub fn configuration_count(spec: &SweepSpec) -> Option<u64> {
    let grid = spec
        .grid
        .values()
        .try_fold(1u64, |n, v| n.checked_mul(v.len() as u64))?;
    grid.checked_mul(spec.case.len().max(1) as u64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::sweep::Plan;

    fn parse(text: &str) -> Result<LoadedSpec, SweepError> {
        LoadedSpec::parse(text, "spec.toml", PathBuf::from("."))
    }

    #[test]
    fn a_sweep_of_exactly_max_runs_is_accepted_and_one_more_is_refused() {
        let at = parse("base = \"paper-a\"\nseeds = { from = 1, to = 1000000 }\n").unwrap();
        assert_eq!(at.spec.seeds.count(), MAX_RUNS);
        assert_eq!(Plan::expand(at).unwrap().len() as u64, MAX_RUNS);
        let grid = "base = \"paper-a\"\nseeds = { from = 1, to = 500000 }\n[grid]\nlaw = [\"point\", \"fixed\"]\n";
        assert_eq!(
            Plan::expand(parse(grid).unwrap()).unwrap().len() as u64,
            MAX_RUNS
        );
        let past = parse("base = \"paper-a\"\nseeds = { from = 1, to = 1000001 }\n").unwrap_err();
        assert!(past.to_string().contains("1000001 runs"), "{past}");
        let past = parse(&grid.replace("\"fixed\"]", "\"fixed\", \"oracle\"]")).unwrap_err();
        assert!(past.to_string().contains("1500000 runs"), "{past}");
    }

    #[test]
    fn the_canonical_text_parses_back_to_the_same_spec_and_hash() {
        for text in [
            include_str!("../../../../../scenarios/sweeps/smoke.toml"),
            include_str!("../../../../../scenarios/sweeps/robustness.toml"),
            "base = \"paper-a\"\nseeds = [3, 1, 2]\n[set]\nsigma = 0.05\n[[case]]\nt_end = 5\n",
        ] {
            let a = parse(text).unwrap();
            let b = parse(&a.canonical()).unwrap();
            assert_eq!(a.spec, b.spec);
            assert_eq!(a.hash(), b.hash());
            assert_eq!(text_hash(&b.canonical()), a.hash());
        }
    }
}
