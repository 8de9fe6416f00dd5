//! `trustcov plot DIR`: regenerate figures and report of an output folder.

use crate::error::CliError;
use crate::stdout::outln;
use std::path::PathBuf;
use trustcov::simulation::output::{check_recorded_files, FolderUpdate, OutputError};

/// Arguments of `trustcov plot`.
#[derive(clap::Args, Debug)]
pub struct PlotArgs {
    /// The output folder of `trustcov run` (summary.json, trajectory.csv,
    /// metrics.csv) or of `trustcov compare` (compare.json and one folder per
    /// law).
    pub dir: PathBuf,
    /// Do not write animation.gif.
    #[arg(long)]
    pub no_animation: bool,
    /// Do not overlay the ordinary Voronoi cells on the final configuration.
    #[arg(long)]
    pub no_voronoi: bool,
    /// Robots to highlight in the weights and w - h plots, 1-based as in the
    /// figures (e.g. `--highlight 2,3`); default: the robot whose health
    /// differs most from the others'.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = crate::args::robot)]
    pub highlight: Option<Vec<usize>>,
    /// Largest number of animation frames.
    #[arg(long, default_value_t = 100, allow_hyphen_values = true, value_parser = crate::args::frame_count)]
    pub max_frames: usize,
}

fn output_error(e: OutputError) -> CliError {
    if e.refused {
        CliError::Input(e.to_string())
    } else {
        CliError::Internal(e.to_string())
    }
}

fn viz_error(e: trustcov_viz::VizError) -> CliError {
    if e.is_input() {
        CliError::Input(e.to_string())
    } else {
        CliError::Internal(e.to_string())
    }
}

/// Runs `trustcov plot`. Every input (each run of a comparison included) is
/// read and checked, file digests too, before the first figure is drawn, and
/// the figures enter the folder only when all were written: a broken folder,
/// or a failure midway, leaves the folder as it was.
pub fn execute(args: PlotArgs) -> Result<(), CliError> {
    let highlight = args
        .highlight
        .map(|list| list.iter().map(|i| i - 1).collect());
    if args.max_frames < 2 {
        return Err(CliError::Input(format!(
            "--max-frames {}: need at least 2",
            args.max_frames
        )));
    }
    let options = trustcov_viz::PlotOptions {
        animation: !args.no_animation,
        voronoi_overlay: !args.no_voronoi,
        highlight,
        max_frames: args.max_frames,
        ..trustcov_viz::PlotOptions::default()
    };
    if !args.dir.is_dir() {
        // Missing, or not a folder: the viz crate's message names it.
        trustcov_viz::plot_dir(&args.dir, &options).map_err(viz_error)?;
        return Err(CliError::Input(format!(
            "{}: not a folder",
            args.dir.display()
        )));
    }
    check_recorded_files(&args.dir).map_err(output_error)?;
    trustcov_viz::check_folder(&args.dir).map_err(viz_error)?;
    // All or nothing: the figures are drawn into a mirror of the folder and
    // moved in only when every one was written.
    let update = FolderUpdate::begin(&args.dir).map_err(output_error)?;
    let mirror = update.path().display().to_string();
    let here = args.dir.display().to_string();
    let files =
        trustcov_viz::plot_dir(update.path(), &options).map_err(|e| match viz_error(e) {
            CliError::Input(m) => CliError::Input(m.replace(&mirror, &here)),
            CliError::Internal(m) => CliError::Internal(m.replace(&mirror, &here)),
            other => other,
        })?;
    let files = update.commit(&files).map_err(output_error)?;
    let report = files.iter().rev().find(|f| f.ends_with("report.html"));
    outln!("wrote {} files", files.len())?;
    if let Some(r) = report {
        outln!("report: {}", r.display())?;
    }
    Ok(())
}
