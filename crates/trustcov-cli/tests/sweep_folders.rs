//! `trustcov sweep` and `sweep merge` destinations follow `run`'s rules:
//! never `/`, `.`, `..`, the current folder's ancestors, a mount point, a
//! symbolic link, a foreign folder or a folder of another kind or spec; one
//! writer per folder; temporaries of killed processes removed on resume.
//! Every refusal is checked against the file system: nothing written, the
//! foreign files byte for byte as they were.

use assert_cmd::Command;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn trustcov() -> Command {
    Command::cargo_bin("trustcov").unwrap()
}

const SPEC: &str = "base = \"paper-a\"\nseeds = [1, 2, 3]\n[set]\nt_end = 2.0\n[grid]\nlaw = [\"point\", \"resilient\"]\n";
const OTHER_SPEC: &str = "base = \"paper-a\"\nseeds = [1, 2]\n[set]\nt_end = 2.0\n";

fn write_spec(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Every file under `dir` (relative path -> bytes; folders as empty
/// entries ending in `/`, links as `-> target`), not following links.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries {
            let e = e.unwrap();
            let path = e.path();
            let rel = path.strip_prefix(root).unwrap().display().to_string();
            let t = e.file_type().unwrap();
            if t.is_symlink() {
                let target = std::fs::read_link(&path).unwrap();
                out.insert(rel, format!("-> {}", target.display()).into_bytes());
            } else if t.is_dir() {
                out.insert(format!("{rel}/"), Vec::new());
                walk(root, &path, out);
            } else {
                out.insert(rel, std::fs::read(&path).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

/// The names in `dir` (not recursive).
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn run_sweep(spec: &Path, out: &Path, cwd: &Path) -> std::process::Output {
    trustcov()
        .current_dir(cwd)
        .arg("sweep")
        .arg(spec)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .output()
        .unwrap()
}

fn assert_refused(o: &std::process::Output, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "expected {needle:?} in: {err}");
    assert!(
        o.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
}

#[test]
fn sweep_refuses_root_dot_dotdot_and_the_current_folders_ancestors_writing_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let top = tmp.path().join("top");
    let cwd = top.join("work");
    std::fs::create_dir_all(&cwd).unwrap();
    std::fs::write(cwd.join("notes.txt"), "mine").unwrap();
    std::fs::write(top.join("thesis.tex"), "mine too").unwrap();
    let spec = write_spec(tmp.path(), "spec.toml", SPEC);
    let root_before = names(Path::new("/"));
    let before = snapshot(tmp.path());
    // `/` last: its refusal is the same rule as `.` and `..`, so that a
    // regression fails on those before anything could be written into `/`
    for (out, needle) in [
        (PathBuf::from("."), "the current folder"),
        (PathBuf::from(".."), "the current folder"),
        (PathBuf::from("sub/.."), "the current folder"),
        (cwd.clone(), "the current folder or contains it"),
        (top.clone(), "the current folder or contains it"),
        (PathBuf::from("/"), "the root"),
    ] {
        let o = run_sweep(&spec, &out, &cwd);
        assert_refused(&o, needle);
        assert_eq!(snapshot(tmp.path()), before, "--out {}", out.display());
        assert_eq!(
            names(Path::new("/")),
            root_before,
            "--out {}",
            out.display()
        );
    }
    assert!(!Path::new("/plan.json").exists() && !Path::new("/runs").exists());
}

#[test]
fn sweep_refuses_a_mount_point() {
    if !Path::new("/proc/self").exists() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), "spec.toml", SPEC);
    let o = run_sweep(&spec, Path::new("/proc"), tmp.path());
    assert_refused(&o, "mount point");
    assert!(!Path::new("/proc/plan.json").exists());
}

#[test]
fn sweep_refuses_symlinks_foreign_folders_and_folders_of_another_kind_or_spec() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), "spec.toml", SPEC);
    // a link to an empty folder: neither the link nor its target is touched
    let real = tmp.path().join("real");
    std::fs::create_dir(&real).unwrap();
    std::os::unix::fs::symlink(&real, tmp.path().join("link")).unwrap();
    // a folder of the user's
    let mine = tmp.path().join("mine");
    std::fs::create_dir_all(mine.join("sub")).unwrap();
    std::fs::write(mine.join("thesis.tex"), "x").unwrap();
    std::fs::write(mine.join("sub/notes.txt"), "y").unwrap();
    // a `trustcov run` folder (its marker as run writes it)
    let run = tmp.path().join("run");
    std::fs::create_dir(&run).unwrap();
    std::fs::write(
        run.join(".trustcov-output"),
        "{\"scenario\": \"paper-a\", \"source\": \"builtin:paper-a\", \"kind\": \"run\"}\n",
    )
    .unwrap();
    std::fs::write(run.join("summary.json"), "{\"scenario\": \"paper-a\"}").unwrap();
    // a file
    std::fs::write(tmp.path().join("file"), "z").unwrap();
    let before = snapshot(tmp.path());
    for (name, needle) in [
        ("link", "symbolic link"),
        ("mine", "was not written by trustcov sweep"),
        ("run", "holds the output of `trustcov run`"),
        ("file", "is not a folder"),
    ] {
        let o = run_sweep(&spec, &tmp.path().join(name), tmp.path());
        assert_refused(&o, needle);
        assert_eq!(snapshot(tmp.path()), before, "--out {name}");
    }
    // a sweep folder of another spec: refused, left exactly as it was
    let other = write_spec(tmp.path(), "other.toml", OTHER_SPEC);
    let sweep_dir = tmp.path().join("sweep");
    let o = run_sweep(&other, &sweep_dir, tmp.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let before = snapshot(&sweep_dir);
    let o = run_sweep(&spec, &sweep_dir, tmp.path());
    assert_refused(&o, "holds another sweep");
    assert_eq!(snapshot(&sweep_dir), before);
    // the same spec resumes into it (nothing to do) and leaves its files
    let o = run_sweep(&other, &sweep_dir, tmp.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("0 executed, 2 already done"));
    // a file the user adds to their sweep folder is kept on resume
    std::fs::write(sweep_dir.join("notes.txt"), "keep me").unwrap();
    let o = run_sweep(&other, &sweep_dir, tmp.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read(sweep_dir.join("notes.txt")).unwrap(),
        b"keep me"
    );
    // its `runs` replaced by a link to a folder of the user's: refused, and
    // nothing is written through the link
    let elsewhere = tmp.path().join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    std::fs::rename(sweep_dir.join("runs"), tmp.path().join("runs.saved")).unwrap();
    std::os::unix::fs::symlink(&elsewhere, sweep_dir.join("runs")).unwrap();
    let before = snapshot(tmp.path());
    let o = run_sweep(&other, &sweep_dir, tmp.path());
    assert_refused(&o, "is not a folder (a symbolic link or a file)");
    assert_eq!(snapshot(tmp.path()), before);
    std::fs::remove_file(sweep_dir.join("runs")).unwrap();
    std::fs::rename(tmp.path().join("runs.saved"), sweep_dir.join("runs")).unwrap();
    // `trustcov run` does not take a sweep folder either
    let before = snapshot(&sweep_dir);
    let o = trustcov()
        .args(["run", "paper-a", "--t-end", "0.1", "--no-plots", "--out"])
        .arg(&sweep_dir)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_eq!(snapshot(&sweep_dir), before);
}

fn merge(cwd: &Path, dirs: &[&Path], out: &Path) -> std::process::Output {
    trustcov()
        .current_dir(cwd)
        .args(["sweep", "merge"])
        .args(dirs)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn merge_refuses_foreign_folders_the_sweep_folders_and_their_parents() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = write_spec(tmp.path(), "spec.toml", SPEC);
    let sweeps = tmp.path().join("sweeps");
    let s1 = sweeps.join("s1");
    let s2 = sweeps.join("s2");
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
    // a folder holding a results.csv and report.html the user wrote
    let theirs = tmp.path().join("theirs");
    std::fs::create_dir(&theirs).unwrap();
    std::fs::write(theirs.join("results.csv"), "my,data\n1,2\n").unwrap();
    std::fs::write(theirs.join("report.html"), "<p>my report</p>").unwrap();
    let before = snapshot(tmp.path());
    // `/` last, after the rules that would fail first on a regression
    for (out, needle) in [
        (theirs.clone(), "not written by trustcov"),
        (s1.clone(), "is or contains the sweep folder"),
        (sweeps.clone(), "is or contains the sweep folder"),
        (PathBuf::from("."), "the current folder"),
        (PathBuf::from("/"), "the root"),
    ] {
        let o = merge(tmp.path(), &[&s1, &s2], &out);
        assert_refused(&o, needle);
        assert_eq!(snapshot(tmp.path()), before, "--out {}", out.display());
    }
    // a merge into a new folder, then again into the same one (its own)
    let merged = tmp.path().join("merged");
    for _ in 0..2 {
        let o = merge(tmp.path(), &[&s1, &s2], &merged);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let marker = std::fs::read_to_string(merged.join(".trustcov-output")).unwrap();
    assert!(marker.contains("\"kind\": \"sweep-merge\""), "{marker}");
    // a sweep refuses the merged folder (another kind)
    let before = snapshot(&merged);
    let o = run_sweep(&spec, &merged, tmp.path());
    assert_refused(&o, "holds the output of `trustcov sweep merge`");
    assert_eq!(snapshot(&merged), before);
    // and the merged folder is not a sweep folder to merge into either
    assert_eq!(
        names(tmp.path()),
        ["merged", "spec.toml", "sweeps", "theirs"]
    );
}

/// Waits until `cond` holds (polling), at most `secs` seconds.
fn wait_for(secs: u64, cond: impl Fn() -> bool) -> bool {
    let start = std::time::Instant::now();
    while start.elapsed().as_secs() < secs {
        if cond() {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    cond()
}

fn run_files(dir: &Path) -> usize {
    std::fs::read_dir(dir.join("runs"))
        .map(|rd| {
            rd.filter(|e| {
                let n = e.as_ref().unwrap().file_name();
                let n = n.to_string_lossy();
                n.ends_with(".json") && !n.starts_with('.')
            })
            .count()
        })
        .unwrap_or(0)
}

#[test]
fn a_second_sweep_on_a_busy_folder_fails_at_once_and_a_killed_sweep_resumes_cleanly() {
    let tmp = tempfile::tempdir().unwrap();
    let text = "base = \"paper-a\"\nseeds = { from = 1, to = 400 }\n[set]\nt_end = 10.0\n";
    let spec = write_spec(tmp.path(), "spec.toml", text);
    let dir = tmp.path().join("sweep");
    let bin = assert_cmd::cargo::cargo_bin("trustcov");
    let mut child = std::process::Command::new(&bin)
        .arg("sweep")
        .arg(&spec)
        .arg("--out")
        .arg(&dir)
        .args(["--threads", "1", "--quiet"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    assert!(
        wait_for(60, || run_files(&dir) >= 2),
        "the sweep made no runs"
    );
    // a second sweep on the same folder, while the first runs: exit 2 at once
    let started = std::time::Instant::now();
    let o = run_sweep(&spec, &dir, tmp.path());
    assert_refused(&o, "is writing this folder right now");
    assert!(started.elapsed().as_secs() < 20);
    assert!(
        child.try_wait().unwrap().is_none(),
        "the first sweep ended too soon"
    );
    child.kill().unwrap(); // SIGKILL: no handler runs, temporaries stay
    child.wait().unwrap();
    let dead = child.id();
    let done = run_files(&dir);
    assert!(done < 400, "the sweep finished before it was killed");
    // what a kill in the middle of writing leaves (by the dead process), and
    // a temporary of a live process (this test) that must be kept
    let runs = dir.join("runs");
    let stale = runs.join(format!(".000399.json.tmp-{dead}"));
    std::fs::write(&stale, "{\"spec_hash\": ").unwrap();
    std::fs::write(dir.join(format!(".plan.json.tmp-{dead}")), "{").unwrap();
    let live = runs.join(format!(".000398.json.tmp-{}", std::process::id()));
    std::fs::write(&live, "{").unwrap();
    let o = run_sweep(&spec, &dir, tmp.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(!stale.exists() && !dir.join(format!(".plan.json.tmp-{dead}")).exists());
    assert!(live.exists(), "a live process's temporary was removed");
    std::fs::remove_file(&live).unwrap();
    let leftovers: Vec<String> = names(&runs)
        .into_iter()
        .chain(names(&dir))
        .chain(names(tmp.path()))
        .filter(|n| n.contains(".tmp-") || n.ends_with(".lock"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    assert_eq!(run_files(&dir), 400);
    // the resumed results are those of an uninterrupted sweep, byte for byte
    let fresh = tmp.path().join("fresh");
    let o = run_sweep(&spec, &fresh, tmp.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let resumed = std::fs::read(dir.join("results.csv")).unwrap();
    assert_eq!(resumed, std::fs::read(fresh.join("results.csv")).unwrap());
    assert_eq!(String::from_utf8(resumed).unwrap().lines().count(), 401);
}
