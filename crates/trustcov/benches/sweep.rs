//! Runs per second of a paper-a sweep on 2 threads (rayon over runs, each
//! run single-threaded): 8 runs of paper-a (t_end = 10 s, 1000 Euler steps)
//! per iteration, run files written to a temporary folder.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use trustcov::simulation::sweep::{execute, LoadedSpec, Plan, Shard, SweepFolder};

const SPEC: &str = "base = \"paper-a\"\nseeds = { from = 1, to = 8 }\n[set]\nt_end = 10.0\n";

fn sweep(c: &mut Criterion) {
    let spec = LoadedSpec::parse(SPEC, "bench", ".".into()).unwrap();
    let plan = Plan::new(spec).unwrap();
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    g.throughput(Throughput::Elements(plan.len() as u64));
    for threads in [1, 2] {
        g.bench_function(format!("paper-a_8_runs_10s_{threads}_threads"), |b| {
            b.iter(|| {
                let dir = tempfile::tempdir().unwrap();
                let folder = SweepFolder::open(&dir.path().join("sweep"), &plan.spec).unwrap();
                execute(&plan, &folder, Shard::ALL, threads, &|_, _| {}).unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, sweep);
criterion_main!(benches);
