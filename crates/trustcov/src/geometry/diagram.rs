//! The whole power diagram: a parallel map of the per-cell clipper over the
//! sites, with candidates from a spatial index and a provable stopping rule.

use rayon::prelude::*;

use super::power_cell::CellClipper;
use super::{ConvexPolygon, PowerCell, Site, SiteTree, Vec2};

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
/// Candidates for cell i come from a [`SiteTree`], a k-d tree whose nodes
/// know the bounding box of their sites and their largest weight. The cell is
/// first clipped by the sites of the smallest tree node around `p_i` holding
/// at least 16 sites, nearest first; then the tree is searched from the root,
/// nearer child first, and a node is skipped by this rule: a site j cuts the
/// cell only if some vertex v of the current cell is nearer to it in power
/// distance, `|v - p_j|^2 - w_j < |v - p_i|^2 - w_i`; every site of the node
/// is at least `dist(v, box)` from v and has `w_j <= w_max(node)`, so if
/// `dist(v, box)^2 - w_max(node) >= |v - p_i|^2 - w_i` at every vertex, none
/// of them can cut. (A coarser form, `dist(p_i, box) >= R + sqrt(R^2 +
/// w_max(node) - w_i)` with R the cell's largest vertex distance, is tried
/// first.) Since the bounds are per node, the search stays local for
/// clustered sites and for weights that vary from place to place: each cell
/// visits O(log n) nodes and the diagram costs O(n log n).
///
/// Shared edges shorter than the clipping tolerance (`1e-12` times the
/// diameter of Q) are dropped, and an edge that only one of its two cells
/// found is dropped too, so that the neighbour relation is symmetric.
///
/// Sites are expected to be finite (see [`validate_sites`]); non-finite input
/// gives meaningless cells but never a panic.
pub fn power_diagram(sites: &[Site], environment: &ConvexPolygon) -> PowerDiagram {
    let tree = SiteTree::new(sites);
    let search = Search {
        tree: &tree,
        tolerance: 1e-12 * environment.diameter(),
    };
    let scratch = || {
        (
            CellClipper::new(environment),
            Vec::with_capacity(64),
            Vec::with_capacity(64),
        )
    };
    let one = |(clipper, candidates, stack): &mut Scratch<'_>, slot: usize| {
        search.cell(slot, clipper, candidates, stack)
    };
    // Cells are computed in tree order (neighbours sit together in memory)
    // and put back in input order. Below a few dozen sites, handing cells to
    // other threads costs more than computing them; the cells are the same
    // either way.
    let computed: Vec<PowerCell> = if sites.len() >= PARALLEL_MIN_SITES {
        (0..tree.len())
            .into_par_iter()
            .map_init(scratch, one)
            .collect()
    } else {
        let mut state = scratch();
        (0..tree.len()).map(|slot| one(&mut state, slot)).collect()
    };
    let mut cells = vec![PowerCell::default(); sites.len()];
    for cell in computed {
        let i = cell.site;
        cells[i] = cell;
    }
    symmetrize_neighbors(&mut cells);
    PowerDiagram { cells }
}

/// Per-thread buffers of the search: the clipper, the first candidates and
/// the stack of tree nodes still to visit.
type Scratch<'a> = (CellClipper<'a>, Vec<(f64, usize)>, Vec<usize>);

/// The number of sites around a cell's own site that are clipped first,
/// nearest first, before the tree is searched.
const FIRST_CANDIDATES: usize = 16;

/// What the candidate search of every cell shares.
struct Search<'a> {
    tree: &'a SiteTree,
    tolerance: f64,
}

impl Search<'_> {
    /// The cell of the site in `slot`: first clipped by the sites of the
    /// smallest tree node around it with at least [`FIRST_CANDIDATES`] sites,
    /// nearest first, then by every other site of every tree node that the
    /// stopping rule of [`power_diagram`] cannot rule out.
    fn cell(
        &self,
        slot: usize,
        clipper: &mut CellClipper<'_>,
        candidates: &mut Vec<(f64, usize)>,
        stack: &mut Vec<usize>,
    ) -> PowerCell {
        let tree = self.tree;
        let (i, site) = tree.slots[slot];
        clipper.start(i, site);
        let first = &tree.nodes[tree.node_around(slot, FIRST_CANDIDATES)];
        let seen = first.start..first.end;
        candidates.clear();
        candidates.extend(seen.clone().filter(|&s| s != slot).map(|s| {
            let d2 = (tree.slots[s].1.position - site.position).norm_squared();
            (d2, s)
        }));
        candidates.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for &(d2, s) in candidates.iter() {
            if !self.try_clip(clipper, d2, s) {
                return clipper.finish();
            }
        }
        stack.clear();
        stack.push(0);
        while let Some(n) = stack.pop() {
            let node = &tree.nodes[n];
            if (node.start >= seen.start && node.end <= seen.end) || !self.may_cut(clipper, site, n)
            {
                continue;
            }
            match node.children {
                Some((left, right)) => {
                    // Nearer child on top: it shrinks the cell first.
                    let (l, r) = (&tree.nodes[left], &tree.nodes[right]);
                    if l.distance_squared(site.position) <= r.distance_squared(site.position) {
                        stack.push(right);
                        stack.push(left);
                    } else {
                        stack.push(left);
                        stack.push(right);
                    }
                }
                None => {
                    for s in node.start..node.end {
                        if seen.contains(&s) {
                            continue;
                        }
                        let d2 = (tree.slots[s].1.position - site.position).norm_squared();
                        if !self.try_clip(clipper, d2, s) {
                            return clipper.finish();
                        }
                    }
                }
            }
        }
        clipper.finish()
    }

    /// Clips by the site in `slot` (at squared distance `d2`) unless it
    /// provably cannot cut; false once the cell is empty.
    #[inline]
    fn try_clip(&self, clipper: &mut CellClipper<'_>, d2: f64, slot: usize) -> bool {
        let (j, other) = self.tree.slots[slot];
        if d2 > 0.0 && !clipper.may_cut(d2.sqrt(), other.weight) {
            return true;
        }
        clipper.clip(j, other)
    }

    /// The stopping rule for a whole tree node: a site j cuts the cell only
    /// if some vertex v has `|v - p_j|^2 - w_j < |v - p_i|^2 - w_i`. Every
    /// site of the node lies in its box, at least `dist(v, box)` from v, with
    /// `w_j` at most the node's largest weight; if no vertex passes the test
    /// with those bounds, no site of the node can cut.
    fn may_cut(&self, clipper: &CellClipper<'_>, site: Site, node: usize) -> bool {
        let node = &self.tree.nodes[node];
        let slack = node.max_weight - site.weight;
        let tol = self.tolerance;
        // The coarse test first: with R the cell's largest vertex distance,
        // a site at distance d can only cut if d < R + sqrt(R^2 + slack).
        let radius = clipper.radius();
        let coarse = radius * radius + slack;
        if coarse < 0.0 {
            return false;
        }
        let reach = radius + coarse.sqrt() + tol;
        if node.distance_squared(site.position) > reach * reach {
            return false;
        }
        clipper.vertices().any(|v| {
            let reach = v.norm_squared() + slack;
            node.distance_squared(site.position + v) < reach + 1e-9 * reach.abs() + tol * tol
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
