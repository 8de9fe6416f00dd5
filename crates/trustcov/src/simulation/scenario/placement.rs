//! Robots' initial positions: random, explicit, a grid, a cluster, or a CSV
//! file.
//!
//! ```toml
//! positions = "random"                          # uniform in Q (default)
//! positions = [[1.0, 2.0], [3.0, 4.0]]          # n positions inside Q
//! positions = "grid"                            # evenly spaced inside Q
//! positions = { grid = [10, 5] }                # the cell centres of a 10 x 5 grid
//! positions = { cluster = [2.0, 3.0], sigma = 0.5 }   # Gaussian around a point in Q
//! positions = { csv = "start.csv" }             # header `x,y`; relative to the scenario file
//! ```
//!
//! Random placement draws from a `ChaCha8Rng` seeded with the scenario's seed
//! (stream 0): uniform in Q's bounding box, kept when inside Q, as long as Q
//! fills at least [`REJECTION_MIN_FILL`] of its box (then the accepted fraction
//! is high, and the built-in scenarios' positions are those of earlier
//! versions); for thinner Q, uniform by area over a fan of triangles, so the
//! work stays bounded on any sliver.
//!
//! From [`SPATIAL_NUMBERING_MIN_ROBOTS`] robots on, drawn positions (random
//! and cluster) are numbered along a Hilbert curve over Q
//! ([`numbered`]): the same points, robot 0 at one end of the curve, so that
//! robots near each other in Q mostly have numbers near each other. A step
//! of a million robots then reads its neighbors' data from cache instead of
//! from all over memory, which makes it about 1.7x faster (docs/performance.md).
//! Below that, robots keep the order of the draws (the paper's scenarios and
//! every smaller run are unchanged). Positions given explicitly, by CSV or as
//! a grid keep the user's numbering.

use super::de::{self, map_table, seq_items};
use crate::geometry::{ConvexPolygon, Vec2};
use rand::Rng;
use serde::de::{Error, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::path::PathBuf;

/// Rejection sampling in the bounding box is used when `area(Q) /
/// area(box) >= REJECTION_MIN_FILL` (at most 2 draws per point on average).
pub const REJECTION_MIN_FILL: f64 = 0.5;

/// A cluster gives up (with an error) after this many draws per robot on
/// average: Q then holds less than 1 % of the Gaussian's mass.
pub const CLUSTER_MAX_DRAWS_PER_ROBOT: usize = 100;

/// Robots' initial positions.
#[derive(Clone, Debug, PartialEq, Default)]
pub enum Positions {
    /// Uniform in Q from the scenario's seed (`positions = "random"`).
    #[default]
    Random,
    /// Explicit positions `[[x, y], ...]`.
    Explicit(Vec<[f64; 2]>),
    /// Cell centres of a grid over Q's bounding box that fall inside Q, in
    /// rows from the bottom, left to right, the first n of them:
    /// `positions = { grid = [nx, ny] }`, or `positions = "grid"` (`None`) to
    /// choose nearly square cells with at least n centres inside Q.
    Grid(Option<[usize; 2]>),
    /// Gaussian around `center` (inside Q) with standard deviation `sigma`
    /// in each coordinate; draws outside Q are drawn again.
    Cluster {
        /// The centre.
        center: [f64; 2],
        /// The standard deviation.
        sigma: f64,
    },
    /// Read from a CSV file with header `x,y` (a relative path is relative to
    /// the scenario file).
    Csv(PathBuf),
}

#[derive(Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct PositionsTable {
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "grid2"
    )]
    grid: Option<[usize; 2]>,
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "point2"
    )]
    cluster: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sigma: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    csv: Option<PathBuf>,
}

fn grid2<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[usize; 2]>, D::Error> {
    de::exact::<D, usize, 2>(d, "`grid` = [nx, ny]").map(Some)
}

fn point2<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 2]>, D::Error> {
    de::exact::<D, f64, 2>(d, "`cluster` = [x, y]").map(Some)
}

impl Serialize for Positions {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Positions::Random => s.serialize_str("random"),
            Positions::Explicit(v) => v.serialize(s),
            Positions::Grid(None) => s.serialize_str("grid"),
            Positions::Grid(Some(g)) => PositionsTable {
                grid: Some(*g),
                ..Default::default()
            }
            .serialize(s),
            Positions::Cluster { center, sigma } => PositionsTable {
                cluster: Some(*center),
                sigma: Some(*sigma),
                ..Default::default()
            }
            .serialize(s),
            Positions::Csv(path) => PositionsTable {
                csv: Some(path.clone()),
                ..Default::default()
            }
            .serialize(s),
        }
    }
}

const EXPECTED: &str = "\"random\", \"grid\", a list of [x, y] positions, { grid = [nx, ny] }, { cluster = [x, y], sigma = s } or { csv = \"file.csv\" }";

impl<'de> Deserialize<'de> for Positions {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Positions;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(EXPECTED)
            }
            fn visit_str<E: Error>(self, v: &str) -> Result<Positions, E> {
                match v {
                    "random" => Ok(Positions::Random),
                    "grid" => Ok(Positions::Grid(None)),
                    _ => Err(E::custom(format!(
                        "`robots.positions` must be {EXPECTED}; got \"{v}\""
                    ))),
                }
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<Positions, A::Error> {
                de::to_pairs(seq_items(seq)?, "`robots.positions`")
                    .map(Positions::Explicit)
                    .map_err(A::Error::custom)
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Positions, A::Error> {
                let t: PositionsTable = map_table(map)?;
                match t {
                    PositionsTable {
                        grid: Some(g),
                        cluster: None,
                        sigma: None,
                        csv: None,
                    } => Ok(Positions::Grid(Some(g))),
                    PositionsTable {
                        grid: None,
                        cluster: Some(center),
                        sigma: Some(sigma),
                        csv: None,
                    } => Ok(Positions::Cluster { center, sigma }),
                    PositionsTable {
                        grid: None,
                        cluster: None,
                        sigma: None,
                        csv: Some(path),
                    } => Ok(Positions::Csv(path)),
                    PositionsTable {
                        cluster: Some(_),
                        sigma: None,
                        ..
                    } => Err(A::Error::custom(
                        "`robots.positions`: a cluster needs `sigma`",
                    )),
                    _ => Err(A::Error::custom(format!(
                        "`robots.positions` must be {EXPECTED}: give one of grid, cluster (with sigma) or csv"
                    ))),
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// From this many robots on, drawn positions are numbered along a Hilbert
/// curve ([`numbered`]); the same threshold as the simulator's warm start
/// ([`WARM_START_MIN_ROBOTS`](crate::simulation::engine::WARM_START_MIN_ROBOTS)).
pub const SPATIAL_NUMBERING_MIN_ROBOTS: usize = 10_000;

/// Drawn positions in the order robots are numbered: as drawn below
/// [`SPATIAL_NUMBERING_MIN_ROBOTS`], along a Hilbert curve
/// ([`hilbert_sort`](crate::geometry::hilbert_sort)) from there on.
pub fn numbered(mut points: Vec<Vec2>) -> Vec<Vec2> {
    if points.len() >= SPATIAL_NUMBERING_MIN_ROBOTS {
        crate::geometry::hilbert_sort(&mut points);
    }
    points
}

/// Points uniform in Q, and how many candidates were drawn for them.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// The points.
    pub points: Vec<Vec2>,
    /// Candidates drawn (each costs one point-in-polygon test).
    pub attempts: u64,
}

/// `n` points uniform in `env` from `rng` (see the module documentation for
/// the method).
pub fn uniform_in(env: &ConvexPolygon, n: usize, rng: &mut impl Rng) -> Sample {
    let (lo, hi) = env.bounding_box();
    let box_area = (hi.x - lo.x) * (hi.y - lo.y);
    let mut points = Vec::with_capacity(n);
    let mut attempts = 0;
    if env.area() >= REJECTION_MIN_FILL * box_area {
        while points.len() < n {
            attempts += 1;
            let x = lo.x + (hi.x - lo.x) * rng.gen::<f64>();
            let y = lo.y + (hi.y - lo.y) * rng.gen::<f64>();
            let p = Vec2::new(x, y);
            if inside(env, p) {
                points.push(p);
            }
        }
        return Sample { points, attempts };
    }
    // A fan of triangles from the first vertex; pick one by area.
    let v = env.vertices();
    let mut cumulative = Vec::with_capacity(v.len() - 2);
    let mut total = 0.0;
    for k in 1..v.len() - 1 {
        total += 0.5 * (v[k] - v[0]).cross(v[k + 1] - v[0]).abs();
        cumulative.push(total);
    }
    while points.len() < n {
        attempts += 1;
        let pick = rng.gen::<f64>() * total;
        let k = cumulative
            .partition_point(|&c| c <= pick)
            .min(cumulative.len() - 1);
        let (mut a, mut b) = (rng.gen::<f64>(), rng.gen::<f64>());
        if a + b > 1.0 {
            (a, b) = (1.0 - a, 1.0 - b);
        }
        let p = v[0] + (v[k + 1] - v[0]) * a + (v[k + 2] - v[0]) * b;
        // Rounding can put a point a hair outside a sliver: draw again.
        if inside(env, p) {
            points.push(p);
        }
    }
    Sample { points, attempts }
}

/// Whether `p` lies in the closed polygon `env` without the tolerance of
/// [`ConvexPolygon::contains`] (`1e-12` of the diameter, which across a
/// thin Q is a good part of its width): a drawn robot is inside Q.
fn inside(env: &ConvexPolygon, p: Vec2) -> bool {
    crate::geometry::convex_contains(env.vertices(), p, 0.0)
}

/// `n` points uniform in `env`, seeded with `seed` (stream 0).
pub fn random_positions(env: &ConvexPolygon, n: usize, seed: u64) -> Vec<Vec2> {
    let mut rng = super::values::stream_rng(seed, super::values::STREAM_POSITIONS);
    uniform_in(env, n, &mut rng).points
}

/// The centres of an `nx x ny` grid of equal cells over `env`'s bounding box
/// that lie inside `env`, in rows from the bottom, left to right.
pub fn grid_centres(env: &ConvexPolygon, nx: usize, ny: usize) -> Vec<Vec2> {
    let (lo, hi) = env.bounding_box();
    let (dx, dy) = ((hi.x - lo.x) / nx as f64, (hi.y - lo.y) / ny as f64);
    (0..ny)
        .flat_map(|j| (0..nx).map(move |i| (i, j)))
        .map(|(i, j)| Vec2::new(lo.x + (i as f64 + 0.5) * dx, lo.y + (j as f64 + 0.5) * dy))
        .filter(|&p| env.contains(p))
        .collect()
}

/// The grid of `positions = "grid"`: nearly square cells, the coarsest with
/// at least `n` centres inside `env` (at most `64 n + 1024` cells are tried;
/// `None` when Q is too thin for that).
pub fn auto_grid(env: &ConvexPolygon, n: usize) -> Option<[usize; 2]> {
    let (lo, hi) = env.bounding_box();
    let (w, h) = (hi.x - lo.x, hi.y - lo.y);
    let limit = 64.0 * n as f64 + 1024.0;
    let mut cells = n as f64 * (w * h) / env.area();
    while cells <= limit {
        let nx = ((cells * w / h).sqrt().round() as usize).max(1);
        let ny = ((cells / nx as f64).ceil() as usize).max(1);
        if (nx * ny) as f64 > limit {
            break;
        }
        if grid_centres(env, nx, ny).len() >= n {
            return Some([nx, ny]);
        }
        cells = (cells * 1.1).max(cells + 1.0);
    }
    None
}

/// `n` draws of a Gaussian around `center` (standard deviation `sigma`) kept
/// inside `env`; `None` after `CLUSTER_MAX_DRAWS_PER_ROBOT * n` draws.
pub fn cluster(
    env: &ConvexPolygon,
    n: usize,
    center: Vec2,
    sigma: f64,
    rng: &mut impl Rng,
) -> Option<Sample> {
    let mut points = Vec::with_capacity(n);
    let mut attempts = 0u64;
    let budget = (CLUSTER_MAX_DRAWS_PER_ROBOT * n.max(1)) as u64;
    while points.len() < n {
        if attempts >= budget {
            return None;
        }
        attempts += 1;
        // Box-Muller: two independent standard normals from two uniforms.
        let u1 = 1.0 - rng.gen::<f64>();
        let u2: f64 = rng.gen();
        let r = (-2.0 * u1.ln()).sqrt();
        let t = std::f64::consts::TAU * u2;
        let p = center + Vec2::new(r * t.cos(), r * t.sin()) * sigma;
        if inside(env, p) {
            points.push(p);
        }
    }
    Some(Sample { points, attempts })
}
