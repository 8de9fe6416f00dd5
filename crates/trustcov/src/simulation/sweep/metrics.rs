//! The end-of-run numbers of one sweep run: the run's summary metrics plus
//! the ones that separate honest robots from adversaries.

use crate::geometry::Vec2;
use crate::simulation::engine::SwarmState;
use crate::simulation::run::run;
use crate::simulation::scenario::Setup;
use serde::{Deserialize, Serialize};

/// One run's end-of-run metrics (a row of the sweep's CSV, besides the
/// parameters).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunMetrics {
    /// Sensing cost S at the end (all robots, true health).
    pub sensing_cost: f64,
    /// The honest robots' part of S: `sum_{i honest} int_{W_i} 1/2 (|q - p_i|^2 - h_i) phi`.
    pub honest_sensing_cost: f64,
    /// Cost W (eq. 4) at the end.
    pub cost_w: f64,
    /// `max(w - h) - min(w - h)` at the end, all robots.
    pub spread: f64,
    /// The same over the honest robots.
    pub honest_spread: f64,
    /// `max_i |p_i - C_Wi|` at the end.
    pub max_centroid_distance: f64,
    /// Steps with at least one empty cell.
    pub empty_cell_steps: u64,
    /// Whether the run met its tolerance at the end.
    pub converged: bool,
}

/// Runs `setup` (single-threaded for swarms below the engine's parallel
/// threshold) and returns its metrics.
pub fn run_metrics(setup: &Setup) -> RunMetrics {
    let out = run(setup, &mut |_, _| {});
    let m = &out.summary.metrics;
    let f = &out.summary.final_state;
    let sim = &setup.simulator;
    let state = SwarmState {
        t: f.t,
        step: out.summary.steps,
        positions: f.p.iter().map(|&p| Vec2::from(p)).collect(),
        weights: f.w.clone(),
        health: f.h.clone(),
        flow: None,
    };
    let eval = sim.evaluate(&state);
    let honest = |i: &usize| !sim.adversaries.contains(*i);
    let honest_sensing_cost = (0..state.len())
        .filter(honest)
        .map(|i| {
            let u = &eval.updates[i];
            0.5 * (u.moments.second - state.health[i] * u.moments.mass)
        })
        .sum();
    let (lo, hi) = (0..state.len())
        .filter(honest)
        .map(|i| state.weights[i] - state.health[i])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
    RunMetrics {
        sensing_cost: m.sensing_cost_final,
        honest_sensing_cost,
        cost_w: m.cost_W_final,
        spread: m.w_minus_h_spread_final,
        honest_spread: if hi >= lo { hi - lo } else { 0.0 },
        max_centroid_distance: m.max_centroid_distance_final,
        empty_cell_steps: m.empty_cell_steps,
        converged: m.converged,
    }
}
