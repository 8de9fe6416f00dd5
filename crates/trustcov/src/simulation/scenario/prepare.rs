//! Making a scenario ready to run, and the files it has already read.

use super::error::ScenarioError;
use super::schema::{EnvironmentSpec, Scenario};
use super::validate;
use crate::density::{Density, DensitySpec};
use crate::geometry::{ConvexPolygon, Vec2};
use crate::model::TrustLaw;
use crate::simulation::engine::{Evaluation, Simulator, SwarmState};
use std::path::PathBuf;
use std::sync::Arc;

/// A density built from `spec` over `environment`.
#[derive(Debug)]
pub(super) struct LoadedDensity {
    pub environment: EnvironmentSpec,
    pub spec: DensitySpec,
    pub density: Arc<dyn Density>,
}

/// Positions read from a CSV file, with the CSV line of each.
#[derive(Debug)]
pub(super) struct LoadedCsv {
    pub path: PathBuf,
    pub points: Vec<Vec2>,
    pub lines: Vec<usize>,
}

/// The files a scenario has read (a raster density, a positions CSV), kept
/// so that validation, `prepare` and every law of `compare` read each file
/// once. Each entry remembers what it was built from and is used only while
/// that is unchanged. Not part of a scenario's value: always equal.
#[derive(Clone, Debug, Default)]
pub struct Loaded {
    pub(super) density: Option<Arc<LoadedDensity>>,
    pub(super) csv: Option<Arc<LoadedCsv>>,
}

impl PartialEq for Loaded {
    fn eq(&self, _: &Loaded) -> bool {
        true
    }
}

impl Loaded {
    /// The density built for `spec` over `environment`, if it was.
    pub(super) fn density(
        &self,
        environment: &EnvironmentSpec,
        spec: &DensitySpec,
    ) -> Option<Arc<dyn Density>> {
        self.density
            .as_ref()
            .filter(|d| d.environment == *environment && d.spec == *spec)
            .map(|d| d.density.clone())
    }

    /// The positions read from `path`, if they were.
    pub(super) fn csv(&self, path: &std::path::Path) -> Option<Arc<LoadedCsv>> {
        self.csv.as_ref().filter(|c| c.path == path).cloned()
    }
}

/// A scenario made ready to run: the environment, density, initial state and
/// simulator.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The scenario (with every override applied).
    pub scenario: Scenario,
    /// The environment Q.
    pub environment: ConvexPolygon,
    /// The state at t = 0 (for `oracle`, the weights are the health values).
    pub initial: SwarmState,
    /// The simulator.
    pub simulator: Simulator,
    /// Number of steps to take ([`Scenario::steps`]).
    pub steps: u64,
    /// Record every this many steps.
    pub record_stride: u64,
}

impl Setup {
    /// The time of step `k`: `k dt`, except that the last step ends exactly at
    /// `t_end` (so a `t_end` that is not a multiple of `dt` ends with a
    /// shorter step). The one time schedule of every loop that steps a
    /// scenario: the simulator's run and each robot process of the swarm.
    pub fn time_of_step(&self, k: u64) -> f64 {
        let t_end = self.scenario.integration.t_end;
        if k >= self.steps {
            t_end
        } else {
            (k as f64 * self.simulator.dt).min(t_end)
        }
    }

    /// Advances `state` (evaluated in `eval`) by one step of the schedule
    /// [`time_of_step`](Self::time_of_step): to the time of step
    /// `state.step + 1`.
    pub fn advance(&self, state: &mut SwarmState, eval: &Evaluation) {
        let t_next = self.time_of_step(state.step + 1);
        self.simulator.advance(state, eval, t_next - state.t);
        state.t = t_next;
    }
}

/// Validates `s` and builds its setup, reusing the files `s` has read.
pub(super) fn prepare(s: &Scenario) -> Result<Setup, ScenarioError> {
    let c = validate::check(s, &s.name, None)?;
    let robust = super::sensor_spec::check(s, &c.h, &s.name, None)?;
    // A health schedule may already act at t = 0 (a step at t = 0).
    let health: Vec<f64> = (0..c.h.len())
        .map(|i| robust.sensor.health(i, 0.0).unwrap_or(c.h[i]))
        .collect();
    let weights = if s.control.law == TrustLaw::Oracle {
        health.clone()
    } else {
        c.w0
    };
    let initial = SwarmState {
        t: 0.0,
        step: 0,
        positions: c.positions,
        weights,
        health,
        flow: None,
    };
    let i = &s.integration;
    let simulator = Simulator {
        environment: c.environment.clone(),
        density: c.density,
        sensor: robust.sensor,
        control: s.control.params(),
        method: i.method,
        dt: i.dt,
        adversaries: robust.adversaries,
    };
    Ok(Setup {
        scenario: s.clone(),
        environment: c.environment,
        initial,
        simulator,
        steps: i.steps(),
        record_stride: i.record_stride(),
    })
}
