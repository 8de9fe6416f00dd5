//! Per-robot values (`w0`, `h`): one for all, one per robot, or drawn from a
//! seeded distribution; and the per-robot overrides `[[robots.set]]`.
//!
//! ```toml
//! [robots]
//! n = 1000
//! w0 = 1.0                                 # one value for every robot
//! h = { uniform = [0.2, 1.0] }             # drawn, seeded by `seed`
//! # h = { normal = { mean = 0.6, sd = 0.2, min = 0.05, max = 1.0 } }
//! # h = [1.0, 0.2, 1.0]                     # or n values
//! [[robots.set]]                           # then per-robot overrides,
//! robot = 1                                # robots numbered from 0 (!)
//! h = 0.2
//! [[robots.set]]
//! robots = [3, 7]                          # or { first = 10, last = 19 }
//! w0 = 0.5
//! ```
//!
//! Drawn values come from a `ChaCha8Rng` seeded with the scenario's `seed`, a
//! separate stream per field ([`STREAM_W0`], [`STREAM_H`]; the positions use
//! stream 0), so adding or changing one field never changes the others.

use super::de::{self, map_table, seq_items};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::de::{Error, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The random stream of the initial positions (stream 0, as before streams
/// existed: the built-in scenarios' positions are unchanged).
pub const STREAM_POSITIONS: u64 = 0;
/// The random stream of drawn `w0` values.
pub const STREAM_W0: u64 = 1;
/// The random stream of drawn `h` values.
pub const STREAM_H: u64 = 2;

/// A `ChaCha8Rng` from the scenario's seed, on its own stream.
pub fn stream_rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

/// A value for each robot.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// One value for every robot: `h = 1.0`.
    All(f64),
    /// One value per robot, n of them: `h = [1.0, 0.2, ...]`.
    Each(Vec<f64>),
    /// Drawn independently for each robot: `h = { uniform = [0.2, 1.0] }`.
    Drawn(Distribution),
}

/// A seeded distribution of per-robot values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum Distribution {
    /// Uniform on `[low, high]`: `{ uniform = [low, high] }`.
    Uniform(#[serde(deserialize_with = "de::range2")] [f64; 2]),
    /// Normal, then clamped to `[min, max]` when given (values below `min`
    /// become `min`): `{ normal = { mean = 0.6, sd = 0.2, min = 0.0 } }`.
    Normal(NormalSpec),
}

/// The parameters of [`Distribution::Normal`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NormalSpec {
    /// The mean.
    pub mean: f64,
    /// The standard deviation (non-negative).
    pub sd: f64,
    /// Values below become `min`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// Values above become `max`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
}

/// A distribution as written: serde's tagged enums read only the first key
/// of a table, so both keys are read and exactly one is required.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DistributionTable {
    #[serde(default, deserialize_with = "range2_opt")]
    uniform: Option<[f64; 2]>,
    #[serde(default)]
    normal: Option<NormalSpec>,
}

fn range2_opt<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
    de::range2(d).map(Some)
}

impl DistributionTable {
    fn into_distribution(self) -> Result<Distribution, &'static str> {
        match (self.uniform, self.normal) {
            (Some(range), None) => Ok(Distribution::Uniform(range)),
            (None, Some(normal)) => Ok(Distribution::Normal(normal)),
            (Some(_), Some(_)) => Err(
                "a distribution is one of `{ uniform = [low, high] }` and `{ normal = { mean, sd } }`, not both",
            ),
            (None, None) => {
                Err("a distribution needs `uniform = [low, high]` or `normal = { mean, sd }`")
            }
        }
    }
}

impl Distribution {
    /// Whether the parameters make sense; `Err` says which one does not.
    pub fn check(&self) -> Result<(), String> {
        match self {
            Distribution::Uniform([lo, hi]) => {
                if !(lo.is_finite() && hi.is_finite()) || lo > hi {
                    return Err(format!(
                        "`uniform = [low, high]` needs finite low <= high, got [{}, {}]",
                        super::limits::fmt_num(*lo),
                        super::limits::fmt_num(*hi)
                    ));
                }
            }
            Distribution::Normal(p) => {
                if !(p.mean.is_finite() && p.sd.is_finite() && p.sd >= 0.0) {
                    return Err(format!(
                        "`normal` needs a finite mean and a finite sd >= 0, got mean = {}, sd = {}",
                        super::limits::fmt_num(p.mean),
                        super::limits::fmt_num(p.sd)
                    ));
                }
                let lo = p.min.unwrap_or(f64::NEG_INFINITY);
                let hi = p.max.unwrap_or(f64::INFINITY);
                if lo.is_nan() || hi.is_nan() || lo > hi || p.min == Some(f64::INFINITY) {
                    return Err("`normal` needs min <= max".into());
                }
            }
        }
        Ok(())
    }

    /// One draw.
    pub fn sample(&self, rng: &mut impl Rng) -> f64 {
        match self {
            Distribution::Uniform([lo, hi]) => lo + (hi - lo) * rng.gen::<f64>(),
            Distribution::Normal(p) => {
                // Box-Muller: u1 in (0, 1] so that ln(u1) is finite.
                let u1 = 1.0 - rng.gen::<f64>();
                let u2: f64 = rng.gen();
                let z = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
                let mut x = p.mean + p.sd * z;
                if let Some(lo) = p.min {
                    x = x.max(lo);
                }
                if let Some(hi) = p.max {
                    x = x.min(hi);
                }
                x
            }
        }
    }
}

impl Values {
    /// The n values: broadcast, as listed, or drawn from `seed` on `stream`.
    /// A list of another length is returned as it is (validation reports it).
    pub fn resolve(&self, n: usize, seed: u64, stream: u64) -> Vec<f64> {
        match self {
            Values::All(x) => vec![*x; n],
            Values::Each(v) => v.clone(),
            Values::Drawn(d) => {
                let mut rng = stream_rng(seed, stream);
                (0..n).map(|_| d.sample(&mut rng)).collect()
            }
        }
    }
}

impl From<Vec<f64>> for Values {
    fn from(v: Vec<f64>) -> Self {
        Values::Each(v)
    }
}

impl Serialize for Values {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Values::All(x) => s.serialize_f64(*x),
            Values::Each(v) => v.serialize(s),
            Values::Drawn(d) => d.serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for Values {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Values;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number, a list of n numbers, or { uniform = [low, high] } / { normal = { mean, sd } }")
            }
            fn visit_f64<E: Error>(self, v: f64) -> Result<Values, E> {
                Ok(Values::All(v))
            }
            fn visit_i64<E: Error>(self, v: i64) -> Result<Values, E> {
                Ok(Values::All(v as f64))
            }
            fn visit_u64<E: Error>(self, v: u64) -> Result<Values, E> {
                Ok(Values::All(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Values, A::Error> {
                seq_items(seq).map(Values::Each)
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Values, A::Error> {
                let t: DistributionTable = map_table(map)?;
                t.into_distribution()
                    .map(Values::Drawn)
                    .map_err(A::Error::custom)
            }
        }
        d.deserialize_any(V)
    }
}

/// Which robots a `[[robots.set]]` entry sets: `robots = [1, 5]` or
/// `robots = { first = 10, last = 19 }` (both ends included).
#[derive(Clone, Debug, PartialEq)]
pub enum RobotList {
    /// These robots.
    List(Vec<usize>),
    /// `first ..= last`.
    Range {
        /// The first robot set.
        first: usize,
        /// The last robot set (included).
        last: usize,
    },
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RangeTable {
    first: usize,
    last: usize,
}

impl Serialize for RobotList {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            RobotList::List(v) => v.serialize(s),
            RobotList::Range { first, last } => RangeTable {
                first: *first,
                last: *last,
            }
            .serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for RobotList {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RobotList;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a list of robot indices [1, 5] or { first = 10, last = 19 }")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<RobotList, A::Error> {
                seq_items(seq).map(RobotList::List)
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<RobotList, A::Error> {
                let r: RangeTable = map_table(map)?;
                Ok(RobotList::Range {
                    first: r.first,
                    last: r.last,
                })
            }
        }
        d.deserialize_any(V)
    }
}

/// One `[[robots.set]]` entry: values for some robots, applied after the
/// `[robots]` values (in file order: a later entry wins). Robots are numbered
/// from 0: the paper's "robot 2" is `robot = 1`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSet {
    /// One robot (0-based).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<usize>,
    /// Several robots (0-based).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robots: Option<RobotList>,
    /// Their initial weight.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub w0: Option<f64>,
    /// Their health.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub h: Option<f64>,
}

impl RobotSet {
    /// The robots this entry sets, each checked against `n`. `Err` gives the
    /// key at fault (`robot` or `robots`) and what is wrong.
    pub fn indices(&self, n: usize) -> Result<Vec<usize>, (&'static str, String)> {
        let out_of_range = |key: &'static str, i: usize| {
            (
                key,
                format!(
                    "robot {i} does not exist: robots are numbered from 0 to {} (0-based: the paper's robot 1 is 0)",
                    n - 1
                ),
            )
        };
        let v = match (&self.robot, &self.robots) {
            (Some(i), None) => vec![*i],
            (None, Some(RobotList::List(v))) => v.clone(),
            (None, Some(RobotList::Range { first, last })) => {
                if first > last {
                    return Err((
                        "robots",
                        format!("`first = {first}` is after `last = {last}`"),
                    ));
                }
                if *last >= n {
                    return Err(out_of_range("robots", *last));
                }
                (*first..=*last).collect()
            }
            (Some(_), Some(_)) => {
                return Err(("robot", "and `robots` are both given; give one".into()))
            }
            (None, None) => {
                return Err((
                    "robot",
                    "is missing: give `robot = i` or `robots = [...]`".into(),
                ))
            }
        };
        let key = if self.robot.is_some() {
            "robot"
        } else {
            "robots"
        };
        if let Some(&i) = v.iter().find(|&&i| i >= n) {
            return Err(out_of_range(key, i));
        }
        let mut seen = std::collections::BTreeSet::new();
        if let Some(&i) = v.iter().find(|&&i| !seen.insert(i)) {
            return Err((
                key,
                format!("lists robot {i} twice (a typo for another robot?)"),
            ));
        }
        Ok(v)
    }
}
