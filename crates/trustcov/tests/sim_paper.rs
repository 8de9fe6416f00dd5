//! The paper's scenarios reproduce its section 4 (Theorem 1's claims and the
//! printed values), and the adaptive law's partition is as good as the
//! oracle's (Remark 3) and better than fixed weights.
//!
//! The common value of `w - h` is set by the cell masses: under eq. (14)
//! `sum_i M_i w_dot_i = (k_w / 2) sum_i sum_j (gamma_i - gamma_j)(q_ij) = 0`
//! (each shared midpoint counted once from each side, with opposite signs),
//! so with `x = w - h`
//! `d/dt sum_i M_i x_i = sum_i M_dot_i x_i`, and the final common value is
//! `x* = (sum_i M_i(0) x_i(0) + int sum_i M_dot_i x_i dt) / sum_i M_i(T)`.
//! The tests compute that integral from the recorded masses and offsets (every
//! 0.1 s) and hold the run's common value to it, within the quadrature error
//! of the record spacing and the final spread. (The paper's 0.07 and -0.08
//! come from its unknown placement; our seed gives values of the same sign and
//! size.)

use trustcov::model::TrustLaw;
use trustcov::simulation::records::TrajectoryRow;
use trustcov::simulation::{compare, run, Overrides, RunOutput, Scenario, COMPARE_LAWS};

fn run_builtin(name: &str, t_end: Option<f64>) -> RunOutput {
    let mut s = Scenario::builtin(name).unwrap();
    s.apply_overrides(&Overrides {
        t_end,
        ..Default::default()
    })
    .unwrap();
    run(&s.prepare().unwrap(), &mut |_, _| {})
}

fn rows_at(out: &RunOutput, t: f64) -> Vec<&TrajectoryRow> {
    let rows: Vec<_> = out
        .trajectory
        .iter()
        .filter(|r| (r.t - t).abs() < 1e-9)
        .collect();
    assert_eq!(rows.len(), out.summary.n, "no record at t = {t}");
    rows
}

fn offsets(rows: &[&TrajectoryRow]) -> Vec<f64> {
    rows.iter().map(|r| r.w - r.h).collect()
}

fn spread(x: &[f64]) -> f64 {
    x.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - x.iter().copied().fold(f64::INFINITY, f64::min)
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// The common value predicted by the mass balance (module docs), from the
/// records up to `t_end`: `(pred, bound)`, `bound` the error of evaluating the
/// integral with the records only. On each record interval the integral
/// `sum_steps sum_i dM_i x_i` is taken as `dM_i (x_i(t_k) + x_i(t_k+1)) / 2`;
/// while `M_i` and `x_i` are monotone over the interval (10 steps) its error is
/// at most `|dM_i| |dx_i| / 2`; the bound takes twice that.
fn predicted_common(out: &RunOutput, t_end: f64) -> (f64, f64) {
    let n = out.summary.n;
    let mut times: Vec<f64> = out.trajectory.iter().map(|r| r.t).collect();
    times.dedup();
    let times: Vec<f64> = times.into_iter().filter(|&t| t <= t_end + 1e-9).collect();
    let snap = |t: f64| -> (Vec<f64>, Vec<f64>) {
        let rows = rows_at(out, t);
        assert_eq!(rows.len(), n);
        (rows.iter().map(|r| r.mass).collect(), offsets(&rows))
    };
    let (m0, x0) = snap(times[0]);
    let mut balance: f64 = m0.iter().zip(&x0).map(|(m, x)| m * x).sum();
    let mut bound = 0.0;
    let (mut m_prev, mut x_prev) = (m0, x0);
    for &t in &times[1..] {
        let (m, x) = snap(t);
        for i in 0..n {
            let dm = m[i] - m_prev[i];
            balance += dm * 0.5 * (x[i] + x_prev[i]);
            bound += (dm * (x[i] - x_prev[i])).abs();
        }
        (m_prev, x_prev) = (m, x);
    }
    let total: f64 = m_prev.iter().sum();
    (balance / total, bound / total)
}

/// The run's mass-weighted mean of `w - h` at `t` agrees with the mass
/// balance within the record-quadrature bound and round-off; returns the plain
/// mean (the common value, within the spread at `t`).
fn check_mass_balance(out: &RunOutput, t: f64) -> f64 {
    let rows = rows_at(out, t);
    let x = offsets(&rows);
    let total: f64 = rows.iter().map(|r| r.mass).sum();
    let common = rows.iter().map(|r| r.mass * (r.w - r.h)).sum::<f64>() / total;
    let (pred, bound) = predicted_common(out, t);
    let tol = bound + 1e-9;
    // The initial masses alone (masses held fixed) give a different value:
    // the integral matters, and the test can tell.
    let (m0, x0): (Vec<f64>, Vec<f64>) = {
        let rows = rows_at(out, 0.0);
        (rows.iter().map(|r| r.mass).collect(), offsets(&rows))
    };
    let naive = m0.iter().zip(&x0).map(|(m, x)| m * x).sum::<f64>() / m0.iter().sum::<f64>();
    eprintln!("t = {t}: common {common}, mass balance {pred} +- {tol:e}, fixed masses {naive}");
    assert!(
        (common - pred).abs() <= tol,
        "mass-weighted w - h = {common}, mass balance gives {pred} (tolerance {tol:e}, fixed masses {naive})"
    );
    assert!(
        (naive - pred).abs() > tol,
        "the mass changes are below the tolerance"
    );
    mean(&x)
}

/// Theorem 1's claims on a finished run: W never increases beyond round-off
/// (eq. 12 with W_2 = 0), the robots sit at their centroids (eq. 10), no cell
/// emptied.
fn check_theorem_1(out: &RunOutput) {
    let m = &out.summary.metrics;
    assert!(
        m.cost_W_max_increase <= 1e-12 * m.cost_W_initial.abs(),
        "W increased by {}",
        m.cost_W_max_increase
    );
    assert!(m.cost_W_final < m.cost_W_initial);
    for pair in out.metrics.windows(2) {
        assert!(pair[1].cost_W <= pair[0].cost_W + 1e-12 * m.cost_W_initial.abs());
    }
    let d0 = out.metrics[0].max_centroid_distance;
    let d = m.max_centroid_distance_final;
    assert!(
        d < 0.01 && d < 0.01 * d0,
        "max |p - C| = {d} (initially {d0})"
    );
    assert_eq!(m.empty_cell_steps, 0);
}

#[test]
fn paper_a_offsets_agree_and_keep_shrinking() {
    let out = run_builtin("paper-a", Some(200.0));
    let at_100 = rows_at(&out, 100.0);
    let x100 = offsets(&at_100);
    // Equal to two decimals after 100 s, as the paper prints.
    assert!(spread(&x100) < 0.01, "spread at 100 s: {}", spread(&x100));
    let common = check_mass_balance(&out, 100.0);
    assert!(common > 0.0, "common w - h = {common} (paper: 0.07)");
    // Robot 2 of the paper (index 1) is the only low weight.
    for r in &at_100 {
        if r.robot == 1 {
            assert!(r.w < 0.5, "w_2 = {}", r.w);
        } else {
            assert!(r.w > 0.95, "w_{} = {}", r.robot + 1, r.w);
        }
    }
    // Longer runs: the spread keeps shrinking toward 0.
    let x200 = offsets(&rows_at(&out, 200.0));
    assert!(
        spread(&x200) < 0.1 * spread(&x100),
        "{} then {}",
        spread(&x100),
        spread(&x200)
    );
    check_mass_balance(&out, 200.0);
    assert!(out.summary.metrics.converged);
    check_theorem_1(&out);
}

#[test]
fn paper_b_common_offset_is_negative() {
    let out = run_builtin("paper-b", None);
    let x = &out.summary.final_state.w_minus_h;
    assert!(spread(x) < 0.01, "spread {}", spread(x));
    let common = check_mass_balance(&out, out.summary.final_state.t);
    assert!(common < 0.0, "common w - h = {common} (paper: -0.08)");
    check_theorem_1(&out);
}

#[test]
fn paper_a_adaptive_beats_fixed_and_matches_oracle() {
    let s = Scenario::builtin("paper-a").unwrap();
    let cmp = compare(&s, &COMPARE_LAWS, &mut |_, _, _| {}).unwrap();
    let laws: Vec<_> = cmp.summary.runs.iter().map(|e| e.law.as_str()).collect();
    assert_eq!(laws, ["point", "fixed", "oracle"]);
    // Same initial positions for every law.
    let p0 = &cmp.runs[0].1.summary.initial.p;
    assert!(cmp.runs.iter().all(|(_, r)| &r.summary.initial.p == p0));
    let cost = |law: TrustLaw| {
        cmp.runs
            .iter()
            .find(|(l, _)| *l == law)
            .map(|(_, r)| r.summary.metrics.sensing_cost_final)
            .unwrap()
    };
    let (point, fixed, oracle) = (
        cost(TrustLaw::Point),
        cost(TrustLaw::Fixed),
        cost(TrustLaw::Oracle),
    );
    assert!(point < fixed, "adaptive {point} vs fixed {fixed}");
    assert!(
        (point - oracle).abs() < 0.03 * oracle.abs(),
        "adaptive {point} vs oracle {oracle}"
    );
    // The oracle's weights are the health: its W is its sensing cost.
    let o = &cmp.runs[2].1.summary;
    assert!((o.metrics.cost_W_final - o.metrics.sensing_cost_final).abs() < 1e-9);
    assert_eq!(o.final_state.w, o.final_state.h);
}

#[test]
fn paper_c_offsets_agree_under_the_two_gaussians() {
    let out = run_builtin("paper-c", None);
    let x = &out.summary.final_state.w_minus_h;
    assert!(spread(x) < 0.01, "spread {}", spread(x));
    // The common value lies inside the initial range of w - h (maximum
    // principle of the consensus) and is negative like the paper's -0.15
    // (most robots start with w below h).
    let x0 = &out.summary.initial.w_minus_h;
    let common = check_mass_balance(&out, out.summary.final_state.t);
    let (lo, hi) = (
        x0.iter().copied().fold(f64::INFINITY, f64::min),
        x0.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    assert!(common > lo && common < hi);
    assert!(common < 0.0, "common w - h = {common} (paper: -0.15)");
    check_theorem_1(&out);
}

#[test]
fn boundary_law_reaches_the_same_agreement_faster() {
    // Eq. (9) weights each neighbour by its edge length d_ij (about 3 here,
    // against 1 for eq. 14), so after 30 s it is already well agreed.
    let mut s = Scenario::builtin("paper-a").unwrap();
    s.apply_overrides(&Overrides {
        law: Some(TrustLaw::Boundary),
        t_end: Some(30.0),
        ..Default::default()
    })
    .unwrap();
    let out = run(&s.prepare().unwrap(), &mut |_, _| {});
    let x = &out.summary.final_state.w_minus_h;
    assert!(spread(x) < 0.01, "spread {}", spread(x));
    assert!(mean(x) > 0.0);
    let m = &out.summary.metrics;
    assert!(m.cost_W_max_increase <= 1e-12 * m.cost_W_initial.abs());
}
