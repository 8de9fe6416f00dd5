//! `trustcov-swarm`: the coverage controller as one process per robot over
//! Zenoh on loopback.
//!
//! ```text
//! trustcov-swarm keygen --team T --n N --dir D
//! trustcov-swarm run SCENARIO [--out DIR] [--mode sync|async] [--t-end T] ...
//! trustcov-swarm robot --scenario S --id I --key FILE --team FILE --endpoint tcp/127.0.0.1:PORT
//! trustcov-swarm robot --scenario S --ids 0-9 --keys DIR --team FILE --endpoint ...
//! ```
//! Exit codes: 0 success, 1 failure at run time, 2 bad input.

use clap::{Parser, Subcommand};
use std::io::Write;
use std::path::PathBuf;
use std::time::Duration;
use trustcov_swarm::config::Mode;
use trustcov_swarm::launcher::{default_out, launch, LaunchOptions};
use trustcov_swarm::node::{self, NodeOptions};
use trustcov_swarm::SwarmError;

#[derive(Parser)]
#[command(
    name = "trustcov-swarm",
    version,
    about = "Run the adaptive-trust coverage controller as a real swarm: one process per robot over Zenoh (loopback), signed messages, injected faults"
)]
struct Cli {
    #[command(subcommand)]
    command: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Start a router and one process per robot; write a run folder like `trustcov run`.
    Run {
        /// A built-in scenario name (paper-a, ...) or a TOML file (may hold [swarm] and [faults]).
        scenario: String,
        /// The run folder (default runs/<scenario>-swarm).
        #[arg(long)]
        out: Option<PathBuf>,
        /// sync (lock-step rounds) or async (each robot on its own clock).
        #[arg(long)]
        mode: Option<Mode>,
        /// Override integration.t_end (seconds).
        #[arg(long)]
        t_end: Option<f64>,
        /// Override integration.dt (seconds).
        #[arg(long)]
        dt: Option<f64>,
        /// Override [faults] loss (probability per message).
        #[arg(long)]
        loss: Option<f64>,
        /// Kill robot I with SIGKILL at simulated time T: `--crash I@T` (repeatable).
        #[arg(long, value_parser = parse_crash)]
        crash: Vec<(usize, f64)>,
        /// The router's TCP port (0: a free one).
        #[arg(long, default_value_t = 0)]
        port: u16,
        /// The router's address (loopback unless --allow-remote).
        #[arg(long, default_value = "127.0.0.1")]
        host: String,
        /// Allow a non-loopback address.
        #[arg(long)]
        allow_remote: bool,
        /// A keygen folder (team.toml, robot-<i>.key); fresh keys when absent.
        #[arg(long)]
        keys: Option<PathBuf>,
        /// Also start a non-member attacker: forge or replay (repeatable).
        #[arg(long = "attack")]
        attackers: Vec<String>,
        /// Robots hosted by each robot process (each on its own thread with
        /// its own key, messages and cell; they share only the Zenoh session).
        #[arg(long, default_value_t = 1)]
        robots_per_process: usize,
        /// Give up (and stop every process) after this many seconds.
        #[arg(long, default_value_t = 600.0)]
        timeout: f64,
    },
    /// Run one robot (started by `run`, or by hand on each machine).
    Robot {
        /// Scenario name or file.
        #[arg(long)]
        scenario: String,
        /// This robot's id (0-based).
        #[arg(long, conflicts_with = "ids", required_unless_present = "ids")]
        id: Option<usize>,
        /// Host several robots in this process, each on its own thread with
        /// its own key and state (sharing only the Zenoh session): `0-9`,
        /// `0-4,7`.
        #[arg(long)]
        ids: Option<String>,
        /// This robot's secret key file (with --id).
        #[arg(long, conflicts_with = "keys", required_unless_present = "keys")]
        key: Option<PathBuf>,
        /// A keygen folder holding robot-<i>.key for every id (with --ids).
        #[arg(long)]
        keys: Option<PathBuf>,
        /// The team file (public keys).
        #[arg(long)]
        team: PathBuf,
        /// The router's endpoint, e.g. tcp/127.0.0.1:7447.
        #[arg(long)]
        endpoint: String,
        /// Allow a non-loopback endpoint.
        #[arg(long)]
        allow_remote: bool,
        /// Override [swarm] mode.
        #[arg(long)]
        mode: Option<Mode>,
        /// Write the robot's counters here (JSON) at the end; `{id}` is
        /// replaced by the robot's id (required with several robots).
        #[arg(long)]
        report: Option<String>,
        /// Seconds to wait for the whole team at the start.
        #[arg(long, default_value_t = 30.0)]
        startup_timeout: f64,
        /// Restart a crashed robot from this state (JSON: position, weight,
        /// step, seq_floor; written by `run`) and join the running team.
        #[arg(long, conflicts_with = "ids")]
        resume_state: Option<PathBuf>,
    },
    /// Write N key files and a team file of public keys.
    Keygen {
        /// Team name.
        #[arg(long)]
        team: String,
        /// Number of robots.
        #[arg(long)]
        n: usize,
        /// Output folder.
        #[arg(long)]
        dir: PathBuf,
    },
    /// A non-member that forges or replays messages (security tests).
    #[command(hide = true)]
    Attack {
        #[arg(long)]
        mode: String,
        #[arg(long)]
        team_name: String,
        #[arg(long)]
        n: usize,
        #[arg(long)]
        endpoint: String,
        #[arg(long)]
        report: Option<PathBuf>,
    },
}

fn parse_crash(s: &str) -> Result<(usize, f64), String> {
    let (i, t) = s
        .split_once('@')
        .ok_or_else(|| format!("`{s}`: expected ROBOT@TIME, e.g. 3@20"))?;
    let i = i.parse().map_err(|_| format!("`{i}` is not a robot id"))?;
    let t = t.parse().map_err(|_| format!("`{t}` is not a time"))?;
    Ok((i, t))
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Cmd::Run {
            scenario,
            out,
            mode,
            t_end,
            dt,
            loss,
            crash,
            port,
            host,
            allow_remote,
            keys,
            attackers,
            robots_per_process,
            timeout,
        } => {
            let out = out.unwrap_or_else(|| default_out(&scenario));
            launch(&LaunchOptions {
                scenario,
                out,
                mode,
                t_end,
                dt,
                loss,
                crash,
                port,
                host,
                allow_remote,
                keys,
                attackers,
                robots_per_process,
                timeout,
            })
            .map(|dir| print_line(&dir.display().to_string()))
        }
        Cmd::Robot {
            scenario,
            id,
            ids,
            key,
            keys,
            team,
            endpoint,
            allow_remote,
            mode,
            report,
            startup_timeout,
            resume_state,
        } => (|| -> Result<(), SwarmError> {
            let (ids, keys) = match (id, ids, key, keys) {
                (Some(id), None, Some(key), None) => (vec![id], vec![key]),
                (None, Some(ids), None, Some(dir)) => {
                    let ids = node::parse_ids(&ids)?;
                    let keys = ids
                        .iter()
                        .map(|&i| trustcov_swarm::keys::key_path(&dir, i))
                        .collect();
                    (ids, keys)
                }
                _ => {
                    return Err(SwarmError::Input(
                        "give --id I with --key FILE, or --ids A-B with --keys DIR".into(),
                    ))
                }
            };
            let p = node::prepare(NodeOptions {
                scenario,
                ids,
                keys,
                team,
                endpoint,
                allow_remote,
                mode,
                report: report.clone(),
                startup_timeout: Duration::from_secs_f64(startup_timeout.max(0.0)),
                resume: resume_state,
            })?;
            let reports = node::run(p)?;
            if let Some(pattern) = report {
                for r in &reports {
                    node::write_report(&node::report_path(&pattern, r.robot), r)?;
                }
            }
            Ok(())
        })(),
        Cmd::Keygen { team, n, dir } => {
            trustcov_swarm::keys::keygen(&team, n, &dir, None).map(|_| {
                print_line(&format!(
                    "wrote {n} keys and {}",
                    trustcov_swarm::keys::team_path(&dir).display()
                ))
            })
        }
        Cmd::Attack {
            mode,
            team_name,
            n,
            endpoint,
            report,
        } => trustcov_swarm::attack::attack(&mode, &team_name, n, &endpoint, report),
    };
    if let Err(e) = result {
        let _ = writeln!(std::io::stderr(), "error: {e}");
        std::process::exit(e.exit_code());
    }
}

/// Prints one line on standard output. A closed pipe ends the program
/// silently with exit code 141, as a tool killed by SIGPIPE; another write
/// error is one line on standard error and exit code 1, never a panic.
fn print_line(line: &str) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = writeln!(out, "{line}").and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(141);
        }
        let _ = writeln!(
            std::io::stderr(),
            "error: cannot write standard output: {e}"
        );
        std::process::exit(1);
    }
}
