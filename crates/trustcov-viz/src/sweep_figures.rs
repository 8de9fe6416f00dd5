//! Figures and report page of a merged sweep: box plots of the final sensing
//! cost and of the final `w - h` spread per configuration.

use crate::render::{save_figure, write_atomic, Figure};
use crate::report::{Report, ReportFigure, Table};
use crate::VizError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::{Path, PathBuf};
use trustcov::simulation::sweep::Merged;

/// A box plot's summary of a sample (Tukey's box plot, as matplotlib draws
/// it): quartiles by linear interpolation between order statistics, whiskers
/// to the most extreme value within 1.5 IQR of the box (never inside the
/// box), and every value beyond the whiskers an outlier.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxStats {
    /// Lower whisker end: the smallest value `>= q1 - 1.5 IQR`, at most `q1`.
    pub low: f64,
    /// First quartile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile.
    pub q3: f64,
    /// Upper whisker end: the largest value `<= q3 + 1.5 IQR`, at least `q3`.
    pub high: f64,
    /// The values below `low` or above `high`, ascending.
    pub outliers: Vec<f64>,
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
        // With no value between a quartile and its fence the whisker has
        // length zero: it ends at the box, not inside it.
        let low = s
            .iter()
            .copied()
            .find(|&x| x >= q1 - fence)
            .map_or(q1, |x| x.min(q1));
        let high = s
            .iter()
            .rev()
            .copied()
            .find(|&x| x <= q3 + fence)
            .map_or(q3, |x| x.max(q3));
        let outliers = s.iter().copied().filter(|&x| x < low || x > high).collect();
        Some(BoxStats {
            low,
            q1,
            median,
            q3,
            high,
            outliers,
        })
    }

    /// The smallest and largest value drawn (whisker ends and outliers).
    fn extent(&self) -> (f64, f64) {
        let lo = self.outliers.first().map_or(self.low, |&o| o.min(self.low));
        let hi = self
            .outliers
            .last()
            .map_or(self.high, |&o| o.max(self.high));
        (lo, hi)
    }
}

/// A box plot: one box per configuration, named under the x axis.
pub struct BoxPlot {
    /// Y axis label.
    pub y_label: String,
    /// X axis label (what the configuration names list).
    pub x_label: String,
    /// One name per configuration.
    pub labels: Vec<String>,
    /// One summary per configuration.
    pub boxes: Vec<Option<BoxStats>>,
}

/// Pixels per character of the tick labels (13 px DejaVu Sans, generous).
const CHAR_PX: f64 = 7.5;

impl BoxPlot {
    /// The figure's width: 40 px per box, within [480, 2400].
    fn width(&self) -> u32 {
        (160 + 40 * self.boxes.len() as u32).clamp(480, 2400)
    }

    /// The lines of every name: its values, one per line.
    fn label_lines(&self) -> Vec<Vec<&str>> {
        self.labels
            .iter()
            .map(|l| l.split(", ").collect())
            .collect()
    }

    /// The longest name on one line, in pixels.
    fn longest_label(&self) -> f64 {
        let chars = self.labels.iter().map(|l| l.chars().count()).max();
        chars.unwrap_or(0) as f64 * CHAR_PX
    }

    /// Whether the names are drawn vertically, on one line each: when one of
    /// their lines does not fit in the width each box is given.
    fn rotated(&self) -> bool {
        let slot = (self.width() as f64 - 100.0) / self.boxes.len().max(1) as f64;
        let widest = self
            .label_lines()
            .iter()
            .flatten()
            .map(|l| l.chars().count())
            .max()
            .unwrap_or(0);
        widest as f64 * CHAR_PX > slot - 6.0
    }

    /// The height under the plot for the names and the axis label.
    fn label_area(&self) -> f64 {
        if self.rotated() {
            self.longest_label().min(400.0) + 40.0
        } else {
            let lines = self.label_lines().iter().map(Vec::len).max().unwrap_or(1);
            16.0 * lines as f64 + 40.0
        }
    }

    /// The y range drawn: every whisker end and outlier, with a 5 % margin.
    fn y_range(&self) -> (f64, f64) {
        let (lo, hi) = self
            .boxes
            .iter()
            .flatten()
            .map(BoxStats::extent)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (l, h)| {
                (a.min(l), b.max(h))
            });
        if !(lo.is_finite() && hi.is_finite()) {
            return (0.0, 1.0);
        }
        let span = hi - lo;
        let pad = if span > 0.0 {
            0.05 * span
        } else {
            0.05 * hi.abs().max(1.0)
        };
        (lo - pad, hi + pad)
    }
}

impl Figure for BoxPlot {
    fn size(&self) -> (u32, u32) {
        (self.width(), 368 + self.label_area() as u32)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        scale: f64,
    ) -> Result<(), String> {
        let (lo, hi) = self.y_range();
        let n = self.boxes.len().max(1);
        let k = scale;
        let rotated = self.rotated();
        let label_area = self.label_area();
        let mut chart = ChartBuilder::on(root)
            .margin((10.0 * k) as i32)
            .x_label_area_size((label_area * k) as i32)
            .y_label_area_size((70.0 * k) as i32)
            .build_cartesian_2d(0.5f64..n as f64 + 0.5, lo..hi)
            .map_err(crate::render::de)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(0)
            .y_label_formatter(&crate::figures::tick)
            .x_desc(self.x_label.as_str())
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
            chart
                .draw_series(
                    b.outliers
                        .iter()
                        .map(|&o| Circle::new((x, o), (3.0 * k) as i32, stroke)),
                )
                .map_err(crate::render::de)?;
        }
        // The names under the axis, centred on their boxes: one value per
        // line, or vertical and ending at the axis when a value does not fit.
        let style = TextStyle::from(("sans-serif", (13.0 * k) as u32).into_font()).color(&BLACK);
        let gap = (6.0 * k) as i32;
        for (i, (label, lines)) in self.labels.iter().zip(self.label_lines()).enumerate() {
            let (px, py) = chart.backend_coord(&((i + 1) as f64, lo));
            if rotated {
                let text = style
                    .transform(FontTransform::Rotate270)
                    .pos(Pos::new(HPos::Right, VPos::Center));
                root.draw(&Text::new(label.clone(), (px, py + gap), text))
                    .map_err(crate::render::de)?;
                continue;
            }
            let text = style.pos(Pos::new(HPos::Center, VPos::Top));
            for (j, line) in lines.iter().enumerate() {
                let y = py + gap + (16.0 * k * j as f64) as i32;
                root.draw(&Text::new(line.to_string(), (px, y), text.clone()))
                    .map_err(crate::render::de)?;
            }
        }
        Ok(())
    }
}

/// The configurations of `merged` in plan order (its runs are grouped by
/// configuration, one group after the other).
fn configurations(merged: &Merged) -> Vec<&trustcov::simulation::sweep::plan::Config> {
    let mut out: Vec<&trustcov::simulation::sweep::plan::Config> = Vec::new();
    for r in &merged.runs {
        if out.last() != Some(&&r.config) {
            out.push(&r.config);
        }
    }
    out
}

/// The x axis label and one name per configuration: the values of the
/// parameters that differ between configurations, joined by `, ` (every
/// parameter when there is one configuration).
pub fn configuration_names(merged: &Merged) -> (String, Vec<String>) {
    let configs = configurations(merged);
    let columns: Vec<&String> = merged.plan.columns.iter().collect();
    let varying: Vec<&String> = columns
        .iter()
        .copied()
        .filter(|c| configs.iter().any(|x| x.get(*c) != configs[0].get(*c)))
        .collect();
    let shown = if varying.is_empty() { columns } else { varying };
    if shown.is_empty() {
        return (
            "configuration".into(),
            vec!["base scenario".into(); configs.len()],
        );
    }
    let names = configs
        .iter()
        .map(|c| {
            shown
                .iter()
                .map(|k| c.get(*k).map_or("-", |v| v.as_str()))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .collect();
    let desc = shown
        .iter()
        .map(|s| s.as_str())
        .collect::<Vec<_>>()
        .join(", ");
    (format!("configuration ({desc})"), names)
}

/// Writes `sweep_sensing_cost.{svg,png}`, `sweep_spread.{svg,png}` and
/// `report.html` into `out`; returns the files written.
pub fn write_sweep_figures(merged: &Merged, out: &Path) -> Result<Vec<PathBuf>, VizError> {
    crate::render::ensure_font();
    let mut files = Vec::new();
    let mut figures = Vec::new();
    let cost = merged.groups("sensing_cost");
    let spread = merged.groups("w_minus_h_spread");
    let (x_label, names) = configuration_names(merged);
    for (stem, title, groups) in [
        ("sweep_sensing_cost", "final sensing cost S", &cost),
        ("sweep_spread", "final w - h spread", &spread),
    ] {
        let fig = BoxPlot {
            y_label: title.to_string(),
            x_label: x_label.clone(),
            labels: names.clone(),
            boxes: groups.iter().map(|(_, v)| BoxStats::of(v)).collect(),
        };
        let (paths, png) = save_figure(&fig, out, stem)?;
        figures.push(ReportFigure {
            title: title.to_string(),
            caption: format!("{title} per configuration, named under the axis by its values (as in the table). Box: quartiles (linear interpolation between runs); line: median; whiskers: to the most extreme run within 1.5 IQR of the box (Tukey); circles: runs beyond the whiskers."),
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
