//! Runs past `SUMMARY_MAX_ROBOTS` robots: `summary.json` stays small, every
//! robot's final state is in `final_state.csv` (hashed in `files`), and the
//! figures are small PNGs drawn from the recorded sample, by `run` and by
//! `plot`. The scenarios are made cheap: two Euler steps.

use assert_cmd::Command;
use std::collections::BTreeMap;
use std::path::Path;
use trustcov::simulation::records::{FINAL_STATE_FILE, SUMMARY_MAX_ROBOTS};

fn trustcov() -> Command {
    Command::cargo_bin("trustcov").unwrap()
}

/// The density value (uniform).
const DENSITY: f64 = 2.0;

/// A scenario of `n` robots on a square of about 10 m^2 per robot, uniform
/// density [`DENSITY`], two steps, trajectory of `sample` robots.
fn scenario(n: usize, sample: usize) -> (String, f64) {
    let side = (10.0 * n as f64).sqrt().round();
    let text = format!(
        r#"name = "large-{n}"
seed = 11
[environment]
box = [0.0, 0.0, {side}, {side}]
[density]
kind = "uniform"
value = {DENSITY}
[robots]
n = {n}
positions = "random"
w0 = 1.0
h = {{ uniform = [0.2, 1.0] }}
[control]
law = "point"
[integration]
method = "euler"
dt = 0.01
t_end = 0.02
record_interval = 0.01
[output]
trajectory = {{ sample = {sample} }}
"#
    );
    (text, side)
}

/// Runs `scenario` into `dir/out` with `extra` arguments.
fn run(dir: &Path, text: &str, extra: &[&str]) -> std::path::PathBuf {
    let file = dir.join("s.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let r = trustcov()
        .arg("run")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .args(extra)
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    out
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// The rows of a CSV file as maps column -> text.
fn rows(path: &Path) -> Vec<BTreeMap<String, String>> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            header
                .iter()
                .cloned()
                .zip(rec.iter().map(String::from))
                .collect()
        })
        .collect()
}

fn num(row: &BTreeMap<String, String>, k: &str) -> f64 {
    row[k].parse().unwrap()
}

/// Width and height from a PNG header, after checking its signature.
fn png_size(path: &Path) -> (u32, u32) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    let be = |k: usize| u32::from_be_bytes([b[k], b[k + 1], b[k + 2], b[k + 3]]);
    (be(16), be(20))
}

#[test]
fn a_large_run_keeps_summary_small_and_every_final_state_in_its_own_file() {
    let tmp = tempfile::tempdir().unwrap();
    let n = 2 * SUMMARY_MAX_ROBOTS;
    let (text, side) = scenario(n, 150);
    let out = run(tmp.path(), &text, &[]);
    let bytes = std::fs::metadata(out.join("summary.json")).unwrap().len();
    assert!(bytes < 16_000, "summary.json has {bytes} bytes");
    let s = summary(&out);
    assert_eq!(s["n"], n);
    // Times only, and the file holding the final state.
    assert_eq!(s["initial"].as_object().unwrap().len(), 1);
    assert_eq!(s["final"]["t"], 0.02);
    assert_eq!(s["final"]["robots_file"], FINAL_STATE_FILE);
    let path = out.join(FINAL_STATE_FILE);
    let recorded = &s["files"][FINAL_STATE_FILE];
    assert_eq!(
        recorded["bytes"].as_u64().unwrap(),
        std::fs::metadata(&path).unwrap().len()
    );
    let fin = rows(&path);
    assert_eq!(fin.len(), n);
    for (k, r) in fin.iter().enumerate() {
        assert_eq!(r["robot"], k.to_string());
        assert_eq!(num(r, "w_minus_h"), num(r, "w") - num(r, "h"));
    }
    // The cells partition Q: their masses add up to phi |Q|, their areas to |Q|.
    let area: f64 = fin.iter().map(|r| num(r, "area")).sum();
    let mass: f64 = fin.iter().map(|r| num(r, "mass")).sum();
    let q = side * side;
    assert!((area - q).abs() <= 1e-9 * q, "{area} vs {q}");
    assert!(
        (mass - DENSITY * q).abs() <= 1e-9 * q,
        "{mass} vs {}",
        DENSITY * q
    );
    // The sampled robots' last trajectory rows are their final states.
    let traj = rows(&out.join("trajectory.csv"));
    let last: Vec<_> = traj.iter().filter(|r| r["step"] == "2").collect();
    assert_eq!(last.len(), 150);
    for r in last {
        let i: usize = r["robot"].parse().unwrap();
        for k in ["x", "y", "w", "h", "mass", "cx", "cy"] {
            assert_eq!(r[k], fin[i][k], "robot {i}, {k}");
        }
    }
    // Figures: small PNGs; no SVG of the configuration, no animation.
    for f in [
        "configuration.png",
        "cost.png",
        "weights.png",
        "w_minus_h.png",
    ] {
        let len = std::fs::metadata(out.join(f)).unwrap().len();
        assert!(len < 3_000_000, "{f}: {len} bytes");
        let (w, h) = png_size(&out.join(f));
        assert!(
            (800..=2400).contains(&w) && (600..=1000).contains(&h),
            "{f}: {w}x{h}"
        );
    }
    // Three panels: the initial cells (rebuilt from the scenario, which
    // agrees with trajectory.csv at t = 0), the final ones and the zoom.
    assert_eq!(png_size(&out.join("configuration.png")), (2300, 860));
    assert!(!out.join("configuration.svg").exists());
    assert!(!out.join("animation.gif").exists());
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        report.contains("sample of 150"),
        "the report names the sample"
    );
}

#[test]
fn plot_redraws_a_large_run_and_refuses_a_tampered_final_state() {
    let tmp = tempfile::tempdir().unwrap();
    let (text, _) = scenario(SUMMARY_MAX_ROBOTS + 1, 40);
    let out = run(tmp.path(), &text, &["--no-plots"]);
    assert!(!out.join("configuration.png").exists());
    trustcov().arg("plot").arg(&out).assert().success();
    for f in ["configuration.png", "weights.png", "report.html"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    std::fs::remove_file(out.join("configuration.png")).unwrap();
    // One digit changed, the length kept: only the hash tells.
    let path = out.join(FINAL_STATE_FILE);
    let text = std::fs::read_to_string(&path).unwrap();
    let line = text.lines().nth(5).unwrap();
    let digit = line.rfind(|c: char| c.is_ascii_digit()).unwrap();
    let mut edited = line.to_string();
    let d = edited.as_bytes()[digit];
    edited.replace_range(digit..=digit, if d == b'1' { "2" } else { "1" });
    std::fs::write(&path, text.replacen(line, &edited, 1)).unwrap();
    let r = trustcov().arg("plot").arg(&out).output().unwrap();
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr);
    assert!(
        err.contains(FINAL_STATE_FILE) && err.contains("does not belong"),
        "{err}"
    );
    assert!(!out.join("configuration.png").exists());
}

#[test]
fn up_to_the_threshold_summary_holds_every_robot_and_no_state_file() {
    let tmp = tempfile::tempdir().unwrap();
    let n = SUMMARY_MAX_ROBOTS;
    let (text, _) = scenario(n, n);
    let out = run(tmp.path(), &text, &["--no-plots"]);
    let s = summary(&out);
    for snap in ["initial", "final"] {
        for k in ["p", "w", "h", "w_minus_h", "mass", "area", "centroid"] {
            assert_eq!(s[snap][k].as_array().unwrap().len(), n, "{snap}.{k}");
        }
        assert!(s[snap].get("robots_file").is_none());
    }
    assert!(!out.join(FINAL_STATE_FILE).exists());
    let files: Vec<&String> = s["files"].as_object().unwrap().keys().collect();
    assert_eq!(files, ["metrics.csv", "trajectory.csv"]);
}

#[test]
fn a_sampled_small_run_draws_the_curves_of_its_sample() {
    let tmp = tempfile::tempdir().unwrap();
    let shown = trustcov()
        .args(["scenario", "show", "paper-a"])
        .output()
        .unwrap();
    let mut text = String::from_utf8(shown.stdout).unwrap();
    assert!(!text.contains("[output]"));
    text.push_str("\n[output]\ntrajectory = { sample = 3 }\n");
    let file = tmp.path().join("s.toml");
    std::fs::write(&file, text).unwrap();
    let out = tmp.path().join("out");
    let r = trustcov()
        .arg("run")
        .arg(&file)
        .args(["--t-end", "1", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(
        r.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&r.stderr)
    );
    // Robots floor(j 10 / 3) = 0, 3, 6: labelled 1, 4, 7 as in the paper.
    let svg = std::fs::read_to_string(out.join("weights.svg")).unwrap();
    for k in [1, 4, 7] {
        assert!(svg.contains(&format!("robot {k}")), "robot {k}");
    }
    for k in [2, 3, 5, 6, 8, 9, 10] {
        assert!(!svg.contains(&format!("robot {k}<")), "robot {k}");
        assert!(!svg.contains(&format!("robot {k} ")), "robot {k}");
    }
    assert!(out.join("configuration.svg").is_file());
    assert!(!out.join("animation.gif").exists());
}
