//! `trustcov sweep SPEC.toml` and `trustcov sweep merge DIR... --out DIR`.

use crate::error::CliError;
use crate::stdout::outln;
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use trustcov::simulation::output::PendingFolder;
use trustcov::simulation::sweep::{self, folder, LoadedSpec, Plan, Shard, SweepError, SweepFolder};

/// `trustcov sweep`.
#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    merge: Option<SweepCommand>,
    /// The sweep file (base scenario, seeds, [grid] and/or [[case]]).
    spec: Option<PathBuf>,
    /// Output folder (default out/sweeps/SPEC-NAME).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Run only the runs with index % N == k - 1.
    #[arg(long, value_name = "k/N")]
    shard: Option<Shard>,
    /// Worker threads (default: all cores); every run is single-threaded.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

#[derive(Subcommand, Debug)]
enum SweepCommand {
    /// Merge the run files of sweep folders (shards) into one results.csv.
    Merge {
        /// The sweep folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output folder (a new folder, or an earlier merge's: never one of
        /// the sweep folders).
        #[arg(long)]
        out: PathBuf,
        /// Replace an existing output folder that trustcov did not write, or
        /// the merge of another sweep.
        #[arg(long)]
        force: bool,
    },
}

fn cli_err(e: SweepError) -> CliError {
    match e {
        SweepError::Input { .. } => CliError::Input(e.to_string()),
        SweepError::Io { .. } => CliError::Internal(e.to_string()),
    }
}

/// Runs `trustcov sweep`.
pub fn execute(args: SweepArgs) -> Result<(), CliError> {
    if let Some(SweepCommand::Merge { dirs, out, force }) = args.merge {
        return merge(&dirs, &out, force);
    }
    let spec_path = args
        .spec
        .ok_or_else(|| CliError::Input("give a sweep file: trustcov sweep SPEC.toml".into()))?;
    let spec = LoadedSpec::read(&spec_path).map_err(cli_err)?;
    let plan = Plan::new(spec).map_err(cli_err)?;
    let out = args.out.unwrap_or_else(|| {
        let stem = spec_path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "sweep".into());
        PathBuf::from("out").join("sweeps").join(stem)
    });
    let shard = args.shard.unwrap_or(Shard::ALL);
    // Checked and locked before the first run; held until the results are in.
    let folder = SweepFolder::open(&out, &plan.spec).map_err(cli_err)?;
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    if args.quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}")
            .expect("valid template"),
    );
    let done = sweep::execute(&plan, &folder, shard, args.threads, &|d, total| {
        bar.set_length(total as u64);
        bar.set_position(d as u64);
    })
    .map_err(cli_err)?;
    bar.finish_and_clear();
    outln!(
        "{}: {} runs in this shard, {} executed, {} already done",
        out.display(),
        done.in_shard,
        done.executed,
        done.skipped
    )?;
    if shard == Shard::ALL {
        let merged = sweep::collect(&[out.as_path()]).map_err(cli_err)?;
        let files = folder
            .install(|staging| write_results(&merged, staging))
            .map_err(cli_err)?;
        report(&merged, &out, &files)?;
    }
    Ok(())
}

/// `trustcov sweep merge DIR... --out OUT`: every input checked first, then
/// OUT written like `run`'s folders (checked, locked, installed whole).
fn merge(dirs: &[PathBuf], out: &Path, force: bool) -> Result<(), CliError> {
    let refs: Vec<&Path> = dirs.iter().map(|d| d.as_path()).collect();
    let merged = sweep::collect(&refs).map_err(cli_err)?;
    folder::check_merge_destination(out, &refs).map_err(cli_err)?;
    let marker = folder::merge_marker(&merged.plan);
    let pending = PendingFolder::begin(out, &marker, force)
        .map_err(folder::output_error)
        .map_err(cli_err)?;
    let staged = write_results(&merged, pending.path()).map_err(cli_err)?;
    let files: Vec<PathBuf> = staged
        .iter()
        .map(|p| out.join(p.strip_prefix(pending.path()).unwrap_or(p)))
        .collect();
    pending
        .commit()
        .map_err(folder::output_error)
        .map_err(cli_err)?;
    report(&merged, out, &files)?;
    Ok(())
}

/// Writes `results.csv`, `plan.json`, the figures and `report.html` into
/// `dir`; returns the files written.
fn write_results(merged: &sweep::Merged, dir: &Path) -> Result<Vec<PathBuf>, SweepError> {
    let mut files = merged.write(dir)?;
    let figures = trustcov_viz::sweep_figures::write_sweep_figures(merged, dir).map_err(|e| {
        SweepError::Io {
            path: dir.display().to_string(),
            source: std::io::Error::other(e.to_string()),
        }
    })?;
    files.extend(figures);
    Ok(files)
}

fn report(merged: &sweep::Merged, out: &Path, files: &[PathBuf]) -> Result<(), CliError> {
    outln!(
        "{}: {} runs merged; {}",
        out.join("results.csv").display(),
        merged.runs.len(),
        files
            .iter()
            .filter(|p| !p.ends_with("results.csv") && !p.ends_with("plan.json"))
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    )?;
    Ok(())
}
