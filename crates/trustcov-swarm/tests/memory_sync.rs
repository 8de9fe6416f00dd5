//! The in-memory swarm against the global simulator (an independent truth:
//! one process that sees every robot).

use trustcov::simulation::{Overrides, Scenario};
use trustcov_swarm::config::{FaultsSpec, SwarmScenario, SwarmSpec};
use trustcov_swarm::memory::MemorySwarm;

fn paper_a(t_end: f64) -> Scenario {
    let mut s = Scenario::builtin("paper-a").unwrap();
    s.apply_overrides(&Overrides {
        t_end: Some(t_end),
        ..Default::default()
    })
    .unwrap();
    s
}

/// 10 robots, 2,000 steps, no faults: every step equals the simulator's to 1e-9.
#[test]
fn sync_swarm_equals_the_simulator_at_every_step() {
    let s = paper_a(20.0);
    let sc = SwarmScenario::new(s, SwarmSpec::default(), FaultsSpec::default()).unwrap();
    let setup = sc.setup.clone();
    let mut swarm = MemorySwarm::new(sc, 1);
    let sim = &setup.simulator;
    let mut truth = setup.initial.clone();
    let mut worst = 0.0f64;
    for k in 0..setup.steps {
        // The time loop of `trustcov::simulation::run`.
        let e = sim.evaluate(&truth);
        setup.advance(&mut truth, &e);
        swarm.step();
        let got = swarm.state();
        assert_eq!(got.step, k + 1);
        for i in 0..truth.len() {
            worst = worst
                .max(got.positions[i].distance(truth.positions[i]))
                .max((got.weights[i] - truth.weights[i]).abs());
        }
        assert!(worst < 1e-9, "step {}: deviation {worst}", k + 1);
    }
    assert_eq!(setup.steps, 2000);
    let report = swarm.report();
    assert_eq!(report.uncertified_cells, 0);
    assert_eq!(report.missing_readings, 0);
    assert_eq!(
        report.total.rejected_bad_signature + report.total.rejected_replay,
        0
    );
    eprintln!("max deviation over 2000 steps: {worst:e}");
}

/// 20 % of all messages lost (seeded): the swarm still converges on paper-a
/// by t = 100 s, judged against the global diagram of its final state. The
/// step is 0.1 s (1,000 steps; k_p dt = 0.1) to keep the test short: every
/// message is signed and verified.
#[test]
fn sync_swarm_converges_with_twenty_percent_loss() {
    let mut s = paper_a(100.0);
    s.apply_overrides(&Overrides {
        dt: Some(0.1),
        ..Default::default()
    })
    .unwrap();
    let faults = FaultsSpec {
        loss: 0.2,
        seed: 7,
        ..Default::default()
    };
    let sc = SwarmScenario::new(s, SwarmSpec::default(), faults).unwrap();
    let setup = sc.setup.clone();
    let mut swarm = MemorySwarm::new(sc, 2);
    let steps = swarm.run();
    let last = steps.last().unwrap();
    assert_eq!(last.state.step, 1_000);
    let e = setup.simulator.evaluate(&last.state);
    let spread = last.state.w_minus_h_spread();
    let dist = e.max_centroid_distance(&last.state.positions);
    let (sent, lost) = swarm.bus.traffic();
    let frac = lost as f64 / sent as f64;
    eprintln!("loss {frac:.4}: spread {spread:e}, max |p - C| {dist:e}");
    assert!((frac - 0.2).abs() < 0.01, "lost fraction {frac}");
    assert!(spread < 1e-2, "w - h spread {spread}");
    assert!(dist < 1e-2, "max |p - C| {dist}");
    let r = swarm.report();
    assert!(r.stale_states > 0 && r.missing_readings > 0);
}

/// The same faulty run twice gives the same states (seeded loss).
#[test]
fn faulty_memory_runs_are_reproducible() {
    let run = || {
        let s = paper_a(2.0);
        let faults = FaultsSpec {
            loss: 0.3,
            delay_steps: 1,
            seed: 3,
            ..Default::default()
        };
        let sc = SwarmScenario::new(s, SwarmSpec::default(), faults).unwrap();
        MemorySwarm::new(sc, 5).run()
    };
    assert_eq!(run(), run());
}

/// A limited communication range: robots hear only robots within it, and
/// every cell the robots certified equals the global diagram's cell.
#[test]
fn certified_cells_with_limited_range_equal_the_global_cells() {
    let s = paper_a(1.0);
    let swarm_spec = SwarmSpec {
        comm_range: Some(6.0),
        ..Default::default()
    };
    let sc = SwarmScenario::new(s, swarm_spec, FaultsSpec::default()).unwrap();
    let setup = sc.setup.clone();
    let mut swarm = MemorySwarm::new(sc, 1);
    let truth = setup.simulator.evaluate(&swarm.state()).diagram;
    swarm.step();
    let r = swarm.report();
    let radii: Vec<f64> = r
        .robots
        .iter()
        .map(|x| x.stats.max_required_radius)
        .collect();
    // Some cells were provable with this range and some not.
    assert!(
        r.uncertified_cells > 0 && r.uncertified_cells < 10,
        "{} {radii:?}",
        r.uncertified_cells
    );
    for robot in &swarm.robots {
        let (mine, global) = (robot.cell().area(), truth.cell(robot.id).area());
        if robot.last_certified {
            assert!(
                (mine - global).abs() < 1e-9,
                "robot {}: {mine} vs {global}",
                robot.id
            );
        } else {
            assert!(mine >= global - 1e-9);
        }
    }
}

/// Forged, unknown-sender and replayed messages injected on the bus are all
/// rejected and counted; the run still equals the run without them.
#[test]
fn forged_and_replayed_messages_are_rejected() {
    use trustcov_swarm::keys::generate_team;
    use trustcov_swarm::protocol::{Body, Sealer};
    let make = || {
        let sc =
            SwarmScenario::new(paper_a(0.2), SwarmSpec::default(), FaultsSpec::default()).unwrap();
        MemorySwarm::new(sc, 1)
    };
    let mut honest = make();
    let truth = honest.run();
    let mut attacked = make();
    let (_, outsider) = generate_team("trustcov", 1, 99);
    let mut forger = Sealer::new("trustcov", 3, outsider[0].clone(), 1 << 40);
    let mut stranger = Sealer::new("trustcov", 42, outsider[0].clone(), 0);
    let body = Body::State {
        step: 0,
        t: 0.0,
        position: [5.0, 5.0],
        weight: 50.0,
    };
    let mut states = vec![attacked.state()];
    attacked.bus.start_tap();
    let mut previous: Vec<(usize, Vec<u8>)> = Vec::new();
    for _ in 0..20 {
        for to in 0..10 {
            attacked.bus.inject(to, forger.seal(body.clone()));
            attacked.bus.inject(to, stranger.seal(body.clone()));
        }
        // Replay, to each robot, the first message it got in the last step.
        for to in 0..10 {
            if let Some((_, m)) = previous.iter().find(|(k, _)| *k == to) {
                attacked.bus.inject(to, m.clone());
            }
        }
        attacked.step();
        previous = attacked.bus.take_tapped();
        states.push(attacked.state());
    }
    for (a, b) in states.iter().zip(&truth) {
        assert_eq!(a, &b.state);
    }
    let r = attacked.report();
    assert_eq!(r.total.rejected_bad_signature, 200);
    assert_eq!(r.total.rejected_unknown_sender, 200);
    assert_eq!(r.total.rejected_replay, 19 * 10);
}
