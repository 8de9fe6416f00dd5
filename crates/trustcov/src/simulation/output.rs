//! Writing output folders safely.
//!
//! - **Nothing foreign is deleted.** A destination is replaced only when it is
//!   missing, empty, or a trustcov output folder (it holds the marker file
//!   [`MARKER`], or `summary.json` / `compare.json` from older versions) of
//!   the same scenario; anything else is refused unless forced. The current
//!   folder, its ancestors and mount points are never replaced.
//! - **One writer per folder.** A lock file `.NAME.lock` next to the
//!   destination (an advisory `flock` on Unix, released by the system if the
//!   process dies) makes a second run on the same folder fail at once.
//! - **All or nothing.** Everything is written into a hidden temporary folder
//!   `.NAME.tmp-PID-NANOS` next to the destination, which is renamed into
//!   place only when every file was written; the temporary folder is
//!   registered with [`crate::io::cleanup`] so that a signal removes it, and
//!   temporary folders of processes that are no longer running are removed by
//!   the next run.
//! - **Figures added all at once.** [`FolderUpdate`] writes new files for an
//!   existing folder into a mirror of it and moves them in only when all
//!   were written.
//! - **Streamed records.** [`RunFilesWriter`] writes the CSV rows as the run
//!   makes them and records each file's length and hash in `summary.json`.
//! - **Bounded summary.** Past [`SUMMARY_MAX_ROBOTS`] robots the per-robot
//!   arrays leave `summary.json`: the final state goes to
//!   [`FINAL_STATE_FILE`], recorded like the other data files.

use super::records::{
    CompareSummary, MetricsRow, Summary, TrajectoryRow, FINAL_STATE_FILE, RUN_DATA_FILES,
    SUMMARY_MAX_ROBOTS,
};
use super::run::{RecordSink, RunOutput};
use crate::io::{cleanup, FileDigest, HashingWriter};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// The marker file written into every folder trustcov writes.
pub const MARKER: &str = ".trustcov-output";

/// A file or folder that could not be written, or a destination refused.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct OutputError {
    /// The file or folder (the one the user named, when refused).
    pub path: PathBuf,
    /// What went wrong.
    pub message: String,
    /// True when the destination was refused before anything was written
    /// (the user's to fix: exit code 2); false for a failure while writing.
    pub refused: bool,
}

impl OutputError {
    /// A failure while writing `path`.
    pub fn new(path: &Path, message: impl std::fmt::Display) -> Self {
        OutputError {
            path: path.to_path_buf(),
            message: message.to_string(),
            refused: false,
        }
    }

    /// A refused destination `path`.
    pub fn refused(path: &Path, message: impl std::fmt::Display) -> Self {
        OutputError {
            refused: true,
            ..OutputError::new(path, message)
        }
    }
}

/// The contents of [`MARKER`]: who wrote a folder.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Marker {
    /// The scenario's name.
    pub scenario: String,
    /// Where the scenario came from: `builtin:NAME` or `file:/absolute/path`.
    #[serde(default)]
    pub source: String,
    /// `run` or `compare`.
    pub kind: String,
}

impl Marker {
    /// Whether a folder written by `self` may be replaced by `other` without
    /// force: the same scenario (by source when both know it, else by name).
    pub fn same_scenario(&self, other: &Marker) -> bool {
        if !self.source.is_empty() && !other.source.is_empty() {
            self.source == other.source
        } else {
            self.scenario == other.scenario
        }
    }

    /// A short description for messages.
    fn describe(&self) -> String {
        if self.source.is_empty() {
            format!("scenario `{}`", self.scenario)
        } else {
            format!("scenario `{}` ({})", self.scenario, self.source)
        }
    }
}

/// Writes `value` as pretty JSON (with a final newline) to `path`.
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), OutputError> {
    let mut text = serde_json::to_string_pretty(value).map_err(|e| OutputError::new(path, e))?;
    text.push('\n');
    std::fs::write(path, text).map_err(|e| OutputError::new(path, e))
}

/// Writes the marker file into `dir`.
pub fn write_marker(dir: &Path, marker: &Marker) -> Result<(), OutputError> {
    write_json(&dir.join(MARKER), marker)
}

type CsvOut = csv::Writer<HashingWriter<BufWriter<File>>>;

fn csv_out(path: &Path) -> Result<CsvOut, OutputError> {
    let file = File::create(path).map_err(|e| OutputError::new(path, e))?;
    Ok(csv::Writer::from_writer(HashingWriter::new(
        BufWriter::new(file),
    )))
}

fn finish_csv(path: &Path, w: CsvOut) -> Result<FileDigest, OutputError> {
    let mut inner = w
        .into_inner()
        .map_err(|e| OutputError::new(path, e.error()))?;
    inner.flush().map_err(|e| OutputError::new(path, e))?;
    Ok(inner.digest())
}

/// Streams a run's `trajectory.csv` and `metrics.csv` into a folder as the
/// rows are made, then writes `summary.json` with the files' digests.
pub struct RunFilesWriter {
    dir: PathBuf,
    trajectory: CsvOut,
    metrics: CsvOut,
}

impl RunFilesWriter {
    /// Creates the two CSV files in the existing folder `dir`.
    pub fn create(dir: &Path) -> Result<RunFilesWriter, OutputError> {
        Ok(RunFilesWriter {
            dir: dir.to_path_buf(),
            trajectory: csv_out(&dir.join(RUN_DATA_FILES[0]))?,
            metrics: csv_out(&dir.join(RUN_DATA_FILES[1]))?,
        })
    }

    /// Finishes the CSV files, records their digests in `summary.files` and
    /// writes `summary.json`. Past [`SUMMARY_MAX_ROBOTS`] robots the final
    /// state is written to [`FINAL_STATE_FILE`] instead of `summary.json`,
    /// and the initial state is left out (see [`SUMMARY_MAX_ROBOTS`]);
    /// `summary` itself keeps every array (only `final_state.robots_file`
    /// is set, naming the file).
    pub fn finish(self, summary: &mut Summary) -> Result<(), OutputError> {
        let t = finish_csv(&self.dir.join(RUN_DATA_FILES[0]), self.trajectory)?;
        let m = finish_csv(&self.dir.join(RUN_DATA_FILES[1]), self.metrics)?;
        summary.files = BTreeMap::from([
            (RUN_DATA_FILES[0].to_string(), t),
            (RUN_DATA_FILES[1].to_string(), m),
        ]);
        let path = self.dir.join("summary.json");
        if summary.n <= SUMMARY_MAX_ROBOTS {
            return write_json(&path, summary);
        }
        let f = write_final_state(&self.dir.join(FINAL_STATE_FILE), summary)?;
        summary.files.insert(FINAL_STATE_FILE.to_string(), f);
        summary.final_state.robots_file = Some(FINAL_STATE_FILE.to_string());
        // Written without the arrays, which are then put back.
        let initial = summary.initial.take_robots();
        let last = summary.final_state.take_robots();
        let written = write_json(&path, summary);
        summary.initial.restore_robots(initial);
        summary.final_state.restore_robots(last);
        written
    }
}

/// Writes every robot's final state (`summary.final_state`) to `path`, a
/// [`FinalStateRow`](super::records::FinalStateRow) per robot in index order.
fn write_final_state(path: &Path, summary: &Summary) -> Result<FileDigest, OutputError> {
    let mut w = csv_out(path)?;
    for i in 0..summary.final_state.p.len() {
        w.serialize(summary.final_state.row(i))
            .map_err(|e| OutputError::new(path, e))?;
    }
    finish_csv(path, w)
}

impl RecordSink for RunFilesWriter {
    fn trajectory(&mut self, row: &TrajectoryRow) -> std::io::Result<()> {
        self.trajectory
            .serialize(row)
            .map_err(std::io::Error::other)
    }
    fn metrics(&mut self, row: &MetricsRow) -> std::io::Result<()> {
        self.metrics.serialize(row).map_err(std::io::Error::other)
    }
}

/// Writes `summary.json`, `trajectory.csv` and `metrics.csv` of a run kept in
/// memory into the existing folder `dir` (with the files' digests).
pub fn write_run_files(dir: &Path, out: &RunOutput) -> Result<(), OutputError> {
    let mut w = RunFilesWriter::create(dir)?;
    let io = |e: std::io::Error| OutputError::new(dir, e);
    for r in &out.trajectory {
        w.trajectory(r).map_err(io)?;
    }
    for r in &out.metrics {
        w.metrics(r).map_err(io)?;
    }
    let mut summary = out.summary.clone();
    w.finish(&mut summary)
}

/// Writes `compare.json` into `dir`, recording the digest of each run's
/// `summary.json` (the runs must be written first).
pub fn write_compare_file(dir: &Path, summary: &CompareSummary) -> Result<(), OutputError> {
    let mut summary = summary.clone();
    summary.files.clear();
    for run in &summary.runs {
        let name = format!("{}/summary.json", run.dir);
        let path = dir.join(&name);
        let d = crate::io::digest_file(&path).map_err(|e| OutputError::new(&path, e))?;
        summary.files.insert(name, d);
    }
    write_json(&dir.join("compare.json"), &summary)
}

/// Who wrote an existing folder, if trustcov did: its marker, or for folders
/// of older versions the scenario name in `summary.json` / `compare.json`.
/// `None`: not a trustcov folder.
pub fn folder_owner(dir: &Path) -> Option<Marker> {
    if let Ok(text) = std::fs::read_to_string(dir.join(MARKER)) {
        if let Ok(m) = serde_json::from_str::<Marker>(&text) {
            return Some(m);
        }
    }
    for (file, kind) in [("summary.json", "run"), ("compare.json", "compare")] {
        if let Ok(text) = std::fs::read_to_string(dir.join(file)) {
            #[derive(Deserialize)]
            struct Named {
                scenario: String,
            }
            if let Ok(n) = serde_json::from_str::<Named>(&text) {
                return Some(Marker {
                    scenario: n.scenario,
                    source: String::new(),
                    kind: kind.into(),
                });
            }
        }
    }
    None
}

/// Up to three entry names of a folder, for messages.
fn some_entries(dir: &Path) -> String {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(Result::ok)
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    let more = names.len() > 3;
    names.truncate(3);
    let mut s = names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ");
    if more {
        s.push_str(", ...");
    }
    s
}

const HOW: &str = "use --force to replace it, or choose another folder with --out";

/// The parent folder and file name of a destination; refuses `.`, `..`, `/`.
fn split_dest(dest: &Path) -> Result<(PathBuf, String), OutputError> {
    let name = match dest.components().next_back() {
        Some(std::path::Component::Normal(n)) => n.to_string_lossy().into_owned(),
        _ => {
            return Err(OutputError::refused(
                dest,
                "is the current folder, a parent of it, or the root: trustcov replaces its output folder whole, so give a subfolder (e.g. --out out/run1)",
            ))
        }
    };
    let parent = match dest.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok((parent, name))
}

/// Checks that an existing `dest` may be replaced by a folder of `owner`.
fn check_replaceable(dest: &Path, owner: &Marker, force: bool) -> Result<(), OutputError> {
    let meta = match std::fs::symlink_metadata(dest) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(OutputError::refused(dest, e)),
    };
    if meta.file_type().is_symlink() {
        return Err(OutputError::refused(
            dest,
            "is a symbolic link; give the folder it points to, or another folder",
        ));
    }
    if !meta.is_dir() {
        return Err(OutputError::refused(
            dest,
            "exists and is not a folder; choose another folder with --out",
        ));
    }
    let canonical = std::fs::canonicalize(dest).map_err(|e| OutputError::refused(dest, e))?;
    if let Ok(cwd) = std::env::current_dir().and_then(std::fs::canonicalize) {
        if cwd.starts_with(&canonical) {
            return Err(OutputError::refused(
                dest,
                "is the current folder or contains it: trustcov replaces its output folder whole, so give a subfolder (e.g. --out out/run1)",
            ));
        }
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let parent = canonical.parent().map(std::fs::metadata);
        let is_mount = match parent {
            Some(Ok(p)) => p.dev() != meta.dev() || p.ino() == meta.ino(),
            _ => true,
        };
        if is_mount {
            return Err(OutputError::refused(
                dest,
                "is a mount point (or the root) and cannot be replaced; give a folder inside it",
            ));
        }
    }
    let empty = std::fs::read_dir(dest)
        .map_err(|e| OutputError::refused(dest, e))?
        .next()
        .is_none();
    if empty || force {
        return Ok(());
    }
    match folder_owner(dest) {
        Some(previous) if previous.same_scenario(owner) => Ok(()),
        Some(previous) => Err(OutputError::refused(
            dest,
            format!(
                "holds the output of {}, not of {}; {HOW}",
                previous.describe(),
                owner.describe()
            ),
        )),
        None => Err(OutputError::refused(
            dest,
            format!(
                "is not empty and was not written by trustcov (it holds {}); trustcov will not delete it: {HOW}",
                some_entries(dest)
            ),
        )),
    }
}

fn nanos() -> u128 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0)
}

/// A new hidden sibling `.NAME.TAG-PID-NANOS` of `parent/name`.
fn sibling(parent: &Path, name: &str, tag: &str) -> PathBuf {
    parent.join(format!(".{name}.{tag}-{}-{}", std::process::id(), nanos()))
}

/// `(tag, pid)` of a hidden sibling `.NAME.TAG-PID-NANOS`, for `name`.
fn parse_sibling(entry: &str, name: &str) -> Option<(String, u32)> {
    let rest = entry
        .strip_prefix('.')?
        .strip_prefix(name)?
        .strip_prefix('.')?;
    let (rest, nanos) = rest.rsplit_once('-')?;
    let (tag, pid) = rest.rsplit_once('-')?;
    if nanos.is_empty() || !nanos.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    Some((tag.to_string(), pid.parse().ok()?))
}

/// Removes the temporary folders `.NAME.tmp-PID-NANOS` (and `.NAME.old-...`
/// when `NAME` itself exists) left in `parent` by processes that are no
/// longer running; returns how many were removed.
pub fn remove_stale_temporaries(parent: &Path, name: &str) -> usize {
    let Ok(entries) = std::fs::read_dir(parent) else {
        return 0;
    };
    let dest_exists = parent.join(name).exists();
    let mut removed = 0;
    for e in entries.filter_map(Result::ok) {
        let entry = e.file_name().to_string_lossy().into_owned();
        let Some((tag, pid)) = parse_sibling(&entry, name) else {
            continue;
        };
        let stale_tag = tag == "tmp" || (tag == "old" && dest_exists);
        if stale_tag
            && pid != std::process::id()
            && !cleanup::process_alive(pid)
            && e.file_type().is_ok_and(|t| t.is_dir())
            && std::fs::remove_dir_all(e.path()).is_ok()
        {
            removed += 1;
        }
    }
    removed
}

/// The exclusive lock of a destination: `.NAME.lock` next to it, holding the
/// owner's process id.
#[derive(Debug)]
struct FolderLock {
    path: PathBuf,
    _file: File,
}

impl FolderLock {
    fn acquire(parent: &Path, name: &str, dest: &Path) -> Result<FolderLock, OutputError> {
        let path = parent.join(format!(".{name}.lock"));
        let busy = |path: &Path| {
            let holder = std::fs::read_to_string(path).unwrap_or_default();
            let who = match holder.trim().parse::<u32>() {
                Ok(pid) => format!("another trustcov (process {pid})"),
                Err(_) => "another trustcov".to_string(),
            };
            OutputError::refused(
                dest,
                format!(
                    "{who} is writing this folder right now; wait for it to finish, or choose another folder with --out (lock file {})",
                    path.display()
                ),
            )
        };
        for _ in 0..8 {
            match Self::try_lock(&path) {
                Ok(Some(lock)) => return Ok(lock),
                Ok(None) => return Err(busy(&path)),
                Err(LockRetry::Again) => continue,
                Err(LockRetry::Failed(e)) => {
                    return Err(OutputError::refused(
                        dest,
                        format!("cannot write here: {e}"),
                    ))
                }
            }
        }
        Err(busy(&path))
    }

    #[cfg(unix)]
    fn try_lock(path: &Path) -> Result<Option<FolderLock>, LockRetry> {
        use std::os::unix::fs::MetadataExt;
        use std::os::unix::io::AsRawFd;
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(LockRetry::Failed)?;
        // SAFETY: flock on a file descriptor we own.
        let r = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
        if r != 0 {
            let e = std::io::Error::last_os_error();
            return if e.raw_os_error() == Some(libc::EWOULDBLOCK) {
                Ok(None)
            } else {
                Err(LockRetry::Failed(e))
            };
        }
        // The holder before us may have removed the file after we opened it:
        // then we hold a lock on a file nobody else will see; try again.
        let ours = file.metadata().map_err(LockRetry::Failed)?;
        match std::fs::metadata(path) {
            Ok(m) if m.ino() == ours.ino() && m.dev() == ours.dev() => {}
            _ => return Err(LockRetry::Again),
        }
        file.set_len(0).map_err(LockRetry::Failed)?;
        writeln!(file, "{}", std::process::id()).map_err(LockRetry::Failed)?;
        cleanup::register(path);
        Ok(Some(FolderLock {
            path: path.to_path_buf(),
            _file: file,
        }))
    }

    #[cfg(not(unix))]
    fn try_lock(path: &Path) -> Result<Option<FolderLock>, LockRetry> {
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(path)
        {
            Ok(mut file) => {
                writeln!(file, "{}", std::process::id()).map_err(LockRetry::Failed)?;
                cleanup::register(path);
                Ok(Some(FolderLock {
                    path: path.to_path_buf(),
                    _file: file,
                }))
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Ok(None),
            Err(e) => Err(LockRetry::Failed(e)),
        }
    }
}

enum LockRetry {
    Again,
    Failed(std::io::Error),
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        // Remove the file while still holding the lock (closed right after).
        let _ = std::fs::remove_file(&self.path);
        cleanup::unregister(&self.path);
    }
}

/// An output folder being written: the destination is checked and locked,
/// and a temporary folder beside it receives the files. [`commit`] moves it
/// into place; dropping it uncommitted removes the temporary folder.
///
/// [`commit`]: PendingFolder::commit
#[derive(Debug)]
pub struct PendingFolder {
    dest: PathBuf,
    tmp: PathBuf,
    owner: Marker,
    force: bool,
    parent: PathBuf,
    name: String,
    committed: bool,
    _lock: FolderLock,
}

impl PendingFolder {
    /// Checks that `dest` may be written by `owner` (see the module
    /// documentation; `force` replaces a foreign or other scenario's folder),
    /// takes its lock, removes stale temporary folders of dead processes and
    /// creates the temporary folder. Errors are [`OutputError::refused`] and
    /// name `dest`.
    pub fn begin(dest: &Path, owner: &Marker, force: bool) -> Result<PendingFolder, OutputError> {
        let (parent, name) = split_dest(dest)?;
        std::fs::create_dir_all(&parent)
            .map_err(|e| OutputError::refused(dest, format!("cannot create its folder: {e}")))?;
        let lock = FolderLock::acquire(&parent, &name, dest)?;
        check_replaceable(dest, owner, force)?;
        remove_stale_temporaries(&parent, &name);
        let tmp = sibling(&parent, &name, "tmp");
        std::fs::create_dir(&tmp)
            .map_err(|e| OutputError::refused(dest, format!("cannot write here: {e}")))?;
        cleanup::register(&tmp);
        Ok(PendingFolder {
            dest: dest.to_path_buf(),
            tmp,
            owner: owner.clone(),
            force,
            parent,
            name,
            committed: false,
            _lock: lock,
        })
    }

    /// The temporary folder to write into.
    pub fn path(&self) -> &Path {
        &self.tmp
    }

    /// The destination.
    pub fn dest(&self) -> &Path {
        &self.dest
    }

    /// Writes the marker and moves the temporary folder into place, replacing
    /// the destination (checked again: it may have changed meanwhile).
    pub fn commit(mut self) -> Result<(), OutputError> {
        write_marker(&self.tmp, &self.owner)?;
        check_replaceable(&self.dest, &self.owner, self.force)?;
        let old = sibling(&self.parent, &self.name, "old");
        let (tmp, dest) = (&self.tmp, &self.dest);
        let moved_old = cleanup::critical_section(|| -> Result<bool, OutputError> {
            let had_old = dest.exists();
            if had_old {
                std::fs::rename(dest, &old).map_err(|e| OutputError::new(dest, e))?;
            }
            if let Err(e) = std::fs::rename(tmp, dest) {
                if had_old {
                    let _ = std::fs::rename(&old, dest);
                }
                return Err(OutputError::new(dest, e));
            }
            Ok(had_old)
        })?;
        cleanup::unregister(&self.tmp);
        self.committed = true;
        if moved_old {
            cleanup::register(&old);
            let _ = std::fs::remove_dir_all(&old);
            cleanup::unregister(&old);
        }
        Ok(())
    }
}

impl Drop for PendingFolder {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.tmp);
            cleanup::unregister(&self.tmp);
        }
    }
}

/// New files for an existing output folder (figures for `trustcov plot`),
/// all or nothing: the folder is mirrored into a hidden temporary sibling
/// `.NAME.tmp-PID-NANOS` (hard links, or copies where links fail), the files
/// are written there, and [`FolderUpdate::commit`] moves them into the folder
/// only when every one was written. Dropped uncommitted, the sibling is
/// removed and the folder is as it was. The folder's lock is held throughout,
/// so that a run cannot replace it meanwhile.
#[derive(Debug)]
pub struct FolderUpdate {
    dir: PathBuf,
    tmp: PathBuf,
    _lock: FolderLock,
}

/// Mirrors the tree `from` into the new folder `to`: folders are created,
/// everything else is hard-linked (copied where the file system refuses).
fn mirror(from: &Path, to: &Path) -> std::io::Result<()> {
    std::fs::create_dir(to)?;
    for entry in std::fs::read_dir(from)? {
        let entry = entry?;
        let (src, dst) = (entry.path(), to.join(entry.file_name()));
        if entry.file_type()?.is_dir() {
            mirror(&src, &dst)?;
        } else if std::fs::hard_link(&src, &dst).is_err() {
            std::fs::copy(&src, &dst)?;
        }
    }
    Ok(())
}

impl FolderUpdate {
    /// Locks the existing folder `dir`, removes stale temporary siblings of
    /// dead processes and mirrors `dir` into a new one. Errors name `dir`.
    pub fn begin(dir: &Path) -> Result<FolderUpdate, OutputError> {
        let absolute = std::fs::canonicalize(dir).map_err(|e| OutputError::refused(dir, e))?;
        let (parent, name) = split_dest(&absolute)?;
        let lock = FolderLock::acquire(&parent, &name, dir)?;
        remove_stale_temporaries(&parent, &name);
        let tmp = sibling(&parent, &name, "tmp");
        cleanup::register(&tmp);
        let update = FolderUpdate {
            dir: dir.to_path_buf(),
            tmp,
            _lock: lock,
        };
        mirror(&absolute, &update.tmp)
            .map_err(|e| OutputError::new(dir, format!("cannot write beside it: {e}")))?;
        Ok(update)
    }

    /// The working copy to write into.
    pub fn path(&self) -> &Path {
        &self.tmp
    }

    /// `path` (inside the working copy) as the user's folder names it.
    pub fn in_folder(&self, path: &Path) -> PathBuf {
        path.strip_prefix(&self.tmp)
            .map_or_else(|_| path.to_path_buf(), |rel| self.dir.join(rel))
    }

    /// Moves `written` (files inside the working copy) into the folder, each
    /// by a rename over a missing path or a regular file (all are checked
    /// before the first is moved); returns their paths in the folder.
    pub fn commit(self, written: &[PathBuf]) -> Result<Vec<PathBuf>, OutputError> {
        let moves: Vec<(&PathBuf, PathBuf)> =
            written.iter().map(|w| (w, self.in_folder(w))).collect();
        for (_, dest) in &moves {
            match std::fs::symlink_metadata(dest) {
                Ok(m) if !m.is_file() => {
                    return Err(OutputError::new(dest, "exists and is not a regular file"))
                }
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(OutputError::new(dest, e))
                }
                _ => {}
            }
        }
        cleanup::critical_section(|| {
            moves.iter().try_for_each(|(from, dest)| {
                std::fs::rename(from, dest).map_err(|e| OutputError::new(dest, e))
            })
        })?;
        Ok(moves.into_iter().map(|(_, dest)| dest).collect())
    }
}

impl Drop for FolderUpdate {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.tmp);
        cleanup::unregister(&self.tmp);
    }
}

/// The lock of an output folder held on its own, by a command that adds to
/// the folder in place instead of replacing it (a sweep writing its run
/// files): the same `.NAME.lock` that [`PendingFolder`] and [`FolderUpdate`]
/// take, so that no two trustcov processes write one folder at once.
#[derive(Debug)]
pub struct DestinationLock {
    _lock: FolderLock,
}

/// Takes the lock of the destination `dest`, creating its parent folder.
/// Refuses `.`, `..` and `/` (by the last component), and a folder another
/// trustcov process is writing; errors are [`OutputError::refused`].
pub fn lock_destination(dest: &Path) -> Result<DestinationLock, OutputError> {
    let (parent, name) = split_dest(dest)?;
    std::fs::create_dir_all(&parent)
        .map_err(|e| OutputError::refused(dest, format!("cannot create its folder: {e}")))?;
    Ok(DestinationLock {
        _lock: FolderLock::acquire(&parent, &name, dest)?,
    })
}

/// Checks where an output folder is, whatever it holds, for a command that
/// writes into it in place: refuses a symbolic link, something that is not a
/// folder, the current folder or one of its ancestors, and a mount point or
/// the root. A missing `dest` passes. Errors are [`OutputError::refused`].
pub fn check_location(dest: &Path) -> Result<(), OutputError> {
    let meta = match std::fs::symlink_metadata(dest) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(OutputError::refused(dest, e)),
    };
    if meta.file_type().is_symlink() {
        return Err(OutputError::refused(
            dest,
            "is a symbolic link; give the folder it points to, or another folder",
        ));
    }
    if !meta.is_dir() {
        return Err(OutputError::refused(
            dest,
            "exists and is not a folder; choose another folder with --out",
        ));
    }
    let canonical = std::fs::canonicalize(dest).map_err(|e| OutputError::refused(dest, e))?;
    if let Ok(cwd) = std::env::current_dir().and_then(std::fs::canonicalize) {
        if cwd.starts_with(&canonical) {
            return Err(OutputError::refused(
                dest,
                "is the current folder or contains it; give a subfolder of its own (e.g. --out out/NAME)",
            ));
        }
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let is_mount = match canonical.parent().map(std::fs::metadata) {
            Some(Ok(p)) => p.dev() != meta.dev() || p.ino() == meta.ino(),
            _ => true,
        };
        if is_mount {
            return Err(OutputError::refused(
                dest,
                "is a mount point (or the root); give a folder inside it",
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn owner(name: &str) -> Marker {
        Marker {
            scenario: name.into(),
            source: format!("builtin:{name}"),
            kind: "run".into(),
        }
    }

    #[test]
    fn sibling_names_parse_with_their_process_id() {
        assert_eq!(
            parse_sibling(".a.b.tmp-123-456", "a.b"),
            Some(("tmp".into(), 123))
        );
        assert_eq!(parse_sibling(".a.tmp-x-456", "a"), None);
        assert_eq!(parse_sibling(".other.tmp-1-2", "a"), None);
        assert_eq!(parse_sibling(".a.lock", "a"), None);
    }

    #[test]
    fn a_pending_folder_is_committed_or_leaves_nothing() {
        let root = tempfile::tempdir().unwrap();
        let dest = root.path().join("d");
        {
            let p = PendingFolder::begin(&dest, &owner("x"), false).unwrap();
            std::fs::write(p.path().join("f"), "1").unwrap();
            // A second writer is refused while the first holds the lock.
            let e = PendingFolder::begin(&dest, &owner("x"), false).unwrap_err();
            assert!(e.refused && e.message.contains("right now"), "{e}");
        }
        assert_eq!(std::fs::read_dir(root.path()).unwrap().count(), 0);
        let p = PendingFolder::begin(&dest, &owner("x"), false).unwrap();
        std::fs::write(p.path().join("f"), "2").unwrap();
        p.commit().unwrap();
        assert_eq!(std::fs::read_to_string(dest.join("f")).unwrap(), "2");
        assert_eq!(folder_owner(&dest), Some(owner("x")));
        // Only the destination is left: no lock, no temporary folder.
        assert_eq!(std::fs::read_dir(root.path()).unwrap().count(), 1);
        // Another scenario's folder is refused without force.
        let e = PendingFolder::begin(&dest, &owner("y"), false).unwrap_err();
        assert!(e.refused && e.message.contains("--force"), "{e}");
        PendingFolder::begin(&dest, &owner("y"), true)
            .unwrap()
            .commit()
            .unwrap();
        assert_eq!(folder_owner(&dest), Some(owner("y")));
    }

    #[test]
    fn a_folder_update_moves_all_files_in_or_none() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("d");
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("data"), "old").unwrap();
        {
            let u = FolderUpdate::begin(&dir).unwrap();
            // The mirror holds the folder's files; writing it leaves them alone.
            assert_eq!(
                std::fs::read_to_string(u.path().join("data")).unwrap(),
                "old"
            );
            crate::io::write_atomically(&u.path().join("fig"), b"new").unwrap();
        }
        assert_eq!(std::fs::read_dir(root.path()).unwrap().count(), 1);
        assert!(!dir.join("fig").exists());
        let u = FolderUpdate::begin(&dir).unwrap();
        let written = vec![u.path().join("fig"), u.path().join("sub/fig")];
        for w in &written {
            crate::io::write_atomically(w, b"new").unwrap();
        }
        let moved = u.commit(&written).unwrap();
        assert_eq!(moved, vec![dir.join("fig"), dir.join("sub/fig")]);
        assert_eq!(std::fs::read_to_string(dir.join("sub/fig")).unwrap(), "new");
        assert_eq!(std::fs::read_to_string(dir.join("data")).unwrap(), "old");
        assert_eq!(std::fs::read_dir(root.path()).unwrap().count(), 1);
    }
}
