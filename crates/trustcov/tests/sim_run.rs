//! The run loop: when states are recorded, the shortened last step, stopping
//! at convergence, the bookkeeping of the metrics rows (they hold the costs of
//! the recorded states), and the costs H, W, S against closed forms on a
//! configuration worked out by hand.

use trustcov::geometry::{power_diagram, Site};
use trustcov::simulation::{run, RunOutput, Scenario, Setup};
use trustcov::Vec2;

mod common;

fn scenario(extra: &str) -> Scenario {
    common::box_scenario(
        "loop",
        4,
        [0.0, 0.0, 8.0, 6.0],
        "n = 5\nw0 = [1.0, 1.0, 1.0, 1.0, 1.0]\nh = [1.0, 0.4, 1.0, 0.7, 1.0]",
        &format!("[integration]\ndt = 0.01\n{extra}"),
    )
}

/// The loop scenario with `extra` integration keys, prepared and run.
fn run_loop(extra: &str) -> (Setup, RunOutput) {
    let setup = scenario(extra).prepare().unwrap();
    let out = run(&setup, &mut |_, _| {});
    (setup, out)
}

#[test]
fn records_at_zero_every_interval_and_at_the_shortened_end() {
    let (setup, out) = run_loop("t_end = 1.005\nrecord_interval = 0.25");
    assert_eq!(setup.steps, 101);
    let times: Vec<f64> = out.metrics.iter().map(|m| m.t).collect();
    let want = [0.0, 0.25, 0.5, 0.75, 1.0, 1.005];
    assert_eq!(times.len(), want.len(), "{times:?}");
    for (t, w) in times.iter().zip(want) {
        assert!((t - w).abs() < 1e-12, "{times:?}");
    }
    assert_eq!(out.summary.final_state.t, 1.005);
    assert_eq!(out.summary.steps, 101);
    assert_eq!(out.trajectory.len(), 5 * want.len());
}

/// Bookkeeping only: the metrics rows hold the costs of the states recorded in
/// the trajectory at the same times (recomputed with the same
/// `power_diagram` and `moments`, so this does not check the costs
/// themselves; `costs_of_two_robots_have_the_closed_forms` does).
#[test]
fn metrics_rows_are_the_costs_of_the_recorded_states() {
    let (setup, out) = run_loop("t_end = 0.5\nrecord_interval = 0.1");
    let density = setup.simulator.density.clone();
    let env = &setup.environment;
    for m in &out.metrics {
        let rows: Vec<_> = out.trajectory.iter().filter(|r| r.t == m.t).collect();
        let p: Vec<Vec2> = rows.iter().map(|r| Vec2::new(r.x, r.y)).collect();
        let sites: Vec<Site> = rows
            .iter()
            .map(|r| Site::new(Vec2::new(r.x, r.y), r.w))
            .collect();
        let d = power_diagram(&sites, env);
        let mut w_cost = 0.0;
        let mut s_cost = 0.0;
        for (k, cell) in d.cells().enumerate() {
            let mo = density.moments(cell.vertices, p[k]);
            w_cost += 0.5 * (mo.second - rows[k].w * mo.mass);
            s_cost += 0.5 * (mo.second - rows[k].h * mo.mass);
            assert!((mo.mass - rows[k].mass).abs() < 1e-12);
        }
        // Voronoi (equal weights) for H.
        let v = power_diagram(
            &p.iter().map(|&q| Site::new(q, 0.0)).collect::<Vec<_>>(),
            env,
        );
        let h_cost: f64 = v
            .cells()
            .zip(&p)
            .map(|(c, &q)| 0.5 * density.moments(c.vertices, q).second)
            .sum();
        assert!((m.cost_W - w_cost).abs() < 1e-9, "{} vs {w_cost}", m.cost_W);
        assert!((m.sensing_cost - s_cost).abs() < 1e-9);
        assert!((m.cost_H - h_cost).abs() < 1e-9);
        let x: Vec<f64> = rows.iter().map(|r| r.w - r.h).collect();
        let spread =
            x.iter().copied().fold(f64::MIN, f64::max) - x.iter().copied().fold(f64::MAX, f64::min);
        assert!((m.w_minus_h_spread - spread).abs() < 1e-15);
    }
}

#[test]
fn stop_at_convergence_stops_early() {
    let (_, out) = run_loop("t_end = 200.0\ntolerance = 1e-2\nstop_at_convergence = true");
    let m = &out.summary.metrics;
    assert!(m.converged);
    assert!(out.summary.steps < 20_000, "{}", out.summary.steps);
    assert!(m.w_minus_h_spread_final <= 1e-2 && m.max_centroid_distance_final <= 1e-2);
    let last = out.metrics.last().unwrap();
    assert_eq!(last.step, out.summary.steps);
    assert_eq!(last.t, out.summary.final_state.t);
}

/// `int_{[x0,x1] x [y0,y1]} |q - p|^2 dq` in closed form.
fn rect_second_moment(x0: f64, x1: f64, y0: f64, y1: f64, p: (f64, f64)) -> f64 {
    let cube = |a: f64, b: f64, c: f64| ((b - c).powi(3) - (a - c).powi(3)) / 3.0;
    (y1 - y0) * cube(x0, x1, p.0) + (x1 - x0) * cube(y0, y1, p.1)
}

#[test]
fn costs_of_two_robots_have_the_closed_forms() {
    // Q = [0, 4] x [0, 2], phi = 1.5, robots at (1, 0.5) and (3, 0.5). The
    // Voronoi cells split at x = 2; the power cells at the power bisector
    // x = 2 + (w_0 - w_1) / (2 * 2) = 2.15.
    let text = r#"name = "two"
seed = 1
[environment]
box = [0.0, 0.0, 4.0, 2.0]
[density]
kind = "uniform"
value = 1.5
[robots]
n = 2
positions = [[1.0, 0.5], [3.0, 0.5]]
w0 = [1.0, 0.4]
h = [0.7, 0.9]
[integration]
dt = 0.01
t_end = 0.01
record_interval = 0.01
"#;
    let setup = Scenario::from_toml_str(text, "two", None)
        .unwrap()
        .prepare()
        .unwrap();
    let out = run(&setup, &mut |_, _| {});
    let m0 = &out.metrics[0];
    assert_eq!(m0.t, 0.0);
    let rho = 1.5;
    let (p0, p1) = ((1.0, 0.5), (3.0, 0.5));
    let (w, h) = ([1.0, 0.4], [0.7, 0.9]);
    let b = 2.0 + (w[0] - w[1]) / 4.0;
    let h_cost = 0.5
        * rho
        * (rect_second_moment(0.0, 2.0, 0.0, 2.0, p0) + rect_second_moment(2.0, 4.0, 0.0, 2.0, p1));
    let second = [
        rho * rect_second_moment(0.0, b, 0.0, 2.0, p0),
        rho * rect_second_moment(b, 4.0, 0.0, 2.0, p1),
    ];
    let mass = [rho * b * 2.0, rho * (4.0 - b) * 2.0];
    let w_cost: f64 = (0..2).map(|i| 0.5 * (second[i] - w[i] * mass[i])).sum();
    let s_cost: f64 = (0..2).map(|i| 0.5 * (second[i] - h[i] * mass[i])).sum();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    assert!(close(m0.cost_H, h_cost), "H {} vs {h_cost}", m0.cost_H);
    assert!(close(m0.cost_W, w_cost), "W {} vs {w_cost}", m0.cost_W);
    assert!(
        close(m0.sensing_cost, s_cost),
        "S {} vs {s_cost}",
        m0.sensing_cost
    );
    // The masses recorded per robot, and the spread of w - h.
    let rows: Vec<_> = out.trajectory.iter().filter(|r| r.t == 0.0).collect();
    for (i, r) in rows.iter().enumerate() {
        assert!(
            close(r.mass, mass[i]),
            "mass {i}: {} vs {}",
            r.mass,
            mass[i]
        );
    }
    assert!(close(m0.w_minus_h_spread, (0.3f64 - -0.5f64).abs()));
    // The centroid distance: C_0 = (b / 2, 1), C_1 = ((b + 4) / 2, 1).
    let d0 = ((b / 2.0 - 1.0).powi(2) + 0.25).sqrt();
    let d1 = (((b + 4.0) / 2.0 - 3.0).powi(2) + 0.25).sqrt();
    assert!(close(m0.max_centroid_distance, d0.max(d1)));
}
