//! Data safety of `--out` (foreign files survive, other scenarios' folders
//! need `--force`, one writer per folder, no temporary folder survives a
//! signal or a dead process), destinations checked before any work, and the
//! records' provenance and digests.

use assert_cmd::Command;
use std::path::{Path, PathBuf};
use std::process::Stdio;

fn trustcov() -> Command {
    Command::cargo_bin("trustcov").unwrap()
}

fn binary() -> PathBuf {
    assert_cmd::cargo::cargo_bin("trustcov")
}

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn stderr_of(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// `trustcov run SCENARIO --t-end T_END --quiet --no-plots --out OUT`.
fn run_into(scenario: &str, t_end: &str, out: &Path) -> std::process::Command {
    let mut c = std::process::Command::new(binary());
    c.args([
        "run",
        scenario,
        "--t-end",
        t_end,
        "--quiet",
        "--no-plots",
        "--out",
    ])
    .arg(out);
    c
}

/// A short run of paper-a into `out` (0.1 s, 10 steps).
fn short_run(out: &Path) -> Command {
    Command::from_std(run_into("paper-a", "0.1", out))
}

/// Polls until `dir` holds an entry whose name contains `needle`; the run
/// behind it is long (millions of steps), so this is not a race in practice.
fn wait_for_entry(dir: &Path, needle: &str) {
    for _ in 0..3000 {
        if entries(dir).iter().any(|e| e.contains(needle)) {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    panic!("no entry containing {needle} appeared in {}", dir.display());
}

#[test]
fn a_foreign_file_survives_out() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path().join("d");
    std::fs::create_dir(&d).unwrap();
    std::fs::write(d.join("thesis.tex"), "my thesis").unwrap();
    std::fs::create_dir(d.join("chapters")).unwrap();
    let out = short_run(&d).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = stderr_of(&out);
    assert!(
        err.contains("thesis.tex") && err.contains("--force") && err.contains("--out"),
        "{err}"
    );
    assert_eq!(
        std::fs::read_to_string(d.join("thesis.tex")).unwrap(),
        "my thesis"
    );
    assert_eq!(entries(&d), ["chapters", "thesis.tex"]);
    // Only `d` is in the parent: no lock file, no temporary folder.
    assert_eq!(entries(tmp.path()), ["d"]);
    // An empty folder is fine.
    let e = tmp.path().join("empty");
    std::fs::create_dir(&e).unwrap();
    short_run(&e).assert().success();
    assert!(e.join("summary.json").is_file() && e.join(".trustcov-output").is_file());
}

#[test]
fn another_scenarios_folder_needs_force_and_the_same_scenario_does_not() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path().join("d");
    short_run(&d).assert().success();
    let marker = read_json(&d.join(".trustcov-output"));
    assert_eq!(marker["scenario"], "paper-a");
    assert_eq!(marker["kind"], "run");
    // The same scenario replaces its own folder (with other options too).
    Command::from_std(run_into("paper-a", "0.2", &d))
        .assert()
        .success();
    assert_eq!(read_json(&d.join("summary.json"))["steps"], 20);
    // Another scenario does not...
    let out = run_into("paper-b", "0.1", &d).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_of(&out).contains("paper-a") && stderr_of(&out).contains("--force"));
    assert_eq!(read_json(&d.join("summary.json"))["scenario"], "paper-a");
    // ... unless forced.
    Command::from_std(run_into("paper-b", "0.1", &d))
        .arg("--force")
        .assert()
        .success();
    assert_eq!(read_json(&d.join("summary.json"))["scenario"], "paper-b");
    assert_eq!(entries(tmp.path()), ["d"]);
}

#[test]
fn a_scenario_file_defaults_to_out_slash_its_stem() {
    // The README's sequence: run paper-a, copy it to my.toml, run my.toml.
    let tmp = tempfile::tempdir().unwrap();
    let shown = trustcov()
        .args(["scenario", "show", "paper-a"])
        .output()
        .unwrap();
    std::fs::write(tmp.path().join("my.toml"), &shown.stdout).unwrap();
    for scenario in ["paper-a", "my.toml"] {
        trustcov()
            .current_dir(tmp.path())
            .args(["run", scenario, "--t-end", "0.1", "--quiet", "--no-plots"])
            .assert()
            .success();
    }
    assert_eq!(entries(&tmp.path().join("out")), ["my", "paper-a"]);
    let src = read_json(&tmp.path().join("out/my/.trustcov-output"));
    assert!(
        src["source"].as_str().unwrap().ends_with("my.toml"),
        "{src}"
    );
    // The file's folder has the built-in's scenario name: running it into
    // the built-in's folder needs --force.
    Command::from_std(run_into("my.toml", "0.1", Path::new("out/paper-a")))
        .current_dir(tmp.path())
        .assert()
        .code(2);
}

#[test]
fn the_current_folder_and_its_parents_are_refused_clearly() {
    let tmp = tempfile::tempdir().unwrap();
    let sub = tmp.path().join("work");
    std::fs::create_dir(&sub).unwrap();
    std::fs::write(sub.join("keep.txt"), "x").unwrap();
    for out in [".", "..", "./", "../work", "/"] {
        let o = run_into("paper-a", "0.1", Path::new(out))
            .arg("--force")
            .current_dir(&sub)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "--out {out}");
        let err = stderr_of(&o);
        assert!(
            !err.contains("busy") && err.contains("subfolder") || err.contains("root"),
            "--out {out}: {err}"
        );
    }
    assert_eq!(entries(&sub), ["keep.txt"]);
    assert_eq!(entries(tmp.path()), ["work"]);
}

#[test]
fn two_runs_on_one_folder_one_refuses_and_the_folder_is_valid_afterwards() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    // A long run (500,000 steps) holds the lock...
    let mut first = run_into("paper-a", "5000", &out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_entry(tmp.path(), ".o.tmp-");
    // ... so a second one on the same folder is refused at once.
    let second = short_run(&out).output().unwrap();
    assert_eq!(second.status.code(), Some(2));
    let err = stderr_of(&second);
    assert!(
        err.contains("another trustcov") && err.contains(&first.id().to_string()),
        "{err}"
    );
    let status = first.wait().unwrap();
    assert!(status.success());
    // The folder is the first run's, whole: plot checks every file's digest.
    assert_eq!(read_json(&out.join("summary.json"))["steps"], 500_000);
    trustcov()
        .arg("plot")
        .arg(&out)
        .args(["--no-animation"])
        .assert()
        .success();
    assert_eq!(entries(tmp.path()), ["o"]);
}

#[test]
fn sigterm_during_a_long_run_leaves_no_temporary_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    let mut child = run_into("paper-a", "90000", &out)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    wait_for_entry(tmp.path(), ".o.tmp-");
    let killed = std::process::Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    // 128 + 15, as a shell reports a command stopped by SIGTERM.
    assert_eq!(status.code(), Some(143));
    assert_eq!(entries(tmp.path()), Vec::<String>::new());
}

#[test]
fn stale_temporary_folders_of_dead_processes_are_removed() {
    let tmp = tempfile::tempdir().unwrap();
    // A process that has ended: its id is no longer in use.
    let mut gone = std::process::Command::new("true").spawn().unwrap();
    let dead = gone.id();
    gone.wait().unwrap();
    let stale = tmp.path().join(format!(".o.tmp-{dead}-12345"));
    std::fs::create_dir(&stale).unwrap();
    std::fs::write(stale.join("trajectory.csv"), "t\n").unwrap();
    // One of a live process (this test) is kept.
    let live = tmp
        .path()
        .join(format!(".o.tmp-{}-12345", std::process::id()));
    std::fs::create_dir(&live).unwrap();
    // And anything else is never touched.
    let other = tmp.path().join(".o.tmp-notes");
    std::fs::create_dir(&other).unwrap();
    short_run(&tmp.path().join("o")).assert().success();
    assert!(!stale.exists());
    assert!(live.exists() && other.exists());
}

#[test]
fn an_unwritable_out_is_refused_before_simulating() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("plain.txt");
    std::fs::write(&file, "x").unwrap();
    // Inside a regular file: cannot exist. The run asked for is 10^7 steps;
    // the refusal comes first: no summary, exit code 2, the user's path.
    let bad = file.join("sub");
    let o = trustcov()
        .args(["run", "paper-a", "--t-end", "100000", "--out"])
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = stderr_of(&o);
    assert!(
        err.contains(&bad.display().to_string()) && !err.contains(".tmp-"),
        "{err}"
    );
    assert!(o.stdout.is_empty());
    // A regular file as the folder.
    let o = short_run(&file).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr_of(&o).contains("not a folder"));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
    // compare too.
    let o = trustcov()
        .args(["compare", "paper-a", "--t-end", "100000", "--out"])
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(entries(tmp.path()), ["plain.txt"]);
}

#[test]
fn long_runs_need_max_steps_and_absurd_ones_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    let o = trustcov()
        .args(["run", "paper-a", "--t-end", "1e6", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = stderr_of(&o);
    assert!(
        err.contains("dt = 0.01") && err.contains("100000000 steps") && err.contains("--max-steps"),
        "{err}"
    );
    let o = trustcov()
        .args(["run", "paper-a", "--t-end", "1e12", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr_of(&o).contains("dt"), "{}", stderr_of(&o));
    // The limit is the step count: 200 steps under a limit of 100 and 200.
    let run = |limit: &str| {
        trustcov()
            .args([
                "run",
                "paper-a",
                "--t-end",
                "2",
                "--quiet",
                "--no-plots",
                "--max-steps",
                limit,
                "--out",
            ])
            .arg(&out)
            .output()
            .unwrap()
    };
    assert_eq!(run("199").status.code(), Some(2));
    assert!(run("200").status.success());
    assert!(!entries(tmp.path()).iter().any(|e| e.contains(".tmp-")));
}

#[test]
fn csv_times_have_no_float_noise_and_a_step_column() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    trustcov()
        .args([
            "run",
            "paper-a",
            "--t-end",
            "30",
            "--quiet",
            "--no-plots",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    for file in ["trajectory.csv", "metrics.csv"] {
        let mut r = csv::Reader::from_path(out.join(file)).unwrap();
        let h = r.headers().unwrap().clone();
        let (it, is) = (
            h.iter().position(|c| c == "t").unwrap(),
            h.iter().position(|c| c == "step").unwrap(),
        );
        let mut rows = 0;
        for rec in r.records() {
            let rec = rec.unwrap();
            let (t, step) = (&rec[it], rec[is].parse::<u64>().unwrap());
            // dt = 0.01: at most two decimals, and exactly step / 100.
            let decimals = t.split('.').nth(1).map_or(0, str::len);
            assert!(decimals <= 2, "{file}: t = {t}");
            assert_eq!(
                t.parse::<f64>().unwrap(),
                step as f64 / 100.0,
                "{file}: t = {t}"
            );
            rows += 1;
        }
        assert!(rows >= 301, "{file}: {rows} rows");
    }
}

#[test]
fn summary_and_report_record_version_and_command() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("o");
    trustcov()
        .args([
            "run",
            "paper-a",
            "--t-end",
            "0.5",
            "--quiet",
            "--highlight",
            "2,3",
            "--out",
        ])
        .arg(&out)
        .assert()
        .success();
    let s = read_json(&out.join("summary.json"));
    assert_eq!(s["trustcov_version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(s["law"], "point");
    let cmd = s["command"].as_str().unwrap();
    assert!(
        cmd.starts_with("trustcov run paper-a --t-end 0.5 --quiet --highlight 2,3 --out "),
        "{cmd}"
    );
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(report.contains(&format!("trustcov {}", env!("CARGO_PKG_VERSION"))));
    assert!(report.contains("trustcov run paper-a --t-end 0.5"));
    // Digests of the data files, checkable independently.
    for f in ["trajectory.csv", "metrics.csv"] {
        let len = std::fs::metadata(out.join(f)).unwrap().len();
        assert_eq!(s["files"][f]["bytes"], len);
        assert_eq!(s["files"][f]["fnv1a64"].as_str().unwrap().len(), 16);
    }
}

#[test]
fn highlight_is_checked_on_run() {
    let tmp = tempfile::tempdir().unwrap();
    for bad in ["11", "0", "-1"] {
        let o = trustcov()
            .args([
                "run",
                "paper-a",
                "--t-end",
                "0.1",
                "--highlight",
                bad,
                "--out",
            ])
            .arg(tmp.path().join("o"))
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "--highlight {bad}");
        assert!(stderr_of(&o).contains("numbered"), "{}", stderr_of(&o));
    }
    assert!(entries(tmp.path()).is_empty());
}

#[test]
fn negative_seed_is_a_clear_message() {
    let o = trustcov()
        .args(["run", "paper-a", "--seed", "-1"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr_of(&o).contains("seed must be a non-negative integer"));
    // Negative values reach the scenario's validation, which names them.
    let o = trustcov()
        .args(["run", "paper-a", "--dt", "-0.5"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr_of(&o).contains("dt"), "{}", stderr_of(&o));
}

#[test]
fn compare_takes_boundary_and_writes_every_law() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("c");
    let o = trustcov()
        .args([
            "compare",
            "paper-a",
            "--laws",
            "point,boundary",
            "--t-end",
            "0.2",
            "--highlight",
            "2",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr_of(&o));
    assert!(stderr_of(&o).contains("drawing figures"));
    let c = read_json(&out.join("compare.json"));
    let laws: Vec<&str> = c["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["law"].as_str().unwrap())
        .collect();
    assert_eq!(laws, ["point", "boundary"]);
    assert_eq!(c["trustcov_version"], env!("CARGO_PKG_VERSION"));
    for law in laws {
        assert_eq!(read_json(&out.join(law).join("summary.json"))["law"], law);
        assert!(out.join(law).join(".trustcov-output").is_file());
        assert!(out.join(law).join("report.html").is_file());
    }
    assert!(out.join("report.html").is_file());
    let o = trustcov()
        .args(["compare", "paper-a", "--laws", "point,point", "--out"])
        .arg(tmp.path().join("d"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn plot_refuses_files_of_different_runs_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    for (dir, t) in [(&a, "1"), (&b, "0.5")] {
        trustcov()
            .args([
                "run",
                "paper-a",
                "--t-end",
                t,
                "--quiet",
                "--no-plots",
                "--out",
            ])
            .arg(dir)
            .assert()
            .success();
    }
    std::fs::copy(b.join("trajectory.csv"), a.join("trajectory.csv")).unwrap();
    let o = trustcov().arg("plot").arg(&a).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr_of(&o).contains("trajectory.csv") && stderr_of(&o).contains("different runs"));
    assert!(!a.join("configuration.png").exists());

    // A comparison with one broken run: no figure anywhere.
    let c = tmp.path().join("c");
    trustcov()
        .args([
            "compare",
            "paper-a",
            "--t-end",
            "0.3",
            "--quiet",
            "--no-plots",
            "--out",
        ])
        .arg(&c)
        .assert()
        .success();
    let metrics = c.join("oracle/metrics.csv");
    let mut text = std::fs::read_to_string(&metrics).unwrap();
    text.push_str("0.4,40,1,1,1,0,0,0\n");
    std::fs::write(&metrics, text).unwrap();
    let o = trustcov().arg("plot").arg(&c).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr_of(&o).contains("oracle/metrics.csv"),
        "{}",
        stderr_of(&o)
    );
    for sub in ["", "point", "fixed", "oracle"] {
        let pngs: Vec<String> = entries(&c.join(sub))
            .into_iter()
            .filter(|e| e.ends_with(".png"))
            .collect();
        assert!(pngs.is_empty(), "{sub}: {pngs:?}");
    }
    // A run's summary.json swapped for another's is caught by compare.json.
    std::fs::copy(b.join("summary.json"), c.join("point/summary.json")).unwrap();
    let o = trustcov().arg("plot").arg(&c).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr_of(&o).contains("point/summary.json"),
        "{}",
        stderr_of(&o)
    );
}

#[test]
fn example_scenarios_are_listed_and_found_by_name() {
    let tmp = tempfile::tempdir().unwrap();
    // From any folder: the repository's scenarios/ is known to the binary.
    let o = trustcov()
        .current_dir(tmp.path())
        .arg("scenarios")
        .output()
        .unwrap();
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("paper-a") && text.contains("swarm-1000"),
        "{text}"
    );
    let o = trustcov()
        .current_dir(tmp.path())
        .args(["scenario", "show", "swarm-1000"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr_of(&o));
    // A local scenarios/ folder is searched too.
    std::fs::create_dir(tmp.path().join("scenarios")).unwrap();
    let shown = trustcov()
        .args(["scenario", "show", "paper-a"])
        .output()
        .unwrap();
    std::fs::write(tmp.path().join("scenarios/mine.toml"), &shown.stdout).unwrap();
    trustcov()
        .current_dir(tmp.path())
        .args(["run", "mine", "--t-end", "0.1", "--quiet", "--no-plots"])
        .assert()
        .success();
    assert!(tmp.path().join("out/mine/summary.json").is_file());
    let o = trustcov()
        .current_dir(tmp.path())
        .args(["run", "nosuch"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr_of(&o).contains("mine"), "{}", stderr_of(&o));
}
