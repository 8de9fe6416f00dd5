//! A swarm run's crashed robot in the figures: no cell once it is down (the
//! cells are those of the robots still running), a cross at its last
//! position, and the legend and caption saying when it crashed, as the
//! `swarm` object of `summary.json` records it.

mod common;

use common::*;
use std::path::Path;
use trustcov::simulation::records::Summary;
use trustcov_viz::testing::{write_run_fixture, FixtureSpec};
use trustcov_viz::{plot_run_with, read_run};

/// Robot 3 (index 2) of a 6-robot fixture of 20 steps is down from step
/// `from` to the end, as `trustcov-swarm` writes it for a crash after its
/// state of step `from - 1`.
fn crashed_fixture(dir: &Path, from: u64) -> Summary {
    let mut spec = FixtureSpec::paper_a_like(6, 20);
    spec.t_end = 20.0;
    spec.gain = 0.4;
    write_run_fixture(dir, &spec).unwrap();
    let path = dir.join("summary.json");
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let dt = doc["dt"].as_f64().unwrap();
    let robots: Vec<serde_json::Value> = (0..6)
        .map(|i| {
            if i == 2 {
                serde_json::json!({"robot": 2, "crashed": true, "crashed_at": (from - 1) as f64 * dt,
                                   "restarts": 0, "absent": [[from, 21]], "steps": from - 1})
            } else {
                serde_json::json!({"robot": i, "crashed": false, "crashed_at": null,
                                   "restarts": 0, "absent": [], "steps": 20})
            }
        })
        .collect();
    doc["swarm"] = serde_json::json!({"mode": "sync", "robots": robots});
    std::fs::write(&path, serde_json::to_string_pretty(&doc).unwrap()).unwrap();
    serde_json::from_value(doc).unwrap()
}

#[test]
fn a_crashed_robot_has_no_cell_in_the_final_configuration_and_is_named_in_the_legend() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let s = crashed_fixture(dir, 13);
    plot_run_with(dir, &still_options()).unwrap();
    // Brute force: the initial cells of all six, the final cells of the
    // five robots still running.
    let initial = owners_by_sampling(&s.initial.p, &s.initial.w, 10.0, 400);
    let alive = |v: &[[f64; 2]]| -> Vec<[f64; 2]> {
        v.iter()
            .enumerate()
            .filter(|(i, _)| *i != 2)
            .map(|(_, x)| *x)
            .collect()
    };
    let alive_w: Vec<f64> = s
        .final_state
        .w
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != 2)
        .map(|(_, w)| *w)
        .collect();
    let last = owners_by_sampling(&alive(&s.final_state.p), &alive_w, 10.0, 400);
    assert_eq!(
        (initial, last),
        (6, 5),
        "every cell of this fixture is non-empty"
    );
    let el = svg_elements(dir, "configuration.svg");
    assert_eq!(count(&el, "polygon"), initial + last);
    let text = std::fs::read_to_string(dir.join("configuration.svg")).unwrap();
    // dt = 1 s: down from step 13, so its last state was at t = 12 s.
    assert_eq!(s.dt, 1.0);
    let label = "robot 3 crashed at t = 12 s";
    assert!(text.contains(label), "legend lacks {label:?}");
    let report = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(report.contains(label), "caption lacks {label:?}");
}

#[test]
fn the_downtime_is_read_from_the_summary_and_a_bad_entry_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let s = crashed_fixture(dir, 13);
    let data = read_run(dir).unwrap();
    assert!(!data.downtime.is_down(2, 12));
    assert!(data.downtime.is_down(2, 13) && data.downtime.is_down(2, 20));
    assert!(!data.downtime.is_down(1, 20));
    assert_eq!(data.downtime.crashes(), vec![(2, 12.0 * s.dt)]);
    // An absence that ends before it starts names its entry.
    let path = dir.join("summary.json");
    let mut doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    doc["swarm"]["robots"][2]["absent"] = serde_json::json!([[21, 13]]);
    std::fs::write(&path, doc.to_string()).unwrap();
    let e = read_run(dir).unwrap_err().to_string();
    assert!(e.contains("swarm.robots[2].absent"), "{e}");
}

fn svg_elements(dir: &Path, name: &str) -> Vec<(String, String)> {
    let text = std::fs::read_to_string(dir.join(name)).unwrap();
    assert!(!text.contains("NaN"), "{name} contains NaN");
    xml_elements(&text, "svg")
}
