//! Collecting the run files of one or more sweep folders (shards) into one
//! tidy CSV, one row per run, sorted by run index: the bytes depend on
//! neither the thread count nor the sharding.

use super::execute::{check_run_file, read_sweep_file, run_path, PlanFile, RunFile, RunFileState};
use super::plan::Plan;
use super::spec::{text_hash, LoadedSpec};
use super::SweepError;
use crate::io::write_atomically;
use std::path::{Path, PathBuf};

/// The metric columns of the CSV, after the parameters and the seed.
pub const METRIC_COLUMNS: [&str; 8] = [
    "sensing_cost",
    "honest_sensing_cost",
    "cost_W",
    "w_minus_h_spread",
    "honest_spread",
    "max_centroid_distance",
    "empty_cell_steps",
    "converged",
];

/// A merged sweep: its plan and every run, in index order.
#[derive(Clone, Debug)]
pub struct Merged {
    /// The plan the runs belong to.
    pub plan: PlanFile,
    /// Every run, index `k` at position `k`.
    pub runs: Vec<RunFile>,
}

fn refused(path: &Path, message: impl Into<String>) -> SweepError {
    SweepError::Input {
        origin: path.display().to_string(),
        line: None,
        message: message.into(),
    }
}

/// Reads `dir/plan.json` and checks it against its own spec: the spec's
/// hash, the number of runs and the columns must be the spec's. Returns the
/// file and the plan rebuilt from the spec.
pub fn read_plan(dir: &Path) -> Result<(PlanFile, Plan), SweepError> {
    let path = dir.join("plan.json");
    let text = read_sweep_file(&path)
        .map_err(|e| refused(&path, e))?
        .ok_or_else(|| refused(&path, "not a sweep folder: there is no plan.json"))?;
    let file: PlanFile = serde_json::from_str(&text).map_err(|e| refused(&path, e.to_string()))?;
    let spec = file.spec.as_deref().ok_or_else(|| {
        refused(
            &path,
            "was written by an older trustcov and does not record its spec, so its run files cannot be checked; run `trustcov sweep SPEC.toml --out DIR` on this folder once to update it",
        )
    })?;
    if text_hash(spec) != file.spec_hash {
        return Err(refused(
            &path,
            format!(
                "its `spec` does not match its `spec_hash` ({}): the file was changed after the sweep wrote it",
                file.spec_hash
            ),
        ));
    }
    let loaded = LoadedSpec::parse(spec, &path.display().to_string(), dir.to_path_buf())?;
    let plan = Plan::expand(loaded)?;
    if plan.len() != file.total {
        return Err(refused(
            &path,
            format!(
                "says `total` = {} but its spec has {} runs ({} configurations x {} seeds): the file was changed after the sweep wrote it",
                file.total,
                plan.len(),
                plan.configs.len(),
                plan.seeds.len()
            ),
        ));
    }
    if plan.columns != file.columns {
        return Err(refused(
            &path,
            format!(
                "says `columns` = {:?} but its spec's are {:?}: the file was changed after the sweep wrote it",
                file.columns, plan.columns
            ),
        ));
    }
    Ok((file, plan))
}

/// Refuses the same folder given twice (its runs would be counted twice).
fn refuse_repeated_folders(dirs: &[&Path]) -> Result<(), SweepError> {
    let mut seen = Vec::new();
    for d in dirs {
        let canonical = std::fs::canonicalize(d).map_err(|e| refused(d, e.to_string()))?;
        if let Some(j) = seen.iter().position(|c| *c == canonical) {
            return Err(refused(
                d,
                format!("is given twice (as {} too)", dirs[j].display()),
            ));
        }
        seen.push(canonical);
    }
    Ok(())
}

/// Refuses a run file in `dir/runs` whose index is not in the plan.
fn refuse_extra_run_files(dir: &Path, total: usize) -> Result<(), SweepError> {
    let runs = dir.join("runs");
    let Ok(entries) = std::fs::read_dir(&runs) else {
        return Ok(());
    };
    for e in entries.filter_map(Result::ok) {
        let name = e.file_name().to_string_lossy().into_owned();
        let Some(digits) = name.strip_suffix(".json") else {
            continue;
        };
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            continue;
        }
        if digits.parse::<usize>().map_or(true, |i| i >= total) {
            return Err(refused(
                &e.path(),
                format!(
                    "is not a run of this sweep (its plan has runs 000000 to {:06})",
                    total - 1
                ),
            ));
        }
    }
    Ok(())
}

/// Collects the runs of `dirs` (all of the same spec); every run of the plan
/// must be present in one of them, and every run file must match the plan
/// (spec hash, index, configuration, seed). A run found in two folders must
/// be the same in both.
pub fn collect(dirs: &[&Path]) -> Result<Merged, SweepError> {
    let first = dirs.first().ok_or_else(|| SweepError::Input {
        origin: "sweep merge".into(),
        line: None,
        message: "no folders given".into(),
    })?;
    refuse_repeated_folders(dirs)?;
    let (file, plan) = read_plan(first)?;
    for d in &dirs[1..] {
        if read_plan(d)?.0 != file {
            return Err(refused(
                d,
                format!("holds another sweep than {}", first.display()),
            ));
        }
    }
    for d in dirs {
        refuse_extra_run_files(d, plan.len())?;
    }
    let redo = "run `trustcov sweep SPEC.toml --out DIR` on its folder again to redo the run";
    let mut runs = Vec::with_capacity(plan.len());
    let mut missing = Vec::new();
    for index in 0..plan.len() {
        let run = plan.run(index);
        let mut found: Option<(RunFile, &Path)> = None;
        for d in dirs {
            match check_run_file(d, &file.spec_hash, &run) {
                RunFileState::Missing => {}
                RunFileState::Wrong(why) => {
                    return Err(refused(&run_path(d, &run.id()), format!("{why}; {redo}")))
                }
                RunFileState::Done(r) => match &found {
                    Some((f, fd)) if *f != r => {
                        return Err(refused(
                            &run_path(d, &run.id()),
                            format!(
                                "differs from {} (the same run with other results)",
                                run_path(fd, &run.id()).display()
                            ),
                        ))
                    }
                    Some(_) => {}
                    None => found = Some((r, d)),
                },
            }
        }
        match found {
            Some((r, _)) => runs.push(r),
            None => missing.push(run.id()),
        }
    }
    if !missing.is_empty() {
        return Err(SweepError::Input {
            origin: first.display().to_string(),
            line: None,
            message: format!(
                "{} of {} runs are missing (first: {}); run the missing shards first",
                missing.len(),
                plan.len(),
                missing[..missing.len().min(5)].join(", ")
            ),
        });
    }
    Ok(Merged { plan: file, runs })
}

impl Merged {
    /// The tidy CSV: `run`, the parameters, `seed`, the metrics.
    pub fn csv(&self) -> Vec<u8> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut header = vec!["run".to_string()];
        header.extend(self.plan.columns.iter().cloned());
        header.push("seed".into());
        header.extend(METRIC_COLUMNS.iter().map(|s| s.to_string()));
        w.write_record(&header).expect("in memory");
        for r in &self.runs {
            let m = &r.metrics;
            let mut row = vec![r.index.to_string()];
            for c in &self.plan.columns {
                row.push(r.config.get(c).cloned().unwrap_or_default());
            }
            row.push(r.seed.to_string());
            for x in [
                m.sensing_cost,
                m.honest_sensing_cost,
                m.cost_w,
                m.spread,
                m.honest_spread,
                m.max_centroid_distance,
            ] {
                row.push(format!("{x}"));
            }
            row.push(m.empty_cell_steps.to_string());
            row.push(m.converged.to_string());
            w.write_record(&row).expect("in memory");
        }
        w.into_inner().expect("in memory")
    }

    /// Writes `results.csv` and `plan.json` into `out` (each atomically);
    /// returns the two files.
    pub fn write(&self, out: &Path) -> Result<Vec<PathBuf>, SweepError> {
        std::fs::create_dir_all(out).map_err(|source| SweepError::Io {
            path: out.display().to_string(),
            source,
        })?;
        let mut plan = serde_json::to_string_pretty(&self.plan).expect("plan serializes");
        plan.push('\n');
        let mut written = Vec::new();
        for (name, bytes) in [
            ("results.csv", self.csv()),
            ("plan.json", plan.into_bytes()),
        ] {
            let path = out.join(name);
            write_atomically(&path, &bytes).map_err(|source| SweepError::Io {
                path: path.display().to_string(),
                source,
            })?;
            written.push(path);
        }
        Ok(written)
    }

    /// The configurations (parameters without the seed) in plan order, each
    /// with its runs' values of `metric` (`sensing_cost`, `w_minus_h_spread`,
    /// ...), for figures and tables.
    pub fn groups(&self, metric: &str) -> Vec<(String, Vec<f64>)> {
        let mut out: Vec<(String, Vec<f64>)> = Vec::new();
        for r in &self.runs {
            let label = self
                .plan
                .columns
                .iter()
                .filter_map(|c| r.config.get(c).map(|v| format!("{c}={v}")))
                .collect::<Vec<_>>()
                .join(" ");
            let m = &r.metrics;
            let x = match metric {
                "sensing_cost" => m.sensing_cost,
                "honest_sensing_cost" => m.honest_sensing_cost,
                "cost_W" => m.cost_w,
                "w_minus_h_spread" => m.spread,
                "honest_spread" => m.honest_spread,
                _ => m.max_centroid_distance,
            };
            match out.last_mut() {
                Some((l, v)) if *l == label => v.push(x),
                _ => out.push((label, vec![x])),
            }
        }
        out
    }
}
