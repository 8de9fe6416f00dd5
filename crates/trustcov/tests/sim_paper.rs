//! The paper's scenarios reproduce its section 4 (Theorem 1's claims and the
//! printed values), and the adaptive law's partition is as good as the
//! oracle's (Remark 3) and better than fixed weights.
//!
//! The common value of `w - h` is set by the initial cell masses, hence by the
//! random placement: with a conserved `sum_i M_i (w_i - h_i)` while masses are
//! nearly constant it is about `0.8 M_2(0) / M_Q`. The paper's 0.07 and -0.08
//! come from its (unknown) placement; our seed gives values of the same sign
//! and size, which is what the tests check.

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
    let common = mean(&x100);
    assert!(
        common > 0.03 && common < 0.15,
        "common w - h = {common} (paper: 0.07)"
    );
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
    assert!((mean(&x200) - common).abs() < 0.01);
    assert!(out.summary.metrics.converged);
    check_theorem_1(&out);
}

#[test]
fn paper_b_common_offset_is_negative() {
    let out = run_builtin("paper-b", None);
    let x = &out.summary.final_state.w_minus_h;
    assert!(spread(x) < 0.01, "spread {}", spread(x));
    let common = mean(x);
    assert!(
        common < -0.03 && common > -0.15,
        "common w - h = {common} (paper: -0.08)"
    );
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
    let common = mean(x);
    let (lo, hi) = (
        x0.iter().copied().fold(f64::INFINITY, f64::min),
        x0.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    assert!(common > lo && common < hi);
    assert!(
        common < 0.0 && common > -0.4,
        "common w - h = {common} (paper: -0.15)"
    );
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
