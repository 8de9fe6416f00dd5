//! Figures, animation and a self-contained HTML report for trustcov runs,
//! drawn from an output folder (`summary.json`, `trajectory.csv`,
//! `metrics.csv`) or a comparison folder (`compare.json` and one run folder
//! per law), after section 4 of the paper.
//!
//! A run folder gets
//!
//! | file | shows |
//! |---|---|
//! | `configuration.{svg,png}` | initial and final configurations side by side (Figs. 1, 8): power cells coloured by w with a colour bar, robots labelled 1-based, centroids, trajectories (final panel), ordinary Voronoi cells dashed over the final panel (Fig. 1), density contours when not uniform |
//! | `cost.{svg,png}` | W (eq. 4), the sensing cost S and H (eq. 2) over time (Figs. 5, 7, 9 left) |
//! | `weights.{svg,png}` | w_i over time: a coloured line per robot up to 12 robots, quantile bands beyond, highlighted robots on top (Figs. 5, 7 right) |
//! | `w_minus_h.{svg,png}` | w_i - h_i over time (Fig. 9 right) |
//! | `animation.gif` | cells and robots over the run, at most [`PlotOptions::max_frames`] frames, each with its own palette |
//! | `report.html` | scenario, summary tables and every figure, self-contained |
//!
//! Past [`MAX_VECTOR_CELLS`] robots the configuration is a PNG only, its
//! cells painted as pixels beside a zoom on a few hundred of them, and there
//! is no animation; per-robot curves are of the robots `trajectory.csv`
//! records (every robot, or a sample: then the bands say so).
//!
//! and a comparison folder gets `compare_configuration.{svg,png}` (fixed vs
//! adaptive final configurations, Figs. 4, 6), `compare_cost.{svg,png}` and
//! `report.html`, besides each run folder's own figures.

//!
//! Modules: `error` and `options`, `run_scene` (a run read back),
//! `run_figures`, `curves` (per-robot lines or bands), `animation` and
//! `gif_encode`, `run_report` and `report` (HTML), `compare_figures`,
//! `figures` (the drawing), `colormap`, `scene` (cells and density), `data`
//! (reading the files) and `render` (SVG/PNG output).

#![warn(missing_docs)]

mod animation;
mod colormap;
mod compare_figures;
mod curves;
mod data;
mod error;
mod figures;
mod format;
mod gif_encode;
mod options;
mod render;
mod report;
mod run_figures;
mod run_report;
mod run_scene;
mod scene;
pub mod sweep_figures;
pub mod testing;

pub use animation::frame_indices;
pub use colormap::{viridis, ColorScale};
pub use compare_figures::plot_compare_with;
pub use curves::{MAX_DISTINCT_CURVES, ROBOT_COLORS};
pub use data::{check_folder, read_run, Downtime, Frame, RunData};
pub use error::VizError;
pub use options::{default_highlight, PlotOptions, MAX_DETAILED_ROBOTS, MAX_VECTOR_CELLS};
pub use run_figures::plot_run_with;
pub use run_report::MAX_ROBOT_ROWS;
pub use scene::{density_field, power_cells, voronoi_cells};

use std::path::{Path, PathBuf};

/// Draws every figure and the report of one run's output folder with the
/// default options; returns the files written.
pub fn plot_run(dir: &Path) -> Result<Vec<PathBuf>, VizError> {
    plot_run_with(dir, &PlotOptions::default())
}

/// Draws the figures and the report of a `trustcov compare` folder, and of
/// each run in it, with the default options; returns the files written.
pub fn plot_compare(dir: &Path) -> Result<Vec<PathBuf>, VizError> {
    plot_compare_with(dir, &PlotOptions::default())
}

/// Plots `dir` as a comparison folder when it holds `compare.json`, else as a
/// run folder.
pub fn plot_dir(dir: &Path, options: &PlotOptions) -> Result<Vec<PathBuf>, VizError> {
    if dir.join("compare.json").is_file() {
        plot_compare_with(dir, options)
    } else if dir.is_dir() && !dir.join("summary.json").exists() {
        Err(VizError::Input {
            path: dir.to_path_buf(),
            message:
                "neither summary.json (a run folder) nor compare.json (a comparison folder) is here"
                    .into(),
        })
    } else {
        plot_run_with(dir, options)
    }
}
