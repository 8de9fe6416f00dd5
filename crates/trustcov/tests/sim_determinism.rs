//! Same scenario and seed give byte-identical records whatever the number of
//! threads (the per-robot work runs on rayon for swarms of 64 or more).

use trustcov::simulation::{run, Scenario};

mod common;

fn big() -> Scenario {
    let n = 120;
    let h: Vec<String> = (0..n)
        .map(|i| format!("{}", (i % 7) as f64 / 7.0))
        .collect();
    common::box_scenario(
        "threads",
        99,
        [0.0, 0.0, 40.0, 40.0],
        &format!(
            "n = {n}\nw0 = [{}]\nh = [{}]",
            vec!["1.0"; n].join(", "),
            h.join(", ")
        ),
        "[integration]\nmethod = \"heun\"\ndt = 0.02\nt_end = 0.4\nrecord_interval = 0.1",
    )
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
