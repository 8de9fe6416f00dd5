//! The `robot` subcommand: one robot as its own process over Zenoh.
//!
//! Sync mode, one step: publish the state of step k; wait until the state of
//! step k of every robot that is not gone has arrived (or the round timeout:
//! the missing ones are used with their last state, and the cell is counted
//! uncertified); build and certify the cell; publish one reading per heard
//! robot; wait for the readings of the cell's neighbors (or the timeout: their
//! edges are dropped for this step); update and take the Euler step.
//!
//! Async mode: every `1 / rate` seconds of the robot's own clock, the same
//! step with the latest states and readings it has, without waiting.
//!
//! A robot whose liveliness token disappears (its process died) is gone: it
//! is no longer waited for nor used, so its area goes to the others.

use crate::config::{Mode, SwarmScenario};
use crate::keys::{load_key, Team};
use crate::protocol::{RejectCounts, Sealer, Verifier};
use crate::robot::{Robot, RobotStats};
use crate::transport::Transport;
use crate::zenoh_transport::{check_endpoint, ZenohTransport};
use crate::{input, SwarmError};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The options of one robot process.
#[derive(Clone, Debug)]
pub struct NodeOptions {
    /// Scenario name or file.
    pub scenario: String,
    /// Robot id.
    pub id: usize,
    /// Secret key file.
    pub key: PathBuf,
    /// Team file.
    pub team: PathBuf,
    /// The router's endpoint.
    pub endpoint: String,
    /// Accept a non-loopback endpoint.
    pub allow_remote: bool,
    /// Overrides `[swarm] mode`.
    pub mode: Option<Mode>,
    /// Where to write the final report (JSON).
    pub report: Option<PathBuf>,
    /// How long to wait for the whole team at the start.
    pub startup_timeout: Duration,
}

/// What a robot process reports at the end.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NodeReport {
    /// Robot id.
    pub robot: usize,
    /// Message checks.
    pub counts: RejectCounts,
    /// Cell and message statistics.
    pub stats: RobotStats,
    /// Messages published.
    pub sent: u64,
    /// Messages dropped by the injected loss.
    pub lost: u64,
    /// Wall-clock seconds of the stepping loop.
    pub seconds: f64,
}

/// Everything a robot needs, checked before any network activity.
pub struct Prepared {
    scenario: Arc<SwarmScenario>,
    team: Team,
    key: ed25519_dalek::SigningKey,
    options: NodeOptions,
}

/// Checks the options: scenario, id, key file, team file (which must list
/// this robot's public key at its id), endpoint.
pub fn prepare(options: NodeOptions) -> Result<Prepared, SwarmError> {
    let scenario = SwarmScenario::load(&options.scenario)?;
    let n = scenario.setup.initial.len();
    if options.id >= n {
        return Err(input(format!(
            "--id {}: out of range (the scenario has {n} robots, ids 0..{})",
            options.id,
            n - 1
        )));
    }
    let team = Team::load(&options.team)?;
    let key = load_key(&options.key)?;
    if team.members.len() != n {
        return Err(input(format!(
            "team file {}: lists {} robots, the scenario has {n}",
            options.team.display(),
            team.members.len()
        )));
    }
    if team.members[options.id] != key.verifying_key() {
        return Err(input(format!(
            "team file {} does not list the key {} as robot {}",
            options.team.display(),
            options.key.display(),
            options.id
        )));
    }
    check_endpoint(&options.endpoint, options.allow_remote)?;
    Ok(Prepared {
        scenario: Arc::new(scenario),
        team,
        key,
        options,
    })
}

/// A sequence number start above any a previous run of this robot used:
/// microseconds since the epoch (a restarted robot is not taken for a replay).
pub fn first_seq() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_micros() as u64)
        .unwrap_or(0)
}

/// Runs the robot to the end of the scenario; returns its report.
pub fn run(p: Prepared) -> Result<NodeReport, SwarmError> {
    let o = &p.options;
    let id = o.id;
    let n = p.scenario.setup.initial.len();
    let mode = o.mode.unwrap_or(p.scenario.swarm.mode);
    let mut transport =
        ZenohTransport::connect(&p.team.name, id as u32, &o.endpoint, &p.scenario.faults)?;
    let sealer = Sealer::new(&p.team.name, id as u32, p.key.clone(), first_seq());
    let mut robot = Robot::new(
        id,
        p.scenario.clone(),
        sealer,
        Verifier::new(p.team.clone()),
    );

    // Wait for the whole team's liveliness tokens.
    let mut alive = vec![false; n];
    alive[id] = true;
    let start_deadline = Instant::now() + o.startup_timeout;
    while !alive.iter().all(|&a| a) {
        if Instant::now() >= start_deadline {
            transport.close();
            return Err(SwarmError::Runtime(format!(
                "robot {id}: the team did not assemble within {:?} (missing: {:?})",
                o.startup_timeout,
                (0..n).filter(|&j| !alive[j]).collect::<Vec<_>>()
            )));
        }
        if let Some(m) = transport.receive(Some(Instant::now() + Duration::from_millis(20))) {
            robot.receive(&m);
        }
        for (j, up) in transport.take_alive_events() {
            if (j as usize) < n {
                alive[j as usize] = up;
            }
        }
    }
    let round = Duration::from_millis(p.scenario.swarm.round_timeout_ms);
    let t0 = Instant::now();
    match mode {
        Mode::Sync => {
            while !robot.finished() {
                let m = robot.state_message();
                transport.publish_state(m);
                wait_for(&mut robot, &mut transport, round, |r| {
                    r.missing_states().is_empty()
                });
                for (to, m) in robot.build_cell(false) {
                    transport.publish_reading(to, m);
                }
                wait_for(&mut robot, &mut transport, round, |r| {
                    r.missing_readings().is_empty()
                });
                robot.finish_step(true);
            }
        }
        Mode::Async => {
            let period = Duration::from_secs_f64(1.0 / p.scenario.swarm.rate);
            let mut next = Instant::now();
            while !robot.finished() {
                let m = robot.state_message();
                transport.publish_state(m);
                pump(&mut robot, &mut transport, None);
                for (to, m) in robot.build_cell(true) {
                    transport.publish_reading(to, m);
                }
                pump(&mut robot, &mut transport, None);
                robot.finish_step(false);
                next += period;
                pump(&mut robot, &mut transport, Some(next));
            }
        }
    }
    let seconds = t0.elapsed().as_secs_f64();
    // The final state, then stay a moment so that slower robots get this
    // robot's last messages and the launcher its final state.
    let m = robot.state_message();
    transport.publish_state(m);
    transport.flush_all(Duration::from_secs(2));
    pump(
        &mut robot,
        &mut transport,
        Some(Instant::now() + Duration::from_millis(300)),
    );
    let report = NodeReport {
        robot: id,
        counts: robot.verifier.counts,
        stats: robot.stats,
        sent: transport.sent,
        lost: transport.lost,
        seconds,
    };
    transport.close();
    Ok(report)
}

/// Applies liveliness changes: a robot whose token went away is gone.
fn apply_liveliness(robot: &mut Robot, transport: &mut ZenohTransport) {
    for (j, up) in transport.take_alive_events() {
        let j = j as usize;
        if j < robot.gone.len() && j != robot.id {
            robot.gone[j] = !up;
        }
    }
}

/// Receives until `until` (or, with `None`, whatever has arrived).
fn pump(robot: &mut Robot, transport: &mut ZenohTransport, until: Option<Instant>) {
    loop {
        apply_liveliness(robot, transport);
        match transport.receive(until) {
            Some(m) => {
                robot.receive(&m);
            }
            None => {
                if until.map_or(true, |u| Instant::now() >= u) {
                    return;
                }
            }
        }
    }
}

/// Receives until `done(robot)` or the round timeout.
fn wait_for(
    robot: &mut Robot,
    transport: &mut ZenohTransport,
    timeout: Duration,
    done: impl Fn(&Robot) -> bool,
) {
    let deadline = Instant::now() + timeout;
    loop {
        apply_liveliness(robot, transport);
        if done(robot) {
            return;
        }
        match transport.receive(Some(deadline)) {
            Some(m) => {
                robot.receive(&m);
            }
            None => {
                if Instant::now() >= deadline {
                    apply_liveliness(robot, transport);
                    return;
                }
            }
        }
    }
}

/// Writes the report atomically (temporary file, then rename).
pub fn write_report(path: &std::path::Path, r: &NodeReport) -> Result<(), SwarmError> {
    let tmp = path.with_extension("tmp");
    let text = serde_json::to_string_pretty(r).map_err(|e| SwarmError::Runtime(e.to_string()))?;
    std::fs::write(&tmp, text)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| SwarmError::Runtime(format!("{}: {e}", path.display())))
}
