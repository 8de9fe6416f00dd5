//! Piecewise-constant raster densities over a rectangle, with exact moments,
//! and their file loaders (CSV, PGM, PNG).

use super::{polygon_area_moments, Density, DensityError, Moments};
use crate::geometry::Vec2;
use std::path::Path;

/// Raw values read from a raster file, before scaling: `width` columns and
/// `height` rows, stored row-major with the **first row the top row** (largest
/// y), as in an image.
#[derive(Clone, Debug, PartialEq)]
pub struct RasterGrid {
    /// Number of columns (pixels along x).
    pub width: usize,
    /// Number of rows (pixels along y).
    pub height: usize,
    /// `width * height` values, row-major, top row first.
    pub values: Vec<f64>,
}

/// A piecewise-constant density on an `nx x ny` grid of equal rectangular
/// pixels covering the box `[lo.x, hi.x] x [lo.y, hi.y]`.
///
/// `value(q)` is the value of the pixel containing `q`. Pixel `(i, j)` (column
/// i from the left, row j from the bottom) covers `[x_i, x_(i+1)) x [y_j,
/// y_(j+1))`; the last column and row also own the box's right and top edges,
/// and points outside the box take the value of the nearest pixel (so the
/// field is defined on the whole plane and moments of polygons reaching
/// outside the box are still exact for that extended field).
///
/// Moments are exact for the piecewise-constant field: the polygon is clipped
/// to each overlapped pixel row, then each overlapped pixel of that row, and
/// the closed-form moments of the pieces are summed, so the cost is
/// proportional to the number of pixels the polygon overlaps.
///
/// ```
/// use trustcov::density::{Density, Raster};
/// use trustcov::Vec2;
/// // 2 x 1 pixels over [0, 2] x [0, 1]: value 1 on the left, 3 on the right.
/// let r = Raster::new(2, 1, Vec2::new(0.0, 0.0), Vec2::new(2.0, 1.0), vec![1.0, 3.0]).unwrap();
/// let square = [Vec2::new(0.5, 0.0), Vec2::new(1.5, 0.0), Vec2::new(1.5, 1.0), Vec2::new(0.5, 1.0)];
/// assert!((r.moments(&square, Vec2::ZERO).mass - 2.0).abs() < 1e-15);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Raster {
    nx: usize,
    ny: usize,
    lo: Vec2,
    hi: Vec2,
    /// Row-major, row 0 at the bottom (smallest y).
    values: Vec<f64>,
}

impl Raster {
    /// A raster from its `values`, row-major with **row 0 at the bottom**
    /// (`values[j * nx + i]` is column i, row j). Values must be finite and
    /// non-negative, and the box non-empty.
    pub fn new(
        nx: usize,
        ny: usize,
        lo: Vec2,
        hi: Vec2,
        values: Vec<f64>,
    ) -> Result<Self, DensityError> {
        if nx == 0 || ny == 0 {
            return Err(DensityError::field(
                "raster",
                format!("the grid is empty ({nx} x {ny} pixels)"),
            ));
        }
        if values.len() != nx * ny {
            return Err(DensityError::field(
                "raster",
                format!("{} values for {nx} x {ny} pixels", values.len()),
            ));
        }
        if !(lo.is_finite() && hi.is_finite() && hi.x > lo.x && hi.y > lo.y) {
            return Err(DensityError::field(
                "raster",
                format!(
                    "the box [{}, {}] x [{}, {}] is empty or not finite",
                    lo.x, hi.x, lo.y, hi.y
                ),
            ));
        }
        if let Some(k) = values.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
            return Err(DensityError::field(
                "raster",
                format!(
                    "pixel (column {}, row {} from the bottom) has value {}: values must be finite and non-negative",
                    k % nx,
                    k / nx,
                    values[k]
                ),
            ));
        }
        Ok(Raster {
            nx,
            ny,
            lo,
            hi,
            values,
        })
    }

    /// A raster from a grid as read from a file (top row first), each value
    /// mapped to `scale * raw + floor`, stretched over the box `[lo, hi]`.
    pub fn from_grid(
        grid: &RasterGrid,
        scale: f64,
        floor: f64,
        lo: Vec2,
        hi: Vec2,
    ) -> Result<Self, DensityError> {
        let (w, h) = (grid.width, grid.height);
        if grid.values.len() != w * h {
            return Err(DensityError::field(
                "raster",
                format!("{} values for {w} x {h} pixels", grid.values.len()),
            ));
        }
        let mut values = Vec::with_capacity(w * h);
        for j in 0..h {
            let row = h - 1 - j;
            values.extend(
                grid.values[row * w..(row + 1) * w]
                    .iter()
                    .map(|&v| scale * v + floor),
            );
        }
        Raster::new(w, h, lo, hi, values)
    }

    /// Number of columns.
    pub fn nx(&self) -> usize {
        self.nx
    }

    /// Number of rows.
    pub fn ny(&self) -> usize {
        self.ny
    }

    /// Lower-left and upper-right corners of the box the grid covers.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        (self.lo, self.hi)
    }

    /// The value of pixel `(i, j)` (column i from the left, row j from the
    /// bottom).
    pub fn pixel(&self, i: usize, j: usize) -> f64 {
        self.values[j * self.nx + i]
    }

    /// The values, row-major, row 0 at the bottom.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The largest value.
    pub fn max_value(&self) -> f64 {
        self.values.iter().copied().fold(0.0, f64::max)
    }

    /// The pixel `(i, j)` that owns `q` (see the type's documentation).
    pub fn pixel_of(&self, q: Vec2) -> (usize, usize) {
        (
            index(q.x, self.lo.x, self.hi.x, self.nx),
            index(q.y, self.lo.y, self.hi.y, self.ny),
        )
    }

    fn x_line(&self, i: usize) -> f64 {
        grid_line(self.lo.x, self.hi.x, self.nx, i)
    }

    fn y_line(&self, j: usize) -> f64 {
        grid_line(self.lo.y, self.hi.y, self.ny, j)
    }
}

fn grid_line(lo: f64, hi: f64, n: usize, k: usize) -> f64 {
    if k == n {
        hi
    } else {
        lo + (hi - lo) * (k as f64 / n as f64)
    }
}

fn index(x: f64, lo: f64, hi: f64, n: usize) -> usize {
    let t = (x - lo) / (hi - lo) * n as f64;
    if t.is_nan() || t < 0.0 {
        return 0;
    }
    (t.floor() as usize).min(n - 1)
}

/// Keeps the part of `poly` with `coord(p) >= c` (`keep_above`) or
/// `coord(p) <= c`, where coord is x (`axis = 0`) or y (`axis = 1`). New
/// vertices lie exactly on the line.
fn clip_axis(poly: &[Vec2], axis: usize, c: f64, keep_above: bool, out: &mut Vec<Vec2>) {
    out.clear();
    let n = poly.len();
    if n == 0 {
        return;
    }
    let coord = |p: Vec2| if axis == 0 { p.x } else { p.y };
    let inside = |p: Vec2| {
        if keep_above {
            coord(p) >= c
        } else {
            coord(p) <= c
        }
    };
    for k in 0..n {
        let a = poly[k];
        let b = poly[(k + 1) % n];
        let (ia, ib) = (inside(a), inside(b));
        if ia {
            out.push(a);
        }
        if ia != ib {
            let (ca, cb) = (coord(a), coord(b));
            let t = (c - ca) / (cb - ca);
            let p = if axis == 0 {
                Vec2::new(c, a.y + t * (b.y - a.y))
            } else {
                Vec2::new(a.x + t * (b.x - a.x), c)
            };
            // Avoid duplicating an endpoint that lies on the line.
            if out.last() != Some(&p) && p != b {
                out.push(p);
            }
        }
    }
}

impl Density for Raster {
    fn value(&self, q: Vec2) -> f64 {
        let (i, j) = self.pixel_of(q);
        self.pixel(i, j)
    }

    fn moments(&self, vertices: &[Vec2], origin: Vec2) -> Moments {
        if vertices.len() < 3 {
            return Moments::ZERO;
        }
        let (mut ymin, mut ymax) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in vertices {
            ymin = ymin.min(v.y);
            ymax = ymax.max(v.y);
        }
        let j0 = index(ymin, self.lo.y, self.hi.y, self.ny);
        let j1 = index(ymax, self.lo.y, self.hi.y, self.ny);
        let mut total = Moments::ZERO;
        let (mut tmp, mut strip, mut px_tmp, mut pixel) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for j in j0..=j1 {
            // Row j's strip; the bottom and top rows extend to infinity.
            let src: &[Vec2] = if j > 0 {
                clip_axis(vertices, 1, self.y_line(j), true, &mut tmp);
                &tmp
            } else {
                vertices
            };
            if j + 1 < self.ny {
                clip_axis(src, 1, self.y_line(j + 1), false, &mut strip);
            } else {
                strip.clear();
                strip.extend_from_slice(src);
            }
            if strip.len() < 3 {
                continue;
            }
            let (mut xmin, mut xmax) = (f64::INFINITY, f64::NEG_INFINITY);
            for v in &strip {
                xmin = xmin.min(v.x);
                xmax = xmax.max(v.x);
            }
            let i0 = index(xmin, self.lo.x, self.hi.x, self.nx);
            let i1 = index(xmax, self.lo.x, self.hi.x, self.nx);
            let row = &self.values[j * self.nx..(j + 1) * self.nx];
            if i0 == i1 {
                total += polygon_area_moments(&strip, origin) * row[i0];
                continue;
            }
            for (i, &value) in row.iter().enumerate().take(i1 + 1).skip(i0) {
                let src: &[Vec2] = if i > 0 {
                    clip_axis(&strip, 0, self.x_line(i), true, &mut px_tmp);
                    &px_tmp
                } else {
                    &strip
                };
                if i + 1 < self.nx {
                    clip_axis(src, 0, self.x_line(i + 1), false, &mut pixel);
                } else {
                    pixel.clear();
                    pixel.extend_from_slice(src);
                }
                if pixel.len() >= 3 && value != 0.0 {
                    total += polygon_area_moments(&pixel, origin) * value;
                }
            }
        }
        total
    }
}

// ---------------------------------------------------------------- loaders

/// Reads a raster file, choosing the format by extension (`.csv`/`.txt`,
/// `.pgm`, `.png`, case-insensitive) or else by its first bytes (PNG
/// signature, `P2`/`P5`), CSV otherwise. Image samples become `sample /
/// maxval`; CSV values are taken as they are.
pub fn read_raster_file(path: &Path) -> Result<RasterGrid, DensityError> {
    let bytes = crate::io::read_data_bytes(path).map_err(|source| DensityError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    match ext.as_deref() {
        Some("csv") | Some("txt") => parse_csv(&bytes, path),
        Some("pgm") => parse_pgm(&bytes, path),
        Some("png") => parse_png(&bytes, path),
        _ if bytes.starts_with(b"\x89PNG") => parse_png(&bytes, path),
        _ if bytes.starts_with(b"P2") || bytes.starts_with(b"P5") => parse_pgm(&bytes, path),
        _ => parse_csv(&bytes, path),
    }
}

/// Parses CSV text: numbers separated by commas, one row per line, the
/// **first line the top row** (largest y), like an image. Blank lines are
/// ignored; every row must have the same number of values; values must be
/// finite and non-negative.
pub fn parse_csv(bytes: &[u8], path: &Path) -> Result<RasterGrid, DensityError> {
    let text = std::str::from_utf8(bytes).map_err(|e| DensityError::Decode {
        path: path.into(),
        message: "not UTF-8 text".into(),
        source: Box::new(e),
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut width = 0;
    let mut values = Vec::new();
    let mut height = 0;
    for (k, line) in text.lines().enumerate() {
        let line_no = k + 1;
        if line.trim().is_empty() {
            continue;
        }
        let mut count = 0;
        for (c, field) in line.split(',').enumerate() {
            let field = field.trim();
            let col = c + 1;
            if field.is_empty() {
                return Err(DensityError::file(
                    path,
                    format!("line {line_no}, column {col}: empty value"),
                ));
            }
            let v: f64 = field.parse().map_err(|_| {
                DensityError::file(
                    path,
                    format!("line {line_no}, column {col}: `{field}` is not a number"),
                )
            })?;
            check_value(v, path, &format!("line {line_no}, column {col}"))?;
            values.push(v);
            count += 1;
        }
        if height == 0 {
            width = count;
        } else if count != width {
            return Err(DensityError::file(
                path,
                format!("line {line_no} has {count} values, but the first row has {width}"),
            ));
        }
        height += 1;
    }
    if height == 0 {
        return Err(DensityError::file(path, "the file has no values"));
    }
    Ok(RasterGrid {
        width,
        height,
        values,
    })
}

fn check_value(v: f64, path: &Path, at: &str) -> Result<(), DensityError> {
    if v.is_nan() {
        return Err(DensityError::file(path, format!("{at}: value is NaN")));
    }
    if !v.is_finite() {
        return Err(DensityError::file(
            path,
            format!("{at}: value {v} is not finite"),
        ));
    }
    if v < 0.0 {
        return Err(DensityError::file(
            path,
            format!("{at}: value {v} is negative"),
        ));
    }
    Ok(())
}

/// A cursor over PGM header tokens that skips whitespace and `#` comments and
/// tracks the line number.
struct PgmCursor<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
}

impl<'a> PgmCursor<'a> {
    fn skip_space(&mut self) {
        while self.pos < self.bytes.len() {
            let b = self.bytes[self.pos];
            if b == b'#' {
                while self.pos < self.bytes.len() && self.bytes[self.pos] != b'\n' {
                    self.pos += 1;
                }
            } else if b.is_ascii_whitespace() {
                if b == b'\n' {
                    self.line += 1;
                }
                self.pos += 1;
            } else {
                break;
            }
        }
    }

    /// The next token and the line it is on.
    fn token(&mut self) -> Option<(&'a str, usize)> {
        self.skip_space();
        let start = self.pos;
        while self.pos < self.bytes.len()
            && !self.bytes[self.pos].is_ascii_whitespace()
            && self.bytes[self.pos] != b'#'
        {
            self.pos += 1;
        }
        if start == self.pos {
            return None;
        }
        std::str::from_utf8(&self.bytes[start..self.pos])
            .ok()
            .map(|t| (t, self.line))
    }
}

/// Parses a greyscale PGM image, ASCII (`P2`) or binary (`P5`, one byte per
/// sample when maxval < 256, else two bytes big-endian), maxval 1..=65535.
/// Values are `sample / maxval`, the first row the top row.
pub fn parse_pgm(bytes: &[u8], path: &Path) -> Result<RasterGrid, DensityError> {
    let mut cur = PgmCursor {
        bytes,
        pos: 0,
        line: 1,
    };
    let magic = cur.token().map(|t| t.0);
    let binary = match magic {
        Some("P2") => false,
        Some("P5") => true,
        other => {
            return Err(DensityError::file(
                path,
                format!(
                    "line 1: not a greyscale PGM (expected P2 or P5, found {:?})",
                    other.unwrap_or("")
                ),
            ))
        }
    };
    let mut header = [0usize; 3];
    for (k, name) in ["width", "height", "maxval"].iter().enumerate() {
        let (tok, line) = cur.token().ok_or_else(|| {
            DensityError::file(path, format!("the header ends before the {name}"))
        })?;
        header[k] = tok.parse().map_err(|_| {
            DensityError::file(
                path,
                format!("line {line}: {name} `{tok}` is not a positive integer"),
            )
        })?;
    }
    let [width, height, maxval] = header;
    if width == 0 || height == 0 {
        return Err(DensityError::file(
            path,
            format!("the image is empty ({width} x {height})"),
        ));
    }
    if maxval == 0 || maxval > 65535 {
        return Err(DensityError::file(
            path,
            format!("maxval must be in 1..=65535, got {maxval}"),
        ));
    }
    let n = width
        .checked_mul(height)
        .filter(|&n| n <= 1 << 28)
        .ok_or_else(|| DensityError::file(path, format!("image too large ({width} x {height})")))?;
    let m = maxval as f64;
    let mut values = Vec::with_capacity(n);
    if binary {
        // Exactly one whitespace byte after maxval.
        if cur.pos >= bytes.len() || !bytes[cur.pos].is_ascii_whitespace() {
            return Err(DensityError::file(path, "no whitespace after maxval"));
        }
        let data = &bytes[cur.pos + 1..];
        let bps = if maxval < 256 { 1 } else { 2 };
        if data.len() < n * bps {
            return Err(DensityError::file(
                path,
                format!(
                    "binary data too short: {} bytes for {width} x {height} samples of {bps} byte(s)",
                    data.len()
                ),
            ));
        }
        for k in 0..n {
            let s = if bps == 1 {
                data[k] as usize
            } else {
                ((data[2 * k] as usize) << 8) | data[2 * k + 1] as usize
            };
            if s > maxval {
                return Err(DensityError::file(
                    path,
                    format!(
                        "row {}, column {}: sample {s} exceeds maxval {maxval}",
                        k / width + 1,
                        k % width + 1
                    ),
                ));
            }
            values.push(s as f64 / m);
        }
    } else {
        for k in 0..n {
            let (row, col) = (k / width + 1, k % width + 1);
            let (tok, line) = cur.token().ok_or_else(|| {
                DensityError::file(
                    path,
                    format!("the file ends at row {row}, column {col}: expected {width} x {height} samples"),
                )
            })?;
            let s: usize = tok.parse().map_err(|_| {
                DensityError::file(
                    path,
                    format!("line {line} (row {row}, column {col}): sample `{tok}` is not a non-negative integer"),
                )
            })?;
            if s > maxval {
                return Err(DensityError::file(
                    path,
                    format!(
                        "line {line} (row {row}, column {col}): sample {s} exceeds maxval {maxval}"
                    ),
                ));
            }
            values.push(s as f64 / m);
        }
        if let Some((tok, line)) = cur.token() {
            return Err(DensityError::file(
                path,
                format!("line {line}: unexpected `{tok}` after the {n} samples"),
            ));
        }
    }
    Ok(RasterGrid {
        width,
        height,
        values,
    })
}

/// Parses a PNG image (8 or 16 bits; greyscale used as it is, RGB/RGBA
/// converted by luminance `0.299 R + 0.587 G + 0.114 B`, alpha ignored;
/// palette and low bit depths expanded). Values are `sample / maxval`, the
/// first row the top row.
pub fn parse_png(bytes: &[u8], path: &Path) -> Result<RasterGrid, DensityError> {
    let bad = |e: png::DecodingError| DensityError::Decode {
        path: path.into(),
        message: "invalid PNG".into(),
        source: Box::new(e),
    };
    let mut decoder = png::Decoder::new(bytes);
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().map_err(bad)?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).map_err(bad)?;
    let (color, depth) = reader.output_color_type();
    let (width, height) = (info.width as usize, info.height as usize);
    if width == 0 || height == 0 {
        return Err(DensityError::file(path, "the image is empty"));
    }
    let channels = match color {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => {
            return Err(DensityError::file(
                path,
                "indexed PNG could not be expanded",
            ))
        }
    };
    let (bytes_per_sample, maxval) = match depth {
        png::BitDepth::Eight => (1, 255.0),
        png::BitDepth::Sixteen => (2, 65535.0),
        other => {
            return Err(DensityError::file(
                path,
                format!("unsupported bit depth {other:?} after expansion"),
            ))
        }
    };
    let line = info.line_size;
    let sample = |row: &[u8], k: usize| -> f64 {
        if bytes_per_sample == 1 {
            row[k] as f64
        } else {
            (((row[2 * k] as u32) << 8) | row[2 * k + 1] as u32) as f64
        }
    };
    let mut values = Vec::with_capacity(width * height);
    for r in 0..height {
        let row = &buf[r * line..(r + 1) * line];
        for c in 0..width {
            let base = c * channels;
            let v = if channels >= 3 {
                0.299 * sample(row, base)
                    + 0.587 * sample(row, base + 1)
                    + 0.114 * sample(row, base + 2)
            } else {
                sample(row, base)
            };
            values.push(v / maxval);
        }
    }
    Ok(RasterGrid {
        width,
        height,
        values,
    })
}
