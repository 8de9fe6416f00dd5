//! `trustcov diagram` refuses what it cannot compute to full accuracy:
//! coordinates, environments and density values outside the documented range
//! (`docs/geometry.md`, "Supported range") give exit 2, a message naming the
//! value, and nothing on standard output; values just inside it still work.

use assert_cmd::Command;

/// `trustcov diagram args` run in a new folder holding `files` (name,
/// contents), so that `args` name them as they are.
fn diagram(files: &[(&str, &str)], args: &[&str]) -> assert_cmd::assert::Assert {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    Command::cargo_bin("trustcov")
        .unwrap()
        .current_dir(dir.path())
        .arg("diagram")
        .args(args)
        .assert()
}

/// [`diagram`], expecting exit 2 and nothing on standard output; returns
/// stderr.
fn refused(files: &[(&str, &str)], args: &[&str]) -> String {
    let out = diagram(files, args).code(2);
    let out = out.get_output();
    assert!(out.stdout.is_empty(), "nothing on standard output");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Two sites in the box [0, 4]^2 with the density file `d.toml` holding
/// `density`: refused, stderr returned.
fn density_refused(density: &str) -> String {
    refused(
        &[("sites.csv", "x,y\n1,1\n3,3\n"), ("d.toml", density)],
        &["sites.csv", "--box", "0,0,4,4", "--density", "d.toml"],
    )
}

#[test]
fn coordinates_of_1e120_are_refused_naming_the_value() {
    let err = refused(
        &[("sites.csv", "x,y\n1e120,1e120\n")],
        &["sites.csv", "--box", "0,0,2e120,2e120"],
    );
    assert!(err.contains("2e120"), "{err}");
    assert!(err.contains("supported range"), "{err}");
}

#[test]
fn a_site_beyond_the_range_in_a_normal_box_is_refused_with_its_line() {
    // The environment is checked first; a site far outside a normal box is
    // outside the environment either way. Here the box is in range and the
    // site is too, but its weight is not.
    let err = refused(
        &[("sites.csv", "x,y,w\n1,1,0\n2,2,1e30\n")],
        &["sites.csv", "--box", "0,0,4,4"],
    );
    assert!(err.contains("line 3"), "{err}");
    assert!(err.contains("1e30"), "{err}");
}

#[test]
fn a_tiny_environment_of_1e_minus_140_is_refused() {
    let err = refused(
        &[("sites.csv", "x,y\n1e-140,1e-140\n")],
        &["sites.csv", "--box", "0,0,2e-140,2e-140"],
    );
    assert!(err.contains("diameter"), "{err}");
    assert!(err.contains("e-140"), "{err}");
}

#[test]
fn a_uniform_density_of_1e307_is_refused_naming_the_value() {
    let err = density_refused("[density]\nkind = \"uniform\"\nvalue = 1e307\n");
    assert!(err.contains("density.value"), "{err}");
    assert!(err.contains("1e307"), "{err}");
}

#[test]
fn raster_values_of_1e307_and_1_7e308_are_refused_naming_the_value() {
    for value in ["1e307", "1.7e308"] {
        let raster = format!("1,{value}\n{value},1\n");
        let err = refused(
            &[("sites.csv", "x,y\n1,1\n3,3\n"), ("r.csv", &raster)],
            &["sites.csv", "--box", "0,0,4,4", "--raster", "r.csv"],
        );
        assert!(err.contains(value), "{err}");
        assert!(err.contains("supported range"), "{err}");
    }
}

#[test]
fn a_mixture_amplitude_of_1e307_is_refused() {
    let err = density_refused(
        "[density]\nkind = \"gaussian-mixture\"\nfloor = 1\n\
         components = [ { mean = [2, 2], sigma = 1, amplitude = 1e307 } ]\n",
    );
    assert!(err.contains("density.components[0].amplitude"), "{err}");
    assert!(err.contains("1e307"), "{err}");
}

#[test]
fn values_at_the_edge_of_the_range_still_work() {
    let out = diagram(
        &[
            ("sites.csv", "x,y\n1e8,1e8\n3e8,3e8\n"),
            ("d.toml", "[density]\nkind = \"uniform\"\nvalue = 1e100\n"),
        ],
        &["sites.csv", "--box", "0,0,4e8,4e8", "--density", "d.toml"],
    )
    .success()
    .get_output()
    .stdout
    .clone();
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    let mass: f64 = v["cells"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["mass"].as_f64().unwrap())
        .sum();
    // mass = value * area of the box.
    assert!((mass / 1.6e117 - 1.0).abs() < 1e-12, "{mass}");
}
