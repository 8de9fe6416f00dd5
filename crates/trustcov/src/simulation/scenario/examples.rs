//! The example scenario files that the command line and the Python package
//! accept by name (`run swarm-1000`): the `*.toml` files of `./scenarios` and
//! of the trustcov repository's `scenarios/` (recorded at build time).

use std::path::{Path, PathBuf};

/// The folders searched for example scenarios by name: `./scenarios`, then
/// the repository's `scenarios/`, without duplicates.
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

/// The example files (`*.toml`) of [`example_dirs`] by name, sorted; a name
/// found in several folders is the first folder's.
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

/// True for a name with no folder and no extension: a built-in's or an
/// example's, never a file's path.
pub fn is_plain_name(name: &str) -> bool {
    let path = Path::new(name);
    !name.is_empty()
        && path.components().count() == 1
        && !name.contains(std::path::MAIN_SEPARATOR)
        && path.extension().is_none()
}
