//! A fuzz harness over site layouts: the layouts that broke the geometry
//! before (coincident sites, collinear rows, a circle with sites at its
//! centre, equal huge weights, weights spread to the limit, thin and tiny
//! boxes), mixed, scaled and shifted at random. Each layout is either refused
//! by the validation every entry point runs ([`validate_sites`]) or its power
//! diagram must match brute force: the cells' areas add up to Q's area, and
//! every sample point of Q lies in the cell of the site with the least power
//! distance `|q - p_i|^2 - w_i` (ties to the lower index, up to round-off).
//!
//! The seed is fixed (`PROPTEST_RNG_SEED`, printed); `TRUSTCOV_FUZZ_CASES=N`
//! runs more cases.

mod common;

use proptest::prelude::*;
use proptest::test_runner::TestRunner;
use trustcov::geometry::{
    convex_contains, polygon_signed_area, power_diagram, validate_sites, Site,
};
use trustcov::{ConvexPolygon, Vec2};

/// One family of sites, in the unit square before scaling.
#[derive(Clone, Debug)]
enum Family {
    Uniform {
        n: usize,
    },
    Coincident {
        copies: usize,
        at: (f64, f64),
    },
    Row {
        n: usize,
        y: f64,
    },
    CircleAndCentres {
        n: usize,
        centres: usize,
        centre_weight: f64,
    },
}

/// A layout: families of sites, their weights, and the box they live in.
#[derive(Clone, Debug)]
struct Layout {
    families: Vec<Family>,
    /// Every site's weight: `base + spread * u` with `u` in [0, 1), in the
    /// box's squared units.
    weight_base: f64,
    weight_spread: f64,
    /// The box `[x0, x0 + width] x [y0, y0 + height]`.
    x0: f64,
    y0: f64,
    width: f64,
    height: f64,
    seed: u64,
}

fn family() -> impl Strategy<Value = Family> {
    prop_oneof![
        (1..200usize).prop_map(|n| Family::Uniform { n }),
        (2..400usize, (0.0..1.0f64, 0.0..1.0f64))
            .prop_map(|(copies, at)| Family::Coincident { copies, at }),
        (2..200usize, 0.0..1.0f64).prop_map(|(n, y)| Family::Row { n, y }),
        (
            8..400usize,
            1..3usize,
            prop_oneof![Just(0.0), Just(0.1), Just(-0.1)]
        )
            .prop_map(|(n, centres, centre_weight)| Family::CircleAndCentres {
                n,
                centres,
                centre_weight
            }),
    ]
}

fn magnitude() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => Just(0.0),
        3 => Just(1.0),
        1 => Just(1e6),
        1 => Just(1e10),
        1 => Just(1e15),
        1 => Just(1e18),
        1 => Just(-1e18),
        1 => Just(2e18),
    ]
}

fn layout() -> impl Strategy<Value = Layout> {
    (
        prop::collection::vec(family(), 1..=3),
        magnitude(),
        prop_oneof![2 => Just(0.0), 2 => Just(0.01), 2 => Just(1.0), 1 => Just(1e17)],
        prop_oneof![3 => Just(0.0), 2 => Just(-5.0), 1 => Just(1e6), 1 => Just(-1e8)],
        prop_oneof![3 => Just(0.0), 2 => Just(3.0), 1 => Just(1e6)],
        prop_oneof![4 => Just(1.0), 2 => Just(10.0), 1 => Just(1e-6), 1 => Just(1e-7), 1 => Just(1e4)],
        prop_oneof![4 => Just(1.0), 2 => Just(10.0), 1 => Just(1e-6), 1 => Just(1e-7), 1 => Just(1e-9)],
        any::<u64>(),
    )
        .prop_map(
            |(families, weight_base, weight_spread, x0, y0, width, height, seed)| Layout {
                families,
                weight_base,
                weight_spread,
                x0,
                y0,
                width,
                height,
                seed,
            },
        )
}

/// A small deterministic generator (SplitMix64) for the points of a layout.
struct Mix(u64);

impl Mix {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn sites_of(l: &Layout) -> Vec<Site> {
    let mut rng = Mix(l.seed);
    let mut unit_points = Vec::new();
    for f in &l.families {
        match *f {
            Family::Uniform { n } => {
                for _ in 0..n {
                    unit_points.push(((rng.unit(), rng.unit()), None));
                }
            }
            Family::Coincident { copies, at } => {
                unit_points.extend(std::iter::repeat((at, None)).take(copies));
            }
            Family::Row { n, y } => {
                for k in 0..n {
                    unit_points.push((((k as f64 + 0.5) / n as f64, y), None));
                }
            }
            Family::CircleAndCentres {
                n,
                centres,
                centre_weight,
            } => {
                for k in 0..n {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    unit_points.push(((0.5 + 0.4 * a.cos(), 0.5 + 0.4 * a.sin()), None));
                }
                for _ in 0..centres {
                    unit_points.push(((0.5, 0.5), Some(centre_weight)));
                }
            }
        }
    }
    let scale2 = l.width.max(l.height).powi(2);
    unit_points
        .into_iter()
        .map(|((u, v), extra)| {
            let w = l.weight_base + l.weight_spread * rng.unit() + extra.unwrap_or(0.0) * scale2;
            Site::new(Vec2::new(l.x0 + u * l.width, l.y0 + v * l.height), w)
        })
        .collect()
}

/// The index of the site with the least power distance at `q`; ties (to a
/// relative `1e-12` of the distances involved) go to the lower index.
fn brute_force_owner(sites: &[Site], q: Vec2) -> Vec<usize> {
    let power = |s: &Site| (q - s.position).norm_squared() - s.weight;
    let best = sites.iter().map(power).fold(f64::INFINITY, f64::min);
    let scale = sites
        .iter()
        .map(|s| (q - s.position).norm_squared() + s.weight.abs())
        .fold(0.0, f64::max);
    sites
        .iter()
        .enumerate()
        .filter(|(_, s)| power(s) - best <= 1e-12 * scale)
        .map(|(i, _)| i)
        .collect()
}

/// Checks one layout; `Ok(true)` when it was accepted and checked.
fn check(l: &Layout) -> Result<bool, String> {
    let Ok(q) = ConvexPolygon::rectangle(l.x0, l.y0, l.x0 + l.width, l.y0 + l.height) else {
        return Ok(false);
    };
    let sites = sites_of(l);
    if validate_sites(&sites, &q).is_err() {
        return Ok(false);
    }
    let d = power_diagram(&sites, &q);
    let area: f64 = d.cells().map(|c| polygon_signed_area(c.vertices)).sum();
    if (area - q.area()).abs() > 1e-9 * q.area() {
        return Err(format!("the cells cover {area} of Q's area {}", q.area()));
    }
    let full = d
        .cells()
        .filter(|c| (polygon_signed_area(c.vertices) - q.area()).abs() <= 1e-9 * q.area())
        .count();
    if full > 1 {
        return Err(format!("{full} cells each own all of Q"));
    }
    let mut rng = Mix(l.seed ^ 0xA5A5);
    let tol = 1e-9 * q.diameter();
    for _ in 0..64 {
        let p = Vec2::new(l.x0 + rng.unit() * l.width, l.y0 + rng.unit() * l.height);
        let owners = brute_force_owner(&sites, p);
        let inside = owners
            .iter()
            .any(|&i| convex_contains(d.cell(i).vertices, p, tol));
        if !inside {
            return Err(format!(
                "{p:?} belongs to site(s) {:?} by brute force, but none of their cells holds it",
                &owners[..owners.len().min(4)]
            ));
        }
    }
    Ok(true)
}

#[test]
fn fuzzed_layouts_are_refused_or_match_brute_force() {
    let cases: u32 = std::env::var("TRUSTCOV_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(600);
    let mut config = common::proptest_config(cases);
    // Failures are listed by the test itself; nothing is written beside it.
    config.failure_persistence = None;
    let mut runner = TestRunner::new(config);
    let (checked, refused) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    let failures = std::cell::RefCell::new(Vec::<String>::new());
    runner
        .run(&layout(), |l| {
            match check(&l) {
                Ok(true) => checked.set(checked.get() + 1),
                Ok(false) => refused.set(refused.get() + 1),
                Err(why) => failures.borrow_mut().push(format!("{why}\n  {l:?}")),
            }
            Ok(())
        })
        .expect("the runner itself does not fail");
    let failures = failures.into_inner();
    eprintln!(
        "fuzz: {cases} layouts: {} checked against brute force, {} refused, {} failed",
        checked.get(),
        refused.get(),
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{} layouts broke the diagram; the first {}:\n{}",
        failures.len(),
        failures.len().min(6),
        failures[..failures.len().min(6)].join("\n")
    );
    assert!(checked.get() > cases / 4, "too few layouts were accepted");
}
