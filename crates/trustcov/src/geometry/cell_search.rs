//! What the two site indexes ([`SiteGrid`](super::site_grid::SiteGrid) and
//! [`SiteTree`](super::site_tree::SiteTree)) share: the candidate search
//! that [`power_diagram`](super::power_diagram) maps over the cells, and the
//! per-thread buffers it works in.

use super::power_cell::CellClipper;
use super::vec2::larger;
use super::{ConvexPolygon, PowerDiagram, Site, Vec2};

/// A candidate search over an index of sites: the cell of the site in each
/// slot (slots are the index's own order of the sites).
pub(crate) trait CellSearch: Sync {
    /// The number of slots.
    fn len(&self) -> usize;

    /// Computes the cell of the site in `slot` in `scratch`: the cell is
    /// then the clipper's, to be finished by the caller
    /// ([`CellClipper::finish`] or [`CellClipper::finish_into`]).
    fn cell(&self, slot: usize, scratch: &mut SearchScratch<'_>);

    /// The same cell, warm-started: first cut by the sites that were its
    /// neighbors in `previous` (the cell of site i; indices at or past
    /// `sites.len()` are ignored; see [`SearchScratch::start_warm`]), then
    /// completed and certified by the search's stopping rule, so that it is
    /// the cell of [`cell`](Self::cell) up to round-off whatever `previous`
    /// holds. Left in the clipper, as by [`cell`](Self::cell).
    fn warm_cell(
        &self,
        slot: usize,
        sites: &[Site],
        previous: &PowerDiagram,
        scratch: &mut SearchScratch<'_>,
    );
}

/// Per-thread buffers of a search, reused from cell to cell.
#[derive(Debug)]
pub(crate) struct SearchScratch<'a> {
    /// Clips the current cell.
    pub(crate) clipper: CellClipper<'a>,
    /// The first candidates of a cell.
    pub(crate) candidates: Vec<Candidate>,
    /// The first candidates of a grid cell, split by distance.
    pub(crate) split: NearFarSplit,
    /// Index nodes still to visit.
    pub(crate) stack: Vec<usize>,
    /// Candidate sites offered to the clipper for the current cell (the
    /// work count that [`DiagramStats`](super::DiagramStats) reports).
    pub(crate) examined: usize,
    /// Index nodes (or bucket rings) examined for the current cell.
    pub(crate) regions: usize,
    /// Whether the current cell was certified with the relaxed tolerance of
    /// the tree search (see `site_tree::RELAX_AFTER`).
    pub(crate) relaxed: bool,
}

impl<'a> SearchScratch<'a> {
    /// Empty buffers for cells of `environment`.
    pub(crate) fn new(environment: &'a ConvexPolygon) -> Self {
        SearchScratch {
            clipper: CellClipper::new(environment),
            candidates: Vec::with_capacity(64),
            split: NearFarSplit::default(),
            stack: Vec::with_capacity(64),
            examined: 0,
            regions: 0,
            relaxed: false,
        }
    }

    /// Starts the cell of site `index`: the whole of Q, work counts zero.
    pub(crate) fn start(&mut self, index: usize, site: Site) {
        self.clipper.start(index, site);
        self.examined = 0;
        self.regions = 0;
        self.relaxed = false;
    }

    /// Offers the first candidates (`candidates`: squared distance and
    /// slot) in the order of [`nearest_first`], `site_of(slot)` naming each
    /// one's index and site, the nearest clipped by directly
    /// ([`clip_by_each_nearest`]); false once the cell is empty. As for the
    /// grid's near candidates (see [`NearFarSplit`]), the nearest cut the
    /// cell down to about its final size, and most of the others are out
    /// of reach by then, whatever their order (a full sort of the tree's
    /// first candidates, 15-30 of them when its first nodes had at least 16
    /// sites, was a tenth of the time on clustered sites).
    pub(crate) fn offer_nearest_first(&mut self, site_of: impl Fn(usize) -> (usize, Site)) -> bool {
        let SearchScratch {
            candidates,
            clipper,
            examined,
            ..
        } = self;
        let sorted = nearest_first(candidates);
        let (nearest, others) = candidates.split_at(sorted);
        clip_by_each_nearest(clipper, examined, nearest, &site_of)
            && offer_each(clipper, examined, others, &site_of)
    }

    /// Offers the candidates of `split`: its near ones sorted nearest first
    /// (ties by slot) and clipped by directly ([`clip_by_each_nearest`]),
    /// then its far ones in the order they were listed,
    /// `site_of(slot)` naming each one's index and site; false once the
    /// cell is empty.
    pub(crate) fn offer_split(&mut self, site_of: impl Fn(usize) -> (usize, Site)) -> bool {
        let SearchScratch {
            split,
            clipper,
            examined,
            ..
        } = self;
        let (near, far) = split.lists();
        near.sort_unstable_by_key(|&(d2, slot)| nearest_first_key(d2, slot));
        clip_by_each_nearest(clipper, examined, near, &site_of)
            && offer_each(clipper, examined, far, &site_of)
    }

    /// Starts the cell of site `i` and clips it by the sites that were its
    /// neighbors in `previous`: built from them directly when they still
    /// are its combinatorics ([`CellClipper::start_from_ring`]), else
    /// clipped by them nearest first. Returns `None` when `previous`
    /// names no other site (the cell is then to be searched cold), else
    /// whether the cell is still non-empty.
    pub(crate) fn start_warm(
        &mut self,
        i: usize,
        site: Site,
        sites: &[Site],
        previous: &PowerDiagram,
    ) -> Option<bool> {
        self.start(i, site);
        self.candidates.clear();
        if let Some(hint) = previous.get(i) {
            self.candidates.extend(
                hint.neighbors
                    .sites()
                    .filter(|&j| j != i && j < sites.len())
                    .map(|j| ((sites[j].position - site.position).norm_squared(), j)),
            );
        }
        if self.candidates.is_empty() {
            return None;
        }
        // The neighbors come counter-clockwise: while they still are the
        // cell's combinatorics, the cell is built from them directly.
        if self
            .clipper
            .start_from_ring(self.candidates.iter().map(|&(_, j)| (j, sites[j])))
        {
            self.examined += self.candidates.len();
            return Some(!self.clipper.is_empty());
        }
        if self.candidates.len() > LARGE_HINT {
            // Clipping a cell of m vertices by m neighbors one by one costs
            // O(m^2); the cold search completes large cells in O(m log m).
            self.start(i, site);
            return None;
        }
        Some(self.offer_nearest_first(|j| (j, sites[j])))
    }

    /// Offers candidate `j` (at squared distance `d2` from the cell's site)
    /// to the clipper, which clips by it unless it provably cannot cut (see
    /// [`CellClipper::out_of_reach`], then [`CellClipper::may_cut`]); false
    /// once the cell is empty.
    #[inline]
    pub(crate) fn offer(&mut self, d2: f64, j: usize, other: Site) -> bool {
        offer_to(&mut self.clipper, &mut self.examined, d2, j, other)
    }
}

/// [`SearchScratch::offer`] on its parts: the clipper and the count of
/// candidates examined.
#[inline]
fn offer_to(
    clipper: &mut CellClipper<'_>,
    examined: &mut usize,
    d2: f64,
    j: usize,
    other: Site,
) -> bool {
    *examined += 1;
    if d2 > 0.0 {
        if clipper.out_of_reach(d2, other.weight) {
            return true;
        }
        let distance = d2.sqrt();
        if !clipper.may_cut(distance, other.weight) {
            return true;
        }
        return clipper.clip_at(j, other, distance);
    }
    clipper.clip(j, other)
}

/// [`offer_to`] of each of `candidates` in turn, `site_of(slot)` naming
/// its index and site, until the cell is empty (then false).
#[inline]
fn offer_each(
    clipper: &mut CellClipper<'_>,
    examined: &mut usize,
    candidates: &[Candidate],
    site_of: &impl Fn(usize) -> (usize, Site),
) -> bool {
    candidates.iter().all(|&(d2, slot)| {
        let (j, other) = site_of(slot);
        offer_to(clipper, examined, d2, j, other)
    })
}

/// Clips by each of `candidates` in turn, the nearest of a cell's first
/// candidates (sorted nearest first), `site_of(slot)` naming its index and
/// site, until the cell is empty (then false). These mostly cut, and the
/// first of them shrink the cell most: they are clipped by without the
/// reach tests of [`offer_to`], and the radius those rest on is brought up
/// to date once after them, instead of after every cut
/// ([`CellClipper::clip_at_keeping_radius`]). The reach tests only spare
/// candidates that cannot cut, so the cell is the same to the last bit.
#[inline]
fn clip_by_each_nearest(
    clipper: &mut CellClipper<'_>,
    examined: &mut usize,
    candidates: &[Candidate],
    site_of: &impl Fn(usize) -> (usize, Site),
) -> bool {
    let alive = candidates.iter().all(|&(d2, slot)| {
        let (j, other) = site_of(slot);
        *examined += 1;
        clipper.clip_at_keeping_radius(j, other, d2.sqrt());
        !clipper.is_empty()
    });
    clipper.update_radius();
    alive
}

/// The most neighbors a warm start clips a cell by one by one (when they
/// no longer build it directly); a cell with more is searched cold.
const LARGE_HINT: usize = 128;

/// How many of the first candidates [`SearchScratch::offer_nearest_first`]
/// offers in order, nearest first (about a cell's neighbors).
const NEAREST_SORTED: usize = 8;

/// Up to how many first candidates [`SearchScratch::offer_nearest_first`]
/// sorts them all.
const SORT_ALL_UP_TO: usize = 12;

// The selection of the nearest needs more candidates than it keeps.
const _: () = assert!(NEAREST_SORTED <= SORT_ALL_UP_TO);

/// Puts the nearest [`NEAREST_SORTED`] of `candidates` first, nearest
/// first and ties by slot (as [`nearest_first_key`] orders them), the
/// others after them in the order their selection leaves; all of them in
/// that order when there are at most [`SORT_ALL_UP_TO`]. Returns how
/// many are in order.
fn nearest_first(candidates: &mut [Candidate]) -> usize {
    let key = |&(d2, slot): &Candidate| nearest_first_key(d2, slot);
    if candidates.len() > SORT_ALL_UP_TO {
        candidates.select_nth_unstable_by_key(NEAREST_SORTED - 1, key);
        candidates[..NEAREST_SORTED].sort_unstable_by_key(key);
        NEAREST_SORTED
    } else {
        candidates.sort_unstable_by_key(key);
        candidates.len()
    }
}

/// A candidate site: its squared distance to the cell's site, and its slot.
type Candidate = (f64, usize);

/// Candidates (squared distance, slot) split into those within a distance
/// (the near ones) and the others, without a branch per candidate: each is
/// written to both lists and counted in one.
#[derive(Debug)]
pub(crate) struct NearFarSplit {
    /// Room for [`NearFarSplit::CAPACITY`] candidates in each list; more
    /// go to `overflow`.
    near: Box<[Candidate; NearFarSplit::CAPACITY]>,
    far: Box<[Candidate; NearFarSplit::CAPACITY]>,
    near_count: usize,
    far_count: usize,
    /// All the candidates, near and far, when there are more than the
    /// capacity (never for the grid, whose 3 x 3 buckets hold at most 180
    /// sites).
    overflow: (Vec<Candidate>, Vec<Candidate>),
}

impl Default for NearFarSplit {
    fn default() -> Self {
        NearFarSplit {
            near: Box::new([(0.0, 0); NearFarSplit::CAPACITY]),
            far: Box::new([(0.0, 0); NearFarSplit::CAPACITY]),
            near_count: 0,
            far_count: 0,
            overflow: (Vec::new(), Vec::new()),
        }
    }
}

impl NearFarSplit {
    /// The candidates each list holds without a branch (a power of two, so
    /// that the index mask spares the bounds checks).
    const CAPACITY: usize = 256;

    /// The candidates in the slots of `runs`, in order, `measure(slot)`
    /// telling whether to keep each and its squared distance: those at most
    /// `near_squared` away are near, the others far.
    #[inline]
    pub(crate) fn fill<R: Iterator<Item = std::ops::Range<usize>> + Clone>(
        &mut self,
        runs: R,
        near_squared: f64,
        measure: impl Fn(usize) -> (bool, f64),
    ) {
        self.overflow.0.clear();
        self.overflow.1.clear();
        let total: usize = runs.clone().map(|r| r.len()).sum();
        let (mut near_count, mut far_count) = (0, 0);
        if total <= Self::CAPACITY {
            const MASK: usize = NearFarSplit::CAPACITY - 1;
            let (near, far) = (&mut *self.near, &mut *self.far);
            for slot in runs.flatten() {
                let (keep, d2) = measure(slot);
                near[near_count & MASK] = (d2, slot);
                far[far_count & MASK] = (d2, slot);
                let is_near = d2 <= near_squared;
                near_count += usize::from(keep & is_near);
                far_count += usize::from(keep & !is_near);
            }
        } else {
            for slot in runs.flatten() {
                let (keep, d2) = measure(slot);
                if keep {
                    let list = if d2 <= near_squared {
                        &mut self.overflow.0
                    } else {
                        &mut self.overflow.1
                    };
                    list.push((d2, slot));
                }
            }
        }
        (self.near_count, self.far_count) = (near_count, far_count);
    }

    /// The near candidates and the far ones, each in the order filled.
    fn lists(&mut self) -> (&mut [Candidate], &[Candidate]) {
        if self.overflow.0.is_empty() && self.overflow.1.is_empty() {
            (
                &mut self.near[..self.near_count],
                &self.far[..self.far_count],
            )
        } else {
            (&mut self.overflow.0[..], &self.overflow.1[..])
        }
    }
}

/// Asks the processor to start loading `site` into its caches. The value
/// closures of [`power_diagram_with_values`](super::power_diagram_with_values)
/// and its kin typically read the site of the cell they are given
/// (`sites[i]`), and they get the cells in the search's bucket order, in
/// which the indices are all over the sites: at a million sites, that read
/// missed every cache and took a tenth of the diagram's time. Issued when a
/// cell's search starts, the load has landed by the time the closure runs.
/// Only a hint: it changes no result.
#[inline(always)]
pub(crate) fn prefetch_site(site: &Site) {
    crate::prefetch::prefetch_slice(std::slice::from_ref(site));
}

/// The sort key of a candidate at squared distance `d2` in `slot`: nearest
/// first, ties by slot, as `(d2.total_cmp, slot)` orders them, but compared
/// as one integer (a fifth of a cell's sorting instructions). Squared
/// distances are never negative (nor NaN: sites are finite), and the bits
/// of non-negative floats are in their order.
#[inline]
fn nearest_first_key(d2: f64, slot: usize) -> u128 {
    debug_assert!(d2 >= 0.0, "a squared distance, not {d2}");
    (u128::from(d2.to_bits()) << 64) | slot as u128
}

/// The squared distance from `q` to the box `[lo, hi]` (0 inside).
#[inline]
pub(crate) fn box_distance_squared(lo: Vec2, hi: Vec2, q: Vec2) -> f64 {
    let dx = larger(larger(lo.x - q.x, q.x - hi.x), 0.0);
    let dy = larger(larger(lo.y - q.y, q.y - hi.y), 0.0);
    dx * dx + dy * dy
}

#[cfg(test)]
mod tests {
    use super::{nearest_first, nearest_first_key, NearFarSplit, NEAREST_SORTED, SORT_ALL_UP_TO};

    #[test]
    fn the_nearest_candidates_come_first_in_order_and_none_is_lost() {
        // Ten distinct distances in a pseudo-random order (so many ties,
        // broken by slots that fall as the positions rise), every length
        // around the two bounds; the truth is a full sort by (distance,
        // slot).
        for len in 0..40 {
            let mut candidates: Vec<(f64, usize)> = (0..len)
                .map(|k| (((k * 7919 + 13) % 10) as f64 * 0.25, 1000 - 3 * k))
                .collect();
            let mut truth = candidates.clone();
            truth.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let in_order = nearest_first(&mut candidates);
            let expected_in_order = if len <= SORT_ALL_UP_TO {
                len
            } else {
                NEAREST_SORTED
            };
            assert_eq!(in_order, expected_in_order, "{len} candidates");
            assert_eq!(
                candidates[..in_order],
                truth[..in_order],
                "{len} candidates"
            );
            let mut all = candidates.clone();
            all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            assert_eq!(all, truth, "{len} candidates: each once");
        }
    }

    #[test]
    fn the_split_lists_each_kept_candidate_once_on_its_side_in_order() {
        // Runs of slots with pseudo-random distances; every seventh slot
        // not kept. Below and above the capacity (the overflow path).
        let distance = |slot: usize| ((slot * 7919) % 1000) as f64 / 1000.0;
        let keep = |slot: usize| slot % 7 != 3;
        for total in [
            0,
            1,
            22,
            NearFarSplit::CAPACITY,
            NearFarSplit::CAPACITY + 1,
            700,
        ] {
            let runs = [
                0..total / 3,
                1000..1000 + total / 3,
                5000..5000 + (total - 2 * (total / 3)),
            ];
            let mut split = NearFarSplit::default();
            // A first fill, to be forgotten by the second.
            split.fill(std::iter::once(0..300), 0.5, |s| (true, distance(s)));
            split.fill(runs.clone().into_iter(), 0.3, |s| (keep(s), distance(s)));
            let all: Vec<(f64, usize)> = runs
                .into_iter()
                .flatten()
                .filter(|&s| keep(s))
                .map(|s| (distance(s), s))
                .collect();
            let near: Vec<_> = all.iter().copied().filter(|c| c.0 <= 0.3).collect();
            let far: Vec<_> = all.iter().copied().filter(|c| c.0 > 0.3).collect();
            let (got_near, got_far) = split.lists();
            assert_eq!(got_near.to_vec(), near, "near, {total} candidates");
            assert_eq!(got_far.to_vec(), far, "far, {total} candidates");
        }
    }

    #[test]
    fn the_nearest_first_key_orders_as_distance_then_slot() {
        let distances = [
            0.0,
            f64::MIN_POSITIVE / 4.0, // subnormal
            f64::MIN_POSITIVE,
            1e-300,
            0.25,
            0.5,
            0.5 + f64::EPSILON / 2.0,
            1.0,
            3.0e7,
            f64::MAX,
            f64::INFINITY,
        ];
        let mut candidates: Vec<(f64, usize)> = Vec::new();
        for (k, &d2) in distances.iter().enumerate() {
            // Each distance twice, in slots out of order.
            candidates.push((d2, 100 - k));
            candidates.push((d2, 7 + 3 * k));
        }
        candidates.push((1.0, usize::MAX));
        let mut by_key = candidates.clone();
        by_key.sort_unstable_by_key(|&(d2, slot)| nearest_first_key(d2, slot));
        let mut by_floats = candidates;
        by_floats.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        assert_eq!(by_key, by_floats);
        // And the order is the numeric one (not only total_cmp's).
        assert!(by_key.windows(2).all(|w| w[0].0 <= w[1].0));
    }
}
