//! The ranges of numbers a scenario, a density or a set of sites may hold, in
//! one place for every layer (geometry, density, scenario validation), and
//! the way numbers are printed in messages.
//!
//! Outside these ranges `f64` arithmetic no longer gives the right answer
//! silently: second moments of a cell grow as `phi * L^4` (`L` = the size of
//! Q), and the power diagram compares squared distances, so lengths must stay
//! well inside `1e-150 .. 1e150`, and a region far from the origin loses the
//! digits that tell its points apart.
//!
//! | limit | value | why |
//! |---|---|---|
//! | [`MAX_COORDINATE`] | 1e9 | `L^4 * phi` stays below 1e137 with densities up to [`MAX_DENSITY`] |
//! | [`MIN_DIAMETER`] | 1e-6 | `L^4` stays above 1e-24, far from underflow |
//! | [`MIN_RELATIVE_DIAMETER`] | 1e-6 | Q's diameter over its largest `|coordinate|`: keeps 10 significant digits for positions inside Q |
//! | [`MIN_RELATIVE_WIDTH`] | 1e-6 | Q's width (its narrowest extent) over its largest `|coordinate|`: the same across a thin Q |
//! | [`MAX_ASPECT_RATIO`] | 1e6 | Q's diameter over its width: the clipping tolerance, `1e-12` of the diameter, stays below `1e-6` of the width |
//! | [`MAX_DENSITY`], [`MIN_DENSITY`] | 1e100, 1e-100 | masses and costs (`phi * L^4`) stay finite and normal |
//! | [`MAX_WEIGHT`] | 1e18 | weights and health are squared lengths: `MAX_COORDINATE^2` |
//! | [`MAX_STEPS`] | 1e9 | the longest run `t_end / dt` accepted at all (the CLI asks before far fewer) |

/// Largest `|x|` or `|y|` of a vertex, box corner, position, cluster centre or
/// Gaussian mean; also the largest Gaussian `sigma` and cluster `sigma`.
pub const MAX_COORDINATE: f64 = 1e9;
/// Smallest diameter of Q.
pub const MIN_DIAMETER: f64 = 1e-6;
/// Smallest ratio of Q's diameter to its largest `|coordinate|` (when that is
/// above 1).
pub const MIN_RELATIVE_DIAMETER: f64 = 1e-6;
/// Smallest ratio of Q's width (the least distance between two parallel
/// lines holding it) to its largest `|coordinate|`.
pub const MIN_RELATIVE_WIDTH: f64 = 1e-6;
/// Largest ratio of Q's diameter to its width: past about 1e12 the clipping
/// tolerance (`1e-12` of the diameter) is the width itself and every cell
/// has area 0.
pub const MAX_ASPECT_RATIO: f64 = 1e6;
/// Largest density value: a uniform `value`, a mixture's `floor` and
/// `amplitude`s, a raster's `scale` and `floor`, and the mean of phi over Q.
pub const MAX_DENSITY: f64 = 1e100;
/// Smallest mean of phi over Q.
pub const MIN_DENSITY: f64 = 1e-100;
/// Largest `|w0|` and `|h|`.
pub const MAX_WEIGHT: f64 = 1e18;
/// Largest number of steps `t_end / dt`.
pub const MAX_STEPS: f64 = 1e9;

/// `x` in the shortest form that reads back to the same number: plain for
/// ordinary magnitudes (`0.25`, `1000`), scientific otherwise (`1e300`,
/// `1.5e-140`), never hundreds of digits.
pub fn fmt_num(x: f64) -> String {
    crate::io::fmt_plain_within(x, 1e-4..1e9)
}
/// Largest number of robots.
pub const MAX_ROBOTS: usize = 10_000_000;
