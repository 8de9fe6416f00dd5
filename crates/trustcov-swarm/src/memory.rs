//! A whole swarm in one process over the in-memory bus, in sync mode: the
//! deterministic reference for tests (same scenario and fault seed, same
//! bytes).
//!
//! One step is two rounds. State round: every robot publishes its state; the
//! bus delivers; every robot reads its inbox (the end of the round is the
//! timeout: a state that has not arrived is missing for this step, and the
//! robot uses the last one it heard). Readings round: every robot builds and
//! certifies its cell and publishes its readings message to its neighbors (and near
//! neighbors); the bus
//! delivers; every robot reads, updates (eqs. 8, 14/9) and takes its Euler
//! step.

use crate::config::SwarmScenario;
use crate::keys::generate_team;
use crate::protocol::{Sealer, Verifier};
use crate::records::{Collected, RobotReport, SwarmReport};
use crate::robot::Robot;
use crate::transport::{MemoryBus, MemoryEndpoint, Transport};
use std::sync::Arc;
use trustcov::simulation::SwarmState;

/// A swarm of [`Robot`]s on one [`MemoryBus`].
#[derive(Debug)]
pub struct MemorySwarm {
    /// The robots, by id.
    pub robots: Vec<Robot>,
    endpoints: Vec<MemoryEndpoint>,
    /// The bus (exposed so tests can inject traffic).
    pub bus: MemoryBus,
    scenario: Arc<SwarmScenario>,
}

impl MemorySwarm {
    /// The swarm of `scenario`, with keys from `key_seed` and the bus's loss
    /// and delay from `[faults]`.
    pub fn new(scenario: SwarmScenario, key_seed: u64) -> Self {
        let scenario = Arc::new(scenario);
        let n = scenario.setup.initial.len();
        let (team, keys) = generate_team(&scenario.swarm.team, n, key_seed);
        let f = &scenario.faults;
        let bus = MemoryBus::new(n, f.loss, f.delay_steps, f.seed);
        let robots = (0..n)
            .map(|i| {
                Robot::new(
                    i,
                    scenario.clone(),
                    Sealer::new(&team.name, i as u32, keys[i].clone(), 0),
                    Verifier::new(team.clone()),
                )
            })
            .collect();
        let endpoints = (0..n).map(|i| bus.endpoint(i)).collect();
        MemorySwarm {
            robots,
            endpoints,
            bus,
            scenario,
        }
    }

    /// The global state assembled from the robots.
    pub fn state(&self) -> SwarmState {
        let r0 = &self.robots[0];
        SwarmState {
            t: r0.t,
            step: r0.step,
            positions: self.robots.iter().map(|r| r.position).collect(),
            weights: self.robots.iter().map(|r| r.weight).collect(),
            health: self.scenario.setup.initial.health.clone(),
            flow: None,
        }
    }

    /// One step of every robot (two rounds).
    pub fn step(&mut self) {
        for (r, ep) in self.robots.iter_mut().zip(&mut self.endpoints) {
            let m = r.state_message();
            ep.publish_state(m);
        }
        self.bus.end_round();
        for (r, ep) in self.robots.iter_mut().zip(&mut self.endpoints) {
            r.drain(ep);
            let (to, m) = r.build_cell(false);
            for &j in &to {
                ep.publish_reading(j, m.clone());
            }
        }
        self.bus.end_round();
        for (r, ep) in self.robots.iter_mut().zip(&mut self.endpoints) {
            r.drain(ep);
            r.finish_step(true);
        }
    }

    /// Runs every step of the scenario; the state at every step (0 included).
    pub fn run(&mut self) -> Vec<Collected> {
        let n = self.robots.len();
        let mut out = vec![Collected {
            state: self.state(),
            alive: vec![true; n],
        }];
        while !self.robots[0].finished() {
            self.step();
            out.push(Collected {
                state: self.state(),
                alive: vec![true; n],
            });
        }
        out
    }

    /// The counters of every robot.
    pub fn report(&self) -> SwarmReport {
        let mut r = SwarmReport {
            mode: "sync".into(),
            transport: "memory".into(),
            team: self.scenario.swarm.team.clone(),
            robots: self
                .robots
                .iter()
                .map(|r| RobotReport {
                    robot: r.id,
                    counts: r.verifier.counts,
                    stats: r.stats,
                    crashed: false,
                    crashed_at: None,
                    restarts: 0,
                    absent: Vec::new(),
                    seconds: 0.0,
                })
                .collect(),
            ..SwarmReport::default()
        };
        r.total_up();
        r
    }
}
