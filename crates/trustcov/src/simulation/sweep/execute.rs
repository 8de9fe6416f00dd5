//! Running a plan (or one shard of it): rayon over runs, each run
//! single-threaded, one run file per finished run written atomically. Run
//! files already present and matching the plan (spec hash, index,
//! configuration, seed) are skipped, so an interrupted sweep resumes where
//! it stopped.

use super::folder::SweepFolder;
use super::metrics::{run_metrics, RunMetrics};
use super::plan::{Config, Plan, PlannedRun};
use super::SweepError;
use crate::io::write_atomically;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// `--shard k/N`: the runs whose index is `k - 1` modulo `N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard number.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

impl Shard {
    /// The whole plan.
    pub const ALL: Shard = Shard { k: 1, n: 1 };

    /// Whether run `index` belongs to this shard.
    pub fn contains(&self, index: usize) -> bool {
        index % self.n == self.k - 1
    }
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("`{s}` is not a shard: expected k/N with 1 <= k <= N");
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if k == 0 || n == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

/// `plan.json` in a sweep folder: which spec its run files belong to.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanFile {
    /// The spec's hash ([`LoadedSpec::hash`](super::LoadedSpec::hash) of
    /// `spec`).
    pub spec_hash: String,
    /// Number of runs in the whole plan.
    pub total: usize,
    /// The swept parameters, in column order.
    pub columns: Vec<String>,
    /// The spec in canonical form
    /// ([`LoadedSpec::canonical`](super::LoadedSpec::canonical)), from which
    /// `sweep merge` rebuilds the plan to check every run file; absent in
    /// folders of older versions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spec: Option<String>,
}

impl PlanFile {
    /// The plan file of `plan`.
    pub fn of(plan: &Plan) -> PlanFile {
        PlanFile {
            spec_hash: plan.spec.hash(),
            total: plan.len(),
            columns: plan.columns.clone(),
            spec: Some(plan.spec.canonical()),
        }
    }
}

/// `runs/<id>.json`: one finished run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunFile {
    /// The spec's hash.
    pub spec_hash: String,
    /// The run's index in the plan.
    pub index: usize,
    /// Its parameters.
    pub config: Config,
    /// Its seed.
    pub seed: u64,
    /// Its metrics.
    pub metrics: RunMetrics,
}

/// What [`execute`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Executed {
    /// Runs of the shard.
    pub in_shard: usize,
    /// Runs executed now.
    pub executed: usize,
    /// Runs skipped because their file was already there.
    pub skipped: usize,
}

/// The run file of run `id` in `dir`.
pub fn run_path(dir: &Path, id: &str) -> PathBuf {
    dir.join("runs").join(format!("{id}.json"))
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> SweepError + '_ {
    move |source| SweepError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// The largest run file or `plan.json` read (far above what trustcov
/// writes: a run file is under 1 KiB, a plan is its spec's size).
pub const MAX_SWEEP_FILE_BYTES: u64 = 16 << 20;

/// Reads a sweep's own JSON file: `Ok(None)` when missing; a file that is
/// not a regular file or is larger than [`MAX_SWEEP_FILE_BYTES`] is an
/// error message (never read whole).
pub fn read_sweep_file(path: &Path) -> Result<Option<String>, String> {
    // A link in place of a run file is not one of the sweep's own files.
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e.to_string()),
        Ok(m) if !m.is_file() => return Err("is not a regular file".into()),
        Ok(_) => {}
    }
    crate::io::read_text_bounded(path, MAX_SWEEP_FILE_BYTES)
        .map(Some)
        .map_err(|e| e.to_string())
}

/// What a run's file holds.
#[derive(Clone, Debug, PartialEq)]
pub enum RunFileState {
    /// No file: the run has not finished.
    Missing,
    /// The finished run, matching its place in the plan.
    Done(RunFile),
    /// A file that is not this run's (why, for messages).
    Wrong(String),
}

/// Reads run `run`'s file in `dir` and checks it against the plan: the
/// spec's hash, the index, the configuration and the seed must all be the
/// plan's.
pub fn check_run_file(dir: &Path, hash: &str, run: &PlannedRun) -> RunFileState {
    let path = run_path(dir, &run.id());
    let text = match read_sweep_file(&path) {
        Ok(None) => return RunFileState::Missing,
        Ok(Some(t)) => t,
        Err(e) => return RunFileState::Wrong(e),
    };
    let r: RunFile = match serde_json::from_str(&text) {
        Ok(r) => r,
        Err(e) => return RunFileState::Wrong(format!("is not a run file: {e}")),
    };
    let describe = |c: &Config, seed: u64| {
        let mut s: Vec<String> = c.iter().map(|(k, v)| format!("{k}={v}")).collect();
        s.push(format!("seed={seed}"));
        s.join(" ")
    };
    if r.spec_hash != hash {
        RunFileState::Wrong(format!(
            "belongs to another spec (hash {}, the plan's is {hash})",
            r.spec_hash
        ))
    } else if r.index != run.index {
        RunFileState::Wrong(format!(
            "holds run {} instead of run {}",
            r.index, run.index
        ))
    } else if r.config != run.config || r.seed != run.seed {
        RunFileState::Wrong(format!(
            "holds {} but the plan's run {} is {}",
            describe(&r.config, r.seed),
            run.index,
            describe(&run.config, run.seed)
        ))
    } else {
        RunFileState::Done(r)
    }
}

/// Runs the shard `shard` of `plan` into the opened sweep folder `folder`
/// on `threads` threads (`0`: rayon's default); runs whose file already
/// matches the plan are skipped, any other file of a run is replaced.
/// `on_done(done, total)` is called after every finished run (from worker
/// threads).
pub fn execute(
    plan: &Plan,
    folder: &SweepFolder,
    shard: Shard,
    threads: usize,
    on_done: &(dyn Fn(usize, usize) + Sync),
) -> Result<Executed, SweepError> {
    let out = folder.path();
    let hash = plan.spec.hash();
    let plan_path = out.join("plan.json");
    let existing = read_sweep_file(&plan_path).map_err(|message| SweepError::Input {
        origin: plan_path.display().to_string(),
        line: None,
        message,
    })?;
    if let Some(text) = existing {
        match serde_json::from_str::<PlanFile>(&text) {
            Ok(p) if p.spec_hash == hash => {}
            _ => {
                return Err(SweepError::Input {
                    origin: plan_path.display().to_string(),
                    line: None,
                    message:
                        "the folder holds another sweep (a different spec); choose another --out"
                            .into(),
                })
            }
        }
    }
    let mut json = serde_json::to_string_pretty(&PlanFile::of(plan)).expect("plan serializes");
    json.push('\n');
    write_atomically(&plan_path, json.as_bytes()).map_err(io_err(&plan_path))?;
    let mine: Vec<usize> = (0..plan.len()).filter(|&i| shard.contains(i)).collect();
    let pending: Vec<usize> = mine
        .iter()
        .copied()
        .filter(|&i| {
            !matches!(
                check_run_file(out, &hash, &plan.run(i)),
                RunFileState::Done(_)
            )
        })
        .collect();
    let skipped = mine.len() - pending.len();
    let total = mine.len();
    let done = std::sync::atomic::AtomicUsize::new(skipped);
    on_done(skipped, total);
    let one = |&index: &usize| -> Result<(), SweepError> {
        let r = plan.run(index);
        let setup = plan
            .scenario(&r)?
            .prepare()
            .map_err(|e| SweepError::Input {
                origin: plan.spec.origin.clone(),
                line: None,
                message: e.to_string(),
            })?;
        let file = RunFile {
            spec_hash: hash.clone(),
            index: r.index,
            config: r.config.clone(),
            seed: r.seed,
            metrics: run_metrics(&setup),
        };
        let path = run_path(out, &r.id());
        let json = serde_json::to_string_pretty(&file).expect("run serializes");
        write_atomically(&path, json.as_bytes()).map_err(io_err(&path))?;
        let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        on_done(d, total);
        Ok(())
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| SweepError::Input {
            origin: "--threads".into(),
            line: None,
            message: e.to_string(),
        })?;
    pool.install(|| pending.par_iter().try_for_each(one))?;
    Ok(Executed {
        in_shard: total,
        executed: pending.len(),
        skipped,
    })
}
