//! Errors of density specifications and raster files.

use std::path::PathBuf;

/// Why a density could not be built: names the scenario field
/// (`density.components[1].sigma`) or the file and position at fault.
#[derive(Debug, thiserror::Error)]
pub enum DensityError {
    /// A field of the `[density]` table has a bad value.
    #[error("{field}: {message}")]
    Field {
        /// The field's path, e.g. `density.components[1].sigma`.
        field: String,
        /// What is wrong, with the offending value.
        message: String,
    },
    /// A raster file has bad content.
    #[error("{}: {message}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong and where (line, row, column, value).
        message: String,
    },
    /// A raster file could not be decoded (not UTF-8, not a valid PNG);
    /// keeps the decoder's error as its source.
    #[error("{}: {message}: {source}", path.display())]
    Decode {
        /// The file.
        path: PathBuf,
        /// What could not be decoded.
        message: String,
        /// The decoder's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A field refused by the constructor it was passed to; keeps that
    /// constructor's error as its source.
    #[error("{field}: {source}")]
    Invalid {
        /// The field's path, e.g. `density.floor`.
        field: String,
        /// The constructor's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A raster file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

impl DensityError {
    pub(crate) fn field(field: impl Into<String>, message: impl Into<String>) -> Self {
        DensityError::Field {
            field: field.into(),
            message: message.into(),
        }
    }

    pub(crate) fn file(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        DensityError::File {
            path: path.into(),
            message: message.into(),
        }
    }
}
