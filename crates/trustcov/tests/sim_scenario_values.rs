//! Per-robot values in scenario files: one for all, one per robot, seeded
//! distributions on their own streams, `[[robots.set]]` overrides (0-based),
//! `[swarm]`/`[faults]` kept raw, and files read once.

use trustcov::simulation::scenario::Values;
use trustcov::simulation::{Overrides, Scenario};

mod common;
use common::refusal;

/// A scenario with `robots` as the body of `[robots]` (after `n`).
fn with_robots(n: usize, robots: &str) -> String {
    format!(
        "name = \"v\"\nseed = 11\n[environment]\nbox = [0.0, 0.0, 10.0, 10.0]\n[robots]\nn = {n}\n{robots}\n[integration]\ndt = 0.01\nt_end = 0.05\n"
    )
}

fn setup(text: &str) -> trustcov::simulation::Setup {
    Scenario::from_toml_str(text, "test.toml", None)
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
        .prepare()
        .unwrap()
}

#[test]
fn one_value_is_broadcast_to_every_robot() {
    let s = setup(&with_robots(7, "w0 = 1.5\nh = 2"));
    assert_eq!(s.initial.weights, vec![1.5; 7]);
    assert_eq!(s.initial.health, vec![2.0; 7]);
    // The same as writing the list out.
    let l = setup(&with_robots(
        7,
        "w0 = [1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5]\nh = [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0]",
    ));
    assert_eq!(s.initial.positions, l.initial.positions);
    assert_eq!(s.initial.weights, l.initial.weights);
    // It serializes back as one value.
    let sc = Scenario::from_toml_str(&with_robots(7, "w0 = 1.5\nh = 2"), "t", None).unwrap();
    assert_eq!(sc.robots.w0, Values::All(1.5));
    let back = Scenario::from_toml_str(&sc.to_toml(), "back", None).unwrap();
    assert_eq!(sc, back);
}

#[test]
fn overrides_are_zero_based_and_applied_in_order() {
    let text = with_robots(
        10,
        "w0 = 1.0\nh = 1.0\n[[robots.set]]\nrobot = 1\nh = 0.2\n[[robots.set]]\nrobots = [3, 7]\nw0 = 0.5\n[[robots.set]]\nrobots = { first = 7, last = 9 }\nw0 = 0.25\nh = 0.75",
    );
    let s = setup(&text);
    let mut h = vec![1.0; 10];
    h[1] = 0.2;
    h[7..=9].fill(0.75);
    let mut w = vec![1.0; 10];
    w[3] = 0.5;
    w[7..=9].fill(0.25); // the later entry wins for robot 7
    assert_eq!(s.initial.health, h);
    assert_eq!(s.initial.weights, w);
    // paper-a written with an override is paper-a.
    let a = Scenario::builtin("paper-a").unwrap().prepare().unwrap();
    let mut short = Scenario::builtin("paper-a").unwrap().to_toml();
    short = short.replace(
        "h = [1.0, 0.2, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]",
        "h = 1.0\n\n[[robots.set]]\nrobot = 1\nh = 0.2",
    );
    assert!(short.contains("robot = 1"), "{short}");
    let b = Scenario::from_toml_str(&short, "short", None)
        .unwrap()
        .prepare()
        .unwrap();
    assert_eq!(a.initial.health, b.initial.health);
    assert_eq!(a.initial.positions, b.initial.positions);
}

#[test]
fn overrides_out_of_range_or_malformed_name_the_entry_and_line() {
    // robot = 10 with n = 10: robots are 0..=9. `[[robots.set]]` is line 9.
    let base = with_robots(10, "w0 = 1.0\nh = 1.0\n[[robots.set]]");
    // (the entries written after `[[robots.set]]`, what the message must name)
    let cases: [(&str, &[&str]); 7] = [
        (
            "robot = 10\nh = 0.2",
            &["robots.set[0].robot", "line 10", "0 to 9"],
        ),
        (
            "robots = [2, 12]\nh = 0.2",
            &["robots.set[0].robots", "line 10"],
        ),
        (
            "robots = { first = 5, last = 1000000000000 }\nh = 0.2",
            &["robots.set[0].robots", "line 10"],
        ),
        ("robot = 2", &["robots.set[0]", "sets nothing"]),
        ("h = 0.5", &["robots.set[0].robot", "missing"]),
        (
            "robot = 1\nh = 0.5\n[[robots.set]]\nrobot = 2\nh = inf",
            &["robots.set[1].h", "line 14"],
        ),
        ("robot = 1\nhealth = 0.5", &["health", "line 11"]),
    ];
    for (entries, names) in cases {
        let e = refusal(&base.replace("[[robots.set]]", &format!("[[robots.set]]\n{entries}")));
        for name in names {
            assert!(e.contains(name), "{entries}: {e} (should name {name})");
        }
    }
}

fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, var.sqrt())
}

#[test]
fn uniform_values_are_seeded_in_range_and_uniform() {
    let n = 20_000;
    let text = with_robots(n, "w0 = 1.0\nh = { uniform = [0.2, 1.0] }");
    let a = setup(&text).initial.health;
    let b = setup(&text).initial.health;
    assert_eq!(a, b, "same seed, same values");
    let c = setup(&text.replace("seed = 11", "seed = 12"))
        .initial
        .health;
    assert_ne!(a, c);
    assert!(a.iter().all(|&x| (0.2..=1.0).contains(&x)));
    // Mean 0.6, sd 0.8 / sqrt(12) = 0.2309; 5 standard errors.
    let (m, sd) = mean_sd(&a);
    let se = 0.8 / 12f64.sqrt() / (n as f64).sqrt();
    assert!((m - 0.6).abs() < 5.0 * se, "mean {m}");
    assert!((sd - 0.8 / 12f64.sqrt()).abs() < 0.01, "sd {sd}");
    // A tenth of the values in each tenth of the range (binomial, 5 sd).
    for k in 0..10 {
        let lo = 0.2 + 0.08 * k as f64;
        let count = a.iter().filter(|&&x| x >= lo && x < lo + 0.08).count() as f64;
        let expect = n as f64 / 10.0;
        assert!(
            (count - expect).abs() < 5.0 * (expect * 0.9).sqrt(),
            "bin {k}: {count}"
        );
    }
}

#[test]
fn normal_values_have_their_mean_and_sd_and_are_clamped() {
    let n = 20_000;
    let text = with_robots(n, "w0 = { normal = { mean = 2.0, sd = 0.5 } }\nh = 1.0");
    let w = setup(&text).initial.weights;
    let (m, sd) = mean_sd(&w);
    assert!((m - 2.0).abs() < 5.0 * 0.5 / (n as f64).sqrt(), "mean {m}");
    assert!((sd - 0.5).abs() < 0.02, "sd {sd}");
    // Within one sd: 68.27 %.
    let within = w.iter().filter(|&&x| (x - 2.0).abs() < 0.5).count() as f64 / n as f64;
    assert!((within - 0.6827).abs() < 0.02, "{within}");
    let clamped = setup(&with_robots(
        n,
        "w0 = { normal = { mean = 2.0, sd = 0.5, min = 1.8, max = 2.1 } }\nh = 1.0",
    ))
    .initial
    .weights;
    assert!(clamped.iter().all(|&x| (1.8..=2.1).contains(&x)));
    // Clamping moves values, never reorders the draws.
    for (x, c) in w.iter().zip(&clamped) {
        assert_eq!(*c, x.clamp(1.8, 2.1));
    }
    for bad in [
        "{ normal = { mean = 2.0, sd = -1.0 } }",
        "{ normal = { mean = 2.0, sd = 1.0, min = 3.0, max = 1.0 } }",
        "{ uniform = [1.0, 0.5] }",
    ] {
        let e = refusal(&with_robots(3, &format!("w0 = {bad}\nh = 1.0")));
        assert!(
            e.contains("robots.w0") && e.contains("line 7"),
            "{bad}: {e}"
        );
    }
    for bad in [
        "{ uniform = [0.1, 0.5, 0.9] }",
        "{ poisson = 3 }",
        "{ normal = { mean = 1.0 } }",
    ] {
        let e = refusal(&with_robots(3, &format!("w0 = {bad}\nh = 1.0")));
        assert!(e.contains("line 7"), "{bad}: {e}");
    }
}

#[test]
fn each_field_draws_from_its_own_stream() {
    let n = 50;
    let both = setup(&with_robots(
        n,
        "w0 = { uniform = [0.0, 1.0] }\nh = { uniform = [0.0, 1.0] }",
    ));
    let h_only = setup(&with_robots(n, "w0 = 1.0\nh = { uniform = [0.0, 1.0] }"));
    let w_only = setup(&with_robots(n, "w0 = { uniform = [0.0, 1.0] }\nh = 1.0"));
    let none = setup(&with_robots(n, "w0 = 1.0\nh = 1.0"));
    // Drawing w0 does not change h, drawing anything does not move robots.
    assert_eq!(both.initial.health, h_only.initial.health);
    assert_eq!(both.initial.weights, w_only.initial.weights);
    assert_eq!(both.initial.positions, none.initial.positions);
    // The same distribution on two fields gives different values.
    assert_ne!(both.initial.weights, both.initial.health);
    // Uncorrelated: |r| below 5 / sqrt(n) on a bigger sample.
    let big = setup(&with_robots(
        5000,
        "w0 = { uniform = [0.0, 1.0] }\nh = { uniform = [0.0, 1.0] }",
    ));
    let (w, h) = (&big.initial.weights, &big.initial.health);
    let (mw, sw) = mean_sd(w);
    let (mh, sh) = mean_sd(h);
    let r = w
        .iter()
        .zip(h)
        .map(|(a, b)| (a - mw) * (b - mh))
        .sum::<f64>()
        / ((w.len() - 1) as f64 * sw * sh);
    assert!(r.abs() < 5.0 / (5000f64).sqrt(), "r = {r}");
}

#[test]
fn drawn_values_round_trip_through_to_toml() {
    let text = with_robots(
        20,
        "w0 = { normal = { mean = 1.0, sd = 0.1, min = 0.5 } }\nh = { uniform = [0.2, 1.0] }\n[[robots.set]]\nrobot = 0\nh = 0.1",
    );
    let s = Scenario::from_toml_str(&text, "t", None).unwrap();
    let back = Scenario::from_toml_str(&s.to_toml(), "back", None).unwrap();
    assert_eq!(s, back);
    let (a, b) = (s.prepare().unwrap(), back.prepare().unwrap());
    assert_eq!(a.initial.weights, b.initial.weights);
    assert_eq!(a.initial.health, b.initial.health);
    assert_eq!(a.initial.health[0], 0.1);
}

#[test]
fn swarm_and_faults_tables_are_kept_as_written() {
    let text = with_robots(3, "w0 = 1.0\nh = 1.0")
        + "[swarm]\nradius = 2.5\nmode = \"local\"\n[faults]\nlist = [{ robot = 1, at = 3.0 }]\n";
    let s = Scenario::from_toml_str(&text, "t", None).unwrap();
    let swarm = s.swarm.as_ref().unwrap();
    assert_eq!(swarm["radius"].as_float(), Some(2.5));
    assert_eq!(swarm["mode"].as_str(), Some("local"));
    assert!(s.faults.as_ref().unwrap()["list"].is_array());
    let back = Scenario::from_toml_str(&s.to_toml(), "back", None).unwrap();
    assert_eq!(s, back);
    // Other unknown tables are still errors.
    let e = refusal(&(with_robots(3, "w0 = 1.0\nh = 1.0") + "[sensors]\nnoise = 1.0\n"));
    assert!(e.contains("sensors"), "{e}");
    // Without them, nothing is written.
    let plain = Scenario::from_toml_str(&with_robots(3, "w0 = 1.0\nh = 1.0"), "t", None).unwrap();
    assert!(!plain.to_toml().contains("swarm"));
}

#[test]
fn a_raster_density_is_read_once() {
    // Load, then delete the file: validation by overrides, prepare and every
    // law of compare still work, so none of them reads it again.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("map.csv"), "1, 2\n3, 4\n").unwrap();
    let scenario = dir.path().join("s.toml");
    std::fs::write(
        &scenario,
        with_robots(4, "w0 = 1.0\nh = 1.0") + "[density]\nkind = \"raster\"\npath = \"map.csv\"\n",
    )
    .unwrap();
    let mut s = Scenario::from_file(&scenario).unwrap();
    std::fs::remove_file(dir.path().join("map.csv")).unwrap();
    s.apply_overrides(&Overrides {
        t_end: Some(0.02),
        seed: Some(3),
        ..Default::default()
    })
    .unwrap();
    s.validate().unwrap();
    let setup = s.prepare().unwrap();
    // The top-left pixel (value 1) over [0, 5] x [5, 10].
    let phi = &setup.simulator.density;
    assert_eq!(phi.value(trustcov::Vec2::new(1.0, 9.0)), 1.0);
    assert_eq!(phi.value(trustcov::Vec2::new(9.0, 1.0)), 4.0);
    let laws = trustcov::simulation::COMPARE_LAWS;
    trustcov::simulation::compare(&s, &laws, &mut |_, _, _| {}).unwrap();
    // A scenario whose density changed builds it anew (and finds the file gone).
    let mut changed = s.clone();
    if let trustcov::density::DensitySpec::Raster { scale, .. } = &mut changed.density {
        *scale = 2.0;
    }
    let e = changed.prepare().unwrap_err().to_string();
    assert!(e.contains("map.csv"), "{e}");
}
