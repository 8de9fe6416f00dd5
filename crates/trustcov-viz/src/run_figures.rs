//! The figures of one run folder: configurations, costs and per-robot curves,
//! then the animation and the report.

use crate::animation::animate;
use crate::colormap::ColorScale;
use crate::curves::{CurveSpec, MAX_DISTINCT_CURVES};
use crate::figures::{self, ConfigurationFigure, LineFigure, LinePanel, Series};
use crate::format::fmt_short;
use crate::render::{save_figure, write_atomic};
use crate::report::ReportFigure;
use crate::run_report::run_report;
use crate::run_scene::{thin, RunScene};
use crate::{default_highlight, Frame, PlotOptions, VizError, MAX_DETAILED_ROBOTS};
use plotters::style::RGBColor;
use std::path::{Path, PathBuf};

/// Grey of the dashed H line.
const GREY: RGBColor = RGBColor(110, 110, 110);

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
    for fig in [
        configuration(&scene, options, dir, &mut written)?,
        cost(&scene, dir, &mut written)?,
    ] {
        figs.push(fig);
    }
    figs.extend(per_robot_curves(&scene, &highlight, dir, &mut written)?);
    if options.animation {
        let (gif, shown) = animate(&scene, options.max_frames, options.max_animation_bytes)?;
        let path = dir.join("animation.gif");
        write_atomic(&path, &gif)?;
        written.push(path);
        figs.push(ReportFigure {
            title: "Animation".into(),
            caption: format!(
                "Power cells (coloured by w) and robots over the run, {shown} frames; robots labelled 1..{n}."
            ),
            mime: "image/gif",
            bytes: gif,
            files: vec!["animation.gif".into()],
        });
    }
    let report = run_report(&scene, figs);
    let path = dir.join("report.html");
    write_atomic(&path, report.html().as_bytes())?;
    written.push(path);
    Ok(written)
}

/// `configuration.{svg,png}`: initial | final.
fn configuration(
    scene: &RunScene,
    options: &PlotOptions,
    dir: &Path,
    written: &mut Vec<PathBuf>,
) -> Result<ReportFigure, VizError> {
    let s = &scene.data.summary;
    let n = s.n;
    let detailed = n <= MAX_DETAILED_ROBOTS;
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
            options.voronoi_overlay && detailed,
            // Trajectories while they stay legible.
            detailed.then(|| scene.trails(last, 600)),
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
    if detailed {
        cap.push_str(" Grey lines on the right are the trajectories (circles: start).");
    }
    if options.voronoi_overlay && detailed {
        cap.push_str(" Dashed red: the ordinary Voronoi cells of the final positions (equal weights), as in Fig. 1.");
    }
    if let Some(grid) = &scene.density {
        cap.push_str(&format!(
            " Grey lines with a white edge are contours of the density phi at {} levels evenly spaced between its smallest and largest value (darker = higher); the cells are not tinted by it, so their colours read on the colour bar.",
            grid.contours.len()
        ));
    }
    Ok(ReportFigure {
        title: "Configurations".into(),
        caption: cap,
        mime: "image/png",
        bytes: png,
        files: vec!["configuration.svg".into(), "configuration.png".into()],
    })
}

/// `cost.{svg,png}`: W, S and H over time.
fn cost(
    scene: &RunScene,
    dir: &Path,
    written: &mut Vec<PathBuf>,
) -> Result<ReportFigure, VizError> {
    let m = thin(&scene.data.metrics, 2000);
    let line = |label: &str,
                f: &dyn Fn(&trustcov::simulation::records::MetricsRow) -> f64,
                color,
                width,
                dashed| Series {
        label: Some(label.into()),
        points: m.iter().map(|r| (r.t, f(r))).collect(),
        color,
        width,
        dashed,
    };
    let fig = LineFigure {
        panels: vec![LinePanel {
            title: "cost over time".into(),
            x_desc: "t [s]".into(),
            y_desc: "cost".into(),
            bands: Vec::new(),
            series: vec![
                line("H (eq. 2, ordinary Voronoi)", &|r| r.cost_H, GREY, 2, true),
                line(
                    "sensing cost S (true health)",
                    &|r| r.sensing_cost,
                    figures::PALETTE[2],
                    3,
                    false,
                ),
                line("W (eq. 4)", &|r| r.cost_W, figures::BLUE, 3, false),
            ],
        }],
        size: (1200, 800),
    };
    let (files, png) = save_figure(&fig, dir, "cost")?;
    written.extend(files);
    Ok(ReportFigure {
        title: "Cost over time".into(),
        caption: "The cost W of eq. 4 (with the trust weights), the sensing cost S (eq. 4 with the true health h in place of w) and H of eq. 2 on the ordinary Voronoi cells, over time (Figs. 5, 7, 9 left).".into(),
        mime: "image/png",
        bytes: png,
        files: vec!["cost.svg".into(), "cost.png".into()],
    })
}

/// `weights.{svg,png}` and `w_minus_h.{svg,png}`.
fn per_robot_curves(
    scene: &RunScene,
    highlight: &[usize],
    dir: &Path,
    written: &mut Vec<PathBuf>,
) -> Result<Vec<ReportFigure>, VizError> {
    let s = &scene.data.summary;
    let n = s.n;
    // At most ~200k points over all lines (1500 per line for small swarms).
    let frames = thin(&scene.data.frames, (200_000 / n.max(1)).clamp(100, 1500));
    let equal_health = s
        .initial
        .h
        .iter()
        .all(|&h| (h - s.initial.h[0]).abs() <= 1e-12);
    let label = |i: usize| {
        if equal_health {
            format!("robot {} (w(0) = {})", i + 1, fmt_short(s.initial.w[i]))
        } else {
            format!("robot {} (h = {})", i + 1, fmt_short(s.initial.h[i]))
        }
    };
    let hl: Vec<String> = highlight
        .iter()
        .map(|i| format!("robot {}", i + 1))
        .collect();
    let how = if n <= MAX_DISTINCT_CURVES {
        "one line per robot, in its own colour, labelled as in the configuration figures (robot index + 1)".to_string()
    } else {
        format!(
            "for {n} robots the lines would merge into a block: the median (dark blue), the 25-75 % and 5-95 % bands and the smallest and largest value over the robots at each time"
        )
    };
    let hl_text = if hl.is_empty() {
        "No robot is highlighted (all healths and initial weights are equal).".to_string()
    } else if n <= MAX_DISTINCT_CURVES {
        format!("Highlighted (thick): {}.", hl.join(", "))
    } else {
        format!(
            "Highlighted, as lines of their own: {} (the bands are over the others).",
            hl.join(", ")
        )
    };
    let mut figs = Vec::new();
    let quantities = [
        Quantity {
            stem: "weights",
            heading: "Trust weights over time",
            title: "trust weights over time",
            y_desc: "trust weight w",
            value: &|f, i| f.w[i],
            what: "Trust weights w_i over time (Figs. 5, 7 right)",
        },
        Quantity {
            stem: "w_minus_h",
            heading: "w - h over time",
            title: "w - h over time",
            y_desc: "w - h",
            value: &|f, i| f.w[i] - f.h[i],
            what: "w_i - h_i over time; Theorem 1 predicts a common value (Fig. 9 right)",
        },
    ];
    for q in quantities {
        let spec = CurveSpec {
            title: q.title,
            y_desc: q.y_desc,
            n,
            frames: &frames,
            highlight,
            highlight_label: &label,
            value: q.value,
        };
        let fig = LineFigure {
            panels: vec![spec.panel()],
            size: (1200, 800),
        };
        let (files, png) = save_figure(&fig, dir, q.stem)?;
        written.extend(files);
        figs.push(ReportFigure {
            title: q.heading.into(),
            caption: format!("{}: {how}. {hl_text}", q.what),
            mime: "image/png",
            bytes: png,
            files: vec![format!("{}.svg", q.stem), format!("{}.png", q.stem)],
        });
    }
    Ok(figs)
}

/// One per-robot quantity plotted over time.
struct Quantity<'a> {
    /// File stem.
    stem: &'a str,
    /// Heading in the report.
    heading: &'a str,
    /// Panel title.
    title: &'a str,
    /// y axis label.
    y_desc: &'a str,
    /// The value of robot `i` at a recorded step.
    value: &'a dyn Fn(&Frame, usize) -> f64,
    /// What the figure shows, for the caption.
    what: &'a str,
}
