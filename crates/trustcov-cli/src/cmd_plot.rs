//! `trustcov plot DIR`: regenerate figures and report of an output folder.

use crate::error::CliError;
use std::path::PathBuf;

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
    #[arg(long, value_delimiter = ',')]
    pub highlight: Option<Vec<usize>>,
    /// Largest number of animation frames.
    #[arg(long, default_value_t = 100)]
    pub max_frames: usize,
}

/// Runs `trustcov plot`.
pub fn execute(args: PlotArgs) -> Result<(), CliError> {
    let highlight = match args.highlight {
        Some(list) => {
            if let Some(bad) = list.iter().find(|&&i| i == 0) {
                return Err(CliError::Input(format!(
                    "--highlight {bad}: robots are numbered from 1"
                )));
            }
            Some(list.iter().map(|i| i - 1).collect())
        }
        None => None,
    };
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
    let files = trustcov_viz::plot_dir(&args.dir, &options).map_err(|e| {
        if e.is_input() {
            CliError::Input(e.to_string())
        } else {
            CliError::Internal(e.to_string())
        }
    })?;
    let report = files.iter().rev().find(|f| f.ends_with("report.html"));
    println!("wrote {} files", files.len());
    if let Some(r) = report {
        println!("report: {}", r.display());
    }
    Ok(())
}
