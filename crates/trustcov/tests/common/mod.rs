//! Shared by the integration tests: the property-test configuration, small
//! geometric helpers and scenario builders. (Each test binary uses a part.)
#![allow(dead_code)]

mod sites;
#[allow(unused_imports)] // each example or test uses part of it
pub use sites::{lattice_sites, random_sites};

use proptest::test_runner::{Config, RngAlgorithm, RngSeed};
use trustcov::simulation::{Scenario, ScenarioError, SwarmState};
use trustcov::{ConvexPolygon, Vec2};

/// `|a - b| / |b|` (with `|b|` at least the smallest positive `f64`).
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// The rectangle `[x0, x1] x [y0, y1]`, counter-clockwise.
pub fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Vec2> {
    vec![
        Vec2::new(x0, y0),
        Vec2::new(x1, y0),
        Vec2::new(x1, y1),
        Vec2::new(x0, y1),
    ]
}

/// The convex polygon with the vertices `xy`, counter-clockwise (panics when
/// it is not one).
pub fn convex(xy: &[[f64; 2]]) -> ConvexPolygon {
    ConvexPolygon::new(xy.iter().map(|&[x, y]| Vec2::new(x, y)).collect()).unwrap()
}

/// A swarm at `t = 0` (step 0) with robots at `positions` (pairs `[x, y]`),
/// weights `weights` and health `health`.
pub fn swarm_at_start(positions: &[[f64; 2]], weights: &[f64], health: &[f64]) -> SwarmState {
    SwarmState {
        t: 0.0,
        step: 0,
        positions: positions.iter().map(|&[x, y]| Vec2::new(x, y)).collect(),
        weights: weights.to_vec(),
        health: health.to_vec(),
        flow: None,
    }
}

/// A scenario file on the box `[x0, y0, x1, y1]`: `name`, `seed`, the lines
/// of the `[robots]` table, then `rest` (further tables) verbatim.
pub fn box_scenario_text(name: &str, seed: u64, b: [f64; 4], robots: &str, rest: &str) -> String {
    format!(
        "name = \"{name}\"\nseed = {seed}\n[environment]\nbox = [{:?}, {:?}, {:?}, {:?}]\n[robots]\n{robots}\n{rest}\n",
        b[0], b[1], b[2], b[3]
    )
}

/// [`box_scenario_text`], parsed (panics with the text on an error).
pub fn box_scenario(name: &str, seed: u64, b: [f64; 4], robots: &str, rest: &str) -> Scenario {
    let text = box_scenario_text(name, seed, b, robots, rest);
    Scenario::from_toml_str(&text, name, None).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// The built-in scenario `base` with the TOML `extra` appended.
pub fn builtin_with(base: &str, extra: &str) -> Result<Scenario, ScenarioError> {
    let text = format!("{}\n{}", Scenario::builtin_toml(base).unwrap(), extra);
    Scenario::from_toml_str(&text, "test.toml", None)
}

/// `(field, line, message)` of a validation error (panics on another kind).
pub fn invalid_parts(e: ScenarioError) -> (String, Option<usize>, String) {
    match e {
        ScenarioError::Invalid {
            field,
            line,
            message,
            ..
        } => (field, line, message),
        other => panic!("expected Invalid, got {other}"),
    }
}

/// [`invalid_parts`] of the error with which the built-in scenario `base`
/// with `extra` appended is refused (panics when it is accepted).
pub fn invalid(base: &str, extra: &str) -> (String, Option<usize>, String) {
    match builtin_with(base, extra) {
        Err(e) => invalid_parts(e),
        Ok(_) => panic!("accepted:\n{extra}"),
    }
}

/// paper-a with its `law = "point"` line replaced by `controller` (a law
/// and its parameters, one per line), and how it is refused: `(field, line,
/// message)` and the 1-based line on which `key` stands in that text.
pub fn controller_refusal(controller: &str, key: &str) -> ((String, Option<usize>, String), usize) {
    let text = Scenario::builtin_toml("paper-a")
        .unwrap()
        .replace("law = \"point\"", controller);
    let at = text
        .lines()
        .position(|l| l.starts_with(key))
        .expect("the key is in the text")
        + 1;
    let refused = Scenario::from_toml_str(&text, "controller.toml", None)
        .map(|_| ())
        .expect_err("the controller is refused");
    (invalid_parts(refused), at)
}

/// `w_i - h_i` of every robot of `state`.
pub fn w_minus_h(state: &SwarmState) -> Vec<f64> {
    state
        .weights
        .iter()
        .zip(&state.health)
        .map(|(w, h)| w - h)
        .collect()
}

/// The message with which the scenario file `text` is refused (panics when
/// it is accepted).
pub fn refusal(text: &str) -> String {
    match Scenario::from_toml_str(text, "test.toml", None) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// The seed of every property test when `PROPTEST_RNG_SEED` is not set.
pub const DEFAULT_PROPTEST_SEED: u64 = 20_170_913;

/// A property-test configuration with `cases` cases, the ChaCha generator and
/// a fixed seed: `PROPTEST_RNG_SEED` when set (to hunt with other seeds),
/// otherwise [`DEFAULT_PROPTEST_SEED`]. The seed is printed (shown with the
/// output of a failing test), so a failure can be replayed with
/// `PROPTEST_RNG_SEED=<seed> cargo test --release ...`.
pub fn proptest_config(cases: u32) -> Config {
    let mut config = Config::with_cases(cases);
    config.rng_algorithm = RngAlgorithm::ChaCha;
    if matches!(config.rng_seed, RngSeed::Random) {
        config.rng_seed = RngSeed::Fixed(DEFAULT_PROPTEST_SEED);
    }
    eprintln!(
        "proptest: seed {} (ChaCha, {cases} cases); replay with PROPTEST_RNG_SEED",
        config.rng_seed
    );
    config
}
