//! `trustcov run`, `compare`, `scenarios`, `scenario show`: outputs, bad
//! input (exit code 2, a message naming the problem, nothing written) and
//! byte-identical results whatever the thread count.

use assert_cmd::Command;
use std::path::Path;

fn trustcov() -> Command {
    Command::cargo_bin("trustcov").unwrap()
}

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

const SMALL: &str = r#"name = "small"
seed = 3
[environment]
box = [0.0, 0.0, 6.0, 4.0]
[robots]
n = 4
positions = "random"
w0 = [1.0, 1.0, 1.0, 1.0]
h = [1.0, 0.5, 1.0, 1.0]
[integration]
dt = 0.05
t_end = 1.0
record_interval = 0.25
"#;

#[test]
fn run_writes_the_three_records() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("a");
    let assert = trustcov()
        .args(["run", "paper-a", "--t-end", "2", "--no-plots", "--out"])
        .arg(&out)
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&assert.get_output().stdout).to_string();
    assert!(
        stdout.contains("paper-a") && stdout.contains("cost W"),
        "{stdout}"
    );

    let s = read_json(&out.join("summary.json"));
    for key in [
        "scenario",
        "n",
        "law",
        "dt",
        "t_end",
        "steps",
        "initial",
        "final",
        "metrics",
        "environment",
        "scenario_toml",
    ] {
        assert!(s.get(key).is_some(), "summary.json lacks {key}");
    }
    assert_eq!(s["scenario"], "paper-a");
    assert_eq!(s["n"], 10);
    assert_eq!(s["law"], "point");
    assert_eq!(s["steps"], 200);
    for snap in ["initial", "final"] {
        for key in ["t", "p", "w", "h", "w_minus_h", "mass", "area", "centroid"] {
            assert!(s[snap].get(key).is_some(), "{snap} lacks {key}");
        }
        assert_eq!(s[snap]["p"].as_array().unwrap().len(), 10);
        let area: f64 = s[snap]["area"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| a.as_f64().unwrap())
            .sum();
        assert!((area - 100.0).abs() < 1e-9);
    }
    assert_eq!(s["final"]["t"], 2.0);
    for key in [
        "cost_W_initial",
        "cost_W_final",
        "cost_W_max_increase",
        "cost_H_final",
        "sensing_cost_final",
        "w_minus_h_spread_final",
        "max_centroid_distance_final",
        "empty_cell_steps",
        "converged",
    ] {
        assert!(s["metrics"].get(key).is_some(), "metrics lacks {key}");
    }
    // The embedded scenario is the resolved one, with the override applied.
    let toml_text = s["scenario_toml"].as_str().unwrap();
    assert!(toml_text.contains("t_end = 2.0"), "{toml_text}");
    assert!(toml_text.contains("[environment]") && toml_text.contains("[density]"));

    // 21 recorded steps (t = 0, 0.1, ..., 2).
    let mut traj = csv::Reader::from_path(out.join("trajectory.csv")).unwrap();
    let header: Vec<String> = traj.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        header,
        ["t", "robot", "x", "y", "w", "h", "mass", "cx", "cy", "step"]
    );
    let rows = traj.records().count();
    assert_eq!(rows, 21 * 10);
    let mut metrics = csv::Reader::from_path(out.join("metrics.csv")).unwrap();
    let header: Vec<String> = metrics
        .headers()
        .unwrap()
        .iter()
        .map(String::from)
        .collect();
    assert_eq!(header[0], "t");
    assert!(header.contains(&"cost_W".to_string()) && header.contains(&"sensing_cost".to_string()));
    assert_eq!(metrics.records().count(), 21);
    // No temporary folder left behind.
    let leftovers: Vec<_> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers.len(), 1, "{leftovers:?}");
}

#[test]
fn quiet_prints_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("small.toml");
    std::fs::write(&file, SMALL).unwrap();
    trustcov()
        .arg("run")
        .arg(&file)
        .args(["--quiet", "--no-plots", "--out"])
        .arg(tmp.path().join("o"))
        .assert()
        .success()
        .stdout("");
}

#[test]
fn same_seed_same_bytes_whatever_the_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let n = 100;
    let text = format!(
        "name = \"many\"\nseed = 11\n[environment]\nbox = [0.0, 0.0, 30.0, 30.0]\n[robots]\nn = {n}\nw0 = [{}]\nh = [{}]\n[integration]\ndt = 0.05\nt_end = 0.5\n",
        vec!["1.0"; n].join(", "),
        (0..n).map(|i| if i % 3 == 0 { "0.4" } else { "1.0" }).collect::<Vec<_>>().join(", ")
    );
    let file = tmp.path().join("many.toml");
    std::fs::write(&file, text).unwrap();
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        // The same command line (it is recorded) in two folders.
        let cwd = tmp.path().join(format!("t{threads}"));
        std::fs::create_dir(&cwd).unwrap();
        let out = cwd.join("o");
        trustcov()
            .current_dir(&cwd)
            .env("RAYON_NUM_THREADS", threads)
            .arg("run")
            .arg(&file)
            .args(["--quiet", "--no-plots", "--out", "o"])
            .assert()
            .success();
        outputs.push([
            std::fs::read(out.join("summary.json")).unwrap(),
            std::fs::read(out.join("trajectory.csv")).unwrap(),
            std::fs::read(out.join("metrics.csv")).unwrap(),
        ]);
    }
    assert!(
        outputs[0] == outputs[1],
        "outputs differ between 1 and 2 threads"
    );
}

/// Runs `trustcov run ARGS --out DIR`; checks exit code 2, that stderr names
/// every `needles`, that there is no panic and that DIR was not created.
fn rejects(setup: impl FnOnce(&Path) -> Vec<String>, needles: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let args = setup(tmp.path());
    let out = tmp.path().join("out");
    let assert = trustcov()
        .arg("run")
        .args(&args)
        .args(["--quiet", "--no-plots", "--out"])
        .arg(&out)
        .assert()
        .code(2);
    let stderr = String::from_utf8_lossy(&assert.get_output().stderr).to_string();
    for n in needles {
        assert!(
            stderr.contains(n),
            "{args:?}: stderr lacks {n:?}:\n{stderr}"
        );
    }
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out.exists(), "{args:?}: the output folder was created");
    let entries: Vec<_> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert!(
        entries
            .iter()
            .all(|e| e.to_string_lossy().ends_with(".toml")),
        "{entries:?}"
    );
}

fn with_file(text: String) -> impl FnOnce(&Path) -> Vec<String> {
    move |dir: &Path| {
        let f = dir.join("s.toml");
        std::fs::write(&f, text).unwrap();
        vec![f.display().to_string()]
    }
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    rejects(
        |_| vec!["paper-z".into()],
        &["unknown scenario", "paper-z", "paper-a"],
    );
    rejects(
        |d| vec![d.join("missing.toml").display().to_string()],
        &["missing.toml"],
    );
    rejects(with_file(SMALL.replace("n = 4", "n = = 4")), &["line 6"]);
    rejects(
        with_file(SMALL.replace("dt = 0.05", "dt = 0.05\nspeed = 2")),
        &["speed", "line 12"],
    );
    rejects(
        with_file(SMALL.replace("n = 4", "n = 0")),
        &["robots.n", "line 6"],
    );
    rejects(
        with_file(SMALL.replace(
            "positions = \"random\"",
            "positions = [[1.0, 1.0], [2.0, 1.0], [7.0, 1.0], [3.0, 3.0]]",
        )),
        &["robots.positions", "outside", "line 7"],
    );
    rejects(
        with_file(SMALL.replace("dt = 0.05", "dt = 0.0")),
        &["integration.dt", "line 11"],
    );
    rejects(
        with_file(SMALL.replace("dt = 0.05", "dt = -0.05")),
        &["integration.dt", "positive"],
    );
    rejects(
        with_file(SMALL.replace("h = [1.0, 0.5, 1.0, 1.0]", "h = [1.0, 0.5]")),
        &["robots.h", "2 values", "line 9"],
    );
    rejects(
        with_file(SMALL.replace(
            "w0 = [1.0, 1.0, 1.0, 1.0]",
            "w0 = [1.0, 1.0, 1.0, 1.0, 1.0]",
        )),
        &["robots.w0", "line 8"],
    );
    rejects(
        |_| vec!["paper-a".into(), "--dt".into(), "0".into()],
        &["integration.dt", "positive"],
    );
    rejects(
        |_| vec!["paper-a".into(), "--dt".into(), "-1".into()],
        &["integration.dt"],
    );
    rejects(
        |_| vec!["paper-a".into(), "--dt".into(), "2".into()],
        &["k_p * dt"],
    );
    rejects(
        |_| vec!["paper-a".into(), "--law".into(), "best".into()],
        &["best"],
    );
    rejects(
        |_| vec!["paper-a".into(), "--t-end".into(), "0".into()],
        &["integration.t_end"],
    );
}

#[test]
fn an_existing_folder_is_replaced_only_on_success() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("keep");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("marker"), "old").unwrap();
    trustcov()
        .args([
            "run",
            "paper-a",
            "--dt",
            "0",
            "--quiet",
            "--no-plots",
            "--out",
        ])
        .arg(&out)
        .assert()
        .code(2);
    assert!(out.join("marker").exists());
    let file = tmp.path().join("small.toml");
    std::fs::write(&file, SMALL).unwrap();
    // A folder trustcov did not write is not replaced without --force...
    trustcov()
        .arg("run")
        .arg(&file)
        .args(["--quiet", "--no-plots", "--out"])
        .arg(&out)
        .assert()
        .code(2);
    assert!(out.join("marker").exists());
    // ... and is written with it, its own file kept.
    trustcov()
        .arg("run")
        .arg(&file)
        .args(["--quiet", "--no-plots", "--force", "--out"])
        .arg(&out)
        .assert()
        .success();
    assert_eq!(std::fs::read_to_string(out.join("marker")).unwrap(), "old");
    assert!(out.join("summary.json").exists());
}

#[test]
fn compare_writes_one_folder_per_law_and_the_table() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("small.toml");
    std::fs::write(&file, SMALL).unwrap();
    let out = tmp.path().join("cmp");
    let assert = trustcov()
        .arg("compare")
        .arg(&file)
        .args(["--no-plots", "--out"])
        .arg(&out)
        .assert()
        .success();
    let stdout = String::from_utf8_lossy(&assert.get_output().stdout).to_string();
    assert!(
        stdout.contains("point") && stdout.contains("oracle") && stdout.contains("sensing"),
        "{stdout}"
    );
    let c = read_json(&out.join("compare.json"));
    assert_eq!(c["scenario"], "small");
    let runs = c["runs"].as_array().unwrap();
    let laws: Vec<&str> = runs.iter().map(|r| r["law"].as_str().unwrap()).collect();
    assert_eq!(laws, ["point", "fixed", "oracle"]);
    let mut initial = Vec::new();
    for r in runs {
        let dir = out.join(r["dir"].as_str().unwrap());
        let s = read_json(&dir.join("summary.json"));
        assert_eq!(s["law"], r["law"]);
        assert_eq!(s["metrics"]["sensing_cost_final"], r["sensing_cost_final"]);
        assert_eq!(s["metrics"]["cost_W_final"], r["cost_W_final"]);
        assert!(dir.join("trajectory.csv").exists() && dir.join("metrics.csv").exists());
        initial.push(s["initial"]["p"].clone());
    }
    assert!(
        initial.iter().all(|p| *p == initial[0]),
        "the laws started from different positions"
    );
}

#[test]
fn scenarios_are_listed_and_shown_as_runnable_toml() {
    let assert = trustcov().arg("scenarios").assert().success();
    let stdout = String::from_utf8_lossy(&assert.get_output().stdout).to_string();
    for name in ["paper-a", "paper-b", "paper-c"] {
        assert!(stdout.contains(name), "{stdout}");
    }
    let tmp = tempfile::tempdir().unwrap();
    let shown = trustcov()
        .args(["scenario", "show", "paper-c"])
        .assert()
        .success();
    let text = String::from_utf8_lossy(&shown.get_output().stdout).to_string();
    assert!(text.contains("gaussian-mixture"));
    let file = tmp.path().join("mine.toml");
    std::fs::write(&file, text).unwrap();
    let out = tmp.path().join("o");
    trustcov()
        .arg("run")
        .arg(&file)
        .args(["--t-end", "0.1", "--quiet", "--no-plots", "--out"])
        .arg(&out)
        .assert()
        .success();
    assert_eq!(read_json(&out.join("summary.json"))["scenario"], "paper-c");
    trustcov()
        .args(["scenario", "show", "nope"])
        .assert()
        .code(2);
}

#[test]
fn raster_paths_are_resolved_against_the_scenario_file() {
    let tmp = tempfile::tempdir().unwrap();
    let sub = tmp.path().join("scen");
    std::fs::create_dir(&sub).unwrap();
    std::fs::write(sub.join("phi.csv"), "1,2\n3,4\n").unwrap();
    let text = SMALL.replace(
        "[robots]",
        "[density]\nkind = \"raster\"\npath = \"phi.csv\"\n[robots]",
    );
    std::fs::write(sub.join("r.toml"), text).unwrap();
    let out = tmp.path().join("o");
    // Run from another folder: the relative raster path must still be found.
    trustcov()
        .current_dir(tmp.path())
        .args(["run", "scen/r.toml", "--quiet", "--no-plots", "--out", "o"])
        .assert()
        .success();
    let s = read_json(&out.join("summary.json"));
    let toml_text = s["scenario_toml"].as_str().unwrap();
    let abs = std::fs::canonicalize(sub.join("phi.csv")).unwrap();
    assert!(
        toml_text.contains(&abs.display().to_string()),
        "{toml_text}"
    );
    // Total mass of the raster over Q: its mean value 2.5 times |Q| = 24.
    let mass: f64 = s["initial"]["mass"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m.as_f64().unwrap())
        .sum();
    assert!((mass - 60.0).abs() < 1e-9, "{mass}");
}
