//! What the commands do with the user's files, checked on the file system
//! afterwards: foreign files in an output folder are refused or kept (never
//! deleted), folders of another kind are refused, odd destinations are exit
//! 2, signals exit with 128 + their number, a closed or full standard output
//! is an ordinary error, the files a command reads are regular and bounded,
//! and `plot` reads only the data files its records name.

use assert_cmd::Command;
use std::collections::BTreeMap;
use std::os::fd::{FromRawFd, OwnedFd};
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::Duration;

fn trustcov() -> Command {
    let mut c = Command::cargo_bin("trustcov").unwrap();
    // A refusal is immediate; a hang (a FIFO read) must fail the test.
    c.timeout(Duration::from_secs(120));
    c
}

fn stderr_of(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Every file under `dir` (relative path -> bytes), hidden ones included.
fn tree(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p.strip_prefix(root).unwrap().to_path_buf();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// `trustcov run paper-a` for 10 steps into `out`, no figures.
fn short_run(out: &Path) -> Command {
    let mut c = trustcov();
    c.args([
        "run",
        "paper-a",
        "--t-end",
        "0.1",
        "--quiet",
        "--no-plots",
        "--out",
    ])
    .arg(out);
    c
}

/// `trustcov compare paper-a` (point and fixed) for 10 steps into `out`.
fn short_compare(out: &Path) -> Command {
    let mut c = trustcov();
    c.args([
        "compare",
        "paper-a",
        "--laws",
        "point,fixed",
        "--t-end",
        "0.1",
        "--quiet",
        "--no-plots",
        "--out",
    ])
    .arg(out);
    c
}

/// Puts the user's files of the issue into `dir`: a file, a hidden file and
/// a file in a subfolder; returns them with their bytes.
fn add_foreign_files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let files = BTreeMap::from([
        (PathBuf::from("thesis.tex"), b"x\n".to_vec()),
        (PathBuf::from(".bashrc"), b"alias ll='ls -l'\n".to_vec()),
        (PathBuf::from("sub/notes.txt"), b"my notes\n".to_vec()),
    ]);
    for (rel, bytes) in &files {
        std::fs::write(dir.join(rel), bytes).unwrap();
    }
    files
}

/// Asserts that every file of `kept` is in `dir` with the same bytes.
fn assert_kept(dir: &Path, kept: &BTreeMap<PathBuf, Vec<u8>>) {
    for (rel, bytes) in kept {
        let got = std::fs::read(dir.join(rel))
            .unwrap_or_else(|e| panic!("{} is gone: {e}", rel.display()));
        assert_eq!(&got, bytes, "{} changed", rel.display());
    }
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

#[test]
fn a_run_folder_holding_foreign_files_is_refused_and_force_keeps_them() {
    let tmp = tempfile::tempdir().unwrap();
    let o = tmp.path().join("o");
    short_run(&o).assert().success();
    let foreign = add_foreign_files(&o);
    let before = tree(&o);
    let out = short_run(&o).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = stderr_of(&out);
    for name in ["`.bashrc`", "`sub`", "`thesis.tex`", "--force"] {
        assert!(err.contains(name), "{name} not in: {err}");
    }
    assert_eq!(tree(&o), before, "a refused run changed the folder");
    assert_eq!(entries(tmp.path()), ["o"]);
    // With --force, trustcov's files are replaced and the user's kept.
    let mut forced = trustcov();
    forced
        .args([
            "run",
            "paper-a",
            "--t-end",
            "0.2",
            "--quiet",
            "--no-plots",
            "--force",
            "--out",
        ])
        .arg(&o)
        .assert()
        .success();
    assert_kept(&o, &foreign);
    assert_eq!(json(&o.join("summary.json"))["steps"], 20);
    assert_eq!(entries(tmp.path()), ["o"]);
    // The new records are whole and consistent: plot checks their digests.
    trustcov()
        .arg("plot")
        .arg(&o)
        .arg("--no-animation")
        .assert()
        .success();
    assert_kept(&o, &foreign);
    // Still the user's: a run without --force is refused again.
    short_run(&o).assert().code(2);
    assert_kept(&o, &foreign);
}

#[test]
fn a_compare_folder_keeps_foreign_files_in_it_and_in_its_run_folders() {
    let tmp = tempfile::tempdir().unwrap();
    let c = tmp.path().join("c");
    short_compare(&c).assert().success();
    let mut foreign = add_foreign_files(&c);
    std::fs::write(c.join("point/mine.txt"), b"inside a run folder\n").unwrap();
    foreign.insert(
        PathBuf::from("point/mine.txt"),
        b"inside a run folder\n".to_vec(),
    );
    let before = tree(&c);
    let out = short_compare(&c).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr_of(&out).contains("point/mine.txt"),
        "{}",
        stderr_of(&out)
    );
    assert_eq!(tree(&c), before);
    // Forced, with other laws: the old `fixed` run folder goes, the new
    // `oracle` one comes, the foreign files stay.
    let mut forced = trustcov();
    forced
        .args([
            "compare",
            "paper-a",
            "--laws",
            "point,oracle",
            "--t-end",
            "0.1",
        ])
        .args(["--quiet", "--no-plots", "--force", "--out"])
        .arg(&c)
        .assert()
        .success();
    assert_kept(&c, &foreign);
    assert!(!c.join("fixed").exists() && c.join("oracle/summary.json").is_file());
    let runs: Vec<String> = json(&c.join("compare.json"))["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["law"].as_str().unwrap().to_string())
        .collect();
    assert_eq!(runs, ["point", "oracle"]);
    trustcov()
        .arg("plot")
        .arg(&c)
        .arg("--no-animation")
        .assert()
        .success();
    assert_kept(&c, &foreign);
    assert_eq!(entries(tmp.path()), ["c"]);
}

#[test]
fn force_writes_beside_a_foreign_folder_but_never_over_a_foreign_file_of_a_trustcov_name() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path().join("d");
    std::fs::create_dir(&d).unwrap();
    let mut foreign = add_foreign_files(&d);
    let mut forced = short_run(&d);
    forced.arg("--force").assert().success();
    assert_kept(&d, &foreign);
    assert!(d.join("summary.json").is_file() && d.join(".trustcov-output").is_file());
    // A folder trustcov did not write, holding a file of a name trustcov
    // writes: refused even with --force, nothing changed.
    let e = tmp.path().join("e");
    std::fs::create_dir(&e).unwrap();
    std::fs::write(e.join("report.html"), b"<p>my report</p>").unwrap();
    foreign = BTreeMap::from([(PathBuf::from("report.html"), b"<p>my report</p>".to_vec())]);
    let mut forced = short_run(&e);
    let out = forced.arg("--force").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr_of(&out).contains("`report.html`"),
        "{}",
        stderr_of(&out)
    );
    assert_eq!(tree(&e), foreign);
    let mut names = entries(tmp.path());
    names.sort();
    assert_eq!(names, ["d", "e"]);
}

#[test]
fn a_folder_of_another_kind_is_refused_even_with_force() {
    let tmp = tempfile::tempdir().unwrap();
    let c = tmp.path().join("paper-a-compare");
    short_compare(&c).assert().success();
    let r = tmp.path().join("paper-a");
    short_run(&r).assert().success();
    let s = tmp.path().join("sweep");
    std::fs::create_dir(&s).unwrap();
    std::fs::write(
        s.join(".trustcov-output"),
        r#"{"scenario": "paper-a", "source": "sweep:0123", "kind": "sweep"}"#,
    )
    .unwrap();
    let (c0, r0, s0) = (tree(&c), tree(&r), tree(&s));
    for force in [false, true] {
        let extra: &[&str] = if force { &["--force"] } else { &[] };
        for (cmd, dest, what) in [
            (short_run(&c), &c, "a comparison"),
            (short_compare(&r), &r, "a run"),
            (short_run(&s), &s, "a sweep"),
            (short_compare(&s), &s, "a sweep"),
        ] {
            let mut cmd = cmd;
            let out = cmd.args(extra).output().unwrap();
            assert_eq!(
                out.status.code(),
                Some(2),
                "{} force {force}",
                dest.display()
            );
            let err = stderr_of(&out);
            assert!(
                err.contains(what) && err.contains("even with --force"),
                "{err}"
            );
        }
        // A run into one of a comparison's run folders.
        let mut inner = short_run(&c.join("point"));
        let out = inner.args(extra).output().unwrap();
        assert_eq!(out.status.code(), Some(2));
        assert!(
            stderr_of(&out).contains("inside the comparison"),
            "{}",
            stderr_of(&out)
        );
    }
    assert_eq!((tree(&c), tree(&r), tree(&s)), (c0, r0, s0));
}

#[test]
fn odd_destinations_are_exit_2_with_a_clear_message_and_left_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("file.txt");
    std::fs::write(&file, b"keep me").unwrap();
    std::os::unix::fs::symlink(&file, tmp.path().join("link_out")).unwrap();
    std::os::unix::fs::symlink(tmp.path().join("nowhere"), tmp.path().join("dangling")).unwrap();
    std::fs::create_dir(tmp.path().join("dir")).unwrap();
    std::os::unix::fs::symlink(tmp.path().join("dir"), tmp.path().join("link_dir")).unwrap();
    let cases = [
        ("link_dir/", "give the folder it points to"),
        ("link_out/", "symbolic link to a file"),
        ("link_out", "symbolic link to a file"),
        ("file.txt", "not a folder"),
        ("file.txt/", "not a folder"),
        ("dangling", "or to nothing"),
        ("dangling/", "or to nothing"),
        ("file.txt/sub", "leads through a file"),
        ("link_out/sub", "leads through a file"),
    ];
    for (out, says) in cases {
        for cmd in ["run", "compare"] {
            let o = trustcov()
                .current_dir(tmp.path())
                .args([
                    cmd,
                    "paper-a",
                    "--t-end",
                    "0.1",
                    "--quiet",
                    "--no-plots",
                    "--out",
                    out,
                ])
                .output()
                .unwrap();
            let err = stderr_of(&o);
            assert_eq!(o.status.code(), Some(2), "{cmd} --out {out}: {err}");
            assert!(
                err.contains(says) && err.contains(out.trim_end_matches('/')),
                "{cmd} --out {out}: {err}"
            );
        }
    }
    assert_eq!(std::fs::read(&file).unwrap(), b"keep me");
    assert!(!tmp.path().join("nowhere").exists());
    assert_eq!(
        entries(tmp.path()),
        ["dangling", "dir", "file.txt", "link_dir", "link_out"]
    );
    assert!(entries(&tmp.path().join("dir")).is_empty());
}

#[test]
fn signals_exit_with_128_plus_their_number_and_leave_no_temporary_folder() {
    for (signal, code) in [("TERM", 143), ("INT", 130), ("HUP", 129)] {
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("o");
        let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("trustcov"))
            .args([
                "run",
                "paper-a",
                "--t-end",
                "90000",
                "--quiet",
                "--no-plots",
                "--out",
            ])
            .arg(&out)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // The temporary folder exists once the run is under way.
        let started = (0..3000).any(|_| {
            std::thread::sleep(Duration::from_millis(10));
            entries(tmp.path()).iter().any(|e| e.starts_with(".o.tmp-"))
        });
        assert!(started, "SIG{signal}: the run did not start");
        let killed = std::process::Command::new("kill")
            .args([&format!("-{signal}"), &child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(code), "SIG{signal}");
        assert_eq!(entries(tmp.path()), Vec::<String>::new(), "SIG{signal}");
    }
}

/// A pipe whose reading end is already closed, as standard output.
fn closed_pipe() -> Stdio {
    let mut fds = [0; 2];
    // SAFETY: pipe(2) into a valid array; both descriptors are ours.
    assert_eq!(unsafe { libc::pipe(fds.as_mut_ptr()) }, 0);
    // SAFETY: each descriptor is owned once.
    let (read, write) = unsafe { (OwnedFd::from_raw_fd(fds[0]), OwnedFd::from_raw_fd(fds[1])) };
    drop(read);
    Stdio::from(write)
}

fn dev_full() -> Stdio {
    Stdio::from(
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap(),
    )
}

fn output_to(args: &[&str], dir: &Path, stdout: Stdio) -> std::process::Output {
    std::process::Command::new(assert_cmd::cargo::cargo_bin("trustcov"))
        .current_dir(dir)
        .args(args)
        .stdout(stdout)
        .stderr(Stdio::piped())
        .output()
        .unwrap()
}

#[test]
fn a_closed_stdout_exits_141_silently_and_a_full_one_exits_1_with_one_line() {
    let tmp = tempfile::tempdir().unwrap();
    let sites = tmp.path().join("sites.csv");
    std::fs::write(&sites, "x,y\n1,1\n3,3\n").unwrap();
    let commands: [&[&str]; 5] = [
        &["scenarios"],
        &["scenario", "show", "paper-a"],
        &[
            "run",
            "paper-a",
            "--t-end",
            "0.1",
            "--no-plots",
            "--out",
            "r",
        ],
        &[
            "compare",
            "paper-a",
            "--laws",
            "point,fixed",
            "--t-end",
            "0.1",
            "--no-plots",
            "--out",
            "c",
        ],
        &["diagram", "sites.csv", "--box", "0,0,4,4"],
    ];
    for args in commands {
        for r in ["r", "c"] {
            let _ = std::fs::remove_dir_all(tmp.path().join(r));
        }
        let o = output_to(args, tmp.path(), closed_pipe());
        assert_eq!(o.status.code(), Some(141), "{args:?}: {}", stderr_of(&o));
        assert_eq!(stderr_of(&o), "", "{args:?}");
        for r in ["r", "c"] {
            let _ = std::fs::remove_dir_all(tmp.path().join(r));
        }
        let o = output_to(args, tmp.path(), dev_full());
        let err = stderr_of(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.contains("cannot write standard output") && !err.contains("panicked"),
            "{err}"
        );
    }
    // A closed standard error loses the notes, not the run.
    let o = std::process::Command::new(assert_cmd::cargo::cargo_bin("trustcov"))
        .current_dir(tmp.path())
        .args(["run", "paper-a", "--t-end", "0.1", "--out", "noted"])
        .stdout(Stdio::null())
        .stderr(closed_pipe())
        .status()
        .unwrap();
    assert_eq!(o.code(), Some(0));
    assert!(tmp.path().join("noted/report.html").is_file());
    // The run's folder was written whole before its summary was printed.
    let args = [
        "run",
        "paper-a",
        "--t-end",
        "0.1",
        "--no-plots",
        "--out",
        "r",
    ];
    assert_eq!(
        output_to(&args, tmp.path(), closed_pipe()).status.code(),
        Some(141)
    );
    trustcov()
        .arg("plot")
        .arg(tmp.path().join("r"))
        .arg("--no-animation")
        .assert()
        .success();
}

fn mkfifo(path: &Path) {
    use std::os::unix::ffi::OsStrExt;
    let c = std::ffi::CString::new(path.as_os_str().as_bytes()).unwrap();
    // SAFETY: mkfifo on a NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
}

/// A file of `len` bytes that takes no room (a hole): only its size matters.
fn sparse(path: &Path, len: u64) {
    std::fs::File::create(path).unwrap().set_len(len).unwrap();
}

#[test]
fn named_files_must_be_regular_and_within_their_cap() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    mkfifo(&dir.join("fifo"));
    sparse(&dir.join("huge.toml"), (64 << 20) + 1);
    sparse(&dir.join("huge.csv"), (1 << 30) + 1);
    std::fs::write(dir.join("sites.csv"), "x,y\n1,1\n3,3\n").unwrap();
    let shown = trustcov()
        .args(["scenario", "show", "paper-a"])
        .output()
        .unwrap();
    let toml = String::from_utf8(shown.stdout).unwrap();
    assert!(toml.contains("positions = \"random\""));
    for (name, csv) in [
        ("zero", "/dev/zero"),
        ("fifo", "fifo"),
        ("huge", "huge.csv"),
    ] {
        let text = toml.replacen(
            "positions = \"random\"",
            &format!("positions = {{ csv = \"{csv}\" }}"),
            1,
        );
        std::fs::write(dir.join(format!("pos-{name}.toml")), text).unwrap();
    }
    let density = |path: &str| format!("[density]\nkind = \"raster\"\npath = \"{path}\"\n");
    std::fs::write(dir.join("raster-zero.toml"), density("/dev/zero")).unwrap();
    std::fs::write(dir.join("raster-fifo.toml"), density("fifo")).unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![
                "diagram".into(),
                "/dev/zero".into(),
                "--box".into(),
                "0,0,4,4".into(),
            ],
            "is a device",
        ),
        (
            vec![
                "diagram".into(),
                "fifo".into(),
                "--box".into(),
                "0,0,4,4".into(),
            ],
            "FIFO",
        ),
        (
            vec![
                "diagram".into(),
                "huge.csv".into(),
                "--box".into(),
                "0,0,4,4".into(),
            ],
            "1 GiB at most",
        ),
        (
            vec![
                "diagram".into(),
                "sites.csv".into(),
                "--box".into(),
                "0,0,4,4".into(),
                "--density".into(),
                "/dev/zero".into(),
            ],
            "is a device",
        ),
        (
            vec![
                "diagram".into(),
                "sites.csv".into(),
                "--box".into(),
                "0,0,4,4".into(),
                "--density".into(),
                "fifo".into(),
            ],
            "FIFO",
        ),
        (
            vec![
                "diagram".into(),
                "sites.csv".into(),
                "--box".into(),
                "0,0,4,4".into(),
                "--density".into(),
                "huge.toml".into(),
            ],
            "64 MiB at most",
        ),
        (
            vec![
                "diagram".into(),
                "sites.csv".into(),
                "--box".into(),
                "0,0,4,4".into(),
                "--raster".into(),
                "/dev/zero".into(),
            ],
            "is a device",
        ),
        (
            vec![
                "diagram".into(),
                "sites.csv".into(),
                "--box".into(),
                "0,0,4,4".into(),
                "--density".into(),
                "raster-zero.toml".into(),
            ],
            "is a device",
        ),
        (
            vec![
                "diagram".into(),
                "sites.csv".into(),
                "--box".into(),
                "0,0,4,4".into(),
                "--density".into(),
                "raster-fifo.toml".into(),
            ],
            "FIFO",
        ),
        (vec!["run".into(), "/dev/zero".into()], "is a device"),
        (vec!["run".into(), "fifo".into()], "FIFO"),
        (vec!["run".into(), "huge.toml".into()], "64 MiB at most"),
        (vec!["run".into(), "pos-zero.toml".into()], "is a device"),
        (vec!["run".into(), "pos-fifo.toml".into()], "FIFO"),
        (vec!["run".into(), "pos-huge.toml".into()], "1 GiB at most"),
        (vec!["sweep".into(), "/dev/zero".into()], "is a device"),
        (vec!["sweep".into(), "fifo".into()], "FIFO"),
        (vec!["sweep".into(), "huge.toml".into()], "64 MiB at most"),
    ];
    for (args, says) in cases {
        let o = trustcov().current_dir(dir).args(&args).output().unwrap();
        let err = stderr_of(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    assert!(!dir.join("out").exists(), "a refused command wrote outputs");
}

/// Rewrites the JSON file `path` with `edit`.
fn edit_json(path: &Path, edit: impl FnOnce(&mut serde_json::Value)) {
    let mut v = json(path);
    edit(&mut v);
    std::fs::write(path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
}

#[test]
fn plot_refuses_records_without_files_or_with_other_paths_in_files() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    short_run(&a).assert().success();
    let mut longer = trustcov();
    longer
        .args([
            "run",
            "paper-a",
            "--t-end",
            "0.2",
            "--quiet",
            "--no-plots",
            "--out",
        ])
        .arg(&b)
        .assert()
        .success();
    // A mixed folder: b's trajectory with a's summary, `files` deleted.
    std::fs::copy(b.join("trajectory.csv"), a.join("trajectory.csv")).unwrap();
    edit_json(&a.join("summary.json"), |v| {
        v.as_object_mut().unwrap().remove("files");
    });
    std::fs::write(tmp.path().join("x"), "t\n").unwrap();
    let outside = tmp.path().join("x").display().to_string();
    let before = tree(&a);
    let o = trustcov().arg("plot").arg(&a).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr_of(&o));
    assert!(
        stderr_of(&o).contains("`files` is missing"),
        "{}",
        stderr_of(&o)
    );
    for key in ["../x", outside.as_str(), "summary.json"] {
        edit_json(&a.join("summary.json"), |v| {
            let digest = serde_json::json!({"bytes": 2, "fnv1a64": "0000000000000000"});
            let files =
                serde_json::json!({"trajectory.csv": digest, "metrics.csv": digest, key: digest});
            v["files"] = files;
        });
        let o = trustcov().arg("plot").arg(&a).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{key}: {}", stderr_of(&o));
        assert!(
            stderr_of(&o).contains(&format!("files.{key:?}")),
            "{key}: {}",
            stderr_of(&o)
        );
    }
    assert_eq!(entries(&a), entries_of(&before));
    // A comparison whose run folder is named by another path.
    let c = tmp.path().join("c");
    short_compare(&c).assert().success();
    edit_json(&c.join("compare.json"), |v| {
        v["runs"][0]["dir"] = "../a".into()
    });
    let o = trustcov().arg("plot").arg(&c).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr_of(&o));
    assert!(
        stderr_of(&o).contains("runs[0].dir = \"../a\""),
        "{}",
        stderr_of(&o)
    );
    edit_json(&c.join("compare.json"), |v| {
        v["runs"][0]["dir"] = "point".into();
        v["files"]["../a/summary.json"] = v["files"]["point/summary.json"].clone();
    });
    let o = trustcov().arg("plot").arg(&c).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr_of(&o));
    assert!(
        stderr_of(&o).contains("files.\"../a/summary.json\""),
        "{}",
        stderr_of(&o)
    );
}

/// The top-level names of a [`tree`].
fn entries_of(tree: &BTreeMap<PathBuf, Vec<u8>>) -> Vec<String> {
    let mut v: Vec<String> = tree
        .keys()
        .map(|p| p.iter().next().unwrap().to_string_lossy().into_owned())
        .collect();
    v.dedup();
    v.sort();
    v
}

/// The ids of the running children of process `pid` (from `/proc`).
fn children_of(pid: u32) -> Vec<u32> {
    let mut out = Vec::new();
    for e in std::fs::read_dir("/proc").unwrap().flatten() {
        let Ok(stat) = std::fs::read_to_string(e.path().join("stat")) else {
            continue;
        };
        // `pid (comm) state ppid ...`; comm may hold spaces, so split after `)`.
        let Some((_, rest)) = stat.rsplit_once(')') else {
            continue;
        };
        let fields: Vec<&str> = rest.split_whitespace().collect();
        if fields.len() > 1 && fields[1] == pid.to_string() && fields[0] != "Z" {
            out.extend(e.file_name().to_str().and_then(|s| s.parse::<u32>().ok()));
        }
    }
    out
}

/// Whether process `pid` is running (not gone, not a zombie).
fn running(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .ok()
        .and_then(|s| {
            s.rsplit_once(')')
                .map(|(_, r)| r.trim_start().starts_with('Z'))
        })
        == Some(false)
}

#[test]
fn sigterm_to_trustcov_swarm_stops_the_swarm_it_started() {
    let swarm = assert_cmd::cargo::cargo_bin("trustcov").with_file_name("trustcov-swarm");
    if !swarm.is_file() {
        eprintln!("skipped: {} is not built", swarm.display());
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let mut wrapper = std::process::Command::new(assert_cmd::cargo::cargo_bin("trustcov"))
        .current_dir(tmp.path())
        .args(["swarm", "run", "paper-a", "--t-end", "60", "--out", "o"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut launcher = Vec::new();
    for _ in 0..3000 {
        launcher = children_of(wrapper.id());
        if !launcher.is_empty() {
            break;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    assert_eq!(launcher.len(), 1, "trustcov-swarm did not start");
    std::thread::sleep(Duration::from_millis(500));
    let killed = std::process::Command::new("kill")
        .args(["-TERM", &wrapper.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = wrapper.wait().unwrap();
    // The launcher got the signal and ended before trustcov exited.
    assert!(
        !running(launcher[0]),
        "trustcov-swarm {} still runs",
        launcher[0]
    );
    assert!(!status.success(), "{status:?}");
    assert!(
        entries(tmp.path()).iter().all(|e| !e.contains(".tmp-")),
        "{:?}",
        entries(tmp.path())
    );
}
