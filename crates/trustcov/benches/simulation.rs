//! Whole simulator runs: scenario paper-a (10 robots, 10,000 Euler steps,
//! records every 0.1 s) and a 1,000-robot swarm on Q = [0,100]^2 for 50 steps
//! (extrapolate x20 for the 1,000-step figure).
//!
//! `cargo bench -p trustcov --bench simulation` (add `-- --quick` for a
//! short measurement).

use criterion::{criterion_group, criterion_main, Criterion};

// The allocator the `trustcov` binary uses.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;
use std::time::Duration;
use trustcov::simulation::{run, Scenario};

fn big_swarm(n: usize, steps: usize) -> Scenario {
    let dt = 0.01;
    let text = format!(
        r#"name = "swarm-{n}"
seed = 5
[environment]
box = [0.0, 0.0, 100.0, 100.0]
[robots]
n = {n}
w0 = [{w0}]
h = [{h}]
[integration]
dt = {dt}
t_end = {t_end}
record_interval = 0.1
"#,
        w0 = vec!["1.0"; n].join(", "),
        h = (0..n)
            .map(|i| format!("{:.3}", 0.2 + 0.8 * ((i * 37) % 101) as f64 / 100.0))
            .collect::<Vec<_>>()
            .join(", "),
        t_end = steps as f64 * dt,
    );
    Scenario::from_toml_str(&text, "bench", None).unwrap()
}

fn simulation(c: &mut Criterion) {
    let mut group = c.benchmark_group("simulation");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(5));
    let paper_a = Scenario::builtin("paper-a").unwrap().prepare().unwrap();
    group.bench_function("paper-a 10 robots x 10000 steps", |b| {
        b.iter(|| run(&paper_a, &mut |_, _| {}))
    });
    let swarm = big_swarm(1000, 50).prepare().unwrap();
    group.bench_function("1000 robots x 50 steps", |b| {
        b.iter(|| run(&swarm, &mut |_, _| {}))
    });
    group.finish();
}

criterion_group!(benches, simulation);
criterion_main!(benches);
