//! Where one simulator step's time goes: the power diagram (cold, and
//! warm-started from the previous step's, as `trustcov run` does from
//! `WARM_START_MIN_ROBOTS` robots on), the robots' updates (moments, trust
//! law, control), W, the integrator and the metrics of a recorded step (H
//! is a second, unweighted diagram: cold, and warm-started from the power
//! diagram), measured in process CPU seconds (all threads summed, from
//! `/proc/self/stat`, 10 ms ticks), so that the figures mean something on a
//! shared machine. Each step is first taken (not timed), then its state is
//! evaluated both ways; the warm and cold cells are checked equal, and the
//! evaluation `trustcov run` makes (`Simulator::evaluate_warm`: the
//! warm-started diagram, then the updates) is timed too, its updates checked
//! equal to the separate phases'. One untimed step comes first (it maps the
//! memory the later steps reuse).
//!
//! ```text
//! cargo run --release -p trustcov --example step_profile -- scenarios/swarm-1e5.toml [STEPS]
//! ```

use trustcov::geometry::{power_diagram, power_diagram_warm};
use trustcov::model::cost::cost_h_warm;
use trustcov::model::cost_h;

// The allocator of the `trustcov` binary, so that the figures are the CLI's.
mod common;
use common::{cpu_seconds, keep_freed_memory};

#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;
use trustcov::simulation::Scenario;

/// Times `f` in CPU and wall seconds.
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64, f64) {
    let (c0, w0) = (cpu_seconds(), std::time::Instant::now());
    let out = f();
    (out, cpu_seconds() - c0, w0.elapsed().as_secs_f64())
}

fn main() {
    keep_freed_memory();
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "scenarios/swarm-1e5.toml".into());
    let steps: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(3);
    let scenario = Scenario::load(&path).expect("a valid scenario");
    let setup = scenario.prepare().expect("a valid scenario");
    let sim = &setup.simulator;
    let mut state = setup.initial.clone();
    let names = [
        "sites",
        "diagram, cold",
        "diagram, warm-started",
        "updates (moments, trust, control)",
        "cost W",
        "integrator (Euler apply)",
        "metrics: cost H, cold",
        "metrics: cost H, warm-started",
        "metrics: the others",
        "diagram + updates as `trustcov run` makes them (evaluate_warm)",
    ];
    // The phases of one step as `trustcov run` takes it (warm-started).
    let in_step = [0, 2, 3, 4, 5, 7, 8];
    let mut cpu = [0.0f64; 10];
    let mut wall = [0.0f64; 10];
    let counting = std::cell::Cell::new(false);
    let mut add = |k: usize, c: f64, w: f64| {
        if counting.get() {
            cpu[k] += c;
            wall[k] += w;
        }
    };
    let mut eval = sim.evaluate(&state);
    let (env, density) = (&sim.environment, sim.density.as_ref());
    // One step more than timed: the first maps (and the kernel zeroes) the
    // pages every later step reuses, and would charge that to whichever
    // phase first needs more memory.
    for step in 0..=steps {
        counting.set(step > 0);
        let (_, c, w) = timed(|| sim.advance(&mut state, &eval, sim.dt));
        add(5, c, w);
        let (sites, c, w) = timed(|| state.sites());
        add(0, c, w);
        // The cold diagram's shape only, so that the warm one is built with
        // the same memory in use as in `trustcov run`.
        let shape = |d: &trustcov::geometry::PowerDiagram| -> Vec<(usize, usize)> {
            d.cells()
                .map(|c| (c.vertices.len(), c.neighbors.len()))
                .collect()
        };
        let (cold, c, w) = timed(|| shape(&power_diagram(&sites, env)));
        add(1, c, w);
        let (diagram, c, w) = timed(|| power_diagram_warm(&sites, env, &eval.diagram));
        add(2, c, w);
        assert!(cold == shape(&diagram), "warm and cold cells differ");
        let (updates, c, w) = timed(|| sim.updates(&state, &diagram));
        add(3, c, w);
        let (fused, c, w) = timed(|| sim.evaluate_warm(&state, &eval));
        add(9, c, w);
        assert!(
            fused.updates == updates,
            "evaluate_warm and the separate phases differ"
        );
        eval = trustcov::simulation::Evaluation { diagram, updates };
        let (_, c, w) = timed(|| eval.cost_w(&state.weights));
        add(4, c, w);
        let (h_cold, c, w) = timed(|| cost_h(&state.positions, env, density));
        add(6, c, w);
        let (h_warm, c, w) = timed(|| cost_h_warm(&state.positions, env, density, &eval.diagram));
        add(7, c, w);
        assert!((h_cold - h_warm).abs() <= 1e-12 * h_cold.abs());
        let (_, c, w) = timed(|| {
            (
                eval.sensing_cost(&state.health),
                state.w_minus_h_spread(),
                eval.max_centroid_distance(&state.positions),
                eval.massless_cell_count(),
            )
        });
        add(8, c, w);
    }
    println!(
        "{path}: n = {}, {steps} steps, {} rayon threads; per step:",
        state.len(),
        rayon::current_num_threads()
    );
    println!("| phase | CPU s | wall s |\n|---|---|---|");
    for k in 0..names.len() {
        println!(
            "| {} | {:.3} | {:.3} |",
            names[k],
            cpu[k] / steps as f64,
            wall[k] / steps as f64
        );
    }
    let total = |phases: &[usize], v: &[f64; 10]| phases.iter().map(|&k| v[k]).sum::<f64>();
    let cold_step = [0, 1, 3, 4, 5, 6, 8];
    let fused_step = [0, 9, 4, 5, 7, 8];
    let unrecorded = [0, 9, 4, 5];
    for (what, phases) in [
        ("recorded step, cold", &cold_step[..]),
        ("recorded step, warm-started", &in_step[..]),
        ("recorded step as `trustcov run` takes it", &fused_step[..]),
        (
            "unrecorded step (no metrics) as `trustcov run` takes it",
            &unrecorded[..],
        ),
    ] {
        println!(
            "| {what} | {:.3} | {:.3} |",
            total(phases, &cpu) / steps as f64,
            total(phases, &wall) / steps as f64
        );
    }
}
