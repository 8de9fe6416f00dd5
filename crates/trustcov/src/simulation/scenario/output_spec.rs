//! `[output]`: what a run records, so that a run of a million robots does not
//! write tens of gigabytes.
//!
//! ```toml
//! [output]
//! trajectory = "all"                # every robot at every record
//! # trajectory = { sample = 1000 }  # 1,000 robots, evenly spaced indices
//! # trajectory = "none"             # no trajectory rows (metrics and summary only)
//! ```
//!
//! Without `trajectory` a run records every robot when `n <= 100_000`, else a
//! sample of 1,000 ([`DEFAULT_ALL_ROBOTS_UP_TO`], [`DEFAULT_SAMPLE`]). How
//! often a run records stays `[integration] record_interval`. Unknown keys
//! and bad values are errors carrying toml's line.

use std::fmt;

use serde::de::{self, MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// Runs of at most this many robots record all of them by default.
pub const DEFAULT_ALL_ROBOTS_UP_TO: usize = 100_000;

/// Larger runs record this many robots by default.
pub const DEFAULT_SAMPLE: usize = 1_000;

/// `[output]`: what a run writes.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputSpec {
    /// The robots of `trajectory.csv`; `None` for the default (see the module
    /// documentation).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<TrajectorySpec>,
}

impl OutputSpec {
    /// True when nothing is set (the table is then not echoed).
    pub fn is_default(&self) -> bool {
        self.trajectory.is_none()
    }

    /// The robots whose rows `trajectory.csv` gets, in increasing order, for
    /// a run of `n` robots.
    pub fn trajectory_robots(&self, n: usize) -> Vec<usize> {
        let spec = self.trajectory.unwrap_or(if n <= DEFAULT_ALL_ROBOTS_UP_TO {
            TrajectorySpec::All
        } else {
            TrajectorySpec::Sample(DEFAULT_SAMPLE)
        });
        match spec {
            TrajectorySpec::All => (0..n).collect(),
            TrajectorySpec::None => Vec::new(),
            TrajectorySpec::Sample(k) => evenly_spaced(n, k),
        }
    }
}

/// `k` distinct indices out of `0..n`, evenly spaced, `0` first: robot
/// `floor(j n / k)` for `j = 0..k`; all of them when `k >= n`.
pub fn evenly_spaced(n: usize, k: usize) -> Vec<usize> {
    if k >= n {
        return (0..n).collect();
    }
    // j n / k < (j + 1) n / k - 1 + 1 when n > k: strictly increasing.
    (0..k)
        .map(|j| ((j as u128 * n as u128) / k as u128) as usize)
        .collect()
}

/// `trajectory = "all" | "none" | { sample = K }`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrajectorySpec {
    /// Every robot.
    All,
    /// No robot: `trajectory.csv` has its header only.
    None,
    /// `K >= 1` robots with evenly spaced indices (all of them if `K >= n`).
    Sample(usize),
}

impl Serialize for TrajectorySpec {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            TrajectorySpec::All => serializer.serialize_str("all"),
            TrajectorySpec::None => serializer.serialize_str("none"),
            TrajectorySpec::Sample(k) => {
                let mut map = serializer.serialize_map(Some(1))?;
                map.serialize_entry("sample", k)?;
                map.end()
            }
        }
    }
}

impl<'de> Deserialize<'de> for TrajectorySpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(TrajectoryVisitor)
    }
}

struct TrajectoryVisitor;

const EXPECTED: &str = "`output.trajectory` = \"all\", \"none\" or { sample = K } with K >= 1";

impl<'de> Visitor<'de> for TrajectoryVisitor {
    type Value = TrajectorySpec;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(EXPECTED)
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<TrajectorySpec, E> {
        match v {
            "all" => Ok(TrajectorySpec::All),
            "none" => Ok(TrajectorySpec::None),
            other => Err(E::custom(format!("{EXPECTED}, got \"{other}\""))),
        }
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<TrajectorySpec, A::Error> {
        let mut sample: Option<i64> = None;
        while let Some(key) = map.next_key::<String>()? {
            if key != "sample" {
                return Err(de::Error::custom(format!(
                    "unknown key `{key}` in {EXPECTED}"
                )));
            }
            if sample.is_some() {
                return Err(de::Error::custom("duplicate key `sample`"));
            }
            sample = Some(map.next_value()?);
        }
        match sample {
            Some(k) if k >= 1 => usize::try_from(k)
                .map(TrajectorySpec::Sample)
                .map_err(|_| de::Error::custom(format!("{EXPECTED}, got sample = {k}"))),
            Some(k) => Err(de::Error::custom(format!("{EXPECTED}, got sample = {k}"))),
            None => Err(de::Error::custom(format!(
                "{EXPECTED}: `sample` is missing"
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields)]
    struct File {
        #[serde(default)]
        output: OutputSpec,
    }

    fn parse(text: &str) -> Result<OutputSpec, String> {
        toml::from_str::<File>(text)
            .map(|f| f.output)
            .map_err(|e| e.to_string())
    }

    #[test]
    fn the_three_forms_and_the_default() {
        let all = parse("[output]\ntrajectory = \"all\"\n").unwrap();
        assert_eq!(
            all.trajectory_robots(20_000),
            (0..20_000).collect::<Vec<_>>()
        );
        let none = parse("[output]\ntrajectory = \"none\"\n").unwrap();
        assert!(none.trajectory_robots(5).is_empty());
        let sample = parse("[output]\ntrajectory = { sample = 3 }\n").unwrap();
        assert_eq!(sample.trajectory_robots(10), vec![0, 3, 6]);
        assert_eq!(sample.trajectory_robots(2), vec![0, 1]);
        let default = parse("").unwrap();
        assert!(default.is_default());
        assert_eq!(default.trajectory_robots(100_000).len(), 100_000);
        let big = default.trajectory_robots(1_000_000);
        assert_eq!(big.len(), DEFAULT_SAMPLE);
        assert_eq!(big[1], 1_000);
    }

    #[test]
    fn evenly_spaced_indices_are_distinct_increasing_and_spread() {
        for n in [1usize, 2, 7, 100, 1001, 123_457] {
            for k in [1usize, 2, 3, 10, 999, 1000, 5000] {
                let v = evenly_spaced(n, k);
                assert_eq!(v.len(), k.min(n));
                assert!(v.windows(2).all(|w| w[0] < w[1]), "n {n} k {k}");
                assert!(v.iter().all(|&i| i < n));
                // Gaps differ by at most one: floor(j n / k) steps by
                // floor(n/k) or ceil(n/k).
                if k < n {
                    let gaps: Vec<usize> = v.windows(2).map(|w| w[1] - w[0]).collect();
                    if let (Some(lo), Some(hi)) = (gaps.iter().min(), gaps.iter().max()) {
                        assert!(hi - lo <= 1 && *lo == n / k, "n {n} k {k}");
                    }
                }
            }
        }
    }

    #[test]
    fn bad_values_and_unknown_keys_name_the_line() {
        for (text, needle) in [
            ("\n[output]\ntrajectory = \"some\"\n", "\"some\""),
            ("\n[output]\ntrajectory = { sample = 0 }\n", "sample = 0"),
            ("\n[output]\ntrajectory = { every = 3 }\n", "`every`"),
            ("\n[output]\ntrajectory = {}\n", "missing"),
            ("\n[output]\nstride = 2\n", "stride"),
        ] {
            let e = parse(text).unwrap_err();
            assert!(e.contains("line 3"), "{text:?}: {e}");
            assert!(e.contains(needle), "{text:?}: {e}");
        }
    }

    #[test]
    fn round_trips_through_toml() {
        for spec in [
            TrajectorySpec::All,
            TrajectorySpec::None,
            TrajectorySpec::Sample(12),
        ] {
            let o = OutputSpec {
                trajectory: Some(spec),
            };
            let text = toml::to_string(&File2 { output: o.clone() }).unwrap();
            assert_eq!(parse(&text).unwrap(), o, "{text}");
        }
        #[derive(Serialize)]
        struct File2 {
            output: OutputSpec,
        }
    }
}
