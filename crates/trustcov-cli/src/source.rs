//! Where a scenario comes from: a built-in name, a TOML file, or the name of
//! an example file under `scenarios/` (in the current folder or in the
//! trustcov repository this binary was built from); its default output
//! folder and its identity in the output marker.

use crate::error::CliError;
use std::path::{Path, PathBuf};
use trustcov::simulation::output::Marker;
use trustcov::simulation::Scenario;

/// A scenario and where it was found.
pub struct Source {
    /// The scenario as loaded (no overrides yet).
    pub scenario: Scenario,
    /// Its origin.
    pub origin: Origin,
}

/// Where a scenario was found.
pub enum Origin {
    /// A built-in, by name.
    Builtin(String),
    /// A TOML file.
    File(PathBuf),
}

pub use trustcov::simulation::scenario::examples::examples;

fn input(e: impl std::fmt::Display) -> CliError {
    CliError::Input(e.to_string())
}

/// Finds and loads `arg`: a built-in name, an existing file, or the name of
/// an example file.
pub fn load(arg: &str) -> Result<Source, CliError> {
    if Scenario::builtin_toml(arg).is_some() {
        return Ok(Source {
            scenario: Scenario::builtin(arg).map_err(input)?,
            origin: Origin::Builtin(arg.to_string()),
        });
    }
    let path = Path::new(arg);
    let plain_name = trustcov::simulation::scenario::examples::is_plain_name(arg);
    let file = if path.exists() {
        Some(path.to_path_buf())
    } else if plain_name {
        examples()
            .into_iter()
            .find(|(n, _)| n == arg)
            .map(|(_, p)| p)
    } else {
        None
    };
    match file {
        Some(f) => {
            let text = f.to_string_lossy().into_owned();
            Ok(Source {
                scenario: Scenario::load(&text).map_err(input)?,
                origin: Origin::File(f),
            })
        }
        None => {
            // Let the library word the error, and name the examples too.
            let e = Scenario::load(arg)
                .err()
                .map_or_else(|| format!("unknown scenario `{arg}`"), |e| e.to_string());
            let names: Vec<String> = examples().into_iter().map(|(n, _)| n).collect();
            if plain_name && !names.is_empty() {
                Err(CliError::Input(format!(
                    "{e}; example files: {}",
                    names.join(", ")
                )))
            } else {
                Err(CliError::Input(e))
            }
        }
    }
}

impl Source {
    /// The default output folder: `out/NAME` for a built-in, `out/STEM` for a
    /// file (its name without `.toml`), with `suffix` appended.
    pub fn default_out_dir(&self, suffix: &str) -> PathBuf {
        let base = match &self.origin {
            Origin::Builtin(n) => n.clone(),
            Origin::File(p) => p
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".into()),
        };
        PathBuf::from("out").join(format!("{base}{suffix}"))
    }

    /// The marker of folders written from this scenario.
    pub fn marker(&self, kind: &str) -> Marker {
        let source = match &self.origin {
            Origin::Builtin(n) => format!("builtin:{n}"),
            Origin::File(p) => format!(
                "file:{}",
                std::fs::canonicalize(p)
                    .unwrap_or_else(|_| p.clone())
                    .display()
            ),
        };
        Marker {
            scenario: self.scenario.name.clone(),
            source,
            kind: kind.into(),
        }
    }
}
