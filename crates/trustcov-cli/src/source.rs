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

/// The folders searched for example scenarios by name: `./scenarios` and the
/// repository's `scenarios/` (recorded at build time), without duplicates.
pub fn example_dirs() -> Vec<PathBuf> {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut dirs: Vec<PathBuf> = Vec::new();
    for d in [PathBuf::from("scenarios"), repo] {
        if let Ok(c) = std::fs::canonicalize(&d) {
            if c.is_dir() && !dirs.contains(&c) {
                dirs.push(c);
            }
        }
    }
    dirs
}

/// The example files (`*.toml`) of [`example_dirs`], sorted by name; a name
/// found in several folders is listed once (the first folder wins).
pub fn examples() -> Vec<(String, PathBuf)> {
    let mut out: Vec<(String, PathBuf)> = Vec::new();
    for dir in example_dirs() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        let mut files: Vec<PathBuf> = entries
            .filter_map(Result::ok)
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "toml") && p.is_file())
            .collect();
        files.sort();
        for f in files {
            let stem = f
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            if !out.iter().any(|(n, _)| *n == stem) {
                out.push((stem, f));
            }
        }
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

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
    let plain_name = !arg.is_empty()
        && path.components().count() == 1
        && !arg.contains(std::path::MAIN_SEPARATOR)
        && path.extension().is_none();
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
