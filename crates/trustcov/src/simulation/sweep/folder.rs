//! The folders a sweep writes, under the same rules as `trustcov run`'s
//! output folders ([`crate::simulation::output`]):
//!
//! - **Where.** Never `/`, `.`, `..`, the current folder or its ancestors, a
//!   mount point or a symbolic link.
//! - **Whose.** A sweep folder holds the ownership marker with kind
//!   [`KIND`] and the spec's hash; it is resumed only by the same spec. A
//!   folder of another spec or another kind, or a non-empty folder trustcov
//!   did not write, is refused. A sweep writes its folder in place (it is
//!   resumable), so files the user added there are kept, never deleted.
//! - **One writer.** The folder's lock (`.NAME.lock` beside it) is held while
//!   the sweep runs: a second sweep on the same folder is refused at once.
//! - **Whole files.** Run files and `plan.json` are written to a temporary
//!   file and renamed; `results.csv`, `report.html` and the figures are
//!   written into a hidden staging folder and moved in together.
//!   Temporaries left by a process that was killed are removed on resume.
//!
//! `sweep merge --out DIR` writes a new folder of kind [`MERGE_KIND`]
//! through [`PendingFolder`], exactly as `run` does.

use super::execute::PlanFile;
use super::spec::LoadedSpec;
use super::SweepError;
use crate::io::{cleanup, write_atomically};
use crate::simulation::output::{
    check_location, folder_owner, lock_destination, remove_stale_temporaries, DestinationLock,
    Marker, OutputError, MARKER, MERGE_FOLDER_FILES,
};
use std::path::{Path, PathBuf};

/// The marker kind of a sweep folder (run files, plan, results).
pub const KIND: &str = "sweep";

/// The marker kind of a folder written by `sweep merge`.
pub const MERGE_KIND: &str = "sweep-merge";

/// The files a sweep writes at the top of its folder (besides `runs/`).
pub const SWEEP_FILES: [&str; 8] = MERGE_FOLDER_FILES;

/// The staging folder's name stem: `.results.tmp-PID-NANOS`.
const STAGING: &str = "results";

/// The marker of a folder of kind `kind` for the spec with hash `hash`.
pub fn marker(kind: &str, base: &str, hash: &str) -> Marker {
    Marker {
        scenario: base.to_string(),
        source: format!("{kind}:{hash}"),
        kind: kind.to_string(),
    }
}

/// The marker of the folder `sweep merge` writes for the plan `plan`.
pub fn merge_marker(plan: &PlanFile) -> Marker {
    let base = plan
        .spec
        .as_deref()
        .and_then(|s| toml::from_str::<super::SweepSpec>(s).ok())
        .map(|s| s.base)
        .unwrap_or_default();
    marker(MERGE_KIND, &base, &plan.spec_hash)
}

/// Refuses as `sweep merge`'s destination a sweep folder (its run files
/// would be replaced) and a folder that is or contains one of the inputs,
/// whatever `--force` says.
pub fn check_merge_destination(out: &Path, inputs: &[&Path]) -> Result<(), SweepError> {
    // `/`, `.` and `..` are left to the output folder's own refusal.
    if !matches!(
        out.components().next_back(),
        Some(std::path::Component::Normal(_))
    ) {
        return Ok(());
    }
    let Ok(target) = std::fs::canonicalize(out) else {
        return Ok(());
    };
    for d in inputs {
        if std::fs::canonicalize(d).is_ok_and(|c| c.starts_with(&target)) {
            return Err(refused(
                out,
                format!(
                    "is or contains the sweep folder {} that is being merged; give sweep merge a folder of its own with --out",
                    d.display()
                ),
            ));
        }
    }
    if folder_owner(out).is_some_and(|m| m.kind == KIND) {
        return Err(refused(
            out,
            "is a sweep folder (it holds run files); give sweep merge a folder of its own with --out",
        ));
    }
    Ok(())
}

/// A refused destination is the user's to fix (exit 2); a failed write is not.
pub fn output_error(e: OutputError) -> SweepError {
    if e.refused {
        SweepError::Input {
            origin: e.path.display().to_string(),
            line: None,
            message: e.message,
        }
    } else {
        SweepError::Io {
            path: e.path.display().to_string(),
            source: std::io::Error::other(e.message),
        }
    }
}

fn refused(dir: &Path, message: impl Into<String>) -> SweepError {
    SweepError::Input {
        origin: dir.display().to_string(),
        line: None,
        message: message.into(),
    }
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> SweepError + '_ {
    move |source| SweepError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Up to three entry names of a folder, for messages.
fn some_entries(dir: &Path) -> String {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(Result::ok)
                .map(|e| format!("`{}`", e.file_name().to_string_lossy()))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    let more = names.len() > 3;
    names.truncate(3);
    names.join(", ") + if more { ", ..." } else { "" }
}

/// A sweep folder opened for writing: checked, locked, marked as the sweep
/// of one spec, with `runs/` present and stale temporaries removed.
#[derive(Debug)]
pub struct SweepFolder {
    dir: PathBuf,
    _lock: DestinationLock,
}

impl SweepFolder {
    /// Opens (creating it if missing) the sweep folder `dir` for `spec`.
    /// Refusals are [`SweepError::Input`] naming `dir`.
    pub fn open(dir: &Path, spec: &LoadedSpec) -> Result<SweepFolder, SweepError> {
        let lock = lock_destination(dir).map_err(output_error)?;
        check_location(dir).map_err(output_error)?;
        let hash = spec.hash();
        let mine = marker(KIND, &spec.spec.base, &hash);
        match std::fs::read_dir(dir) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                std::fs::create_dir(dir).map_err(io_err(dir))?
            }
            Err(e) => return Err(refused(dir, format!("cannot read it: {e}"))),
            Ok(mut entries) => {
                if entries.next().is_some() {
                    check_owner(dir, &mine, &hash)?;
                }
            }
        }
        let runs = dir.join("runs");
        let has_runs = match std::fs::symlink_metadata(&runs) {
            Ok(m) if m.is_dir() => true,
            // A link would send the run files into a folder trustcov does not own.
            Ok(_) => {
                return Err(refused(
                    &runs,
                    "is not a folder (a symbolic link or a file); the run files go into a folder of their own: move it away",
                ))
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => false,
            Err(e) => return Err(io_err(&runs)(e)),
        };
        // The marker first: a folder is never left with run files and no marker.
        let mut text = serde_json::to_string_pretty(&mine).expect("marker serializes");
        text.push('\n');
        let marker_path = dir.join(MARKER);
        write_atomically(&marker_path, text.as_bytes()).map_err(io_err(&marker_path))?;
        if !has_runs {
            std::fs::create_dir(&runs).map_err(io_err(&runs))?;
        }
        remove_dead_temporaries(dir);
        Ok(SweepFolder {
            dir: dir.to_path_buf(),
            _lock: lock,
        })
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Lets `write` put files into a hidden staging folder inside the sweep
    /// folder, then moves every file it returns into the folder (each a
    /// rename over a missing path or a regular file, all checked before the
    /// first is moved); returns their paths in the folder. On an error
    /// nothing is moved and the staging folder is removed.
    pub fn install<F>(&self, write: F) -> Result<Vec<PathBuf>, SweepError>
    where
        F: FnOnce(&Path) -> Result<Vec<PathBuf>, SweepError>,
    {
        let staging = Staging::create(&self.dir)?;
        let written = write(&staging.0)?;
        let mut moves = Vec::new();
        for w in &written {
            let dest = self.dir.join(w.strip_prefix(&staging.0).unwrap_or(w));
            match std::fs::symlink_metadata(&dest) {
                Ok(m) if !m.is_file() => return Err(refused(
                    &dest,
                    "exists and is not a regular file; move it away to write the sweep's results",
                )),
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(io_err(&dest)(e)),
                _ => {}
            }
            moves.push((w, dest));
        }
        cleanup::critical_section(|| {
            moves
                .iter()
                .try_for_each(|(from, dest)| std::fs::rename(from, dest).map_err(io_err(dest)))
        })?;
        Ok(moves.into_iter().map(|(_, d)| d).collect())
    }
}

/// A hidden staging folder `.results.tmp-PID-NANOS`, removed when dropped.
struct Staging(PathBuf);

impl Staging {
    fn create(dir: &Path) -> Result<Staging, SweepError> {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0);
        let path = dir.join(format!(".{STAGING}.tmp-{}-{nanos}", std::process::id()));
        std::fs::create_dir(&path).map_err(io_err(&path))?;
        cleanup::register(&path);
        Ok(Staging(path))
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
        cleanup::unregister(&self.0);
    }
}

/// Whether a non-empty folder without a marker is a sweep folder of an
/// older trustcov for the spec `hash`: its `plan.json` names that spec and
/// it holds nothing but a sweep's files.
fn is_older_sweep_folder(dir: &Path, hash: &str) -> Result<bool, SweepError> {
    let Ok(Some(text)) = super::execute::read_sweep_file(&dir.join("plan.json")) else {
        return Ok(false);
    };
    let Ok(plan) = serde_json::from_str::<PlanFile>(&text) else {
        return Ok(false);
    };
    if plan.spec_hash != hash {
        return Err(another_spec(dir, &plan.spec_hash, hash));
    }
    let all_ours = std::fs::read_dir(dir)
        .map_err(io_err(dir))?
        .filter_map(Result::ok)
        .all(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            name == "runs" || SWEEP_FILES.contains(&name.as_str())
        });
    Ok(all_ours)
}

fn another_spec(dir: &Path, theirs: &str, ours: &str) -> SweepError {
    refused(
        dir,
        format!(
            "holds another sweep (spec hash {theirs}; this spec's is {ours}); a sweep folder holds the runs of one spec: choose another folder with --out"
        ),
    )
}

/// Checks that the non-empty folder `dir` may be resumed by the sweep of
/// `mine`: its own earlier folder (by marker, or an older sweep folder).
fn check_owner(dir: &Path, mine: &Marker, hash: &str) -> Result<(), SweepError> {
    match folder_owner(dir) {
        Some(m) if m.kind == KIND => {
            if m.source == mine.source {
                Ok(())
            } else {
                let theirs = m.source.strip_prefix("sweep:").unwrap_or(&m.source);
                Err(another_spec(dir, theirs, hash))
            }
        }
        Some(m) => Err(refused(
            dir,
            format!(
                "holds the output of `trustcov {}` (scenario `{}`), not a sweep; choose another folder with --out",
                m.kind.replace('-', " "),
                m.scenario
            ),
        )),
        None if is_older_sweep_folder(dir, hash)? => Ok(()),
        None => Err(refused(
            dir,
            format!(
                "is not empty and was not written by trustcov sweep (it holds {}); trustcov will not write into it: choose another folder with --out",
                some_entries(dir)
            ),
        )),
    }
}

/// The process id of a temporary file `.NAME.tmp-PID` (as
/// [`crate::io::AtomicFile`] names them) and its `NAME`.
fn temporary_of(entry: &str) -> Option<(&str, u32)> {
    let (name, pid) = entry.strip_prefix('.')?.rsplit_once(".tmp-")?;
    if pid.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some((name, pid.parse().ok()?))
}

/// Whether process `pid` has ended but not been reaped by its parent (a
/// zombie, read from `/proc` on Linux): it writes nothing more, although a
/// signal 0 still reaches it.
fn is_zombie(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .ok()
        .and_then(|s| {
            s.rsplit_once(')')
                .map(|(_, rest)| rest.trim_start().starts_with('Z'))
        })
        .unwrap_or(false)
}

/// Whether `name` is a run file's name (`NNNNNN.json`).
fn is_run_file_name(name: &str) -> bool {
    name.strip_suffix(".json")
        .is_some_and(|d| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit()))
}

/// Removes, in `dir` and `dir/runs`, the temporary files of the sweep's own
/// files (`runs/.NNNNNN.json.tmp-PID`, `.plan.json.tmp-PID`, ...) and the
/// staging folders whose process is no longer running; returns how many
/// were removed. Those of a running process, and every other file, are
/// left alone.
pub fn remove_dead_temporaries(dir: &Path) -> usize {
    let dead =
        |pid: u32| pid != std::process::id() && (!cleanup::process_alive(pid) || is_zombie(pid));
    let mut removed = remove_stale_temporaries(dir, STAGING);
    for (folder, ours) in [
        (
            dir.to_path_buf(),
            &(|n: &str| SWEEP_FILES.contains(&n)) as &dyn Fn(&str) -> bool,
        ),
        (dir.join("runs"), &is_run_file_name),
    ] {
        let Ok(entries) = std::fs::read_dir(&folder) else {
            continue;
        };
        for e in entries.filter_map(Result::ok) {
            let entry = e.file_name().to_string_lossy().into_owned();
            let Some((name, pid)) = temporary_of(&entry) else {
                continue;
            };
            if ours(name)
                && dead(pid)
                && e.file_type().is_ok_and(|t| t.is_file())
                && std::fs::remove_file(e.path()).is_ok()
            {
                removed += 1;
            }
        }
    }
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_parse_with_their_process_id() {
        assert_eq!(
            temporary_of(".000012.json.tmp-4321"),
            Some(("000012.json", 4321))
        );
        assert_eq!(temporary_of(".plan.json.tmp-7"), Some(("plan.json", 7)));
        assert_eq!(temporary_of(".000012.json.tmp-"), None);
        assert_eq!(temporary_of("000012.json.tmp-1"), None);
        assert_eq!(temporary_of(".x.tmp-1a"), None);
        assert!(is_run_file_name("000012.json"));
        assert!(!is_run_file_name("notes.json") && !is_run_file_name(".json"));
    }

    #[test]
    fn only_the_sweeps_temporaries_of_dead_processes_are_removed() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::create_dir(d.join("runs")).unwrap();
        let mut child = std::process::Command::new("true").spawn().unwrap();
        child.wait().unwrap();
        let (dead, live) = (child.id(), std::process::id());
        let removed = [
            format!("runs/.000003.json.tmp-{dead}"),
            format!(".plan.json.tmp-{dead}"),
            format!(".report.html.tmp-{dead}"),
        ];
        let kept = [
            format!("runs/.000004.json.tmp-{live}"),
            format!(".notes.txt.tmp-{dead}"),
            format!("runs/.notes.json.tmp-{dead}"),
            "runs/000005.json".to_string(),
        ];
        for f in removed.iter().chain(&kept) {
            std::fs::write(d.join(f), "x").unwrap();
        }
        let staging = d.join(format!(".results.tmp-{dead}-123"));
        std::fs::create_dir(&staging).unwrap();
        std::fs::write(staging.join("results.csv"), "x").unwrap();
        assert_eq!(remove_dead_temporaries(d), removed.len() + 1);
        assert!(removed.iter().all(|f| !d.join(f).exists()) && !staging.exists());
        assert!(kept.iter().all(|f| d.join(f).exists()));
    }

    #[test]
    fn the_temporaries_of_an_ended_but_unreaped_process_are_removed() {
        if !Path::new("/proc/self/stat").exists() {
            return;
        }
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("runs")).unwrap();
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let pid = child.id();
        let start = std::time::Instant::now();
        while !is_zombie(pid) && start.elapsed().as_secs() < 20 {
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        assert!(is_zombie(pid) && cleanup::process_alive(pid));
        let tmp = dir.path().join(format!("runs/.000001.json.tmp-{pid}"));
        std::fs::write(&tmp, "x").unwrap();
        assert_eq!(remove_dead_temporaries(dir.path()), 1);
        assert!(!tmp.exists());
        child.wait().unwrap();
        assert!(!is_zombie(std::process::id()));
    }
}
