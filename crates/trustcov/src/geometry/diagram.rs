//! The whole power diagram: a parallel map of the per-cell clipper over the
//! sites, with candidates from a spatial index and a provable stopping rule.

use rayon::prelude::*;

use super::power_cell::CellClipper;
use super::spatial_index::distance_to_open_sides;
use super::{ConvexPolygon, PowerCell, Site, SiteGrid, Vec2};

/// The number of sites from which [`power_diagram`] computes cells on
/// several threads.
const PARALLEL_MIN_SITES: usize = 64;

/// The power diagram of a set of sites in an environment: one cell per site,
/// in input order.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PowerDiagram {
    /// The cells, `cells[i]` belonging to site i.
    pub cells: Vec<PowerCell>,
}

impl PowerDiagram {
    /// The number of empty cells.
    pub fn empty_cells(&self) -> usize {
        self.cells.iter().filter(|c| c.is_empty()).count()
    }

    /// The sum of the cells' areas (the area of Q, up to round-off).
    pub fn total_area(&self) -> f64 {
        self.cells.iter().map(PowerCell::area).sum()
    }
}

/// Why a set of sites was rejected by [`validate_sites`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SiteError {
    /// A position with a NaN or infinite coordinate.
    #[error("site {index}: position ({x}, {y}) is not finite")]
    NonFinitePosition {
        /// The site's index.
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
    },
    /// A NaN or infinite weight.
    #[error("site {index}: weight {weight} is not finite")]
    NonFiniteWeight {
        /// The site's index.
        index: usize,
        /// Its weight.
        weight: f64,
    },
    /// A site outside the environment.
    #[error("site {index}: position ({x}, {y}) lies outside the environment")]
    OutsideEnvironment {
        /// The site's index.
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
    },
}

/// Checks that every site has a finite position inside `environment` and a
/// finite weight, naming the first offending site.
pub fn validate_sites(sites: &[Site], environment: &ConvexPolygon) -> Result<(), SiteError> {
    for (index, site) in sites.iter().enumerate() {
        let Vec2 { x, y } = site.position;
        if !site.position.is_finite() {
            return Err(SiteError::NonFinitePosition { index, x, y });
        }
        if !site.weight.is_finite() {
            return Err(SiteError::NonFiniteWeight {
                index,
                weight: site.weight,
            });
        }
        if !environment.contains(site.position) {
            return Err(SiteError::OutsideEnvironment { index, x, y });
        }
    }
    Ok(())
}

/// Computes the power diagram (eq. 1) of `sites` inside `environment`, one
/// cell per site in parallel (rayon); the result does not depend on the
/// number of threads.
///
/// Candidates for cell i come from a [`SiteGrid`], ring by ring outwards.
/// The search stops by this rule: a site j can cut the cell only if some
/// vertex v of the current cell is nearer to it in power distance,
/// `|v - p_j|^2 - w_j < |v - p_i|^2 - w_i`; every site not yet seen lies
/// beyond the square of rings searched so far, at least `D_v` (v's distance
/// to that square's open sides) from v, with `w_j <= w_max`; so once
/// `D_v^2 - w_max >= |v - p_i|^2 - w_i` holds at every vertex, the cell is
/// final. (It implies the coarser rule `d < R + sqrt(R^2 + w_max - w_i)`
/// for a site at distance d, R being the cell's largest vertex distance.) With weights small next to the squared
/// spacing of the sites, each cell needs O(1) candidates and the diagram costs
/// O(n) after an O(n) bucketing.
///
/// Shared edges shorter than the clipping tolerance (`1e-12` times the
/// diameter of Q) are dropped, and an edge that only one of its two cells
/// found is dropped too, so that the neighbour relation is symmetric.
///
/// Sites are expected to be finite (see [`validate_sites`]); non-finite input
/// gives meaningless cells but never a panic.
pub fn power_diagram(sites: &[Site], environment: &ConvexPolygon) -> PowerDiagram {
    let positions: Vec<Vec2> = sites.iter().map(|s| s.position).collect();
    let grid = SiteGrid::new(&positions);
    // Sites copied in bucket order, so that a ring's sites sit together in
    // memory; cells are computed in that order too and put back in place.
    let ordered: Vec<(usize, Site)> = (0..grid.len())
        .map(|slot| {
            let i = grid.site_at(slot);
            (i, sites[i])
        })
        .collect();
    let max_weight = sites
        .iter()
        .map(|s| s.weight)
        .fold(f64::NEG_INFINITY, f64::max);
    let search = Search {
        grid: &grid,
        ordered: &ordered,
        max_weight,
    };
    let scratch = || (CellClipper::new(environment), Vec::with_capacity(64));
    let one = |(clipper, candidates): &mut (CellClipper<'_>, Vec<(f64, usize)>),
               &(i, site): &(usize, Site)| search.cell(i, site, clipper, candidates);
    // Below a few dozen sites, handing cells to other threads costs more than
    // computing them; the cells are the same either way.
    let computed: Vec<PowerCell> = if sites.len() >= PARALLEL_MIN_SITES {
        ordered.par_iter().map_init(scratch, one).collect()
    } else {
        let mut state = scratch();
        ordered.iter().map(|entry| one(&mut state, entry)).collect()
    };
    let mut cells = vec![PowerCell::default(); sites.len()];
    for cell in computed {
        let i = cell.site;
        cells[i] = cell;
    }
    symmetrize_neighbors(&mut cells);
    PowerDiagram { cells }
}

/// What the candidate search of every cell shares.
struct Search<'a> {
    grid: &'a SiteGrid,
    ordered: &'a [(usize, Site)],
    max_weight: f64,
}

impl Search<'_> {
    /// Cell `i`, clipped by candidates from the grid ring by ring until the
    /// stopping rule of [`power_diagram`] says no farther site can cut.
    fn cell(
        &self,
        i: usize,
        site: Site,
        clipper: &mut CellClipper<'_>,
        candidates: &mut Vec<(f64, usize)>,
    ) -> PowerCell {
        let grid = self.grid;
        clipper.start(i, site);
        let bucket = grid.bucket_of(site.position);
        let last_ring = grid.last_ring(bucket);
        // Rings 0 and 1 first, nearest first: they hold the nearest
        // neighbours, which cut the cell down to nearly its final size.
        candidates.clear();
        for ring in 0..=1.min(last_ring) {
            grid.visit_ring(bucket, ring, |slots| {
                for slot in slots {
                    let (j, other) = self.ordered[slot];
                    if j != i {
                        let d2 = (other.position - site.position).norm_squared();
                        candidates.push((d2, slot));
                    }
                }
            });
        }
        candidates.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for &(d2, slot) in candidates.iter() {
            if !self.try_clip(clipper, d2, slot) {
                return clipper.finish();
            }
        }
        let mut ring = 1;
        while ring < last_ring && !self.search_is_complete(clipper, site, bucket, ring) {
            ring += 1;
            let mut alive = true;
            grid.visit_ring(bucket, ring, |slots| {
                for slot in slots {
                    if alive {
                        let d2 = (self.ordered[slot].1.position - site.position).norm_squared();
                        alive = self.try_clip(clipper, d2, slot);
                    }
                }
            });
            if !alive {
                break;
            }
        }
        clipper.finish()
    }

    /// Clips by the site in `slot` (at squared distance `d2`) unless it
    /// provably cannot cut; false once the cell is empty.
    #[inline]
    fn try_clip(&self, clipper: &mut CellClipper<'_>, d2: f64, slot: usize) -> bool {
        let (j, other) = self.ordered[slot];
        if d2 > 0.0 && !clipper.may_cut(d2.sqrt(), other.weight) {
            return true;
        }
        clipper.clip(j, other)
    }

    /// The stopping rule: a site j cuts the cell only if some vertex v has
    /// `|v - p_j|^2 - w_j < |v - p_i|^2 - w_i`. Every site outside rings
    /// `0..=ring` is at least `D_v = grid.distance_beyond(v, ..)` from v and
    /// has `w_j <= w_max`, so none can cut once every vertex satisfies
    /// `D_v^2 - w_max >= |v - p_i|^2 - w_i`.
    fn search_is_complete(
        &self,
        clipper: &CellClipper<'_>,
        site: Site,
        bucket: (usize, usize),
        ring: usize,
    ) -> bool {
        let slack = self.max_weight - site.weight;
        let square = self.grid.ring_square(bucket, ring);
        clipper.vertices().all(|v| {
            let reach = distance_to_open_sides(site.position + v, &square);
            reach * reach >= v.norm_squared() + slack
        })
    }
}

/// Drops every shared edge that the cell on its other side did not find
/// (an edge at the clipping tolerance can be seen from one side only).
fn symmetrize_neighbors(cells: &mut [PowerCell]) {
    let one_sided = |cell: &PowerCell| -> Vec<(usize, usize)> {
        cell.neighbors
            .iter()
            .filter(|edge| {
                !cells
                    .get(edge.site)
                    .is_some_and(|other| other.neighbors.iter().any(|e| e.site == cell.site))
            })
            .map(|edge| (cell.site, edge.site))
            .collect()
    };
    // Almost always empty: collect the exceptions, then remove them.
    let drop: Vec<(usize, usize)> = if cells.len() >= PARALLEL_MIN_SITES {
        cells.par_iter().flat_map_iter(one_sided).collect()
    } else {
        cells.iter().flat_map(one_sided).collect()
    };
    for (i, j) in drop {
        cells[i].neighbors.retain(|e| e.site != j);
    }
}
