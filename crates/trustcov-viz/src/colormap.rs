//! A perceptually uniform sequential colour map (viridis), given as a table
//! of anchor colours and interpolated linearly in sRGB between them.

use plotters::style::RGBColor;

/// Viridis at 0, 0.1, ..., 1 (the published anchor values of the map).
const VIRIDIS: [(u8, u8, u8); 11] = [
    (0x44, 0x01, 0x54),
    (0x48, 0x24, 0x75),
    (0x41, 0x44, 0x87),
    (0x35, 0x5f, 0x8d),
    (0x2a, 0x78, 0x8e),
    (0x21, 0x91, 0x8c),
    (0x22, 0xa8, 0x84),
    (0x44, 0xbf, 0x70),
    (0x7a, 0xd1, 0x51),
    (0xbd, 0xdf, 0x26),
    (0xfd, 0xe7, 0x25),
];

/// The colour of `s` in [0, 1] (clamped; NaN maps to 0).
pub fn viridis(s: f64) -> RGBColor {
    let s = if s.is_nan() { 0.0 } else { s.clamp(0.0, 1.0) };
    let x = s * (VIRIDIS.len() - 1) as f64;
    let k = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - k as f64;
    let (a, b) = (VIRIDIS[k], VIRIDIS[k + 1]);
    let mix = |u: u8, v: u8| (u as f64 + (v as f64 - u as f64) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// `c` mixed with white: `amount` 0 keeps `c`, 1 gives white.
pub fn lighten(c: RGBColor, amount: f64) -> RGBColor {
    let m = |u: u8| {
        (u as f64 + (255.0 - u as f64) * amount)
            .round()
            .clamp(0.0, 255.0) as u8
    };
    RGBColor(m(c.0), m(c.1), m(c.2))
}

/// A linear map of values onto [0, 1] for colouring, widened when the range
/// is (nearly) empty so that equal values get the middle colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColorScale {
    /// Value at the bottom of the colour bar.
    pub lo: f64,
    /// Value at the top of the colour bar.
    pub hi: f64,
}

impl ColorScale {
    /// The scale spanning `values` (finite ones only).
    pub fn spanning(values: impl IntoIterator<Item = f64>) -> ColorScale {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.into_iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if !lo.is_finite() {
            return ColorScale { lo: 0.0, hi: 1.0 };
        }
        let span = hi - lo;
        let min_span = 0.1 * lo.abs().max(hi.abs()).max(1e-3);
        if span < min_span {
            let mid = 0.5 * (lo + hi);
            lo = mid - 0.5 * min_span;
            hi = mid + 0.5 * min_span;
        }
        ColorScale { lo, hi }
    }

    /// Where `v` falls on the scale, in [0, 1].
    pub fn unit(&self, v: f64) -> f64 {
        ((v - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0)
    }

    /// The fill colour of a cell with weight `v` (viridis, lightened a little so
    /// that black markers and labels stay readable on it).
    pub fn fill(&self, v: f64) -> RGBColor {
        lighten(viridis(self.unit(v)), CELL_LIGHTEN)
    }
}

/// How much cell colours are mixed with white.
pub const CELL_LIGHTEN: f64 = 0.25;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn anchors_are_hit_exactly_and_ends_clamp() {
        for (k, &(r, g, b)) in VIRIDIS.iter().enumerate() {
            assert_eq!(viridis(k as f64 / 10.0), RGBColor(r, g, b));
        }
        assert_eq!(viridis(-3.0), viridis(0.0));
        assert_eq!(viridis(7.0), viridis(1.0));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
    }

    #[test]
    fn map_gets_lighter_monotonically() {
        // Viridis is monotone in lightness; a luma proxy must increase.
        let luma = |c: RGBColor| 0.299 * c.0 as f64 + 0.587 * c.1 as f64 + 0.114 * c.2 as f64;
        let mut prev = -1.0;
        for k in 0..=100 {
            let l = luma(viridis(k as f64 / 100.0));
            assert!(l > prev - 1.0, "luma dropped at {k}");
            prev = l;
        }
    }

    #[test]
    fn degenerate_scale_is_widened_around_the_value() {
        let s = ColorScale::spanning([1.0, 1.0, 1.0]);
        assert!(s.lo < 1.0 && s.hi > 1.0);
        assert!((s.unit(1.0) - 0.5).abs() < 1e-12);
        let s = ColorScale::spanning([0.2, 1.0]);
        assert_eq!((s.lo, s.hi), (0.2, 1.0));
    }
}
