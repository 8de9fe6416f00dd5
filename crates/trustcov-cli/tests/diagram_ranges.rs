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

/// The areas of the cells in `diagram`'s JSON output.
fn areas(out: &assert_cmd::assert::Assert) -> Vec<f64> {
    let v: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    v["cells"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["area"].as_f64().unwrap())
        .collect()
}

#[test]
fn equal_weights_of_1e18_give_the_voronoi_cells_and_1e18_plus_one_ulp_is_refused() {
    // Closed form: the bisectors x = 5 and those of (2, 5)-(5, 9) and
    // (8, 5)-(5, 9) meet at (5, 5.875): areas 38.75, 38.75, 22.5.
    for w in ["1e18", "-1e18"] {
        let sites = format!("x,y,w\n2,5,{w}\n8,5,{w}\n5,9,{w}\n");
        let out = diagram(
            &[("sites.csv", &sites)],
            &["sites.csv", "--box", "0,0,10,10"],
        )
        .success();
        let got = areas(&out);
        for (a, truth) in got.iter().zip([38.75, 38.75, 22.5]) {
            assert!((a - truth).abs() < 1e-10, "w = {w}: {got:?}");
        }
    }
    let err = refused(
        &[("sites.csv", "x,y,w\n2,5,1e18\n8,5,1.0000000000000002e18\n")],
        &["sites.csv", "--box", "0,0,10,10"],
    );
    assert!(err.contains("line 3"), "{err}");
    assert!(err.contains("1e18"), "{err}");
}

#[test]
fn a_box_past_the_aspect_ratio_limit_is_refused_and_one_at_it_is_tiled() {
    let sites = "x,y\n1,0.0000005\n500000,0.0000005\n";
    let err = refused(
        &[("sites.csv", sites)],
        &["sites.csv", "--box", "0,0,1000000,0.000001"],
    );
    assert!(err.contains("aspect ratio"), "{err}");
    assert!(err.contains("at most 1000000"), "{err}");
    // 999.9 x 0.001 (aspect ratio 999,900): two cells split at x = 500.
    let sites = "x,y\n250,0.0005\n750,0.0005\n";
    let out = diagram(
        &[("sites.csv", sites)],
        &["sites.csv", "--box", "0,0,999.9,0.001"],
    )
    .success();
    let got = areas(&out);
    assert!(
        (got[0] - 0.5).abs() < 1e-12 && (got[1] - 0.4999).abs() < 1e-12,
        "{got:?}"
    );
}

#[test]
fn three_hundred_coincident_sites_give_one_full_cell() {
    let sites = format!("x,y\n{}", "5,5\n".repeat(300));
    let out = diagram(
        &[("sites.csv", &sites)],
        &["sites.csv", "--box", "0,0,10,10"],
    )
    .success();
    let got = areas(&out);
    assert_eq!(got[0], 100.0);
    assert!(
        got[1..].iter().all(|&a| a == 0.0),
        "{} full cells",
        got.iter().filter(|&&a| a > 0.0).count()
    );
}
