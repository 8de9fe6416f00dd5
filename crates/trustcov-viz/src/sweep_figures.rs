//! Figures and report page of a merged sweep: box plots of the final sensing
//! cost and of the final `w - h` spread per configuration.

use crate::render::{save_figure, write_atomic, Figure};
use crate::report::{Report, ReportFigure, Table};
use crate::VizError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use trustcov::simulation::sweep::Merged;

/// Five-number summary of a sample: whiskers at the extreme values within
/// 1.5 IQR of the quartiles (Tukey).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxStats {
    /// Lower whisker.
    pub low: f64,
    /// First quartile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile.
    pub q3: f64,
    /// Upper whisker.
    pub high: f64,
}

fn quantile(sorted: &[f64], p: f64) -> f64 {
    let x = p * (sorted.len() - 1) as f64;
    let (i, f) = (x.floor() as usize, x - x.floor());
    if i + 1 < sorted.len() {
        sorted[i] * (1.0 - f) + sorted[i + 1] * f
    } else {
        sorted[i]
    }
}

impl BoxStats {
    /// The summary of the finite values of `v` (`None` when there are none).
    pub fn of(v: &[f64]) -> Option<BoxStats> {
        let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
        if s.is_empty() {
            return None;
        }
        s.sort_by(f64::total_cmp);
        let (q1, median, q3) = (quantile(&s, 0.25), quantile(&s, 0.5), quantile(&s, 0.75));
        let fence = 1.5 * (q3 - q1);
        let low = s.iter().copied().find(|&x| x >= q1 - fence).unwrap_or(q1);
        let high = s
            .iter()
            .rev()
            .copied()
            .find(|&x| x <= q3 + fence)
            .unwrap_or(q3);
        Some(BoxStats {
            low,
            q1,
            median,
            q3,
            high,
        })
    }
}

/// A box plot: one box per configuration, numbered from 1 (the report's
/// table names them).
pub struct BoxPlot {
    /// Y axis label.
    pub y_label: String,
    /// One summary per configuration.
    pub boxes: Vec<Option<BoxStats>>,
}

impl Figure for BoxPlot {
    fn size(&self) -> (u32, u32) {
        ((160 + 28 * self.boxes.len() as u32).clamp(480, 2400), 420)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        scale: f64,
    ) -> Result<(), String> {
        let stats: Vec<&BoxStats> = self.boxes.iter().flatten().collect();
        let lo = stats.iter().map(|b| b.low).fold(f64::INFINITY, f64::min);
        let hi = stats
            .iter()
            .map(|b| b.high)
            .fold(f64::NEG_INFINITY, f64::max);
        let (lo, hi) = if lo.is_finite() && hi.is_finite() {
            let pad = ((hi - lo) * 0.05).max(1e-9 * hi.abs().max(1.0));
            (lo - pad, hi + pad)
        } else {
            (0.0, 1.0)
        };
        let n = self.boxes.len().max(1);
        let k = scale;
        let mut chart = ChartBuilder::on(root)
            .margin((10.0 * k) as i32)
            .x_label_area_size((36.0 * k) as i32)
            .y_label_area_size((70.0 * k) as i32)
            .build_cartesian_2d(0.5f64..n as f64 + 0.5, lo..hi)
            .map_err(crate::render::de)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(n.min(40))
            .x_label_formatter(&|x| format!("{}", x.round() as i64))
            .y_label_formatter(&crate::figures::tick)
            .x_desc("configuration")
            .y_desc(self.y_label.as_str())
            .label_style(("sans-serif", (13.0 * k) as u32))
            .draw()
            .map_err(crate::render::de)?;
        let stroke = ShapeStyle::from(&BLACK).stroke_width((1.0 * k).max(1.0) as u32);
        for (i, b) in self.boxes.iter().enumerate() {
            let Some(b) = b else { continue };
            let x = (i + 1) as f64;
            let hw = 0.3;
            chart
                .draw_series([
                    Rectangle::new(
                        [(x - hw, b.q1), (x + hw, b.q3)],
                        RGBColor(160, 190, 230).filled(),
                    ),
                    Rectangle::new([(x - hw, b.q1), (x + hw, b.q3)], stroke),
                ])
                .map_err(crate::render::de)?;
            chart
                .draw_series([
                    PathElement::new(vec![(x - hw, b.median), (x + hw, b.median)], stroke),
                    PathElement::new(vec![(x, b.q3), (x, b.high)], stroke),
                    PathElement::new(vec![(x, b.q1), (x, b.low)], stroke),
                    PathElement::new(vec![(x - hw / 2.0, b.high), (x + hw / 2.0, b.high)], stroke),
                    PathElement::new(vec![(x - hw / 2.0, b.low), (x + hw / 2.0, b.low)], stroke),
                ])
                .map_err(crate::render::de)?;
        }
        Ok(())
    }
}

/// Writes `sweep_sensing_cost.{svg,png}`, `sweep_spread.{svg,png}` and
/// `report.html` into `out`; returns the files written.
pub fn write_sweep_figures(merged: &Merged, out: &Path) -> Result<Vec<PathBuf>, VizError> {
    crate::render::ensure_font();
    let mut files = Vec::new();
    let mut figures = Vec::new();
    let cost = merged.groups("sensing_cost");
    let spread = merged.groups("w_minus_h_spread");
    for (stem, title, groups) in [
        ("sweep_sensing_cost", "final sensing cost S", &cost),
        ("sweep_spread", "final w - h spread", &spread),
    ] {
        let fig = BoxPlot {
            y_label: title.to_string(),
            boxes: groups.iter().map(|(_, v)| BoxStats::of(v)).collect(),
        };
        let (paths, png) = save_figure(&fig, out, stem)?;
        figures.push(ReportFigure {
            title: title.to_string(),
            caption: format!("{title} per configuration (box: quartiles, line: median, whiskers: 1.5 IQR); configurations are numbered as in the table."),
            mime: "image/png",
            bytes: png,
            files: paths
                .iter()
                .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
                .collect(),
        });
        files.extend(paths);
    }
    let mut rows = Vec::new();
    for (i, ((label, c), (_, s))) in cost.iter().zip(&spread).enumerate() {
        let med = |v: &[f64]| {
            BoxStats::of(v)
                .map(|b| format!("{:.5}", b.median))
                .unwrap_or_default()
        };
        let mean = c.iter().sum::<f64>() / c.len() as f64;
        rows.push(vec![
            (i + 1).to_string(),
            label.clone(),
            c.len().to_string(),
            format!("{mean:.5}"),
            med(c),
            med(s),
        ]);
    }
    let report = Report {
        title: "trustcov sweep".into(),
        intro: vec![format!(
            "{} runs in {} configurations; one row per run in results.csv.",
            merged.runs.len(),
            cost.len()
        )],
        tables: vec![(
            "Configurations".into(),
            Table {
                header: [
                    "#",
                    "configuration",
                    "runs",
                    "mean S",
                    "median S",
                    "median spread",
                ]
                .map(String::from)
                .to_vec(),
                rows,
                note: None,
            },
        )],
        links: vec![("results.csv".into(), "results.csv".into())],
        figures,
        scenario_toml: None,
        provenance: crate::report::provenance(env!("CARGO_PKG_VERSION"), ""),
    };
    let path = out.join("report.html");
    write_atomic(&path, report.html().as_bytes())?;
    files.push(path);
    Ok(files)
}
