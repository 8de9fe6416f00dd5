//! `trustcov diagram` end to end: cells known on paper, both output formats,
//! standard input, `--out`, and every kind of bad input (exit code 2, a
//! message naming the problem, nothing written).

use assert_cmd::Command;
use serde_json::Value;
use std::path::Path;

fn trustcov() -> Command {
    Command::cargo_bin("trustcov").unwrap()
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

#[test]
fn two_weighted_sites_split_the_box_where_the_paper_says() {
    let dir = tempfile::tempdir().unwrap();
    let sites = write(dir.path(), "sites.csv", "x,y,w\n2,5,4\n8,5,0\n");
    let out = trustcov()
        .args(["diagram", sites.to_str().unwrap(), "--box", "0,0,10,10"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let v: Value = serde_json::from_slice(&out).unwrap();
    let cells = v["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 2);
    let x = 16.0 / 3.0; // (x-2)^2 - 4 = (x-8)^2
    assert_eq!(cells[0]["site"], 0);
    assert!(close(cells[0]["area"].as_f64().unwrap(), 10.0 * x));
    assert!(close(cells[0]["mass"].as_f64().unwrap(), 10.0 * x));
    assert!(close(cells[0]["centroid"][0].as_f64().unwrap(), x / 2.0));
    assert!(close(
        cells[1]["centroid"][0].as_f64().unwrap(),
        (10.0 + x) / 2.0
    ));
    let n = &cells[0]["neighbors"][0];
    assert_eq!(n["site"], 1);
    assert!(close(n["length"].as_f64().unwrap(), 10.0));
    assert!(close(n["midpoint"][0].as_f64().unwrap(), x));
    assert_eq!(cells[0]["vertices"].as_array().unwrap().len(), 4);
}

#[test]
fn unweighted_sites_from_stdin_in_a_polygon_give_geojson() {
    let out = trustcov()
        .args([
            "diagram",
            "-",
            "--polygon",
            "0,0;4,0;4,4;0,4",
            "--format",
            "geojson",
        ])
        .write_stdin("x,y\n1,2\n3,2\n")
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let v: Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(v["type"], "FeatureCollection");
    let features = v["features"].as_array().unwrap();
    assert_eq!(features.len(), 2);
    let ring = features[0]["geometry"]["coordinates"][0]
        .as_array()
        .unwrap();
    assert_eq!(ring.first(), ring.last(), "a GeoJSON ring is closed");
    assert!(close(
        features[0]["properties"]["area"].as_f64().unwrap(),
        8.0
    ));
}

#[test]
fn an_empty_cell_has_a_null_centroid_and_no_neighbours() {
    let out = trustcov()
        .args(["diagram", "-", "--box", "0,0,10,10"])
        .write_stdin("x,y,w\n2,5,0\n5,5,-20\n8,5,0\n")
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let v: Value = serde_json::from_slice(&out).unwrap();
    let cell = &v["cells"][1];
    assert!(cell["centroid"].is_null());
    assert_eq!(cell["area"].as_f64(), Some(0.0));
    assert!(cell["vertices"].as_array().unwrap().is_empty());
    assert!(cell["neighbors"].as_array().unwrap().is_empty());
}

#[test]
fn a_gaussian_density_file_changes_mass_but_not_cells() {
    let dir = tempfile::tempdir().unwrap();
    let density = write(
        dir.path(),
        "density.toml",
        "[density]\nkind = \"gaussian-mixture\"\nfloor = 0.01\ncomponents = [{ mean = [2.5, 5.0], sigma = 0.5 }]\n",
    );
    let out = trustcov()
        .args([
            "diagram",
            "-",
            "--box",
            "0,0,10,10",
            "--density",
            density.to_str().unwrap(),
        ])
        .write_stdin("x,y\n2,5\n8,5\n")
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let v: Value = serde_json::from_slice(&out).unwrap();
    let m0 = v["cells"][0]["mass"].as_f64().unwrap();
    let m1 = v["cells"][1]["mass"].as_f64().unwrap();
    // The Gaussian sits 5 sigma inside cell 0: all but ~1e-6 of its mass
    // 2 pi sigma^2 lands there; the floor adds 0.01 * 50 to each cell.
    let gauss = 2.0 * std::f64::consts::PI * 0.25;
    assert!((m0 - (gauss + 0.5)).abs() < 1e-5, "m0 = {m0}");
    assert!((m1 - 0.5).abs() < 1e-5, "m1 = {m1}");
    assert!(close(v["cells"][0]["area"].as_f64().unwrap(), 50.0));
}

#[test]
fn out_writes_the_file_and_bad_input_leaves_none() {
    let dir = tempfile::tempdir().unwrap();
    let diagram_to = |sites: &Path, out: &Path| {
        let mut cmd = trustcov();
        cmd.args(["diagram", sites.to_str().unwrap(), "--box", "0,0,3,3"])
            .args(["--out", out.to_str().unwrap()]);
        cmd
    };
    let sites = write(dir.path(), "sites.csv", "x,y\n1,1\n2,2\n");
    let target = dir.path().join("cells.json");
    diagram_to(&sites, &target).assert().success().stdout("");
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&target).unwrap()).unwrap();
    assert_eq!(v["cells"].as_array().unwrap().len(), 2);

    let bad = write(dir.path(), "bad.csv", "x,y\n1,1\n2,zz\n");
    let other = dir.path().join("other.json");
    diagram_to(&bad, &other).assert().code(2);
    assert!(!other.exists());
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .collect();
    assert_eq!(leftovers.len(), 3, "no temporary file left behind");
}

fn fails_with(args: &[&str], stdin: &str, needle: &str) {
    let assert = trustcov()
        .args(args)
        .write_stdin(stdin.to_string())
        .assert()
        .code(2);
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert!(
        stderr.contains(needle),
        "stderr `{stderr}` should contain `{needle}`"
    );
    assert!(!stderr.contains("panicked"));
}

#[test]
fn bad_input_is_a_clear_error_with_exit_code_2() {
    let b = ["diagram", "-", "--box", "0,0,10,10"];
    fails_with(&b, "", "empty");
    fails_with(&b, "x,y,w\n", "no sites");
    fails_with(&b, "a,b,c\n1,2,3\n", "header");
    fails_with(&b, "x,y,w\n1,2,3\n4,5\n", "line 3");
    fails_with(&b, "x,y,w\n1,2,3\n4,five,6\n", "`five`");
    fails_with(&b, "x,y,w\n1,2,NaN\n", "not finite");
    fails_with(&b, "x,y,w\n1,2,0\n\n11,5,0\n", "line 4");
    // (the environment's options, the sites on standard input, the message)
    let one = "x,y\n1,1\n";
    let environments: [(&[&str], &str, &str); 7] = [
        (&["--box", "0,0,10"], one, "4 numbers"),
        (&["--box", "5,0,1,10"], one, "empty"),
        (&["--box", "0,0,inf,1"], one, "not finite"),
        (&[], one, "--box"),
        (&["--polygon", "0,0;0,4;4,4;4,0"], one, "clockwise"),
        (
            &["--polygon", "0,0;4,0;1,1;0,4"],
            "x,y\n0.5,0.5\n",
            "not convex",
        ),
        (&["--polygon", "0,0;4,0;8,0"], "x,y\n1,0\n", "degenerate"),
    ];
    for (environment, sites, needle) in environments {
        fails_with(&[&["diagram", "-"], environment].concat(), sites, needle);
    }
    fails_with(
        &["diagram", "/nonexistent/sites.csv", "--box", "0,0,1,1"],
        "",
        "cannot read",
    );
}

#[test]
fn a_negative_raster_value_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let raster = write(dir.path(), "phi.csv", "1,2\n3,-4\n");
    fails_with(
        &[
            "diagram",
            "-",
            "--box",
            "0,0,1,1",
            "--raster",
            raster.to_str().unwrap(),
        ],
        "x,y\n0.5,0.5\n",
        "-4",
    );
}

#[test]
fn negative_coordinates_are_values_not_flags() {
    let tmp = tempfile::tempdir().unwrap();
    let sites = write(tmp.path(), "s.csv", "x,y\n-1,0\n2,2\n");
    for env in [["--box", "-2,-1,3,4"], ["--polygon", "-2,-1;3,-1;3,4;-2,4"]] {
        let o = trustcov()
            .arg("diagram")
            .arg(&sites)
            .args(env)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let area: f64 = v["cells"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c["area"].as_f64().unwrap())
            .sum();
        assert!((area - 25.0).abs() < 1e-9, "{area}");
    }
}

#[test]
fn out_dash_is_standard_output_and_non_regular_files_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let sites = write(tmp.path(), "s.csv", "x,y\n1,1\n2,2\n");
    let o = trustcov()
        .arg("diagram")
        .arg(&sites)
        .args(["--box", "0,0,3,3", "--out", "-"])
        .output()
        .unwrap();
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["cells"].as_array().unwrap().len(), 2);
    assert!(!tmp.path().join("-").exists());

    // A symbolic link: refused, the link and its target unchanged.
    let target = write(tmp.path(), "target.json", "precious");
    let link = tmp.path().join("link.json");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    // A FIFO (a reader would block forever on a rename).
    let fifo = tmp.path().join("pipe.json");
    assert!(std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    for (path, what) in [
        (&link, "symbolic link"),
        (&fifo, "FIFO"),
        (&tmp.path().to_path_buf(), "folder"),
    ] {
        let o = trustcov()
            .arg("diagram")
            .arg(&sites)
            .args(["--box", "0,0,3,3", "--out"])
            .arg(path)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{what}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(what) && err.contains(&path.display().to_string()),
            "{err}"
        );
    }
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "precious");
    use std::os::unix::fs::FileTypeExt;
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
    // /dev/null is a device: refused, not replaced.
    let o = trustcov()
        .arg("diagram")
        .arg(&sites)
        .args(["--box", "0,0,3,3", "--out", "/dev/null"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(std::fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
    assert!(!tmp.path().read_dir().unwrap().any(|e| e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .contains(".tmp-")));
}

#[test]
fn an_unwritable_out_is_reported_before_the_sites_are_read() {
    let tmp = tempfile::tempdir().unwrap();
    // The sites are bad too; the destination is checked first.
    let sites = write(tmp.path(), "s.csv", "nonsense\n");
    let bad = tmp.path().join("s.csv").join("cells.json");
    let o = trustcov()
        .arg("diagram")
        .arg(&sites)
        .args(["--box", "0,0,3,3", "--out"])
        .arg(&bad)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(&bad.display().to_string()) && !err.contains(".tmp-"),
        "{err}"
    );
}

#[test]
fn a_byte_order_mark_is_accepted() {
    let tmp = tempfile::tempdir().unwrap();
    let sites = write(tmp.path(), "s.csv", "\u{feff}x,y,w\n1,1,0\n2,2,0\n");
    trustcov()
        .arg("diagram")
        .arg(&sites)
        .args(["--box", "0,0,3,3"])
        .assert()
        .success();
}
