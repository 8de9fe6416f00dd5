//! The `robot` subcommand: one robot as its own process over Zenoh, or
//! several robots in one process (`--ids`), each on its own thread with its
//! own key, signed messages, inbox, received states and cell: they share only
//! the Zenoh session (one TCP connection to the router), so every robot still
//! decides from what it has received.
//!
//! Sync mode, one step: publish the state of step k; wait until the state of
//! step k of every robot that is not gone has arrived (or the round timeout:
//! the missing ones are used with their last state, and the cell is counted
//! uncertified); build and certify the cell; publish its readings message to
//! its neighbors; wait for the readings of the cell's neighbors (or the timeout: their
//! edges are dropped for this step); update and take the Euler step.
//!
//! Async mode: every `1 / rate` seconds of the robot's own clock, the same
//! step with the latest states and readings it has, without waiting.
//!
//! A robot whose liveliness token disappears (its process died) is gone: it
//! is no longer waited for nor used, so its area goes to the others.
//!
//! Rejoining (a crashed robot restarted with `--resume-state`): the robot
//! starts from its last published position and weight, with sequence
//! numbers above any its previous process used, and does not wait for the
//! whole team: it listens (at most one round timeout) for the team's states,
//! then joins at the step after the newest one it heard (sync: the next
//! round boundary) or at that step (async). Its teammates see its
//! liveliness token reappear, forget its previous life, re-publish their
//! current state (so the newcomer hears the round it must follow) and take
//! it as a candidate from the first step it publishes; in sync mode it
//! enters no cell of a step before the one it joined at, so nobody waits
//! for readings it will never send.

use crate::config::{Mode, SwarmScenario};
use crate::keys::{load_key, Team};
use crate::protocol::{RejectCounts, Sealer, Verifier};
use crate::robot::{Robot, RobotStats};
use crate::transport::Transport;
use crate::zenoh_transport::{check_endpoint, connect_client, ZenohTransport};
use crate::{input, SwarmError};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};
use zenoh::Wait;

/// The options of one robot process.
#[derive(Clone, Debug)]
pub struct NodeOptions {
    /// Scenario name or file.
    pub scenario: String,
    /// The ids of the robots this process hosts (one or more).
    pub ids: Vec<usize>,
    /// Their secret key files, by position in `ids`.
    pub keys: Vec<PathBuf>,
    /// Team file.
    pub team: PathBuf,
    /// The router's endpoint.
    pub endpoint: String,
    /// Accept a non-loopback endpoint.
    pub allow_remote: bool,
    /// Overrides `[swarm] mode`.
    pub mode: Option<Mode>,
    /// Where to write each robot's final report (JSON); `{id}` in the path
    /// is replaced by the robot's id (required with several robots).
    pub report: Option<String>,
    /// How long to wait for the whole team at the start.
    pub startup_timeout: Duration,
    /// A restarted robot's last state (one robot per process only).
    pub resume: Option<PathBuf>,
}

/// The state a restarted robot resumes from (`--resume-state FILE`, JSON),
/// written by the launcher from the last state the robot published.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResumeState {
    /// Where the robot physically stopped.
    #[serde(with = "exact_f64::pair")]
    pub position: [f64; 2],
    /// Its last published weight.
    #[serde(with = "exact_f64")]
    pub weight: f64,
    /// The team's step when the robot was restarted (it joins at this step
    /// or, having heard the team, at the next round boundary).
    pub step: u64,
    /// Every sequence number of its previous processes is below this.
    pub seq_floor: u64,
}

/// Floats of the resume file written as their shortest round-trip decimal
/// strings and read back with `str::parse`, which is exact: serde_json's
/// default number parser may miss the nearest double by one ulp, and a
/// restarted robot must resume from exactly the state it published.
mod exact_f64 {
    use serde::{de::Error, Deserialize, Deserializer, Serializer};

    fn parse<E: Error>(text: &str) -> Result<f64, E> {
        text.parse()
            .map_err(|_| E::custom(format!("`{text}` is not a number")))
    }

    /// Writes `x` as a string.
    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&format!("{x:?}"))
    }

    /// Reads a float written by [`serialize`].
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        parse(&String::deserialize(d)?)
    }

    /// The same for a pair of floats.
    pub mod pair {
        use serde::{Deserialize, Deserializer, Serialize, Serializer};

        /// Writes `[x, y]` as two strings.
        pub fn serialize<S: Serializer>(p: &[f64; 2], s: S) -> Result<S::Ok, S::Error> {
            [format!("{:?}", p[0]), format!("{:?}", p[1])].serialize(s)
        }

        /// Reads a pair written by [`serialize`].
        pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
            let [x, y] = <[String; 2]>::deserialize(d)?;
            Ok([super::parse(&x)?, super::parse(&y)?])
        }
    }
}

impl ResumeState {
    /// Reads and checks a resume file.
    pub fn load(path: &std::path::Path) -> Result<ResumeState, SwarmError> {
        let text = trustcov::io::read_spec_text(path)
            .map_err(|e| input(format!("--resume-state {}: {e}", path.display())))?;
        let r: ResumeState = serde_json::from_str(&text)
            .map_err(|e| input(format!("--resume-state {}: {e}", path.display())))?;
        if !(r.position.iter().all(|x| x.is_finite()) && r.weight.is_finite()) {
            return Err(input(format!(
                "--resume-state {}: position and weight must be finite",
                path.display()
            )));
        }
        Ok(r)
    }

    /// Writes the file atomically.
    pub fn write(&self, path: &std::path::Path) -> Result<(), SwarmError> {
        let tmp = path.with_extension("tmp");
        let text =
            serde_json::to_string_pretty(self).map_err(|e| SwarmError::Runtime(e.to_string()))?;
        std::fs::write(&tmp, text)
            .and_then(|()| std::fs::rename(&tmp, path))
            .map_err(|e| SwarmError::Runtime(format!("{}: {e}", path.display())))
    }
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

/// Everything the robots of a process need, checked before any network
/// activity.
pub struct Prepared {
    scenario: Arc<SwarmScenario>,
    team: Team,
    keys: Vec<ed25519_dalek::SigningKey>,
    resume: Option<ResumeState>,
    options: NodeOptions,
}

/// Parses robot ids: `3`, `0-9` (inclusive) or a list of both, `0-4,7`.
pub fn parse_ids(text: &str) -> Result<Vec<usize>, SwarmError> {
    let bad = |part: &str| {
        input(format!(
            "--ids {text}: `{part}` is not an id or a range like 0-9"
        ))
    };
    let mut ids = Vec::new();
    for part in text.split(',') {
        let part = part.trim();
        match part.split_once('-') {
            Some((a, b)) => {
                let a: usize = a.trim().parse().map_err(|_| bad(part))?;
                let b: usize = b.trim().parse().map_err(|_| bad(part))?;
                if a > b {
                    return Err(bad(part));
                }
                ids.extend(a..=b);
            }
            None => ids.push(part.parse().map_err(|_| bad(part))?),
        }
    }
    let mut sorted = ids.clone();
    sorted.sort_unstable();
    sorted.dedup();
    if sorted.len() != ids.len() {
        return Err(input(format!("--ids {text}: an id is listed twice")));
    }
    Ok(ids)
}

/// The report path of robot `id`: `{id}` in `pattern` replaced.
pub fn report_path(pattern: &str, id: usize) -> PathBuf {
    PathBuf::from(pattern.replace("{id}", &id.to_string()))
}

/// Checks the options: scenario, ids, key files, team file (which must
/// list each robot's public key at its id), endpoint, report path.
pub fn prepare(options: NodeOptions) -> Result<Prepared, SwarmError> {
    let scenario = SwarmScenario::load(&options.scenario)?;
    let n = scenario.setup.initial.len();
    if options.ids.is_empty() {
        return Err(input("no robot id given (--id I or --ids A-B)"));
    }
    if options.keys.len() != options.ids.len() {
        return Err(input(format!(
            "{} ids but {} key files",
            options.ids.len(),
            options.keys.len()
        )));
    }
    if let Some(r) = &options.report {
        if options.ids.len() > 1 && !r.contains("{id}") {
            return Err(input(format!(
                "--report {r}: with several robots the path must contain {{id}}"
            )));
        }
    }
    for &id in &options.ids {
        if id >= n {
            return Err(input(format!(
                "--id {id}: out of range (the scenario has {n} robots, ids 0..{})",
                n - 1
            )));
        }
    }
    let team = Team::load(&options.team)?;
    if team.members.len() != n {
        return Err(input(format!(
            "team file {}: lists {} robots, the scenario has {n}",
            options.team.display(),
            team.members.len()
        )));
    }
    let mut keys = Vec::new();
    for (&id, path) in options.ids.iter().zip(&options.keys) {
        let key = load_key(path)?;
        if team.members[id] != key.verifying_key() {
            return Err(input(format!(
                "team file {} does not list the key {} as robot {id}",
                options.team.display(),
                path.display(),
            )));
        }
        keys.push(key);
    }
    check_endpoint(&options.endpoint, options.allow_remote)?;
    let resume = match &options.resume {
        Some(path) => {
            if options.ids.len() > 1 {
                return Err(input(
                    "--resume-state: one robot per process only (give --id I, not --ids)",
                ));
            }
            let r = ResumeState::load(path)?;
            if !scenario
                .setup
                .environment
                .contains(trustcov::Vec2::new(r.position[0], r.position[1]))
            {
                return Err(input(format!(
                    "--resume-state {}: position {:?} is outside Q",
                    path.display(),
                    r.position
                )));
            }
            Some(r)
        }
        None => None,
    };
    Ok(Prepared {
        scenario: Arc::new(scenario),
        team,
        keys,
        resume,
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

/// Runs the robots of the process to the end of the scenario, one thread
/// each on one shared session; their reports, by position in the ids.
pub fn run(p: Prepared) -> Result<Vec<NodeReport>, SwarmError> {
    let o = &p.options;
    let session = connect_client(&o.endpoint)?;
    let mut hosted = Vec::new();
    for (&id, key) in o.ids.iter().zip(&p.keys) {
        match ZenohTransport::attach(&session, &p.team.name, id as u32, &p.scenario.faults) {
            Ok(t) => hosted.push((id, key.clone(), t)),
            Err(e) => {
                let _ = session.close().wait();
                return Err(e);
            }
        }
    }
    let results: Vec<Result<NodeReport, SwarmError>> = std::thread::scope(|scope| {
        let handles: Vec<_> = hosted
            .into_iter()
            .map(|(id, key, transport)| {
                let p = &p;
                scope.spawn(move || run_robot(p, id, key, transport))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err(SwarmError::Runtime("a robot thread panicked".into())))
            })
            .collect()
    });
    let _ = session.close().wait();
    results.into_iter().collect()
}

/// Runs robot `id` to the end of the scenario on its transport; its report.
fn run_robot(
    p: &Prepared,
    id: usize,
    key: ed25519_dalek::SigningKey,
    mut transport: ZenohTransport,
) -> Result<NodeReport, SwarmError> {
    let o = &p.options;
    let mode = o.mode.unwrap_or(p.scenario.swarm.mode);
    let seq = first_seq().max(p.resume.as_ref().map_or(0, |r| r.seq_floor));
    let sealer = Sealer::new(&p.team.name, id as u32, key, seq);
    let mut robot = Robot::new(
        id,
        p.scenario.clone(),
        sealer,
        Verifier::new(p.team.clone()),
    );
    let round = Duration::from_millis(p.scenario.swarm.round_timeout_ms);
    match &p.resume {
        Some(r) => rejoin_team(&mut robot, &mut transport, r, mode, round),
        None => {
            if let Err(e) = assemble_team(&mut robot, &mut transport, o.startup_timeout) {
                transport.detach();
                return Err(e);
            }
        }
    }
    let t0 = Instant::now();
    match mode {
        Mode::Sync => {
            while !robot.finished() {
                let m = robot.state_message();
                transport.publish_state(m);
                wait_for(&mut robot, &mut transport, round, |r| {
                    r.missing_states().is_empty()
                });
                publish_readings(&mut robot, &mut transport, false);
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
                publish_readings(&mut robot, &mut transport, true);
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
    transport.detach();
    Ok(report)
}

/// Waits for the whole team's liveliness tokens (the start of a run).
fn assemble_team(
    robot: &mut Robot,
    transport: &mut ZenohTransport,
    timeout: Duration,
) -> Result<(), SwarmError> {
    let (id, n) = (robot.id, robot.gone.len());
    let mut alive = vec![false; n];
    alive[id] = true;
    let start_deadline = Instant::now() + timeout;
    while !alive.iter().all(|&a| a) {
        if Instant::now() >= start_deadline {
            return Err(SwarmError::Runtime(format!(
                "robot {id}: the team did not assemble within {timeout:?} (missing: {:?})",
                (0..n).filter(|&j| !alive[j]).collect::<Vec<_>>()
            )));
        }
        receive_some(
            robot,
            transport,
            Some(Instant::now() + Duration::from_millis(20)),
        );
        for (j, up) in transport.take_alive_events() {
            if (j as usize) < n {
                alive[j as usize] = up;
            }
        }
    }
    Ok(())
}

/// A restarted robot joins a running team: it takes its last state, counts
/// as present only the robots whose liveliness token it sees, listens until
/// it hears a state (at most `round`; every robot heard from is present),
/// and joins at the step after the
/// newest heard (sync: its teammates are past building that step's cells,
/// or will skip it there) or at the newest heard (async), never before the
/// launcher's step.
fn rejoin_team(
    robot: &mut Robot,
    transport: &mut ZenohTransport,
    r: &ResumeState,
    mode: Mode,
    round: Duration,
) {
    let id = robot.id;
    for (j, g) in robot.gone.iter_mut().enumerate() {
        *g = j != id;
    }
    let deadline = Instant::now() + round;
    loop {
        for (j, up) in transport.take_alive_events() {
            let j = j as usize;
            if j < robot.gone.len() && j != id {
                robot.gone[j] = !up;
            }
        }
        if robot.newest_heard_step().is_some() || Instant::now() >= deadline {
            break;
        }
        receive_some(robot, transport, Some(deadline));
    }
    // A robot heard from is present, whether or not its liveliness token
    // has been reported yet (the token's history may come after a state).
    for j in 0..robot.gone.len() {
        if j != id && !robot.heard[j].is_empty() {
            robot.gone[j] = false;
        }
    }
    // Whatever else arrives with it (the tokens, the other states), briefly.
    let settle = (Instant::now() + Duration::from_millis(100)).min(deadline.max(Instant::now()));
    while Instant::now() < settle {
        for (j, up) in transport.take_alive_events() {
            let j = j as usize;
            if j < robot.gone.len() && j != id {
                robot.gone[j] = !up;
            }
        }
        receive_some(robot, transport, Some(settle));
    }
    for (j, up) in transport.take_alive_events() {
        let j = j as usize;
        if j < robot.gone.len() && j != id {
            robot.gone[j] = !up;
        }
    }
    let heard = robot.newest_heard_step().map(|s| match mode {
        Mode::Sync => s + 1,
        Mode::Async => s,
    });
    let step = heard.unwrap_or(r.step).max(r.step);
    robot.resume(
        trustcov::Vec2::new(r.position[0], r.position[1]),
        r.weight,
        step,
    );
    eprintln!(
        "robot {id}: rejoined at step {} (t = {:.3} s) at ({:.4}, {:.4}), weight {:.6}",
        robot.step, robot.t, robot.position.x, robot.position.y, robot.weight
    );
}

/// Builds the cell and publishes the one signed readings message to each
/// addressee.
fn publish_readings(robot: &mut Robot, transport: &mut ZenohTransport, latest: bool) {
    let (to, m) = robot.build_cell(latest);
    for &j in &to {
        transport.publish_reading(j, m.clone());
    }
}

/// Receives one message (waiting until `until` at most; `None`: no wait)
/// and everything else already there, and checks them as one batch; false
/// when nothing came.
fn receive_some(robot: &mut Robot, transport: &mut ZenohTransport, until: Option<Instant>) -> bool {
    let Some(first) = transport.receive(until) else {
        return false;
    };
    let mut batch = vec![first];
    while let Some(m) = transport.receive(None) {
        batch.push(m);
    }
    robot.receive_batch(&batch);
    true
}

/// Applies liveliness changes: a robot whose token went away is gone; one
/// whose token reappears rejoins, and this robot re-publishes its current
/// state so that the newcomer hears the round it must follow.
fn apply_liveliness(robot: &mut Robot, transport: &mut ZenohTransport) {
    for (j, up) in transport.take_alive_events() {
        let j = j as usize;
        if j >= robot.gone.len() || j == robot.id {
            continue;
        }
        if up && robot.gone[j] {
            robot.rejoin(j);
            if !robot.finished() {
                let m = robot.state_message();
                transport.publish_state(m);
            }
        } else {
            robot.gone[j] = !up;
        }
    }
}

/// Receives until `until` (or, with `None`, whatever has arrived).
fn pump(robot: &mut Robot, transport: &mut ZenohTransport, until: Option<Instant>) {
    loop {
        apply_liveliness(robot, transport);
        if !receive_some(robot, transport, until) && until.map_or(true, |u| Instant::now() >= u) {
            return;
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
        if !receive_some(robot, transport, Some(deadline)) && Instant::now() >= deadline {
            apply_liveliness(robot, transport);
            return;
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
