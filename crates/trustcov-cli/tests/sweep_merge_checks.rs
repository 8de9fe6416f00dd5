//! `sweep merge` checks every run file against the plan (spec hash, index,
//! configuration, seed) and the plan against its own spec (hash, total,
//! columns); a mismatch is refused naming the file, exit 2, nothing written.

use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn trustcov() -> Command {
    Command::cargo_bin("trustcov").unwrap()
}

/// 2 laws x 2 adversaries x 3 seeds = 12 runs, in two shards.
const SPEC: &str = "base = \"paper-a\"\nseeds = [1, 2, 3]\n[set]\nt_end = 2.0\n[grid]\nlaw = [\"point\", \"resilient\"]\nadversary = [\"none\", \"constant\"]\n";

struct Shards {
    tmp: tempfile::TempDir,
    s1: PathBuf,
    s2: PathBuf,
}

fn shards() -> Shards {
    let tmp = tempfile::tempdir().unwrap();
    let spec = tmp.path().join("spec.toml");
    std::fs::write(&spec, SPEC).unwrap();
    let (s1, s2) = (tmp.path().join("s1"), tmp.path().join("s2"));
    for (dir, shard) in [(&s1, "1/2"), (&s2, "2/2")] {
        let o = trustcov()
            .arg("sweep")
            .arg(&spec)
            .arg("--out")
            .arg(dir)
            .args(["--shard", shard, "--quiet"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    Shards { tmp, s1, s2 }
}

fn merge(dirs: &[&Path], out: &Path) -> std::process::Output {
    trustcov()
        .args(["sweep", "merge"])
        .args(dirs)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

fn edit_json(path: &Path, edit: impl FnOnce(&mut Value)) {
    let mut v: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    edit(&mut v);
    std::fs::write(path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
}

/// Merging is refused with exit 2 and `needles` in the message; nothing is
/// written.
fn refused(s: &Shards, dirs: &[&Path], needles: &[&str]) {
    let out = s.tmp.path().join("merged");
    let o = merge(dirs, &out);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for n in needles {
        assert!(err.contains(n), "expected {n:?} in: {err}");
    }
    assert!(!out.exists(), "{err}");
    let hidden: Vec<_> = std::fs::read_dir(s.tmp.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "{hidden:?}");
}

#[test]
fn untouched_shards_merge_into_twelve_distinct_rows() {
    let s = shards();
    let out = s.tmp.path().join("merged");
    let o = merge(&[&s.s1, &s.s2], &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut keys: Vec<String> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').skip(1).take(4).collect::<Vec<_>>().join(","))
        .collect();
    assert_eq!(keys.len(), 12);
    keys.sort();
    keys.dedup();
    assert_eq!(keys.len(), 12, "duplicate (configuration, seed) rows");
}

#[test]
fn a_run_file_edited_to_another_law_or_seed_is_refused_naming_it() {
    let s = shards();
    // run 0 (shard 1) is law=point adversary=none seed 1
    let run0 = s.s1.join("runs/000000.json");
    let original = std::fs::read(&run0).unwrap();
    edit_json(&run0, |v| v["config"]["law"] = "resilient".into());
    refused(
        &s,
        &[&s.s1, &s.s2],
        &["000000.json", "law=resilient", "the plan's run 0 is"],
    );
    // the same configuration with another run's seed: a duplicate row
    std::fs::write(&run0, &original).unwrap();
    edit_json(&run0, |v| v["seed"] = 2.into());
    refused(&s, &[&s.s1, &s.s2], &["000000.json", "seed=2", "seed=1"]);
    // another run's index
    std::fs::write(&run0, &original).unwrap();
    edit_json(&run0, |v| v["index"] = 2.into());
    refused(
        &s,
        &[&s.s1, &s.s2],
        &["000000.json", "holds run 2 instead of run 0"],
    );
    // another spec's hash
    std::fs::write(&run0, &original).unwrap();
    edit_json(&run0, |v| v["spec_hash"] = "0123456789abcdef".into());
    refused(&s, &[&s.s1, &s.s2], &["000000.json", "another spec"]);
    // not a run file
    std::fs::write(&run0, "{\"spec_hash\": ").unwrap();
    refused(&s, &[&s.s1, &s.s2], &["000000.json", "is not a run file"]);
    // a run file the plan does not have
    std::fs::write(&run0, &original).unwrap();
    std::fs::copy(&run0, s.s1.join("runs/000012.json")).unwrap();
    refused(
        &s,
        &[&s.s1, &s.s2],
        &["000012.json", "is not a run of this sweep"],
    );
}

#[test]
fn an_edited_plan_is_refused_naming_plan_json() {
    let s = shards();
    let plan = s.s1.join("plan.json");
    let original = std::fs::read(&plan).unwrap();
    // total = 5 in both shards: 5 of 12 runs would merge as a success
    for dir in [&s.s1, &s.s2] {
        edit_json(&dir.join("plan.json"), |v| v["total"] = 5.into());
    }
    refused(
        &s,
        &[&s.s1, &s.s2],
        &["plan.json", "`total` = 5 but its spec has 12 runs"],
    );
    for dir in [&s.s1, &s.s2] {
        std::fs::write(dir.join("plan.json"), &original).unwrap();
    }
    // its spec changed (one seed fewer) without its hash
    edit_json(&plan, |v| {
        let spec = v["spec"].as_str().unwrap().replace("[1, 2, 3]", "[1, 2]");
        v["spec"] = spec.into();
    });
    refused(
        &s,
        &[&s.s1, &s.s2],
        &["plan.json", "does not match its `spec_hash`"],
    );
    std::fs::write(&plan, &original).unwrap();
    // columns changed
    edit_json(&plan, |v| v["columns"] = serde_json::json!(["law"]));
    refused(&s, &[&s.s1, &s.s2], &["plan.json", "`columns`"]);
    std::fs::write(&plan, &original).unwrap();
    // a plan of an older version, without its spec: cannot be checked
    edit_json(&plan, |v| {
        v.as_object_mut().unwrap().remove("spec");
    });
    refused(&s, &[&s.s1, &s.s2], &["plan.json", "older trustcov"]);
}

#[test]
fn a_folder_given_twice_or_shards_that_disagree_are_refused() {
    let s = shards();
    refused(&s, &[&s.s1, &s.s1, &s.s2], &["is given twice"]);
    // shard 2 also holds run 0, with other metrics
    let theirs = s.s2.join("runs/000000.json");
    std::fs::copy(s.s1.join("runs/000000.json"), &theirs).unwrap();
    edit_json(&theirs, |v| v["metrics"]["sensing_cost"] = 1.0.into());
    refused(&s, &[&s.s1, &s.s2], &["000000.json", "differs from"]);
    // the same run, identical in both: merged once
    std::fs::copy(s.s1.join("runs/000000.json"), &theirs).unwrap();
    let out = s.tmp.path().join("merged");
    let o = merge(&[&s.s1, &s.s2], &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(out.join("results.csv"))
            .unwrap()
            .lines()
            .count(),
        13
    );
}
