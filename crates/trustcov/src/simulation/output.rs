//! Writing a run's output folder, atomically: everything is written into a
//! temporary folder next to the destination, which is renamed into place only
//! when every file was written (an existing destination is replaced only
//! then). A failed run leaves the destination as it was.

use super::records::{CompareSummary, MetricsRow, Summary, TrajectoryRow};
use super::run::RunOutput;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// A file or folder that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct OutputError {
    /// The file or folder.
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
}

impl OutputError {
    /// An error about `path`.
    pub fn new(path: &Path, message: impl std::fmt::Display) -> Self {
        OutputError {
            path: path.to_path_buf(),
            message: message.to_string(),
        }
    }
}

/// Writes `value` as pretty JSON (with a final newline) to `path`.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), OutputError> {
    let mut text = serde_json::to_string_pretty(value).map_err(|e| OutputError::new(path, e))?;
    text.push('\n');
    std::fs::write(path, text).map_err(|e| OutputError::new(path, e))
}

/// Writes `rows` as CSV with a header row to `path`.
pub fn write_csv<T: Serialize>(path: &Path, rows: &[T]) -> Result<(), OutputError> {
    let mut w = csv::Writer::from_path(path).map_err(|e| OutputError::new(path, e))?;
    for r in rows {
        w.serialize(r).map_err(|e| OutputError::new(path, e))?;
    }
    w.flush().map_err(|e| OutputError::new(path, e))
}

/// Writes `summary.json`, `trajectory.csv` and `metrics.csv` into the
/// existing folder `dir`.
pub fn write_run_files(dir: &Path, out: &RunOutput) -> Result<(), OutputError> {
    write_json::<Summary>(&dir.join("summary.json"), &out.summary)?;
    write_csv::<TrajectoryRow>(&dir.join("trajectory.csv"), &out.trajectory)?;
    write_csv::<MetricsRow>(&dir.join("metrics.csv"), &out.metrics)
}

/// Writes `compare.json` into the existing folder `dir`.
pub fn write_compare_file(dir: &Path, summary: &CompareSummary) -> Result<(), OutputError> {
    write_json(&dir.join("compare.json"), summary)
}

/// Builds the folder `dest` atomically: `fill` writes into a fresh temporary
/// folder next to `dest`, which then replaces `dest`. On any error the
/// temporary folder is removed and `dest` is untouched.
pub fn write_folder_atomically<E: From<OutputError>>(
    dest: &Path,
    fill: impl FnOnce(&Path) -> Result<(), E>,
) -> Result<(), E> {
    let parent = match dest.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent).map_err(|e| OutputError::new(&parent, e))?;
    let name = dest
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = unique_sibling(&parent, &name, "tmp");
    std::fs::create_dir(&tmp).map_err(|e| OutputError::new(&tmp, e))?;
    let result = fill(&tmp).and_then(|()| replace_dir(&tmp, dest).map_err(E::from));
    if result.is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    result
}

fn unique_sibling(parent: &Path, name: &str, tag: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    parent.join(format!(".{name}.{tag}-{}-{nanos}", std::process::id()))
}

fn replace_dir(tmp: &Path, dest: &Path) -> Result<(), OutputError> {
    if dest.exists() {
        if !dest.is_dir() {
            return Err(OutputError::new(dest, "exists and is not a folder"));
        }
        let parent = dest
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let name = dest
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let old = unique_sibling(parent, &name, "old");
        std::fs::rename(dest, &old).map_err(|e| OutputError::new(dest, e))?;
        if let Err(e) = std::fs::rename(tmp, dest) {
            let _ = std::fs::rename(&old, dest);
            return Err(OutputError::new(dest, e));
        }
        let _ = std::fs::remove_dir_all(&old);
        Ok(())
    } else {
        std::fs::rename(tmp, dest).map_err(|e| OutputError::new(dest, e))
    }
}
