//! Swarm throughput on this machine (a bench binary, not a test):
//! `cargo bench -p trustcov-swarm --bench swarm`.
//!
//! - in-memory bus, sync mode, all robots in one process: steps per second
//!   and verified messages per second for 10, 50 and 100 robots;
//! - Zenoh on loopback through the launcher: one OS process per robot at 10
//!   and 50 robots, and several robots per process (each its own robot on its
//!   own thread, sharing only the Zenoh session) at 50 and 100: steps per
//!   second, messages per second and per-step latency of the stepping loop
//!   (the slowest robot's loop time over the steps; start-up excluded, and
//!   also given as the whole wall time).
//!
//! Every message is signed and verified in both.

use std::process::Command;
use std::time::Instant;
use trustcov::simulation::{Overrides, Scenario};
use trustcov_swarm::config::{FaultsSpec, SwarmScenario, SwarmSpec};
use trustcov_swarm::memory::MemorySwarm;

/// paper-a scaled to `n` robots (the box grows with sqrt(n) to keep the
/// cells' size), robot 1 with low health.
fn scaled(n: usize, t_end: f64) -> Scenario {
    let mut s = Scenario::builtin("paper-a").unwrap();
    let side = 10.0 * (n as f64 / 10.0).sqrt();
    s.environment.bbox = Some([0.0, 0.0, side, side]);
    s.robots.n = n;
    s.robots.w0 = trustcov::simulation::scenario::Values::All(1.0);
    s.robots.h = trustcov::simulation::scenario::Values::Each(
        (0..n).map(|i| if i == 1 { 0.2 } else { 1.0 }).collect(),
    );
    s.apply_overrides(&Overrides {
        t_end: Some(t_end),
        ..Default::default()
    })
    .unwrap();
    s
}

fn memory(n: usize, steps: usize) {
    let sc = SwarmScenario::new(
        scaled(n, steps as f64 * 0.01),
        SwarmSpec::default(),
        FaultsSpec::default(),
    )
    .unwrap();
    let mut swarm = MemorySwarm::new(sc, 1);
    let start = Instant::now();
    for _ in 0..steps {
        swarm.step();
    }
    let secs = start.elapsed().as_secs_f64();
    let msgs = swarm.report().total.accepted;
    println!(
        "memory  n = {n:>3}: {:>8.1} steps/s, {:>9.0} messages/s, {:>7.2} ms/step",
        steps as f64 / secs,
        msgs as f64 / secs,
        1e3 * secs / steps as f64
    );
}

fn zenoh(n: usize, per_process: usize, steps: usize) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("scaled.toml");
    std::fs::write(&file, scaled(n, steps as f64 * 0.01).to_toml()).unwrap();
    let out = dir.path().join("run");
    let start = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_trustcov-swarm"))
        .args([
            "run",
            file.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(["--robots-per-process", &per_process.to_string()])
        .args(["--timeout", "400"])
        .output()
        .unwrap();
    let wall = start.elapsed().as_secs_f64();
    if !o.status.success() {
        println!(
            "zenoh   n = {n:>3}: failed: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        return;
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let msgs = s["swarm"]["accepted"].as_u64().unwrap();
    let secs = s["swarm"]["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["seconds"].as_f64().unwrap())
        .fold(0.0, f64::max);
    println!(
        "zenoh   n = {n:>3}, {per_process:>2} per process: {:>8.1} steps/s, {:>9.0} messages/s, {:>7.2} ms/step (loop {secs:.1} s, wall {wall:.1} s with start-up, {} processes)",
        steps as f64 / secs,
        msgs as f64 / secs,
        1e3 * secs / steps as f64,
        n.div_ceil(per_process),
    );
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    // `cargo bench -p trustcov-swarm --bench swarm -- zenoh` runs only the
    // Zenoh part (or `memory` the other).
    let only: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let want = |part: &str| only.is_empty() || only.iter().any(|o| o == part);
    if want("memory") {
        for (n, steps) in [(10, 500), (50, 100), (100, 30)] {
            memory(n, steps);
        }
    }
    if want("zenoh") {
        for (n, per, steps) in [(10, 1, 500), (50, 1, 100), (50, 5, 100), (100, 10, 50)] {
            zenoh(n, per, steps);
        }
    }
}
