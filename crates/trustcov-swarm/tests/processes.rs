//! Real processes over Zenoh on 127.0.0.1: the launcher, one process per
//! robot, against the global simulator (`trustcov::simulation::run`).
//! Every wait is bounded; every process is killed at the end, even when an
//! assertion fails (the launcher's children die with it: PR_SET_PDEATHSIG).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};
use trustcov::simulation::{run, Overrides, Scenario};

const BIN: &str = env!("CARGO_BIN_EXE_trustcov-swarm");

/// Kills the process on drop.
struct Guard(Option<Child>);

impl Drop for Guard {
    fn drop(&mut self) {
        if let Some(mut c) = self.0.take() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// Runs the binary with a time limit; the output.
fn run_bin(args: &[&str], limit: Duration) -> Output {
    let child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id();
    let mut g = Guard(Some(child));
    let end = Instant::now() + limit;
    loop {
        if let Some(_status) = g.0.as_mut().unwrap().try_wait().unwrap() {
            let out = g.0.take().unwrap().wait_with_output().unwrap();
            assert_no_children_of(pid);
            return out;
        }
        assert!(
            Instant::now() < end,
            "{args:?} did not finish within {limit:?}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// No process is left whose command line names the launcher's temporary
/// folder (robots and attackers of launcher `pid`).
fn assert_no_children_of(pid: u32) {
    let tag = format!("trustcov-swarm-{pid}-");
    let end = Instant::now() + Duration::from_secs(5);
    loop {
        let left: Vec<String> = std::fs::read_dir("/proc")
            .unwrap()
            .filter_map(|e| e.ok())
            .filter_map(|e| std::fs::read(e.path().join("cmdline")).ok())
            .map(|c| String::from_utf8_lossy(&c).replace('\0', " "))
            .filter(|c| c.contains(&tag))
            .collect();
        if left.is_empty() {
            return;
        }
        assert!(Instant::now() < end, "processes left behind: {left:?}");
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn truth(t_end: f64, dt: Option<f64>) -> trustcov::simulation::RunOutput {
    let mut s = Scenario::builtin("paper-a").unwrap();
    s.apply_overrides(&Overrides {
        t_end: Some(t_end),
        dt,
        ..Default::default()
    })
    .unwrap();
    run(&s.prepare().unwrap(), &mut |_, _| {})
}

/// trajectory.csv rows: (t, robot, x, y, w).
fn trajectory(dir: &Path) -> Vec<(f64, usize, f64, f64, f64)> {
    let text = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    assert!(lines.next().unwrap().starts_with("t,robot,x,y,w"));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].parse().unwrap(),
                f[1].parse().unwrap(),
                f[2].parse().unwrap(),
                f[3].parse().unwrap(),
                f[4].parse().unwrap(),
            )
        })
        .collect()
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

fn assert_equal_to_truth(dir: &Path, t_end: f64) {
    let got = trajectory(dir);
    let want = truth(t_end, None).trajectory;
    assert_eq!(got.len(), want.len());
    let mut worst = 0.0f64;
    for (g, w) in got.iter().zip(&want) {
        assert_eq!(g.1, w.robot);
        assert!((g.0 - w.t).abs() < 1e-12);
        worst = worst
            .max((g.2 - w.x).abs())
            .max((g.3 - w.y).abs())
            .max((g.4 - w.w).abs());
    }
    assert!(worst < 1e-9, "max deviation {worst}");
}

fn out_dir(name: &str) -> (tempfile::TempDir, PathBuf) {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join(name);
    (d, p)
}

/// 10 robot processes, sync, 500 steps: every recorded step equals
/// `trustcov::simulation::run` with t_end = 5 to 1e-9.
#[test]
fn ten_processes_in_sync_equal_the_simulator() {
    let (_d, out) = out_dir("sync");
    let o = run_bin(
        &[
            "run",
            "paper-a",
            "--t-end",
            "5",
            "--out",
            out.to_str().unwrap(),
            "--timeout",
            "50",
        ],
        Duration::from_secs(60),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_equal_to_truth(&out, 5.0);
    let s = summary(&out);
    assert_eq!(s["steps"], 500);
    assert_eq!(s["swarm"]["uncertified_cells"], 0);
    assert_eq!(s["swarm"]["rejected_bad_signature"], 0);
    // No stale temporary folder next to the run folder.
    let siblings: Vec<_> = std::fs::read_dir(out.parent().unwrap()).unwrap().collect();
    assert_eq!(siblings.len(), 1);
}

/// 10 robots in 2 processes (5 robots each, on their own threads with their
/// own keys and states, sharing a Zenoh session), sync, 200 steps: every
/// recorded step equals `trustcov::simulation::run` with t_end = 2 to 1e-9,
/// and every robot checked its own messages.
#[test]
fn ten_robots_in_two_processes_equal_the_simulator() {
    let (_d, out) = out_dir("grouped");
    let o = run_bin(
        &[
            "run",
            "paper-a",
            "--t-end",
            "2",
            "--robots-per-process",
            "5",
            "--out",
            out.to_str().unwrap(),
            "--timeout",
            "50",
        ],
        Duration::from_secs(60),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("starting 2 robot processes"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert_equal_to_truth(&out, 2.0);
    let s = summary(&out);
    assert_eq!(s["steps"], 200);
    let sw = &s["swarm"];
    assert_eq!(sw["robots_per_process"], 5);
    assert_eq!(sw["uncertified_cells"], 0);
    assert_eq!(sw["missing_readings"], 0);
    for r in sw["robots"].as_array().unwrap() {
        // Its own verifier accepted at least the other 9 robots' 200 states.
        assert!(r["accepted"].as_u64().unwrap() >= 9 * 200, "{r}");
        assert_eq!(r["steps"], 200, "{r}");
    }
}

/// One of 10 robots is SIGKILLed at t = 20 s (step 200 at dt = 0.1): the
/// other 9 notice (liveliness), drop it and re-partition Q: their own cells'
/// areas sum to |Q| = 100 at the end.
#[test]
fn a_crashed_robot_is_dropped_and_its_area_covered() {
    let (_d, out) = out_dir("crash");
    let o = run_bin(
        &[
            "run",
            "paper-a",
            "--dt",
            "0.1",
            "--t-end",
            "30",
            "--crash",
            "3@20",
            "--out",
            out.to_str().unwrap(),
            "--timeout",
            "50",
        ],
        Duration::from_secs(60),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s = summary(&out);
    assert_eq!(s["steps"], 300);
    let robots = s["swarm"]["robots"].as_array().unwrap();
    assert_eq!(robots[3]["crashed"], true);
    let area: f64 = robots
        .iter()
        .filter(|r| r["crashed"] == false)
        .map(|r| r["cell_area"].as_f64().unwrap())
        .sum();
    assert!(
        (area - 100.0).abs() < 1e-9,
        "the 9 robots' cells cover {area}"
    );
    let final_area: f64 = s["final"]["area"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_f64().unwrap())
        .sum();
    assert!((final_area - 100.0).abs() < 1e-9);
    assert_eq!(s["final"]["area"][3], 0.0);
    // It ran 200 steps (dt = 0.1 up to its crash at t = 20) and then no more.
    assert_eq!(robots[3]["steps"], 200, "{}", robots[3]);
    assert_eq!(robots[3]["crashed_at"], 20.0, "{}", robots[3]);
    assert_eq!(robots[3]["absent"], serde_json::json!([[201, 301]]));
    for r in robots.iter().filter(|r| r["crashed"] == false) {
        assert_eq!(r["steps"], 300, "{r}");
        assert!(r["crashed_at"].is_null(), "{r}");
    }
    a_crashed_robot_is_drawn_as_the_summary_says(&out, &s);
}

/// `trustcov plot` of that folder: the configuration figure has one cell
/// polygon per robot with a non-zero area in the summary's initial and final
/// states (so none for the dead robot at the end), and the legend and the
/// report say when it crashed.
fn a_crashed_robot_is_drawn_as_the_summary_says(out: &Path, s: &serde_json::Value) {
    let options = trustcov_viz::PlotOptions {
        animation: false,
        ..trustcov_viz::PlotOptions::default()
    };
    trustcov_viz::plot_run_with(out, &options).unwrap();
    let with_area = |state: &str| {
        s[state]["area"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|a| a.as_f64().unwrap() > 0.0)
            .count()
    };
    assert_eq!((with_area("initial"), with_area("final")), (10, 9));
    let svg = std::fs::read_to_string(out.join("configuration.svg")).unwrap();
    assert_eq!(svg.matches("<polygon").count(), 10 + 9);
    let label = "robot 4 crashed at t = 20 s";
    assert!(svg.contains(label), "the legend does not say {label:?}");
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(report.contains(label), "the report does not say {label:?}");
}

/// A forger (a key not in the team file) and a replayer publish on the
/// team's keys during a run: none of their messages is accepted (the run
/// still equals the simulator) and the counters say how many were rejected.
#[test]
fn forged_and_replayed_messages_are_rejected_by_every_robot() {
    let (_d, out) = out_dir("attack");
    let o = run_bin(
        &[
            "run",
            "paper-a",
            "--t-end",
            "2",
            "--attack",
            "forge",
            "--attack",
            "replay",
            "--out",
            out.to_str().unwrap(),
            "--timeout",
            "50",
        ],
        Duration::from_secs(60),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_equal_to_truth(&out, 2.0);
    let s = summary(&out);
    let sw = &s["swarm"];
    let n = 10u64;
    let steps = 200u64;
    assert!(sw["rejected_bad_signature"].as_u64().unwrap() > 0);
    assert!(sw["rejected_unknown_sender"].as_u64().unwrap() > 0);
    assert!(sw["rejected_replay"].as_u64().unwrap() > 0);
    // Each robot accepts at most the honest messages: n (steps + 1) states
    // (its own included) and one reading per other robot per step.
    for r in sw["robots"].as_array().unwrap() {
        let accepted = r["accepted"].as_u64().unwrap();
        assert!(accepted <= n * (steps + 1) + (n - 1) * steps, "{r}");
        assert!(r["rejected_bad_signature"].as_u64().unwrap() > 0, "{r}");
        assert!(r["rejected_replay"].as_u64().unwrap() > 0, "{r}");
    }
}

fn keygen(dir: &Path, n: usize) {
    let o = run_bin(
        &[
            "keygen",
            "--team",
            "t",
            "--n",
            &n.to_string(),
            "--dir",
            dir.to_str().unwrap(),
        ],
        Duration::from_secs(10),
    );
    assert!(o.status.success());
}

fn robot_args<'a>(key: &'a str, team: &'a str, id: &'a str, endpoint: &'a str) -> Vec<&'a str> {
    vec![
        "robot",
        "--scenario",
        "paper-a",
        "--id",
        id,
        "--key",
        key,
        "--team",
        team,
        "--endpoint",
        endpoint,
        "--startup-timeout",
        "1",
    ]
}

fn assert_bad_input(o: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "`{needle}` not in: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// Bad input: a clear error, exit 2, nothing left running.
#[test]
fn bad_input_exits_2_and_leaves_nothing_running() {
    let d = tempfile::tempdir().unwrap();
    let keys = d.path().join("keys");
    let other = d.path().join("other");
    keygen(&keys, 10);
    keygen(&other, 10);
    let team = keys.join("team.toml");
    let team_s = team.to_str().unwrap();
    let key0 = keys.join("robot-0.key");
    let key0_s = key0.to_str().unwrap();
    let ep = "tcp/127.0.0.1:9";
    let limit = Duration::from_secs(20);

    let missing = keys.join("nope.key");
    let o = run_bin(
        &robot_args(missing.to_str().unwrap(), team_s, "0", ep),
        limit,
    );
    assert_bad_input(&o, "nope.key");

    std::fs::write(d.path().join("garbage.key"), "not a key\n").unwrap();
    let o = run_bin(
        &robot_args(
            d.path().join("garbage.key").to_str().unwrap(),
            team_s,
            "0",
            ep,
        ),
        limit,
    );
    assert_bad_input(&o, "64 hex digits");
    assert!(
        !String::from_utf8_lossy(&o.stderr).contains("not a key"),
        "the key's content was printed"
    );

    let foreign = other.join("robot-0.key");
    let o = run_bin(
        &robot_args(foreign.to_str().unwrap(), team_s, "0", ep),
        limit,
    );
    assert_bad_input(&o, "does not list");

    let o = run_bin(&robot_args(key0_s, team_s, "10", ep), limit);
    assert_bad_input(&o, "out of range");

    let o = run_bin(&robot_args(key0_s, team_s, "0", "tcp/10.1.2.3:7447"), limit);
    assert_bad_input(&o, "not a loopback address");
    let o = run_bin(
        &robot_args(key0_s, team_s, "0", "udp/127.0.0.1:7447"),
        limit,
    );
    assert_bad_input(&o, "tcp/HOST:PORT");

    let o = run_bin(
        &robot_args(
            key0_s,
            d.path().join("none.toml").to_str().unwrap(),
            "0",
            ep,
        ),
        limit,
    );
    assert_bad_input(&o, "none.toml");

    // The launcher: a port in use, a remote host, a bad crash id.
    let busy = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = busy.local_addr().unwrap().port().to_string();
    let out = d.path().join("run");
    let out_s = out.to_str().unwrap();
    let o = run_bin(
        &[
            "run", "paper-a", "--t-end", "0.1", "--port", &port, "--out", out_s,
        ],
        limit,
    );
    assert_bad_input(&o, "in use");
    let o = run_bin(
        &[
            "run",
            "paper-a",
            "--t-end",
            "0.1",
            "--host",
            "192.0.2.1",
            "--out",
            out_s,
        ],
        limit,
    );
    assert_bad_input(&o, "not a loopback address");
    let o = run_bin(
        &[
            "run", "paper-a", "--t-end", "0.1", "--crash", "12@1", "--out", out_s,
        ],
        limit,
    );
    assert_bad_input(&o, "out of range");
    let o = run_bin(
        &[
            "run",
            "paper-a",
            "--t-end",
            "0.1",
            "--keys",
            other.to_str().unwrap(),
            "--out",
            out_s,
            "--crash",
            "x",
        ],
        limit,
    );
    assert_eq!(o.status.code(), Some(2));
    let o = run_bin(
        &[
            "run",
            "paper-a",
            "--t-end",
            "0.1",
            "--robots-per-process",
            "5",
            "--crash",
            "3@0.05",
            "--out",
            out_s,
        ],
        limit,
    );
    assert_bad_input(&o, "one robot per process");
    // Several robots in one process: a bad range, a report path without {id}.
    let keys_s = keys.to_str().unwrap();
    let several = |ids: &'static str, report: &'static str| {
        let mut a = vec!["robot", "--scenario", "paper-a", "--ids", ids, "--keys"];
        a.extend([
            keys_s,
            "--team",
            team_s,
            "--endpoint",
            ep,
            "--report",
            report,
        ]);
        a
    };
    let o = run_bin(&several("5-2", "r-{id}.json"), limit);
    assert_bad_input(&o, "--ids 5-2");
    let o = run_bin(&several("0-4", "r.json"), limit);
    assert_bad_input(&o, "{id}");
    let o = run_bin(&several("8-10", "r-{id}.json"), limit);
    assert_bad_input(&o, "out of range");
    assert!(!out.exists(), "a run folder was written after bad input");
    drop(busy);
}

/// paper-a with `[faults]`: robot 3 SIGKILLed at t = 10 s, restarted 5 s
/// later (simulated), in a file under `dir`.
fn restart_scenario(dir: &Path, restart_after: &str) -> PathBuf {
    let text = format!(
        "{}\n[faults]\n[[faults.crash]]\nrobot = 3\nt = 10.0\nrestart_after = {restart_after}\n",
        Scenario::builtin_toml("paper-a").unwrap()
    );
    let path = dir.join("restart.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// One trajectory.csv row of a robot: (step, x, y, mass, centroid).
type Row = (u64, f64, f64, f64, Option<(f64, f64)>);

/// trajectory.csv rows of one robot.
fn robot_rows(dir: &Path, robot: usize) -> Vec<Row> {
    let text = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).unwrap();
    let (cs, cr, cx, cy, cm, ccx, ccy) = (
        col("step"),
        col("robot"),
        col("x"),
        col("y"),
        col("mass"),
        col("cx"),
        col("cy"),
    );
    lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|f| f[cr].parse::<usize>().unwrap() == robot)
        .map(|f| {
            let c =
                (!f[ccx].is_empty()).then(|| (f[ccx].parse().unwrap(), f[ccy].parse().unwrap()));
            (
                f[cs].parse().unwrap(),
                f[cx].parse().unwrap(),
                f[cy].parse().unwrap(),
                f[cm].parse().unwrap(),
                c,
            )
        })
        .collect()
}

/// One of 10 robots is SIGKILLed at t = 10 s (step 100 at dt = 0.1) and
/// restarted 5 s later from its last published state: at the end all 10
/// run, their cells cover |Q| = 100, the restarted robot's cell is not
/// empty and it has moved to near its centroid; no message was rejected as
/// a replay (its new sequence numbers are above its old ones); its rows
/// while it was down are marked like a crashed robot's and it resumed
/// exactly where it had stopped.
fn a_crashed_robot_restarts_and_rejoins(mode: &str) {
    let d = tempfile::tempdir().unwrap();
    let scenario = restart_scenario(d.path(), "5.0");
    let out = d.path().join("out");
    let o = run_bin(
        &[
            "run",
            scenario.to_str().unwrap(),
            "--mode",
            mode,
            "--dt",
            "0.1",
            "--t-end",
            "30",
            "--out",
            out.to_str().unwrap(),
            "--timeout",
            "50",
        ],
        Duration::from_secs(60),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("robot 3 restarted"), "{err}");
    let s = summary(&out);
    assert_eq!(s["steps"], 300);
    let sw = &s["swarm"];
    assert_eq!(sw["rejected_replay"], 0, "{sw}");
    let robots = sw["robots"].as_array().unwrap();
    for r in robots {
        assert_eq!(r["crashed"], false, "{r}");
    }
    let r3 = &robots[3];
    assert_eq!(r3["restarts"], 1, "{r3}");
    // In sync mode their own last cells (as each robot certified it, from
    // the states of the same step) cover Q; in async mode each robot's last
    // cell is built from the latest states it had, at its own moment.
    let cells: Vec<f64> = robots
        .iter()
        .map(|r| r["cell_area"].as_f64().unwrap())
        .collect();
    let area: f64 = cells.iter().sum();
    if mode == "sync" {
        assert!(
            (area - 100.0).abs() < 1e-9,
            "the 10 robots' cells cover {area}: {cells:?}\n{err}\n{}",
            robots[3]
        );
    }
    let final_area: Vec<f64> = s["final"]["area"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a.as_f64().unwrap())
        .collect();
    assert!((final_area.iter().sum::<f64>() - 100.0).abs() < 1e-9);
    assert!(
        final_area[3] > 1.0,
        "robot 3's final cell {}",
        final_area[3]
    );
    assert!(r3["cell_area"].as_f64().unwrap() > 1.0, "{r3}");
    // Down from the step after its last published state until it is back
    // (not before the restart at step 150).
    let absent = r3["absent"].as_array().unwrap();
    assert_eq!(absent.len(), 1, "{r3}");
    let (from, to) = (
        absent[0][0].as_u64().unwrap(),
        absent[0][1].as_u64().unwrap(),
    );
    // Killed once the launcher saw it publish step 100. In sync mode the
    // team waits for it, so a step or two more at most; in async mode it
    // runs on its own clock until the kill lands, which on a loaded machine
    // can be several steps later (109 measured at load 10).
    let latest_kill = if mode == "sync" { 105 } else { 140 };
    assert!((101..=latest_kill).contains(&from), "{r3}");
    assert!((150..300).contains(&to), "{r3}");
    assert_eq!(r3["steps"].as_u64().unwrap(), 300 - to, "{r3}");
    let rows = robot_rows(&out, 3);
    let stopped = rows.iter().find(|r| r.0 == from - 1).unwrap();
    for r in rows.iter().filter(|r| (from..to).contains(&r.0)) {
        assert_eq!((r.3, r.4), (0.0, None), "row of step {} while down", r.0);
        assert_eq!((r.1, r.2), (stopped.1, stopped.2));
    }
    // It resumed where it stopped, far from its new cell's centroid, and
    // the controller brought it near it.
    let back = rows.iter().find(|r| r.0 == to).unwrap();
    assert_eq!((back.1, back.2), (stopped.1, stopped.2));
    let dist = |r: &Row| {
        let c = r.4.expect("a non-empty cell");
        ((r.1 - c.0).powi(2) + (r.2 - c.1).powi(2)).sqrt()
    };
    let last = rows.last().unwrap();
    assert_eq!(last.0, 300);
    // In sync mode the run is the same whatever the load, and robot 3
    // converges (about 0.42 -> 0.014 measured). In async mode every robot
    // acts on the latest states it has, which on a loaded machine are older,
    // so its teammates' cells still move at the end (0.45 -> 0.13 measured
    // at load 8): the bound there asks only that the controller acts.
    let converged = if mode == "sync" {
        dist(last) < 0.1 && dist(last) < 0.25 * dist(back)
    } else {
        dist(last) < 0.5 * dist(back)
    };
    assert!(
        converged,
        "robot 3 ({mode}): {} from its centroid on rejoining, {} at the end",
        dist(back),
        dist(last)
    );
}

#[test]
fn a_crashed_robot_restarts_and_rejoins_in_sync() {
    a_crashed_robot_restarts_and_rejoins("sync");
}

#[test]
fn a_crashed_robot_restarts_and_rejoins_in_async() {
    a_crashed_robot_restarts_and_rejoins("async");
}

/// A restart delay that is not positive is bad input; so is a restart with
/// several robots per process (a crash there is refused).
#[test]
fn bad_restarts_exit_2() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("out");
    for (delay, extra) in [("0.0", None), ("-1.0", None), ("5.0", Some("5"))] {
        let scenario = restart_scenario(d.path(), delay);
        let mut args = vec![
            "run",
            scenario.to_str().unwrap(),
            "--t-end",
            "0.1",
            "--out",
            out.to_str().unwrap(),
        ];
        if let Some(k) = extra {
            args.extend(["--robots-per-process", k]);
        }
        let o = run_bin(&args, Duration::from_secs(20));
        let needle = if extra.is_some() {
            "robots-per-process"
        } else {
            "restart_after"
        };
        assert_bad_input(&o, needle);
        assert!(!out.exists());
    }
}
