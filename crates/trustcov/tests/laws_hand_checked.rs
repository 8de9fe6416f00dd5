//! The control laws against steps computed by hand, with no library geometry,
//! density or sensor code on the expected side.
//!
//! 1. Three robots on a horizontal line in a rectangle: the power cells are
//!    vertical strips whose bisectors, areas, centroids, shared-edge midpoints
//!    and edge integrals have closed forms. One Euler step of the simulator
//!    must move every robot by `dt k_p (C_i - p_i)` (eq. 8) and every weight by
//!    `dt w_dot_i` of eq. (14) (`point`) or eq. (9) (`boundary`), evaluated
//!    from the quadratic readings of eq. (7).
//! 2. The vanishing-cell limiter (module docs of `trustcov::model::robot`): a
//!    robot at the centre of three others with a much lower weight owns a tiny
//!    equilateral triangle (inradius `a`, area `3 sqrt(3) a^2`, side midpoints
//!    at distance `a` from it). Its cell mass is far below the floor
//!    `dt alpha k_w S_i`, so the limiter sets `theta_i S_i = 1/2` exactly: the
//!    Euler step lands `x_0 = w_0 - h_0` exactly halfway between its old value
//!    and the (edge-weighted) mean of its neighbors' values. Half that floor
//!    gives `theta_i S_i = 1` (diagonal coefficient 0), anything below that
//!    leaves the convex hull, and dropping `S_i` (here `S_i = 3` for `point`)
//!    overshoots it: the test tells each of these apart.

use std::sync::Arc;
use trustcov::density::Uniform;
use trustcov::model::{ControlParams, TrustLaw};
use trustcov::simulation::{Evaluation, Method, Simulator, SwarmState};
use trustcov::{ConvexPolygon, Vec2};

fn simulator(
    env: ConvexPolygon,
    rho: f64,
    alpha: f64,
    k_p: f64,
    k_w: f64,
    law: TrustLaw,
    dt: f64,
) -> Simulator {
    Simulator {
        environment: env,
        density: Arc::new(Uniform { value: rho }),
        sensor: Arc::new(trustcov::model::Quadratic { alpha }),
        control: ControlParams {
            k_p,
            k_w,
            max_speed: None,
            law,
            mass_floor: true,
            ..ControlParams::default()
        },
        method: Method::Euler,
        dt,
        adversaries: Default::default(),
    }
}

fn assert_close(got: f64, want: f64, what: &str) {
    let tol = 1e-12 * want.abs().max(1.0);
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} (diff {:e})",
        got - want
    );
}

/// Eq. (7) by hand.
fn gamma(alpha: f64, p: (f64, f64), h: f64, q: (f64, f64)) -> f64 {
    let d2 = (q.0 - p.0).powi(2) + (q.1 - p.1).powi(2);
    -alpha * (d2 - h)
}

// ---------------------------------------------------------------- 1. strips

/// The hand-computed step of three robots on the line `y = c` in
/// `[0, L] x [0, H]`.
struct StripCase {
    length: f64,
    height: f64,
    c: f64,
    x: [f64; 3],
    w: [f64; 3],
    h: [f64; 3],
    rho: f64,
    alpha: f64,
    k_p: f64,
    k_w: f64,
    dt: f64,
}

impl StripCase {
    fn paper_like() -> Self {
        StripCase {
            length: 6.0,
            height: 2.0,
            c: 0.6,
            x: [1.0, 2.5, 4.5],
            w: [0.5, 0.1, -0.2],
            h: [0.9, 0.3, 0.4],
            rho: 1.3,
            alpha: 1.3,
            k_p: 0.8,
            k_w: 0.7,
            dt: 0.01,
        }
    }

    /// The power bisector of two sites on `y = c`: the vertical line
    /// `x = (x_i + x_j) / 2 + (w_i - w_j) / (2 (x_j - x_i))`.
    fn bisector(&self, i: usize, j: usize) -> f64 {
        let (xi, xj) = (self.x[i], self.x[j]);
        0.5 * (xi + xj) + (self.w[i] - self.w[j]) / (2.0 * (xj - xi))
    }

    /// Strip `[left, right]` of robot i.
    fn strip(&self, i: usize) -> (f64, f64) {
        let cuts = [0.0, self.bisector(0, 1), self.bisector(1, 2), self.length];
        (cuts[i], cuts[i + 1])
    }

    fn mass(&self, i: usize) -> f64 {
        let (l, r) = self.strip(i);
        self.rho * (r - l) * self.height
    }

    /// Eq. (8): `k_p (C_i - p_i)` with the strip's centroid.
    fn p_dot(&self, i: usize) -> (f64, f64) {
        let (l, r) = self.strip(i);
        (
            self.k_p * (0.5 * (l + r) - self.x[i]),
            self.k_p * (0.5 * self.height - self.c),
        )
    }

    /// The neighbors of robot i and the x of the shared vertical edge.
    fn edges(&self, i: usize) -> Vec<(usize, f64)> {
        let mut e = Vec::new();
        if i > 0 {
            e.push((i - 1, self.bisector(i - 1, i)));
        }
        if i < 2 {
            e.push((i + 1, self.bisector(i, i + 1)));
        }
        e
    }

    fn pos(&self, i: usize) -> (f64, f64) {
        (self.x[i], self.c)
    }

    /// Eq. (14) with `q_c` the midpoint `(b, H / 2)` of the shared edge.
    fn w_dot_point(&self, i: usize) -> f64 {
        let sum: f64 = self
            .edges(i)
            .iter()
            .map(|&(j, b)| {
                let q = (b, 0.5 * self.height);
                gamma(self.alpha, self.pos(i), self.h[i], q)
                    - gamma(self.alpha, self.pos(j), self.h[j], q)
            })
            .sum();
        self.k_w / (2.0 * self.mass(i)) * sum
    }

    /// `int_0^H gamma_k((b, y)) dy` in closed form:
    /// `-alpha (H (b - x_k)^2 + ((H - c)^3 + c^3) / 3 - h_k H)`.
    fn edge_integral(&self, k: usize, b: f64) -> f64 {
        let hh = self.height;
        let c = self.c;
        let sq = hh * (b - self.x[k]).powi(2) + ((hh - c).powi(3) + c.powi(3)) / 3.0;
        -self.alpha * (sq - self.h[k] * hh)
    }

    /// Eq. (9) with the closed-form edge integrals (its two-term form reduces to
    /// `1/2 (int gamma_i - int gamma_j)`).
    fn w_dot_boundary(&self, i: usize) -> f64 {
        let sum: f64 = self
            .edges(i)
            .iter()
            .map(|&(j, b)| {
                let own = self.edge_integral(i, b);
                let theirs = self.edge_integral(j, b);
                own - 0.5 * (own + theirs)
            })
            .sum();
        self.k_w / self.mass(i) * sum
    }

    fn state(&self) -> SwarmState {
        SwarmState {
            t: 0.0,
            step: 0,
            positions: self.x.iter().map(|&x| Vec2::new(x, self.c)).collect(),
            weights: self.w.to_vec(),
            health: self.h.to_vec(),
            flow: None,
        }
    }

    fn simulator(&self, law: TrustLaw) -> Simulator {
        simulator(
            ConvexPolygon::rectangle(0.0, 0.0, self.length, self.height).unwrap(),
            self.rho,
            self.alpha,
            self.k_p,
            self.k_w,
            law,
            self.dt,
        )
    }
}

#[test]
fn hand_case_is_what_the_test_thinks_it_is() {
    // Each robot lies inside its own strip and the strips are non-degenerate,
    // so the hand formulas above describe the true diagram.
    let case = StripCase::paper_like();
    for i in 0..3 {
        let (l, r) = case.strip(i);
        assert!(
            l < case.x[i] && case.x[i] < r,
            "robot {i} outside [{l}, {r}]"
        );
    }
    // The limiter is inactive: masses far above dt alpha k_w S_i (S_i <= 2
    // for point, <= 2 H for boundary).
    for i in 0..3 {
        assert!(case.mass(i) > 100.0 * case.dt * case.alpha * case.k_w * 2.0 * case.height);
    }
}

/// One Euler step of `law` on the strip: every rate `w_dot_i` and every
/// weight after the step match `hand_w_dot` (eq. 14 or eq. 9 by hand).
/// Returns the case, the evaluation and the state after the step, for the
/// checks of the positions.
fn euler_step_matches_hand_weights(
    law: TrustLaw,
    hand_w_dot: fn(&StripCase, usize) -> f64,
) -> (StripCase, Evaluation, SwarmState) {
    let case = StripCase::paper_like();
    let sim = case.simulator(law);
    let mut state = case.state();
    let e = sim.evaluate(&state);
    for i in 0..3 {
        let want = hand_w_dot(&case, i);
        assert_close(e.updates[i].w_dot, want, &format!("w_dot of robot {i}"));
    }
    sim.advance(&mut state, &e, case.dt);
    for i in 0..3 {
        let want = case.w[i] + case.dt * hand_w_dot(&case, i);
        assert_close(state.weights[i], want, "w after step");
    }
    (case, e, state)
}

#[test]
fn one_euler_step_of_the_point_law_matches_the_hand_computation() {
    let (case, e, state) = euler_step_matches_hand_weights(TrustLaw::Point, StripCase::w_dot_point);
    for i in 0..3 {
        let u = e.updates[i];
        let (vx, vy) = case.p_dot(i);
        assert_close(u.moments.mass, case.mass(i), "mass");
        assert_close(u.p_dot.x, vx, &format!("p_dot.x of robot {i}"));
        assert_close(u.p_dot.y, vy, &format!("p_dot.y of robot {i}"));
        assert!(!u.limited);
        assert_close(
            state.positions[i].x,
            case.x[i] + case.dt * vx,
            "x after step",
        );
        assert_close(state.positions[i].y, case.c + case.dt * vy, "y after step");
    }
    assert_close(state.t, case.dt, "t");
}

#[test]
fn one_euler_step_of_the_boundary_law_matches_the_hand_computation() {
    euler_step_matches_hand_weights(TrustLaw::Boundary, StripCase::w_dot_boundary);
}

#[test]
fn hand_rates_obey_the_consensus_form_of_eq_13() {
    // The hand side itself, checked against the paper's proof: on the shared
    // edge gamma_i - gamma_j = alpha (x_j - x_i), x = w - h, so eq. (14) is
    // alpha k_w / (2 M_i) sum_j (x_j - x_i) and eq. (9) the same with each term
    // times d_ij = H. (This keeps the hand formulas honest.)
    let case = StripCase::paper_like();
    let x: Vec<f64> = (0..3).map(|i| case.w[i] - case.h[i]).collect();
    for i in 0..3 {
        let s: f64 = case.edges(i).iter().map(|&(j, _)| x[j] - x[i]).sum();
        let k = case.alpha * case.k_w / (2.0 * case.mass(i));
        assert_close(case.w_dot_point(i), k * s, "point");
        assert_close(case.w_dot_boundary(i), k * case.height * s, "boundary");
    }
}

// ------------------------------------------------------------- 2. limiter

/// Robot 0 at the centre of three robots at distance `r` (angles 90, 210,
/// 330 degrees) with weights 0; robot 0's weight `w_0 = 2 r a - r^2` makes its
/// cell the equilateral triangle with inradius `a` around it.
struct Collapse {
    r: f64,
    a: f64,
    alpha: f64,
    k_w: f64,
    dt: f64,
    /// `x_i = w_i - h_i` wanted for robots 0..3.
    x: [f64; 4],
}

impl Collapse {
    const CENTRE: (f64, f64) = (0.5, 0.5);

    fn position(&self, i: usize) -> (f64, f64) {
        if i == 0 {
            return Self::CENTRE;
        }
        let angle = (90.0 + 120.0 * (i - 1) as f64).to_radians();
        (
            Self::CENTRE.0 + self.r * angle.cos(),
            Self::CENTRE.1 + self.r * angle.sin(),
        )
    }

    fn weight(&self, i: usize) -> f64 {
        if i == 0 {
            2.0 * self.r * self.a - self.r * self.r
        } else {
            0.0
        }
    }

    fn health(&self, i: usize) -> f64 {
        self.weight(i) - self.x[i]
    }

    /// Area of the triangle, `3 sqrt(3) a^2` (uniform density 1).
    fn mass(&self) -> f64 {
        3.0 * 3f64.sqrt() * self.a * self.a
    }

    /// Side midpoint shared with robot j: the foot of the inradius toward j.
    fn midpoint(&self, j: usize) -> (f64, f64) {
        let p = self.position(j);
        let t = self.a / self.r;
        (
            Self::CENTRE.0 + t * (p.0 - Self::CENTRE.0),
            Self::CENTRE.1 + t * (p.1 - Self::CENTRE.1),
        )
    }

    fn side(&self) -> f64 {
        2.0 * 3f64.sqrt() * self.a
    }

    /// `S_0`: the number of neighbors (`point`) or the perimeter (`boundary`).
    fn stencil(&self, law: TrustLaw) -> f64 {
        match law {
            TrustLaw::Point => 3.0,
            _ => 3.0 * self.side(),
        }
    }

    /// The limiter's floor from the formula of the module docs.
    fn floor(&self, law: TrustLaw) -> f64 {
        self.dt * self.alpha * self.k_w * self.stencil(law)
    }

    /// The Euler step of x_0 by hand for the `point` law with the mass `m` in
    /// the `1/M` factor: `x_0 + dt k_w / (2 m) sum_j (gamma_0 - gamma_j)(q_j)`.
    fn x0_after_point_step(&self, m: f64) -> f64 {
        let sum: f64 = (1..4)
            .map(|j| {
                let q = self.midpoint(j);
                gamma(self.alpha, self.position(0), self.health(0), q)
                    - gamma(self.alpha, self.position(j), self.health(j), q)
            })
            .sum();
        self.x[0] + self.dt * self.k_w / (2.0 * m) * sum
    }

    fn state(&self) -> SwarmState {
        SwarmState {
            t: 0.0,
            step: 0,
            positions: (0..4)
                .map(|i| {
                    let (x, y) = self.position(i);
                    Vec2::new(x, y)
                })
                .collect(),
            weights: (0..4).map(|i| self.weight(i)).collect(),
            health: (0..4).map(|i| self.health(i)).collect(),
            flow: None,
        }
    }

    fn neighbor_mean(&self) -> f64 {
        (self.x[1] + self.x[2] + self.x[3]) / 3.0
    }

    fn hull(&self) -> (f64, f64) {
        let lo = self.x.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = self.x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    }

    /// Runs one Euler step of the library and returns robot 0's update and
    /// its x after the step.
    fn library_step(&self, law: TrustLaw) -> (trustcov::model::RobotUpdate, f64) {
        let sim = simulator(
            ConvexPolygon::rectangle(0.0, 0.0, 1.0, 1.0).unwrap(),
            1.0,
            self.alpha,
            1.0,
            self.k_w,
            law,
            self.dt,
        );
        let mut state = self.state();
        let e = sim.evaluate(&state);
        // The geometry is the hand one: a triangle with 3 neighbors, sides
        // of length 2 sqrt(3) a, area 3 sqrt(3) a^2, centroid at robot 0.
        let cell = e.diagram.cell(0);
        assert_eq!(cell.neighbors.len(), 3, "{cell:?}");
        for edge in cell.neighbors {
            assert!((edge.length() - self.side()).abs() < 1e-12);
            let m = edge.midpoint();
            let want = self.midpoint(edge.site);
            assert!((m.x - want.0).abs() < 1e-12 && (m.y - want.1).abs() < 1e-12);
        }
        let u = e.updates[0];
        assert!((u.moments.mass - self.mass()).abs() < 1e-15);
        sim.advance(&mut state, &e, self.dt);
        (u, state.weights[0] - state.health[0])
    }
}

fn distinct() -> Collapse {
    Collapse {
        r: 0.3,
        a: 0.003,
        alpha: 2.0,
        k_w: 0.5,
        dt: 0.01,
        x: [0.0, 0.5, 0.2, 0.8],
    }
}

fn equal_neighbors() -> Collapse {
    Collapse {
        x: [0.0, 0.6, 0.6, 0.6],
        ..distinct()
    }
}

#[test]
fn the_collapsing_cell_is_far_below_the_floor() {
    for c in [distinct(), equal_neighbors()] {
        for law in [TrustLaw::Point, TrustLaw::Boundary] {
            // Below even half of the floor, so halving it still limits.
            assert!(c.mass() < 0.25 * c.floor(law), "{law}");
        }
    }
}

#[test]
fn the_limiter_floor_lands_the_euler_step_exactly_halfway() {
    for c in [distinct(), equal_neighbors()] {
        for law in [TrustLaw::Point, TrustLaw::Boundary] {
            let (u, x0) = c.library_step(law);
            assert!(u.limited, "{law}: limiter did not engage");
            // theta_0 S_0 = 1/2: x_0' = x_0 / 2 + (edge-weighted neighbor mean) / 2
            // (the three sides are equal, so both laws give the plain mean).
            let want = 0.5 * c.x[0] + 0.5 * c.neighbor_mean();
            assert!(
                (x0 - want).abs() < 1e-12,
                "{law}: x_0 after the step = {x0}, want {want} (theta S = 1/2)"
            );
            // A convex combination, so inside the hull of the old values.
            let (lo, hi) = c.hull();
            assert!(x0 >= lo - 1e-12 && x0 <= hi + 1e-12, "{law}: {x0}");
            // And the mass behind it is the formula's floor.
            assert_close(u.effective_mass, c.floor(law), "effective mass");
        }
    }
}

#[test]
fn half_the_floor_reaches_the_edge_and_less_overshoots() {
    // By hand, with the formula's floor M* = dt alpha k_w S_0 (S_0 = 3):
    let c = equal_neighbors();
    let floor = c.floor(TrustLaw::Point);
    let mean = c.neighbor_mean();
    let (lo, hi) = c.hull();
    // M*: halfway (what the library does, previous test).
    assert!((c.x0_after_point_step(floor) - 0.5 * (c.x[0] + mean)).abs() < 1e-12);
    // M* / 2: theta S = 1, the diagonal coefficient is 0: x_0 jumps onto the
    // neighbors' mean (the smallest mass that still gives a convex step).
    assert!((c.x0_after_point_step(0.5 * floor) - mean).abs() < 1e-12);
    // 0.9 M* / 2: leaves the hull of the old values.
    let x = c.x0_after_point_step(0.45 * floor);
    assert!(x > hi + 1e-3, "0.45 M*: {x} within [{lo}, {hi}]");
    // Dropping S_0 (M = dt alpha k_w): theta S = 3/2, far outside.
    let x = c.x0_after_point_step(c.dt * c.alpha * c.k_w);
    assert!(x > hi + 0.1, "floor without S_0: {x} within [{lo}, {hi}]");
    // And the unlimited cell mass: a blow-up.
    let x = c.x0_after_point_step(c.mass());
    assert!(x > hi + 10.0, "cell mass: {x}");
}
