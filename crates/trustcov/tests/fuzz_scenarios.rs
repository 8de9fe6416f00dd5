//! A fuzz harness over scenario files: each case takes a valid scenario (the
//! built-ins and a scenario that uses every table), changes it the way a
//! careless or hostile user would (a value replaced by an extreme or a value
//! of another type, a key dropped, a key added, a table duplicated), and
//! loads it. Whatever the mutant is, loading must not panic and must either
//! refuse it with a message naming what is wrong or accept it; an accepted
//! mutant is run for a few steps and its records are checked against
//! invariants that hold for every scenario: every number finite, the cells
//! tile Q (their areas add up to Q's area), every robot inside Q.
//!
//! The seed is fixed (`PROPTEST_RNG_SEED`, printed), so CI runs the same cases
//! every time; `TRUSTCOV_FUZZ_CASES=N` runs more of them locally.

mod common;

use proptest::prelude::*;
use proptest::test_runner::TestRunner;
use std::panic::{catch_unwind, AssertUnwindSafe};
use toml::{Table, Value};
use trustcov::simulation::{run, Overrides, Scenario};

/// A scenario that sets every table the mutations should reach.
const EVERY_TABLE: &str = r#"
name = "every-table"
seed = 3
[environment]
polygon = [[0.0, 0.0], [6.0, 0.0], [7.0, 4.0], [1.0, 5.0]]
[density]
kind = "gaussian-mixture"
floor = 0.05
components = [ { mean = [2.0, 2.0], sigma = 1.0, amplitude = 1.0 },
               { mean = [5.0, 3.0], covariance = [[1.0, 0.2], [0.2, 0.5]], amplitude = 2.0 } ]
[robots]
n = 8
positions = { cluster = [3.0, 2.0], sigma = 1.5 }
w0 = { uniform = [0.5, 1.0] }
h = { normal = { mean = 0.6, sd = 0.2, min = 0.05, max = 1.0 } }
[[robots.set]]
robots = [1, 2]
h = 0.2
[control]
law = "resilient"
resilient_f = 1
k_p = 1.0
k_w = 2.0
max_speed = 0.5
[sensor]
model = "drift"
[[sensor.drift]]
robot = 1
creep = { rate = -0.01, from = 0.1, min = 0.0 }
[[adversary]]
robot = 3
kind = "inflate"
offset = 0.5
start = 0.0
[integration]
method = "heun"
dt = 0.05
t_end = 0.25
record_interval = 0.05
"#;

/// The values a mutation writes in place of another.
fn extreme_values() -> Vec<Value> {
    let mut v: Vec<Value> = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        1e-300,
        -1e-300,
        1e300,
        -1e300,
        1e18,
        1e19,
        -1e18,
        1e9,
        1e10,
        1e-7,
        1e100,
        1e101,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MIN_POSITIVE,
        f64::EPSILON,
    ]
    .into_iter()
    .map(Value::Float)
    .collect();
    v.extend(
        [0i64, 1, 2, 3, -1, 10_000_001, i64::MAX, i64::MIN]
            .into_iter()
            .map(Value::Integer),
    );
    v.extend(
        ["", "random", "grid", "point", "heavy-ball", "../x", "nope"]
            .into_iter()
            .map(|s| Value::String(s.into())),
    );
    v.push(Value::Boolean(true));
    v.push(Value::Array(vec![]));
    v.push(Value::Array(vec![Value::Float(1.0)]));
    v.push(Value::Array(vec![Value::Float(f64::NAN); 3]));
    v.push(Value::Table(Table::new()));
    v
}

/// One change to a scenario document.
#[derive(Clone, Debug)]
enum Mutation {
    /// The `k`-th leaf (in a depth-first walk) becomes `extreme_values()[v]`.
    Replace { k: usize, v: usize },
    /// The `k`-th leaf is removed from its table or list.
    Remove { k: usize },
    /// A key that no table has is added to the `k`-th table.
    AddUnknown { k: usize },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        6 => (0..64usize, 0..64usize).prop_map(|(k, v)| Mutation::Replace { k, v }),
        2 => (0..64usize).prop_map(|k| Mutation::Remove { k }),
        1 => (0..16usize).prop_map(|k| Mutation::AddUnknown { k }),
    ]
}

/// Walks the leaves of `value` depth first and calls `f` on the `k`-th one
/// with its parent; returns whether it was found.
fn nth_leaf(value: &mut Value, k: &mut usize, f: &mut dyn FnMut(&mut Value, LeafKey)) -> bool {
    let keys: Vec<LeafKey> = match value {
        Value::Table(t) => t.keys().cloned().map(LeafKey::Key).collect(),
        Value::Array(a) => (0..a.len()).map(LeafKey::Index).collect(),
        _ => return false,
    };
    for key in keys {
        let child = match (&mut *value, &key) {
            (Value::Table(t), LeafKey::Key(name)) => t.get_mut(name),
            (Value::Array(a), LeafKey::Index(i)) => a.get_mut(*i),
            _ => None,
        };
        let Some(child) = child else { continue };
        let is_leaf = !matches!(child, Value::Table(_) | Value::Array(_))
            || matches!(child, Value::Array(a) if a.iter().all(|x| !x.is_table() && !x.is_array()));
        if is_leaf {
            if *k == 0 {
                f(value, key);
                return true;
            }
            *k -= 1;
        }
        if !is_leaf || matches!(child, Value::Array(_)) {
            let child = match (&mut *value, &key) {
                (Value::Table(t), LeafKey::Key(name)) => t.get_mut(name),
                (Value::Array(a), LeafKey::Index(i)) => a.get_mut(*i),
                _ => None,
            };
            if let Some(child) = child {
                if nth_leaf(child, k, f) {
                    return true;
                }
            }
        }
    }
    false
}

/// The number of leaves [`nth_leaf`] walks (at least 1).
fn count_leaves(doc: &mut Value) -> usize {
    let mut k = usize::MAX;
    nth_leaf(doc, &mut k, &mut |_, _| {});
    (usize::MAX - k).max(1)
}

/// Where a leaf sits in its parent.
#[derive(Clone, Debug)]
enum LeafKey {
    Key(String),
    Index(usize),
}

fn set_child(parent: &mut Value, key: &LeafKey, new: Option<Value>) {
    match (parent, key, new) {
        (Value::Table(t), LeafKey::Key(name), Some(v)) => {
            t.insert(name.clone(), v);
        }
        (Value::Table(t), LeafKey::Key(name), None) => {
            t.remove(name);
        }
        (Value::Array(a), LeafKey::Index(i), Some(v)) => a[*i] = v,
        (Value::Array(a), LeafKey::Index(i), None) => {
            a.remove(*i);
        }
        _ => {}
    }
}

/// The path to every table of the document, depth first (the root first).
fn table_paths(v: &Value, path: &mut Vec<LeafKey>, out: &mut Vec<Vec<LeafKey>>) {
    match v {
        Value::Table(t) => {
            out.push(path.clone());
            for (name, child) in t {
                path.push(LeafKey::Key(name.clone()));
                table_paths(child, path, out);
                path.pop();
            }
        }
        Value::Array(a) => {
            for (i, child) in a.iter().enumerate() {
                path.push(LeafKey::Index(i));
                table_paths(child, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

/// The `k`-th table of the document (modulo their number), depth first.
fn nth_table(doc: &mut Value, k: usize) -> Option<&mut Table> {
    let mut paths = Vec::new();
    table_paths(doc, &mut Vec::new(), &mut paths);
    let path = paths.get(k % paths.len().max(1))?.clone();
    let mut v = doc;
    for key in &path {
        v = match (v, key) {
            (Value::Table(t), LeafKey::Key(name)) => t.get_mut(name)?,
            (Value::Array(a), LeafKey::Index(i)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    v.as_table_mut()
}

/// `base` with `m` applied, as TOML text (None when the mutation found no
/// place in this document).
fn mutate(base: &str, m: &Mutation) -> Option<String> {
    let mut doc = Value::Table(base.parse::<Table>().expect("the bases parse"));
    let values = extreme_values();
    let leaves = count_leaves(&mut doc.clone());
    let applied = match m {
        Mutation::Replace { k, v } => {
            let new = values[v % values.len()].clone();
            nth_leaf(&mut doc, &mut (k % leaves), &mut |parent, key| {
                set_child(parent, &key, Some(new.clone()))
            })
        }
        Mutation::Remove { k } => nth_leaf(&mut doc, &mut (k % leaves), &mut |parent, key| {
            set_child(parent, &key, None)
        }),
        Mutation::AddUnknown { k } => nth_table(&mut doc, *k)
            .map(|t| t.insert("not_a_key".into(), Value::Float(1.0)))
            .is_some(),
    };
    if !applied {
        return None;
    }
    toml::to_string(&doc).ok()
}

/// What one mutant did.
#[derive(Default, Debug)]
struct Tally {
    refused: usize,
    accepted_and_run: usize,
    accepted_too_large_to_run: usize,
    not_applicable: usize,
}

/// Loads one mutant and, if it is accepted, runs it for a few steps and checks
/// the invariants; `Err` describes a violation.
fn check_mutant(text: &str, tally: &mut Tally) -> Result<(), String> {
    let loaded = catch_unwind(AssertUnwindSafe(|| {
        Scenario::from_toml_str(text, "fuzz.toml", None)
    }))
    .map_err(|_| "loading panicked".to_string())?;
    let mut scenario = match loaded {
        Err(e) => {
            let message = e.to_string();
            if message.trim().is_empty() {
                return Err(format!("refused without a usable message: {message:?}"));
            }
            tally.refused += 1;
            return Ok(());
        }
        Ok(s) => s,
    };
    if scenario.robots.n > 200 {
        tally.accepted_too_large_to_run += 1;
        return Ok(());
    }
    // A few steps are enough for the invariants; long runs belong elsewhere.
    let dt = scenario.integration.dt;
    if let Err(e) = scenario.apply_overrides(&Overrides {
        t_end: Some(3.0 * dt),
        ..Overrides::default()
    }) {
        tally.refused += 1;
        if e.to_string().is_empty() {
            return Err("an override was refused without a message".to_string());
        }
        return Ok(());
    }
    let setup = match scenario.prepare() {
        Ok(s) => s,
        Err(e) => return Err(format!("validated but not prepared: {e}")),
    };
    let out = catch_unwind(AssertUnwindSafe(|| run(&setup, &mut |_, _| {})))
        .map_err(|_| "running panicked".to_string())?;
    let q = &setup.environment;
    let s = &out.summary;
    let m = &s.metrics;
    let numbers = [
        m.cost_W_initial,
        m.cost_W_final,
        m.cost_W_max_increase,
        m.cost_H_final,
        m.sensing_cost_final,
        m.w_minus_h_spread_final,
        m.max_centroid_distance_final,
    ];
    if let Some(x) = numbers.iter().find(|x| !x.is_finite()) {
        return Err(format!("a summary metric is {x}"));
    }
    for row in &out.metrics {
        let r = [
            row.cost_W,
            row.cost_H,
            row.sensing_cost,
            row.w_minus_h_spread,
        ];
        if r.iter().any(|x| !x.is_finite()) {
            return Err(format!(
                "metrics row at step {} is not finite: {r:?}",
                row.step
            ));
        }
    }
    let state = &s.final_state;
    for (i, p) in state.p.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite() && state.w[i].is_finite()) {
            return Err(format!("robot {i}'s final state is not finite"));
        }
        let inside = trustcov::geometry::convex_contains(
            q.vertices(),
            trustcov::Vec2::new(p[0], p[1]),
            1e-9 * q.diameter(),
        );
        if !inside {
            return Err(format!("robot {i} at {p:?} left Q"));
        }
    }
    let covered: f64 = state.area.iter().sum();
    if (covered - q.area()).abs() > 1e-9 * q.area() {
        return Err(format!(
            "the cells cover {covered} of Q's area {}",
            q.area()
        ));
    }
    tally.accepted_and_run += 1;
    Ok(())
}

#[test]
fn mutated_scenarios_are_refused_with_a_message_or_run_within_their_invariants() {
    let cases: u32 = std::env::var("TRUSTCOV_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(4000);
    let bases: Vec<String> = ["paper-a", "paper-b", "paper-c"]
        .iter()
        .map(|n| Scenario::builtin_toml(n).unwrap().to_string())
        .chain([EVERY_TABLE.to_string()])
        .collect();
    for b in &bases {
        Scenario::from_toml_str(b, "base", None).expect("every base is valid");
    }
    let tally = std::cell::RefCell::new(Tally::default());
    let failures = std::cell::RefCell::new(Vec::<String>::new());
    let mut config = common::proptest_config(cases);
    // Failures are listed by the test itself; nothing is written beside it.
    config.failure_persistence = None;
    let mut runner = TestRunner::new(config);
    let result = runner.run(
        &(0..bases.len(), prop::collection::vec(mutation(), 1..=3)),
        |(b, mutations)| {
            let mut text = bases[b].clone();
            for m in &mutations {
                match mutate(&text, m) {
                    Some(t) => text = t,
                    None => {
                        tally.borrow_mut().not_applicable += 1;
                        return Ok(());
                    }
                }
            }
            if let Err(why) = check_mutant(&text, &mut tally.borrow_mut()) {
                failures
                    .borrow_mut()
                    .push(format!("{why} ({mutations:?})\n--- mutant ---\n{text}"));
            }
            Ok(())
        },
    );
    let t = tally.into_inner();
    eprintln!("fuzz: {cases} cases: {t:?}");
    result.expect("the runner itself does not fail");
    // Every failing mutant is listed, not only the first: one bug often has
    // several faces.
    let failures = failures.into_inner();
    if !failures.is_empty() {
        let shown: Vec<&String> = failures.iter().take(8).collect();
        panic!(
            "{} of {cases} mutants broke an invariant; the first {}:\n\n{}",
            failures.len(),
            shown.len(),
            shown
                .iter()
                .map(|s| s.as_str())
                .collect::<Vec<_>>()
                .join("\n\n")
        );
    }
    // A harness whose mutants were all refused (or all accepted) would test
    // only one side: both must be exercised.
    assert!(t.refused > cases as usize / 10, "{t:?}");
    assert!(t.accepted_and_run > cases as usize / 20, "{t:?}");
}
