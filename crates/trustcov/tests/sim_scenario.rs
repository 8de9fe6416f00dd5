//! The scenario format: built-ins, round trip, random placement, and
//! validation errors that name the field and the line.

use trustcov::simulation::scenario::random_positions;
use trustcov::simulation::scenario::Values;
use trustcov::simulation::{Overrides, Positions, Scenario, ScenarioError};
use trustcov::{ConvexPolygon, Vec2};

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

fn err(text: &str) -> String {
    match Scenario::from_toml_str(text, "test.toml", None) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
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
    let tri = ConvexPolygon::new(vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(5.0, 0.0),
        Vec2::new(0.0, 5.0),
    ])
    .unwrap();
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
    let e = err(&text);
    assert!(e.contains("k_q") && e.contains("line 11"), "{e}");
    let e = err(&GOOD.replace("seed = 7", "seed = 7\ncolour = \"red\""));
    assert!(e.contains("colour") && e.contains("line 3"), "{e}");
}

#[test]
fn syntax_errors_have_a_line() {
    let e = err(&GOOD.replace("n = 3", "n = = 3"));
    assert!(e.contains("line 6"), "{e}");
    let e = err(&GOOD.replace("law = \"boundary\"", "law = \"best\""));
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
    for (from, to, field, line) in cases {
        let e = err(&GOOD.replace(from, to));
        assert!(e.contains(field) && e.contains(line), "{to}: {e}");
    }
}

#[test]
fn polygons_must_be_convex_and_counter_clockwise() {
    let text = GOOD.replace(
        "box = [0.0, 0.0, 4.0, 2.0]",
        "polygon = [[0.0, 0.0], [0.0, 2.0], [4.0, 2.0], [4.0, 0.0]]",
    );
    let e = err(&text);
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
