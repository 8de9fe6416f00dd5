//! Scenarios, the swarm state, the time step, the integrators, the metrics and
//! the records a run writes.
//!
//! | module | holds |
//! |---|---|
//! | [`scenario`] | the TOML scenario format, its validation and the built-in scenarios `paper-a`, `paper-b`, `paper-c` |
//! | [`engine`] | the swarm state, one evaluation of the controller over the whole power diagram, and the integrators (Euler, Heun, RK4) |
//! | [`mod@run`] | a whole run: the time loop, the metrics, the records, `compare` |
//! | [`output`] | writing a run's folder atomically |
//! | [`records`] | the file formats |
//!
//! Robot indices are 0-based everywhere in files (the paper counts from 1: its
//! "robot 2" is our robot 1).
//!
//! ```
//! use trustcov::simulation::{run, Overrides, Scenario};
//! let mut s = Scenario::builtin("paper-a").unwrap();
//! s.apply_overrides(&Overrides { t_end: Some(1.0), ..Default::default() }).unwrap();
//! let out = run(&s.prepare().unwrap(), &mut |_step, _total| {});
//! assert_eq!(out.summary.steps, 100);
//! // Theorem 1: the cost W (eq. 4) never increases.
//! assert!(out.summary.metrics.cost_W_final < out.summary.metrics.cost_W_initial);
//! ```

pub mod adversary;
pub mod engine;
pub mod output;
pub mod records;
pub mod run;
pub mod scenario;
pub mod sweep;

pub use engine::{Evaluation, Method, Simulator, SwarmState};
pub use run::{
    compare, compare_entry, run, run_into, with_law, CompareOutput, MemorySink, RecordSink,
    RunOutput, COMPARE_LAWS,
};
pub use scenario::{Overrides, Positions, Scenario, ScenarioError, Setup};
