//! Figures, animation and a self-contained HTML report for trustcov runs,
//! drawn from an output folder (`summary.json`, `trajectory.csv`,
//! `metrics.csv`).

use std::path::{Path, PathBuf};

/// Why plotting failed.
#[derive(Debug, thiserror::Error)]
pub enum VizError {
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
}

/// Draws every figure and the report of one run's output folder; returns the
/// files written. (Skeleton: the figures are not drawn yet.)
pub fn plot_run(dir: &Path) -> Result<Vec<PathBuf>, VizError> {
    let _ = dir;
    Ok(Vec::new())
}

/// Draws the figures and the report of a `trustcov compare` folder, and of
/// each run in it; returns the files written. (Skeleton.)
pub fn plot_compare(dir: &Path) -> Result<Vec<PathBuf>, VizError> {
    let _ = dir;
    Ok(Vec::new())
}
