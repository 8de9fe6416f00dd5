//! Collecting the run files of one or more sweep folders (shards) into one
//! tidy CSV, one row per run, sorted by run index: the bytes depend on
//! neither the thread count nor the sharding.

use super::execute::{read_run_file, run_path, PlanFile, RunFile};
use super::SweepError;
use crate::io::write_atomically;
use std::path::Path;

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

fn read_plan(dir: &Path) -> Result<PlanFile, SweepError> {
    let path = dir.join("plan.json");
    let text = std::fs::read_to_string(&path).map_err(|e| SweepError::Input {
        origin: path.display().to_string(),
        line: None,
        message: format!("not a sweep folder: {e}"),
    })?;
    serde_json::from_str(&text).map_err(|e| SweepError::Input {
        origin: path.display().to_string(),
        line: None,
        message: e.to_string(),
    })
}

/// Collects the runs of `dirs` (all of the same spec); every run of the plan
/// must be present in one of them.
pub fn collect(dirs: &[&Path]) -> Result<Merged, SweepError> {
    let first = dirs.first().ok_or_else(|| SweepError::Input {
        origin: "sweep merge".into(),
        line: None,
        message: "no folders given".into(),
    })?;
    let plan = read_plan(first)?;
    for d in &dirs[1..] {
        if read_plan(d)? != plan {
            return Err(SweepError::Input {
                origin: d.display().to_string(),
                line: None,
                message: format!("holds another sweep than {}", first.display()),
            });
        }
    }
    let mut runs = Vec::with_capacity(plan.total);
    let mut missing = Vec::new();
    for index in 0..plan.total {
        let id = format!("{index:06}");
        match dirs
            .iter()
            .find_map(|d| read_run_file(&run_path(d, &id), &plan.spec_hash, index))
        {
            Some(r) => runs.push(r),
            None => missing.push(id),
        }
    }
    if !missing.is_empty() {
        return Err(SweepError::Input {
            origin: first.display().to_string(),
            line: None,
            message: format!(
                "{} of {} runs are missing (first: {}); run the missing shards first",
                missing.len(),
                plan.total,
                missing[..missing.len().min(5)].join(", ")
            ),
        });
    }
    Ok(Merged { plan, runs })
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

    /// Writes `results.csv` and `plan.json` into `out` (atomically).
    pub fn write(&self, out: &Path) -> Result<(), SweepError> {
        std::fs::create_dir_all(out).map_err(|source| SweepError::Io {
            path: out.display().to_string(),
            source,
        })?;
        for (name, bytes) in [
            ("results.csv", self.csv()),
            (
                "plan.json",
                serde_json::to_string_pretty(&self.plan)
                    .expect("plan serializes")
                    .into_bytes(),
            ),
        ] {
            let path = out.join(name);
            write_atomically(&path, &bytes).map_err(|source| SweepError::Io {
                path: path.display().to_string(),
                source,
            })?;
        }
        Ok(())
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
