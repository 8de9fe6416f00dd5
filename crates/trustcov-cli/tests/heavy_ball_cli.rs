//! `law = "heavy-ball"` from the command line: it runs where the other laws
//! run (`run --law`, `compare --laws`, a sweep's `law` and `momentum`), and
//! what it does not support (another integrator, momentum outside [0, 1)) is
//! refused with exit code 2, naming the field, nothing written.

use assert_cmd::Command;
use std::path::Path;

fn trustcov() -> Command {
    Command::cargo_bin("trustcov").unwrap()
}

/// paper-a's TOML with `from` replaced by `to`, written to `dir/name`.
fn paper_a_with(dir: &Path, name: &str, from: &str, to: &str) -> std::path::PathBuf {
    let text = trustcov::simulation::Scenario::builtin_toml("paper-a").unwrap();
    assert!(text.contains(from));
    let p = dir.join(name);
    std::fs::write(&p, text.replace(from, to)).unwrap();
    p
}

/// Runs `args`, expects exit code 2 with every one of `needles` in stderr.
fn refused(args: &[&std::ffi::OsStr], needles: &[&str]) {
    let o = trustcov().args(args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` not in: {err}");
    }
}

#[test]
fn other_integrators_and_bad_momentum_exit_2_naming_the_field() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let rk4 = paper_a_with(
        tmp.path(),
        "rk4.toml",
        "method = \"euler\"",
        "method = \"rk4\"",
    );
    refused(
        &[
            "run".as_ref(),
            rk4.as_os_str(),
            "--law".as_ref(),
            "heavy-ball".as_ref(),
            "--out".as_ref(),
            out.as_os_str(),
        ],
        &["integration.method", "euler"],
    );
    for bad in ["1.0", "-0.1", "nan"] {
        let f = paper_a_with(
            tmp.path(),
            "bad.toml",
            "law = \"point\"",
            &format!("law = \"heavy-ball\"\nmomentum = {bad}"),
        );
        refused(
            &[
                "run".as_ref(),
                f.as_os_str(),
                "--out".as_ref(),
                out.as_os_str(),
            ],
            &["control.momentum", "line 26"],
        );
    }
    let spec = tmp.path().join("spec.toml");
    std::fs::write(
        &spec,
        "base = \"paper-a\"\nseeds = [1]\n[grid]\nlaw = [\"heavy-ball\"]\nmomentum = [0.5, 1.0]\n",
    )
    .unwrap();
    refused(
        &[
            "sweep".as_ref(),
            spec.as_os_str(),
            "--out".as_ref(),
            out.as_os_str(),
        ],
        &["momentum", "line 5"],
    );
    assert!(!out.exists(), "nothing is written");
}

#[test]
fn compare_and_sweep_take_the_law_and_its_momentum() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cmp");
    let o = trustcov()
        .args([
            "compare",
            "paper-a",
            "--laws",
            "point,heavy-ball",
            "--t-end",
            "1",
        ])
        .args(["--no-plots", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("heavy-ball/metrics.csv").exists());
    let spec = tmp.path().join("spec.toml");
    std::fs::write(
        &spec,
        "base = \"paper-a\"\nseeds = [1]\n[set]\nt_end = 1.0\nlaw = \"heavy-ball\"\n[grid]\nmomentum = [0.0, 0.9]\n",
    )
    .unwrap();
    let sweep = tmp.path().join("sweep");
    let o = trustcov()
        .arg("sweep")
        .arg(&spec)
        .arg("--out")
        .arg(&sweep)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let results = std::fs::read_to_string(sweep.join("results.csv")).unwrap();
    assert!(
        results.lines().next().unwrap().contains("momentum"),
        "{results}"
    );
    assert_eq!(results.lines().count(), 3, "{results}");
}
