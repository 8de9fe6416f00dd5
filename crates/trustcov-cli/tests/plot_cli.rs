//! `trustcov plot DIR`: regenerates figures of run and compare folders; bad
//! folders exit with code 2 and a message naming the file.

use assert_cmd::Command;
use std::path::Path;
use trustcov_viz::testing::{write_compare_fixture, write_run_fixture, FixtureSpec};

fn trustcov() -> Command {
    Command::cargo_bin("trustcov").unwrap()
}

/// Records the length and hash of a fixture's data files in its records
/// (`files`), as `run` and `compare` do: `plot` requires them.
fn seal(dir: &Path) {
    let edit = |path: &Path, names: &[String]| {
        let mut v: serde_json::Value =
            serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
        let files: serde_json::Map<String, serde_json::Value> = names
            .iter()
            .map(|n| {
                let d = trustcov::io::digest_file(&path.parent().unwrap().join(n)).unwrap();
                (n.clone(), serde_json::to_value(d).unwrap())
            })
            .collect();
        v["files"] = files.into();
        std::fs::write(path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    };
    let compare = dir.join("compare.json");
    if !compare.exists() {
        let names = ["trajectory.csv".to_string(), "metrics.csv".to_string()];
        return edit(&dir.join("summary.json"), &names);
    }
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&compare).unwrap()).unwrap();
    let mut names = Vec::new();
    for run in v["runs"].as_array().unwrap() {
        let sub = run["dir"].as_str().unwrap();
        seal(&dir.join(sub));
        names.push(format!("{sub}/summary.json"));
    }
    edit(&compare, &names);
}

/// [`write_run_fixture`], sealed.
fn run_fixture(dir: &Path, spec: &FixtureSpec) {
    write_run_fixture(dir, spec).unwrap();
    seal(dir);
}

/// [`write_compare_fixture`], sealed.
fn compare_fixture(dir: &Path, spec: &FixtureSpec) {
    write_compare_fixture(dir, spec).unwrap();
    seal(dir);
}

#[test]
fn plot_regenerates_a_run_folder() {
    let tmp = tempfile::tempdir().unwrap();
    run_fixture(tmp.path(), &FixtureSpec::paper_a_like(4, 10));
    let out = trustcov()
        .args(["plot", "--max-frames", "5"])
        .arg(tmp.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "configuration.svg",
        "configuration.png",
        "cost.png",
        "weights.svg",
        "w_minus_h.png",
        "animation.gif",
        "report.html",
    ] {
        assert!(tmp.path().join(f).is_file(), "{f}");
    }
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("report.html"), "{stdout}");
}

#[test]
fn no_animation_skips_the_gif_and_highlight_is_one_based() {
    let tmp = tempfile::tempdir().unwrap();
    run_fixture(tmp.path(), &FixtureSpec::paper_a_like(4, 6));
    trustcov()
        .args(["plot", "--no-animation", "--highlight", "3"])
        .arg(tmp.path())
        .assert()
        .success();
    assert!(!tmp.path().join("animation.gif").exists());
    let svg = std::fs::read_to_string(tmp.path().join("weights.svg")).unwrap();
    assert!(svg.contains("robot 3 (h = 1.00)"));
    let html = std::fs::read_to_string(tmp.path().join("report.html")).unwrap();
    assert!(!html.contains("animation.gif"));
}

#[test]
fn plot_detects_a_compare_folder() {
    let tmp = tempfile::tempdir().unwrap();
    compare_fixture(tmp.path(), &FixtureSpec::paper_a_like(4, 6));
    trustcov()
        .args(["plot", "--no-animation"])
        .arg(tmp.path())
        .assert()
        .success();
    for f in [
        "compare_configuration.png",
        "compare_cost.svg",
        "report.html",
        "point/report.html",
        "fixed/weights.png",
    ] {
        assert!(tmp.path().join(f).is_file(), "{f}");
    }
}

#[test]
fn bad_folders_exit_2_naming_the_file() {
    let tmp = tempfile::tempdir().unwrap();
    let out = trustcov()
        .arg("plot")
        .arg(tmp.path().join("missing"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not found"));

    run_fixture(tmp.path(), &FixtureSpec::paper_a_like(3, 4));
    std::fs::write(
        tmp.path().join("trajectory.csv"),
        "t,robot,x,y,w,h,mass,cx,cy\n0,0,1,1,1,1,1,,\n0,zero,1,1,1,1,1,,\n",
    )
    .unwrap();
    // Recorded as the run's own: the parse error, not the digest, speaks.
    seal(tmp.path());
    let out = trustcov()
        .args(["plot", "--no-animation"])
        .arg(tmp.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("trajectory.csv") && err.contains("line 3"),
        "{err}"
    );

    std::fs::write(tmp.path().join("summary.json"), "not json").unwrap();
    let out = trustcov().arg("plot").arg(tmp.path()).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("summary.json"));

    let out = trustcov()
        .args(["plot", "--highlight", "0"])
        .arg(tmp.path())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("numbered from 1"));
}

/// Every file below `dir` (hidden ones included) with its contents; folders
/// as `None`.
fn tree(dir: &std::path::Path) -> std::collections::BTreeMap<String, Option<Vec<u8>>> {
    let mut out = std::collections::BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let rel = p.strip_prefix(dir).unwrap().display().to_string();
            if p.is_dir() {
                stack.push(p);
                out.insert(rel, None);
            } else {
                out.insert(rel, Some(std::fs::read(&p).unwrap()));
            }
        }
    }
    out
}

/// Plots `dir` (the folder `root/NAME`), expecting a failure that leaves
/// `dir` exactly as it was and nothing beside it; returns stderr.
fn plot_fails_and_changes_nothing(root: &std::path::Path, dir: &std::path::Path) -> String {
    let before = tree(dir);
    let out = trustcov()
        .args(["plot", "--no-animation"])
        .arg(dir)
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(tree(dir) == before, "the folder changed");
    let siblings: Vec<_> = std::fs::read_dir(root)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(siblings, vec![dir.to_path_buf()], "only the folder is left");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn a_failure_midway_leaves_the_folder_as_it_was() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("run");
    run_fixture(&dir, &FixtureSpec::paper_a_like(4, 6));
    // The configuration and cost figures come first; `w_minus_h.png` is a
    // folder, so drawing fails after several figures were made.
    std::fs::create_dir(dir.join("w_minus_h.png")).unwrap();
    std::fs::write(dir.join("w_minus_h.png/notes.txt"), "mine").unwrap();
    let before = tree(&dir);
    let err = plot_fails_and_changes_nothing(root.path(), &dir);
    // The message names the user's folder, not the temporary mirror.
    assert!(
        err.contains(&dir.join("w_minus_h.png").display().to_string()) && !err.contains(".tmp-"),
        "{err}"
    );
    assert!(!dir.join("configuration.svg").exists());

    // Once the obstacle is gone, every figure arrives, the data files untouched.
    std::fs::remove_dir_all(dir.join("w_minus_h.png")).unwrap();
    trustcov()
        .args(["plot", "--no-animation"])
        .arg(&dir)
        .assert()
        .success();
    let after = tree(&dir);
    for (name, bytes) in &before {
        if !name.starts_with("w_minus_h.png") {
            assert_eq!(after.get(name), Some(bytes), "{name}");
        }
    }
    for f in [
        "configuration.svg",
        "cost.png",
        "w_minus_h.png",
        "report.html",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
}

#[test]
fn a_compare_folder_is_updated_all_or_nothing() {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("cmp");
    compare_fixture(&dir, &FixtureSpec::paper_a_like(4, 6));
    // The first law's figures are drawn, then the top-level report fails.
    std::fs::create_dir(dir.join("report.html")).unwrap();
    plot_fails_and_changes_nothing(root.path(), &dir);
}
