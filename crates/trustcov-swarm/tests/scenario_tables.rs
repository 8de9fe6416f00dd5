//! Which scenario tables the swarm carries: each one it runs equals the
//! global simulator (an independent truth: one process that sees every
//! robot) at every step; each one it cannot carry yet is refused, naming the
//! table, instead of being run as something else.

use trustcov::simulation::{Overrides, Scenario};
use trustcov_swarm::config::{FaultsSpec, SwarmScenario, SwarmSpec};
use trustcov_swarm::memory::MemorySwarm;

/// paper-a with `from` replaced by `to`, run for `t_end` seconds.
fn paper_a_with(from: &str, to: &str, t_end: f64) -> Scenario {
    let text = Scenario::builtin_toml("paper-a").unwrap();
    assert!(text.contains(from));
    let mut s = Scenario::from_toml_str(&text.replace(from, to), "test.toml", None).unwrap();
    s.apply_overrides(&Overrides {
        t_end: Some(t_end),
        ..Default::default()
    })
    .unwrap();
    s
}

fn refusal(s: Scenario) -> String {
    match SwarmScenario::new(s, SwarmSpec::default(), FaultsSpec::default()) {
        Ok(_) => panic!("the swarm accepted a table it cannot carry"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn adversaries_are_refused_naming_the_table() {
    for kind in [
        "kind = \"constant\"\nvalue = 5.0",
        "kind = \"inflate\"\noffset = 1.0",
        "kind = \"weight-grab\"\nrate = 0.05",
    ] {
        let s = paper_a_with(
            "[integration]",
            &format!("[[adversary]]\nrobot = 3\n{kind}\n\n[integration]"),
            1.0,
        );
        let e = refusal(s);
        assert!(e.contains("[[adversary]]") && e.contains("robot 3"), "{e}");
    }
}

#[test]
fn noisy_and_drifting_sensors_are_refused_naming_the_table() {
    for (table, model) in [
        ("[sensor]\nmodel = \"noisy\"\nsigma = 0.05", "noisy"),
        (
            "[sensor]\nmodel = \"drift\"\n[[sensor.drift]]\nrobot = 1\nstep = { t = 0.5, h = 0.5 }",
            "drift",
        ),
    ] {
        let s = paper_a_with("[integration]", &format!("{table}\n\n[integration]"), 1.0);
        let e = refusal(s);
        assert!(e.contains("[sensor]") && e.contains(model), "{e}");
    }
}

/// The swarm in memory against the simulator's own loop, every step.
fn assert_equals_the_simulator(s: Scenario) {
    let sc = SwarmScenario::new(s, SwarmSpec::default(), FaultsSpec::default()).unwrap();
    let setup = sc.setup.clone();
    let mut swarm = MemorySwarm::new(sc, 1);
    let sim = &setup.simulator;
    let mut truth = setup.initial.clone();
    for k in 0..setup.steps {
        let e = sim.evaluate(&truth);
        setup.advance(&mut truth, &e);
        swarm.step();
        let got = swarm.state();
        for i in 0..truth.len() {
            let d = got.positions[i]
                .distance(truth.positions[i])
                .max((got.weights[i] - truth.weights[i]).abs());
            assert!(d < 1e-9, "step {}, robot {i}: deviation {d}", k + 1);
        }
    }
}

#[test]
fn the_power_sensor_and_the_resilient_law_run_as_in_the_simulator() {
    assert_equals_the_simulator(paper_a_with(
        "[integration]",
        "[sensor]\nmodel = \"power\"\nexponent = 3.0\n\n[integration]",
        2.0,
    ));
    assert_equals_the_simulator(paper_a_with("law = \"point\"", "law = \"resilient\"", 2.0));
    assert_equals_the_simulator(paper_a_with("law = \"point\"", "law = \"boundary\"", 2.0));
}
