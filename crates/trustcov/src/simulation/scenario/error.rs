//! Why a scenario could not be loaded.

use crate::density::DensityError;
use crate::io::SitesCsvError;

fn at(line: &Option<usize>) -> String {
    line.map(|l| format!(", line {l}")).unwrap_or_default()
}

/// Why a scenario could not be loaded. Every variant names where the problem
/// is; the lower error (I/O, TOML, density, CSV) is kept as the source (boxed,
/// to keep `Result`s small).
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// Neither a built-in name nor an existing file.
    #[error("unknown scenario `{name}`: not a built-in ({available}) and no such file")]
    Unknown {
        /// What was asked for.
        name: String,
        /// The built-in names, comma-separated.
        available: String,
    },
    /// A file (the scenario, or a positions CSV) could not be read.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax, a type error, an unknown key or a list of the wrong length
    /// (toml's message has the line and column).
    #[error("{origin}: {source}")]
    Parse {
        /// The file or built-in name.
        origin: String,
        /// toml's error.
        #[source]
        source: Box<toml::de::Error>,
    },
    /// A value that parses but is not acceptable.
    #[error("{origin}{}: `{field}` {message}", at(line))]
    Invalid {
        /// The file or built-in name.
        origin: String,
        /// The line where the key is written, when it could be found.
        line: Option<usize>,
        /// The field, as `table.key`.
        field: String,
        /// What is wrong with it.
        message: String,
    },
    /// The `[density]` table does not give a density (the density's own
    /// error names the field or the raster file).
    #[error("{origin}{}: {source}", at(line))]
    Density {
        /// The file or built-in name.
        origin: String,
        /// The line of the field at fault, when it could be found.
        line: Option<usize>,
        /// The field, e.g. `density.components[1].sigma`.
        field: String,
        /// The density's error.
        #[source]
        source: Box<DensityError>,
    },
    /// A positions CSV (`positions = { csv = "..." }`) is malformed.
    #[error("{origin}{}: `robots.positions`: {path}: {source}", at(line))]
    PositionsCsv {
        /// The scenario file or built-in name.
        origin: String,
        /// The line of `positions` in the scenario.
        line: Option<usize>,
        /// The CSV file.
        path: String,
        /// The CSV reader's error (with the CSV's line).
        #[source]
        source: Box<SitesCsvError>,
    },
}
