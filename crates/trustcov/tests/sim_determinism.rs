//! Same scenario and seed give byte-identical records whatever the number of
//! threads (the per-robot work runs on rayon for swarms of 64 or more).

use trustcov::simulation::{run, Scenario};

fn big() -> Scenario {
    let n = 120;
    let text = format!(
        r#"name = "threads"
seed = 99
[environment]
box = [0.0, 0.0, 40.0, 40.0]
[robots]
n = {n}
w0 = [{w0}]
h = [{h}]
[integration]
method = "heun"
dt = 0.02
t_end = 0.4
record_interval = 0.1
"#,
        w0 = vec!["1.0"; n].join(", "),
        h = (0..n)
            .map(|i| format!("{}", (i % 7) as f64 / 7.0))
            .collect::<Vec<_>>()
            .join(", "),
    );
    Scenario::from_toml_str(&text, "threads", None).unwrap()
}

fn bytes(threads: usize) -> (String, String) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let setup = big().prepare().unwrap();
        let out = run(&setup, &mut |_, _| {});
        let mut csv = csv::Writer::from_writer(Vec::new());
        for r in &out.trajectory {
            csv.serialize(r).unwrap();
        }
        (
            serde_json::to_string_pretty(&out.summary).unwrap(),
            String::from_utf8(csv.into_inner().unwrap()).unwrap(),
        )
    })
}

#[test]
fn records_do_not_depend_on_the_thread_count() {
    let one = bytes(1);
    let two = bytes(2);
    let three = bytes(3);
    assert!(
        one.0 == two.0 && one.0 == three.0,
        "summary.json differs across thread counts"
    );
    assert!(
        one.1 == two.1 && one.1 == three.1,
        "trajectory.csv differs across thread counts"
    );
    assert!(!one.0.contains("NaN"));
}
