//! Bad output folders give input errors that name the file and the line,
//! never a panic.

use std::path::Path;
use trustcov_viz::testing::{write_run_fixture, FixtureSpec};
use trustcov_viz::{plot_dir, plot_run, PlotOptions, VizError};

fn fixture(dir: &Path) {
    write_run_fixture(dir, &FixtureSpec::paper_a_like(3, 4)).unwrap();
}

fn input_error(r: Result<Vec<std::path::PathBuf>, VizError>) -> String {
    let e = r.expect_err("must fail");
    assert!(e.is_input(), "not an input error: {e}");
    e.to_string()
}

#[test]
fn missing_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let m = input_error(plot_run(&tmp.path().join("nope")));
    assert!(m.contains("nope") && m.contains("not found"), "{m}");
    let m = input_error(plot_dir(&tmp.path().join("nope"), &PlotOptions::default()));
    assert!(m.contains("not found"), "{m}");
}

#[test]
fn folder_without_records() {
    let tmp = tempfile::tempdir().unwrap();
    let m = input_error(plot_dir(tmp.path(), &PlotOptions::default()));
    assert!(
        m.contains("summary.json") && m.contains("compare.json"),
        "{m}"
    );
    let m = input_error(plot_run(tmp.path()));
    assert!(m.contains("summary.json") && m.contains("not found"), "{m}");
}

#[test]
fn malformed_summary() {
    let tmp = tempfile::tempdir().unwrap();
    fixture(tmp.path());
    std::fs::write(tmp.path().join("summary.json"), "{\n \"scenario\": 3\n}").unwrap();
    let m = input_error(plot_run(tmp.path()));
    assert!(m.contains("summary.json") && m.contains("line 2"), "{m}");
}

#[test]
fn summary_with_wrong_lengths() {
    let tmp = tempfile::tempdir().unwrap();
    fixture(tmp.path());
    let p = tmp.path().join("summary.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
    v["final"]["w"] = serde_json::json!([1.0]);
    std::fs::write(&p, v.to_string()).unwrap();
    let m = input_error(plot_run(tmp.path()));
    assert!(m.contains("final.w") && m.contains("n = 3"), "{m}");
}

fn edit_line(path: &Path, line: usize, f: impl Fn(&str) -> String) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[line - 1] = f(&lines[line - 1]);
    std::fs::write(path, lines.join("\n") + "\n").unwrap();
}

#[test]
fn malformed_trajectory_names_the_line() {
    let tmp = tempfile::tempdir().unwrap();
    fixture(tmp.path());
    let p = tmp.path().join("trajectory.csv");
    edit_line(&p, 4, |l| l.replacen(',', ",x", 2).replacen(",x", ",", 1));
    let m = input_error(plot_run(tmp.path()));
    assert!(m.contains("trajectory.csv") && m.contains("line 4"), "{m}");
}

#[test]
fn trajectory_with_a_robot_out_of_range() {
    let tmp = tempfile::tempdir().unwrap();
    fixture(tmp.path());
    let p = tmp.path().join("trajectory.csv");
    edit_line(&p, 3, |l| {
        let mut f: Vec<&str> = l.split(',').collect();
        f[1] = "7";
        f.join(",")
    });
    let m = input_error(plot_run(tmp.path()));
    assert!(
        m.contains("trajectory.csv") && m.contains("line 3") && m.contains("robot index 7"),
        "{m}"
    );
}

#[test]
fn trajectory_with_a_missing_robot() {
    let tmp = tempfile::tempdir().unwrap();
    fixture(tmp.path());
    let p = tmp.path().join("trajectory.csv");
    let text = std::fs::read_to_string(&p).unwrap();
    let lines: Vec<&str> = text
        .lines()
        .enumerate()
        .filter(|(k, _)| *k != 2)
        .map(|(_, l)| l)
        .collect();
    std::fs::write(&p, lines.join("\n") + "\n").unwrap();
    let m = input_error(plot_run(tmp.path()));
    assert!(
        m.contains("trajectory.csv") && m.contains("robot 1 is missing"),
        "{m}"
    );
}

#[test]
fn non_finite_values_are_rejected() {
    let tmp = tempfile::tempdir().unwrap();
    fixture(tmp.path());
    let p = tmp.path().join("metrics.csv");
    edit_line(&p, 3, |l| {
        let mut f: Vec<String> = l.split(',').map(String::from).collect();
        f[2] = "NaN".into();
        f.join(",")
    });
    let m = input_error(plot_run(tmp.path()));
    assert!(
        m.contains("metrics.csv") && m.contains("line 3") && m.contains("finite"),
        "{m}"
    );
}

#[test]
fn empty_metrics() {
    let tmp = tempfile::tempdir().unwrap();
    fixture(tmp.path());
    std::fs::write(tmp.path().join("metrics.csv"), "").unwrap();
    let m = input_error(plot_run(tmp.path()));
    assert!(m.contains("metrics.csv"), "{m}");
}

#[test]
fn malformed_compare_json() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(
        tmp.path().join("compare.json"),
        "{\"scenario\": \"a\", \"runs\": [ {\"law\": 1} ]}",
    )
    .unwrap();
    let m = input_error(plot_dir(tmp.path(), &PlotOptions::default()));
    assert!(m.contains("compare.json"), "{m}");
    std::fs::write(
        tmp.path().join("compare.json"),
        "{\"scenario\": \"a\", \"runs\": [ {\"law\": \"point\", \"dir\": \"../x\", \"sensing_cost_final\": 1, \"cost_W_final\": 1, \"w_minus_h_spread_final\": 0} ]}",
    )
    .unwrap();
    let m = input_error(plot_dir(tmp.path(), &PlotOptions::default()));
    assert!(m.contains("subfolder"), "{m}");
    std::fs::write(
        tmp.path().join("compare.json"),
        "{\"scenario\": \"a\", \"runs\": [ {\"law\": \"point\", \"dir\": \"point\", \"sensing_cost_final\": 1, \"cost_W_final\": 1, \"w_minus_h_spread_final\": 0} ]}",
    )
    .unwrap();
    let m = input_error(plot_dir(tmp.path(), &PlotOptions::default()));
    assert!(m.contains("point") && m.contains("not found"), "{m}");
}
