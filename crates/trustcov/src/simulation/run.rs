//! A whole run: the time loop, the metrics and the records; and `compare`,
//! the same scenario under several laws from the same initial state.

use super::engine::{Evaluation, Simulator, SwarmState, WARM_START_MIN_ROBOTS};
use super::records::TRUSTCOV_VERSION;
use super::records::{
    CompareEntry, CompareSummary, MetricsRow, Snapshot, Summary, SummaryMetrics, TrajectoryRow,
};
use super::scenario::{Overrides, Scenario, ScenarioError, Setup};
use crate::io::round_time;
use crate::model::cost::cost_h_warm;
use crate::model::{cost_h, TrustLaw};
use std::collections::BTreeMap;

/// Everything a run produces: the three records of its output folder.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOutput {
    /// `summary.json`.
    pub summary: Summary,
    /// `trajectory.csv`, a row per robot per recorded step.
    pub trajectory: Vec<TrajectoryRow>,
    /// `metrics.csv`, a row per recorded step.
    pub metrics: Vec<MetricsRow>,
}

/// Where a run's rows go as they are made: streamed to files by the command
/// line (memory stays flat however long the run), kept in memory by [`run`].
pub trait RecordSink {
    /// One row of `trajectory.csv`.
    fn trajectory(&mut self, row: &TrajectoryRow) -> std::io::Result<()>;
    /// One row of `metrics.csv`.
    fn metrics(&mut self, row: &MetricsRow) -> std::io::Result<()>;
}

/// A [`RecordSink`] that keeps every row in memory.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MemorySink {
    /// The trajectory rows so far.
    pub trajectory: Vec<TrajectoryRow>,
    /// The metrics rows so far.
    pub metrics: Vec<MetricsRow>,
}

impl RecordSink for MemorySink {
    fn trajectory(&mut self, row: &TrajectoryRow) -> std::io::Result<()> {
        self.trajectory.push(row.clone());
        Ok(())
    }
    fn metrics(&mut self, row: &MetricsRow) -> std::io::Result<()> {
        self.metrics.push(row.clone());
        Ok(())
    }
}

/// Whether a state meets the tolerance: every robot within `tol` of its
/// centroid and, for the adaptive laws, the spread of `w - h` within `tol`.
fn is_converged(setup: &Setup, state: &SwarmState, e: &Evaluation) -> bool {
    let tol = setup.scenario.integration.tolerance;
    let law = setup.simulator.control.law;
    e.max_centroid_distance(&state.positions) <= tol
        && (!law.is_adaptive() || state.w_minus_h_spread() <= tol)
}

/// Cost H (eq. 2) of a state whose power diagram is in `e`: from
/// [`WARM_START_MIN_ROBOTS`] robots on, each Voronoi cell is warm-started
/// from the robot's power cell ([`cost_h_warm`], equal to [`cost_h`] to
/// round-off), below that exactly [`cost_h`].
fn voronoi_cost(sim: &Simulator, state: &SwarmState, e: &Evaluation) -> f64 {
    let (env, density) = (&sim.environment, sim.density.as_ref());
    if state.len() >= WARM_START_MIN_ROBOTS {
        cost_h_warm(&state.positions, env, density, &e.diagram)
    } else {
        cost_h(&state.positions, env, density)
    }
}

/// Runs a prepared scenario. `progress(step, total)` is called after every
/// step.
///
/// The loop: evaluate the controller at the current state (power diagram,
/// warm-started from the previous step's from [`WARM_START_MIN_ROBOTS`]
/// robots on, see [`Simulator::evaluate_warm`]; every robot's update; W),
/// record when due, take one step of the
/// integrator, repeat. Times are `k dt` (the last step is shortened to end
/// exactly at `t_end`). States are recorded at t = 0, every `record_stride`
/// steps and at the end. W is computed at every step (for
/// `cost_W_max_increase`), H only at recorded steps (the final state is always recorded, and the summary reuses its H). `empty_cell_steps`
/// counts the evaluated states (t = 0 included) with at least one empty cell.
/// Trajectory rows are written for the robots `[output] trajectory` selects
/// ([`OutputSpec::trajectory_robots`](super::scenario::OutputSpec::trajectory_robots)).
///
/// The rows are kept in memory; [`run_into`] streams them instead.
pub fn run(setup: &Setup, progress: &mut dyn FnMut(u64, u64)) -> RunOutput {
    let mut sink = MemorySink::default();
    let summary = run_into(setup, &mut sink, progress).expect("a memory sink never fails");
    RunOutput {
        summary,
        trajectory: sink.trajectory,
        metrics: sink.metrics,
    }
}

/// As [`run`], handing every row to `sink` as soon as it is made (times
/// rounded to 12 significant digits, see [`round_time`]); stops at the first
/// error of the sink. The summary's `command` and `files` are left empty for
/// the caller to fill.
pub fn run_into(
    setup: &Setup,
    sink: &mut dyn RecordSink,
    progress: &mut dyn FnMut(u64, u64),
) -> std::io::Result<Summary> {
    let sim = &setup.simulator;
    let dt = sim.dt;
    let t_end = setup.scenario.integration.t_end;
    let total = setup.steps;
    let mut state = setup.initial.clone();
    let mut eval = sim.evaluate(&state);
    let initial = Snapshot::of(&state, &eval);
    let cost_w_initial = eval.cost_w(&state.weights);
    let mut w_prev = cost_w_initial;
    let mut max_increase = 0.0f64;
    let mut empty_steps = u64::from(eval.massless_cell_count() > 0);
    // The robots of trajectory.csv (`[output] trajectory`).
    let recorded = setup.scenario.output.trajectory_robots(state.len());
    // Records a state; returns its cost H, which the summary reuses (the
    // final state is always recorded, and H costs a whole Voronoi diagram).
    let mut record = |state: &SwarmState, e: &Evaluation, w: f64| -> std::io::Result<f64> {
        let t = round_time(state.t);
        for &i in &recorded {
            let p = state.positions[i];
            let u = &e.updates[i];
            sink.trajectory(&TrajectoryRow {
                t,
                step: state.step,
                robot: i,
                x: p.x,
                y: p.y,
                w: state.weights[i],
                h: state.health[i],
                mass: u.moments.mass,
                cx: u.centroid.map(|c| c.x),
                cy: u.centroid.map(|c| c.y),
            })?;
        }
        let h = voronoi_cost(sim, state, e);
        sink.metrics(&MetricsRow {
            t,
            step: state.step,
            cost_W: w,
            cost_H: h,
            sensing_cost: e.sensing_cost(&state.health),
            w_minus_h_spread: state.w_minus_h_spread(),
            max_centroid_distance: e.max_centroid_distance(&state.positions),
            empty_cells: e.massless_cell_count(),
        })?;
        Ok(h)
    };
    let mut h_last = record(&state, &eval, cost_w_initial)?;
    let stop_early = setup.scenario.integration.stop_at_convergence;
    let mut converged = is_converged(setup, &state, &eval);
    let mut w_now = cost_w_initial;
    if !(stop_early && converged) {
        for k in 0..total {
            setup.advance(&mut state, &eval);
            eval = sim.evaluate_warm(&state, &eval);
            w_now = eval.cost_w(&state.weights);
            max_increase = max_increase.max(w_now - w_prev);
            w_prev = w_now;
            if eval.massless_cell_count() > 0 {
                empty_steps += 1;
            }
            converged = is_converged(setup, &state, &eval);
            let last = k + 1 == total || (stop_early && converged);
            if last || (k + 1) % setup.record_stride == 0 {
                h_last = record(&state, &eval, w_now)?;
            }
            progress(k + 1, total);
            if last {
                break;
            }
        }
    }
    let final_state = Snapshot::of(&state, &eval);
    let summary = Summary {
        scenario: setup.scenario.name.clone(),
        n: state.len(),
        law: setup.simulator.control.law,
        dt,
        t_end,
        steps: state.step,
        initial,
        final_state,
        metrics: SummaryMetrics {
            cost_W_initial: cost_w_initial,
            cost_W_final: w_now,
            cost_W_max_increase: max_increase,
            // The last record is of the final state.
            cost_H_final: h_last,
            sensing_cost_final: eval.sensing_cost(&state.health),
            w_minus_h_spread_final: state.w_minus_h_spread(),
            max_centroid_distance_final: eval.max_centroid_distance(&state.positions),
            empty_cell_steps: empty_steps,
            converged,
        },
        environment: sim
            .environment
            .vertices()
            .iter()
            .map(|v| v.to_array())
            .collect(),
        scenario_toml: setup.scenario.to_toml(),
        trustcov_version: TRUSTCOV_VERSION.to_string(),
        command: String::new(),
        files: BTreeMap::new(),
    };
    Ok(summary)
}

/// One law's line of `compare.json`, from its run's summary.
pub fn compare_entry(summary: &Summary) -> CompareEntry {
    CompareEntry {
        law: summary.law.name().to_string(),
        dir: summary.law.name().to_string(),
        sensing_cost_final: summary.metrics.sensing_cost_final,
        cost_W_final: summary.metrics.cost_W_final,
        w_minus_h_spread_final: summary.metrics.w_minus_h_spread_final,
    }
}

/// `scenario` with `law` in place of its own (re-validated), ready to
/// prepare: each run of a comparison.
pub fn with_law(scenario: &Scenario, law: TrustLaw) -> Result<Scenario, ScenarioError> {
    let mut s = scenario.clone();
    s.apply_overrides(&Overrides {
        law: Some(law),
        ..Overrides::default()
    })?;
    Ok(s)
}

/// The laws `trustcov compare` runs, in order.
pub const COMPARE_LAWS: [TrustLaw; 3] = [TrustLaw::Point, TrustLaw::Fixed, TrustLaw::Oracle];

/// The runs of a comparison and its table.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareOutput {
    /// One run per law, in the order of [`COMPARE_LAWS`].
    pub runs: Vec<(TrustLaw, RunOutput)>,
    /// `compare.json`.
    pub summary: CompareSummary,
}

/// Runs `scenario` under each of `laws` (the seed and every other value
/// unchanged, so every run starts from the same positions; `oracle` starts
/// from `w = h`). `progress(law_index, step, total)` reports progress.
pub fn compare(
    scenario: &Scenario,
    laws: &[TrustLaw],
    progress: &mut dyn FnMut(usize, u64, u64),
) -> Result<CompareOutput, ScenarioError> {
    let mut runs = Vec::new();
    let mut entries = Vec::new();
    for (k, &law) in laws.iter().enumerate() {
        let setup = with_law(scenario, law)?.prepare()?;
        let out = run(&setup, &mut |step, total| progress(k, step, total));
        entries.push(compare_entry(&out.summary));
        runs.push((law, out));
    }
    Ok(CompareOutput {
        runs,
        summary: CompareSummary {
            scenario: scenario.name.clone(),
            runs: entries,
            trustcov_version: TRUSTCOV_VERSION.to_string(),
            command: String::new(),
            files: BTreeMap::new(),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Counts rows and notes how many steps had been reported when each
    /// arrived: rows must arrive during the run, not all at its end.
    struct Probe<'a> {
        steps_done: &'a std::cell::Cell<u64>,
        first_rows_at: Vec<u64>,
    }

    impl RecordSink for Probe<'_> {
        fn trajectory(&mut self, _: &TrajectoryRow) -> std::io::Result<()> {
            Ok(())
        }
        fn metrics(&mut self, _: &MetricsRow) -> std::io::Result<()> {
            self.first_rows_at.push(self.steps_done.get());
            Ok(())
        }
    }

    #[test]
    fn records_are_streamed_as_they_are_made() {
        let mut s = Scenario::builtin("paper-a").unwrap();
        s.apply_overrides(&Overrides {
            t_end: Some(1.0),
            ..Overrides::default()
        })
        .unwrap();
        let setup = s.prepare().unwrap();
        let steps = std::cell::Cell::new(0);
        let mut probe = Probe {
            steps_done: &steps,
            first_rows_at: Vec::new(),
        };
        run_into(&setup, &mut probe, &mut |k, _| steps.set(k)).unwrap();
        // t = 0, then every 10 steps: each row reaches the sink before the
        // next step is reported.
        let want: Vec<u64> = (0..=10).map(|k| (k * 10).max(1) - 1).collect();
        let want: Vec<u64> = std::iter::once(0)
            .chain(want[1..].iter().copied())
            .collect();
        assert_eq!(probe.first_rows_at, want);
    }

    /// A sampled trajectory is exactly the full one restricted to the
    /// sampled robots, and "none" writes no row; metrics are unchanged.
    #[test]
    fn output_trajectory_selects_the_recorded_robots() {
        use crate::simulation::scenario::TrajectorySpec;
        let mut s = Scenario::builtin("paper-a").unwrap();
        s.apply_overrides(&Overrides {
            t_end: Some(0.5),
            ..Overrides::default()
        })
        .unwrap();
        let full = run(&s.prepare().unwrap(), &mut |_, _| {});
        s.output.trajectory = Some(TrajectorySpec::Sample(3));
        let sampled = run(&s.prepare().unwrap(), &mut |_, _| {});
        let want: Vec<&TrajectoryRow> = full
            .trajectory
            .iter()
            .filter(|r| [0, 3, 6].contains(&r.robot))
            .collect();
        assert_eq!(sampled.trajectory.iter().collect::<Vec<_>>(), want);
        assert_eq!(sampled.metrics, full.metrics);
        s.output.trajectory = Some(TrajectorySpec::None);
        let none = run(&s.prepare().unwrap(), &mut |_, _| {});
        assert!(none.trajectory.is_empty());
        assert_eq!(none.metrics, full.metrics);
    }

    #[test]
    fn a_failing_sink_stops_the_run() {
        struct Full;
        impl RecordSink for Full {
            fn trajectory(&mut self, _: &TrajectoryRow) -> std::io::Result<()> {
                Err(std::io::Error::other("disk full"))
            }
            fn metrics(&mut self, _: &MetricsRow) -> std::io::Result<()> {
                Ok(())
            }
        }
        let setup = Scenario::builtin("paper-a").unwrap().prepare().unwrap();
        let mut calls = 0;
        let r = run_into(&setup, &mut Full, &mut |_, _| calls += 1);
        assert!(r.is_err() && calls == 0);
    }
}
