//! Where one simulator step's time goes: the power diagram, the robots'
//! updates (moments, trust law, control), W, the integrator and the metrics of
//! a recorded step (H is a second, unweighted diagram), measured in process
//! CPU seconds (all threads summed, from `/proc/self/stat`, 10 ms ticks), so
//! that the figures mean something on a shared machine.
//!
//! ```text
//! cargo run --release -p trustcov --example step_profile -- scenarios/swarm-1e5.toml [STEPS]
//! ```

use trustcov::model::cost_h;

// The allocator of the `trustcov` binary, so that the figures are the CLI's.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;
use trustcov::simulation::Scenario;

/// User + system CPU seconds of this process so far (Linux).
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the parenthesized command name; utime and stime are the
    // 14th and 15th fields of the line (the 12th and 13th after it).
    let rest = stat.rsplit_once(')').map(|(_, r)| r).unwrap_or("");
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |k: usize| {
        fields
            .get(k)
            .and_then(|f| f.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    (ticks(11) + ticks(12)) / 100.0
}

/// Times `f` in CPU and wall seconds.
fn timed<T>(f: impl FnOnce() -> T) -> (T, f64, f64) {
    let (c0, w0) = (cpu_seconds(), std::time::Instant::now());
    let out = f();
    (out, cpu_seconds() - c0, w0.elapsed().as_secs_f64())
}

fn main() {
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
        "diagram",
        "updates (moments, trust, control)",
        "cost W",
        "integrator (Euler apply)",
        "metrics: cost H (2nd diagram)",
        "metrics: the others",
    ];
    let mut cpu = [0.0f64; 7];
    let mut wall = [0.0f64; 7];
    let mut add = |k: usize, c: f64, w: f64| {
        cpu[k] += c;
        wall[k] += w;
    };
    for _ in 0..steps {
        let (sites, c, w) = timed(|| state.sites());
        add(0, c, w);
        let (diagram, c, w) = timed(|| trustcov::geometry::power_diagram(&sites, &sim.environment));
        add(1, c, w);
        let (updates, c, w) = timed(|| sim.updates(&state, &diagram));
        add(2, c, w);
        let eval = trustcov::simulation::Evaluation { diagram, updates };
        let (_, c, w) = timed(|| eval.cost_w(&state.weights));
        add(3, c, w);
        let (_, c, w) = timed(|| cost_h(&state.positions, &sim.environment, sim.density.as_ref()));
        add(5, c, w);
        let (_, c, w) = timed(|| {
            (
                eval.sensing_cost(&state.health),
                state.w_minus_h_spread(),
                eval.max_centroid_distance(&state.positions),
                eval.massless_cell_count(),
            )
        });
        add(6, c, w);
        let (_, c, w) = timed(|| sim.advance(&mut state, &eval, sim.dt));
        add(4, c, w);
    }
    println!(
        "{path}: n = {}, {steps} steps, {} rayon threads; per step:",
        state.len(),
        rayon::current_num_threads()
    );
    println!("| phase | CPU s | wall s |\n|---|---|---|");
    for k in 0..7 {
        println!(
            "| {} | {:.3} | {:.3} |",
            names[k],
            cpu[k] / steps as f64,
            wall[k] / steps as f64
        );
    }
    let (c, w): (f64, f64) = (cpu.iter().sum(), wall.iter().sum());
    println!(
        "| total | {:.3} | {:.3} |",
        c / steps as f64,
        w / steps as f64
    );
}
