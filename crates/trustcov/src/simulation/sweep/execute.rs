//! Running a plan (or one shard of it): rayon over runs, each run
//! single-threaded, one run file per finished run written atomically. Run
//! files already present for the same spec are skipped, so an interrupted
//! sweep resumes where it stopped.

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
    /// The spec's hash.
    pub spec_hash: String,
    /// Number of runs in the whole plan.
    pub total: usize,
    /// The swept parameters, in column order.
    pub columns: Vec<String>,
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

/// Reads a run file if it is there and belongs to `hash` and `index`.
pub fn read_run_file(path: &Path, hash: &str, index: usize) -> Option<RunFile> {
    let text = std::fs::read_to_string(path).ok()?;
    let r: RunFile = serde_json::from_str(&text).ok()?;
    (r.spec_hash == hash && r.index == index).then_some(r)
}

/// Runs the shard `shard` of `plan` into `out` on `threads` threads
/// (`0`: rayon's default). `on_done(done, total)` is called after every
/// finished run (from worker threads).
pub fn execute(
    plan: &Plan,
    out: &Path,
    shard: Shard,
    threads: usize,
    on_done: &(dyn Fn(usize, usize) + Sync),
) -> Result<Executed, SweepError> {
    let hash = plan.spec.hash();
    let plan_file = PlanFile {
        spec_hash: hash.clone(),
        total: plan.runs.len(),
        columns: plan.columns.clone(),
    };
    let plan_path = out.join("plan.json");
    if let Ok(text) = std::fs::read_to_string(&plan_path) {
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
    let runs_dir = out.join("runs");
    std::fs::create_dir_all(&runs_dir).map_err(io_err(&runs_dir))?;
    let json = serde_json::to_string_pretty(&plan_file).expect("plan serializes");
    write_atomically(&plan_path, json.as_bytes()).map_err(io_err(&plan_path))?;
    let mine: Vec<&PlannedRun> = plan
        .runs
        .iter()
        .filter(|r| shard.contains(r.index))
        .collect();
    let pending: Vec<&PlannedRun> = mine
        .iter()
        .copied()
        .filter(|r| read_run_file(&run_path(out, &r.id()), &hash, r.index).is_none())
        .collect();
    let skipped = mine.len() - pending.len();
    let total = mine.len();
    let done = std::sync::atomic::AtomicUsize::new(skipped);
    on_done(skipped, total);
    let one = |r: &&PlannedRun| -> Result<(), SweepError> {
        let setup = plan.scenario(r)?.prepare().map_err(|e| SweepError::Input {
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
