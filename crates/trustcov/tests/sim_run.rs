//! The run loop: when states are recorded, the shortened last step, stopping
//! at convergence, and the metrics rows against independent recomputation.

use trustcov::geometry::{power_diagram, Site};
use trustcov::simulation::{run, Scenario};
use trustcov::Vec2;

fn scenario(extra: &str) -> Scenario {
    let text = format!(
        r#"name = "loop"
seed = 4
[environment]
box = [0.0, 0.0, 8.0, 6.0]
[robots]
n = 5
w0 = [1.0, 1.0, 1.0, 1.0, 1.0]
h = [1.0, 0.4, 1.0, 0.7, 1.0]
[integration]
dt = 0.01
{extra}
"#
    );
    Scenario::from_toml_str(&text, "loop", None).unwrap()
}

#[test]
fn records_at_zero_every_interval_and_at_the_shortened_end() {
    let setup = scenario("t_end = 1.005\nrecord_interval = 0.25")
        .prepare()
        .unwrap();
    assert_eq!(setup.steps, 101);
    let out = run(&setup, &mut |_, _| {});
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

#[test]
fn metrics_rows_match_a_recomputation_from_the_trajectory() {
    let setup = scenario("t_end = 0.5\nrecord_interval = 0.1")
        .prepare()
        .unwrap();
    let out = run(&setup, &mut |_, _| {});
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
        for (k, cell) in d.cells.iter().enumerate() {
            let mo = density.moments(&cell.vertices, p[k]);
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
            .cells
            .iter()
            .zip(&p)
            .map(|(c, &q)| 0.5 * density.moments(&c.vertices, q).second)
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
    let setup = scenario("t_end = 200.0\ntolerance = 1e-2\nstop_at_convergence = true")
        .prepare()
        .unwrap();
    let out = run(&setup, &mut |_, _| {});
    let m = &out.summary.metrics;
    assert!(m.converged);
    assert!(out.summary.steps < 20_000, "{}", out.summary.steps);
    assert!(m.w_minus_h_spread_final <= 1e-2 && m.max_centroid_distance_final <= 1e-2);
    let last = out.metrics.last().unwrap();
    assert_eq!(last.step, out.summary.steps);
    assert_eq!(last.t, out.summary.final_state.t);
}
