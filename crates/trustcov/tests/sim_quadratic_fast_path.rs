//! The simulator's shortcut for the built-in quadratic sensor (eq. 7): when
//! the sensor model is [`Quadratic`] (or a model that says it reads as one,
//! [`SensorModel::as_quadratic`]) and nobody lies, the neighbors' readings are
//! computed inline instead of through `dyn SensorModel` and the adversaries'
//! reports. Checked two ways: against eq. (7) and the laws (8), (9), (14)
//! worked by hand on a two-robot swarm, and bit for bit against the generic
//! path (the same model behind a wrapper that does not offer the shortcut) on
//! random swarms, for every trust law, through every entry point
//! (`evaluate`, `evaluate_warm`, `updates`).

mod common;

use rand::{Rng, SeedableRng};
use std::sync::Arc;
use trustcov::density::Uniform;
use trustcov::model::sensors::{Drift, HealthSchedule};
use trustcov::model::{
    ControlParams, Quadratic, RobotUpdate, SensorContext, SensorModel, TrustLaw,
};
use trustcov::simulation::engine::WARM_START_MIN_ROBOTS;
use trustcov::simulation::{Method, Simulator, SwarmState};
use trustcov::{ConvexPolygon, Vec2};

/// A sensor model that reads exactly as the model it wraps but does not say
/// so (`as_quadratic` is the default `None`): the simulator takes its generic
/// path with it.
#[derive(Debug)]
struct Opaque<S>(S);

impl<S: SensorModel> SensorModel for Opaque<S> {
    fn reading(&self, ctx: &SensorContext, q: Vec2) -> f64 {
        self.0.reading(ctx, q)
    }
    fn edge_integral(&self, ctx: &SensorContext, a: Vec2, b: Vec2) -> f64 {
        self.0.edge_integral(ctx, a, b)
    }
    fn consensus_gain(&self) -> f64 {
        self.0.consensus_gain()
    }
    fn health(&self, robot: usize, t: f64) -> Option<f64> {
        self.0.health(robot, t)
    }
}

type Sensor = Arc<dyn SensorModel>;

fn simulator(env: ConvexPolygon, sensor: Sensor, law: TrustLaw) -> Simulator {
    Simulator {
        environment: env,
        density: Arc::new(Uniform { value: 1.0 }),
        sensor,
        control: ControlParams {
            k_p: 1.0,
            k_w: 1.0,
            law,
            ..ControlParams::default()
        },
        method: Method::Euler,
        dt: 0.01,
        adversaries: Default::default(),
    }
}

/// Two robots in `[0, 2] x [0, 1]` at `(0.5, 0.5)` and `(1.5, 0.5)`, weights
/// 1.2 and 1.0, health 1.0 and 0.2 (alpha = k_w = k_p = 1, phi = 1). The
/// power bisector `|q - p_0|^2 - w_0 = |q - p_1|^2 - w_1` is `x = 1 + (w_0 -
/// w_1) / 2 = 1.1`: cell 0 is `[0, 1.1] x [0, 1]` (mass 1.1, centroid
/// (0.55, 0.5)), cell 1 is `[1.1, 2] x [0, 1]` (mass 0.9, centroid
/// (1.55, 0.5)), and they share the edge `x = 1.1`, `0 <= y <= 1`.
///
/// At the midpoint `q = (1.1, 0.5)`: `|q - p_0|^2 = 0.36`, `|q - p_1|^2 =
/// 0.16`, so eq. (7) gives `gamma_0 = -(0.36 - 1.0) = 0.64` and `gamma_1 =
/// -(0.16 - 0.2) = 0.04`, a difference of 0.6. Along the edge both squared
/// distances grow by the same `(y - 0.5)^2`, so the boundary integrals (9)
/// differ by the same 0.6 times the length 1. Eq. (14) and eq. (9): `w_dot_0
/// = 0.6 / (2 * 1.1)`, `w_dot_1 = -0.6 / (2 * 0.9)` (the limiter's floors,
/// `dt alpha k_w * 1 = 0.01`, are far below the masses). Eq. (8): `p_dot_0 =
/// (0.05, 0)`, `p_dot_1 = (0.05, 0)`.
#[test]
fn two_robots_by_hand() {
    let env = ConvexPolygon::rectangle(0.0, 0.0, 2.0, 1.0).unwrap();
    let state = common::swarm_at_start(&[[0.5, 0.5], [1.5, 0.5]], &[1.2, 1.0], &[1.0, 0.2]);
    let want_w = [0.6 / 2.2, -0.6 / 1.8];
    let want_mass = [1.1, 0.9];
    for law in [TrustLaw::Point, TrustLaw::Boundary] {
        let sim = simulator(env.clone(), Arc::new(Quadratic { alpha: 1.0 }), law);
        let e = sim.evaluate(&state);
        let separate = sim.updates(&state, &e.diagram);
        for i in 0..2 {
            for u in [e.updates[i], separate[i]] {
                assert!(
                    (u.w_dot - want_w[i]).abs() < 1e-12,
                    "{law:?}, robot {i}: w_dot {} (want {})",
                    u.w_dot,
                    want_w[i]
                );
                assert!((u.moments.mass - want_mass[i]).abs() < 1e-12);
                assert!((u.p_dot - Vec2::new(0.05, 0.0)).norm() < 1e-12);
                assert!(!u.limited);
            }
        }
    }
}

/// `n` robots uniformly at random in the box `[0, side]^2`, random weights
/// and health, at a time and step other than 0.
fn random_state(n: usize, side: f64, seed: u64) -> SwarmState {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    SwarmState {
        t: 1.25,
        step: 125,
        positions: (0..n)
            .map(|_| Vec2::new(rng.gen::<f64>() * side, rng.gen::<f64>() * side))
            .collect(),
        weights: (0..n).map(|_| 1.0 + 0.5 * rng.gen::<f64>()).collect(),
        health: (0..n).map(|_| 0.2 + 0.8 * rng.gen::<f64>()).collect(),
        flow: None,
    }
}

/// Every field's bits equal (`==` would let `0.0` equal `-0.0`).
fn same_bits(a: &RobotUpdate, b: &RobotUpdate) -> bool {
    let bits = |u: &RobotUpdate| {
        let c = u.centroid.map(|c| (c.x.to_bits(), c.y.to_bits()));
        (
            [
                u.moments.mass,
                u.moments.first.x,
                u.moments.first.y,
                u.moments.second,
                u.p_dot.x,
                u.p_dot.y,
                u.w_dot,
                u.effective_mass,
            ]
            .map(f64::to_bits),
            c,
            u.limited,
        )
    };
    bits(a) == bits(b)
}

fn assert_same(fast: &[RobotUpdate], generic: &[RobotUpdate], what: &str) {
    assert_eq!(fast.len(), generic.len());
    for (i, (f, g)) in fast.iter().zip(generic).enumerate() {
        assert!(same_bits(f, g), "{what}, robot {i}: {f:?} vs {g:?}");
    }
}

/// The shortcut and the generic path agree to the last bit, for the quadratic
/// model and for a drifting one (which reads as its base model), under every
/// trust law and through every way the simulator evaluates the robots:
/// `evaluate`, `updates` on its diagram, and `evaluate_warm` (above
/// `WARM_START_MIN_ROBOTS`, so that the warm-started diagram is used).
#[test]
fn the_shortcut_equals_the_generic_path_bit_for_bit() {
    let quadratic = Quadratic { alpha: 1.7 };
    let n_small = 500;
    let drift = Drift {
        base: quadratic,
        initial: vec![0.5; n_small],
        schedules: vec![(3, HealthSchedule::Step { t: 0.0, h: 0.1 })],
    };
    // (name, the model, the same model behind `Opaque`)
    let models: [(&str, Sensor, Sensor); 2] = [
        (
            "quadratic",
            Arc::new(quadratic),
            Arc::new(Opaque(quadratic)),
        ),
        ("drift", Arc::new(drift.clone()), Arc::new(Opaque(drift))),
    ];
    let laws = [
        TrustLaw::Point,
        TrustLaw::Boundary,
        TrustLaw::Resilient,
        TrustLaw::HeavyBall,
        TrustLaw::Fixed,
    ];
    let side = 30.0;
    let env = ConvexPolygon::rectangle(0.0, 0.0, side, side).unwrap();
    let state = random_state(n_small, side, 7);
    for (name, fast, generic) in &models {
        assert!(fast.as_quadratic().is_some() && generic.as_quadratic().is_none());
        for law in laws {
            let f = simulator(env.clone(), fast.clone(), law);
            let g = simulator(env.clone(), generic.clone(), law);
            let (ef, eg) = (f.evaluate(&state), g.evaluate(&state));
            assert_same(
                &ef.updates,
                &eg.updates,
                &format!("{name} {law:?} evaluate"),
            );
            let separate = f.updates(&state, &eg.diagram);
            assert_same(&separate, &eg.updates, &format!("{name} {law:?} updates"));
        }
    }
    // The warm start, at the size where it is used.
    let n = WARM_START_MIN_ROBOTS;
    let side = 300.0;
    let env = ConvexPolygon::rectangle(0.0, 0.0, side, side).unwrap();
    let state = random_state(n, side, 11);
    let f = simulator(env.clone(), Arc::new(quadratic), TrustLaw::Point);
    let g = simulator(env, Arc::new(Opaque(quadratic)), TrustLaw::Point);
    let previous = g.evaluate(&state);
    let mut next = state.clone();
    g.advance(&mut next, &previous, g.dt);
    let (wf, wg) = (
        f.evaluate_warm(&next, &previous),
        g.evaluate_warm(&next, &previous),
    );
    assert_same(&wf.updates, &wg.updates, "evaluate_warm");
    assert_same(&f.updates(&next, &wg.diagram), &wg.updates, "updates, warm");
}
