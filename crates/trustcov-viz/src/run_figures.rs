//! The figures of one run folder: configurations, costs and per-robot curves,
//! then the animation and the report.

use crate::animation::animate;
use crate::colormap::ColorScale;
use crate::curves::{quantile, CurveSpec, MAX_DISTINCT_CURVES};
use crate::figures::{self, ConfigurationFigure, LineFigure, LinePanel, Series};
use crate::format::fmt_short;
use crate::render::{save_figure, save_png, write_atomic};
use crate::report::ReportFigure;
use crate::run_report::run_report;
use crate::run_scene::{thin, RunScene};
use crate::{
    default_highlight, Frame, PlotOptions, VizError, MAX_DETAILED_ROBOTS, MAX_VECTOR_CELLS,
};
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
    // Highlighted robots by their place in the frames (the recorded robots).
    let robots = &scene.data.robots;
    let highlight: Vec<usize> = match &options.highlight {
        Some(h) => h
            .iter()
            .map(|&i| {
                robots.binary_search(&i).map_err(|_| VizError::Input {
                    path: dir.to_path_buf(),
                    message: format!(
                        "highlighted robot {} is not among the {} robots trajectory.csv records",
                        i + 1,
                        robots.len()
                    ),
                })
            })
            .collect::<Result<_, _>>()?,
        None => match scene.data.frames.first() {
            Some(f0) if robots.len() < n || s.initial.has_no_robots() => {
                default_highlight(&f0.h, &f0.w)
            }
            Some(_) => default_highlight(&s.initial.h, &s.initial.w),
            None => Vec::new(),
        },
    };
    let mut written = Vec::new();
    let mut figs = Vec::new();
    let config = if n > MAX_VECTOR_CELLS {
        raster_configuration(&scene, dir, &mut written)?
    } else {
        configuration(&scene, options, dir, &mut written)?
    };
    figs.push(config);
    figs.push(cost(&scene, dir, &mut written)?);
    if !robots.is_empty() {
        figs.extend(per_robot_curves(&scene, &highlight, dir, &mut written)?);
    }
    if options.animation && n <= MAX_VECTOR_CELLS && robots.len() == n {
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
    let last = scene.data.frames.len().saturating_sub(1);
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
            // Trajectories while they stay legible (of every robot).
            (detailed && scene.data.robots.len() == n).then(|| scene.trails(last, 600)),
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
        down_label: scene.crash_label(),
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
    cap.push_str(&crash_caption(scene));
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

/// `configuration.png` of a large swarm: the final power cells painted as
/// pixels over the whole environment (the initial ones too when the summary
/// holds them), and a zoom on a few hundred final cells drawn as polygons.
fn raster_configuration(
    scene: &RunScene,
    dir: &Path,
    written: &mut Vec<PathBuf>,
) -> Result<ReportFigure, VizError> {
    let s = &scene.data.summary;
    let n = s.n;
    let mut panels = Vec::new();
    // The initial state: in the summary (written by older versions), or
    // rebuilt from the scenario.
    let initial = if s.initial.has_no_robots() {
        scene.initial_from_scenario()
    } else {
        Some(s.initial.clone())
    };
    let with_initial = initial.is_some();
    if let Some(i0) = &initial {
        let title = format!("initial, t = {} s", figures::tick(&i0.t));
        panels.push(scene.raster_panels(&title, i0).0);
    }
    let title = format!("final, t = {} s", figures::tick(&s.final_state.t));
    let (whole, zoom, (lo, hi)) = scene.raster_panels(&title, &s.final_state);
    let shown = zoom.p.len();
    panels.push(whole);
    panels.push(zoom);
    let w0: &[f64] = initial.as_ref().map_or(&[], |i| &i.w);
    let scale = central_scale(w0.iter().chain(&s.final_state.w).copied());
    let fig = ConfigurationFigure {
        env: &scene.data.environment,
        density: scene.density.as_ref(),
        size: (if with_initial { 2300 } else { 1600 }, 860),
        panels,
        scale,
        text: 1.0,
        legend: true,
        down_label: scene.crash_label(),
    };
    let (file, png) = save_png(&fig, dir, "configuration")?;
    written.push(file);
    let mut cap = format!(
        "Final configuration of the {n} robots, law '{}'{}: each pixel takes the colour of the trust weight w_i of the power cell W_i (eq. 1) holding its centre (a cell smaller than a pixel may not show; the cells are recomputed from the final positions and weights in {}). Right: the {shown} cells of the robots nearest the centre of Q, drawn whole (x in [{}, {}], y in [{}, {}]), with the robots (black) and the cell centroids C_Wi (red crosses). The colour bar spans the 1-99 % range of the weights (robots beyond it take its end colours), so that a few outliers do not wash the map out. With more than {MAX_VECTOR_CELLS} robots this figure is a PNG only (no SVG, no animation).",
        s.law,
        if with_initial {
            ", initial on the left (rebuilt from the scenario in summary.json when the summary does not hold it)"
        } else {
            ""
        },
        if s.final_state.robots_file.is_some() { "final_state.csv" } else { "summary.json" },
        figures::tick(&lo.x),
        figures::tick(&hi.x),
        figures::tick(&lo.y),
        figures::tick(&hi.y),
    );
    cap.push_str(&crash_caption(scene));
    if let Some(grid) = &scene.density {
        cap.push_str(&format!(
            " Grey lines with a white edge are contours of the density phi at {} levels (darker = higher).",
            grid.contours.len()
        ));
    }
    Ok(ReportFigure {
        title: "Configuration".into(),
        caption: cap,
        mime: "image/png",
        bytes: png,
        files: vec!["configuration.png".into()],
    })
}

/// The caption's sentence on a swarm run's crashed robots (empty when none
/// crashed for good): when, and how the figure shows them.
fn crash_caption(scene: &RunScene) -> String {
    let crashes = scene.data.downtime.crashes();
    if crashes.is_empty() {
        return String::new();
    }
    let each: Vec<String> = crashes
        .iter()
        .map(|&(i, t)| format!("robot {} crashed at t = {} s", i + 1, figures::tick(&t)))
        .collect();
    format!(
        " In this swarm run {} (summary.json, swarm.robots): from then on a crashed robot has no cell, a black cross marks its last position, and the cells are those of the robots still running.",
        each.join(", ")
    )
}

/// The colour scale of a large swarm's weights: their 1 % and 99 %
/// quantiles (the robots beyond take the end colours), or the widened span
/// of [`ColorScale::spanning`] when those are (nearly) equal.
fn central_scale(values: impl Iterator<Item = f64>) -> ColorScale {
    let mut v: Vec<f64> = values.filter(|v| v.is_finite()).collect();
    if v.is_empty() {
        return ColorScale::spanning(v);
    }
    v.sort_unstable_by(f64::total_cmp);
    let (lo, hi) = (quantile(&v, 0.01), quantile(&v, 0.99));
    if hi - lo > 1e-9 * lo.abs().max(hi.abs()).max(1e-300) {
        ColorScale { lo, hi }
    } else {
        ColorScale::spanning(v)
    }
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
    let ids = &scene.data.robots;
    // The curves are of the recorded robots: every robot, or a sample.
    let n = ids.len();
    let sampled = n < s.n;
    // At most ~200k points over all lines (1500 per line for small swarms).
    let frames = thin(&scene.data.frames, (200_000 / n.max(1)).clamp(100, 1500));
    // Initial health and weight by place in the frames (the first frame is
    // the initial state of the recorded robots).
    let (h0, w0) = match frames.first() {
        Some(f) if sampled || s.initial.has_no_robots() => (f.h.clone(), f.w.clone()),
        _ => (s.initial.h.clone(), s.initial.w.clone()),
    };
    let equal_health = h0.iter().all(|&h| (h - h0[0]).abs() <= 1e-12);
    let label = |i: usize| {
        if equal_health {
            format!("robot {} (w(0) = {})", ids[i] + 1, fmt_short(w0[i]))
        } else {
            format!("robot {} (h = {})", ids[i] + 1, fmt_short(h0[i]))
        }
    };
    let hl: Vec<String> = highlight
        .iter()
        .map(|&i| format!("robot {}", ids[i] + 1))
        .collect();
    let how = if sampled && n > MAX_DISTINCT_CURVES {
        format!(
            "trajectory.csv records a sample of {n} of the {} robots (evenly spaced indices, `[output] trajectory`), so the curves are of the sample: the median (dark blue), the 25-75 % and 5-95 % bands and the smallest and largest value over the sampled robots at each time",
            s.n
        )
    } else if n <= MAX_DISTINCT_CURVES {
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
            robot_ids: ids,
            swarm: s.n,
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
