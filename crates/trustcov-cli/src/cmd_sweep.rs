//! `trustcov sweep SPEC.toml` and `trustcov sweep merge DIR... --out DIR`.

use crate::error::CliError;
use crate::stdout::outln;
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use trustcov::simulation::sweep::{self, LoadedSpec, Plan, Shard, SweepError};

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
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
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
    if let Some(SweepCommand::Merge { dirs, out }) = args.merge {
        let refs: Vec<&Path> = dirs.iter().map(|d| d.as_path()).collect();
        let merged = sweep::collect(&refs).map_err(cli_err)?;
        finish(&merged, &out)?;
        return Ok(());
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
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    if args.quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, ETA {eta}")
            .expect("valid template"),
    );
    let done = sweep::execute(&plan, &out, shard, args.threads, &|d, total| {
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
        finish(&merged, &out)?;
    }
    Ok(())
}

fn finish(merged: &sweep::Merged, out: &Path) -> Result<(), CliError> {
    merged.write(out).map_err(cli_err)?;
    let figures = trustcov_viz::sweep_figures::write_sweep_figures(merged, out)
        .map_err(|e| CliError::Internal(e.to_string()))?;
    outln!(
        "{}: {} runs merged; {}",
        out.join("results.csv").display(),
        merged.runs.len(),
        figures
            .iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    )?;
    Ok(())
}
