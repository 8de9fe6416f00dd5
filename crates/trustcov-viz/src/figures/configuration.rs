//! Configuration panels: the power cells coloured by trust weight (opaque, so
//! that their colours are the colour bar's), robots, centroids, trajectories,
//! the ordinary Voronoi overlay and the density as contour lines.

use super::raster::{paint_cells, PixelView};
use super::{
    contour_lines, density_levels, draw_colorbar, fs, lw, px, tick, CENTROID, FONT, TRAIL, VORONOI,
};
use crate::colormap::ColorScale;
use crate::render::{de, Figure};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use trustcov::{ConvexPolygon, Vec2};

/// The density sampled on a grid over the environment's bounding box (cells
/// whose centre lies outside Q are `None`), and its contour lines.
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
    /// Contour lines at [`CONTOUR_LEVELS`] levels evenly spaced inside
    /// `range`, lowest first: (level, polylines).
    pub contours: Vec<(f64, Vec<Vec<Vec2>>)>,
}

/// How many density contour levels are drawn.
pub const CONTOUR_LEVELS: usize = 5;

/// Above this many robots a configuration panel shows only the cells'
/// colours: no cell outlines, robot markers or centroid crosses.
pub const MAX_MARKED_ROBOTS: usize = 5_000;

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
        let mut grid = DensityGrid {
            origin: lo,
            step,
            dims: (res, res),
            values,
            range: (mn, mx),
            contours: Vec::new(),
        };
        grid.contours = density_levels(grid.range, CONTOUR_LEVELS)
            .into_iter()
            .map(|level| (level, contour_lines(&grid, level)))
            .collect();
        grid
    }

    /// The grey of a contour at `level`: light for low levels, dark for high
    /// ones (from 170 down to 30).
    pub fn contour_grey(&self, level: f64) -> RGBColor {
        let span = (self.range.1 - self.range.0).max(1e-300);
        let s = ((level - self.range.0) / span).clamp(0.0, 1.0);
        let g = (170.0 - 140.0 * s).round() as u8;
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
    /// Paint the cells as pixels (each pixel the colour of the cell holding
    /// its centre) instead of a polygon each: for PNG figures of many cells
    /// (on an SVG backend the pixels would be a rectangle each).
    pub raster: bool,
    /// The part of the plane shown (lower-left, upper-right corners), for a
    /// zoom; `None` shows the environment whole (with its outline and the
    /// density contours).
    pub view: Option<(Vec2, Vec2)>,
    /// Robots that are down at this instant (a swarm run's crashes): drawn
    /// as a black cross at their last position, with no cell (the caller
    /// leaves their cells empty). Empty when nobody is down.
    pub down: Vec<bool>,
}

impl Panel {
    /// Whether robot `i` is down in this panel.
    pub fn is_down(&self, i: usize) -> bool {
        self.down.get(i).copied().unwrap_or(false)
    }
}

/// Side-by-side configuration panels with one colour bar for w.
pub struct ConfigurationFigure<'a> {
    /// The environment Q.
    pub env: &'a ConvexPolygon,
    /// The density, drawn as contour lines, when it is not uniform.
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
    /// The legend's words for the crossed-out robots (e.g. "robot 4
    /// crashed at t = 20 s: no cell"), shown when a panel has one down.
    pub down_label: Option<String>,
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
fn equal_aspect((lo, hi): (Vec2, Vec2), pix: (u32, u32)) -> ((f64, f64), (f64, f64)) {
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
        let bbox = panel.view.unwrap_or_else(|| self.env.bounding_box());
        let ((x0, x1), (y0, y1)) = equal_aspect(bbox, pix);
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

        if panel.raster {
            self.paint_raster(
                &chart.plotting_area().strip_coord_spec(),
                panel,
                (x0, x1, y0, y1),
            )?;
        } else {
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
                            Polygon::new(pts, self.scale.fill(w).filled())
                        }),
                )
                .map_err(de)?;
        }
        // The density as contour lines over the opaque cells: a white casing
        // under a grey line, darker for higher levels, visible on every
        // colour of the map.
        if let Some(grid) = self.density.filter(|_| panel.view.is_none()) {
            let casing = WHITE.stroke_width(lw(3.0, k));
            for (level, lines) in &grid.contours {
                let line = grid.contour_grey(*level).stroke_width(lw(1.5, k));
                for style in [casing, line] {
                    chart
                        .draw_series(lines.iter().filter(|l| l.len() >= 2).map(|l| {
                            PathElement::new(
                                l.iter().map(|v| (v.x, v.y)).collect::<Vec<_>>(),
                                style,
                            )
                        }))
                        .map_err(de)?;
                }
            }
        }
        // Past MAX_MARKED_ROBOTS, outlines and markers would cover the cells
        // (a black square at 1e5 robots): only the cells' colours are drawn.
        let dense = panel.raster || panel.p.len() > MAX_MARKED_ROBOTS;
        let edge = BLACK.stroke_width(lw(2.0 * crowd, k));
        if !dense {
            chart
                .draw_series(
                    panel
                        .cells
                        .iter()
                        .filter(|c| c.len() >= 3)
                        .map(|c| PathElement::new(closed(c), edge)),
                )
                .map_err(de)?;
        }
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
        if panel.view.is_none() {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    closed(self.env.vertices()),
                    BLACK.stroke_width(lw(3.0, k)),
                )))
                .map_err(de)?;
        }
        if let Some(trails) = &panel.trails {
            // Opaque, so that every pixel of a trail has one known colour.
            let style = TRAIL.stroke_width(lw(2.0, k));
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
        let r = px(6.0 * crowd, k);
        if !dense {
            chart
                .draw_series(
                    panel
                        .centroid
                        .iter()
                        .flatten()
                        .map(|c| Cross::new((c.x, c.y), cross, CENTROID.stroke_width(lw(3.0, k)))),
                )
                .map_err(de)?;
            chart
                .draw_series(
                    panel
                        .p
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| !panel.is_down(*i))
                        .map(|(_, p)| Circle::new((p.x, p.y), r, BLACK.filled())),
                )
                .map_err(de)?;
        }
        // A crashed robot: a black cross on a white casing at its last
        // position, drawn at any crowd size so that it cannot be missed.
        for (casing, style) in [(true, WHITE), (false, BLACK)] {
            let width = lw(if casing { 7.0 } else { 3.5 }, k);
            chart
                .draw_series(
                    panel
                        .p
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| panel.is_down(*i))
                        .map(|(_, p)| {
                            Cross::new((p.x, p.y), px(11.0, k), style.stroke_width(width))
                        }),
                )
                .map_err(de)?;
        }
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

    /// Paints the panel's cells into `plot` (the plotting area, showing
    /// `x0..x1 x y0..y1`), a pixel at a time.
    fn paint_raster<DB: DrawingBackend>(
        &self,
        plot: &DrawingArea<DB, Shift>,
        panel: &Panel,
        (x0, x1, y0, y1): (f64, f64, f64, f64),
    ) -> Result<(), String> {
        let (width, height) = plot.dim_in_pixel();
        let view = PixelView {
            x0,
            x1,
            y0,
            y1,
            width: width as usize,
            height: height as usize,
        };
        let owner = paint_cells(&panel.cells, view);
        let colors: Vec<RGBColor> = panel.w.iter().map(|&w| self.scale.fill(w)).collect();
        for (k, o) in owner.iter().enumerate() {
            if let Some(cell) = o {
                let (c, r) = (k % view.width, k / view.width);
                plot.draw_pixel((c as i32, r as i32), &colors[*cell as usize])
                    .map_err(de)?;
            }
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
        let any_down = self.panels.iter().any(|p| p.down.contains(&true));
        if let Some(label) = self.down_label.as_deref().filter(|_| any_down) {
            items.push((label, 6));
        }
        if has_vor {
            items.push(("ordinary Voronoi cell", 3));
        }
        if has_trail {
            items.push(("trajectory (o = start)", 4));
        }
        if self.density.is_some() {
            items.push(("density φ contours (darker = higher)", 5));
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
                6 => area
                    .draw(&Cross::new(
                        mid,
                        px(11.0, k),
                        BLACK.stroke_width(lw(3.5, k)),
                    ))
                    .map_err(de)?,
                _ => {
                    // A light (low) and a dark (high) contour.
                    for (dy, g) in [(-px(5.0, k), 170u8), (px(5.0, k), 30u8)] {
                        area.draw(&PathElement::new(
                            vec![(x, y + dy), (x + swatch, y + dy)],
                            RGBColor(g, g, g).stroke_width(s),
                        ))
                        .map_err(de)?;
                    }
                }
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
