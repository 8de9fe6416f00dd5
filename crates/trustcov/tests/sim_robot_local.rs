//! The controller is decentralized: a robot's update computed from only its
//! own cell (built from its neighbors' positions and weights) and its
//! neighbors' readings equals the one inside the full-diagram step. This is a
//! locality (plumbing) check: both sides call the same `robot_update`, so it
//! does not check the laws themselves; `laws_hand_checked.rs` checks them
//! against steps computed by hand. And the two trust laws have the closed
//! forms of the paper's proof (eq. 13): with the quadratic sensor (7), `point`
//! gives `alpha k_w / (2 M_i) sum_j (x_j - x_i)` and `boundary` the same with
//! each term weighted by `d_ij`, `x = w - h`.

mod common;

use proptest::prelude::*;
use std::collections::HashMap;
use std::sync::Arc;
use trustcov::density::{Density, Uniform};
use trustcov::geometry::{power_cell, Site};
use trustcov::model::{
    robot_update, ControlParams, Neighborhood, Quadratic, SensorContext, SensorModel, TrustLaw,
};
use trustcov::simulation::{Method, Simulator, SwarmState};
use trustcov::{ConvexPolygon, Vec2};

/// What robot i knows: its neighbors' readings, answered from their own
/// (position, health) and sensor model, and nothing else.
struct LocalNeighbors {
    sensor: Quadratic,
    known: HashMap<usize, SensorContext>,
}

impl Neighborhood for LocalNeighbors {
    fn reading(&self, j: usize, q: Vec2) -> f64 {
        self.sensor.reading(&self.known[&j], q)
    }
    fn edge_integral(&self, j: usize, a: Vec2, b: Vec2) -> f64 {
        self.sensor.edge_integral(&self.known[&j], a, b)
    }
}

fn state_strategy() -> impl Strategy<Value = SwarmState> {
    (3usize..25).prop_flat_map(|n| {
        (
            prop::collection::vec((0.0f64..10.0, 0.0f64..10.0), n),
            prop::collection::vec(0.0f64..1.5, n),
            prop::collection::vec(0.0f64..1.0, n),
        )
            .prop_map(|(p, w, h)| SwarmState {
                t: 0.0,
                step: 0,
                positions: p.into_iter().map(|(x, y)| Vec2::new(x, y)).collect(),
                weights: w,
                health: h,
                flow: None,
            })
    })
}

fn simulator(law: TrustLaw, alpha: f64, k_w: f64) -> Simulator {
    Simulator {
        environment: ConvexPolygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap(),
        density: Arc::new(Uniform { value: 1.3 }),
        sensor: Arc::new(Quadratic { alpha }),
        control: ControlParams {
            k_p: 0.8,
            k_w,
            max_speed: None,
            law,
            mass_floor: true,
            resilient_f: 1,
            momentum: 0.9,
        },
        method: Method::Euler,
        dt: 0.01,
        adversaries: Default::default(),
    }
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-9 * scale.max(1.0)
}

proptest! {
    #![proptest_config(common::proptest_config(64))]

    #[test]
    fn locality_a_robot_needs_only_its_neighbors_data(state in state_strategy(), boundary in any::<bool>()) {
        let law = if boundary { TrustLaw::Boundary } else { TrustLaw::Point };
        let sim = simulator(law, 1.0, 1.0);
        let full = sim.evaluate(&state);
        let sensor = Quadratic { alpha: 1.0 };
        for i in 0..state.len() {
            // Robot i hears from its neighbors: their positions and weights
            // (for its cell) and their sensors (for the readings).
            // A robot whose cell is empty has no neighbors; it learns that it is
            // dominated from the robots within its communication range (all of
            // them here).
            let ids: Vec<usize> = if full.diagram.cell(i).is_empty() {
                (0..state.len()).filter(|&j| j != i).collect()
            } else {
                full.diagram.cell(i).neighbors.iter().map(|e| e.site).collect()
            };
            let candidates: Vec<(usize, Site)> = ids
                .iter()
                .map(|&j| (j, Site::new(state.positions[j], state.weights[j])))
                .collect();
            let own = Site::new(state.positions[i], state.weights[i]);
            let cell = power_cell(i, own, &candidates, &sim.environment);
            let known = ids.iter().map(|&j| (j, state.sensor_context(j))).collect();
            let hood = LocalNeighbors { sensor, known };
            let local = robot_update(
                &state.sensor_context(i),
                cell.view(),
                sim.density.as_ref(),
                &sensor,
                &hood,
                &sim.control,
                sim.dt,
            );
            let global = full.updates[i];
            prop_assert_eq!(local.centroid.is_some(), global.centroid.is_some());
            prop_assert!(close(local.p_dot.x, global.p_dot.x, 10.0));
            prop_assert!(close(local.p_dot.y, global.p_dot.y, 10.0));
            prop_assert!(close(local.w_dot, global.w_dot, global.w_dot.abs()),
                "robot {}: {} vs {}", i, local.w_dot, global.w_dot);
            prop_assert!(close(local.moments.mass, global.moments.mass, 100.0));
        }
    }

    #[test]
    fn trust_laws_have_the_closed_forms_of_eq_13(
        state in state_strategy(),
        alpha in 0.2f64..3.0,
        k_w in 0.1f64..5.0,
    ) {
        let x: Vec<f64> = state.weights.iter().zip(&state.health).map(|(w, h)| w - h).collect();
        let point = simulator(TrustLaw::Point, alpha, k_w).evaluate(&state);
        let boundary = simulator(TrustLaw::Boundary, alpha, k_w).evaluate(&state);
        let uniform = Uniform { value: 1.3 };
        for i in 0..state.len() {
            let cell = point.diagram.cell(i);
            let mass = uniform.moments(cell.vertices, state.positions[i]).mass;
            let u_p = point.updates[i];
            let u_b = boundary.updates[i];
            if mass <= 0.0 {
                prop_assert_eq!(u_p.w_dot, 0.0);
                prop_assert_eq!(u_b.w_dot, 0.0);
                continue;
            }
            let deg = cell.neighbors.len() as f64;
            let total_d: f64 = cell.neighbors.iter().map(|e| e.length()).sum();
            // The limiter's effective masses (module docs of model::robot).
            let m_p = mass.max(0.01 * alpha * k_w * deg);
            let m_b = mass.max(0.01 * alpha * k_w * total_d);
            let sum_p: f64 = cell.neighbors.iter().map(|e| x[e.site] - x[i]).sum();
            let sum_b: f64 = cell.neighbors.iter().map(|e| e.length() * (x[e.site] - x[i])).sum();
            let want_p = alpha * k_w / (2.0 * m_p) * sum_p;
            let want_b = alpha * k_w / (2.0 * m_b) * sum_b;
            let scale_p = alpha * k_w / (2.0 * m_p) * cell.neighbors.iter().map(|e| (x[e.site] - x[i]).abs() + 100.0).sum::<f64>();
            let scale_b = alpha * k_w / (2.0 * m_b) * cell.neighbors.iter().map(|e| e.length() * ((x[e.site] - x[i]).abs() + 100.0)).sum::<f64>();
            // Round-off: the readings are O(|q - p|^2) ~ 100 and cancel.
            prop_assert!((u_p.w_dot - want_p).abs() <= 1e-11 * scale_p.max(1.0), "point: {} vs {}", u_p.w_dot, want_p);
            prop_assert!((u_b.w_dot - want_b).abs() <= 1e-11 * scale_b.max(1.0), "boundary: {} vs {}", u_b.w_dot, want_b);
        }
    }
}

#[test]
fn fixed_and_oracle_never_change_weights_and_move_to_centroids() {
    let state = common::swarm_at_start(
        &[[1.0, 1.0], [8.0, 2.0], [5.0, 9.0]],
        &[0.3, 1.0, 2.0],
        &[1.0, 0.0, 0.5],
    );
    for law in [TrustLaw::Fixed, TrustLaw::Oracle] {
        let sim = simulator(law, 1.0, 1.0);
        let e = sim.evaluate(&state);
        for (i, u) in e.updates.iter().enumerate() {
            assert_eq!(u.w_dot, 0.0);
            let c = u.centroid.unwrap();
            let want = (c - state.positions[i]) * 0.8;
            assert!((u.p_dot - want).norm() < 1e-12);
        }
    }
}

#[test]
fn the_speed_limit_caps_the_velocity_toward_the_centroid() {
    use trustcov::model::position_rate;
    let p = Vec2::new(1.0, 1.0);
    let c = Vec2::new(4.0, 5.0); // 5 away
    assert_eq!(position_rate(2.0, None, p, Some(c)), Vec2::new(6.0, 8.0));
    let v = position_rate(2.0, Some(0.5), p, Some(c));
    assert!((v.norm() - 0.5).abs() < 1e-15);
    assert!((v.x / v.y - 0.75).abs() < 1e-12);
    assert_eq!(
        position_rate(2.0, Some(100.0), p, Some(c)),
        Vec2::new(6.0, 8.0)
    );
    assert_eq!(position_rate(2.0, Some(0.5), p, None), Vec2::ZERO);
}
