//! Lying robots and the resilient law: with one liar among the 10 robots of
//! paper-a, the paper's law (14) lets the liar wreck the honest robots'
//! coverage, the W-MSR law does not; the adversary table is strict.

use trustcov::model::TrustLaw;
use trustcov::simulation::scenario::{Scenario, ScenarioError};
use trustcov::simulation::sweep::{run_metrics, RunMetrics};

mod common;
use common::{builtin_with, controller_refusal, invalid, invalid_parts};

fn metrics(base: &str, extra: &str, law: TrustLaw, seed: u64) -> RunMetrics {
    let mut s = builtin_with(base, extra).unwrap();
    s.control.law = law;
    s.seed = seed;
    s.integration.t_end = 60.0;
    run_metrics(&s.prepare().unwrap())
}

const LIARS: [&str; 2] = [
    "[[adversary]]\nrobot = 3\nkind = \"constant\"\nvalue = 5.0\n",
    "[[adversary]]\nrobot = 3\nkind = \"inflate\"\noffset = 1.0\n",
];

/// The bound: once the honest robots agree on w - h (and the liar, whose own
/// controller is honest, follows them), the partition is the one of w = h +
/// const, i.e. the oracle's, whatever the liar reports. So the honest robots'
/// sensing cost under the resilient law must be the oracle's (same robots,
/// same seed) up to the residual spread; we allow 0.5%. The paper's law has
/// no such bound: a liar's constant bias never averages out.
#[test]
fn one_liar_among_ten_the_resilient_law_keeps_the_honest_cost_the_paper_law_does_not() {
    for seed in [4, 7] {
        for liar in LIARS {
            let oracle = metrics("paper-a", liar, TrustLaw::Oracle, seed).honest_sensing_cost;
            let resilient = metrics("paper-a", liar, TrustLaw::Resilient, seed);
            let point = metrics("paper-a", liar, TrustLaw::Point, seed);
            let bound = 5e-3 * oracle.abs();
            assert!(
                (resilient.honest_sensing_cost - oracle).abs() < bound,
                "seed {seed}, {liar}: resilient {} vs oracle {oracle}",
                resilient.honest_sensing_cost
            );
            assert!(
                resilient.honest_spread < 0.05,
                "{}",
                resilient.honest_spread
            );
            assert!(
                point.honest_sensing_cost - oracle > bound,
                "seed {seed}, {liar}: point {} vs oracle {oracle}",
                point.honest_sensing_cost
            );
            assert!(point.honest_spread > 0.1, "{}", point.honest_spread);
        }
    }
}

#[test]
fn with_nobody_lying_the_resilient_law_reaches_the_same_coverage() {
    let oracle = metrics("paper-a", "", TrustLaw::Oracle, 4).sensing_cost;
    let point = metrics("paper-a", "", TrustLaw::Point, 4).sensing_cost;
    let resilient = metrics("paper-a", "", TrustLaw::Resilient, 4).sensing_cost;
    assert!((point - oracle).abs() < 1e-3 * oracle);
    assert!((resilient - oracle).abs() < 1e-3 * oracle);
}

#[test]
fn a_weight_grabber_takes_area_from_the_honest_robots() {
    let grab = "[[adversary]]\nrobot = 3\nkind = \"weight-grab\"\nrate = 0.05\nstart = 5.0\n";
    let honest = metrics("paper-a", "", TrustLaw::Fixed, 4);
    let grabbed = metrics("paper-a", grab, TrustLaw::Fixed, 4);
    // under the fixed law w_3 - h_3 grows from 0 by 0.05 (60 - 5) = 2.75, the
    // others stay at 0 (and robot 1 at 0.8)
    assert!((honest.spread - 0.8).abs() < 1e-12);
    assert!((grabbed.spread - 2.75).abs() < 1e-9, "{}", grabbed.spread);
    assert!(grabbed.honest_sensing_cost < honest.honest_sensing_cost - 5.0);
}

#[test]
fn the_adversary_table_is_strict() {
    let base_lines = Scenario::builtin_toml("paper-a").unwrap().lines().count();
    let (field, line, message) = invalid(
        "paper-a",
        "[[adversary]]\nrobot = 10\nkind = \"constant\"\nvalue = 1.0\n",
    );
    assert_eq!(field, "adversary[0].robot");
    assert_eq!(line, Some(base_lines + 3));
    assert!(message.contains("10 robots"), "{message}");
    let e = builtin_with("paper-a", "[[adversary]]\nrobot = 1\nkind = \"liar\"\n").unwrap_err();
    assert!(matches!(e, ScenarioError::Parse { .. }), "{e}");
    let e = builtin_with(
        "paper-a",
        "[[adversary]]\nrobot = 1\nkind = \"constant\"\nvalu = 1\n",
    )
    .unwrap_err();
    assert!(matches!(e, ScenarioError::Parse { .. }), "{e}");
    let (field, _, _) = invalid(
        "paper-a",
        "[[adversary]]\nrobot = 1\nkind = \"constant\"\nrate = 1.0\n",
    );
    assert_eq!(field, "adversary[0].rate");
    let (field, _, _) = invalid(
        "paper-a",
        "[[adversary]]\nrobot = 1\nkind = \"weight-grab\"\nrate = 1.0\nstart = -1.0\n",
    );
    assert_eq!(field, "adversary[0].start");
}

#[test]
fn resilient_f_too_large_is_an_error_naming_the_line() {
    let ((field, at, message), line) =
        controller_refusal("law = \"resilient\"\nresilient_f = 3", "resilient_f");
    assert_eq!(field, "control.resilient_f");
    assert_eq!(at, Some(line));
    assert!(message.contains("2F + 1"), "{message}");
    let ok = Scenario::builtin_toml("paper-a")
        .unwrap()
        .replace("law = \"point\"", "law = \"resilient\"\nresilient_f = 2");
    assert!(Scenario::from_toml_str(&ok, "f.toml", None).is_ok());
    // 4 robots cannot give anyone 2F + 1 = 3 neighbors besides... n - 1 = 3 is enough
    let small = ok
        .replace("n = 10", "n = 5")
        .replace(
            "w0 = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]",
            "w0 = 1.0",
        )
        .replace(
            "h = [1.0, 0.2, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]",
            "h = 1.0",
        );
    let (field, _, _) = invalid_parts(Scenario::from_toml_str(&small, "f.toml", None).unwrap_err());
    assert_eq!(field, "control.resilient_f");
}
