//! Why plotting failed: the input's fault, an unwritable output, or a defect.

use std::path::PathBuf;

/// Why plotting failed.
#[derive(Debug, thiserror::Error)]
pub enum VizError {
    /// An input file or folder is missing or malformed (the user's to fix).
    #[error("{path}: {message}", path = path.display())]
    Input {
        /// The file or folder.
        path: PathBuf,
        /// What is wrong, with the line when there is one.
        message: String,
    },
    /// An output file could not be written.
    #[error("cannot write {path}: {message}", path = path.display())]
    Output {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// Drawing failed (a defect, not the input's fault).
    #[error("drawing failed: {0}")]
    Render(String),
}

impl VizError {
    /// True when the error is the input's fault (a CLI exits with code 2).
    pub fn is_input(&self) -> bool {
        matches!(self, VizError::Input { .. })
    }
}
