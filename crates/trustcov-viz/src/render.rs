//! Drawing one figure to SVG and PNG with the bundled font, and writing files
//! atomically.

use crate::VizError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Once;

/// DejaVu Sans (Bitstream Vera licence, see `assets/DejaVuSans-LICENSE.txt`),
/// registered as plotters' `sans-serif` so that PNG text renders on machines
/// without system fonts. SVG text names the family `sans-serif`, which every
/// browser maps to a font of its own.
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

static REGISTER: Once = Once::new();

/// Registers the bundled font (once per process).
pub fn ensure_font() {
    REGISTER.call_once(|| {
        // The font is a valid TrueType file compiled into the binary; a
        // failure here would be a build defect, caught by every PNG test.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// A figure that can be drawn on any plotters backend.
pub trait Figure {
    /// Size in pixels (PNG) or user units (SVG).
    fn size(&self) -> (u32, u32);
    /// Draws the figure on `root` (already white), every length multiplied by
    /// `scale` (1 for SVG; the supersampling factor for PNG).
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        scale: f64,
    ) -> Result<(), String>;
}

/// Converts a plotters error to text.
pub fn de<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> String {
    e.to_string()
}

/// Renders `fig` into an RGB buffer (`w * h * 3` bytes) at its size, drawn
/// `supersample` times larger and averaged down (anti-aliased lines and
/// polygon edges; 1 draws at the size directly).
pub fn render_rgb<F: Figure>(fig: &F, supersample: u32) -> Result<Vec<u8>, String> {
    ensure_font();
    let (w, h) = fig.size();
    let s = supersample.max(1);
    let (bw, bh) = (w * s, h * s);
    let mut buf = vec![255u8; (bw as usize) * (bh as usize) * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (bw, bh)).into_drawing_area();
        root.fill(&WHITE).map_err(de)?;
        fig.draw(&root, s as f64)?;
        root.present().map_err(de)?;
    }
    if s == 1 {
        return Ok(buf);
    }
    let (w, h, s) = (w as usize, h as usize, s as usize);
    let bw = bw as usize;
    let mut out = vec![0u8; w * h * 3];
    let area = (s * s) as u32;
    for y in 0..h {
        for x in 0..w {
            let mut acc = [0u32; 3];
            for dy in 0..s {
                let row = (y * s + dy) * bw;
                for dx in 0..s {
                    let i = (row + x * s + dx) * 3;
                    acc[0] += buf[i] as u32;
                    acc[1] += buf[i + 1] as u32;
                    acc[2] += buf[i + 2] as u32;
                }
            }
            let o = (y * w + x) * 3;
            for c in 0..3 {
                out[o + c] = ((acc[c] + area / 2) / area) as u8;
            }
        }
    }
    Ok(out)
}

/// The supersampling factor of saved PNG figures.
pub const PNG_SUPERSAMPLE: u32 = 2;

/// Renders `fig` as an SVG document.
pub fn render_svg<F: Figure>(fig: &F) -> Result<String, String> {
    ensure_font();
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, fig.size()).into_drawing_area();
        root.fill(&WHITE).map_err(de)?;
        fig.draw(&root, 1.0)?;
        root.present().map_err(de)?;
    }
    Ok(svg)
}

/// Encodes an RGB buffer as PNG.
pub fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(|e| e.to_string())?;
        writer.write_image_data(rgb).map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a
/// rename, so that a reader never sees half a file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), VizError> {
    trustcov::io::write_atomically(path, bytes).map_err(|e| VizError::Output {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Renders `fig` to `dir/stem.svg` and `dir/stem.png`; returns both paths and
/// the PNG bytes (for embedding in the report).
pub fn save_figure<F: Figure>(
    fig: &F,
    dir: &Path,
    stem: &str,
) -> Result<(Vec<PathBuf>, Vec<u8>), VizError> {
    let render_err = |m: String| VizError::Render(format!("{stem}: {m}"));
    let svg = render_svg(fig).map_err(render_err)?;
    let rgb = render_rgb(fig, PNG_SUPERSAMPLE).map_err(render_err)?;
    let png = encode_png(&rgb, fig.size()).map_err(render_err)?;
    let svg_path = dir.join(format!("{stem}.svg"));
    let png_path = dir.join(format!("{stem}.png"));
    write_atomic(&svg_path, svg.as_bytes())?;
    write_atomic(&png_path, &png)?;
    Ok((vec![svg_path, png_path], png))
}

/// Renders `fig` to `dir/stem.png` only (figures whose SVG would be too
/// large, see [`crate::MAX_VECTOR_CELLS`]); returns the path and the bytes.
pub fn save_png<F: Figure>(
    fig: &F,
    dir: &Path,
    stem: &str,
) -> Result<(PathBuf, Vec<u8>), VizError> {
    let render_err = |m: String| VizError::Render(format!("{stem}: {m}"));
    let rgb = render_rgb(fig, PNG_SUPERSAMPLE).map_err(render_err)?;
    let png = encode_png(&rgb, fig.size()).map_err(render_err)?;
    let path = dir.join(format!("{stem}.png"));
    write_atomic(&path, &png)?;
    Ok((path, png))
}
