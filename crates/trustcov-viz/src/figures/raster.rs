//! Cells painted into pixels: a configuration of many robots drawn as an
//! image (each pixel takes the colour of the cell holding its centre)
//! instead of a polygon per cell, so that a figure of a million cells stays
//! a small PNG.

use trustcov::Vec2;

/// A rectangle of data coordinates shown on `width x height` pixels: pixel
/// `(c, r)` (column from the left, row from the top) covers
/// `[x0 + c dx, x0 + (c + 1) dx] x [y1 - (r + 1) dy, y1 - r dy]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelView {
    /// Smallest x shown (left edge).
    pub x0: f64,
    /// Largest x shown (right edge).
    pub x1: f64,
    /// Smallest y shown (bottom edge).
    pub y0: f64,
    /// Largest y shown (top edge).
    pub y1: f64,
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
}

impl PixelView {
    /// `q` in pixel units: (column, row) as real numbers, pixel centres at
    /// half-integers.
    fn to_pixel(self, q: Vec2) -> (f64, f64) {
        (
            (q.x - self.x0) / (self.x1 - self.x0) * self.width as f64,
            (self.y1 - q.y) / (self.y1 - self.y0) * self.height as f64,
        )
    }
}

/// Which cell holds each pixel's centre, row-major from the top row
/// (`None`: no cell, e.g. outside the environment). `cells` are convex
/// polygons (an empty vector is an empty cell); where cells overlap on a
/// shared edge the later one wins.
pub fn paint_cells(cells: &[Vec<Vec2>], view: PixelView) -> Vec<Option<u32>> {
    let (w, h) = (view.width, view.height);
    let mut owner = vec![None; w * h];
    let mut pix: Vec<(f64, f64)> = Vec::new();
    for (k, cell) in cells.iter().enumerate() {
        if cell.len() < 3 {
            continue;
        }
        pix.clear();
        pix.extend(cell.iter().map(|&q| view.to_pixel(q)));
        let (vmin, vmax) = pix
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                (a.min(p.1), b.max(p.1))
            });
        // Rows whose centre r + 1/2 lies in [vmin, vmax).
        let r0 = (vmin - 0.5).ceil().max(0.0) as usize;
        let r1 = ((vmax - 0.5).ceil().max(0.0) as usize).min(h);
        for r in r0..r1 {
            let v = r as f64 + 0.5;
            // The convex polygon's chord on the line of row centres.
            let (mut ua, mut ub) = (f64::INFINITY, f64::NEG_INFINITY);
            for (j, &a) in pix.iter().enumerate() {
                let b = pix[(j + 1) % pix.len()];
                if (a.1 <= v && v < b.1) || (b.1 <= v && v < a.1) {
                    let u = a.0 + (v - a.1) / (b.1 - a.1) * (b.0 - a.0);
                    ua = ua.min(u);
                    ub = ub.max(u);
                }
            }
            if ua > ub {
                continue;
            }
            // Columns whose centre c + 1/2 lies in [ua, ub).
            let c0 = (ua - 0.5).ceil().max(0.0) as usize;
            let c1 = ((ub - 0.5).ceil().max(0.0) as usize).min(w);
            for slot in &mut owner[r * w + c0.min(c1)..r * w + c1] {
                *slot = Some(k as u32);
            }
        }
    }
    owner
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: f64, y0: f64, s: f64) -> Vec<Vec2> {
        vec![
            Vec2::new(x0, y0),
            Vec2::new(x0 + s, y0),
            Vec2::new(x0 + s, y0 + s),
            Vec2::new(x0, y0 + s),
        ]
    }

    /// A grid of cells covering the view: every pixel is painted once, by
    /// the cell holding its centre (checked by brute force).
    #[test]
    fn a_partition_paints_every_pixel_with_the_cell_holding_its_centre() {
        let view = PixelView {
            x0: 0.0,
            x1: 3.0,
            y0: 0.0,
            y1: 2.0,
            // No pixel centre on a cell edge (where either cell is right).
            width: 61,
            height: 38,
        };
        let mut cells = Vec::new();
        for j in 0..2 {
            for i in 0..3 {
                cells.push(square(i as f64, j as f64, 1.0));
            }
        }
        let owner = paint_cells(&cells, view);
        for r in 0..view.height {
            for c in 0..view.width {
                let x = (c as f64 + 0.5) / view.width as f64 * 3.0;
                let y = 2.0 - (r as f64 + 0.5) / view.height as f64 * 2.0;
                let want = (y.floor() as usize) * 3 + x.floor() as usize;
                assert_eq!(owner[r * view.width + c], Some(want as u32), "({c}, {r})");
            }
        }
    }

    #[test]
    fn a_triangle_covers_about_its_area_in_pixels() {
        let view = PixelView {
            x0: 0.0,
            x1: 1.0,
            y0: 0.0,
            y1: 1.0,
            width: 400,
            height: 400,
        };
        let tri = vec![
            Vec2::new(0.1, 0.1),
            Vec2::new(0.9, 0.2),
            Vec2::new(0.4, 0.8),
        ];
        let area = 0.5 * ((0.8f64 * 0.7) - (0.1 * 0.3)).abs();
        let owner = paint_cells(&[tri, Vec::new()], view);
        let painted = owner.iter().filter(|o| o.is_some()).count() as f64 / 160_000.0;
        assert!((painted - area).abs() < 0.01, "{painted} vs {area}");
        assert!(owner.iter().all(|o| o.is_none() || *o == Some(0)));
    }
}
