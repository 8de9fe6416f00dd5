//! The wall time of every step of a whole run, as `trustcov run` takes
//! them: `simulation::run` on a scenario whose `t_end` is set to STEPS
//! steps and whose `record_interval` to the whole run (so only the final
//! step records, and pays H), timed between calls of the progress
//! callback. Prints the median and range of the unrecorded steps after the
//! first three (which map the memory the later ones reuse), and every
//! step's time.
//!
//! ```text
//! cargo run --release -p trustcov --example run_steps -- scenarios/swarm-1e6.toml [STEPS]
//! ```
//!
//! Where `examples/step_profile.rs` times each phase of a step apart, this
//! is the figure issue 10's "one full step" means: everything the run loop
//! does between two steps, freeing the previous evaluation and the
//! convergence checks included.

use std::time::Instant;
use trustcov::simulation::Scenario;

// The allocator of the `trustcov` binary, so that the figures are the CLI's.
mod common;

#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    common::keep_freed_memory();
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .unwrap_or_else(|| "scenarios/swarm-1e5.toml".into());
    let steps: u32 = args.next().and_then(|s| s.parse().ok()).unwrap_or(15);
    let mut scenario = Scenario::load(&path).expect("a valid scenario");
    let integration = &mut scenario.integration;
    integration.t_end = f64::from(steps.max(5)) * integration.dt;
    integration.record_interval = integration.t_end;
    integration.stop_at_convergence = false;
    let setup = scenario.prepare().expect("a valid scenario");
    let mut times = Vec::new();
    let mut last = Instant::now();
    let _ = trustcov::simulation::run(&setup, &mut |_, _| {
        times.push(last.elapsed().as_secs_f64());
        last = Instant::now();
    });
    // The steps after the first three, without the final (recorded) one.
    let mut steady: Vec<f64> = times[3..times.len() - 1].to_vec();
    steady.sort_by(f64::total_cmp);
    println!(
        "{}: {} robots, {} steps; unrecorded steps 4..{}: median {:.3} s, min {:.3} s, max {:.3} s",
        setup.scenario.name,
        setup.initial.len(),
        times.len(),
        times.len() - 1,
        steady[steady.len() / 2],
        steady[0],
        steady[steady.len() - 1]
    );
    let all: Vec<String> = times.iter().map(|t| format!("{t:.3}")).collect();
    println!("every step, s: {}", all.join(" "));
}
