//! Exact integrals against the paper's grid (Riemann) sums: for the initial
//! and final configurations of `paper-a` (uniform density) and `paper-c`
//! (two Gaussians), the mass and centroid of every power cell, exactly
//! (`Density::moments` on the clipped cells) and with an N x N grid, for
//! N = 100, 200, 400, 800, with the errors and the time of one evaluation of
//! the whole diagram's moments (CPU time, one thread).
//!
//! Two grid schemes: the paper's (one grid over Q, each pixel given to the
//! site of least power distance: `riemann_diagram_moments`) and one grid per
//! cell over the exact cell's bounding box (`riemann_moments`).

use crate::memory::cpu_s;
use trustcov::density::{riemann_diagram_moments, riemann_moments, Moments};
use trustcov::geometry::{power_diagram, Site};
use trustcov::simulation::{Scenario, Setup, SwarmState};

/// The mean CPU time of `f` (seconds, from [`cpu_s`]) over enough runs to
/// spend ~`budget_s` of CPU (at least 3 runs), and its last result. CPU time,
/// not wall time: the cores are shared with other jobs.
fn best_time<T>(budget_s: f64, mut f: impl FnMut() -> T) -> (f64, T) {
    let start = cpu_s();
    let mut runs = 0;
    loop {
        let out = f();
        runs += 1;
        let spent = cpu_s() - start;
        if runs >= 3 && spent >= budget_s {
            return (spent / runs as f64, out);
        }
    }
}

/// The state after the whole run of `setup` (every step of its integrator).
fn final_state(setup: &Setup) -> SwarmState {
    let mut state = setup.initial.clone();
    for _ in 0..setup.steps {
        let e = setup.simulator.evaluate(&state);
        setup.simulator.advance(&mut state, &e, setup.simulator.dt);
    }
    state
}

/// Max relative mass error and max centroid distance of `grid` against
/// `exact` over the cells with exact mass (a cell the grid misses entirely
/// counts as relative error 1 and is reported in `missed`).
fn errors(exact: &[Moments], grid: &[Moments], sites: &[Site]) -> (f64, f64, usize) {
    let mut mass = 0.0f64;
    let mut centroid = 0.0f64;
    let mut missed = 0;
    for ((e, g), s) in exact.iter().zip(grid).zip(sites) {
        if e.mass <= 0.0 {
            continue;
        }
        mass = mass.max((g.mass - e.mass).abs() / e.mass);
        match (e.centroid(s.position), g.centroid(s.position)) {
            (Some(a), Some(b)) => centroid = centroid.max(a.distance(b)),
            _ => missed += 1,
        }
    }
    (mass, centroid, missed)
}

/// Runs the study and returns its rows as JSON.
pub fn run(grids: &[usize]) -> serde_json::Value {
    let mut rows = Vec::new();
    for name in ["paper-a", "paper-c"] {
        let setup = Scenario::builtin(name)
            .and_then(|s| s.prepare())
            .expect("built-in scenario");
        let density = setup.simulator.density.clone();
        let q = setup.environment.clone();
        for (when, state) in [
            ("initial", setup.initial.clone()),
            ("final", final_state(&setup)),
        ] {
            let sites = state.sites();
            let exact_moments = |sites: &[Site]| {
                let d = power_diagram(sites, &q);
                d.cells()
                    .zip(sites)
                    .map(|(c, s)| density.moments(c.vertices, s.position))
                    .collect::<Vec<_>>()
            };
            let (exact_s, exact) = best_time(0.2, || exact_moments(&sites));
            let (step_s, _) = best_time(0.2, || setup.simulator.evaluate(&state));
            for &n in grids {
                let (grid_s, grid) = best_time(0.3, || {
                    riemann_diagram_moments(density.as_ref(), &q, &sites, n)
                });
                let (mass_err, centroid_err, missed) = errors(&exact, &grid, &sites);
                let diagram = power_diagram(&sites, &q);
                let (cell_grid_s, cell_grid) = best_time(0.3, || {
                    diagram
                        .cells()
                        .zip(&sites)
                        .map(|(c, s)| riemann_moments(density.as_ref(), c.vertices, s.position, n))
                        .collect::<Vec<_>>()
                });
                let (cell_mass_err, cell_centroid_err, cell_missed) =
                    errors(&exact, &cell_grid, &sites);
                rows.push(serde_json::json!({
                    "scenario": name,
                    "configuration": when,
                    "n_grid": n,
                    "exact_moments_s": exact_s,
                    "exact_full_evaluation_s": step_s,
                    "paper_grid_s": grid_s,
                    "paper_grid_max_rel_mass_err": mass_err,
                    "paper_grid_max_centroid_err_m": centroid_err,
                    "paper_grid_missed_cells": missed,
                    "cell_grid_s": cell_grid_s,
                    "cell_grid_max_rel_mass_err": cell_mass_err,
                    "cell_grid_max_centroid_err_m": cell_centroid_err,
                    "cell_grid_missed_cells": cell_missed,
                }));
            }
        }
    }
    serde_json::Value::Array(rows)
}
