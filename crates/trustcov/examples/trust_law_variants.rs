//! Is there a faster trust law that keeps the paper's guarantees? (issue 10)
//!
//! ```text
//! cargo run --release -p trustcov --example trust_law_variants -- N [N ...] [--series DIR] [--only TEXT] [--coupled]
//! ```
//!
//! For each swarm size n: Q = [0, L]^2 with L = sqrt(10 n) (paper-a's density
//! of 10 robots per 100 m^2, uniform phi = 1), positions uniform from ChaCha8
//! seed 4 then 40 Lloyd iterations (a near-centroidal layout, where the
//! simulator's runs spend their slow consensus tail), health uniform in
//! [0.2, 1] (ChaCha8 seed 2024), every w0 = 1, the quadratic sensor (eq. 7)
//! with alpha = 1. The positions are frozen: only the weights move, so the
//! runs isolate the consensus on x = w - h. Every step recomputes the power
//! diagram, so the neighbor graph, the masses M_i and the edge midpoints q_c
//! follow the weights as in the simulator.
//!
//! The laws, all of the form `w_i += (1 / M_i) z_i` with
//! `u_i = sum_j a_ij (gamma_i(q_c) - gamma_j(q_c))`:
//! - `point` (eq. 14, forward Euler): `a_ij = 1`, `z_i = tau u_i`;
//! - `metropolis`: `a_ij = min(M_i / deg_i, M_j / deg_j) / Mbar`
//!   (Mbar = |Q| / n), a Metropolis-Hastings weighting reversible with respect
//!   to the masses, so that `tau sum_j a_ij / M_i <= tau` whatever the cell:
//!   the degree and mass normalization the issue asks about;
//! - `heavy-ball`: Polyak momentum on the flow, `z_i <- beta z_i + tau u_i`
//!   (the momentum is carried in `z = M dw`, not in `dw`);
//! - `naive-momentum`: momentum on the weights,
//!   `w_i += tau u_i / M_i + beta (w_i - w_i,prev)`, the textbook form.
//!
//! `tau = dt k_w / 2`. Each law's linearization is `x <- x - tau A x` with
//! `A = alpha M^-1 L_a` (`L_a` the Laplacian with edge weights `a_ij`); its
//! extreme nonzero eigenvalues `lambda_2`, `lambda_max` are computed at the
//! start (power iteration on the symmetric `M^-1/2 L_a M^-1/2`), and every
//! law runs at the same fraction f of its stability limit (the fair
//! comparison, since any law is faster with a larger gain): first-order Euler
//! is stable for `tau lambda_max < 2`, so it runs at `tau lambda_max = 2 f`
//! (f = 1/2: no overshoot on any mode); heavy-ball is stable for
//! `tau lambda_max < 2 (1 + beta)` and runs at `tau lambda_max = 2 f (1 +
//! beta)` with Polyak's damping for the slow mode,
//! `beta = (1 - sqrt(tau lambda_2))^2`. A mis-tuned heavy-ball uses a
//! `lambda_2` four times too small (robots do not know the spectrum).
//!
//! Each run records, on every step: W (eq. 4, exact polygon moments), whether
//! it went up (by more than 1e-12 of |W|), `sum_i M_i dw_i` relative to
//! `sum_i M_i |dw_i|` (the first-order change of W is `-1/2` of it), and
//! the spread of x (max - min) against its initial value (a maximum principle
//! says it never grows). It stops when the spread is below 1e-3 or at the
//! step cap. One JSON line per run goes to stdout; with `--series DIR`, every
//! step's spread and W go to `DIR/variants_N_LAW.csv`; `--only TEXT` runs
//! only the laws whose label contains TEXT. It also counts the steps on which
//! the paper's second Lyapunov function `V = 1/2 sum_i (w_i - h_i)^2` went up.
//!
//! `--coupled` runs instead paper-a's setup scaled to each n with the
//! positions moving (see [`coupled`]): the point law through the simulator
//! at paper-a's gain and at half its limit, and heavy-ball at half its limit.
//!
//! Why W cannot go up when `sum_i M_i dw_i = 0`: with the positions fixed,
//! `W(w) = int min_i 1/2 (|q - p_i|^2 - w_i) phi(q) dq` (each point belongs to
//! the cell of least power distance), a minimum of functions affine in w,
//! so W is concave in w, with supergradient `-M_i / 2`. Hence
//! `W(w + dw) <= W(w) - 1/2 sum_i M_i dw_i` for any step dw, of any size.
//! Every law above except `naive-momentum` makes `sum_i M_i dw_i = sum_i z_i`
//! vanish exactly (a symmetric `a_ij` against the antisymmetric reading
//! difference at the shared midpoint), so W is non-increasing on every step
//! at any gain; `naive-momentum`'s term `beta M_i (w_i - w_i,prev)` does not
//! vanish, because the masses changed since the previous step.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::io::Write;
use trustcov::density::{Density, Moments, Uniform};
use trustcov::geometry::{power_diagram, PowerDiagram, Site};
use trustcov::model::cost_w;
use trustcov::{ConvexPolygon, Vec2};

/// The frozen layout of one swarm size.
struct Layout {
    env: ConvexPolygon,
    positions: Vec<Vec2>,
    health: Vec<f64>,
    mean_mass: f64,
}

fn layout(n: usize) -> Layout {
    let l = (10.0 * n as f64).sqrt();
    let env = ConvexPolygon::rectangle(0.0, 0.0, l, l).expect("box");
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut positions: Vec<Vec2> = (0..n)
        .map(|_| Vec2::new(l * rng.gen::<f64>(), l * rng.gen::<f64>()))
        .collect();
    for _ in 0..40 {
        let sites: Vec<Site> = positions.iter().map(|&p| Site::new(p, 0.0)).collect();
        let d = power_diagram(&sites, &env);
        for (p, c) in positions.iter_mut().zip(d.cells()) {
            if let Some(centroid) = Uniform::default().moments(c.vertices, *p).centroid(*p) {
                *p = centroid;
            }
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let health = (0..n).map(|_| 0.2 + 0.8 * rng.gen::<f64>()).collect();
    Layout {
        env,
        positions,
        health,
        mean_mass: l * l / n as f64,
    }
}

/// The quadratic sensor (eq. 7) with alpha = 1.
fn reading(p: Vec2, h: f64, q: Vec2) -> f64 {
    -((q - p).norm_squared() - h)
}

/// The power diagram of the layout with weights `w`, each cell's moments
/// about its robot, and W (eq. 4).
fn diagram(lay: &Layout, w: &[f64]) -> (PowerDiagram, Vec<Moments>, f64) {
    let sites: Vec<Site> = lay
        .positions
        .iter()
        .zip(w)
        .map(|(&p, &wi)| Site::new(p, wi))
        .collect();
    let d = power_diagram(&sites, &lay.env);
    let moments: Vec<Moments> = d
        .cells()
        .zip(&lay.positions)
        .map(|(c, &p)| Uniform::default().moments(c.vertices, p))
        .collect();
    let cost = cost_w(&moments, w);
    (d, moments, cost)
}

#[derive(Clone, Copy, PartialEq)]
enum Weighting {
    Unit,
    Metropolis,
}

/// The edge weights `a_ij` of a diagram (only shared boundaries of positive
/// length count as edges), as adjacency lists.
fn edge_weights(
    d: &PowerDiagram,
    m: &[Moments],
    mean_mass: f64,
    kind: Weighting,
) -> Vec<Vec<(usize, f64)>> {
    let edges = |i: usize| d.cell(i).neighbors.iter().filter(|e| e.length() > 0.0);
    let degree: Vec<f64> = (0..d.len()).map(|i| edges(i).count() as f64).collect();
    (0..d.len())
        .map(|i| {
            edges(i)
                .map(|e| {
                    let j = e.site;
                    let a = match kind {
                        Weighting::Unit => 1.0,
                        Weighting::Metropolis => {
                            (m[i].mass / degree[i]).min(m[j].mass / degree[j]) / mean_mass
                        }
                    };
                    (j, a)
                })
                .collect()
        })
        .collect()
}

/// `lambda_2` and `lambda_max` of `M^-1 L_a` (alpha = 1), by power iteration
/// on the symmetric `S = M^-1/2 L_a M^-1/2` (same spectrum), the second one on
/// `c I - S` with the null vector `M^1/2 1` deflated.
fn spectrum(adj: &[Vec<(usize, f64)>], m: &[Moments]) -> (f64, f64) {
    let n = adj.len();
    let s = |x: &[f64]| -> Vec<f64> {
        (0..n)
            .map(|i| {
                let mut y = 0.0;
                for &(j, a) in &adj[i] {
                    y += a * (x[i] / m[i].mass.sqrt() - x[j] / m[j].mass.sqrt());
                }
                y / m[i].mass.sqrt()
            })
            .collect()
    };
    let norm = |x: &mut Vec<f64>| {
        let r = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        x.iter_mut().for_each(|v| *v /= r);
    };
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut null: Vec<f64> = m.iter().map(|mi| mi.mass.sqrt()).collect();
    norm(&mut null);
    let deflate = |x: &mut Vec<f64>| {
        let c = dot(x, &null);
        x.iter_mut().zip(&null).for_each(|(v, u)| *v -= c * u);
    };
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let start: Vec<f64> = (0..n).map(|_| rng.gen::<f64>() - 0.5).collect();
    // Power iteration from `start` (the null vector deflated): `step(x)` is
    // the next, unnormalized vector and the Rayleigh quotient to report;
    // it stops once the quotient moves by at most `tolerance(r)` (`first`:
    // its value before the first iteration).
    type Step<'a> = &'a dyn Fn(&[f64]) -> (Vec<f64>, f64);
    let dominant =
        |step: Step<'_>, first: f64, iterations: usize, tolerance: &dyn Fn(f64) -> f64| {
            let mut x = start.clone();
            deflate(&mut x);
            norm(&mut x);
            let mut quotient = first;
            for _ in 0..iterations {
                let (mut y, r) = step(&x);
                deflate(&mut y);
                norm(&mut y);
                x = y;
                if (r - quotient).abs() <= tolerance(r) {
                    return r;
                }
                quotient = r;
            }
            quotient
        };
    let on_s = |x: &[f64]| {
        let y = s(x);
        let r = dot(x, &y);
        (y, r)
    };
    let l_max = dominant(&on_s, 0.0, 5_000, &|r| 1e-12 * r);
    // lambda_2: iterate on `c I - S` (its top eigenvector, with the null
    // vector deflated, is S's second), reporting S's own quotient.
    let shift = 1.05 * l_max;
    let on_shifted = |x: &[f64]| {
        let sx = s(x);
        let r = dot(x, &sx);
        (x.iter().zip(&sx).map(|(a, b)| shift * a - b).collect(), r)
    };
    let l_2 = dominant(&on_shifted, l_max, 400_000, &|_| 1e-13 * l_max);
    (l_2, l_max)
}

/// One law with its step and momentum.
#[derive(Clone, Copy)]
struct Law {
    name: &'static str,
    weighting: Weighting,
    tau: f64,
    beta: f64,
    /// Momentum on the weights instead of on the flow z = M dw.
    naive: bool,
}

fn spread(lay: &Layout, w: &[f64]) -> f64 {
    let (lo, hi) = w
        .iter()
        .zip(&lay.health)
        .map(|(w, h)| w - h)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
    hi - lo
}

fn run(lay: &Layout, law: Law, cap: usize, series: Option<&std::path::Path>) -> serde_json::Value {
    let n = lay.positions.len();
    let mut w = vec![1.0; n];
    let mut z = vec![0.0; n];
    let mut dw_prev = vec![0.0; n];
    let (mut d, mut m, mut cost) = diagram(lay, &w);
    let s0 = spread(lay, &w);
    let mut out = series.map(|p| {
        let mut f = std::io::BufWriter::new(std::fs::File::create(p).expect("series file"));
        writeln!(f, "step,spread,w_cost").expect("write");
        writeln!(f, "0,{s0},{cost}").expect("write");
        f
    });
    let (mut w_ups, mut worst_w_rel, mut worst_balance, mut max_spread) =
        (0usize, f64::NEG_INFINITY, 0.0f64, s0);
    // The paper's second Lyapunov function, V = 1/2 sum_i (w_i - h_i)^2.
    let v_of = |w: &[f64]| -> f64 {
        0.5 * w
            .iter()
            .zip(&lay.health)
            .map(|(w, h)| (w - h).powi(2))
            .sum::<f64>()
    };
    let (mut v, mut v_ups) = (v_of(&w), 0usize);
    let mut steps = 0;
    let mut s = s0;
    while s > 1e-3 && steps < cap {
        let adj = edge_weights(&d, &m, lay.mean_mass, law.weighting);
        let mut dw = vec![0.0; n];
        for i in 0..n {
            let u: f64 = adj[i]
                .iter()
                .zip(d.cell(i).neighbors.iter().filter(|e| e.length() > 0.0))
                .map(|(&(j, a), e)| {
                    let q = e.midpoint();
                    a * (reading(lay.positions[i], lay.health[i], q)
                        - reading(lay.positions[j], lay.health[j], q))
                })
                .sum();
            if m[i].mass <= 0.0 {
                continue;
            }
            if law.naive {
                dw[i] = law.tau * u / m[i].mass + law.beta * dw_prev[i];
            } else {
                z[i] = law.beta * z[i] + law.tau * u;
                dw[i] = z[i] / m[i].mass;
            }
        }
        let balance: f64 = (0..n).map(|i| m[i].mass * dw[i]).sum();
        let scale: f64 = (0..n).map(|i| (m[i].mass * dw[i]).abs()).sum();
        if scale > 0.0 {
            worst_balance = worst_balance.max(balance.abs() / scale);
        }
        w.iter_mut().zip(&dw).for_each(|(wi, d)| *wi += d);
        dw_prev = dw;
        let (d2, m2, cost2) = diagram(lay, &w);
        let rel = (cost2 - cost) / cost.abs();
        worst_w_rel = worst_w_rel.max(rel);
        if rel > 1e-12 {
            w_ups += 1;
        }
        (d, m, cost) = (d2, m2, cost2);
        let v2 = v_of(&w);
        if v2 > v * (1.0 + 1e-12) {
            v_ups += 1;
        }
        v = v2;
        steps += 1;
        s = spread(lay, &w);
        max_spread = max_spread.max(s);
        if let Some(f) = out.as_mut() {
            writeln!(f, "{steps},{s},{cost}").expect("write");
        }
    }
    let mean_x = w.iter().zip(&lay.health).map(|(w, h)| w - h).sum::<f64>() / n as f64;
    serde_json::json!({
        "law": law.name, "tau": law.tau, "beta": law.beta,
        "steps": steps, "converged": s <= 1e-3, "final_spread": s,
        "w_increases": w_ups, "v_increases": v_ups, "max_w_step_rel": worst_w_rel,
        "max_mass_balance_rel": worst_balance,
        "max_spread_over_initial": max_spread / s0,
        "final_mean_w_minus_h": mean_x,
    })
}

/// The coupled run (`--coupled`): paper-a's setup scaled as in the
/// `trustcov-peer convergence` study (Q = [0, L]^2, L = sqrt(10 n), paper-a's
/// random positions for n robots, health uniform in [0.2, 1] from ChaCha8
/// seed 2024, every w0 = 1, Euler, dt = 0.01, k_p = 1), with the positions
/// moving (eq. 8) and the vanishing-cell limiter on (the default; `M_i` below
/// is the limiter's effective mass). `beta = 0` is the simulator itself
/// (`Simulator::advance` with the point law at gain `k_w`); `beta > 0`
/// applies the same evaluation's rates with the momentum on the flow:
/// `z_i <- beta z_i + dt M_i w_dot_i`, `w_i += z_i / M_i`, `p_i += dt p_dot_i`.
fn coupled(n: usize, k_w: f64, beta: f64, cap: u64) -> serde_json::Value {
    let l = (10.0 * n as f64).sqrt();
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut scenario = trustcov::simulation::Scenario::builtin("paper-a").expect("paper-a");
    scenario.environment.bbox = Some([0.0, 0.0, l, l]);
    scenario.robots.n = n;
    scenario.robots.w0 = vec![1.0; n].into();
    scenario.robots.h = (0..n)
        .map(|_| 0.2 + 0.8 * rng.gen::<f64>())
        .collect::<Vec<f64>>()
        .into();
    let setup = scenario.prepare().expect("valid scenario");
    let mut sim = setup.simulator.clone();
    sim.control.k_w = k_w;
    let mut state = setup.initial.clone();
    let mut z = vec![0.0; n];
    let mut e = sim.evaluate(&state);
    let mut cost = e.cost_w(&state.weights);
    let s0 = state.w_minus_h_spread();
    let (mut w_ups, mut worst, mut max_spread) = (0usize, f64::NEG_INFINITY, s0);
    let mut limited_steps = 0usize;
    // Stops at the tolerance, at the cap, or when the spread has grown
    // tenfold (diverged).
    while state.w_minus_h_spread() > 1e-3 && state.step < cap && max_spread < 10.0 * s0 {
        if e.limited_count() > 0 {
            limited_steps += 1;
        }
        if beta == 0.0 {
            sim.advance(&mut state, &e, sim.dt);
        } else {
            for (i, u) in e.updates.iter().enumerate() {
                let mass = u.effective_mass;
                if mass > 0.0 {
                    z[i] = beta * z[i] + sim.dt * mass * u.w_dot;
                    state.weights[i] += z[i] / mass;
                }
                let p = state.positions[i] + u.p_dot * sim.dt;
                state.positions[i] = trustcov::geometry::project_into(&sim.environment, p);
            }
            state.step += 1;
            state.t += sim.dt;
        }
        e = sim.evaluate(&state);
        let c2 = e.cost_w(&state.weights);
        let rel = (c2 - cost) / cost.abs();
        worst = worst.max(rel);
        if rel > 1e-12 {
            w_ups += 1;
        }
        cost = c2;
        max_spread = max_spread.max(state.w_minus_h_spread());
    }
    serde_json::json!({
        "mode": "coupled", "n": n, "k_w": k_w, "beta": beta,
        "steps": state.step, "converged": state.w_minus_h_spread() <= 1e-3,
        "final_spread": state.w_minus_h_spread(),
        "w_increases": w_ups, "max_w_step_rel": worst,
        "max_spread_over_initial": max_spread / s0,
        "empty_cells_final": e.massless_cell_count(), "steps_with_limiter_active": limited_steps,
    })
}

/// Spectrum of the point law at the coupled run's start (paper-a's random
/// positions scaled to n, all w = 1).
fn coupled_spectrum(n: usize) -> (f64, f64) {
    let l = (10.0 * n as f64).sqrt();
    let mut scenario = trustcov::simulation::Scenario::builtin("paper-a").expect("paper-a");
    scenario.environment.bbox = Some([0.0, 0.0, l, l]);
    scenario.robots.n = n;
    scenario.robots.w0 = vec![1.0; n].into();
    scenario.robots.h = vec![1.0; n].into();
    let setup = scenario.prepare().expect("valid scenario");
    let e = setup.simulator.evaluate(&setup.initial);
    let m: Vec<Moments> = e.updates.iter().map(|u| u.moments).collect();
    spectrum(
        &edge_weights(&e.diagram, &m, l * l / n as f64, Weighting::Unit),
        &m,
    )
}

fn main() {
    let mut sizes = Vec::new();
    let mut series_dir: Option<std::path::PathBuf> = None;
    let mut only: Option<String> = None;
    let mut coupled_mode = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--series" {
            series_dir = Some(args.next().expect("--series DIR").into());
        } else if a == "--coupled" {
            coupled_mode = true;
        } else if a == "--only" {
            only = Some(args.next().expect("--only TEXT"));
        } else {
            sizes.push(a.parse::<usize>().expect("N: a swarm size"));
        }
    }
    if sizes.is_empty() {
        sizes = vec![10, 100];
    }
    if coupled_mode {
        for n in sizes {
            let (l2, lmax) = coupled_spectrum(n);
            // dt = 0.01, alpha = 1: tau = dt k_w / 2.
            let k_w = |tau: f64| 2.0 * tau / 0.01;
            let f = 0.5;
            let first = k_w(2.0 * f / lmax);
            let a = lmax - 2.0 * f * l2;
            let b = 4.0 * f * l2.sqrt();
            let sq = (-b + (b * b + 16.0 * f * a).sqrt()) / (2.0 * a);
            let beta = (1.0 - sq * l2.sqrt()).powi(2);
            eprintln!("n = {n} (coupled): lambda_2 = {l2:.4e}, lambda_max = {lmax:.4e}; point k_w = {first:.2}, heavy-ball k_w = {:.2}, beta = {beta:.4}", k_w(sq * sq));
            let cap = 100_000;
            for (k, b) in [(1.0, 0.0), (first, 0.0), (k_w(sq * sq), beta)] {
                if only.as_ref().is_some_and(|o| {
                    !(if b > 0.0 {
                        "heavy-ball"
                    } else if k == 1.0 {
                        "paper"
                    } else {
                        "point"
                    })
                    .contains(o.as_str())
                }) {
                    continue;
                }
                println!("{}", coupled(n, k, b, cap));
            }
        }
        return;
    }
    for n in sizes {
        let lay = layout(n);
        let (d, m, _) = diagram(&lay, &vec![1.0; n]);
        let unit = spectrum(&edge_weights(&d, &m, lay.mean_mass, Weighting::Unit), &m);
        let metro = spectrum(
            &edge_weights(&d, &m, lay.mean_mass, Weighting::Metropolis),
            &m,
        );
        // Momentum tuned for a fraction `f` of its stability limit: Polyak's
        // beta = (1 - sqrt(tau lambda_2))^2 (the slow mode's critical damping)
        // with tau lambda_max = 2 f (1 + beta), solved for tau.
        let momentum = |name, (l2, lmax): (f64, f64), f: f64, naive| {
            let a = lmax - 2.0 * f * l2;
            let b = 4.0 * f * l2.sqrt();
            let s = (-b + (b * b + 16.0 * f * a).sqrt()) / (2.0 * a);
            let tau = s * s;
            Law {
                name,
                weighting: Weighting::Unit,
                tau,
                beta: (1.0 - s * l2.sqrt()).powi(2),
                naive,
            }
        };
        eprintln!(
            "n = {n}: point lambda_2 = {:.4e}, lambda_max = {:.4e} (kappa {:.1}); metropolis lambda_2 = {:.4e}, lambda_max = {:.4e} (kappa {:.1}); paper-a's tau = 0.005 is f = {:.4}",
            unit.0, unit.1, unit.1 / unit.0, metro.0, metro.1, metro.1 / metro.0, 0.005 * unit.1 / 2.0
        );
        // First-order Euler at a fraction `f` of its limit: mu = 2 f.
        let first = |name, weighting, (_, lmax): (f64, f64), f: f64| Law {
            name,
            weighting,
            tau: 2.0 * f / lmax,
            beta: 0.0,
            naive: false,
        };
        let laws = [
            first("point f=0.5", Weighting::Unit, unit, 0.5),
            first("metropolis f=0.5", Weighting::Metropolis, metro, 0.5),
            momentum("heavy-ball f=0.5", unit, 0.5, false),
            momentum("naive-momentum f=0.5", unit, 0.5, true),
            momentum(
                "heavy-ball f=0.5 lambda_2/4",
                (unit.0 / 4.0, unit.1),
                0.5,
                false,
            ),
            first("point f=0.75", Weighting::Unit, unit, 0.75),
            first("metropolis f=0.75", Weighting::Metropolis, metro, 0.75),
            momentum("heavy-ball f=0.75", unit, 0.75, false),
            momentum("naive-momentum f=0.75", unit, 0.75, true),
            // Near the limit: the linearization at the start no longer
            // bounds the changing spectrum (run with `--only f=0.95`).
            first("point f=0.95", Weighting::Unit, unit, 0.95),
        ];
        let cap = 20_000.max(40 * n);
        for law in laws {
            if only
                .as_ref()
                .is_some_and(|o| !law.name.contains(o.as_str()))
            {
                continue;
            }
            let series = series_dir.as_ref().map(|dir| {
                dir.join(format!(
                    "variants_{n}_{}.csv",
                    law.name.replace([' ', '=', '/'], "_")
                ))
            });
            let mut r = run(&lay, law, cap, series.as_deref());
            r["n"] = n.into();
            r["lambda_2"] = if law.weighting == Weighting::Unit {
                unit.0
            } else {
                metro.0
            }
            .into();
            r["lambda_max"] = if law.weighting == Weighting::Unit {
                unit.1
            } else {
                metro.1
            }
            .into();
            let lmax = if law.weighting == Weighting::Unit {
                unit.1
            } else {
                metro.1
            };
            // The fraction of the Euler stability limit, tau lambda_max < 2 (1 + beta).
            r["fraction_of_limit"] = (law.tau * lmax / (2.0 * (1.0 + law.beta))).into();
            println!("{r}");
        }
    }
}
