//! Runs the Python test suite (`tests/python`, pytest) from `cargo test`, so
//! that the README's single test command covers the bindings too.
//!
//! 1. creates a virtual environment `target/py-venv` (`python3 -m venv`;
//!    `$TRUSTCOV_PYTHON` names another interpreter, 3.11 or newer);
//! 2. installs the pinned tools and libraries of `requirements-test.txt`
//!    from PyPI (skipped when the venv already has exactly that file's pins);
//! 3. builds and installs the package with `maturin develop --release` in
//!    its own target folder `target/py-build` (the outer cargo holds the lock
//!    on `target/`); the tests compare with `target/release/trustcov`, which
//!    `cargo test --workspace` builds (when it is missing, the CLI is built
//!    in `target/py-build` too);
//! 4. runs pytest and fails with its output when a test fails.
//!
//! Every child process is bounded by a timeout. `TRUSTCOV_SKIP_PYTHON=1`
//! skips the suite (it then prints that it did).

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The repository root.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("repository root")
}

/// Runs `cmd` with a deadline; its output goes to `log` (read back for the
/// failure message). Panics on a timeout or a non-zero exit.
fn run(what: &str, cmd: &mut Command, timeout: Duration, log: &Path) -> String {
    let out = fs::File::create(log).expect("log file");
    let err = out.try_clone().expect("log file");
    let start = Instant::now();
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(out)
        .stderr(err)
        .spawn()
        .unwrap_or_else(|e| panic!("{what}: cannot start {cmd:?}: {e}"));
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        if start.elapsed() > timeout {
            let _ = child.kill();
            let _ = child.wait();
            let text = fs::read_to_string(log).unwrap_or_default();
            panic!("{what}: timed out after {timeout:?}\n{text}");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let text = fs::read_to_string(log).unwrap_or_default();
    assert!(status.success(), "{what} failed ({status}):\n{text}");
    eprintln!(
        "python_suite: {what}: {:.1} s",
        start.elapsed().as_secs_f64()
    );
    text
}

#[test]
fn python_test_suite() {
    if std::env::var_os("TRUSTCOV_SKIP_PYTHON").is_some_and(|v| v == "1") {
        eprintln!("python_suite: skipped (TRUSTCOV_SKIP_PYTHON=1)");
        return;
    }
    let root = root();
    let crate_dir = root.join("crates/trustcov-py");
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    let venv = target.join("py-venv");
    let build_dir = target.join("py-build");
    let logs = target.join("py-logs");
    fs::create_dir_all(&logs).expect("log folder");
    let python = venv.join("bin/python");
    let minute = Duration::from_secs(60);

    // 1. The virtual environment.
    if !python.exists() {
        let base = std::env::var("TRUSTCOV_PYTHON").unwrap_or_else(|_| "python3".into());
        run(
            "python3 -m venv",
            Command::new(base).args(["-m", "venv"]).arg(&venv),
            2 * minute,
            &logs.join("venv.log"),
        );
    }

    // 2. Pinned requirements, installed once per version of the pin file.
    let requirements = crate_dir.join("requirements-test.txt");
    let pins = fs::read_to_string(&requirements).expect("requirements-test.txt");
    let stamp = venv.join("trustcov-requirements.txt");
    if fs::read_to_string(&stamp).ok().as_deref() != Some(pins.as_str()) {
        run(
            "pip install -r requirements-test.txt",
            Command::new(&python)
                .args([
                    "-m",
                    "pip",
                    "install",
                    "--disable-pip-version-check",
                    "-q",
                    "-r",
                ])
                .arg(&requirements),
            20 * minute,
            &logs.join("pip.log"),
        );
        fs::write(&stamp, &pins).expect("stamp");
    }

    // 3. The package (maturin develop) and the CLI, in their own target dir.
    let bin = venv.join("bin");
    let path = std::env::join_paths(std::iter::once(bin.clone()).chain(std::env::split_paths(
        &std::env::var_os("PATH").unwrap_or_default(),
    )))
    .expect("PATH");
    run(
        "maturin develop --release",
        Command::new(bin.join("maturin"))
            .args(["develop", "--release"])
            .current_dir(&crate_dir)
            .env("VIRTUAL_ENV", &venv)
            .env("PATH", &path)
            .env("CARGO_TARGET_DIR", &build_dir),
        30 * minute,
        &logs.join("maturin.log"),
    );
    // The CLI that the tests compare with: the one `cargo test --workspace`
    // has just built (trustcov-cli's own tests need it), else built here.
    let mut cli = target.join("release/trustcov");
    if !cli.exists() {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        run(
            "cargo build --release -p trustcov-cli",
            Command::new(cargo)
                .args(["build", "--release", "-p", "trustcov-cli"])
                .current_dir(&root)
                .env("CARGO_TARGET_DIR", &build_dir),
            30 * minute,
            &logs.join("cli.log"),
        );
        cli = build_dir.join("release/trustcov");
    }

    // 4. pytest.
    let out = run(
        "pytest",
        Command::new(&python)
            .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
            .arg(crate_dir.join("tests/python"))
            .current_dir(&crate_dir)
            .env("TRUSTCOV_CLI", &cli)
            .env("PATH", &path),
        15 * minute,
        &logs.join("pytest.log"),
    );
    let last = out
        .lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("");
    eprintln!("python_suite: pytest: {last}");
}
