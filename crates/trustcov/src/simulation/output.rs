//! Writing output folders safely.
//!
//! - **Nothing foreign is deleted.** A destination is written only when it is
//!   missing, empty, or a trustcov output folder (it holds the marker file
//!   [`MARKER`], or `summary.json` / `compare.json` from older versions) of
//!   the same scenario and kind that holds nothing but trustcov's own files:
//!   the names in [`RUN_FOLDER_FILES`], [`COMPARE_FOLDER_FILES`] and
//!   [`MERGE_FOLDER_FILES`], and a comparison's run folders named after
//!   their laws. Any other entry, hidden or not, file or folder, is foreign:
//!   the destination is then refused, naming some of them. With `force`,
//!   trustcov's own files are replaced and every foreign entry is kept where
//!   it is; another scenario's folder of the same kind is taken over the
//!   same way. A folder of another kind (a run into a comparison, either
//!   into a sweep), a folder inside a comparison, and a foreign entry where
//!   trustcov must write one of its own names are refused even with `force`.
//!   The current folder, its ancestors, mount points, symbolic links and
//!   paths through a file are never written.
//! - **One writer per folder.** A lock file `.NAME.lock` next to the
//!   destination (an advisory `flock` on Unix, released by the system if the
//!   process dies) makes a second run on the same folder fail at once.
//! - **All or nothing.** Everything is written into a hidden temporary folder
//!   `.NAME.tmp-PID-NANOS` next to the destination, which is renamed into
//!   place only when every file was written; the temporary folder is
//!   registered with [`crate::io::cleanup`] so that a signal removes it, and
//!   temporary folders of processes that are no longer running are removed by
//!   the next run. When foreign entries are kept (`force`), the folder cannot
//!   be swapped whole: trustcov's old files are moved out and the new ones in,
//!   name by name, and the foreign entries are never moved, so that no crash
//!   at any point can lose them (moving them into the temporary folder would
//!   put them where a cleanup deletes whole folders). The exchange runs under
//!   [`cleanup::critical_section`], so a signal waits for it; only a SIGKILL
//!   or a power cut in those few renames could leave a mix of old and new
//!   trustcov files, which `plot`'s digest check then refuses.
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

/// Every file name trustcov writes into a run folder: the marker, the records
/// and the figures and report `trustcov plot` draws. Anything else in a run
/// folder was not written by trustcov.
pub const RUN_FOLDER_FILES: [&str; 15] = [
    MARKER,
    "summary.json",
    "trajectory.csv",
    "metrics.csv",
    "final_state.csv",
    "report.html",
    "animation.gif",
    "configuration.svg",
    "configuration.png",
    "cost.svg",
    "cost.png",
    "weights.svg",
    "weights.png",
    "w_minus_h.svg",
    "w_minus_h.png",
];

/// Every file name trustcov writes at the top of a compare folder (beside
/// one run folder per law, named after the law).
pub const COMPARE_FOLDER_FILES: [&str; 7] = [
    MARKER,
    "compare.json",
    "report.html",
    "compare_configuration.svg",
    "compare_configuration.png",
    "compare_cost.svg",
    "compare_cost.png",
];

/// Every name `trustcov sweep merge` writes into its folder (marker kind
/// `sweep-merge`): the plan, the merged table, its figures and report; a
/// sweep folder holds the same names besides `runs/`.
pub const MERGE_FOLDER_FILES: [&str; 8] = [
    MARKER,
    "plan.json",
    "results.csv",
    "report.html",
    "sweep_sensing_cost.svg",
    "sweep_sensing_cost.png",
    "sweep_spread.svg",
    "sweep_spread.png",
];

/// The kinds of output folder whose contents trustcov knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Layout {
    /// A run folder.
    Run,
    /// A compare folder.
    Compare,
    /// A folder of `sweep merge`.
    Merge,
    /// A folder trustcov did not write, or of a kind whose files this module
    /// does not know: nothing in it is trustcov's.
    Foreign,
}

impl Layout {
    fn of(owner: Option<&Marker>) -> Layout {
        match owner.map(|m| m.kind.as_str()) {
            Some("run") => Layout::Run,
            Some("compare") => Layout::Compare,
            Some("sweep-merge") => Layout::Merge,
            _ => Layout::Foreign,
        }
    }
}

/// What an entry of a folder of some [`Layout`] is, by its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    /// A file trustcov writes there.
    File,
    /// A folder trustcov writes there, laid out as given.
    Folder(Layout),
    /// Not a name trustcov writes there.
    Foreign,
}

fn role_of_name(layout: Layout, name: &std::ffi::OsStr) -> Role {
    let Some(name) = name.to_str() else {
        return Role::Foreign;
    };
    let (files, laws): (&[&str], bool) = match layout {
        Layout::Run => (&RUN_FOLDER_FILES, false),
        Layout::Compare => (&COMPARE_FOLDER_FILES, true),
        Layout::Merge => (&MERGE_FOLDER_FILES, false),
        Layout::Foreign => return Role::Foreign,
    };
    if files.contains(&name) {
        Role::File
    } else if laws && crate::model::TrustLaw::ALL.iter().any(|l| l.name() == name) {
        Role::Folder(Layout::Run)
    } else {
        Role::Foreign
    }
}

/// The role of an existing entry: its name's, if it is of the right type
/// (a regular file where trustcov writes files, a real folder for folders).
fn role_of_entry(layout: Layout, name: &std::ffi::OsStr, t: std::fs::FileType) -> Role {
    match role_of_name(layout, name) {
        Role::File if t.is_file() => Role::File,
        Role::Folder(inner) if t.is_dir() => Role::Folder(inner),
        _ => Role::Foreign,
    }
}

/// The entries of `dir` (laid out as `layout`) that trustcov did not write,
/// as paths relative to `dir` under `prefix`, in name order; a foreign
/// folder is one entry (its contents are not listed).
fn foreign_entries(dir: &Path, layout: Layout, prefix: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut entries: Vec<_> = std::fs::read_dir(dir)?.collect::<Result<_, _>>()?;
    entries.sort_by_key(|e| e.file_name());
    let mut out = Vec::new();
    for e in entries {
        let name = e.file_name();
        match role_of_entry(layout, &name, e.file_type()?) {
            Role::File => {}
            Role::Folder(inner) => {
                out.extend(foreign_entries(&e.path(), inner, &prefix.join(&name))?);
            }
            Role::Foreign => out.push(prefix.join(&name)),
        }
    }
    Ok(out)
}

/// Whether an output laid out as `layout` may write the path `rel` (a file
/// or a folder of its own there).
fn may_write(layout: Layout, rel: &Path) -> bool {
    let mut layout = layout;
    let mut parts = rel.iter().peekable();
    while let Some(part) = parts.next() {
        match role_of_name(layout, part) {
            Role::Foreign => return false,
            Role::File => return parts.peek().is_none(),
            Role::Folder(inner) => layout = inner,
        }
    }
    true
}

/// Up to four paths, quoted, for messages (`, ...` when there are more).
fn some_paths(paths: &[PathBuf]) -> String {
    let mut s = paths
        .iter()
        .take(4)
        .map(|p| format!("`{}`", p.display()))
        .collect::<Vec<_>>()
        .join(", ");
    if paths.len() > 4 {
        s.push_str(&format!(", ... ({} in all)", paths.len()));
    }
    s
}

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

    /// The kind for messages: `a run`, `a comparison`, `a sweep`.
    fn kind_name(&self) -> String {
        match self.kind.as_str() {
            "run" => "a run".into(),
            "compare" => "a comparison".into(),
            "sweep" => "a sweep".into(),
            other => format!("a `{other}` output"),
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

/// Checks the `files` table of the records of the output folder `dir`
/// before anything reads the files it names: `summary.json` of a run folder
/// must record exactly its data files ([`RUN_DATA_FILES`], and
/// [`FINAL_STATE_FILE`] when the run wrote it), and `compare.json` exactly
/// the `summary.json` of each of its runs, whose folders must be named
/// after their laws. A missing table, or a key naming any other path
/// (`../x`, an absolute path), is refused naming the key, so that the digest
/// check that follows covers every data file and reads nothing else.
pub fn check_recorded_files(dir: &Path) -> Result<(), OutputError> {
    let compare = dir.join("compare.json");
    if !compare.is_file() {
        return check_run_files(dir);
    }
    let record = read_record(&compare)?;
    let runs = record
        .get("runs")
        .and_then(|r| r.as_array())
        .ok_or_else(|| OutputError::refused(&compare, "`runs` is missing or not a list"))?;
    let mut expected = Vec::new();
    for (k, run) in runs.iter().enumerate() {
        let law = run.get("law").and_then(|v| v.as_str()).unwrap_or("");
        let sub = run.get("dir").and_then(|v| v.as_str()).unwrap_or("");
        let known = crate::model::TrustLaw::ALL.iter().any(|l| l.name() == law);
        if !known || sub != law {
            return Err(OutputError::refused(
                &compare,
                format!(
                    "runs[{k}].dir = {sub:?}: each run's folder is named after its law ({}), here {law:?}",
                    crate::model::TrustLaw::ALL.map(|l| l.name()).join(", ")
                ),
            ));
        }
        expected.push(format!("{sub}/summary.json"));
    }
    check_keys(&compare, &record, &expected, &[])?;
    for run in runs {
        let sub = run.get("dir").and_then(|v| v.as_str()).unwrap_or("");
        check_run_files(&dir.join(sub))?;
    }
    Ok(())
}

/// [`check_recorded_files`] for a run folder.
fn check_run_files(dir: &Path) -> Result<(), OutputError> {
    let path = dir.join("summary.json");
    let record = read_record(&path)?;
    check_keys(&path, &record, &RUN_DATA_FILES, &[FINAL_STATE_FILE])
}

/// A JSON record, read with the cap of spec files; a missing or malformed
/// one is left to the reader that follows, which names what is wrong.
fn read_record(path: &Path) -> Result<serde_json::Value, OutputError> {
    let text = crate::io::read_spec_text(path).map_err(|e| OutputError::refused(path, e))?;
    Ok(serde_json::from_str(&text).unwrap_or(serde_json::Value::Null))
}

/// Checks that the `files` table of `record` (read from `path`) has every
/// key of `required`, and no key outside `required` and `optional`.
fn check_keys(
    path: &Path,
    record: &serde_json::Value,
    required: &[impl AsRef<str>],
    optional: &[&str],
) -> Result<(), OutputError> {
    if record.is_null() {
        return Ok(());
    }
    let names = required
        .iter()
        .map(|r| format!("`{}`", r.as_ref()))
        .collect::<Vec<_>>()
        .join(", ");
    let Some(files) = record.get("files").and_then(|f| f.as_object()) else {
        return Err(OutputError::refused(
            path,
            format!(
                "`files` is missing: it records the length and hash of {names}, without which the data files cannot be checked (the record is from an older trustcov, or was edited); run it again"
            ),
        ));
    };
    if let Some(bad) = files.keys().find(|k| {
        !required.iter().any(|r| r.as_ref() == k.as_str()) && !optional.contains(&k.as_str())
    }) {
        return Err(OutputError::refused(
            path,
            format!("files.{bad:?}: not a data file of this folder; `files` names only {names}"),
        ));
    }
    if let Some(missing) = required.iter().find(|r| !files.contains_key(r.as_ref())) {
        return Err(OutputError::refused(
            path,
            format!(
                "files.{:?} is missing; `files` must name {names}",
                missing.as_ref()
            ),
        ));
    }
    Ok(())
}

/// Who wrote an existing folder, if trustcov did: its marker, or for folders
/// of older versions the scenario name in `summary.json` / `compare.json`.
/// `None`: not a trustcov folder.
pub fn folder_owner(dir: &Path) -> Option<Marker> {
    if let Ok(text) = crate::io::read_spec_text(&dir.join(MARKER)) {
        if let Ok(m) = serde_json::from_str::<Marker>(&text) {
            return Some(m);
        }
    }
    for (file, kind) in [("summary.json", "run"), ("compare.json", "compare")] {
        if let Ok(text) = crate::io::read_spec_text(&dir.join(file)) {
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

const HOW: &str = "choose another folder with --out, or give --force to replace trustcov's files in it (files trustcov did not write are kept)";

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

/// Checks that an existing `dest` may receive a folder of `owner`; returns
/// the foreign entries it holds (to keep: only with `force`).
fn check_replaceable(
    dest: &Path,
    owner: &Marker,
    force: bool,
) -> Result<Vec<PathBuf>, OutputError> {
    let meta = match std::fs::symlink_metadata(dest) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(OutputError::refused(dest, unusable(dest, &e))),
    };
    if meta.file_type().is_symlink() {
        let to_folder = std::fs::metadata(dest).is_ok_and(|m| m.is_dir());
        return Err(OutputError::refused(
            dest,
            if to_folder {
                "is a symbolic link; give the folder it points to, or another folder"
            } else {
                "is a symbolic link to a file, or to nothing, not a folder; choose another folder with --out"
            },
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
    if is_mount_point(&canonical, &meta) {
        return Err(OutputError::refused(
            dest,
            "is a mount point (or the root) and cannot be replaced; give a folder inside it",
        ));
    }
    let previous = folder_owner(dest);
    if let Some(previous) = &previous {
        check_same_kind(dest, previous, owner)?;
        if !previous.same_scenario(owner) && !force {
            return Err(OutputError::refused(
                dest,
                format!(
                    "holds the output of {}, not of {}; {HOW}",
                    previous.describe(),
                    owner.describe()
                ),
            ));
        }
    }
    let foreign = foreign_entries(dest, Layout::of(previous.as_ref()), Path::new(""))
        .map_err(|e| OutputError::refused(dest, e))?;
    if foreign.is_empty() {
        return Ok(foreign);
    }
    let whose = if previous.is_some() {
        "holds files trustcov did not write"
    } else {
        "is not empty and was not written by trustcov"
    };
    if !force {
        return Err(OutputError::refused(
            dest,
            format!(
                "{whose} ({}); trustcov will not delete them: move them away, {HOW}",
                some_paths(&foreign)
            ),
        ));
    }
    let new_layout = Layout::of(Some(owner));
    let in_the_way: Vec<PathBuf> = foreign
        .iter()
        .filter(|p| may_write(new_layout, p))
        .cloned()
        .collect();
    if !in_the_way.is_empty() {
        return Err(OutputError::refused(
            dest,
            format!(
                "{whose}, and {} stand where trustcov writes its own files; trustcov will not replace them, even with --force: move them away or choose another folder with --out",
                some_paths(&in_the_way)
            ),
        ));
    }
    Ok(foreign)
}

/// Refuses a folder of another kind than `owner`'s (a run's files into a
/// comparison, ...): with or without force, the two would mix.
fn check_same_kind(dest: &Path, previous: &Marker, owner: &Marker) -> Result<(), OutputError> {
    if previous.kind == owner.kind {
        return Ok(());
    }
    Err(OutputError::refused(
        dest,
        format!(
            "holds the output of {} of {}, and this writes {}: trustcov does not mix the two in one folder, even with --force; choose another folder with --out",
            previous.kind_name(),
            previous.describe(),
            owner.kind_name()
        ),
    ))
}

/// Refuses a destination inside a comparison (`CMP/point`): replacing one
/// of its runs would leave `compare.json` describing another.
fn check_not_inside_comparison(dest: &Path, parent: &Path) -> Result<(), OutputError> {
    match folder_owner(parent) {
        Some(m) if m.kind == "compare" => Err(OutputError::refused(
            dest,
            format!(
                "is inside the comparison {} ({}); run the comparison again, or choose another folder with --out",
                parent.display(),
                m.describe()
            ),
        )),
        _ => Ok(()),
    }
}

/// Why a destination that cannot even be examined is unusable: a path
/// through a file (`file/sub`, or a link to a file with a final `/`) says
/// so instead of the bare "Not a directory".
fn unusable(dest: &Path, e: &std::io::Error) -> String {
    #[cfg(unix)]
    if e.raw_os_error() == Some(libc::ENOTDIR) {
        return "is not a folder: the path leads through a file, or is a link to a file; choose another folder with --out".into();
    }
    let _ = dest;
    format!("cannot be used: {e}")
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
            let holder = crate::io::read_text_bounded(path, 64).unwrap_or_default();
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
    /// documentation; `force` writes around foreign entries, keeping them,
    /// and takes over another scenario's folder of the same kind), takes its
    /// lock, removes stale temporary folders of dead processes and creates
    /// the temporary folder. Errors are [`OutputError::refused`] and
    /// name `dest`.
    pub fn begin(dest: &Path, owner: &Marker, force: bool) -> Result<PendingFolder, OutputError> {
        // Without a final `/`, which would make the system follow a final
        // symbolic link (`link/` to a file, a dangling `link/`) in the checks.
        let dest = &dest.components().collect::<PathBuf>();
        let (parent, name) = split_dest(dest)?;
        create_parent(dest, &parent)?;
        check_not_inside_comparison(dest, &parent)?;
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
    /// the destination (checked again: it may have changed meanwhile). When
    /// the destination holds foreign entries (kept under `force`), trustcov's
    /// files are exchanged name by name around them instead.
    pub fn commit(mut self) -> Result<(), OutputError> {
        write_marker(&self.tmp, &self.owner)?;
        let foreign = check_replaceable(&self.dest, &self.owner, self.force)?;
        let old = sibling(&self.parent, &self.name, "old");
        if !foreign.is_empty() {
            return self.exchange_around_foreign(&old);
        }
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

impl PendingFolder {
    /// Moves trustcov's files out of the destination into `old` and the new
    /// ones in from the temporary folder, leaving every foreign entry where
    /// it is (see the module documentation).
    fn exchange_around_foreign(mut self, old: &Path) -> Result<(), OutputError> {
        let previous = Layout::of(folder_owner(&self.dest).as_ref());
        let layout = Layout::of(Some(&self.owner));
        let (tmp, dest) = (&self.tmp, &self.dest);
        cleanup::critical_section(|| exchange(Some(tmp), dest, old, previous, layout)).map_err(
            |e| {
                OutputError::new(
                    dest,
                    format!(
                        "could not exchange trustcov's files around the ones it keeps: {e} (trustcov's earlier files are in {})",
                        old.display()
                    ),
                )
            },
        )?;
        self.committed = true;
        let _ = std::fs::remove_dir_all(&self.tmp);
        cleanup::unregister(&self.tmp);
        let _ = std::fs::remove_dir_all(old);
        Ok(())
    }
}

/// Moves the entries of `dest` that trustcov wrote (by `previous`, its
/// layout) into the new folder `old` and those of `new` (laid out as
/// `layout`) into `dest`, recursing into trustcov's folders; foreign entries
/// of `dest` are not touched. Ownership is decided entry by entry as it is
/// moved, so a file created meanwhile is kept too.
fn exchange(
    new: Option<&Path>,
    dest: &Path,
    old: &Path,
    previous: Layout,
    layout: Layout,
) -> std::io::Result<()> {
    std::fs::create_dir(old)?;
    let mut merged = Vec::new();
    for e in std::fs::read_dir(dest)? {
        let e = e?;
        let name = e.file_name();
        match role_of_entry(previous, &name, e.file_type()?) {
            Role::Foreign => {}
            Role::File => std::fs::rename(e.path(), old.join(&name))?,
            Role::Folder(inner) => {
                let sub_new = new
                    .map(|n| n.join(&name))
                    .filter(|p| std::fs::symlink_metadata(p).is_ok_and(|m| m.is_dir()));
                let sub_layout = match role_of_name(layout, &name) {
                    Role::Folder(l) => l,
                    _ => Layout::Foreign,
                };
                exchange(
                    sub_new.as_deref(),
                    &e.path(),
                    &old.join(&name),
                    inner,
                    sub_layout,
                )?;
                if sub_new.is_none() {
                    // Kept (not empty) when foreign entries remain in it.
                    let _ = std::fs::remove_dir(e.path());
                }
                merged.push(name);
            }
        }
    }
    let Some(new) = new else {
        return Ok(());
    };
    for e in std::fs::read_dir(new)? {
        let name = e?.file_name();
        if merged.contains(&name) {
            continue;
        }
        let target = dest.join(&name);
        if std::fs::symlink_metadata(&target).is_ok() {
            return Err(std::io::Error::new(
                std::io::ErrorKind::AlreadyExists,
                format!("{} is in the way", target.display()),
            ));
        }
        std::fs::rename(new.join(&name), target)?;
    }
    Ok(())
}

/// Creates the folder that will hold `dest`; a path through a file is
/// refused saying so.
fn create_parent(dest: &Path, parent: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(parent).map_err(|e| {
        let through_file = parent
            .ancestors()
            .any(|a| std::fs::symlink_metadata(a).is_ok_and(|m| !m.is_dir() && !m.is_symlink()))
            || e.kind() == std::io::ErrorKind::AlreadyExists;
        let message = if through_file {
            format!(
                "cannot be created: {} is not a folder (the path leads through a file); choose another folder with --out",
                parent.display()
            )
        } else {
            format!("cannot create its folder {}: {e}", parent.display())
        };
        OutputError::refused(dest, message)
    })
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
    if is_mount_point(&canonical, &meta) {
        return Err(OutputError::refused(
            dest,
            "is a mount point (or the root); give a folder inside it",
        ));
    }
    Ok(())
}

/// Whether the folder `canonical` (whose metadata is `meta`) is a mount point
/// or the root: on another device than its parent, or its own parent. Never
/// on systems without device numbers.
fn is_mount_point(canonical: &Path, meta: &std::fs::Metadata) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match canonical.parent().map(std::fs::metadata) {
            Some(Ok(p)) => p.dev() != meta.dev() || p.ino() == meta.ino(),
            _ => true,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = (canonical, meta);
        false
    }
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

    fn write_all(dir: &Path, files: &[(&str, &str)]) {
        for (rel, text) in files {
            let path = dir.join(rel);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, text).unwrap();
        }
    }

    #[test]
    fn foreign_entries_are_every_name_trustcov_does_not_write_there() {
        let root = tempfile::tempdir().unwrap();
        let d = root.path();
        write_all(
            d,
            &[
                (MARKER, "{}"),
                ("compare.json", "{}"),
                ("point/summary.json", "{}"),
                ("point/notes.txt", "mine"),
                ("summary.json", "not at the top of a comparison"),
                (".bashrc", "mine"),
                ("sub/x", "mine"),
            ],
        );
        // A link named like a record is not trustcov's: it writes files.
        std::os::unix::fs::symlink(d.join(".bashrc"), d.join("point/metrics.csv")).unwrap();
        let got = foreign_entries(d, Layout::Compare, Path::new("")).unwrap();
        let want: Vec<PathBuf> = [
            ".bashrc",
            "point/metrics.csv",
            "point/notes.txt",
            "sub",
            "summary.json",
        ]
        .iter()
        .map(PathBuf::from)
        .collect();
        assert_eq!(got, want);
        // Of those, a comparison writes only `point/metrics.csv` itself.
        let in_the_way: Vec<&PathBuf> = got
            .iter()
            .filter(|p| may_write(Layout::Compare, p))
            .collect();
        assert_eq!(in_the_way, [&PathBuf::from("point/metrics.csv")]);
        assert!(may_write(Layout::Run, Path::new("report.html")));
        assert!(!may_write(Layout::Run, Path::new("report.html/x")));
        assert!(!may_write(Layout::Foreign, Path::new("report.html")));
    }

    #[test]
    fn an_exchange_moves_only_trustcovs_files_and_keeps_the_rest_in_place() {
        let root = tempfile::tempdir().unwrap();
        let (new, dest, old) = (
            root.path().join("new"),
            root.path().join("dest"),
            root.path().join("old"),
        );
        write_all(
            &dest,
            &[
                ("compare.json", "old"),
                ("point/summary.json", "old"),
                ("point/notes.txt", "mine"),
                ("fixed/summary.json", "old"),
                ("fixed/mine.txt", "mine"),
                ("oracle/summary.json", "old"),
                (".bashrc", "mine"),
            ],
        );
        write_all(
            &new,
            &[
                ("compare.json", "new"),
                ("point/summary.json", "new"),
                ("boundary/summary.json", "new"),
            ],
        );
        exchange(Some(&new), &dest, &old, Layout::Compare, Layout::Compare).unwrap();
        let read = |p: &Path| std::fs::read_to_string(p).unwrap();
        assert_eq!(read(&dest.join("compare.json")), "new");
        assert_eq!(read(&dest.join("point/summary.json")), "new");
        assert_eq!(read(&dest.join("boundary/summary.json")), "new");
        assert_eq!(read(&dest.join("point/notes.txt")), "mine");
        assert_eq!(read(&dest.join("fixed/mine.txt")), "mine");
        assert_eq!(read(&dest.join(".bashrc")), "mine");
        // The old run folders without foreign files are gone; `fixed` stays
        // for the user's file only.
        assert!(!dest.join("oracle").exists());
        assert!(!dest.join("fixed/summary.json").exists());
        assert_eq!(read(&old.join("fixed/summary.json")), "old");
        assert_eq!(read(&old.join("oracle/summary.json")), "old");
        assert_eq!(read(&old.join("compare.json")), "old");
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
