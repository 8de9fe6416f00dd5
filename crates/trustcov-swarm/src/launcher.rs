//! The `run` subcommand: a Zenoh router on loopback, one OS process per
//! robot (or per group of `--robots-per-process` robots, each still its own
//! robot on its own thread), injected crashes, the states collected into a
//! run folder.
//!
//! Children are started with `PR_SET_PDEATHSIG = SIGKILL` (they die with the
//! launcher, however it dies) and are killed and reaped by a guard on every
//! exit path; SIGINT and SIGTERM stop the run, kill every child, remove the
//! temporary folder and leave no half-written run folder.

use crate::config::{Mode, SwarmScenario};
use crate::keys::{key_path, keygen, team_path, Team};
use crate::node::{NodeReport, ResumeState};
use crate::protocol::{Body, Verifier};
use crate::records::{run_output, write_run_folder, Collected, RobotReport, SwarmReport};
use crate::zenoh_transport::{check_endpoint, config, open};
use crate::{input, SwarmError};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::channel;
use std::time::{Duration, Instant};
use trustcov::simulation::SwarmState;
use trustcov::Vec2;
use zenoh::Wait;

/// The options of a launch.
#[derive(Clone, Debug)]
pub struct LaunchOptions {
    /// Scenario name or file.
    pub scenario: String,
    /// The run folder.
    pub out: PathBuf,
    /// Overrides `[swarm] mode`.
    pub mode: Option<Mode>,
    /// Overrides `integration.t_end`.
    pub t_end: Option<f64>,
    /// Overrides `integration.dt`.
    pub dt: Option<f64>,
    /// Overrides `[faults] loss`.
    pub loss: Option<f64>,
    /// Adds a crash: (robot, time).
    pub crash: Vec<(usize, f64)>,
    /// The router's port (0: a free one).
    pub port: u16,
    /// The router's host (loopback unless `allow_remote`).
    pub host: String,
    /// Accept a non-loopback host.
    pub allow_remote: bool,
    /// A keygen folder (team.toml, robot-i.key); fresh keys when absent.
    pub keys: Option<PathBuf>,
    /// Attackers to start alongside the robots (`forge`, `replay`), for
    /// the security tests and demos.
    pub attackers: Vec<String>,
    /// Robots hosted by each robot process (consecutive ids).
    pub robots_per_process: usize,
    /// Bound on the whole run, seconds.
    pub timeout: f64,
}

/// Set by SIGINT/SIGTERM.
static STOP: AtomicBool = AtomicBool::new(false);

extern "C" fn on_signal(_: libc::c_int) {
    STOP.store(true, Ordering::SeqCst);
}

fn install_signal_handlers() {
    // SAFETY: the handler only stores to an atomic (async-signal-safe).
    unsafe {
        libc::signal(libc::SIGINT, on_signal as *const () as libc::sighandler_t);
        libc::signal(libc::SIGTERM, on_signal as *const () as libc::sighandler_t);
    }
}

/// Child processes, killed (SIGKILL) and reaped on drop.
#[derive(Debug, Default)]
pub struct Children {
    /// (robot id or attacker name, process).
    pub procs: Vec<(String, Option<Child>)>,
}

impl Children {
    /// Kills one child now.
    pub fn kill(&mut self, k: usize) {
        if let Some(mut c) = self.procs[k].1.take() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

impl Drop for Children {
    fn drop(&mut self) {
        for k in 0..self.procs.len() {
            self.kill(k);
        }
    }
}

/// A command for this same binary, dying with its parent.
pub fn self_command() -> Result<Command, SwarmError> {
    let exe = std::env::current_exe()
        .map_err(|e| SwarmError::Runtime(format!("cannot find this program: {e}")))?;
    let mut c = Command::new(exe);
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::process::CommandExt;
        // SAFETY: prctl is async-signal-safe; nothing else runs in the child
        // before exec.
        unsafe {
            c.pre_exec(|| {
                libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
                Ok(())
            });
        }
    }
    Ok(c)
}

/// A temporary folder removed on drop.
struct TempDir(PathBuf);

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Picks the router's port: the given one, which must be free, or a free one.
fn pick_port(host: &str, port: u16) -> Result<u16, SwarmError> {
    let addr = if host.contains(':') && !host.starts_with('[') {
        format!("[{host}]:{port}")
    } else {
        format!("{host}:{port}")
    };
    let l = std::net::TcpListener::bind(&addr).map_err(|e| {
        input(format!("cannot listen on {addr}: {e} (is the port in use? pass another --port, or 0 for a free one)"))
    })?;
    let got = l
        .local_addr()
        .map_err(|e| SwarmError::Runtime(e.to_string()))?
        .port();
    Ok(got)
}

/// The scenario file the children read: the resolved scenario with its
/// `[swarm]` and `[faults]` tables.
fn scenario_text(s: &SwarmScenario) -> Result<String, SwarmError> {
    let ser = |e: toml::ser::Error| SwarmError::Runtime(e.to_string());
    let mut text = s.setup.scenario.to_toml();
    let mut t = toml::Table::new();
    t.insert(
        "swarm".into(),
        toml::Value::try_from(&s.swarm).map_err(ser)?,
    );
    t.insert(
        "faults".into(),
        toml::Value::try_from(&s.faults).map_err(ser)?,
    );
    text.push('\n');
    text.push_str(&toml::to_string(&t).map_err(ser)?);
    Ok(text)
}

/// Runs the swarm: returns the run folder's path.
pub fn launch(o: &LaunchOptions) -> Result<PathBuf, SwarmError> {
    install_signal_handlers();
    let mut sc = SwarmScenario::load(&o.scenario)?;
    {
        let mut s = sc.setup.scenario.clone();
        s.apply_overrides(&trustcov::simulation::Overrides {
            t_end: o.t_end,
            dt: o.dt,
            ..Default::default()
        })
        .map_err(|e| input(e.to_string()))?;
        let mut faults = sc.faults.clone();
        if let Some(l) = o.loss {
            faults.loss = l;
        }
        for &(robot, t) in &o.crash {
            faults.crash.push(crate::config::Crash {
                robot,
                t,
                restart_after: None,
            });
        }
        let mut swarm = sc.swarm.clone();
        if let Some(m) = o.mode {
            swarm.mode = m;
        }
        sc = SwarmScenario::new(s, swarm, faults)?;
    }
    let n = sc.setup.initial.len();
    let per = o.robots_per_process;
    if per == 0 {
        return Err(input("--robots-per-process 0: must be at least 1"));
    }
    if per > 1 && !sc.faults.crash.is_empty() {
        return Err(input(format!(
            "--robots-per-process {per} with a crash: killing a process would kill every robot it hosts; crashes need one robot per process"
        )));
    }
    let endpoint_host = if o.host.contains(':') {
        format!("[{}]", o.host)
    } else {
        o.host.clone()
    };
    check_endpoint(&format!("tcp/{endpoint_host}:{}", o.port), o.allow_remote)?;
    for a in &o.attackers {
        if a != "forge" && a != "replay" {
            return Err(input(format!("--attack {a}: expected forge or replay")));
        }
    }
    let tmp = TempDir(std::env::temp_dir().join(format!(
        "trustcov-swarm-{}-{}",
        std::process::id(),
        crate::node::first_seq()
    )));
    std::fs::create_dir_all(&tmp.0)
        .map_err(|e| SwarmError::Runtime(format!("{}: {e}", tmp.0.display())))?;
    let keys_dir = match &o.keys {
        Some(d) => d.clone(),
        None => {
            let d = tmp.0.join("keys");
            keygen(&sc.swarm.team, n, &d, None)?;
            d
        }
    };
    let team = Team::load(&team_path(&keys_dir))?;
    if team.members.len() != n {
        return Err(input(format!(
            "team file {}: lists {} robots, the scenario has {n}",
            team_path(&keys_dir).display(),
            team.members.len()
        )));
    }
    let scenario_file = tmp.0.join("scenario.toml");
    std::fs::write(&scenario_file, scenario_text(&sc)?)
        .map_err(|e| SwarmError::Runtime(format!("{}: {e}", scenario_file.display())))?;

    let port = pick_port(&o.host, o.port)?;
    let endpoint = format!("tcp/{endpoint_host}:{port}");
    let router = open(config("router", std::slice::from_ref(&endpoint), &[])?)?;
    let (tx, rx) = channel::<Vec<u8>>();
    let _sub = router
        .declare_subscriber(format!("trustcov/{}/robot/*/state", team.name))
        .callback(move |s| {
            let _ = tx.send(s.payload().to_bytes().into_owned());
        })
        .wait()
        .map_err(|e| SwarmError::Runtime(format!("zenoh: {e}")))?;
    // Robot ids by process: consecutive groups of `per`.
    let groups: Vec<Vec<usize>> = (0..n)
        .collect::<Vec<_>>()
        .chunks(per)
        .map(<[usize]>::to_vec)
        .collect();
    let processes = groups.len();
    eprintln!(
        "router on {endpoint}; starting {processes} robot processes ({n} robots, {per} per process)"
    );

    let spawn = |group: &[usize], resume: Option<&Path>| -> Result<Child, SwarmError> {
        let mut c = self_command()?;
        let (first, last) = (group[0], group[group.len() - 1]);
        c.arg("robot").arg("--scenario").arg(&scenario_file);
        if group.len() == 1 {
            c.arg("--id")
                .arg(first.to_string())
                .arg("--key")
                .arg(key_path(&keys_dir, first));
        } else {
            c.arg("--ids")
                .arg(format!("{first}-{last}"))
                .arg("--keys")
                .arg(&keys_dir);
        }
        c.arg("--team")
            .arg(team_path(&keys_dir))
            .arg("--endpoint")
            .arg(&endpoint)
            .arg("--report")
            .arg(tmp.0.join("report-{id}.json"))
            .stdin(Stdio::null());
        if let Some(r) = resume {
            c.arg("--resume-state").arg(r);
        }
        if o.allow_remote {
            c.arg("--allow-remote");
        }
        c.spawn()
            .map_err(|e| SwarmError::Runtime(format!("cannot start robots {first}-{last}: {e}")))
    };
    let mut children = Children::default();
    for group in &groups {
        let child = spawn(group, None)?;
        children.procs.push((
            format!("{}-{}", group[0], group[group.len() - 1]),
            Some(child),
        ));
    }
    for a in &o.attackers {
        let mut c = self_command()?;
        c.arg("attack")
            .arg("--mode")
            .arg(a)
            .arg("--team-name")
            .arg(&team.name)
            .arg("--n")
            .arg(n.to_string())
            .arg("--endpoint")
            .arg(&endpoint)
            .arg("--report")
            .arg(tmp.0.join(format!("attack-{a}.json")))
            .stdin(Stdio::null());
        let child = c
            .spawn()
            .map_err(|e| SwarmError::Runtime(format!("cannot start attacker {a}: {e}")))?;
        children.procs.push((a.clone(), Some(child)));
    }

    // Collect the states until every robot process has exited.
    let total = sc.setup.steps as usize;
    let mut verifier = Verifier::new(team.clone());
    let mut states: Vec<Vec<Option<Published>>> = vec![vec![None; total + 1]; n];
    let mut faults = Faults::new(&sc);
    let dt = sc.setup.simulator.dt;
    let deadline = Instant::now() + Duration::from_secs_f64(o.timeout);
    let mut exited = vec![false; processes];
    let mut failure = None;
    loop {
        // Read for at most 50 ms (attackers may flood), then check the children.
        let slice = Instant::now() + Duration::from_millis(50);
        while let Ok(m) = rx.recv_timeout(slice.saturating_duration_since(Instant::now())) {
            if let Ok(e) = verifier.check(&m) {
                if let Body::State {
                    step,
                    t,
                    position,
                    weight,
                } = e.body
                {
                    let i = e.sender as usize;
                    if (step as usize) <= total {
                        states[i][step as usize] =
                            Some((t, Vec2::new(position[0], position[1]), weight));
                    }
                    // One robot per process whenever there are crashes:
                    // process i is robot i.
                    if faults.published(i, e.seq, step) {
                        children.kill(i);
                        exited[i] = true;
                        eprintln!("robot {i} killed (SIGKILL) at step {step} (t = {t:.3} s)");
                    }
                }
            }
            if Instant::now() >= slice {
                break;
            }
        }
        for i in faults.due_restarts() {
            let Some(k) = states[i].iter().rposition(|x| x.is_some()) else {
                continue;
            };
            let (_, p, w) = states[i][k].expect("a published state");
            let resume = ResumeState {
                position: p.to_array(),
                weight: w,
                step: faults.team_step,
                seq_floor: faults.restarted(i),
            };
            let file = tmp.0.join(format!("resume-{i}.json"));
            resume.write(&file)?;
            children.procs[i].1 = Some(spawn(&groups[i], Some(&file))?);
            exited[i] = false;
            eprintln!(
                "robot {i} restarted while the team is at step {} (t = {:.3} s), from its last published step {k}",
                faults.team_step,
                faults.team_step as f64 * dt
            );
        }
        for (i, done) in exited.iter_mut().enumerate() {
            if *done {
                continue;
            }
            let (name, slot) = &mut children.procs[i];
            if let Some(c) = slot.as_mut() {
                if let Ok(Some(status)) = c.try_wait() {
                    *done = true;
                    if !status.success() && failure.is_none() {
                        failure = Some(format!("robot process {name} exited with {status}"));
                    }
                }
            }
        }
        if exited.iter().all(|&e| e) {
            break;
        }
        if STOP.load(Ordering::SeqCst) {
            drop(children);
            return Err(SwarmError::Runtime(
                "interrupted: every robot process was stopped; no run folder written".into(),
            ));
        }
        if Instant::now() >= deadline {
            drop(children);
            return Err(SwarmError::Runtime(format!(
                "the run did not finish within {} s; every robot process was stopped",
                o.timeout
            )));
        }
    }
    // The last few messages (bounded: attackers may still be sending).
    let tail = Instant::now() + Duration::from_millis(300);
    while let Ok(m) = rx.recv_timeout(
        tail.saturating_duration_since(Instant::now())
            .max(Duration::from_millis(1)),
    ) {
        if Instant::now() >= tail {
            break;
        }
        if let Ok(e) = verifier.check(&m) {
            if let Body::State {
                step,
                t,
                position,
                weight,
            } = e.body
            {
                if (step as usize) <= total {
                    states[e.sender as usize][step as usize] =
                        Some((t, Vec2::new(position[0], position[1]), weight));
                }
                faults.seen(e.sender as usize, e.seq, step);
            }
        }
    }
    drop(children);
    let _ = router.close().wait();
    if let Some(f) = failure {
        return Err(SwarmError::Runtime(f));
    }

    let absent = faults.absences(total as u64 + 1);
    let collected = assemble(&sc, &states, &absent);
    let mut report = SwarmReport {
        mode: match sc.swarm.mode {
            Mode::Sync => "sync".into(),
            Mode::Async => "async".into(),
        },
        transport: "zenoh".into(),
        team: team.name.clone(),
        robots_per_process: per,
        ..SwarmReport::default()
    };
    for (i, absent) in absent.iter().enumerate() {
        let r: Option<NodeReport> = std::fs::read_to_string(tmp.0.join(format!("report-{i}.json")))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok());
        let crashed = faults.down_since[i].is_some();
        let mut stats = r.as_ref().map(|r| r.stats).unwrap_or_default();
        let mut crashed_at = None;
        // A killed process writes no report: its steps and the time of its
        // last state are read off what it published.
        if let Some((steps, last)) = crashed.then(|| last_process_span(absent)).flatten() {
            if r.is_none() {
                stats.steps = steps;
            }
            let t = states[i]
                .get(last as usize)
                .copied()
                .flatten()
                .map_or(last as f64 * dt, |s| s.0);
            crashed_at = Some(trustcov::io::round_time(t));
        }
        report.robots.push(RobotReport {
            robot: i,
            counts: r.as_ref().map(|r| r.counts).unwrap_or_default(),
            stats,
            crashed,
            crashed_at,
            restarts: faults.restarts[i],
            absent: absent.clone(),
            seconds: r.as_ref().map_or(0.0, |r| r.seconds),
        });
    }
    report.total_up();
    let out = run_output(&sc.setup, &collected);
    write_run_folder(&o.out, &out, &report).map_err(|e| SwarmError::Runtime(e.to_string()))?;
    Ok(o.out.clone())
}

/// For a robot that is down at the end, from its absences (the last one
/// open, starting the step after its last state; the one before it ending
/// where its last process started): the steps that process took and the
/// step of its last state.
fn last_process_span(absent: &[[u64; 2]]) -> Option<(u64, u64)> {
    let (open, earlier) = absent.split_last()?;
    let last = open[0].checked_sub(1)?;
    let start = earlier.last().map_or(0, |r| r[1]);
    Some((last.saturating_sub(start), last))
}

/// Where one injected crash stands.
#[derive(Clone, Copy, Debug, PartialEq)]
enum CrashPhase {
    /// Not yet reached.
    Pending,
    /// Killed; restarted once the team publishes this step (never when
    /// `None`, or beyond the last step).
    Down(Option<u64>),
    /// Killed and restarted, or killed for good.
    Done,
}

/// The launcher's bookkeeping of crashes and restarts, from the states the
/// robots publish (one robot per process).
#[derive(Debug)]
struct Faults {
    /// The crashes with their step: (robot, kill step, restart delay in steps).
    crashes: Vec<(usize, u64, Option<u64>)>,
    phase: Vec<CrashPhase>,
    /// The newest step any robot has published.
    team_step: u64,
    /// The newest step and sequence number seen from each robot's current
    /// process.
    newest: Vec<Option<(u64, u64)>>,
    /// Sequence numbers of each robot's current process start here.
    seq_floor: Vec<u64>,
    /// Each robot's absences so far, `[from, to)` in steps.
    absent: Vec<Vec<[u64; 2]>>,
    /// The first step of the current absence of a robot that is down.
    pub down_since: Vec<Option<u64>>,
    /// Restarts per robot.
    pub restarts: Vec<usize>,
}

/// The margin above the newest sequence number seen from a killed robot
/// (its readings messages, which the launcher does not receive, follow its
/// last state): far more than it can send in a few steps.
const SEQ_MARGIN: u64 = 1 << 20;

impl Faults {
    fn new(sc: &SwarmScenario) -> Faults {
        let dt = sc.setup.simulator.dt;
        let n = sc.setup.initial.len();
        let mut crashes: Vec<(usize, u64, Option<u64>)> = sc
            .faults
            .crash
            .iter()
            .map(|c| {
                (
                    c.robot,
                    (c.t / dt).round() as u64,
                    c.restart_after.map(|r| ((c.t + r) / dt).round() as u64),
                )
            })
            .collect();
        crashes.sort_by_key(|c| (c.0, c.1));
        Faults {
            phase: vec![CrashPhase::Pending; crashes.len()],
            crashes,
            team_step: 0,
            newest: vec![None; n],
            seq_floor: vec![0; n],
            absent: vec![Vec::new(); n],
            down_since: vec![None; n],
            restarts: vec![0; n],
        }
    }

    /// Notes a state of robot `i`; ends its absence when it is its restarted
    /// process's first.
    fn seen(&mut self, i: usize, seq: u64, step: u64) {
        self.team_step = self.team_step.max(step);
        if seq < self.seq_floor[i] {
            return; // an older process's, still in flight
        }
        if let (Some(from), Some(_)) = (self.down_since[i], self.phase_of(i)) {
            // The killed process's last states, still in flight: it was
            // there until it published them.
            self.down_since[i] = Some(from.max(step + 1));
            return;
        }
        if let Some(from) = self.down_since[i] {
            if self.restarts[i] > 0 && self.phase_of(i).is_none() {
                self.absent[i].push([from, step.max(from)]);
                self.down_since[i] = None;
            }
        }
        if self.down_since[i].is_none() {
            let n = self.newest[i].map_or((step, seq), |(s, q)| (s.max(step), q.max(seq)));
            self.newest[i] = Some(n);
        }
    }

    /// The crash of robot `i` that is down (not yet restarted), if any.
    fn phase_of(&self, i: usize) -> Option<usize> {
        (0..self.crashes.len())
            .find(|&k| self.crashes[k].0 == i && matches!(self.phase[k], CrashPhase::Down(_)))
    }

    /// Notes a state of robot `i`; true when its process must be killed now.
    fn published(&mut self, i: usize, seq: u64, step: u64) -> bool {
        self.seen(i, seq, step);
        if self.down_since[i].is_some() || seq < self.seq_floor[i] {
            return false;
        }
        let Some(k) = (0..self.crashes.len())
            .find(|&k| self.crashes[k].0 == i && self.phase[k] == CrashPhase::Pending)
        else {
            return false;
        };
        if step < self.crashes[k].1 {
            return false;
        }
        self.phase[k] = CrashPhase::Down(self.crashes[k].2);
        let last = self.newest[i].map_or(step, |(s, _)| s);
        self.down_since[i] = Some(last + 1);
        true
    }

    /// The robots whose restart is due (the team has published the step).
    fn due_restarts(&mut self) -> Vec<usize> {
        let mut due = Vec::new();
        for k in 0..self.crashes.len() {
            if let CrashPhase::Down(Some(r)) = self.phase[k] {
                if self.team_step >= r {
                    due.push(self.crashes[k].0);
                }
            }
        }
        due
    }

    /// Marks robot `i` restarted; the sequence floor of its new process.
    fn restarted(&mut self, i: usize) -> u64 {
        if let Some(k) = self.phase_of(i) {
            self.phase[k] = CrashPhase::Done;
        }
        let floor = self.newest[i].map_or(0, |(_, q)| q) + SEQ_MARGIN;
        self.seq_floor[i] = floor;
        self.newest[i] = None;
        self.restarts[i] += 1;
        floor
    }

    /// Every robot's absences, the open ones closed at step `end`.
    fn absences(&self, end: u64) -> Vec<Vec<[u64; 2]>> {
        let mut a = self.absent.clone();
        for (i, d) in self.down_since.iter().enumerate() {
            if let Some(from) = d {
                a[i].push([(*from).min(end), end]);
            }
        }
        a
    }
}

/// A published state: time, position, weight.
pub type Published = (f64, Vec2, f64);

/// The collected state of every step: a robot that has not published step
/// k keeps its last state and counts as alive only if it published a later
/// one (so a crashed robot is dead from its last published step on) and
/// step k is in none of its absences (`absent[i]`: half-open step ranges
/// during which it was killed and not yet back).
pub fn assemble(
    sc: &SwarmScenario,
    states: &[Vec<Option<Published>>],
    absent: &[Vec<[u64; 2]>],
) -> Vec<Collected> {
    let n = states.len();
    let total = sc.setup.steps as usize;
    let init = &sc.setup.initial;
    let last_published: Vec<Option<usize>> = states
        .iter()
        .map(|s| s.iter().rposition(|x| x.is_some()))
        .collect();
    let mut current: Vec<(Vec2, f64)> = (0..n)
        .map(|i| (init.positions[i], init.weights[i]))
        .collect();
    let mut out = Vec::with_capacity(total + 1);
    for k in 0..=total {
        let mut t = k as f64 * sc.setup.simulator.dt;
        for (cur, published) in current.iter_mut().zip(states) {
            if let Some((ti, p, w)) = published[k] {
                *cur = (p, w);
                t = ti;
            }
        }
        out.push(Collected {
            state: SwarmState {
                t,
                step: k as u64,
                positions: current.iter().map(|c| c.0).collect(),
                weights: current.iter().map(|c| c.1).collect(),
                health: init.health.clone(),
                flow: None,
            },
            alive: (0..n)
                .map(|i| {
                    last_published[i].is_some_and(|l| l >= k)
                        && !absent[i].iter().any(|r| (r[0]..r[1]).contains(&(k as u64)))
                })
                .collect(),
        });
    }
    out
}

/// Where a run folder goes by default.
pub fn default_out(scenario: &str) -> PathBuf {
    let stem = Path::new(scenario)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "run".into());
    PathBuf::from("runs").join(format!("{stem}-swarm"))
}

#[cfg(test)]
mod tests {
    use super::last_process_span;

    #[test]
    fn a_crashed_robots_steps_and_last_step_come_from_its_absences() {
        // Killed after its state of step 200, never back (run of 300 steps).
        assert_eq!(last_process_span(&[[201, 301]]), Some((200, 200)));
        // Down from step 101 to 150, restarted there, killed after step 250.
        assert_eq!(
            last_process_span(&[[101, 150], [251, 301]]),
            Some((100, 250))
        );
        // Killed after its very first state.
        assert_eq!(last_process_span(&[[1, 301]]), Some((0, 0)));
        assert_eq!(last_process_span(&[]), None);
    }
}
