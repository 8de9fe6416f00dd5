//! A power cell computed from the sites a robot has heard, with a proof that
//! no site it has not heard can cut it.
//!
//! A robot hears only the robots within its communication range `R_c`. Every
//! unheard site j is farther than `R_c` from `p_i` and (by a team-agreed bound)
//! has weight at most `w_max`. Clipping by more sites only shrinks a cell, so
//! the cell built from the heard sites contains the true one, and the two are
//! equal when no unheard site can cut it. Site j cuts only if some vertex v of
//! the cell is nearer to it in power distance,
//! `|v - p_j|^2 - w_j < |v - p_i|^2 - w_i`. With `r_v = |v - p_i|` and
//! `|v - p_j| >= d - r_v`, that is impossible for every vertex once
//! `d >= r_v + sqrt(r_v^2 + w_max - w_i)`; the expression grows with `r_v`, so
//! the farthest vertex (`R`) decides: the cell is certified when
//! `R + sqrt(R^2 + w_max - w_i) <= R_c` (the stopping rule of
//! [`power_diagram`](super::power_diagram), with `R_c` as the search radius).

use super::{power_cell, ConvexPolygon, PowerCell, Site};

/// A cell from the heard sites, and whether it is proven exact.
#[derive(Clone, Debug, PartialEq)]
pub struct CertifiedCell {
    /// The cell clipped by every heard site (a superset of the true cell).
    pub cell: PowerCell,
    /// The communication radius the proof needs: an unheard site can cut the
    /// cell only if it is nearer than this to the site (0 for an empty cell,
    /// which no further site can change).
    pub required_radius: f64,
    /// True when `required_radius <= comm_range`: no unheard site can cut the
    /// cell, so it equals the cell of the whole diagram.
    pub certified: bool,
}

/// The power cell (eq. 1) of site `index` from the `heard` sites, certified
/// against every site farther than `comm_range` from it whose weight is at
/// most `w_max` (see the module documentation for the proof).
///
/// The heard sites are clipped nearest first (the order of `heard` does not
/// matter). An infinite `comm_range` certifies every cell.
///
/// ```
/// use trustcov::geometry::{certified_power_cell, Site};
/// use trustcov::{ConvexPolygon, Vec2};
/// let q = ConvexPolygon::rectangle(0.0, 0.0, 10.0, 1.0).unwrap();
/// let me = Site::new(Vec2::new(0.5, 0.5), 0.0);
/// let heard = [(1, Site::new(Vec2::new(1.5, 0.5), 0.0))];
/// // The cell reaches x = 1, so its farthest vertex is sqrt(0.5^2 + 0.5^2) away.
/// let c = certified_power_cell(0, me, &heard, &q, 2.0, 0.0);
/// assert!(c.certified);
/// assert!((c.required_radius - 2.0 * 0.5f64.sqrt()).abs() < 1e-12);
/// let c = certified_power_cell(0, me, &heard, &q, 1.0, 0.0);
/// assert!(!c.certified);
/// ```
pub fn certified_power_cell(
    index: usize,
    site: Site,
    heard: &[(usize, Site)],
    environment: &ConvexPolygon,
    comm_range: f64,
    w_max: f64,
) -> CertifiedCell {
    let mut sorted: Vec<(f64, usize, Site)> = heard
        .iter()
        .filter(|(j, _)| *j != index)
        .map(|&(j, s)| ((s.position - site.position).norm_squared(), j, s))
        .collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let candidates: Vec<(usize, Site)> = sorted.into_iter().map(|(_, j, s)| (j, s)).collect();
    let cell = power_cell(index, site, &candidates, environment);
    let required_radius = required_radius(&cell, site, w_max);
    CertifiedCell {
        certified: required_radius <= comm_range,
        cell,
        required_radius,
    }
}

/// `max_v r_v + sqrt(max(r_v^2 + w_max - w_i, 0))` over the cell's vertices.
fn required_radius(cell: &PowerCell, site: Site, w_max: f64) -> f64 {
    if cell.is_empty() {
        return 0.0;
    }
    let r = cell
        .vertices
        .iter()
        .map(|v| v.distance(site.position))
        .fold(0.0, f64::max);
    // The weights' difference first: at |w| = 1e18 the sum r^2 + w_max
    // would keep no digit of r^2.
    r + (r * r + (w_max - site.weight)).max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{power_diagram, Vec2};

    /// Against the global diagram: every certified cell equals the true cell,
    /// for several ranges and random weights.
    #[test]
    fn certified_cells_equal_the_global_diagram() {
        let q = ConvexPolygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap();
        let sites: Vec<Site> = (0..200)
            .map(|k| {
                let t = k as f64;
                Site::new(
                    Vec2::new(
                        (t * 0.754_877).fract() * 10.0,
                        (t * 0.569_84).fract() * 10.0,
                    ),
                    0.3 * (t * 2.3).sin(),
                )
            })
            .collect();
        let w_max = sites.iter().map(|s| s.weight).fold(f64::MIN, f64::max);
        let truth = power_diagram(&sites, &q);
        for range in [0.5, 1.0, 2.0, 20.0] {
            let mut certified = 0;
            for (i, s) in sites.iter().enumerate() {
                let heard: Vec<(usize, Site)> = sites
                    .iter()
                    .enumerate()
                    .filter(|(_, o)| o.position.distance(s.position) <= range)
                    .map(|(j, &o)| (j, o))
                    .collect();
                let c = certified_power_cell(i, *s, &heard, &q, range, w_max);
                if c.certified {
                    certified += 1;
                    assert!((c.cell.area() - truth.cell(i).area()).abs() < 1e-9);
                }
                // Never smaller than the truth: unheard sites can only cut.
                assert!(c.cell.area() >= truth.cell(i).area() - 1e-9);
            }
            if range >= 20.0 {
                assert_eq!(certified, sites.len());
            }
            if range <= 0.5 {
                assert!(certified < sites.len());
            }
        }
    }
}
