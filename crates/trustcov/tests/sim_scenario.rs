//! The scenario format: built-ins, round trip, random placement, and
//! validation errors that name the field and the line.

use trustcov::simulation::scenario::random_positions;
use trustcov::simulation::scenario::Values;
use trustcov::simulation::{Overrides, Positions, Scenario, ScenarioError};
use trustcov::Vec2;

mod common;
use common::refusal;

const GOOD: &str = r#"name = "tiny"
seed = 7
[environment]
box = [0.0, 0.0, 4.0, 2.0]
[robots]
n = 3
positions = [[1.0, 1.0], [2.0, 1.5], [3.0, 0.5]]
w0 = [1.0, 1.0, 1.0]
h = [1.0, 0.5, 1.0]
[control]
law = "boundary"
[integration]
dt = 0.05
t_end = 1.0
"#;

/// Each `(from, to, field, line)`: `GOOD` with `from` replaced by `to` is
/// refused with a message naming `field` and `line`.
fn assert_edits_refused(cases: &[(&str, &str, &str, &str)]) {
    for (from, to, field, line) in cases {
        let e = refusal(&GOOD.replace(from, to));
        assert!(e.contains(field) && e.contains(line), "{to}: {e}");
    }
}

#[test]
fn builtins_parse_and_have_the_papers_values() {
    assert_eq!(Scenario::builtin_names(), ["paper-a", "paper-b", "paper-c"]);
    let a = Scenario::builtin("paper-a").unwrap();
    assert_eq!(a.robots.n, 10);
    assert_eq!(a.robots.w0, Values::Each(vec![1.0; 10]));
    let mut h = vec![1.0; 10];
    h[1] = 0.2;
    assert_eq!(a.robots.h, Values::Each(h));
    assert_eq!(a.integration.dt, 0.01);
    assert_eq!(a.integration.t_end, 100.0);
    assert_eq!(a.environment.bbox, Some([0.0, 0.0, 10.0, 10.0]));
    let b = Scenario::builtin("paper-b").unwrap();
    assert_eq!(b.robots.w0.resolve(10, 0, 0)[2], 0.2);
    assert_eq!(b.robots.h, Values::Each(vec![1.0; 10]));
    let c = Scenario::builtin("paper-c").unwrap();
    assert_eq!(c.robots.w0.resolve(10, 0, 0)[5], 0.98);
    assert_eq!(c.robots.h.resolve(10, 0, 0)[9], 0.94);
}

#[test]
fn to_toml_round_trips() {
    for name in Scenario::builtin_names() {
        let s = Scenario::builtin(name).unwrap();
        let back = Scenario::from_toml_str(&s.to_toml(), "round trip", None).unwrap();
        assert_eq!(s, back);
    }
    let s = Scenario::from_toml_str(GOOD, "good", None).unwrap();
    assert_eq!(
        s.robots.positions,
        Positions::Explicit(vec![[1.0, 1.0], [2.0, 1.5], [3.0, 0.5]])
    );
    let back = Scenario::from_toml_str(&s.to_toml(), "round trip", None).unwrap();
    assert_eq!(s, back);
}

#[test]
fn random_placement_is_seeded_and_inside_q() {
    let tri = common::convex(&[[0.0, 0.0], [5.0, 0.0], [0.0, 5.0]]);
    let a = random_positions(&tri, 200, 42);
    let b = random_positions(&tri, 200, 42);
    let c = random_positions(&tri, 200, 43);
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert!(a.iter().all(|&p| tri.contains(p)));
    // Uniform in the triangle: the mean is near the centroid (5/3, 5/3).
    let mean = a.iter().fold(Vec2::ZERO, |s, &p| s + p) / 200.0;
    assert!((mean.x - 5.0 / 3.0).abs() < 0.3 && (mean.y - 5.0 / 3.0).abs() < 0.3);
}

#[test]
fn oracle_starts_from_the_health() {
    let mut s = Scenario::from_toml_str(GOOD, "good", None).unwrap();
    s.apply_overrides(&Overrides {
        law: Some(trustcov::model::TrustLaw::Oracle),
        ..Default::default()
    })
    .unwrap();
    let setup = s.prepare().unwrap();
    assert_eq!(setup.initial.weights, vec![1.0, 0.5, 1.0]);
    assert_eq!(setup.steps, 20);
}

#[test]
fn unknown_keys_name_the_key_and_line() {
    let text = GOOD.replace("[control]\n", "[control]\nk_q = 2.0\n");
    let e = refusal(&text);
    assert!(e.contains("k_q") && e.contains("line 11"), "{e}");
    let e = refusal(&GOOD.replace("seed = 7", "seed = 7\ncolour = \"red\""));
    assert!(e.contains("colour") && e.contains("line 3"), "{e}");
}

#[test]
fn syntax_errors_have_a_line() {
    let e = refusal(&GOOD.replace("n = 3", "n = = 3"));
    assert!(e.contains("line 6"), "{e}");
    let e = refusal(&GOOD.replace("law = \"boundary\"", "law = \"best\""));
    assert!(e.contains("best") && e.contains("line 11"), "{e}");
}

#[test]
fn semantic_errors_name_field_and_line() {
    let cases: &[(&str, &str, &str, &str)] = &[
        ("n = 3", "n = 0", "robots.n", "line 6"),
        (
            "w0 = [1.0, 1.0, 1.0]",
            "w0 = [1.0, 1.0]",
            "robots.w0",
            "line 8",
        ),
        (
            "h = [1.0, 0.5, 1.0]",
            "h = [1.0, 0.5, 1.0, 2.0]",
            "robots.h",
            "line 9",
        ),
        ("[3.0, 0.5]]", "[4.5, 0.5]]", "robots.positions", "line 7"),
        (
            "[3.0, 0.5]]",
            "[3.0, 0.5], [1.0, 1.0]]",
            "robots.positions",
            "line 7",
        ),
        ("dt = 0.05", "dt = 0.0", "integration.dt", "line 13"),
        ("dt = 0.05", "dt = -0.1", "integration.dt", "line 13"),
        ("dt = 0.05", "dt = 1.5", "integration.dt", "line 13"),
        ("t_end = 1.0", "t_end = 0.0", "integration.t_end", "line 14"),
        (
            "box = [0.0, 0.0, 4.0, 2.0]",
            "box = [0.0, 0.0, -4.0, 2.0]",
            "environment.box",
            "line 4",
        ),
        ("law = \"boundary\"", "k_p = -1.0", "control.k_p", "line 11"),
    ];
    assert_edits_refused(cases);
}

#[test]
fn polygons_must_be_convex_and_counter_clockwise() {
    let text = GOOD.replace(
        "box = [0.0, 0.0, 4.0, 2.0]",
        "polygon = [[0.0, 0.0], [0.0, 2.0], [4.0, 2.0], [4.0, 0.0]]",
    );
    let e = refusal(&text);
    assert!(
        e.contains("environment.polygon") && e.contains("clockwise"),
        "{e}"
    );
    let ok = GOOD.replace(
        "box = [0.0, 0.0, 4.0, 2.0]",
        "polygon = [[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]]",
    );
    Scenario::from_toml_str(&ok, "ok", None).unwrap();
}

#[test]
fn loading_unknown_names_and_missing_files() {
    match Scenario::load("paper-z") {
        Err(ScenarioError::Unknown { name, available }) => {
            assert_eq!(name, "paper-z");
            assert!(available.contains("paper-a"));
        }
        other => panic!("{other:?}"),
    }
    let e = Scenario::load("/nonexistent/x.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("x.toml"), "{e}");
}

#[test]
fn overrides_are_validated() {
    let mut s = Scenario::builtin("paper-a").unwrap();
    let e = s
        .apply_overrides(&Overrides {
            dt: Some(-1.0),
            ..Default::default()
        })
        .unwrap_err()
        .to_string();
    assert!(e.contains("integration.dt"), "{e}");
}

#[test]
fn lists_with_extra_or_missing_values_are_rejected() {
    let cases: &[(&str, &str, &str, &str)] = &[
        (
            "box = [0.0, 0.0, 4.0, 2.0]",
            "box = [0.0, 0.0, 4.0, 2.0, 9.0]",
            "environment.box",
            "line 4",
        ),
        (
            "box = [0.0, 0.0, 4.0, 2.0]",
            "box = [0.0, 0.0, 4.0]",
            "environment.box",
            "line 4",
        ),
        (
            "box = [0.0, 0.0, 4.0, 2.0]",
            "polygon = [[0.0, 0.0], [4.0, 0.0, 1.0], [4.0, 2.0], [0.0, 2.0]]",
            "environment.polygon",
            "line 4",
        ),
        (
            "[3.0, 0.5]]",
            "[3.0, 0.5, 7.0]]",
            "robots.positions",
            "line 7",
        ),
        ("[[1.0, 1.0],", "[[1.0],", "robots.positions", "line 7"),
    ];
    assert_edits_refused(cases);
}

#[test]
fn names_must_be_plain_file_names() {
    for bad in [
        "../../victim",
        "/tmp/abs",
        "a/b",
        "a\\\\b",
        "..",
        ".",
        "",
        "   ",
        "tab\\there",
        "nul\\u0000",
        "c:drive",
        " padded",
    ] {
        let e = refusal(&GOOD.replace("name = \"tiny\"", &format!("name = \"{bad}\"")));
        assert!(e.contains("`name`") && e.contains("line 1"), "{bad:?}: {e}");
    }
    for good in ["my-run", "swarm_1000", "Run 2 (v3)", "a.b"] {
        let text = GOOD.replace("name = \"tiny\"", &format!("name = \"{good}\""));
        Scenario::from_toml_str(&text, "ok", None).unwrap();
    }
}

#[test]
fn steps_are_exposed_and_bounded_with_a_message_about_t_end_and_dt() {
    let s = Scenario::from_toml_str(GOOD, "good", None).unwrap();
    assert_eq!(s.steps(), 20);
    let long = GOOD
        .replace("dt = 0.05", "dt = 0.01")
        .replace("t_end = 1.0", "t_end = 1e7");
    assert_eq!(
        Scenario::from_toml_str(&long, "long", None)
            .unwrap()
            .steps(),
        1_000_000_000
    );
    let e = refusal(
        &GOOD
            .replace("dt = 0.05", "dt = 0.01")
            .replace("t_end = 1.0", "t_end = 1e12"),
    );
    assert!(
        e.contains("integration.t_end")
            && e.contains("line 14")
            && e.contains("1e14 steps")
            && e.contains("dt = 0.01"),
        "{e}"
    );
}

/// Messages print numbers briefly: no run of 20 digits.
fn brief(e: &str) -> bool {
    !e.contains("00000000000000000000")
}

#[test]
fn numbers_outside_the_documented_ranges_are_refused() {
    let cases: &[(&str, &str, &str, &str, &str)] = &[
        (
            "box = [0.0, 0.0, 4.0, 2.0]",
            "box = [0.0, 0.0, 4e120, 2e120]",
            "environment.box",
            "line 4",
            "1e9",
        ),
        (
            "box = [0.0, 0.0, 4.0, 2.0]",
            "box = [0.0, 0.0, 4e-140, 2e-140]",
            "environment.box",
            "line 4",
            "1e-6",
        ),
        (
            "box = [0.0, 0.0, 4.0, 2.0]",
            "box = [1e8, 1e8, 100000000.00001, 100000000.00001]",
            "environment.box",
            "line 4",
            "origin",
        ),
        (
            "[control]",
            "[density]\nkind = \"uniform\"\nvalue = 1e307\n[control]",
            "density.value",
            "line 12",
            "at most 1e100",
        ),
        (
            "[control]",
            "[density]\nkind = \"gaussian-mixture\"\nfloor = 0.1\ncomponents = [{ mean = [1.0, 1.0], sigma = 1e300 }]\n[control]",
            "density.components[0].sigma",
            "line 13",
            "at most 1e9",
        ),
        (
            "[control]",
            "[density]\nkind = \"gaussian-mixture\"\nfloor = 0.1\n[[density.components]]\nmean = [1.0, 1.0]\nsigma = 1.0\n[[density.components]]\nmean = [1.0, 1.0]\nsigma = -2.0\n[control]",
            "density.components[1].sigma",
            "line 18",
            "positive",
        ),
        (
            "[control]",
            "[density]\nkind = \"gaussian-mixture\"\nfloor = 0.1\ncomponents = [{ mean = [1.0, 1e200], sigma = 1.0 }]\n[control]",
            "density.components[0].mean",
            "line 13",
            "1e9",
        ),
        (
            "h = [1.0, 0.5, 1.0]",
            "h = [1.0, 0.5, 1e300]",
            "robots.h",
            "line 9",
            "1e18",
        ),
        ("law = \"boundary\"", "k_w = -1.0", "control.k_w", "line 11", "non-negative"),
        ("law = \"boundary\"", "alpha = inf", "control.alpha", "line 11", "finite"),
        ("law = \"boundary\"", "max_speed = 0.0", "control.max_speed", "line 11", "positive"),
        ("t_end = 1.0", "t_end = 1.0\ntolerance = -1e-300", "integration.tolerance", "line 15", "-1e-300"),
    ];
    for (from, to, field, line, says) in cases {
        let e = refusal(&GOOD.replace(from, to));
        assert!(
            e.contains(field) && e.contains(line) && e.contains(says) && brief(&e),
            "{to}: {e}"
        );
    }
}

#[test]
fn raster_values_beyond_the_range_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("big.csv"), "1e307, 1e307\n1e307, 1e307\n").unwrap();
    std::fs::write(dir.path().join("tiny.csv"), "1e-200, 0\n0, 0\n").unwrap();
    for (file, says) in [
        ("big.csv", "at most 1e100"),
        ("tiny.csv", "at least 1e-100"),
    ] {
        let text = GOOD.replace(
            "[control]",
            &format!("[density]\nkind = \"raster\"\npath = \"{file}\"\n[control]"),
        );
        let e = Scenario::from_toml_str(&text, "r.toml", Some(dir.path()))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("density") && e.contains(says) && e.contains("line 11") && brief(&e),
            "{e}"
        );
    }
}

#[test]
fn density_errors_keep_their_cause() {
    let text = GOOD.replace(
        "[control]",
        "[density]\nkind = \"raster\"\npath = \"missing.pgm\"\n[control]",
    );
    let e = Scenario::from_toml_str(&text, "r.toml", None).unwrap_err();
    assert!(
        e.to_string().contains("missing.pgm") && e.to_string().contains("line 12"),
        "{e}"
    );
    let cause = std::error::Error::source(&e).expect("a cause");
    assert!(cause.to_string().starts_with("cannot read"), "{cause}");
    assert!(
        std::error::Error::source(cause).is_some(),
        "and the io::Error below it"
    );
    let e = Scenario::from_toml_str("name = = 1", "bad", None).unwrap_err();
    assert!(std::error::Error::source(&e).is_some());
}

/// The TOML blocks of a README section.
fn readme_blocks(section: &str) -> Vec<String> {
    let readme = include_str!("../../../README.md");
    let start = readme.find(section).expect("section");
    let rest = &readme[start + section.len()..];
    let end = rest.find("\n## ").unwrap_or(rest.len());
    rest[..end]
        .split("```toml\n")
        .skip(1)
        .map(|b| b.split("```").next().unwrap().to_string())
        .collect()
}

#[test]
fn the_readme_examples_are_valid() {
    let blocks = readme_blocks("### Scenario files");
    let full = Scenario::from_toml_str(&blocks[0], "README", None).unwrap();
    assert_eq!(full.robots.n, 10);
    // The values block completes the first into a file that loads.
    let values = blocks[0].replace(
        "[robots]\nn = 10\npositions = \"random\"              # see Initial positions below\nw0 = 1.0                          # one value for every robot, a list of n, or a distribution\nh = [1.0, 0.2, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n",
        &blocks[1],
    );
    assert_ne!(values, blocks[0]);
    let s = Scenario::from_toml_str(&values, "README values", None)
        .unwrap()
        .prepare()
        .unwrap();
    assert_eq!(s.initial.health[1], 0.2);
    assert_eq!(s.initial.weights[7], 0.5);
    for line in blocks[2].lines().filter(|l| l.starts_with("positions")) {
        let v: toml::Table = line.parse().unwrap();
        let p: Positions = v["positions"].clone().try_into().unwrap();
        assert_ne!(format!("{p:?}"), "");
    }
    let densities = readme_blocks("## Densities");
    assert_eq!(densities.len(), 3);
    for d in densities {
        let t: toml::Table = d.parse().unwrap_or_else(|e| panic!("{e}\n{d}"));
        let _: trustcov::density::DensitySpec = t["density"].clone().try_into().unwrap();
    }
}
