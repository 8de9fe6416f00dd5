//! Per-robot curves over time (trust weights, w - h; Figs. 5, 7, 9 right):
//! one line per robot in its own colour while they can be told apart, and
//! quantile bands of the robots beyond that. Highlighted robots are always
//! drawn as lines of their own, on top.

use crate::data::Frame;
use crate::figures::{Band, LinePanel, Series, BLUE, PALETTE};
use plotters::style::RGBColor;

/// Up to this many robots get a line and a colour each; more are drawn as
/// quantile bands.
pub const MAX_DISTINCT_CURVES: usize = 12;

/// The colours of robots 1..=12 (robot index 0..=11): the ten of Tableau's
/// category10, then a dark indigo and an olive from category20b.
pub const ROBOT_COLORS: [RGBColor; MAX_DISTINCT_CURVES] = [
    RGBColor(0x1f, 0x77, 0xb4),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x7f, 0x7f, 0x7f),
    RGBColor(0xbc, 0xbd, 0x22),
    RGBColor(0x17, 0xbe, 0xcf),
    RGBColor(0x39, 0x3b, 0x79),
    RGBColor(0x63, 0x79, 0x39),
];

/// Fill of the 5-95 % band.
const BAND_OUTER: RGBColor = RGBColor(0xc6, 0xdb, 0xef);
/// Fill of the 25-75 % band.
const BAND_INNER: RGBColor = RGBColor(0x6b, 0xae, 0xd6);
/// The thin lines of the smallest and largest value.
const EXTREMES: RGBColor = RGBColor(0x99, 0x99, 0x99);

/// The `q`-quantile of `sorted` (ascending, not empty), interpolated
/// linearly between order statistics (Hyndman and Fan's type 7, the default
/// of R and NumPy).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    let h = (sorted.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let (k, f) = (h.floor() as usize, h - h.floor());
    match sorted.get(k + 1) {
        Some(&next) if f > 0.0 => sorted[k] + f * (next - sorted[k]),
        _ => sorted[k],
    }
}

/// How the curves of one quantity are drawn.
pub struct CurveSpec<'a> {
    /// Panel title.
    pub title: &'a str,
    /// y axis label.
    pub y_desc: &'a str,
    /// Number of recorded robots (the frames' length).
    pub n: usize,
    /// The robot index (0-based) of each recorded robot: `0..n`, or a
    /// sample out of `swarm` robots.
    pub robot_ids: &'a [usize],
    /// The number of robots of the swarm (`n` unless the frames hold a
    /// sample; then the band labels say so).
    pub swarm: usize,
    /// The (thinned) recorded steps.
    pub frames: &'a [Frame],
    /// Highlighted robots (places in the frames, 0-based).
    pub highlight: &'a [usize],
    /// Legend entry of a highlighted robot (by its place in the frames).
    pub highlight_label: &'a dyn Fn(usize) -> String,
    /// The quantity of the robot at place `i` of a frame.
    pub value: &'a dyn Fn(&Frame, usize) -> f64,
}

impl CurveSpec<'_> {
    /// The panel: distinct lines for at most [`MAX_DISTINCT_CURVES`] robots,
    /// quantile bands of the others beyond that, highlighted robots on top.
    pub fn panel(&self) -> LinePanel {
        let others: Vec<usize> = (0..self.n)
            .filter(|i| !self.highlight.contains(i))
            .collect();
        let (bands, mut series) = if self.n <= MAX_DISTINCT_CURVES {
            (Vec::new(), self.distinct_lines(&others))
        } else {
            self.quantile_bands(&others)
        };
        for (k, &i) in self.highlight.iter().enumerate() {
            let color = if self.n <= MAX_DISTINCT_CURVES {
                ROBOT_COLORS[i]
            } else {
                PALETTE[k % PALETTE.len()]
            };
            series.push(Series {
                label: Some((self.highlight_label)(i)),
                points: self.line(i),
                color,
                width: 5,
                dashed: false,
            });
        }
        LinePanel {
            title: self.title.into(),
            x_desc: "t [s]".into(),
            y_desc: self.y_desc.into(),
            bands,
            series,
        }
    }

    fn line(&self, i: usize) -> Vec<(f64, f64)> {
        self.frames
            .iter()
            .map(|f| (f.t, (self.value)(f, i)))
            .collect()
    }

    /// One line per robot, coloured by its number, labelled as in the
    /// configuration figures (robot index + 1).
    fn distinct_lines(&self, robots: &[usize]) -> Vec<Series> {
        robots
            .iter()
            .map(|&i| Series {
                label: Some(format!("robot {}", self.robot_ids[i] + 1)),
                points: self.line(i),
                color: ROBOT_COLORS[i],
                width: 2,
                dashed: false,
            })
            .collect()
    }

    /// The median, 25-75 % and 5-95 % bands and the extremes of `robots` at
    /// each step.
    fn quantile_bands(&self, robots: &[usize]) -> (Vec<Band>, Vec<Series>) {
        if robots.is_empty() {
            return (Vec::new(), Vec::new());
        }
        let who = match (self.n < self.swarm, self.highlight.is_empty()) {
            (true, true) => format!("sample of {} robots", self.n),
            (true, false) => format!("rest of the sample of {}", self.n),
            (false, true) => format!("robots 1..{}", self.n),
            (false, false) => "others".to_string(),
        };
        let t: Vec<f64> = self.frames.iter().map(|f| f.t).collect();
        let qs = [0.0, 0.05, 0.25, 0.5, 0.75, 0.95, 1.0];
        let mut curves: Vec<Vec<f64>> = vec![Vec::with_capacity(t.len()); qs.len()];
        let mut values = Vec::with_capacity(robots.len());
        for f in self.frames {
            values.clear();
            values.extend(robots.iter().map(|&i| (self.value)(f, i)));
            values.sort_by(f64::total_cmp);
            for (curve, &q) in curves.iter_mut().zip(&qs) {
                curve.push(quantile(&values, q));
            }
        }
        let band = |label: String, lo: usize, hi: usize, color| Band {
            label: Some(label),
            t: t.clone(),
            lower: curves[lo].clone(),
            upper: curves[hi].clone(),
            color,
        };
        let bands = vec![
            band(format!("{who}: 5-95 %"), 1, 5, BAND_OUTER),
            band(format!("{who}: 25-75 %"), 2, 4, BAND_INNER),
        ];
        let curve = |k: usize| t.iter().copied().zip(curves[k].iter().copied()).collect();
        let series = vec![
            Series {
                label: Some(format!("{who}: min and max")),
                points: curve(0),
                color: EXTREMES,
                width: 1,
                dashed: false,
            },
            Series {
                label: None,
                points: curve(6),
                color: EXTREMES,
                width: 1,
                dashed: false,
            },
            Series {
                label: Some(format!("{who}: median")),
                points: curve(3),
                color: BLUE,
                width: 3,
                dashed: false,
            },
        ];
        (bands, series)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert_eq!(quantile(&v, 1.0), 4.0);
        assert!((quantile(&v, 0.25) - 1.75).abs() < 1e-12);
        assert!((quantile(&v, 0.5) - 2.5).abs() < 1e-12);
        assert_eq!(quantile(&[7.0], 0.3), 7.0);
        // Against counting: at least q of the values lie at or below it.
        let w: Vec<f64> = (0..101).map(|k| (k * k) as f64).collect();
        for q in [0.05, 0.25, 0.5, 0.75, 0.95] {
            let x = quantile(&w, q);
            let below = w.iter().filter(|&&v| v <= x).count() as f64 / w.len() as f64;
            assert!(below >= q, "{q}: {below}");
        }
    }

    #[test]
    fn robot_colours_are_distinct() {
        for (a, ca) in ROBOT_COLORS.iter().enumerate() {
            for cb in &ROBOT_COLORS[a + 1..] {
                let d = (ca.0 as i32 - cb.0 as i32).pow(2)
                    + (ca.1 as i32 - cb.1 as i32).pow(2)
                    + (ca.2 as i32 - cb.2 as i32).pow(2);
                assert!(d > 40 * 40, "{ca:?} and {cb:?} too close");
            }
        }
    }
}
