//! The figures and the report of a comparison folder (`compare.json` and one
//! run folder per law): fixed vs adaptive final configurations (Figs. 4, 6),
//! the sensing cost per law, and a comparison table.

use crate::colormap::{self, ColorScale};
use crate::figures::{self, ConfigurationFigure, LineFigure, LinePanel, Panel, Series};
use crate::format::fmt;
use crate::render::{save_figure, write_atomic};
use crate::report::{Report, ReportFigure, Table};
use crate::run_report::scenario_description;
use crate::run_scene::{thin, RunScene};
use crate::{data, plot_run_with, PlotOptions, VizError, MAX_DETAILED_ROBOTS};
use std::path::{Path, PathBuf};
use trustcov::simulation::records::CompareSummary;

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
            let last = sc.data.frames.len().saturating_sub(1);
            sc.snapshot_panel(
                format!("{kind} (law '{}'), final", law_of(k)),
                &sc.data.summary.final_state,
                false,
                (sc.data.summary.n <= MAX_DETAILED_ROBOTS
                    && sc.data.robots.len() == sc.data.summary.n)
                    .then(|| sc.trails(last, 600)),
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
        down_label: None,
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
                bands: Vec::new(),
                series: series_of(&|r| r.sensing_cost),
            },
            LinePanel {
                title: format!("sensing cost S, t ≥ {} s (zoom)", figures::tick(&t_half)),
                x_desc: "t [s]".into(),
                y_desc: "sensing cost S".into(),
                bands: Vec::new(),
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
                    sc.data
                        .summary
                        .metrics
                        .convergence_text(sc.data.summary.law),
                ]
            })
            .collect(),
        note: None,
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
        provenance: crate::report::provenance(&cmp.trustcov_version, &cmp.command),
    };
    let path = dir.join("report.html");
    write_atomic(&path, report.html().as_bytes())?;
    written.push(path);
    Ok(written)
}
