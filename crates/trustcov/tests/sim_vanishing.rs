//! The vanishing-cell hazard: on Q = [0,1]^2 with scenario A's health, the
//! low-health robot's cell collapses (its weight gap exceeds the squared cell
//! size). With the limiter (module docs of `trustcov::model::robot`) the run
//! stays bounded by the discrete maximum principle (with Euler and Heun, where
//! it is a theorem, and with RK4 in this run); without it, the same run
//! overshoots far outside the initial range of `w - h`. (That the floor has the
//! right size, not merely one that bounds this run, is checked on a
//! hand-built collapsing cell in `laws_hand_checked.rs`.)

use trustcov::simulation::{Scenario, SwarmState};

mod common;

fn small(mass_floor: bool) -> Scenario {
    small_with(mass_floor, "euler")
}

fn small_with(mass_floor: bool, method: &str) -> Scenario {
    common::box_scenario(
        "vanishing",
        2017,
        [0.0, 0.0, 1.0, 1.0],
        "n = 10\nw0 = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n\
         h = [1.0, 0.2, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]",
        &format!(
            "[control]\nmass_floor = {mass_floor}\n\
             [integration]\nmethod = \"{method}\"\ndt = 0.001\nt_end = 0.5"
        ),
    )
}

struct Trace {
    /// The range of `x = w - h` at the start.
    x0_range: (f64, f64),
    x_min: f64,
    x_max: f64,
    limited_steps: usize,
    empty_steps: usize,
    all_finite: bool,
    worst_area_error: f64,
    final_state: SwarmState,
}

fn trace(mass_floor: bool) -> Trace {
    trace_scenario(small(mass_floor))
}

fn trace_scenario(scenario: Scenario) -> Trace {
    let setup = scenario.prepare().unwrap();
    let sim = &setup.simulator;
    let mut state = setup.initial.clone();
    let x0 = common::w_minus_h(&state);
    let mut t = Trace {
        x0_range: (
            x0.iter().copied().fold(f64::INFINITY, f64::min),
            x0.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ),
        x_min: f64::INFINITY,
        x_max: f64::NEG_INFINITY,
        limited_steps: 0,
        empty_steps: 0,
        all_finite: true,
        worst_area_error: 0.0,
        final_state: state.clone(),
    };
    for _ in 0..setup.steps {
        let e = sim.evaluate(&state);
        t.limited_steps += usize::from(e.limited_count() > 0);
        t.empty_steps += usize::from(e.massless_cell_count() > 0);
        let w = e.cost_w(&state.weights);
        t.all_finite &= w.is_finite()
            && state.weights.iter().all(|w| w.is_finite())
            && state.positions.iter().all(|p| p.is_finite());
        t.worst_area_error = t.worst_area_error.max((e.diagram.total_area() - 1.0).abs());
        for (w, h) in state.weights.iter().zip(&state.health) {
            t.x_min = t.x_min.min(w - h);
            t.x_max = t.x_max.max(w - h);
        }
        sim.advance(&mut state, &e, sim.dt);
    }
    t.final_state = state;
    t
}

#[test]
fn with_the_limiter_a_collapsing_cell_stays_bounded() {
    let t = trace(true);
    // The hazard really occurs: the low-health robot's cell collapses and the
    // limiter engages on the way.
    assert!(t.empty_steps > 0, "no cell collapsed");
    assert!(t.limited_steps > 0, "the limiter never engaged");
    assert!(t.all_finite);
    assert!(
        t.worst_area_error < 1e-12,
        "areas do not add up to |Q|: {}",
        t.worst_area_error
    );
    // Discrete maximum principle: x = w - h stays within its initial range
    // [0, 0.8] (up to round-off).
    assert_eq!(t.x0_range, (0.0, 0.8));
    assert!(
        t.x_min >= -1e-12 && t.x_max <= 0.8 + 1e-12,
        "x left [0, 0.8]: [{}, {}]",
        t.x_min,
        t.x_max
    );
    let s = &t.final_state;
    assert!(s
        .positions
        .iter()
        .all(|p| p.x >= 0.0 && p.x <= 1.0 && p.y >= 0.0 && p.y <= 1.0));
}

#[test]
fn without_the_limiter_the_same_run_overshoots() {
    let t = trace(false);
    assert!(t.empty_steps > 0);
    assert_eq!(t.limited_steps, 0);
    let overshoot = (-t.x_min).max(t.x_max - 0.8);
    assert!(
        overshoot > 1.0,
        "expected a blow-up, x stayed in [{}, {}]",
        t.x_min,
        t.x_max
    );
}

#[test]
fn higher_order_methods_keep_the_maximum_principle_with_the_limiter() {
    for method in ["heun", "rk4"] {
        let t = trace_scenario(small_with(true, method));
        assert!(t.empty_steps > 0);
        assert!(t.all_finite, "{method}");
        assert!(t.worst_area_error < 1e-12);
        // The same discrete maximum principle, to round-off. For Heun it is a
        // theorem: its step is (x + E(E(x))) / 2 with E the limited Euler
        // step, a convex combination of convex combinations (Heun is the
        // strong-stability-preserving RK2). For classical RK4 there is no such
        // theorem (its stages are not convex combinations); the limiter keeps
        // dt |lambda| <= 1 and this run stays within the range all the same.
        let (lo, hi) = t.x0_range;
        assert!(
            t.x_min >= lo - 1e-12 && t.x_max <= hi + 1e-12,
            "{method}: x in [{}, {}]",
            t.x_min,
            t.x_max
        );
    }
}
