//! Figures, animation and a self-contained HTML report for trustcov runs,
//! drawn from an output folder (`summary.json`, `trajectory.csv`,
//! `metrics.csv`) or a comparison folder (`compare.json` and one run folder
//! per law), after section 4 of the paper.
//!
//! A run folder gets
//!
//! | file | shows |
//! |---|---|
//! | `configuration.{svg,png}` | initial and final configurations side by side (Figs. 1, 8): power cells coloured by w with a colour bar, robots labelled 1-based, centroids, trajectories (final panel), ordinary Voronoi cells dashed over the final panel (Fig. 1), density shading when not uniform |
//! | `cost.{svg,png}` | W (eq. 4), the sensing cost S and H (eq. 2) over time (Figs. 5, 7, 9 left) |
//! | `weights.{svg,png}` | w_i over time, highlighted robots in colour (Figs. 5, 7 right) |
//! | `w_minus_h.{svg,png}` | w_i - h_i over time (Fig. 9 right) |
//! | `animation.gif` | cells and robots over the run, at most [`PlotOptions::max_frames`] frames |
//! | `report.html` | scenario, summary tables and every figure, self-contained |
//!
//! and a comparison folder gets `compare_configuration.{svg,png}` (fixed vs
//! adaptive final configurations, Figs. 4, 6), `compare_cost.{svg,png}` and
//! `report.html`, besides each run folder's own figures.

#![warn(missing_docs)]

mod animation;
mod colormap;
mod data;
mod figures;
mod render;
mod report;
mod scene;
pub mod sweep_figures;
pub mod testing;

pub use animation::frame_indices;
pub use colormap::{viridis, ColorScale};
pub use data::{read_run, Frame, RunData};
pub use scene::{density_field, power_cells, voronoi_cells};

use figures::{ConfigurationFigure, DensityGrid, LineFigure, LinePanel, Panel, Series};
use render::{save_figure, write_atomic};
use report::{Report, ReportFigure, Table};
use std::path::{Path, PathBuf};
use trustcov::simulation::records::{CompareSummary, Snapshot};
use trustcov::Vec2;

/// Why plotting failed.
#[derive(Debug, thiserror::Error)]
pub enum VizError {
    /// An input file or folder is missing or malformed (the user's to fix).
    #[error("{path}: {message}", path = path.display())]
    Input {
        /// The file or folder.
        path: PathBuf,
        /// What is wrong, with the line when there is one.
        message: String,
    },
    /// An output file could not be written.
    #[error("cannot write {path}: {message}", path = path.display())]
    Output {
        /// The file.
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// Drawing failed (a defect, not the input's fault).
    #[error("drawing failed: {0}")]
    Render(String),
}

impl VizError {
    /// True when the error is the input's fault (a CLI exits with code 2).
    pub fn is_input(&self) -> bool {
        matches!(self, VizError::Input { .. })
    }
}

/// Beyond this many robots the configuration figures drop what would clutter
/// them: index labels, trajectories and the ordinary-Voronoi overlay.
pub const MAX_DETAILED_ROBOTS: usize = 60;

/// Options of the figures.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotOptions {
    /// Write `animation.gif` (default true).
    pub animation: bool,
    /// Overlay the ordinary Voronoi cells, dashed, on the final configuration
    /// panel, as in Fig. 1 (default true).
    pub voronoi_overlay: bool,
    /// Robots (0-based) highlighted in the weights and w - h plots; `None`
    /// picks the robot whose health differs most from the others' (or, when
    /// all healths are equal, the one whose initial weight differs most).
    pub highlight: Option<Vec<usize>>,
    /// Upper bound on the animation's frames (default 100).
    pub max_frames: usize,
    /// Upper bound on the size of `animation.gif` in bytes (default 3 MB):
    /// when the frames do not fit, every other frame is dropped (first and
    /// last kept) until they do.
    pub max_animation_bytes: usize,
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            animation: true,
            voronoi_overlay: true,
            highlight: None,
            max_frames: 100,
            max_animation_bytes: 3_000_000,
        }
    }
}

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

/// The robots to highlight by default: the one whose health differs most
/// from the mean of the others; when all healths are equal, the one whose
/// initial weight does; none when those are equal too.
pub fn default_highlight(h: &[f64], w0: &[f64]) -> Vec<usize> {
    fn odd_one(v: &[f64]) -> Option<usize> {
        let n = v.len();
        if n < 2 {
            return None;
        }
        let total: f64 = v.iter().sum();
        let scale = v.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-12);
        let (mut best, mut arg) = (0.0, None);
        for (i, &x) in v.iter().enumerate() {
            let others = (total - x) / (n - 1) as f64;
            let d = (x - others).abs();
            if d > best && d > 1e-9 * scale {
                best = d;
                arg = Some(i);
            }
        }
        arg
    }
    odd_one(h).or_else(|| odd_one(w0)).into_iter().collect()
}

/// At most `max` items of `v`, evenly spread, first and last kept.
fn thin<T: Clone>(v: &[T], max: usize) -> Vec<T> {
    frame_indices(v.len(), max)
        .into_iter()
        .map(|i| v[i].clone())
        .collect()
}

fn fmt(v: f64) -> String {
    if v == 0.0 || (v.abs() >= 1e-3 && v.abs() < 1e5) {
        format!("{v:.4}")
    } else {
        format!("{v:.4e}")
    }
}

fn fmt_short(v: f64) -> String {
    let s = format!("{v:.2}");
    if s == "-0.00" {
        "0.00".into()
    } else {
        s
    }
}

/// Everything shared by a run's figures.
struct RunScene {
    data: RunData,
    density: Option<DensityGrid>,
    /// Why the density could not be drawn, when it could not.
    density_note: Option<String>,
}

impl RunScene {
    fn load(dir: &Path) -> Result<RunScene, VizError> {
        let data = read_run(dir)?;
        // The background is an aid, not a record: a density that cannot be
        // rebuilt here (say, a raster file that did not travel with the
        // folder) leaves the background blank and says so in the report.
        let (density, density_note) =
            match density_field(&data.summary.scenario_toml, &data.environment, Some(dir)) {
                Ok(field) => (
                    field.map(|f| DensityGrid::sample(&data.environment, &*f, 72)),
                    None,
                ),
                Err(m) => (None, Some(format!("The density is not shaded: {m}"))),
            };
        Ok(RunScene {
            data,
            density,
            density_note,
        })
    }

    fn snapshot_panel(
        &self,
        title: String,
        s: &Snapshot,
        voronoi: bool,
        trails: Option<Vec<Vec<Vec2>>>,
    ) -> Panel {
        let env = &self.data.environment;
        let p: Vec<Vec2> = s.p.iter().map(|&v| Vec2::from(v)).collect();
        let cells = power_cells(&p, &s.w, env);
        Panel {
            title,
            centroid: s.centroid.iter().map(|c| c.map(Vec2::from)).collect(),
            voronoi: voronoi.then(|| voronoi_cells(&p, env)),
            cells,
            p,
            w: s.w.clone(),
            trails,
        }
    }

    fn trails(&self, upto: usize, max_points: usize) -> Vec<Vec<Vec2>> {
        let frames = &self.data.frames[..=upto.min(self.data.frames.len() - 1)];
        let idx = frame_indices(frames.len(), max_points);
        (0..self.data.summary.n)
            .map(|i| idx.iter().map(|&k| frames[k].p[i]).collect())
            .collect()
    }
}

/// Draws every figure and the report of one run's output folder; returns the
/// files written.
pub fn plot_run_with(dir: &Path, options: &PlotOptions) -> Result<Vec<PathBuf>, VizError> {
    let scene = RunScene::load(dir)?;
    let s = &scene.data.summary;
    let n = s.n;
    if let Some(h) = &options.highlight {
        if let Some(&bad) = h.iter().find(|&&i| i >= n) {
            return Err(VizError::Input {
                path: dir.to_path_buf(),
                message: format!(
                    "highlighted robot {} does not exist (the run has {n} robots)",
                    bad + 1
                ),
            });
        }
    }
    let highlight = options
        .highlight
        .clone()
        .unwrap_or_else(|| default_highlight(&s.initial.h, &s.initial.w));
    let mut written = Vec::new();
    let mut figs = Vec::new();

    // Configuration: initial | final.
    let last = scene.data.frames.len() - 1;
    let panels = vec![
        scene.snapshot_panel(
            format!("initial, t = {} s", figures::tick(&s.initial.t)),
            &s.initial,
            false,
            None,
        ),
        scene.snapshot_panel(
            format!("final, t = {} s", figures::tick(&s.final_state.t)),
            &s.final_state,
            options.voronoi_overlay && n <= MAX_DETAILED_ROBOTS,
            // Trajectories while they stay legible.
            (n <= MAX_DETAILED_ROBOTS).then(|| scene.trails(last, 600)),
        ),
    ];
    let scale = ColorScale::spanning(s.initial.w.iter().chain(&s.final_state.w).copied());
    let fig = ConfigurationFigure {
        env: &scene.data.environment,
        density: scene.density.as_ref(),
        panels,
        scale,
        size: (1600, 860),
        text: 1.0,
        legend: true,
    };
    let (files, png) = save_figure(&fig, dir, "configuration")?;
    written.extend(files);
    let mut cap = format!(
        "Initial (left) and final (right) configurations, law '{}'. Power cells W_i (eq. 1) are coloured by trust weight w_i; robots are labelled 1..{n} (robot index + 1, as in the paper); red crosses are the cell centroids C_Wi.",
        s.law
    );
    if n <= MAX_DETAILED_ROBOTS {
        cap.push_str(" Grey lines on the right are the trajectories (circles: start).");
    }
    if options.voronoi_overlay && n <= MAX_DETAILED_ROBOTS {
        cap.push_str(" Dashed red: the ordinary Voronoi cells of the final positions (equal weights), as in Fig. 1.");
    }
    if scene.density.is_some() {
        cap.push_str(
            " The grey background is the density phi (darker = higher), seen through the cells.",
        );
    }
    figs.push(ReportFigure {
        title: "Configurations".into(),
        caption: cap,
        mime: "image/png",
        bytes: png,
        files: vec!["configuration.svg".into(), "configuration.png".into()],
    });

    // Cost over time.
    let m = thin(&scene.data.metrics, 2000);
    let cost = LineFigure {
        panels: vec![LinePanel {
            title: "cost over time".into(),
            x_desc: "t [s]".into(),
            y_desc: "cost".into(),
            series: vec![
                Series {
                    label: Some("H (eq. 2, ordinary Voronoi)".into()),
                    points: m.iter().map(|r| (r.t, r.cost_H)).collect(),
                    color: RGBA_GREY,
                    width: 2,
                    dashed: true,
                },
                Series {
                    label: Some("sensing cost S (true health)".into()),
                    points: m.iter().map(|r| (r.t, r.sensing_cost)).collect(),
                    color: figures::PALETTE[2],
                    width: 3,
                    dashed: false,
                },
                Series {
                    label: Some("W (eq. 4)".into()),
                    points: m.iter().map(|r| (r.t, r.cost_W)).collect(),
                    color: figures::BLUE,
                    width: 3,
                    dashed: false,
                },
            ],
        }],
        size: (1200, 800),
    };
    let (files, png) = save_figure(&cost, dir, "cost")?;
    written.extend(files);
    figs.push(ReportFigure { title: "Cost over time".into(), caption: "The cost W of eq. 4 (with the trust weights), the sensing cost S (eq. 4 with the true health h in place of w) and H of eq. 2 on the ordinary Voronoi cells, over time (Figs. 5, 7, 9 left).".into(), mime: "image/png", bytes: png, files: vec!["cost.svg".into(), "cost.png".into()] });

    // Weights and w - h over time.
    // At most ~200k points over all lines (1500 per line for small swarms).
    let frames = thin(&scene.data.frames, (200_000 / n.max(1)).clamp(100, 1500));
    let equal_health = s
        .initial
        .h
        .iter()
        .all(|&h| (h - s.initial.h[0]).abs() <= 1e-12);
    let per_robot = |f: &dyn Fn(&Frame, usize) -> f64| -> Vec<Series> {
        let mut series = Vec::new();
        let others: Vec<usize> = (0..n).filter(|i| !highlight.contains(i)).collect();
        for (k, &i) in others.iter().enumerate() {
            let label = (k == 0).then(|| {
                if highlight.is_empty() {
                    "robots 1..n".to_string()
                } else {
                    "others".to_string()
                }
            });
            series.push(Series {
                label,
                points: frames.iter().map(|fr| (fr.t, f(fr, i))).collect(),
                color: figures::BLUE,
                width: 2,
                dashed: false,
            });
        }
        for (k, &i) in highlight.iter().enumerate() {
            series.push(Series {
                label: Some(if equal_health {
                    format!("robot {} (w(0) = {})", i + 1, fmt_short(s.initial.w[i]))
                } else {
                    format!("robot {} (h = {})", i + 1, fmt_short(s.initial.h[i]))
                }),
                points: frames.iter().map(|fr| (fr.t, f(fr, i))).collect(),
                color: figures::PALETTE[k % figures::PALETTE.len()],
                width: 3,
                dashed: false,
            });
        }
        series
    };
    let weights = LineFigure {
        panels: vec![LinePanel {
            title: "trust weights over time".into(),
            x_desc: "t [s]".into(),
            y_desc: "trust weight w".into(),
            series: per_robot(&|fr, i| fr.w[i]),
        }],
        size: (1200, 800),
    };
    let (files, png) = save_figure(&weights, dir, "weights")?;
    written.extend(files);
    let hl: Vec<String> = highlight
        .iter()
        .map(|i| format!("robot {}", i + 1))
        .collect();
    let hl_text = if hl.is_empty() {
        "No robot is highlighted (all healths and initial weights are equal).".to_string()
    } else {
        format!(
            "Highlighted: {} (robot index + 1); the others in blue.",
            hl.join(", ")
        )
    };
    figs.push(ReportFigure {
        title: "Trust weights over time".into(),
        caption: format!(
            "Trust weights w_i over time, one line per robot (Figs. 5, 7 right). {hl_text}"
        ),
        mime: "image/png",
        bytes: png,
        files: vec!["weights.svg".into(), "weights.png".into()],
    });
    let wmh = LineFigure {
        panels: vec![LinePanel {
            title: "w - h over time".into(),
            x_desc: "t [s]".into(),
            y_desc: "w - h".into(),
            series: per_robot(&|fr, i| fr.w[i] - fr.h[i]),
        }],
        size: (1200, 800),
    };
    let (files, png) = save_figure(&wmh, dir, "w_minus_h")?;
    written.extend(files);
    figs.push(ReportFigure { title: "w - h over time".into(), caption: format!("w_i - h_i over time, one line per robot; Theorem 1 predicts a common value (Fig. 9 right). {hl_text}"), mime: "image/png", bytes: png, files: vec!["w_minus_h.svg".into(), "w_minus_h.png".into()] });

    if options.animation {
        let (gif, shown) = animate(&scene, options.max_frames, options.max_animation_bytes)?;
        let path = dir.join("animation.gif");
        write_atomic(&path, &gif)?;
        written.push(path);
        figs.push(ReportFigure { title: "Animation".into(), caption: format!("Power cells (coloured by w) and robots over the run, {shown} frames; robots labelled 1..{n}."), mime: "image/gif", bytes: gif, files: vec!["animation.gif".into()] });
    }

    let report = run_report(&scene, figs);
    let path = dir.join("report.html");
    write_atomic(&path, report.html().as_bytes())?;
    written.push(path);
    Ok(written)
}

const RGBA_GREY: plotters::style::RGBColor = plotters::style::RGBColor(110, 110, 110);

/// The animation GIF and its number of frames.
fn animate(
    scene: &RunScene,
    max_frames: usize,
    max_bytes: usize,
) -> Result<(Vec<u8>, usize), VizError> {
    let frames = &scene.data.frames;
    let idx = frame_indices(frames.len(), max_frames);
    let scale = ColorScale::spanning(frames.iter().flat_map(|f| f.w.iter().copied()));
    let size = (720, 600);
    // Frames are independent: render them in parallel, collected in order,
    // so the bytes do not depend on the thread count.
    use rayon::prelude::*;
    let rgb_frames = idx
        .par_iter()
        .map(|&k| {
            let f = &frames[k];
            let panel = Panel {
                title: format!("{}  ·  t = {:.1} s", scene.data.summary.scenario, f.t),
                p: f.p.clone(),
                w: f.w.clone(),
                centroid: f.centroid.clone(),
                cells: power_cells(&f.p, &f.w, &scene.data.environment),
                voronoi: None,
                trails: (scene.data.summary.n <= MAX_DETAILED_ROBOTS).then(|| scene.trails(k, 200)),
            };
            let fig = ConfigurationFigure {
                env: &scene.data.environment,
                density: scene.density.as_ref(),
                panels: vec![panel],
                scale,
                size,
                text: 0.75,
                legend: false,
            };
            render::render_rgb(&fig, 1).map_err(|m| VizError::Render(format!("animation: {m}")))
        })
        .collect::<Result<Vec<_>, VizError>>()?;
    let mut rgb_frames = rgb_frames;
    loop {
        // About eight seconds of animation, whatever the number of frames.
        let delay = (800 / rgb_frames.len().max(1)).clamp(4, 50) as u16;
        let gif = animation::encode_gif(&rgb_frames, size, delay)
            .map_err(|m| VizError::Render(format!("animation: {m}")))?;
        if gif.len() <= max_bytes || rgb_frames.len() <= 2 {
            return Ok((gif, rgb_frames.len()));
        }
        let last = rgb_frames.len() - 1;
        rgb_frames = rgb_frames
            .into_iter()
            .enumerate()
            .filter(|(k, _)| k % 2 == 0 || *k == last)
            .map(|(_, f)| f)
            .collect();
    }
}

fn scenario_description(toml_text: &str) -> Option<String> {
    let t: toml::Table = toml_text.parse().ok()?;
    t.get("description")
        .and_then(|v| v.as_str())
        .map(str::to_string)
}

fn run_report(scene: &RunScene, figures: Vec<ReportFigure>) -> Report {
    let s = &scene.data.summary;
    let m0 = &scene.data.metrics[0];
    let ml = scene.data.metrics.last().expect("metrics are not empty");
    let mut intro = Vec::new();
    if let Some(d) = scenario_description(&s.scenario_toml) {
        intro.push(d);
    }
    if let Some(note) = &scene.density_note {
        intro.push(note.clone());
    }
    intro.push(format!("{} robots, trust law '{}', dt = {} s, t_end = {} s, {} steps. Robots are numbered 1..{} as in the paper (robot index + 1).", s.n, s.law, s.dt, s.t_end, s.steps, s.n));
    let mt = &s.metrics;
    let summary = Table {
        header: vec!["quantity".into(), "initial".into(), "final".into()],
        rows: vec![
            vec![
                "cost W (eq. 4)".into(),
                fmt(mt.cost_W_initial),
                fmt(mt.cost_W_final),
            ],
            vec![
                "cost H (eq. 2)".into(),
                fmt(m0.cost_H),
                fmt(mt.cost_H_final),
            ],
            vec![
                "sensing cost S".into(),
                fmt(m0.sensing_cost),
                fmt(mt.sensing_cost_final),
            ],
            vec![
                "spread of w - h".into(),
                fmt(m0.w_minus_h_spread),
                fmt(mt.w_minus_h_spread_final),
            ],
            vec![
                "max |p_i - C_Wi|".into(),
                fmt(m0.max_centroid_distance),
                fmt(mt.max_centroid_distance_final),
            ],
            vec![
                "empty cells".into(),
                m0.empty_cells.to_string(),
                ml.empty_cells.to_string(),
            ],
            vec![
                "largest single-step increase of W".into(),
                "".into(),
                fmt(mt.cost_W_max_increase),
            ],
            vec![
                "steps with an empty cell".into(),
                "".into(),
                mt.empty_cell_steps.to_string(),
            ],
            vec![
                "converged".into(),
                "".into(),
                if mt.converged {
                    "yes".into()
                } else {
                    "no".into()
                },
            ],
        ],
    };
    let (i0, fl) = (&s.initial, &s.final_state);
    let robots = Table {
        header: [
            "robot",
            "h",
            "initial w",
            "final w",
            "final w - h",
            "final mass",
            "final area",
        ]
        .iter()
        .map(|x| x.to_string())
        .collect(),
        rows: (0..s.n)
            .map(|i| {
                vec![
                    (i + 1).to_string(),
                    fmt(i0.h[i]),
                    fmt(i0.w[i]),
                    fmt(fl.w[i]),
                    fmt(fl.w_minus_h[i]),
                    fmt(fl.mass[i]),
                    fmt(fl.area[i]),
                ]
            })
            .collect(),
    };
    Report {
        title: format!("trustcov run: {}", s.scenario),
        intro,
        tables: vec![("Summary".into(), summary), ("Robots".into(), robots)],
        links: Vec::new(),
        figures,
        scenario_toml: Some(s.scenario_toml.clone()),
    }
}

/// Draws the figures and the report of a `trustcov compare` folder, and of
/// each run in it; returns the files written.
pub fn plot_compare_with(dir: &Path, options: &PlotOptions) -> Result<Vec<PathBuf>, VizError> {
    let cmp: CompareSummary = data::read_compare(dir)?;
    let mut written = Vec::new();
    let mut scenes = Vec::new();
    for run in &cmp.runs {
        let sub = dir.join(&run.dir);
        written.extend(plot_run_with(&sub, options)?);
        scenes.push(RunScene::load(&sub)?);
    }
    let law_of = |k: usize| cmp.runs[k].law.as_str();
    let fixed = (0..cmp.runs.len()).find(|&k| law_of(k) == "fixed");
    let adaptive = (0..cmp.runs.len()).find(|&k| law_of(k) != "fixed" && law_of(k) != "oracle");
    let pair: Vec<usize> = match (fixed, adaptive) {
        (Some(f), Some(a)) => vec![f, a],
        _ => (0..cmp.runs.len().min(2)).collect(),
    };
    let mut figs = Vec::new();
    let panels: Vec<Panel> = pair
        .iter()
        .map(|&k| {
            let sc = &scenes[k];
            let kind = match law_of(k) {
                "fixed" => "fixed weights",
                "oracle" => "oracle weights",
                _ => "adaptive weights",
            };
            let last = sc.data.frames.len() - 1;
            sc.snapshot_panel(
                format!("{kind} (law '{}'), final", law_of(k)),
                &sc.data.summary.final_state,
                false,
                (sc.data.summary.n <= MAX_DETAILED_ROBOTS).then(|| sc.trails(last, 600)),
            )
        })
        .collect();
    let scale = ColorScale::spanning(panels.iter().flat_map(|p| p.w.iter().copied()));
    let fig = ConfigurationFigure {
        env: &scenes[pair[0]].data.environment,
        density: scenes[pair[0]].density.as_ref(),
        panels,
        scale,
        size: (1600, 860),
        text: 1.0,
        legend: true,
    };
    let (files, png) = save_figure(&fig, dir, "compare_configuration")?;
    written.extend(files);
    figs.push(ReportFigure { title: "Final configurations: fixed vs adaptive".into(), caption: "Final configurations without (left) and with (right) adaptive trust weights (Figs. 4, 6); cells coloured by w on a common scale, robots labelled 1-based, red crosses the centroids, grey lines the trajectories.".into(), mime: "image/png", bytes: png, files: vec!["compare_configuration.svg".into(), "compare_configuration.png".into()] });

    let series_of = |f: &dyn Fn(&trustcov::simulation::records::MetricsRow) -> f64| -> Vec<Series> {
        let mut series: Vec<(bool, Series)> = scenes
            .iter()
            .enumerate()
            .map(|(k, sc)| {
                let m = thin(&sc.data.metrics, 2000);
                // The oracle is the reference: a wide, light line drawn
                // first, so that a law that matches it stays visible on top.
                let oracle = law_of(k) == "oracle";
                let color = if k == 0 {
                    figures::BLUE
                } else {
                    figures::PALETTE[(k - 1) % figures::PALETTE.len()]
                };
                (
                    !oracle,
                    Series {
                        label: Some(format!("law '{}'", law_of(k))),
                        points: m.iter().map(|r| (r.t, f(r))).collect(),
                        color: if oracle {
                            colormap::lighten(color, 0.45)
                        } else {
                            color
                        },
                        width: if oracle { 7 } else { 3 },
                        dashed: false,
                    },
                )
            })
            .collect();
        series.sort_by_key(|(on_top, _)| *on_top);
        series.into_iter().map(|(_, s)| s).collect()
    };
    let t_end = scenes
        .iter()
        .filter_map(|sc| sc.data.metrics.last())
        .map(|r| r.t)
        .fold(0.0, f64::max);
    let t_half = 0.5 * t_end;
    let mut zoom = series_of(&|r| r.sensing_cost);
    for s in &mut zoom {
        s.points.retain(|p| p.0 >= t_half);
    }
    let cost = LineFigure {
        panels: vec![
            LinePanel {
                title: "sensing cost S (true health)".into(),
                x_desc: "t [s]".into(),
                y_desc: "sensing cost S".into(),
                series: series_of(&|r| r.sensing_cost),
            },
            LinePanel {
                title: format!("sensing cost S, t ≥ {} s (zoom)", figures::tick(&t_half)),
                x_desc: "t [s]".into(),
                y_desc: "sensing cost S".into(),
                series: zoom,
            },
        ],
        size: (1800, 760),
    };
    let (files, png) = save_figure(&cost, dir, "compare_cost")?;
    written.extend(files);
    figs.push(ReportFigure { title: "Costs per law".into(), caption: "The sensing cost S, measured with the robots' true health, over time, one line per trust law (the oracle, which knows the health, wide and light beneath the others): the whole run (left) and its second half, zoomed (right). Each law's own cost W is in its report.".into(), mime: "image/png", bytes: png, files: vec!["compare_cost.svg".into(), "compare_cost.png".into()] });

    let table = Table {
        header: [
            "law",
            "final sensing cost S",
            "final W",
            "final spread of w - h",
            "converged",
        ]
        .iter()
        .map(|x| x.to_string())
        .collect(),
        rows: cmp
            .runs
            .iter()
            .zip(&scenes)
            .map(|(r, sc)| {
                vec![
                    r.law.clone(),
                    fmt(r.sensing_cost_final),
                    fmt(r.cost_W_final),
                    fmt(r.w_minus_h_spread_final),
                    if sc.data.summary.metrics.converged {
                        "yes".into()
                    } else {
                        "no".into()
                    },
                ]
            })
            .collect(),
    };
    let first = &scenes[0].data.summary;
    let mut intro = Vec::new();
    if let Some(d) = scenario_description(&first.scenario_toml) {
        intro.push(d);
    }
    intro.push(format!(
        "{} robots, {} trust laws compared. Each law's own report is linked below.",
        first.n,
        cmp.runs.len()
    ));
    let report = Report {
        title: format!("trustcov compare: {}", cmp.scenario),
        intro,
        tables: vec![("Comparison".into(), table)],
        links: cmp
            .runs
            .iter()
            .map(|r| {
                (
                    format!("{}/report.html", r.dir),
                    format!("law '{}': report", r.law),
                )
            })
            .collect(),
        figures: figs,
        scenario_toml: Some(first.scenario_toml.clone()),
    };
    let path = dir.join("report.html");
    write_atomic(&path, report.html().as_bytes())?;
    written.push(path);
    Ok(written)
}
