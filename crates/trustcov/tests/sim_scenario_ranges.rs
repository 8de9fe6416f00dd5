//! The scenario ranges the README documents, checked at both ends: at each
//! limit the input is accepted and the result is what a closed form or an
//! equivalent scenario says; just past it the input is refused with the field
//! (and line) named. Also the values a scenario file could carry that would
//! be silently ignored (a second distribution, a parameter of another law),
//! which are refused instead.

mod common;

use common::{controller_refusal, invalid_parts, rel};
use trustcov::density::DensitySpec;
use trustcov::model::TrustLaw;
use trustcov::simulation::{run, Overrides, Scenario};
use trustcov::ConvexPolygon;

fn paper_a_with(from: &str, to: &str) -> String {
    let text = Scenario::builtin_toml("paper-a").unwrap();
    assert!(text.contains(from), "paper-a has no `{from}`");
    text.replace(from, to)
}

fn line_of(text: &str, start: &str) -> usize {
    text.lines()
        .position(|l| l.trim_start().starts_with(start))
        .expect("the key is in the text")
        + 1
}

fn refused(text: &str) -> (String, Option<usize>, String) {
    invalid_parts(Scenario::from_toml_str(text, "test.toml", None).expect_err("refused"))
}

// --- distributions -------------------------------------------------------

#[test]
fn a_distribution_with_both_uniform_and_normal_is_refused_naming_the_line() {
    let text = paper_a_with(
        "h = [1.0, 0.2, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]",
        "h = { uniform = [0.0, 1.0], normal = { mean = 1.0, sd = 0.1 } }",
    );
    let e = Scenario::from_toml_str(&text, "test.toml", None)
        .expect_err("both distributions are refused")
        .to_string();
    assert!(e.contains("not both"), "{e}");
    assert!(
        e.contains(&format!("line {}", line_of(&text, "h = {"))),
        "{e}"
    );
}

#[test]
fn a_distribution_without_uniform_or_normal_is_refused() {
    let text = paper_a_with(
        "w0 = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]",
        "w0 = {}",
    );
    let e = Scenario::from_toml_str(&text, "test.toml", None)
        .expect_err("an empty distribution is refused")
        .to_string();
    assert!(e.contains("uniform") && e.contains("normal"), "{e}");
}

#[test]
fn each_distribution_alone_is_drawn_from_its_own_parameters() {
    for (table, lo, hi) in [
        ("{ uniform = [0.25, 0.5] }", 0.25, 0.5),
        (
            "{ normal = { mean = 0.6, sd = 0.2, min = 0.55, max = 0.65 } }",
            0.55,
            0.65,
        ),
    ] {
        let text = paper_a_with(
            "h = [1.0, 0.2, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]",
            &format!("h = {table}"),
        );
        let s = Scenario::from_toml_str(&text, "test.toml", None).unwrap();
        let h = s.prepare().unwrap().initial.health;
        assert!(h.iter().all(|&x| (lo..=hi).contains(&x)), "{table}: {h:?}");
        assert!(
            h.windows(2).any(|p| p[0] != p[1]),
            "{table} drew one value: {h:?}"
        );
    }
}

// --- parameters of another law -------------------------------------------

#[test]
fn momentum_under_another_law_is_refused_naming_the_line() {
    let ((field, line, message), at) =
        controller_refusal("law = \"point\"\nmomentum = 0.5", "momentum");
    assert_eq!(field, "control.momentum");
    assert_eq!(line, Some(at));
    assert!(
        message.contains("heavy-ball") && message.contains("point"),
        "{message}"
    );
}

#[test]
fn resilient_f_under_another_law_is_refused_naming_the_line() {
    let ((field, line, message), at) =
        controller_refusal("law = \"boundary\"\nresilient_f = 2", "resilient_f");
    assert_eq!(field, "control.resilient_f");
    assert_eq!(line, Some(at));
    assert!(
        message.contains("resilient") && message.contains("boundary"),
        "{message}"
    );
}

#[test]
fn default_parameters_of_other_laws_are_accepted_and_files_written_by_trustcov_read_back() {
    // `to_toml` writes `resilient_f` always; what trustcov writes must load.
    for controller in [
        "law = \"point\"\nresilient_f = 1\nmomentum = 0.9",
        "law = \"heavy-ball\"\nmomentum = 0.5",
        "law = \"resilient\"\nresilient_f = 2",
    ] {
        let text = paper_a_with("law = \"point\"", controller);
        let s = Scenario::from_toml_str(&text, "test.toml", None)
            .unwrap_or_else(|e| panic!("{controller}: {e}"));
        Scenario::from_toml_str(&s.to_toml(), "again.toml", None)
            .unwrap_or_else(|e| panic!("{controller}, written back: {e}"));
    }
}

#[test]
fn another_law_chosen_later_may_leave_the_files_parameters_unused() {
    let text = paper_a_with("law = \"point\"", "law = \"heavy-ball\"\nmomentum = 0.5");
    let mut s = Scenario::from_toml_str(&text, "test.toml", None).unwrap();
    s.apply_overrides(&Overrides {
        law: Some(TrustLaw::Point),
        ..Overrides::default()
    })
    .expect("--law point over a heavy-ball file is the user's explicit choice");
}

// --- sensor drift ----------------------------------------------------------

fn creep_scenario(rate: f64, t_end: f64) -> String {
    paper_a_with(
        "[integration]",
        &format!(
            "[sensor]\nmodel = \"drift\"\n[[sensor.drift]]\nrobot = 1\ncreep = {{ rate = {rate:e}, from = 0.0, min = 0.0 }}\n\n[integration]"
        ),
    )
    .replace("t_end = 100.0", &format!("t_end = {t_end:?}"))
    .replace("dt = 0.01", "dt = 0.5")
}

#[test]
fn a_creep_that_stays_within_the_health_limit_gives_the_closed_form_health() {
    // Robot 1 starts at h = 0.2; by t_end = 10 s a rate of 9.9e16/s takes it
    // to 0.2 + 9.9e17, inside |h| <= 1e18.
    let rate = 9.9e16;
    let s = Scenario::from_toml_str(&creep_scenario(rate, 10.0), "test.toml", None).unwrap();
    let out = run(&s.prepare().unwrap(), &mut |_, _| {});
    let h = out.summary.final_state.h[1];
    assert!(rel(h, 0.2 + rate * 10.0) < 1e-15, "h = {h}");
    assert!(out.summary.final_state.h.iter().all(|x| x.abs() <= 1e18));
}

#[test]
fn a_creep_that_passes_the_health_limit_by_t_end_is_refused() {
    let text = creep_scenario(1e17, 100.0);
    let (field, line, message) = refused(&text);
    assert_eq!(field, "sensor.drift[0].creep");
    assert_eq!(line, Some(line_of(&text, "creep")));
    assert!(
        message.contains("1e18") && message.contains("t_end"),
        "{message}"
    );
    // The same creep is fine for a short run, and refused again when the run
    // is lengthened from the command line.
    let mut s = Scenario::from_toml_str(&creep_scenario(1e17, 5.0), "test.toml", None).unwrap();
    let e = s
        .apply_overrides(&Overrides {
            t_end: Some(100.0),
            ..Overrides::default()
        })
        .expect_err("t_end = 100 takes h past 1e18");
    assert!(e.to_string().contains("creep"), "{e}");
}

// --- density ---------------------------------------------------------------

/// paper-a, 50 steps, with the density `value` and the weight gain `k_w`.
fn scaled_paper_a(value: f64, k_w: f64) -> String {
    paper_a_with("value = 1.0", &format!("value = {value:e}"))
        .replace("k_w = 1.0", &format!("k_w = {k_w:e}"))
        .replace("t_end = 100.0", "t_end = 0.5")
}

#[test]
fn the_density_limits_are_exact_when_k_w_scales_with_the_density() {
    // Positions follow centroids (independent of phi's scale) and the trust
    // laws move w at k_w / mass: scaling phi and k_w together changes
    // nothing but the masses, which scale exactly.
    let reference = run(
        &Scenario::from_toml_str(&scaled_paper_a(1.0, 1.0), "ref", None)
            .unwrap()
            .prepare()
            .unwrap(),
        &mut |_, _| {},
    );
    for v in [1e100, 1e-100] {
        let s = Scenario::from_toml_str(&scaled_paper_a(v, v), "scaled", None)
            .unwrap_or_else(|e| panic!("{v}: {e}"));
        let out = run(&s.prepare().unwrap(), &mut |_, _| {});
        let (a, b) = (&out.summary.final_state, &reference.summary.final_state);
        for i in 0..a.p.len() {
            for k in 0..2 {
                assert!((a.p[i][k] - b.p[i][k]).abs() < 1e-9, "{v}: p[{i}]");
            }
            assert!(
                (a.w[i] - b.w[i]).abs() < 1e-9,
                "{v}: w[{i}] {} vs {}",
                a.w[i],
                b.w[i]
            );
            assert!(rel(a.mass[i], v * b.mass[i]) < 1e-9, "{v}: mass[{i}]");
        }
    }
}

#[test]
fn a_density_just_past_its_limits_is_refused_with_a_hint_that_names_k_w() {
    let (field, _, message) = refused(&scaled_paper_a(1.01e100, 1.0));
    assert_eq!(field, "density.value");
    assert!(message.contains("at most 1e100"), "{message}");
    // Every value within range, but a mean over Q past either limit: the
    // refusal says how to rescale without changing the weights' rate.
    let over = paper_a_with(
        "kind = \"uniform\"\nvalue = 1.0",
        "kind = \"gaussian-mixture\"\nfloor = 1e100\ncomponents = [ { mean = [5.0, 5.0], sigma = 3.0, amplitude = 1e100 } ]",
    );
    for text in [over, scaled_paper_a(0.99e-100, 1.0)] {
        let (field, _, message) = refused(&text);
        assert!(field.starts_with("density"), "{field}");
        assert!(message.contains("k_w"), "{message}");
        assert!(!message.contains("only its shape"), "{message}");
    }
}

fn gaussian_density(sigma: &str) -> String {
    format!(
        "kind = \"gaussian-mixture\"\nfloor = 0.5\ncomponents = [ {{ mean = [5.0, 5.0], sigma = {sigma}, amplitude = 2.0 }} ]"
    )
}

#[test]
fn a_gaussian_sigma_at_the_coordinate_limit_is_exact_and_past_it_is_refused_as_too_large() {
    // sigma = 1e9 over a 10 x 10 box: phi = 0.5 + 2 exp(-r^2 / 2e18), flat to
    // 1e-16, so the mass is 2.5 * 100.
    let q = ConvexPolygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap();
    let spec: DensitySpec = toml::from_str(&gaussian_density("1e9")).unwrap();
    let d = spec.build(&q, None).expect("sigma = 1e9 is accepted");
    let mass = d.moments(q.vertices(), q.vertices()[0]).mass;
    assert!(rel(mass, 250.0) < 1e-12, "mass {mass}");
    for sigma in ["1.01e9", "1e200"] {
        let spec: DensitySpec = toml::from_str(&gaussian_density(sigma)).unwrap();
        let e = spec.build(&q, None).expect_err("refused").to_string();
        assert!(
            e.contains("at most 1e9") && !e.contains("positive"),
            "{sigma}: {e}"
        );
        let text = paper_a_with("kind = \"uniform\"\nvalue = 1.0", &gaussian_density(sigma));
        let (field, _, message) = refused(&text);
        assert_eq!(field, "density.components[0].sigma", "{message}");
        assert!(message.contains("at most 1e9"), "{message}");
    }
}

// --- steps -----------------------------------------------------------------

#[test]
fn a_billion_steps_are_accepted_and_one_more_is_refused() {
    let at = paper_a_with("t_end = 100.0", "t_end = 10000000.0");
    let s = Scenario::from_toml_str(&at, "test.toml", None).expect("1e9 steps are accepted");
    assert_eq!(s.steps(), 1_000_000_000);
    let past = paper_a_with("t_end = 100.0", "t_end = 10000000.01");
    let (field, _, message) = refused(&past);
    assert_eq!(field, "integration.t_end");
    assert!(message.contains("1e9"), "{message}");
}

// --- what converged means --------------------------------------------------

#[test]
fn the_convergence_text_says_that_fixed_weights_never_reach_a_consensus() {
    let s = Scenario::from_toml_str(
        &paper_a_with("law = \"point\"", "law = \"fixed\"").replace("t_end = 100.0", "t_end = 1.0"),
        "test.toml",
        None,
    )
    .unwrap();
    let out = run(&s.prepare().unwrap(), &mut |_, _| {});
    let text = out.summary.metrics.convergence_text(TrustLaw::Fixed);
    assert!(text.contains("never reaches a consensus"), "{text}");
    assert!(text.starts_with("positions no"), "{text}");
    let m = &out.summary.metrics;
    assert!(
        m.w_minus_h_spread_final > 0.5,
        "paper-a's fixed weights keep w - h apart"
    );
}

// --- per-robot overrides ---------------------------------------------------

#[test]
fn a_robot_listed_twice_in_an_override_is_refused_naming_it() {
    let text = format!(
        "{}\n[[robots.set]]\nrobots = [1, 1]\nh = 0.3\n",
        Scenario::builtin_toml("paper-a").unwrap()
    );
    let (field, line, message) = refused(&text);
    assert_eq!(field, "robots.set[0].robots");
    assert_eq!(line, Some(line_of(&text, "robots = [1, 1]")));
    assert!(message.contains("robot 1 twice"), "{message}");
}

#[test]
fn an_override_that_sets_nothing_names_its_table_without_a_trailing_dot() {
    let text = format!(
        "{}\n[[robots.set]]\nrobot = 1\n",
        Scenario::builtin_toml("paper-a").unwrap()
    );
    let (field, _, message) = refused(&text);
    assert_eq!(field, "robots.set[0]");
    assert!(message.contains("sets nothing"), "{message}");
}

#[test]
fn a_health_step_at_t_zero_holds_from_the_initial_state_on() {
    let text = paper_a_with(
        "[integration]",
        "[sensor]\nmodel = \"drift\"\n[[sensor.drift]]\nrobot = 1\nstep = { t = 0.0, h = 0.7 }\n\n[integration]",
    )
    .replace("t_end = 100.0", "t_end = 0.05");
    let s = Scenario::from_toml_str(&text, "test.toml", None).unwrap();
    let setup = s.prepare().unwrap();
    assert_eq!(setup.initial.health[1], 0.7);
    let out = run(&setup, &mut |_, _| {});
    assert_eq!(out.summary.initial.h[1], 0.7);
    assert_eq!(out.summary.final_state.h[1], 0.7);
}
