//! The `heavy-ball` trust law (eq. 14 with momentum on the flow
//! `z_i = M_i dw_i`): with `momentum = 0` it is the point law bit for bit; W
//! never increases on a step (positions frozen or moving, while the
//! vanishing-cell limiter is inactive); `sum_i M_i dw_i = 0` on every step and
//! the weights reach the point law's fixed point `w - h = const`; it needs
//! fewer steps than the point law at the same gain; bad parameters are
//! refused naming the field.

mod common;

use common::{box_scenario, controller_refusal, invalid_parts, w_minus_h};
use trustcov::model::TrustLaw;
use trustcov::simulation::{Evaluation, Scenario, Simulator, SwarmState};
use trustcov::Vec2;

/// `n` robots on `[0, L]^2`, `L = sqrt(10 n)` (cells of mass ~10 as in
/// paper-a), uniform density, health uniform in [0.2, 1], every w0 = 1,
/// Euler with dt = 0.01, the heavy-ball law at gain `k_w` and momentum
/// `beta`; the positions are first relaxed by 30 Lloyd iterations so that
/// no cell starts tiny (the limiter then stays off at these gains).
fn swarm(n: usize, seed: u64, k_w: f64, beta: f64) -> Run {
    let l = (10.0 * n as f64).sqrt();
    let s = box_scenario(
        "hb",
        seed,
        [0.0, 0.0, l, l],
        &format!("n = {n}\npositions = \"random\"\nw0 = 1.0\nh = {{ uniform = [0.2, 1.0] }}"),
        &format!(
            "[density]\nkind = \"uniform\"\nvalue = 1.0\n[control]\nlaw = \"heavy-ball\"\nk_w = {k_w:?}\nmomentum = {beta:?}\n"
        ),
    );
    let setup = s.prepare().expect("valid scenario");
    let mut lloyd = setup.simulator.clone();
    lloyd.control.law = TrustLaw::Fixed;
    let mut state = setup.initial.clone();
    for _ in 0..30 {
        let e = lloyd.evaluate(&state);
        lloyd.advance(&mut state, &e, 1.0);
    }
    state.t = 0.0;
    state.step = 0;
    (setup.simulator, state)
}

/// A simulator and its initial state.
type Run = (Simulator, SwarmState);

/// The built-in scenario `name` with `law` and `momentum = beta`.
fn builtin(name: &str, law: TrustLaw, beta: f64) -> Run {
    let mut s = Scenario::builtin(name).unwrap();
    s.control.law = law;
    s.control.momentum = beta;
    let setup = s.prepare().unwrap();
    (setup.simulator, setup.initial)
}

/// Steps until the spread of `w - h` is at most `tol` (None past `cap`).
fn steps_to(sim: &Simulator, mut state: SwarmState, tol: f64, cap: u64) -> Option<u64> {
    while state.w_minus_h_spread() > tol {
        if state.step >= cap {
            return None;
        }
        let e = sim.evaluate(&state);
        sim.advance(&mut state, &e, sim.dt);
    }
    Some(state.step)
}

/// `|sum_i M_i dw_i|` against the round-off it may carry, for one step from
/// `before` (evaluated as `e`) to `after`: the masses are the effective masses
/// of the step's `1 / M_i` factor.
fn mass_weighted_sum(e: &Evaluation, before: &SwarmState, after: &SwarmState) -> (f64, f64) {
    let mut sum = 0.0;
    let mut scale = 0.0;
    for (i, u) in e.updates.iter().enumerate() {
        let dw = after.weights[i] - before.weights[i];
        sum += u.effective_mass * dw;
        scale += u.effective_mass * (dw.abs() + 4.0 * f64::EPSILON * before.weights[i].abs());
    }
    (sum.abs(), scale)
}

#[test]
fn momentum_zero_is_the_point_law_bit_for_bit() {
    let cases: Vec<(&str, Run, Run)> = vec![
        (
            "paper-a",
            builtin("paper-a", TrustLaw::Point, 0.0),
            builtin("paper-a", TrustLaw::HeavyBall, 0.0),
        ),
        (
            "paper-b",
            builtin("paper-b", TrustLaw::Point, 0.0),
            builtin("paper-b", TrustLaw::HeavyBall, 0.0),
        ),
        (
            "paper-c",
            builtin("paper-c", TrustLaw::Point, 0.0),
            builtin("paper-c", TrustLaw::HeavyBall, 0.0),
        ),
        (
            "n = 100, k_w = 20",
            {
                let (mut sim, s) = swarm(100, 7, 20.0, 0.0);
                sim.control.law = TrustLaw::Point;
                (sim, s)
            },
            swarm(100, 7, 20.0, 0.0),
        ),
    ];
    for (name, (point, mut a), (heavy, mut b)) in cases {
        assert_eq!(heavy.control.law, TrustLaw::HeavyBall);
        for step in 0..400 {
            let ea = point.evaluate(&a);
            let eb = heavy.evaluate(&b);
            point.advance(&mut a, &ea, point.dt);
            heavy.advance(&mut b, &eb, heavy.dt);
            let bits = |s: &SwarmState| -> Vec<u64> {
                s.positions
                    .iter()
                    .flat_map(|p| [p.x.to_bits(), p.y.to_bits()])
                    .chain(s.weights.iter().map(|w| w.to_bits()))
                    .collect()
            };
            assert_eq!(
                bits(&a),
                bits(&b),
                "{name}: states differ after step {step}"
            );
            assert_eq!((a.t.to_bits(), a.step), (b.t.to_bits(), b.step));
        }
        assert!(a.flow.is_none(), "{name}: the point law carries no flow");
        assert!(
            b.flow.is_some(),
            "{name}: the heavy-ball law carries its flow"
        );
    }
}

#[test]
fn w_never_increases_on_a_step_with_positions_frozen_or_moving() {
    for (n, seed) in [(50, 1), (50, 2), (120, 3), (200, 4)] {
        for (k_w, beta) in [(1.0, 0.95), (30.0, 0.9), (30.0, 0.5)] {
            for frozen in [true, false] {
                let (sim, mut state) = swarm(n, seed, k_w, beta);
                let mut e = sim.evaluate(&state);
                let mut w = e.cost_w(&state.weights);
                let mut total_drop = 0.0;
                for step in 0..250 {
                    assert_eq!(
                        e.limited_count(),
                        0,
                        "n {n} seed {seed} k_w {k_w}: the limiter engaged at step {step}"
                    );
                    if frozen {
                        for u in &mut e.updates {
                            u.p_dot = Vec2::ZERO;
                        }
                    }
                    let before = state.positions.clone();
                    sim.advance(&mut state, &e, sim.dt);
                    if frozen {
                        assert_eq!(before, state.positions);
                    }
                    e = sim.evaluate(&state);
                    let w2 = e.cost_w(&state.weights);
                    assert!(
                        w2 <= w + 1e-12 * w.abs(),
                        "n {n} seed {seed} k_w {k_w} beta {beta} frozen {frozen}: \
                         W rose from {w} to {w2} at step {step}"
                    );
                    total_drop += w - w2;
                    w = w2;
                }
                assert!(total_drop > 0.0, "W must actually fall");
            }
        }
    }
}

#[test]
fn the_flow_keeps_sum_m_dw_zero_and_reaches_the_point_laws_fixed_point() {
    for (n, seed, k_w, beta) in [(50, 11, 10.0, 0.9), (150, 12, 10.0, 0.95)] {
        let (sim, mut state) = swarm(n, seed, k_w, beta);
        let s0 = state.w_minus_h_spread();
        let mut max_spread = s0;
        let mut e = sim.evaluate(&state);
        let (mut largest, mut largest_z) = (0.0f64, 0.0f64);
        while state.w_minus_h_spread() > 1e-6 {
            assert!(state.step < 20_000, "n {n}: no convergence in 20,000 steps");
            let before = state.clone();
            sim.advance(&mut state, &e, sim.dt);
            // Round-off from earlier, larger flows decays with the momentum
            // rather than with this step's flow: the bound is relative to the
            // largest flow of the run so far.
            let (sum, scale) = mass_weighted_sum(&e, &before, &state);
            largest = largest.max(scale);
            assert!(
                sum <= 1e-11 * largest,
                "n {n} step {}: sum M dw = {sum} (scale {largest})",
                state.step
            );
            let z = state
                .flow
                .as_ref()
                .expect("the heavy-ball law carries its flow");
            let z_sum: f64 = z.iter().sum();
            let z_abs: f64 = z.iter().map(|v| v.abs()).sum();
            largest_z = largest_z.max(z_abs);
            assert!(z_sum.abs() <= 1e-11 * largest_z, "sum z = {z_sum}");
            max_spread = max_spread.max(state.w_minus_h_spread());
            e = sim.evaluate(&state);
        }
        // At rest w - h is one constant: with the quadratic sensor every
        // reading difference at a shared midpoint is alpha (x_j - x_i) = 0.
        let x = w_minus_h(&state);
        let mean = x.iter().sum::<f64>() / n as f64;
        assert!(x.iter().all(|v| (v - mean).abs() <= 1e-6));
        let rates = e.updates.iter().map(|u| u.w_dot.abs()).fold(0.0, f64::max);
        assert!(
            rates < 1e-4 * k_w,
            "n {n}: the weights still move ({rates})"
        );
        // Momentum may leave the initial range (docs/equations.md), but boundedly.
        assert!(
            max_spread < 3.0 * s0,
            "n {n}: spread grew to {max_spread} from {s0}"
        );
    }
}

#[test]
fn fewer_steps_than_the_point_law_at_the_same_gain() {
    // paper-a at its own gain, k_w dt = 0.01.
    let (point, s) = builtin("paper-a", TrustLaw::Point, 0.9);
    let (heavy, h) = builtin("paper-a", TrustLaw::HeavyBall, 0.9);
    let p_steps = steps_to(&point, s, 1e-3, 20_000).expect("point converges");
    let h_steps = steps_to(&heavy, h, 1e-3, 20_000).expect("heavy-ball converges");
    assert!(
        5 * h_steps < p_steps,
        "paper-a: heavy-ball {h_steps} steps, point {p_steps}"
    );
    // 100 robots at k_w = 10.
    let (heavy, h) = swarm(100, 21, 10.0, 0.9);
    let mut point = heavy.clone();
    point.control.law = TrustLaw::Point;
    let p_steps = steps_to(&point, h.clone(), 1e-3, 20_000).expect("point converges");
    let h_steps = steps_to(&heavy, h, 1e-3, 20_000).expect("heavy-ball converges");
    assert!(
        3 * h_steps < p_steps,
        "n = 100: heavy-ball {h_steps} steps, point {p_steps}"
    );
}

#[test]
fn bad_momentum_and_other_integrators_are_refused_naming_the_field() {
    for bad in ["1.0", "-0.1", "nan", "inf", "1.5"] {
        let controller = format!("law = \"heavy-ball\"\nmomentum = {bad}");
        let ((field, line, message), at) = controller_refusal(&controller, "momentum");
        assert_eq!(
            (field.as_str(), line),
            ("control.momentum", Some(at)),
            "momentum = {bad}: {message}"
        );
        assert!(message.contains("0 <= momentum < 1"), "{message}");
    }
    for method in ["rk4", "heun"] {
        let text = Scenario::builtin_toml("paper-a")
            .unwrap()
            .replace("law = \"point\"", "law = \"heavy-ball\"")
            .replace("method = \"euler\"", &format!("method = \"{method}\""));
        let at = text.lines().position(|l| l.starts_with("method")).unwrap() + 1;
        let (field, line, message) =
            invalid_parts(Scenario::from_toml_str(&text, "hb.toml", None).unwrap_err());
        assert_eq!((field.as_str(), line), ("integration.method", Some(at)));
        assert!(message.contains("euler"), "{message}");
        // The other laws keep every integrator.
        let point = text.replace("law = \"heavy-ball\"", "law = \"point\"");
        assert!(Scenario::from_toml_str(&point, "p.toml", None).is_ok());
    }
}
