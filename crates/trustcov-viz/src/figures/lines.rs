//! Line plots over time: one or more panels of lines (costs, per-robot
//! curves) and shaded bands between two curves (quantiles of many robots).

use super::{fs, lw, px, tick, FONT};
use crate::render::{de, Figure};
use plotters::coord::Shift;
use plotters::prelude::*;

/// One line of a line plot.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend entry (`None`: not in the legend).
    pub label: Option<String>,
    /// The points (t, value).
    pub points: Vec<(f64, f64)>,
    /// Colour.
    pub color: RGBColor,
    /// Line width in pixels.
    pub width: u32,
    /// Dashed line.
    pub dashed: bool,
}

/// One panel of line plots.
#[derive(Clone, Debug)]
pub struct LinePanel {
    /// Title.
    pub title: String,
    /// x axis label with unit.
    pub x_desc: String,
    /// y axis label with unit.
    pub y_desc: String,
    /// Shaded bands, drawn in order under the lines.
    pub bands: Vec<Band>,
    /// The lines, drawn in order (later on top).
    pub series: Vec<Series>,
}

/// A shaded band between two curves sampled at the same times, such as the
/// 5-95 % quantiles of many robots' weights.
#[derive(Clone, Debug)]
pub struct Band {
    /// Legend entry.
    pub label: Option<String>,
    /// The times.
    pub t: Vec<f64>,
    /// Lower edge at each time.
    pub lower: Vec<f64>,
    /// Upper edge at each time.
    pub upper: Vec<f64>,
    /// Fill colour (opaque: nested bands are drawn widest first).
    pub color: RGBColor,
}

impl Band {
    /// The band's outline: along the upper edge, back along the lower one.
    pub fn outline(&self) -> Vec<(f64, f64)> {
        let upper = self.t.iter().zip(&self.upper).map(|(&t, &v)| (t, v));
        let lower = self.t.iter().zip(&self.lower).rev().map(|(&t, &v)| (t, v));
        upper.chain(lower).collect()
    }
}

impl LinePanel {
    /// Every plotted point, of the lines and of the bands' edges.
    fn points(&self) -> Vec<(f64, f64)> {
        let lines = self.series.iter().flat_map(|s| s.points.iter().copied());
        let bands = self.bands.iter().flat_map(|b| b.outline());
        lines.chain(bands).collect()
    }
}

/// Line panels side by side.
pub struct LineFigure {
    /// The panels.
    pub panels: Vec<LinePanel>,
    /// Figure size.
    pub size: (u32, u32),
}

fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    let span = if span <= 1e-12 * lo.abs().max(hi.abs()).max(1.0) {
        0.1 * lo.abs().max(1.0)
    } else {
        span
    };
    (lo - 0.06 * span, hi + 0.06 * span)
}

/// The corner of the plot where the fewest points lie (for the legend).
fn emptiest_corner(points: &[(f64, f64)], xr: (f64, f64), yr: (f64, f64)) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperRight, 0.55, 1.0, 0.62, 1.0),
        (SeriesLabelPosition::LowerRight, 0.55, 1.0, 0.0, 0.38),
        (SeriesLabelPosition::UpperLeft, 0.0, 0.45, 0.62, 1.0),
        (SeriesLabelPosition::LowerLeft, 0.0, 0.45, 0.0, 0.38),
        (SeriesLabelPosition::MiddleRight, 0.55, 1.0, 0.31, 0.69),
    ];
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for (pos, ax, bx, ay, by) in corners {
        let count = points
            .iter()
            .filter(|(x, y)| {
                let u = (x - xr.0) / (xr.1 - xr.0);
                let v = (y - yr.0) / (yr.1 - yr.0);
                u >= ax && u <= bx && v >= ay && v <= by
            })
            .count();
        if count < best.0 {
            best = (count, pos);
        }
    }
    best.1
}

impl Figure for LineFigure {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        scale: f64,
    ) -> Result<(), String> {
        let areas = root.split_evenly((1, self.panels.len().max(1)));
        for (area, panel) in areas.iter().zip(&self.panels) {
            draw_line_panel(area, panel, scale)?;
        }
        Ok(())
    }
}

fn draw_line_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &LinePanel,
    k: f64,
) -> Result<(), String> {
    let points = panel.points();
    let x_lo = points.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let x_hi = points.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    let xr = if x_lo.is_finite() && x_hi > x_lo {
        (x_lo, x_hi)
    } else {
        (0.0, 1.0)
    };
    let mut yr = padded_range(points.iter().map(|p| p.1));
    // Room for the legend.
    yr.1 += 0.12 * (yr.1 - yr.0);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, (FONT, fs(30.0, k)))
        .margin(lw(22.0, k))
        .margin_right(lw(44.0, k))
        .x_label_area_size(lw(64.0, k))
        .y_label_area_size(lw(96.0, k))
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(de)?;
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .bold_line_style(RGBColor(225, 225, 225).stroke_width(lw(1.0, k)))
        .axis_style(BLACK.stroke_width(lw(1.0, k)))
        .set_all_tick_mark_size(px(5.0, k))
        .x_desc(panel.x_desc.as_str())
        .y_desc(panel.y_desc.as_str())
        .x_labels(8)
        .y_labels(7)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FONT, fs(22.0, k)))
        .axis_desc_style((FONT, fs(24.0, k)))
        .draw()
        .map_err(de)?;
    let labels = panel.bands.iter().filter(|b| b.label.is_some()).count()
        + panel.series.iter().filter(|s| s.label.is_some()).count();
    // A long legend (one entry per robot) in smaller type; swatches end
    // before the text starts.
    let (font, row) = if labels > 6 {
        (18.0, 28.0)
    } else {
        (22.0, 36.0)
    };
    let swatch = px(row - 8.0, k);
    for b in &panel.bands {
        let anno = chart
            .draw_series(std::iter::once(Polygon::new(b.outline(), b.color.filled())))
            .map_err(de)?;
        if let Some(label) = &b.label {
            let color = b.color;
            anno.label(label.as_str()).legend(move |(x, y)| {
                Rectangle::new(
                    [(x, y - px(7.0, k)), (x + swatch, y + px(7.0, k))],
                    color.filled(),
                )
            });
        }
    }
    for s in &panel.series {
        let style = s.color.stroke_width(lw(s.width as f64, k));
        let anno = if s.dashed {
            chart
                .draw_series(DashedLineSeries::new(
                    s.points.iter().copied(),
                    px(10.0, k),
                    px(6.0, k),
                    style,
                ))
                .map_err(de)?
        } else {
            chart
                .draw_series(LineSeries::new(s.points.iter().copied(), style))
                .map_err(de)?
        };
        if let Some(label) = &s.label {
            let dashed = s.dashed;
            anno.label(label.as_str()).legend(move |(x, y)| {
                // Two-point swatches: only data lines have three or more points.
                if dashed {
                    PathElement::new(vec![(x, y), (x + swatch / 2, y)], style)
                } else {
                    PathElement::new(vec![(x, y), (x + swatch, y)], style)
                }
            });
        }
    }
    if labels > 0 {
        chart
            .configure_series_labels()
            .position(emptiest_corner(&points, xr, yr))
            .margin(lw(14.0, k))
            .legend_area_size(lw(row, k))
            .background_style(WHITE.mix(0.92))
            .border_style(RGBColor(120, 120, 120).stroke_width(lw(1.0, k)))
            .label_font((FONT, fs(font, k)))
            .draw()
            .map_err(de)?;
    }
    Ok(())
}
