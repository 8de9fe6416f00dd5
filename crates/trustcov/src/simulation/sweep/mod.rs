//! Sweeps: many runs of a base scenario over a grid (or list) of parameter
//! values and seeds, in parallel, resumable and shardable, merged into one
//! tidy CSV.
//!
//! | module | holds |
//! |---|---|
//! | [`spec`] | the sweep file (`SPEC.toml`) |
//! | [`plan`] | the runs a spec stands for, in a fixed order |
//! | [`metrics`] | one run's end-of-run numbers |
//! | [`execute`] | running (a shard of) the plan, one file per finished run |
//! | [`merge`] | collecting run files into the CSV |

pub mod metrics;

pub use metrics::{run_metrics, RunMetrics};
