//! The scenario with its `[swarm]` and `[faults]` tables.
//!
//! The core parser knows nothing of the swarm, so the two tables are parsed
//! here (strictly: unknown keys are errors) and blanked out of the text the
//! core parser sees, line for line, so that its errors keep their line
//! numbers.
//!
//! ```toml
//! [swarm]
//! team = "trustcov"       # key expressions trustcov/<team>/...
//! comm_range = 4.0        # metres; robots farther apart do not hear each other
//! mode = "sync"           # or "async"
//! rate = 50.0             # async: steps per second of each robot's clock
//! round_timeout_ms = 2000 # sync: a neighbor silent this long is missing for the step
//! w_max = 1.2             # team-agreed weight bound (default from the scenario)
//!
//! [faults]
//! loss = 0.2              # probability that a message is lost
//! delay_ms = 0.0          # extra delay (Zenoh), fixed ...
//! jitter_ms = 0.0         # ... plus uniform jitter
//! delay_steps = 0         # extra delay in rounds (in-memory bus)
//! seed = 1                # loss and jitter generator
//! [[faults.crash]]
//! robot = 3
//! t = 20.0                # the launcher SIGKILLs the robot's process at this time
//! restart_after = 5.0     # optional: restart it this many seconds later
//! ```

use crate::{input, SwarmError};
use serde::{Deserialize, Serialize};
use trustcov::model::TrustLaw;
use trustcov::simulation::scenario::sensor_spec::SensorKind;
use trustcov::simulation::{Method, Scenario, Setup};

/// Sync (lock-step rounds) or async (each robot on its own clock).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Two message rounds per step; every robot moves from step k to k+1
    /// together.
    #[default]
    Sync,
    /// Each robot steps at its own rate with the latest states it has.
    Async,
}

impl std::str::FromStr for Mode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "sync" => Ok(Mode::Sync),
            "async" => Ok(Mode::Async),
            _ => Err(format!("mode `{s}`: expected sync or async")),
        }
    }
}

/// The `[swarm]` table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SwarmSpec {
    /// Team name (key expressions and signatures).
    pub team: String,
    /// Communication range R_c (infinite when absent).
    pub comm_range: Option<f64>,
    /// Sync or async.
    pub mode: Mode,
    /// Async: steps per second of each robot's clock.
    pub rate: f64,
    /// Sync: how long a robot waits for a round's messages (milliseconds).
    pub round_timeout_ms: u64,
    /// Team-agreed bound on the weights for the cell certificate.
    pub w_max: Option<f64>,
}

impl Default for SwarmSpec {
    fn default() -> Self {
        SwarmSpec {
            team: "trustcov".into(),
            comm_range: None,
            mode: Mode::Sync,
            rate: 100.0,
            round_timeout_ms: 2000,
            w_max: None,
        }
    }
}

/// One injected crash.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Crash {
    /// The robot whose process is killed.
    pub robot: usize,
    /// Simulated time of the kill (the launcher kills it once the swarm has
    /// published this time).
    pub t: f64,
    /// Restart the robot this many seconds (simulated) later, if given.
    pub restart_after: Option<f64>,
}

/// The `[faults]` table.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FaultsSpec {
    /// Probability that any one message is lost.
    pub loss: f64,
    /// Extra delay of every message (Zenoh transport), milliseconds.
    pub delay_ms: f64,
    /// Extra uniform jitter in [0, jitter_ms) (Zenoh transport).
    pub jitter_ms: f64,
    /// Extra delay in rounds (in-memory bus).
    pub delay_steps: u64,
    /// Seed of the loss and jitter generator.
    pub seed: u64,
    /// Robots killed during the run.
    pub crash: Vec<Crash>,
}

/// A scenario with its swarm and fault settings.
#[derive(Clone, Debug)]
pub struct SwarmScenario {
    /// The core scenario, prepared (initial state, simulator).
    pub setup: Setup,
    /// `[swarm]`.
    pub swarm: SwarmSpec,
    /// `[faults]`.
    pub faults: FaultsSpec,
}

impl SwarmScenario {
    /// Loads a built-in name or a TOML file.
    pub fn load(name_or_path: &str) -> Result<SwarmScenario, SwarmError> {
        let (text, origin, base) = if let Some(t) = Scenario::builtin_toml(name_or_path) {
            (t.to_string(), name_or_path.to_string(), None)
        } else {
            let path = std::path::Path::new(name_or_path);
            let text = trustcov::io::read_spec_text(path).map_err(|e| {
                input(format!(
                    "scenario `{name_or_path}`: {e} (not a built-in: {})",
                    Scenario::builtin_names().join(", ")
                ))
            })?;
            let base = path
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
                .map(|p| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf()));
            (text, path.display().to_string(), base)
        };
        Self::from_toml_str(&text, &origin, base.as_deref())
    }

    /// Parses scenario text with optional `[swarm]` and `[faults]` tables.
    pub fn from_toml_str(
        text: &str,
        origin: &str,
        base: Option<&std::path::Path>,
    ) -> Result<SwarmScenario, SwarmError> {
        let mut table: toml::Table =
            toml::from_str(text).map_err(|e| input(format!("{origin}: {e}")))?;
        let swarm: SwarmSpec = match table.remove("swarm") {
            Some(v) => v
                .try_into()
                .map_err(|e| input(format!("{origin}: [swarm]: {e}")))?,
            None => SwarmSpec::default(),
        };
        let faults: FaultsSpec = match table.remove("faults") {
            Some(v) => v
                .try_into()
                .map_err(|e| input(format!("{origin}: [faults]: {e}")))?,
            None => FaultsSpec::default(),
        };
        let core_text = blank_tables(text, &["swarm", "faults"]);
        let scenario =
            Scenario::from_toml_str(&core_text, origin, base).map_err(|e| input(e.to_string()))?;
        let s = SwarmScenario::new(scenario, swarm, faults)?;
        Ok(s)
    }

    /// Validates and prepares.
    pub fn new(
        scenario: Scenario,
        swarm: SwarmSpec,
        faults: FaultsSpec,
    ) -> Result<SwarmScenario, SwarmError> {
        crate::keys::validate_team_name(&swarm.team)
            .map_err(|e| input(format!("[swarm] team: {e}")))?;
        if let Some(r) = swarm.comm_range {
            if r.is_nan() || r <= 0.0 {
                return Err(input(format!("[swarm] comm_range = {r}: must be positive")));
            }
        }
        if !(swarm.rate > 0.0 && swarm.rate.is_finite()) {
            return Err(input(format!(
                "[swarm] rate = {}: must be positive",
                swarm.rate
            )));
        }
        if swarm.round_timeout_ms == 0 {
            return Err(input("[swarm] round_timeout_ms must be positive"));
        }
        if !(0.0..1.0).contains(&faults.loss) {
            return Err(input(format!(
                "[faults] loss = {}: must be in [0, 1)",
                faults.loss
            )));
        }
        for (name, v) in [
            ("delay_ms", faults.delay_ms),
            ("jitter_ms", faults.jitter_ms),
        ] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(input(format!("[faults] {name} = {v}: must be >= 0")));
            }
        }
        let n = scenario.robots.n;
        for c in &faults.crash {
            if c.robot >= n {
                return Err(input(format!(
                    "[faults] crash robot = {}: out of range (the scenario has {n} robots, ids 0..{})",
                    c.robot,
                    n - 1
                )));
            }
            if !(c.t >= 0.0 && c.t.is_finite()) {
                return Err(input(format!("[faults] crash t = {}: must be >= 0", c.t)));
            }
            if let Some(r) = c.restart_after {
                if !(r > 0.0 && r.is_finite()) {
                    return Err(input(format!(
                        "[faults] crash restart_after = {r}: must be positive"
                    )));
                }
            }
        }
        // A robot crashes again only once it is back.
        for a in &faults.crash {
            for b in &faults.crash {
                if a.robot == b.robot
                    && a.t < b.t
                    && a.restart_after.map_or(true, |r| a.t + r >= b.t)
                {
                    return Err(input(format!(
                        "[faults] crash robot = {}: a crash at t = {} while it is still down from the crash at t = {}",
                        a.robot, b.t, a.t
                    )));
                }
            }
            let same = faults
                .crash
                .iter()
                .filter(|b| b.robot == a.robot && b.t == a.t)
                .count();
            if same > 1 {
                return Err(input(format!(
                    "[faults] crash robot = {}: two crashes at t = {}",
                    a.robot, a.t
                )));
            }
        }
        if scenario.integration.method != Method::Euler {
            return Err(input(format!(
                "integration.method = \"{}\": the swarm integrates with \"euler\" only (one evaluation per step)",
                scenario.integration.method.name()
            )));
        }
        if scenario.control.law == TrustLaw::HeavyBall {
            return Err(input(
                "control.law = \"heavy-ball\": not supported by the swarm (each robot would have \
                 to carry its momentum z_i from round to round); run it with `trustcov run`",
            ));
        }
        refuse_what_the_robots_cannot_carry(&scenario)?;
        let setup = scenario.prepare().map_err(|e| input(e.to_string()))?;
        Ok(SwarmScenario {
            setup,
            swarm,
            faults,
        })
    }

    /// The communication range (infinite when not set).
    pub fn comm_range(&self) -> f64 {
        self.swarm.comm_range.unwrap_or(f64::INFINITY)
    }

    /// The team-agreed weight bound: `[swarm] w_max`, or else
    /// `max_j h_j + max_j (w0_j - h_j)`, which the vanishing-cell limiter's
    /// maximum principle keeps (every `w - h` stays in its initial range).
    pub fn w_max(&self) -> f64 {
        self.swarm.w_max.unwrap_or_else(|| {
            let s = &self.setup.initial;
            let hmax = s.health.iter().copied().fold(f64::MIN, f64::max);
            let xmax = s
                .weights
                .iter()
                .zip(&s.health)
                .map(|(w, h)| w - h)
                .fold(f64::MIN, f64::max);
            hmax + xmax
        })
    }
}

/// Replaces the lines of the named top-level tables (their header and every
/// line up to the next header that is not a sub-table) by empty lines.
/// The scenario tables a robot process does not carry yet: adversaries
/// (their lies are applied by the simulator's neighbor reports, which no
/// robot process runs) and the sensor models whose readings or health change
/// with time or point in ways the robots' exchange does not reproduce (noise
/// drawn at each robot's own copy of an edge, health schedules). Refused,
/// naming the table, rather than run as if every robot were honest and
/// healthy.
fn refuse_what_the_robots_cannot_carry(scenario: &Scenario) -> Result<(), SwarmError> {
    if let Some(a) = scenario.adversary.first() {
        return Err(input(format!(
            "[[adversary]] (robot {} is a \"{}\" liar): the swarm's robots do not carry \
             adversaries yet and would run it as an honest robot; run it with `trustcov run`",
            a.robot,
            a.kind.name()
        )));
    }
    let model = scenario.sensor.as_ref().map(|s| s.model);
    if let Some(kind @ (SensorKind::Noisy | SensorKind::Drift)) = model {
        return Err(input(format!(
            "[sensor] model = \"{}\": the swarm's robots do not carry {} yet; \
             run it with `trustcov run`",
            kind.name(),
            if kind == SensorKind::Noisy {
                "reading noise (each robot would draw it at its own copy of an edge)"
            } else {
                "health schedules (every robot would keep its initial health)"
            }
        )));
    }
    Ok(())
}

fn blank_tables(text: &str, names: &[&str]) -> String {
    let mut out = String::with_capacity(text.len());
    let mut blanking = false;
    for line in text.lines() {
        let t = line.trim_start();
        if t.starts_with('[') {
            let inner = t.trim_start_matches('[').trim_start();
            let head = inner
                .split([']', '.'])
                .next()
                .unwrap_or("")
                .trim()
                .trim_matches('"');
            blanking = names.contains(&head);
        }
        if !blanking {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_are_parsed_strictly_and_lines_kept() {
        let base = Scenario::builtin_toml("paper-a").unwrap();
        let text = format!("{base}\n[swarm]\ncomm_range = 3.0\n[faults]\nloss = 0.2\n[[faults.crash]]\nrobot = 2\nt = 1.0\n");
        let s = SwarmScenario::from_toml_str(&text, "x", None).unwrap();
        assert_eq!(s.swarm.comm_range, Some(3.0));
        assert_eq!(s.faults.loss, 0.2);
        assert_eq!(s.faults.crash[0].robot, 2);
        let bad = format!("{base}\n[swarm]\ncomm_rang = 3.0\n");
        let e = SwarmScenario::from_toml_str(&bad, "x", None).unwrap_err();
        assert!(e.to_string().contains("comm_rang"), "{e}");
        let bad = format!("{base}\n[faults]\n[[faults.crash]]\nrobot = 10\nt = 1.0\n");
        assert!(SwarmScenario::from_toml_str(&bad, "x", None).is_err());
        // The core still names the right line after the tables.
        let bad = base
            .replace("[control]", "[swarm]\nmode = \"sync\"\n\n[control]")
            .replace("k_p = 1.0", "k_p = -1.0");
        let e = SwarmScenario::from_toml_str(&bad, "x", None)
            .unwrap_err()
            .to_string();
        let line = text_line(&bad, "k_p = -1.0");
        assert!(e.contains(&format!("line {line}")), "{e}");
    }

    fn text_line(text: &str, needle: &str) -> usize {
        text.lines().position(|l| l.contains(needle)).unwrap() + 1
    }
}
