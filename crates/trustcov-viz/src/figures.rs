//! The figures: configurations (cells coloured by trust weight, robots,
//! centroids, trajectories, ordinary Voronoi overlay, density shading) and
//! line plots over time (costs, weights, w - h).

use crate::colormap::{lighten, viridis, ColorScale, CELL_LIGHTEN};
use crate::render::{de, Figure};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use trustcov::{ConvexPolygon, Vec2};

/// The one font family of every figure (the bundled font in PNGs).
pub const FONT: &str = "sans-serif";

/// Blue of the "other robots" lines (as the paper draws them).
pub const BLUE: RGBColor = RGBColor(0x1f, 0x77, 0xb4);
/// Further colours for several highlighted robots or several laws.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
];
/// Colour of centroids.
pub const CENTROID: RGBColor = RGBColor(0xd6, 0x27, 0x28);
/// Colour of the ordinary Voronoi overlay.
pub const VORONOI: RGBColor = RGBColor(0xc0, 0x39, 0x2b);
/// Colour of trajectories.
pub const TRAIL: RGBColor = RGBColor(0x55, 0x55, 0x55);

/// The density sampled on a grid over the environment's bounding box, for the
/// shaded background (cells whose centre lies outside Q are `None`).
#[derive(Clone, Debug)]
pub struct DensityGrid {
    /// Lower-left corner of the grid.
    pub origin: Vec2,
    /// Size of one grid cell.
    pub step: Vec2,
    /// Number of columns and rows.
    pub dims: (usize, usize),
    /// Values, row-major from the bottom row.
    pub values: Vec<Option<f64>>,
    /// Smallest and largest sampled value.
    pub range: (f64, f64),
}

impl DensityGrid {
    /// Samples `phi` at the centres of a `res x res` grid over Q's bounding box.
    pub fn sample(env: &ConvexPolygon, phi: &dyn Fn(Vec2) -> f64, res: usize) -> DensityGrid {
        let (lo, hi) = env.bounding_box();
        let step = Vec2::new((hi.x - lo.x) / res as f64, (hi.y - lo.y) / res as f64);
        let mut values = Vec::with_capacity(res * res);
        let (mut mn, mut mx) = (f64::INFINITY, f64::NEG_INFINITY);
        for r in 0..res {
            for c in 0..res {
                let q = Vec2::new(
                    lo.x + (c as f64 + 0.5) * step.x,
                    lo.y + (r as f64 + 0.5) * step.y,
                );
                let v = if env.contains(q) {
                    Some(phi(q)).filter(|v| v.is_finite())
                } else {
                    None
                };
                if let Some(v) = v {
                    mn = mn.min(v);
                    mx = mx.max(v);
                }
                values.push(v);
            }
        }
        if !mn.is_finite() {
            (mn, mx) = (0.0, 1.0);
        }
        DensityGrid {
            origin: lo,
            step,
            dims: (res, res),
            values,
            range: (mn, mx),
        }
    }

    /// The grey of value `v`: white at the minimum, mid grey at the maximum.
    pub fn shade(&self, v: f64) -> RGBColor {
        let span = (self.range.1 - self.range.0).max(1e-300);
        let s = ((v - self.range.0) / span).clamp(0.0, 1.0);
        let g = (255.0 - 120.0 * s).round() as u8;
        RGBColor(g, g, g)
    }
}

/// One configuration panel: the swarm at one instant.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Title above the panel.
    pub title: String,
    /// Positions.
    pub p: Vec<Vec2>,
    /// Weights (colour the cells).
    pub w: Vec<f64>,
    /// Centroids of the power cells.
    pub centroid: Vec<Option<Vec2>>,
    /// Power cells (empty vector = empty cell).
    pub cells: Vec<Vec<Vec2>>,
    /// Ordinary Voronoi cells to overlay, dashed.
    pub voronoi: Option<Vec<Vec<Vec2>>>,
    /// Trajectory of each robot up to this instant.
    pub trails: Option<Vec<Vec<Vec2>>>,
}

/// Side-by-side configuration panels with one colour bar for w.
pub struct ConfigurationFigure<'a> {
    /// The environment Q.
    pub env: &'a ConvexPolygon,
    /// Density background, when it is not uniform.
    pub density: Option<&'a DensityGrid>,
    /// The panels, left to right.
    pub panels: Vec<Panel>,
    /// Colour scale of w shared by the panels.
    pub scale: ColorScale,
    /// Figure size.
    pub size: (u32, u32),
    /// Font scale (1 for paper figures; smaller for animation frames).
    pub text: f64,
    /// Draw the marker legend under the panels.
    pub legend: bool,
}

/// A tick label: as few decimals as the value needs (at most 4).
pub fn tick(v: &f64) -> String {
    let v = *v;
    if !v.is_finite() {
        return String::new();
    }
    if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".to_string()
    } else {
        s.to_string()
    }
}

/// A font size scaled by `k` (never below 8 px).
fn fs(base: f64, k: f64) -> u32 {
    (base * k).round().max(8.0) as u32
}

/// A line width scaled by `k` (at least 1 px).
fn lw(base: f64, k: f64) -> u32 {
    (base * k).round().max(1.0) as u32
}

/// A length in pixels scaled by `k` (at least 1 px).
fn px(base: f64, k: f64) -> i32 {
    (base * k).round().max(1.0) as i32
}

impl Figure for ConfigurationFigure<'_> {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        scale: f64,
    ) -> Result<(), String> {
        let (w, h) = root.dim_in_pixel();
        let k = self.text * scale;
        let legend_h = if self.legend { fs(56.0, k) } else { 0 };
        let bar_w = fs(150.0, k);
        let (main, bottom) = root.split_vertically(h - legend_h);
        let (panels_area, bar_area) = main.split_horizontally(w - bar_w);
        let areas = panels_area.split_evenly((1, self.panels.len().max(1)));
        for (area, panel) in areas.iter().zip(&self.panels) {
            self.draw_panel(area, panel, k)?;
        }
        draw_colorbar(&bar_area, &self.scale, "trust weight w", k)?;
        if self.legend {
            self.draw_legend(&bottom, k)?;
        }
        Ok(())
    }
}

/// Data ranges around Q's bounding box with the pixel aspect ratio of the
/// plotting area, so that one unit is as long in x as in y.
fn equal_aspect(env: &ConvexPolygon, pix: (u32, u32)) -> ((f64, f64), (f64, f64)) {
    let (lo, hi) = env.bounding_box();
    let pad = 0.03 * (hi.x - lo.x).max(hi.y - lo.y);
    let (mut x0, mut x1, mut y0, mut y1) = (lo.x - pad, hi.x + pad, lo.y - pad, hi.y + pad);
    let (dx, dy) = (x1 - x0, y1 - y0);
    let pix_aspect = pix.0.max(1) as f64 / pix.1.max(1) as f64;
    if dx / dy < pix_aspect {
        let extra = 0.5 * (dy * pix_aspect - dx);
        x0 -= extra;
        x1 += extra;
    } else {
        let extra = 0.5 * (dx / pix_aspect - dy);
        y0 -= extra;
        y1 += extra;
    }
    ((x0, x1), (y0, y1))
}

fn closed(poly: &[Vec2]) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = poly.iter().map(|v| (v.x, v.y)).collect();
    if let Some(&first) = pts.first() {
        pts.push(first);
    }
    pts
}

impl ConfigurationFigure<'_> {
    fn draw_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        panel: &Panel,
        k: f64,
    ) -> Result<(), String> {
        // Smaller markers and thinner edges for large swarms.
        let crowd = match panel.p.len() {
            0..=40 => 1.0,
            41..=150 => 0.7,
            _ => 0.45,
        };
        let title_h = fs(48.0, k);
        let (title_area, area) = area.split_vertically(title_h);
        let (tw, _) = title_area.dim_in_pixel();
        let title_font = (FONT, fs(28.0, k)).into_font().color(&BLACK);
        let size = title_area
            .estimate_text_size(&panel.title, &title_font)
            .map_err(de)?;
        title_area
            .draw(&Text::new(
                panel.title.clone(),
                (
                    (tw as i32 - size.0 as i32) / 2,
                    (title_h as i32 - size.1 as i32) / 2 + px(4.0, k),
                ),
                title_font,
            ))
            .map_err(de)?;
        let (aw, ah) = area.dim_in_pixel();
        let margin = fs(14.0, k);
        let (xl, yl) = (fs(56.0, k), fs(70.0, k));
        let pix = (
            aw.saturating_sub(2 * margin + yl),
            ah.saturating_sub(2 * margin + xl),
        );
        let ((x0, x1), (y0, y1)) = equal_aspect(self.env, pix);
        let mut chart = ChartBuilder::on(&area)
            .margin(margin)
            .x_label_area_size(xl)
            .y_label_area_size(yl)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(de)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("x [m]")
            .y_desc("y [m]")
            .x_labels(6)
            .y_labels(6)
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .label_style((FONT, fs(20.0, k)))
            .axis_desc_style((FONT, fs(22.0, k)))
            .draw()
            .map_err(de)?;

        let alpha = if let Some(grid) = self.density {
            let cells = grid.values.iter().enumerate().filter_map(|(idx, v)| {
                let v = (*v)?;
                let (c, r) = (idx % grid.dims.0, idx / grid.dims.0);
                let a = (
                    grid.origin.x + c as f64 * grid.step.x,
                    grid.origin.y + r as f64 * grid.step.y,
                );
                let b = (a.0 + grid.step.x, a.1 + grid.step.y);
                Some(Rectangle::new([a, b], grid.shade(v).filled()))
            });
            chart.draw_series(cells).map_err(de)?;
            0.55
        } else {
            1.0
        };

        // Power cells coloured by w (one <polygon> per non-empty cell).
        chart
            .draw_series(
                panel
                    .cells
                    .iter()
                    .zip(&panel.w)
                    .filter(|(c, _)| c.len() >= 3)
                    .map(|(c, &w)| {
                        let pts: Vec<(f64, f64)> = c.iter().map(|v| (v.x, v.y)).collect();
                        Polygon::new(pts, self.scale.fill(w).mix(alpha).filled())
                    }),
            )
            .map_err(de)?;
        let edge = BLACK.stroke_width(lw(2.0 * crowd, k));
        chart
            .draw_series(
                panel
                    .cells
                    .iter()
                    .filter(|c| c.len() >= 3)
                    .map(|c| PathElement::new(closed(c), edge)),
            )
            .map_err(de)?;
        if let Some(vor) = &panel.voronoi {
            let style = VORONOI.stroke_width(lw(2.0, k));
            for c in vor.iter().filter(|c| c.len() >= 3) {
                chart
                    .draw_series(std::iter::once(DashedPathElement::new(
                        closed(c),
                        px(7.0, k),
                        px(5.0, k),
                        style,
                    )))
                    .map_err(de)?;
            }
        }
        chart
            .draw_series(std::iter::once(PathElement::new(
                closed(self.env.vertices()),
                BLACK.stroke_width(lw(3.0, k)),
            )))
            .map_err(de)?;
        if let Some(trails) = &panel.trails {
            let style = TRAIL.mix(0.9).stroke_width(lw(2.0, k));
            chart
                .draw_series(trails.iter().filter(|t| t.len() >= 2).map(|t| {
                    PathElement::new(t.iter().map(|v| (v.x, v.y)).collect::<Vec<_>>(), style)
                }))
                .map_err(de)?;
            let start = TRAIL.stroke_width(lw(2.0, k));
            chart
                .draw_series(
                    trails
                        .iter()
                        .filter_map(|t| t.first())
                        .map(|v| Circle::new((v.x, v.y), px(5.0, k), start)),
                )
                .map_err(de)?;
        }
        let cross = px(7.0 * crowd, k);
        chart
            .draw_series(
                panel
                    .centroid
                    .iter()
                    .flatten()
                    .map(|c| Cross::new((c.x, c.y), cross, CENTROID.stroke_width(lw(3.0, k)))),
            )
            .map_err(de)?;
        let r = px(6.0 * crowd, k);
        chart
            .draw_series(
                panel
                    .p
                    .iter()
                    .map(|p| Circle::new((p.x, p.y), r, BLACK.filled())),
            )
            .map_err(de)?;
        // Index labels while they stay legible.
        if panel.p.len() <= crate::MAX_DETAILED_ROBOTS {
            let label_font = (FONT, fs(20.0, k)).into_font().color(&BLACK);
            chart
                .draw_series(panel.p.iter().enumerate().map(|(i, p)| {
                    EmptyElement::at((p.x, p.y))
                        + Text::new(
                            format!("{}", i + 1),
                            (r + px(2.0, k), -3 * r - px(4.0, k)),
                            label_font.clone(),
                        )
                }))
                .map_err(de)?;
        }
        Ok(())
    }

    fn draw_legend<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        k: f64,
    ) -> Result<(), String> {
        let font = (FONT, fs(20.0, k)).into_font().color(&BLACK);
        let (w, h) = area.dim_in_pixel();
        let y = (h / 2) as i32;
        let has_vor = self.panels.iter().any(|p| p.voronoi.is_some());
        let has_trail = self.panels.iter().any(|p| p.trails.is_some());
        let labelled = self
            .panels
            .iter()
            .all(|p| p.p.len() <= crate::MAX_DETAILED_ROBOTS);
        let robot = if labelled {
            "robot i (labels 1-based)"
        } else {
            "robot"
        };
        let mut items: Vec<(&str, u8)> =
            vec![(robot, 0), ("centroid C_Wi", 1), ("power cell W_i", 2)];
        if has_vor {
            items.push(("ordinary Voronoi cell", 3));
        }
        if has_trail {
            items.push(("trajectory (o = start)", 4));
        }
        if self.density.is_some() {
            items.push(("density φ (darker = higher)", 5));
        }
        let swatch = px(36.0, k);
        let gap = px(34.0, k);
        let widths: Vec<i32> = items
            .iter()
            .map(|(t, _)| {
                area.estimate_text_size(t, &font)
                    .map(|s| s.0 as i32)
                    .unwrap_or(150)
                    + swatch
                    + px(8.0, k)
            })
            .collect();
        let total: i32 = widths.iter().sum::<i32>() + gap * (items.len() as i32 - 1);
        let mut x = ((w as i32 - total) / 2).max(4);
        let s = lw(2.0, k);
        for ((text, kind), width) in items.iter().zip(widths) {
            let mid = (x + swatch / 2, y);
            match kind {
                0 => area
                    .draw(&Circle::new(mid, px(6.0, k), BLACK.filled()))
                    .map_err(de)?,
                1 => area
                    .draw(&Cross::new(
                        mid,
                        px(7.0, k),
                        CENTROID.stroke_width(lw(3.0, k)),
                    ))
                    .map_err(de)?,
                2 => {
                    area.draw(&Rectangle::new(
                        [(x, y - px(10.0, k)), (x + swatch, y + px(10.0, k))],
                        self.scale
                            .fill(0.5 * (self.scale.lo + self.scale.hi))
                            .filled(),
                    ))
                    .map_err(de)?;
                    area.draw(&Rectangle::new(
                        [(x, y - px(10.0, k)), (x + swatch, y + px(10.0, k))],
                        BLACK.stroke_width(s),
                    ))
                    .map_err(de)?
                }
                3 => area
                    .draw(&DashedPathElement::new(
                        vec![(x, y), (x + swatch, y)],
                        px(7.0, k),
                        px(5.0, k),
                        VORONOI.stroke_width(s),
                    ))
                    .map_err(de)?,
                4 => area
                    .draw(&PathElement::new(
                        vec![(x, y), (x + swatch, y)],
                        TRAIL.stroke_width(s),
                    ))
                    .map_err(de)?,
                _ => area
                    .draw(&Rectangle::new(
                        [(x, y - px(10.0, k)), (x + swatch, y + px(10.0, k))],
                        RGBColor(150, 150, 150).filled(),
                    ))
                    .map_err(de)?,
            }
            let th = area
                .estimate_text_size(text, &font)
                .map(|s| s.1 as i32)
                .unwrap_or(16);
            area.draw(&Text::new(
                text.to_string(),
                (x + swatch + px(8.0, k), y - th / 2),
                font.clone(),
            ))
            .map_err(de)?;
            x += width + gap;
        }
        Ok(())
    }
}

/// Round tick positions covering `[lo, hi]`, about `target` of them.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    let span = hi - lo;
    if span.is_nan() || span <= 0.0 || !span.is_finite() {
        return vec![lo];
    }
    let raw = span / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A vertical colour bar for `scale` with tick labels and its label on the
/// right.
pub fn draw_colorbar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    scale: &ColorScale,
    label: &str,
    k: f64,
) -> Result<(), String> {
    let (w, h) = area.dim_in_pixel();
    let top = (h as f64 * 0.14) as i32;
    let bottom = h as i32 - (h as f64 * 0.16) as i32;
    let x0 = px(10.0, k);
    let x1 = x0 + px(30.0, k);
    let steps = 64;
    let ypix =
        |v: f64| bottom as f64 - (v - scale.lo) / (scale.hi - scale.lo) * (bottom - top) as f64;
    for s in 0..steps {
        let ya = bottom as f64 - s as f64 / steps as f64 * (bottom - top) as f64;
        let yb = bottom as f64 - (s + 1) as f64 / steps as f64 * (bottom - top) as f64;
        let c = lighten(viridis((s as f64 + 0.5) / steps as f64), CELL_LIGHTEN);
        area.draw(&Rectangle::new(
            [(x0, yb.floor() as i32), (x1, ya.ceil() as i32)],
            c.filled(),
        ))
        .map_err(de)?;
    }
    area.draw(&Rectangle::new(
        [(x0, top), (x1, bottom)],
        BLACK.stroke_width(1),
    ))
    .map_err(de)?;
    let font = (FONT, fs(18.0, k)).into_font().color(&BLACK);
    for v in nice_ticks(scale.lo, scale.hi, 5) {
        let y = ypix(v).round() as i32;
        area.draw(&PathElement::new(
            vec![(x1, y), (x1 + px(6.0, k), y)],
            BLACK.stroke_width(1),
        ))
        .map_err(de)?;
        let text = tick(&v);
        let th = area.estimate_text_size(&text, &font).map_err(de)?.1 as i32;
        area.draw(&Text::new(
            text,
            (x1 + px(10.0, k), y - th / 2),
            font.clone(),
        ))
        .map_err(de)?;
    }
    let desc = (FONT, fs(20.0, k))
        .into_font()
        .transform(FontTransform::Rotate90)
        .color(&BLACK);
    let tw = area
        .estimate_text_size(label, &(FONT, fs(20.0, k)).into_font().color(&BLACK))
        .map_err(de)?
        .0 as i32;
    area.draw(&Text::new(
        label.to_string(),
        (w as i32 - px(14.0, k), (top + bottom) / 2 - tw / 2),
        desc,
    ))
    .map_err(de)?;
    Ok(())
}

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
    /// The lines, drawn in order (later on top).
    pub series: Vec<Series>,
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
fn emptiest_corner(series: &[Series], xr: (f64, f64), yr: (f64, f64)) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperRight, 0.55, 1.0, 0.62, 1.0),
        (SeriesLabelPosition::LowerRight, 0.55, 1.0, 0.0, 0.38),
        (SeriesLabelPosition::UpperLeft, 0.0, 0.45, 0.62, 1.0),
        (SeriesLabelPosition::LowerLeft, 0.0, 0.45, 0.0, 0.38),
        (SeriesLabelPosition::MiddleRight, 0.55, 1.0, 0.31, 0.69),
    ];
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for (pos, ax, bx, ay, by) in corners {
        let count = series
            .iter()
            .flat_map(|s| s.points.iter())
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
    let xs = || {
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0))
    };
    let x_lo = xs().fold(f64::INFINITY, f64::min);
    let x_hi = xs().fold(f64::NEG_INFINITY, f64::max);
    let xr = if x_lo.is_finite() && x_hi > x_lo {
        (x_lo, x_hi)
    } else {
        (0.0, 1.0)
    };
    let mut yr = padded_range(
        panel
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.1)),
    );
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
    let mut any_label = false;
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
            any_label = true;
            let dashed = s.dashed;
            anno.label(label.as_str()).legend(move |(x, y)| {
                // Two-point swatches: only data lines have three or more points.
                if dashed {
                    PathElement::new(vec![(x, y), (x + px(14.0, k), y)], style)
                } else {
                    PathElement::new(vec![(x, y), (x + px(28.0, k), y)], style)
                }
            });
        }
    }
    if any_label {
        chart
            .configure_series_labels()
            .position(emptiest_corner(&panel.series, xr, yr))
            .margin(lw(14.0, k))
            .legend_area_size(lw(36.0, k))
            .background_style(WHITE.mix(0.92))
            .border_style(RGBColor(120, 120, 120).stroke_width(lw(1.0, k)))
            .label_font((FONT, fs(22.0, k)))
            .draw()
            .map_err(de)?;
    }
    Ok(())
}
