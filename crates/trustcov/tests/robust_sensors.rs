//! The sensor models chosen by `[sensor]`: noise of sigma 0 is the quadratic
//! model bit for bit, the noise has the configured mean and variance, a
//! drifting robot's trust weight re-converges, the power model separates the
//! point and boundary laws, and the table is strict.

use trustcov::geometry::Vec2;
use trustcov::model::sensors::{standard_normal, Noisy, Power};
use trustcov::model::{Quadratic, SensorContext, SensorModel, TrustLaw};
use trustcov::simulation::scenario::{Scenario, ScenarioError};
use trustcov::simulation::{run, RunOutput};

mod common;
use common::{builtin_with, invalid};

fn run_to(mut s: Scenario, t_end: f64) -> RunOutput {
    s.integration.t_end = t_end;
    run(&s.prepare().unwrap(), &mut |_, _| {})
}

#[test]
fn noise_of_sigma_zero_is_the_quadratic_run_bit_for_bit() {
    for law in [TrustLaw::Point, TrustLaw::Boundary] {
        let mut plain = builtin_with("paper-a", "").unwrap();
        let mut noisy =
            builtin_with("paper-a", "[sensor]\nmodel = \"noisy\"\nsigma = 0.0\n").unwrap();
        plain.control.law = law;
        noisy.control.law = law;
        let a = run_to(plain, 5.0);
        let b = run_to(noisy, 5.0);
        assert_eq!(a.trajectory, b.trajectory);
        assert_eq!(a.metrics, b.metrics);
        assert_eq!(a.summary.metrics, b.summary.metrics);
        // and noise of sigma > 0 does change it
        let c = run_to(
            builtin_with("paper-a", "[sensor]\nmodel = \"noisy\"\nsigma = 0.01\n").unwrap(),
            5.0,
        );
        assert_ne!(a.summary.final_state, c.summary.final_state);
    }
}

#[test]
fn noisy_readings_have_the_configured_mean_and_variance() {
    let sigma = 0.3;
    let model = Noisy {
        base: Quadratic { alpha: 1.5 },
        sigma,
        seed: 17,
    };
    let n = 40_000usize;
    let mut sum = 0.0;
    let mut sum_sq = 0.0;
    for k in 0..n {
        let ctx = SensorContext {
            robot: k % 7,
            position: Vec2::new(1.0, 2.0),
            health: 0.5,
            time: 0.0,
            step: (k / 7) as u64,
        };
        let q = Vec2::new(0.001 * k as f64, 3.0 - 0.0003 * k as f64);
        let e = model.reading(&ctx, q) - model.base.reading(&ctx, q);
        sum += e;
        sum_sq += e * e;
    }
    let mean = sum / n as f64;
    let var = (sum_sq - n as f64 * mean * mean) / (n as f64 - 1.0);
    // standard errors of the mean and of the sample variance of a normal
    let se_mean = sigma / (n as f64).sqrt();
    let se_var = sigma * sigma * (2.0 / (n as f64 - 1.0)).sqrt();
    assert!(mean.abs() < 4.0 * se_mean, "mean {mean}, se {se_mean}");
    assert!(
        (var - sigma * sigma).abs() < 4.0 * se_var,
        "var {var}, expected {}, se {se_var}",
        sigma * sigma
    );
}

#[test]
fn noise_is_a_function_of_seed_robot_step_and_point_only() {
    let q = Vec2::new(0.25, 7.5);
    let z = standard_normal(3, 2, 11, q);
    assert_eq!(z, standard_normal(3, 2, 11, q));
    assert_ne!(z, standard_normal(4, 2, 11, q));
    assert_ne!(z, standard_normal(3, 1, 11, q));
    assert_ne!(z, standard_normal(3, 2, 12, q));
    assert_ne!(z, standard_normal(3, 2, 11, Vec2::new(0.25, 7.5000001)));
}

#[test]
fn after_a_health_step_the_drifting_robot_reconverges() {
    let drift =
        "[sensor]\nmodel = \"drift\"\n[[sensor.drift]]\nrobot = 0\nstep = { t = 30.0, h = 0.4 }\n";
    for law in [TrustLaw::Point, TrustLaw::Boundary] {
        let mut s = builtin_with("paper-a", drift).unwrap();
        s.control.law = law;
        // just after the step the spread of w - h is the health change (0.6)
        // plus what was left of the initial disagreement
        let early = run_to(s.clone(), 30.5);
        assert_eq!(early.summary.final_state.h[0], 0.4);
        let jump = early.summary.metrics.w_minus_h_spread_final;
        assert!(jump > 0.5, "{law}: spread just after the step {jump}");
        // by t_end the weights have tracked the new health: the drifting
        // robot's w - h is back at the others' value
        let late = run_to(s, 100.0);
        let f = &late.summary.final_state;
        let others: Vec<f64> = f.w_minus_h[1..].to_vec();
        let mean = others.iter().sum::<f64>() / others.len() as f64;
        assert!(
            (f.w_minus_h[0] - mean).abs() < 5e-3,
            "{law}: robot 0 at {} vs {mean}",
            f.w_minus_h[0]
        );
        assert!(late.summary.metrics.w_minus_h_spread_final < 5e-3);
    }
}

#[test]
fn a_creeping_health_follows_its_schedule() {
    let creep = "[sensor]\nmodel = \"drift\"\n[[sensor.drift]]\nrobot = 2\ncreep = { rate = -0.02, from = 1.0, min = 0.5 }\n";
    let out = run_to(builtin_with("paper-a", creep).unwrap(), 11.0);
    let h = out.summary.final_state.h[2];
    assert!((h - (1.0 - 0.02 * 10.0)).abs() < 1e-9, "{h}");
    let out = run_to(builtin_with("paper-a", creep).unwrap(), 40.0);
    assert_eq!(out.summary.final_state.h[2], 0.5);
}

#[test]
fn the_power_model_makes_the_reading_difference_vary_along_an_edge() {
    // two robots on a power-diagram edge: |q - p_i|^2 - w_i = |q - p_j|^2 - w_j
    let (pi, pj) = (Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0));
    let ctx = |p: Vec2, robot| SensorContext {
        robot,
        position: p,
        health: 1.0,
        time: 0.0,
        step: 0,
    };
    let diff = |m: &dyn SensorModel, y: f64| {
        let q = Vec2::new(1.0, y); // equal weights: the bisector x = 1
        m.reading(&ctx(pi, 0), q) - m.reading(&ctx(pj, 1), q)
    };
    let quad = Quadratic { alpha: 1.0 };
    assert_eq!(diff(&quad, 0.0), diff(&quad, 3.0));
    // with different health, eq. 7's difference is still constant; the power
    // model's is not once the distances differ
    let (pi, pj) = (Vec2::new(0.0, 0.0), Vec2::new(3.0, 0.0));
    let power = Power {
        alpha: 1.0,
        exponent: 3.0,
    };
    // on x = 1 (a power-diagram edge for w_i - w_j = 1 - 4 = -3)
    let d = |y: f64| {
        let q = Vec2::new(1.0, y);
        power.reading(&ctx(pi, 0), q) - power.reading(&ctx(pj, 1), q)
    };
    // closed form: -( (1 + y^2)^1.5 - (4 + y^2)^1.5 )
    for y in [0.0, 1.0, 2.5] {
        let expect = -((1.0f64 + y * y).powf(1.5) - (4.0f64 + y * y).powf(1.5));
        assert!((d(y) - expect).abs() < 1e-12);
    }
    assert!((d(0.0) - d(2.5)).abs() > 1.0);
}

#[test]
fn power_model_point_and_boundary_laws_end_differently() {
    let power = "[sensor]\nmodel = \"power\"\nexponent = 3.0\n";
    let mut point = builtin_with("paper-a", power).unwrap();
    point.control.law = TrustLaw::Point;
    let mut boundary = point.clone();
    boundary.control.law = TrustLaw::Boundary;
    let a = run_to(point, 30.0).summary.final_state;
    let b = run_to(boundary, 30.0).summary.final_state;
    let gap = a
        .w_minus_h
        .iter()
        .zip(&b.w_minus_h)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(gap > 1e-3, "point and boundary agree to {gap}");
}

#[test]
fn the_sensor_table_is_strict() {
    let e = builtin_with("paper-a", "[sensor]\nmodel = \"noisy\"\nsigmaa = 0.1\n").unwrap_err();
    assert!(matches!(e, ScenarioError::Parse { .. }));
    assert!(e.to_string().contains("sigmaa"), "{e}");
    let base_lines = Scenario::builtin_toml("paper-a").unwrap().lines().count();
    let (field, line, _) = invalid("paper-a", "[sensor]\nmodel = \"noisy\"\nsigma = -0.1\n");
    assert_eq!(field, "sensor.sigma");
    assert_eq!(line, Some(base_lines + 4));
    let (field, _, _) = invalid("paper-a", "[sensor]\nmodel = \"noisy\"\n");
    assert_eq!(field, "sensor.model");
    let (field, _, _) = invalid(
        "paper-a",
        "[sensor]\nmodel = \"quadratic\"\nexponent = 3.0\n",
    );
    assert_eq!(field, "sensor.exponent");
    // control.alpha = 1.0 is written in paper-a: a different sensor.alpha is refused
    let (field, _, _) = invalid("paper-a", "[sensor]\nalpha = 2.0\n");
    assert_eq!(field, "sensor.alpha");
    assert!(builtin_with("paper-a", "[sensor]\nalpha = 1.0\n").is_ok());
    let (field, line, _) = invalid(
        "paper-a",
        "[sensor]\nmodel = \"drift\"\n[[sensor.drift]]\nrobot = 10\nstep = { t = 1.0, h = 0.1 }\n",
    );
    assert_eq!(field, "sensor.drift[0].robot");
    assert_eq!(line, Some(base_lines + 5));
}

fn noisy_model() -> Noisy {
    Noisy {
        base: Quadratic { alpha: 1.5 },
        sigma: 0.3,
        seed: 17,
    }
}

fn ctx_at(robot: usize, step: u64) -> SensorContext {
    SensorContext {
        robot,
        position: Vec2::new(1.0, 2.0),
        health: 0.5,
        time: 0.25,
        step,
    }
}

/// Through `Noisy::reading`: the same robot at the same place looking at the
/// same point gets a fresh draw in every step (one measurement per step, not
/// one for the whole run), and the same draw when asked again in a step.
#[test]
fn noisy_reading_changes_from_step_to_step_for_the_same_robot_and_point() {
    let m = noisy_model();
    let q = Vec2::new(0.75, 3.5);
    let noise: Vec<f64> = (0..40)
        .map(|step| {
            let c = ctx_at(3, step);
            m.reading(&c, q) - m.base.reading(&c, q)
        })
        .collect();
    for (a, x) in noise.iter().enumerate() {
        for (b, y) in noise.iter().enumerate().skip(a + 1) {
            assert_ne!(x, y, "steps {a} and {b} share their noise");
        }
    }
    let c = ctx_at(3, 7);
    assert_eq!(m.reading(&c, q), m.reading(&c, q));
    // the boundary law's integrals too
    let (a, b) = (Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0));
    assert_ne!(
        m.edge_integral(&ctx_at(3, 1), a, b),
        m.edge_integral(&ctx_at(3, 2), a, b)
    );
}

/// The readings of a grid of (robot, step, point), asked in order, in
/// reverse order of a fresh model and shuffled twice over, are the same
/// numbers: the draw is a function of (robot, step, point), not of how many
/// readings came before. And it does depend on each of the three.
#[test]
fn noisy_reading_depends_on_robot_step_and_point_not_on_call_order() {
    let points = [
        Vec2::new(0.5, 0.5),
        Vec2::new(0.5, 0.500_000_000_1),
        Vec2::new(9.0, 1.0),
    ];
    let mut keys = Vec::new();
    for robot in 0..4 {
        for step in 0..5u64 {
            for (k, _) in points.iter().enumerate() {
                keys.push((robot, step, k));
            }
        }
    }
    let read = |m: &Noisy, &(robot, step, k): &(usize, u64, usize)| {
        m.reading(&ctx_at(robot, step), points[k])
    };
    let first = noisy_model();
    let forward: Vec<f64> = keys.iter().map(|key| read(&first, key)).collect();
    let fresh = noisy_model();
    let mut backward: Vec<f64> = keys.iter().rev().map(|key| read(&fresh, key)).collect();
    backward.reverse();
    assert_eq!(forward, backward);
    // a fixed shuffle (a stride coprime with the length), asked twice of
    // the first model
    let len = keys.len();
    for _ in 0..2 {
        for j in 0..len {
            let at = (j * 37 + 11) % len;
            assert_eq!(read(&first, &keys[at]), forward[at], "{:?}", keys[at]);
        }
    }
    // all 60 draws differ: none of robot, step and point is ignored
    let mut sorted = forward.clone();
    sorted.sort_by(f64::total_cmp);
    sorted.dedup();
    assert_eq!(sorted.len(), len);
}

/// A swarm of 120 robots (the per-robot work runs on rayon) with the noisy
/// sensor: the same bytes on pools of 1 and 2 threads.
#[test]
fn noisy_runs_give_the_same_bytes_on_one_and_two_threads() {
    let bytes = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let n = 120;
            let h: Vec<String> = (0..n).map(|i| format!("{}", (i % 5) as f64 / 5.0)).collect();
            let s = common::box_scenario(
                "noisy-threads",
                5,
                [0.0, 0.0, 40.0, 40.0],
                &format!("n = {n}\nw0 = 1.0\nh = [{}]", h.join(", ")),
                "[integration]\ndt = 0.02\nt_end = 0.3\nrecord_interval = 0.1\n[sensor]\nmodel = \"noisy\"\nsigma = 0.05\n",
            );
            let out = run(&s.prepare().unwrap(), &mut |_, _| {});
            let mut csv = csv::Writer::from_writer(Vec::new());
            for r in &out.trajectory {
                csv.serialize(r).unwrap();
            }
            (
                serde_json::to_string(&out.summary).unwrap(),
                csv.into_inner().unwrap(),
            )
        })
    };
    let one = bytes(1);
    let two = bytes(2);
    assert!(
        one.0 == two.0,
        "summary.json differs between 1 and 2 threads"
    );
    assert!(
        one.1 == two.1,
        "trajectory.csv differs between 1 and 2 threads"
    );
    assert!(!one.0.contains("NaN"));
}

/// The recorded health of a robot whose health steps from 1 to 0.25 at
/// `t_switch`, at every step of a run with `dt`: `(t, h)` of robot 0.
fn drift_health(dt: f64, t_switch: f64, t_end: f64) -> Vec<(f64, f64)> {
    let s = common::box_scenario(
        "drift-step",
        3,
        [0.0, 0.0, 10.0, 10.0],
        "n = 4\nw0 = 1.0\nh = 1.0",
        &format!(
            "[integration]\ndt = {dt:?}\nt_end = {t_end:?}\nrecord_interval = {dt:?}\n[sensor]\nmodel = \"drift\"\n[[sensor.drift]]\nrobot = 0\nstep = {{ t = {t_switch:?}, h = 0.25 }}\n"
        ),
    );
    run(&s.prepare().unwrap(), &mut |_, _| {})
        .trajectory
        .iter()
        .filter(|r| r.robot == 0)
        .map(|r| (r.t, r.h))
        .collect()
}

/// The health of a step schedule in a run: the old value one dt before the
/// switch time, the new one exactly at it (the recorded time equal to
/// `t_switch`) and one dt after. With dt = 0.125 the times are exact; with
/// dt = 0.3 the step's time `3 * 0.3` is 0.8999999999999999 in floating
/// point, which the records write as 0.9, so the switch must happen there.
#[test]
fn a_health_step_takes_effect_exactly_at_its_time() {
    for (dt, t_switch, k) in [
        (0.125, 1.0, 8usize),
        (0.3, 0.9, 3),
        (0.1, 3.0, 30),
        (0.3, 2.7, 9),
    ] {
        let rows = drift_health(dt, t_switch, t_switch + 1.0);
        assert_eq!(rows[k].0, t_switch, "dt {dt}: row {k} is not at the switch");
        assert_eq!(rows[k - 1].1, 1.0, "dt {dt}: h one dt before the switch");
        assert_eq!(rows[k].1, 0.25, "dt {dt}: h at the switch time {t_switch}");
        assert_eq!(rows[k + 1].1, 0.25, "dt {dt}: h one dt after the switch");
        assert!(rows[..k].iter().all(|r| r.1 == 1.0), "dt {dt}");
        assert!(rows[k..].iter().all(|r| r.1 == 0.25), "dt {dt}");
    }
}
