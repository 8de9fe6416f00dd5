//! How the trust consensus slows down as the swarm grows: paper-a's law and
//! gains at paper-a's density (10 robots per 100 m^2) on Q = [0, L]^2 with
//! L = sqrt(10 n), health uniform in [0.2, 1] from a fixed seed, every w0 = 1.
//! The run stops when the w - h spread falls below the tolerance or at a cap
//! (simulated time or wall time), and reports the neighbor graph's hop
//! diameter at the start and at the end.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::collections::VecDeque;
use std::io::Write;
use std::path::Path;
use std::time::Instant;
use trustcov::geometry::PowerDiagram;
use trustcov::simulation::Scenario;

/// The largest hop distance between two robots of the diagram's neighbor
/// graph (an edge per shared boundary of positive length), by a breadth-first
/// search from every robot; robots the search cannot reach are left out (the
/// graph of a power diagram of a convex Q with no empty cell is connected).
pub fn hop_diameter(diagram: &PowerDiagram) -> usize {
    let adjacency: Vec<Vec<usize>> = diagram
        .cells()
        .map(|c| {
            c.neighbors
                .iter()
                .filter(|e| e.length() > 0.0)
                .map(|e| e.site)
                .collect()
        })
        .collect();
    (0..adjacency.len())
        .into_par_iter()
        .map(|source| {
            let mut dist = vec![usize::MAX; adjacency.len()];
            let mut queue = VecDeque::from([source]);
            dist[source] = 0;
            let mut far = 0;
            while let Some(i) = queue.pop_front() {
                far = far.max(dist[i]);
                for &j in &adjacency[i] {
                    if dist[j] == usize::MAX {
                        dist[j] = dist[i] + 1;
                        queue.push_back(j);
                    }
                }
            }
            far
        })
        .max()
        .unwrap_or(0)
}

/// One swarm size: runs to the tolerance or the caps, writes the spread
/// every 0.1 s of simulated time to `series` (CSV `t,spread`) and returns the
/// summary as JSON.
pub fn run(
    n: usize,
    tolerance: f64,
    sim_cap_s: f64,
    wall_cap_s: f64,
    series: &Path,
) -> serde_json::Value {
    let l = (10.0 * n as f64).sqrt();
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut scenario = Scenario::builtin("paper-a").expect("paper-a");
    scenario.name = format!("convergence-{n}");
    scenario.environment.bbox = Some([0.0, 0.0, l, l]);
    scenario.robots.n = n;
    scenario.robots.w0 = vec![1.0; n].into();
    scenario.robots.h = (0..n)
        .map(|_| 0.2 + 0.8 * rng.gen::<f64>())
        .collect::<Vec<f64>>()
        .into();
    scenario.integration.t_end = sim_cap_s;
    let setup = scenario.prepare().expect("valid scenario");
    let sim = &setup.simulator;
    let mut state = setup.initial.clone();
    let mut out = std::io::BufWriter::new(std::fs::File::create(series).expect("series file"));
    writeln!(out, "t,spread").expect("write");
    let start = Instant::now();
    let stride = (0.1 / sim.dt).round().max(1.0) as u64;
    let mut diameter_initial = None;
    let mut reached = None;
    let last_eval;
    loop {
        let e = sim.evaluate(&state);
        let spread = state.w_minus_h_spread();
        if diameter_initial.is_none() {
            diameter_initial = Some(hop_diameter(&e.diagram));
        }
        if state.step.is_multiple_of(stride) {
            writeln!(out, "{},{spread:e}", state.t).expect("write");
        }
        if spread < tolerance {
            writeln!(out, "{},{spread:e}", state.t).expect("write");
            reached = Some(state.t);
            last_eval = e;
            break;
        }
        if state.t >= sim_cap_s - 1e-9 || start.elapsed().as_secs_f64() >= wall_cap_s {
            writeln!(out, "{},{spread:e}", state.t).expect("write");
            last_eval = e;
            break;
        }
        sim.advance(&mut state, &e, sim.dt);
    }
    out.flush().expect("write");
    let wall = start.elapsed().as_secs_f64();
    serde_json::json!({
        "n": n,
        "side_m": l,
        "tolerance": tolerance,
        "reached": reached.is_some(),
        "t_reached_s": reached,
        "t_stopped_s": state.t,
        "steps": state.step,
        "spread_at_stop": state.w_minus_h_spread(),
        "wall_s": wall,
        "wall_per_step_s": wall / (state.step.max(1)) as f64,
        "hop_diameter_initial": diameter_initial,
        "hop_diameter_final": hop_diameter(&last_eval.diagram),
        "empty_cells_final": last_eval.massless_cell_count(),
    })
}
