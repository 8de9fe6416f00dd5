//! Sweeps: many runs of a base scenario over a grid (or list) of parameter
//! values and seeds, in parallel, resumable and shardable, merged into one
//! tidy CSV.
//!
//! | module | holds |
//! |---|---|
//! | [`spec`] | the sweep file (`SPEC.toml`) |
//! | [`plan`] | the runs a spec stands for, in a fixed order |
//! | [`metrics`] | one run's end-of-run numbers |
//! | [`execute`](mod@execute) | running (a shard of) the plan, one file per finished run |
//! | [`folder`] | the folders a sweep writes: checks, lock, atomic install |
//! | [`merge`] | collecting run files into the CSV, checked against the plan |
//!
//! Every run is single-threaded (10-robot swarms are far below the engine's
//! parallel threshold) and depends only on its scenario and seed, so the
//! results are the same for any thread count or sharding.

pub mod execute;
pub mod folder;
pub mod merge;
pub mod metrics;
pub mod plan;
pub mod spec;

pub use execute::{execute, Executed, Shard};
pub use folder::SweepFolder;
pub use merge::{collect, Merged};
pub use metrics::{run_metrics, RunMetrics};
pub use plan::Plan;
pub use spec::{LoadedSpec, SweepSpec};

/// Why a sweep could not be run or merged.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The spec, a folder or a value is wrong (the CLI's exit code 2).
    #[error("{origin}{}: {message}", line.map(|l| format!(", line {l}")).unwrap_or_default())]
    Input {
        /// The file or flag.
        origin: String,
        /// The line, when known.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// Reading or writing a file failed (exit code 1).
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}
