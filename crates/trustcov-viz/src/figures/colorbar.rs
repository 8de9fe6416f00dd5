//! The vertical colour bar of the trust weight.

use super::{fs, px, tick, FONT};
use crate::colormap::{lighten, viridis, ColorScale, CELL_LIGHTEN};
use crate::render::de;
use plotters::coord::Shift;
use plotters::prelude::*;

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
