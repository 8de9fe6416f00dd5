//! The figures: configurations (cells coloured by trust weight, robots,
//! centroids, trajectories, ordinary Voronoi overlay, density contours),
//! line plots over time (costs, per-robot curves or their quantile bands),
//! and what they share (colours, tick labels, scaled sizes).

mod colorbar;
mod configuration;
mod contours;
mod lines;
mod raster;

pub use colorbar::draw_colorbar;
pub use configuration::{ConfigurationFigure, DensityGrid, Panel};
pub use contours::{contour_lines, density_levels};
pub use lines::{Band, LineFigure, LinePanel, Series};

use plotters::style::RGBColor;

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
pub(crate) fn fs(base: f64, k: f64) -> u32 {
    (base * k).round().max(8.0) as u32
}

/// A line width scaled by `k` (at least 1 px).
pub(crate) fn lw(base: f64, k: f64) -> u32 {
    (base * k).round().max(1.0) as u32
}

/// A length in pixels scaled by `k` (at least 1 px).
pub(crate) fn px(base: f64, k: f64) -> i32 {
    (base * k).round().max(1.0) as i32
}
