//! `trustcov plot DIR`: regenerates figures of run and compare folders; bad
//! folders exit with code 2 and a message naming the file.

use assert_cmd::Command;
use trustcov_viz::testing::{write_compare_fixture, write_run_fixture, FixtureSpec};

fn trustcov() -> Command {
    Command::cargo_bin("trustcov").unwrap()
}

#[test]
fn plot_regenerates_a_run_folder() {
    let tmp = tempfile::tempdir().unwrap();
    write_run_fixture(tmp.path(), &FixtureSpec::paper_a_like(4, 10)).unwrap();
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
    write_run_fixture(tmp.path(), &FixtureSpec::paper_a_like(4, 6)).unwrap();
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
    write_compare_fixture(tmp.path(), &FixtureSpec::paper_a_like(4, 6)).unwrap();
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

    write_run_fixture(tmp.path(), &FixtureSpec::paper_a_like(3, 4)).unwrap();
    std::fs::write(
        tmp.path().join("trajectory.csv"),
        "t,robot,x,y,w,h,mass,cx,cy\n0,0,1,1,1,1,1,,\n0,zero,1,1,1,1,1,,\n",
    )
    .unwrap();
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
