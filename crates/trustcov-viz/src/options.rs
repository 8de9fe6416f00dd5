//! What the caller can choose about the figures, and the default choice of
//! highlighted robots.

/// Beyond this many robots the configuration figures drop what would clutter
/// them: index labels, trajectories and the ordinary-Voronoi overlay.
pub const MAX_DETAILED_ROBOTS: usize = 60;

/// Beyond this many robots the configuration figure is a PNG only, its
/// cells painted as pixels (and a zoom on a few hundred of them drawn as
/// polygons), and no animation is drawn: a polygon per cell would make SVG
/// files of hundreds of megabytes.
pub const MAX_VECTOR_CELLS: usize = 10_000;

/// Options of the figures.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotOptions {
    /// Write `animation.gif` (default true).
    pub animation: bool,
    /// Overlay the ordinary Voronoi cells, dashed, on the final configuration
    /// panel, as in Fig. 1 (default true).
    pub voronoi_overlay: bool,
    /// Robots (0-based) highlighted in the weights and w - h plots; `None`
    /// picks the robot whose health differs most from the others' (or, when
    /// all healths are equal, the one whose initial weight differs most).
    pub highlight: Option<Vec<usize>>,
    /// Upper bound on the animation's frames (default 100).
    pub max_frames: usize,
    /// Upper bound on the size of `animation.gif` in bytes (default 3 MB):
    /// when the frames do not fit, every other frame is dropped (first and
    /// last kept) until they do.
    pub max_animation_bytes: usize,
}

impl Default for PlotOptions {
    fn default() -> Self {
        PlotOptions {
            animation: true,
            voronoi_overlay: true,
            highlight: None,
            max_frames: 100,
            max_animation_bytes: 3_000_000,
        }
    }
}

/// The robots to highlight by default: the one whose health differs most
/// from the mean of the others; when all healths are equal, the one whose
/// initial weight does; none when those are equal too.
pub fn default_highlight(h: &[f64], w0: &[f64]) -> Vec<usize> {
    fn odd_one(v: &[f64]) -> Option<usize> {
        let n = v.len();
        if n < 2 {
            return None;
        }
        let total: f64 = v.iter().sum();
        let scale = v.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-12);
        let (mut best, mut arg) = (0.0, None);
        for (i, &x) in v.iter().enumerate() {
            let others = (total - x) / (n - 1) as f64;
            let d = (x - others).abs();
            if d > best && d > 1e-9 * scale {
                best = d;
                arg = Some(i);
            }
        }
        arg
    }
    odd_one(h).or_else(|| odd_one(w0)).into_iter().collect()
}
