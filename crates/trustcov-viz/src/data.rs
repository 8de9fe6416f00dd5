//! Reading an output folder back: `summary.json`, `trajectory.csv`,
//! `metrics.csv` and (for a comparison) `compare.json`, with errors that name
//! the file and the line.

use crate::VizError;
use std::path::{Path, PathBuf};
use trustcov::io::fmt_number;
use trustcov::simulation::records::{
    CompareSummary, FinalStateRow, MetricsRow, Snapshot, Summary, TrajectoryRow, FINAL_STATE_FILE,
};
use trustcov::simulation::scenario::OutputSpec;
use trustcov::{ConvexPolygon, Vec2};

/// The swarm at one recorded step, gathered from the rows of `trajectory.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Time, seconds.
    pub t: f64,
    /// Positions p_i.
    pub p: Vec<Vec2>,
    /// Trust weights w_i.
    pub w: Vec<f64>,
    /// Sensor health h_i.
    pub h: Vec<f64>,
    /// Cell masses M_Wi.
    pub mass: Vec<f64>,
    /// Cell centroids C_Wi (`None` for an empty cell).
    pub centroid: Vec<Option<Vec2>>,
}

/// Everything a run folder holds, parsed and checked.
#[derive(Clone, Debug)]
pub struct RunData {
    /// The folder.
    pub dir: PathBuf,
    /// `summary.json`.
    pub summary: Summary,
    /// The environment Q.
    pub environment: ConvexPolygon,
    /// The robots `trajectory.csv` records, in increasing order: `0..n`, or
    /// a sample (`[output] trajectory`); empty for `"none"`.
    pub robots: Vec<usize>,
    /// `trajectory.csv`, one frame per recorded step, in time order; the
    /// arrays of a frame are over [`RunData::robots`] (entry `k` is robot
    /// `robots[k]`). Empty when no robot is recorded.
    pub frames: Vec<Frame>,
    /// `metrics.csv`, in time order.
    pub metrics: Vec<MetricsRow>,
    /// When each robot was down (a swarm run's crashes); nobody for a run
    /// of the simulator.
    pub downtime: Downtime,
}

/// The robots of a swarm run that were down, from the `swarm.robots` array
/// that `trustcov-swarm` adds to `summary.json` (absent for other runs).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Downtime {
    /// Per robot, the steps at which it was down, as half-open ranges
    /// `[from, to)` (`swarm.robots[i].absent`).
    pub absent: Vec<Vec<[u64; 2]>>,
    /// Per robot, the time of the crash it did not come back from
    /// (`swarm.robots[i].crashed_at`).
    pub crashed_at: Vec<Option<f64>>,
}

impl Downtime {
    /// Whether robot `i` was down at step `step`.
    pub fn is_down(&self, i: usize, step: u64) -> bool {
        self.absent
            .get(i)
            .is_some_and(|a| a.iter().any(|r| (r[0]..r[1]).contains(&step)))
    }

    /// Which of the `n` robots were down at step `step`.
    pub fn down_at(&self, n: usize, step: u64) -> Vec<bool> {
        (0..n).map(|i| self.is_down(i, step)).collect()
    }

    /// The robots that crashed for good, with the time: `(robot, t)`.
    pub fn crashes(&self) -> Vec<(usize, f64)> {
        self.crashed_at
            .iter()
            .enumerate()
            .filter_map(|(i, t)| t.map(|t| (i, t)))
            .collect()
    }
}

/// The step of a recorded time `t` of a run with time step `dt`.
pub fn step_of(t: f64, dt: f64) -> u64 {
    if dt > 0.0 && t > 0.0 {
        (t / dt).round() as u64
    } else {
        0
    }
}

/// Reads the `swarm.robots` array of `summary.json`, if any, into a
/// [`Downtime`] for `n` robots; errors name the entry at fault.
pub fn read_downtime(dir: &Path, n: usize) -> Result<Downtime, VizError> {
    let path = dir.join("summary.json");
    let text = read_text(&path)?;
    let doc: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| input(&path, format!("malformed JSON: {e}")))?;
    let Some(robots) = doc.get("swarm").and_then(|s| s.get("robots")) else {
        return Ok(Downtime::default());
    };
    let robots = robots
        .as_array()
        .ok_or_else(|| input(&path, "swarm.robots is not an array"))?;
    let mut d = Downtime {
        absent: vec![Vec::new(); n],
        crashed_at: vec![None; n],
    };
    for (k, r) in robots.iter().enumerate() {
        let at = |what: &str| input(&path, format!("swarm.robots[{k}].{what}"));
        let i = r
            .get("robot")
            .and_then(|v| v.as_u64())
            .map(|i| i as usize)
            .filter(|&i| i < n)
            .ok_or_else(|| at(&format!("robot: expected a robot index below n = {n}")))?;
        if let Some(list) = r.get("absent") {
            let ranges = list
                .as_array()
                .ok_or_else(|| at("absent: expected a list of [from, to] step ranges"))?;
            for range in ranges {
                let pair: Option<[u64; 2]> = range
                    .as_array()
                    .filter(|a| a.len() == 2)
                    .and_then(|a| Some([a[0].as_u64()?, a[1].as_u64()?]))
                    .filter(|[a, b]| a <= b);
                let pair = pair.ok_or_else(|| {
                    at(&format!(
                        "absent: {range} is not a step range [from, to] with from <= to"
                    ))
                })?;
                d.absent[i].push(pair);
            }
        }
        if r.get("crashed").and_then(|v| v.as_bool()) == Some(true) {
            // Folders of earlier versions record no time: the step before
            // the last absence, at the summary's dt.
            let t = match r.get("crashed_at") {
                Some(v) if !v.is_null() => Some(
                    v.as_f64()
                        .filter(|t| t.is_finite())
                        .ok_or_else(|| at("crashed_at: expected a finite time in seconds"))?,
                ),
                _ => None,
            };
            let dt = doc.get("dt").and_then(|v| v.as_f64()).unwrap_or(0.0);
            let fallback = d.absent[i]
                .last()
                .map(|r| r[0].saturating_sub(1) as f64 * dt);
            d.crashed_at[i] = t.or(fallback).or(Some(0.0));
        }
    }
    Ok(d)
}

fn input(path: &Path, message: impl Into<String>) -> VizError {
    VizError::Input {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// The text of a file, without a UTF-8 byte-order mark; a file that is not
/// UTF-8 is an error naming the line of the first bad byte.
fn read_text(path: &Path) -> Result<String, VizError> {
    let bytes = std::fs::read(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            input(path, "file not found")
        } else {
            input(path, format!("cannot read: {e}"))
        }
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let valid = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..valid]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        input(path, format!("line {line}: not UTF-8 text (byte {valid})"))
    })?;
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

/// Checks the data files of a run folder against the lengths and hashes its
/// `summary.json` records (folders of older versions record none).
fn check_digests(dir: &Path, summary: &Summary) -> Result<(), VizError> {
    for (name, want) in &summary.files {
        let path = dir.join(name);
        let got = trustcov::io::digest_file(&path)
            .map_err(|e| input(&path, format!("cannot read: {e}")))?;
        if &got != want {
            return Err(input(
                &path,
                format!(
                    "does not belong with {}: it has {} bytes (hash {}), the summary records {} bytes (hash {}); the files come from different runs or were edited, so run the scenario again",
                    dir.join("summary.json").display(),
                    got.bytes,
                    got.fnv1a64,
                    want.bytes,
                    want.fnv1a64
                ),
            ));
        }
    }
    Ok(())
}

fn check_dir(dir: &Path) -> Result<(), VizError> {
    if !dir.exists() {
        return Err(input(dir, "folder not found"));
    }
    if !dir.is_dir() {
        return Err(input(dir, "not a folder"));
    }
    Ok(())
}

/// Reads `compare.json` from a comparison folder.
pub fn read_compare(dir: &Path) -> Result<CompareSummary, VizError> {
    check_dir(dir)?;
    let path = dir.join("compare.json");
    let text = read_text(&path)?;
    let summary: CompareSummary =
        serde_json::from_str(&text).map_err(|e| input(&path, format!("malformed JSON: {e}")))?;
    if summary.runs.is_empty() {
        return Err(input(&path, "`runs` is empty"));
    }
    for (name, want) in &summary.files {
        let p = dir.join(name);
        let got =
            trustcov::io::digest_file(&p).map_err(|e| input(&p, format!("cannot read: {e}")))?;
        if &got != want {
            return Err(input(
                &p,
                format!(
                    "does not belong with {}: it has {} bytes (hash {}), compare.json records {} bytes (hash {}); run the comparison again",
                    path.display(),
                    got.bytes,
                    got.fnv1a64,
                    want.bytes,
                    want.fnv1a64
                ),
            ));
        }
    }
    for (k, run) in summary.runs.iter().enumerate() {
        let sub = Path::new(&run.dir);
        if sub.is_absolute()
            || sub
                .components()
                .any(|c| c == std::path::Component::ParentDir)
        {
            return Err(input(
                &path,
                format!(
                    "runs[{k}].dir = {:?} must be a subfolder of the comparison folder",
                    run.dir
                ),
            ));
        }
    }
    Ok(summary)
}

fn check_finite(path: &Path, what: &str, values: &[f64]) -> Result<(), VizError> {
    if let Some(k) = values.iter().position(|v| !v.is_finite()) {
        return Err(input(path, format!("{what}[{k}] is not a finite number")));
    }
    Ok(())
}

fn check_snapshot(path: &Path, name: &str, s: &Snapshot, n: usize) -> Result<(), VizError> {
    let lens = [
        ("p", s.p.len()),
        ("w", s.w.len()),
        ("h", s.h.len()),
        ("w_minus_h", s.w_minus_h.len()),
        ("mass", s.mass.len()),
        ("area", s.area.len()),
        ("centroid", s.centroid.len()),
    ];
    for (field, len) in lens {
        if len != n {
            return Err(input(
                path,
                format!("{name}.{field} has {len} entries, expected n = {n}"),
            ));
        }
    }
    let flat: Vec<f64> = s.p.iter().flat_map(|p| p.iter().copied()).collect();
    check_finite(path, &format!("{name}.p (flattened)"), &flat)?;
    check_finite(path, &format!("{name}.w"), &s.w)?;
    check_finite(path, &format!("{name}.h"), &s.h)?;
    check_finite(path, &format!("{name}.w_minus_h"), &s.w_minus_h)?;
    check_finite(path, &format!("{name}.mass"), &s.mass)?;
    if !s.t.is_finite() {
        return Err(input(path, format!("{name}.t is not a finite number")));
    }
    Ok(())
}

/// Reads and checks `summary.json` of a run folder.
pub fn read_summary(dir: &Path) -> Result<(Summary, ConvexPolygon), VizError> {
    check_dir(dir)?;
    let path = dir.join("summary.json");
    let text = read_text(&path)?;
    let summary: Summary =
        serde_json::from_str(&text).map_err(|e| input(&path, format!("malformed JSON: {e}")))?;
    if summary.n == 0 {
        return Err(input(&path, "n = 0: a run needs at least one robot"));
    }
    match &summary.final_state.robots_file {
        None => {
            check_snapshot(&path, "initial", &summary.initial, summary.n)?;
            check_snapshot(&path, "final", &summary.final_state, summary.n)?;
        }
        // A large run: the final state is in its own file (read by
        // `read_run` once its digest is checked), the initial one left out.
        Some(file) => {
            if file != FINAL_STATE_FILE {
                return Err(input(
                    &path,
                    format!("final.robots_file = {file:?}: expected {FINAL_STATE_FILE:?}"),
                ));
            }
            if !summary.files.contains_key(FINAL_STATE_FILE) {
                return Err(input(
                    &path,
                    format!("final.robots_file names {FINAL_STATE_FILE}, but `files` does not record its length and hash"),
                ));
            }
            for (name, s) in [
                ("initial", &summary.initial),
                ("final", &summary.final_state),
            ] {
                if !s.has_no_robots() {
                    return Err(input(
                        &path,
                        format!("{name} holds per-robot arrays although final.robots_file is set"),
                    ));
                }
                if !s.t.is_finite() {
                    return Err(input(&path, format!("{name}.t is not a finite number")));
                }
            }
        }
    }
    let env = ConvexPolygon::new(summary.environment.iter().map(|&v| Vec2::from(v)).collect())
        .map_err(|e| input(&path, format!("environment: {e}")))?;
    Ok((summary, env))
}

/// Line numbers (from 1) of byte offsets in a text, counted from its
/// newlines (the csv crate's own line count is off with `\r\n` endings).
struct Lines {
    starts: Vec<usize>,
    bytes: Vec<u8>,
}

impl Lines {
    fn new(text: &str) -> Lines {
        let mut starts = vec![0];
        starts.extend(
            text.bytes()
                .enumerate()
                .filter(|&(_, b)| b == b'\n')
                .map(|(k, _)| k + 1),
        );
        Lines {
            starts,
            bytes: text.as_bytes().to_vec(),
        }
    }

    /// The line of the record starting at byte `offset` (line terminators
    /// before it, where the csv crate may point with `\r\n`, are skipped).
    fn of(&self, offset: u64) -> u64 {
        let mut offset = usize::try_from(offset).unwrap_or(usize::MAX);
        while matches!(self.bytes.get(offset), Some(b'\r' | b'\n')) {
            offset += 1;
        }
        self.starts.partition_point(|&s| s <= offset) as u64
    }
}

/// A CSV error as `line N: what`, without the csv crate's own position.
fn csv_message(e: &csv::Error, lines: &Lines, headers: Option<&csv::StringRecord>) -> String {
    let line = e.position().map(|p| lines.of(p.byte()));
    let at = line.map_or_else(|| "unknown line".to_string(), |l| format!("line {l}"));
    let what = match e.kind() {
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => format!("{len} fields, expected {expected_len} as in the header"),
        csv::ErrorKind::Deserialize { err, .. } => {
            let column = err
                .field()
                .and_then(|k| headers.and_then(|h| h.get(k as usize)))
                .map(|name| format!("column `{name}`: "))
                .unwrap_or_default();
            format!("{column}{}", err.kind())
        }
        _ => e.to_string(),
    };
    format!("{at}: {what}")
}

/// The rows of a CSV file with a header, each with its line number; errors
/// name the file and the line.
fn read_csv_rows<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<(u64, T)>, VizError> {
    let text = read_text(path)?;
    let lines = Lines::new(&text);
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| input(path, csv_message(&e, &lines, None)))?
        .clone();
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| input(path, csv_message(&e, &lines, Some(&headers))))?;
        let line = record.position().map_or(0, |p| lines.of(p.byte()));
        let row: T = record
            .deserialize(Some(&headers))
            .map_err(|e| input(path, csv_message(&e, &lines, Some(&headers))))?;
        rows.push((line, row));
    }
    Ok(rows)
}

/// An error unless time `t` (on `line`) comes at or after the previous row's.
fn check_time_order(path: &Path, line: u64, t: f64, previous: Option<f64>) -> Result<(), VizError> {
    match previous {
        Some(p) if t < p => Err(input(
            path,
            format!(
                "line {line}: time goes backwards (t = {} after t = {})",
                fmt_number(t),
                fmt_number(p)
            ),
        )),
        _ => Ok(()),
    }
}

/// The robots `trajectory.csv` records, from the `[output]` table of the
/// scenario in `scenario_toml` (every robot when it has none and n <= 100,000,
/// the scenario's default, which folders of earlier versions follow too).
pub fn recorded_robots(path: &Path, scenario_toml: &str, n: usize) -> Result<Vec<usize>, VizError> {
    let doc: toml::Table = scenario_toml
        .parse()
        .map_err(|e| input(path, format!("scenario_toml is not valid TOML: {e}")))?;
    let spec: OutputSpec = match doc.get("output") {
        Some(t) => t
            .clone()
            .try_into()
            .map_err(|e| input(path, format!("scenario_toml: [output]: {e}")))?,
        None => OutputSpec::default(),
    };
    Ok(spec.trajectory_robots(n))
}

/// Reads `trajectory.csv` into frames: rows grouped by time, each frame
/// holding the robots `robots` (increasing indices out of `0..n`, see
/// [`recorded_robots`]) exactly once, in that order. No rows at all is an
/// error unless `robots` is empty.
pub fn read_trajectory(path: &Path, n: usize, robots: &[usize]) -> Result<Vec<Frame>, VizError> {
    // slot[i]: robot i's place in a frame, when it is recorded.
    let mut slot: Vec<Option<usize>> = vec![None; n];
    for (k, &i) in robots.iter().enumerate() {
        slot[i] = Some(k);
    }
    let m = robots.len();
    let missing = |seen: &[bool]| seen.iter().position(|s| !s).map(|k| robots[k]);
    let mut frames: Vec<Frame> = Vec::new();
    let mut seen: Vec<bool> = Vec::new();
    for (line, row) in read_csv_rows::<TrajectoryRow>(path)? {
        let values = [row.t, row.x, row.y, row.w, row.h, row.mass];
        let cx_cy = [row.cx, row.cy];
        if values.iter().any(|v| !v.is_finite()) || cx_cy.iter().flatten().any(|v| !v.is_finite()) {
            return Err(input(
                path,
                format!("line {line}: a value is not a finite number"),
            ));
        }
        if row.robot >= n {
            return Err(input(
                path,
                format!(
                    "line {line}: robot index {} is out of range 0..{n}",
                    row.robot
                ),
            ));
        }
        let Some(k) = slot[row.robot] else {
            return Err(input(
                path,
                format!(
                    "line {line}: robot {} is not one of the {m} robots the scenario's [output] trajectory records",
                    row.robot
                ),
            ));
        };
        let previous = frames.last().map(|f| f.t);
        check_time_order(path, line, row.t, previous)?;
        let new_frame = previous.map_or(true, |t| row.t > t);
        if new_frame {
            if let Some(f) = frames.last() {
                if let Some(i) = missing(&seen) {
                    return Err(input(
                        path,
                        format!(
                            "before line {line}: robot {i} is missing at t = {}",
                            fmt_number(f.t)
                        ),
                    ));
                }
            }
            frames.push(Frame {
                t: row.t,
                p: vec![Vec2::ZERO; m],
                w: vec![0.0; m],
                h: vec![0.0; m],
                mass: vec![0.0; m],
                centroid: vec![None; m],
            });
            seen = vec![false; m];
        }
        let f = frames.last_mut().expect("a frame was just pushed");
        if seen[k] {
            return Err(input(
                path,
                format!(
                    "line {line}: robot {} appears twice at t = {}",
                    row.robot,
                    fmt_number(row.t)
                ),
            ));
        }
        seen[k] = true;
        f.p[k] = Vec2::new(row.x, row.y);
        f.w[k] = row.w;
        f.h[k] = row.h;
        f.mass[k] = row.mass;
        f.centroid[k] = match (row.cx, row.cy) {
            (Some(x), Some(y)) => Some(Vec2::new(x, y)),
            _ => None,
        };
    }
    if let Some(f) = frames.last() {
        if let Some(i) = missing(&seen) {
            return Err(input(
                path,
                format!("t = {}: robot {i} is missing", fmt_number(f.t)),
            ));
        }
    }
    if frames.is_empty() && m > 0 {
        return Err(input(path, "no rows"));
    }
    Ok(frames)
}

/// Reads [`FINAL_STATE_FILE`] into `snapshot` (whose arrays are empty): `n`
/// rows, robots `0..n` in order, finite values.
pub fn read_final_state(path: &Path, n: usize, snapshot: &mut Snapshot) -> Result<(), VizError> {
    let mut count = 0;
    for (line, row) in read_csv_rows::<FinalStateRow>(path)? {
        if row.robot != count {
            return Err(input(
                path,
                format!(
                    "line {line}: robot {} where robot {count} was expected (one row per robot, in index order)",
                    row.robot
                ),
            ));
        }
        let values = [
            row.x,
            row.y,
            row.w,
            row.h,
            row.w_minus_h,
            row.mass,
            row.area,
        ];
        if values.iter().any(|v| !v.is_finite())
            || [row.cx, row.cy].iter().flatten().any(|v| !v.is_finite())
        {
            return Err(input(
                path,
                format!("line {line}: a value is not a finite number"),
            ));
        }
        snapshot.push_row(&row);
        count += 1;
    }
    if count != n {
        return Err(input(
            path,
            format!("{count} robots, the summary records n = {n}"),
        ));
    }
    Ok(())
}

/// Reads `metrics.csv`.
pub fn read_metrics(path: &Path) -> Result<Vec<MetricsRow>, VizError> {
    let mut rows: Vec<MetricsRow> = Vec::new();
    for (line, row) in read_csv_rows::<MetricsRow>(path)? {
        let values = [
            row.t,
            row.cost_W,
            row.cost_H,
            row.sensing_cost,
            row.w_minus_h_spread,
            row.max_centroid_distance,
        ];
        if values.iter().any(|v| !v.is_finite()) {
            return Err(input(
                path,
                format!("line {line}: a value is not a finite number"),
            ));
        }
        check_time_order(path, line, row.t, rows.last().map(|r| r.t))?;
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(input(path, "no rows"));
    }
    Ok(rows)
}

/// Reads a whole run folder, checking first that its data files are the
/// ones its `summary.json` records (see [`Summary::files`]).
pub fn read_run(dir: &Path) -> Result<RunData, VizError> {
    let (mut summary, environment) = read_summary(dir)?;
    check_digests(dir, &summary)?;
    if let Some(file) = summary.final_state.robots_file.clone() {
        let path = dir.join(file);
        read_final_state(&path, summary.n, &mut summary.final_state)?;
    }
    let robots = recorded_robots(&dir.join("summary.json"), &summary.scenario_toml, summary.n)?;
    let frames = read_trajectory(&dir.join("trajectory.csv"), summary.n, &robots)?;
    let metrics = read_metrics(&dir.join("metrics.csv"))?;
    let downtime = read_downtime(dir, summary.n)?;
    Ok(RunData {
        dir: dir.to_path_buf(),
        summary,
        environment,
        robots,
        frames,
        metrics,
        downtime,
    })
}

/// Reads and checks every input of an output folder (a run folder, or a
/// comparison folder and each of its runs) without drawing anything, so
/// that plotting can refuse a broken folder before it writes a single file.
pub fn check_folder(dir: &Path) -> Result<(), VizError> {
    if dir.join("compare.json").is_file() {
        let cmp = read_compare(dir)?;
        for run in &cmp.runs {
            read_run(&dir.join(&run.dir))?;
        }
        Ok(())
    } else {
        read_run(dir).map(|_| ())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn csv_error(text: &str) -> String {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("metrics.csv");
        std::fs::write(&path, text).unwrap();
        match read_metrics(&path) {
            Err(VizError::Input { message, .. }) => message,
            other => panic!("expected an input error, got {other:?}"),
        }
    }

    const HEADER: &str =
        "t,step,cost_W,cost_H,sensing_cost,w_minus_h_spread,max_centroid_distance,empty_cells";
    const ROW: &str = "0,0,1,1,1,0,0,0";

    #[test]
    fn csv_errors_name_the_true_line_whatever_the_line_endings() {
        for eol in ["\n", "\r\n"] {
            // Line 4 is bad: the header is line 1.
            let text = [HEADER, ROW, ROW, "0,0,1"].join(eol) + eol;
            let m = csv_error(&text);
            assert!(
                m.starts_with("line 4: 3 fields, expected 8"),
                "{eol:?}: {m}"
            );
            let text = [HEADER, ROW, "", ROW, "0,0,abc,1,1,0,0,0"].join(eol);
            let m = csv_error(&text);
            assert!(m.starts_with("line 5: column `cost_W`"), "{eol:?}: {m}");
        }
    }

    #[test]
    fn a_byte_order_mark_is_accepted_and_bad_utf8_names_its_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("metrics.csv");
        std::fs::write(&path, format!("\u{feff}{HEADER}\n{ROW}\n")).unwrap();
        assert_eq!(read_metrics(&path).unwrap().len(), 1);
        let mut bytes = format!("{HEADER}\n{ROW}\n").into_bytes();
        bytes.extend_from_slice(b"0,0,\xff\n");
        std::fs::write(&path, bytes).unwrap();
        let m = match read_metrics(&path) {
            Err(VizError::Input { message, .. }) => message,
            other => panic!("{other:?}"),
        };
        assert!(m.starts_with("line 3: not UTF-8"), "{m}");
    }

    #[test]
    fn times_in_messages_are_short() {
        let text = format!("{HEADER}\n1e300,0,1,1,1,0,0,0\n1e299,1,1,1,1,0,0,0\n");
        let m = csv_error(&text);
        assert!(m.contains("t = 1e299 after t = 1e300"), "{m}");
    }
}
