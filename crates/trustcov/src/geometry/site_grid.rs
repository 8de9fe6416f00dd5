//! A uniform bucket grid over the sites, searched ring by ring outwards from a
//! site so that candidates come nearest-first with a distance bound for all
//! that have not come yet.

use std::sync::OnceLock;

use rayon::prelude::*;

use super::cell_search::{box_distance_squared, prefetch_site, CellSearch, SearchScratch};
use super::site_tree::TreeSearch;
use super::vec2::{larger, smaller};
use super::{bounding_box, PowerDiagram, Site, Vec2};

/// Sites bucketed on a uniform grid of square buckets (about
/// [`SITES_PER_BUCKET`] sites per bucket), stored in compressed rows: the
/// sites of bucket `b` are `items[starts[b]..starts[b + 1]]`, in increasing
/// index order.
#[derive(Clone, Debug)]
pub(crate) struct SiteGrid {
    origin: Vec2,
    /// The upper corner of the sites' bounding box (`origin` is the lower).
    upper: Vec2,
    bucket_size: f64,
    columns: usize,
    rows: usize,
    /// The last column and row, `columns - 1` and `rows - 1`, as floats
    /// (for [`bucket_of`](Self::bucket_of)).
    last_column: f64,
    last_row: f64,
    starts: Vec<u32>,
    items: Vec<u32>,
}

/// The number of sites per bucket the grid aims for. With 2.5, rings 0 and
/// 1 (the 3 x 3 block around a site's bucket, about 22 sites) reach at
/// least 1.58 mean spacings from the site in every direction, which holds
/// nearly every site that can cut its cell: on 1e5 weighted uniform sites a
/// cell visits 0.4 rings past ring 1 on average (1.3 with one site per
/// bucket; `degenerate_layouts` example, regions per cell). Of the 22 only
/// those within a bucket size (about 8) are sorted; the others are mostly
/// out of reach once those have cut, and are rejected without a clip
/// ([`GridSearch`]'s `cell`). Against one site per bucket (until
/// 2026-12-15): 7% fewer instructions, 4-10% less time on 1e5 and 1e6
/// uniform sites (docs/performance.md, "Seventh session").
pub(crate) const SITES_PER_BUCKET: f64 = 2.5;

/// From this many sites on, [`SiteGrid::new`] buckets them on two threads.
const PARALLEL_BUCKETING_MIN_SITES: usize = 4096;

/// How many slots ahead [`GridSearch::new`] starts loading the site it
/// will copy.
const ORDER_LOOKAHEAD: usize = 16;

/// The grid's slot buffer (pointer and length), written from two threads at
/// distinct slots.
struct SharedSlots(*mut u32, usize);

// SAFETY: the threads write distinct slots (see `SiteGrid::new`).
unsafe impl Sync for SharedSlots {}

impl SharedSlots {
    /// # Safety
    /// `slot` written by one thread only (out of bounds panics).
    unsafe fn write(&self, slot: usize, value: u32) {
        assert!(slot < self.1, "slot {slot} of {}", self.1);
        unsafe { *self.0.add(slot) = value };
    }
}

/// `a()` and `b()`, on two threads when `parallel`.
fn both<A: Send, B: Send>(
    parallel: bool,
    a: impl FnOnce() -> A + Send,
    b: impl FnOnce() -> B + Send,
) -> (A, B) {
    if parallel {
        rayon::join(a, b)
    } else {
        (a(), b())
    }
}

impl SiteGrid {
    /// Buckets `positions` (finite coordinates) in O(n).
    pub(crate) fn new(positions: &[Vec2]) -> Self {
        let n = positions.len().max(1);
        let (lo, hi) = if positions.is_empty() {
            (Vec2::ZERO, Vec2::ZERO)
        } else if positions.len() >= PARALLEL_BUCKETING_MIN_SITES {
            // The box of the chunks' boxes (none of them empty).
            positions
                .par_chunks(PARALLEL_BUCKETING_MIN_SITES)
                .map(bounding_box)
                .reduce_with(|(a, b), (c, d)| bounding_box(&[a, b, c, d]))
                .expect("positions are not empty")
        } else {
            bounding_box(positions)
        };
        let (width, height) = (hi.x - lo.x, hi.y - lo.y);
        let longest = width.max(height);
        let bucket_size = if longest > 0.0 {
            // Square buckets holding about SITES_PER_BUCKET sites each; for
            // sites on a line, buckets along the line.
            (width * height * SITES_PER_BUCKET / n as f64)
                .sqrt()
                .max(longest * SITES_PER_BUCKET / n as f64)
        } else {
            1.0
        };
        let columns = ((width / bucket_size) as usize + 1).max(1);
        let rows = ((height / bucket_size) as usize + 1).max(1);
        let mut grid = SiteGrid {
            origin: lo,
            upper: hi,
            bucket_size,
            columns,
            rows,
            last_column: (columns - 1) as f64,
            last_row: (rows - 1) as f64,
            starts: vec![0; columns * rows + 1],
            items: vec![0; positions.len()],
        };
        let bucket_index = |p: &Vec2| {
            let (cx, cy) = grid.bucket_of(*p);
            cy * columns + cx
        };
        // A counting sort, on both cores from PARALLEL_BUCKETING_MIN_SITES
        // sites on: two halves of the sites each count their buckets, the
        // first half's sites of a bucket go before the second half's, each
        // half in index order, so every bucket lists its sites in index
        // order. (With fewer sites, the first half is empty and the second
        // is sorted alone, on this thread.)
        let parallel = positions.len() >= PARALLEL_BUCKETING_MIN_SITES;
        let buckets: Vec<u32> = if parallel {
            positions
                .par_iter()
                .map(|p| bucket_index(p) as u32)
                .collect()
        } else {
            positions.iter().map(|p| bucket_index(p) as u32).collect()
        };
        let half = if parallel { buckets.len() / 2 } else { 0 };
        let (first, second) = buckets.split_at(half);
        let count = |part: &[u32]| {
            let mut counts = vec![0u32; columns * rows];
            for &b in part {
                counts[b as usize] += 1;
            }
            counts
        };
        let (first_counts, second_counts) = both(parallel, || count(first), || count(second));
        // starts[b] and, for the second half, where its sites of b begin.
        let mut second_fill = second_counts;
        for b in 0..columns * rows {
            let before = grid.starts[b];
            grid.starts[b + 1] = before + first_counts[b] + second_fill[b];
            second_fill[b] = before + first_counts[b];
        }
        let mut first_fill = grid.starts[..columns * rows].to_vec();
        let items = SharedSlots(grid.items.as_mut_ptr(), grid.items.len());
        let starts = &grid.starts;
        let scatter = |part: &[u32], offset: usize, fill: &mut [u32]| {
            for (k, &b) in part.iter().enumerate() {
                let slot = fill[b as usize] as usize;
                fill[b as usize] += 1;
                debug_assert!(slot < starts[b as usize + 1] as usize);
                // SAFETY: the two halves fill disjoint slots (the first
                // half's of bucket b lie in starts[b]..second_fill[b], the
                // second's from there to starts[b + 1]), each slot once.
                unsafe { items.write(slot, (offset + k) as u32) };
            }
        };
        both(
            parallel,
            || scatter(first, 0, &mut first_fill),
            || scatter(second, half, &mut second_fill),
        );
        grid
    }

    /// The side length of a bucket.
    pub(crate) fn bucket_size(&self) -> f64 {
        self.bucket_size
    }

    /// The bucket (column, row) holding `p`, clamped to the grid.
    pub(crate) fn bucket_of(&self, p: Vec2) -> (usize, usize) {
        // Clamped as floats, then converted: the first comparison takes a
        // NaN to 0, and in `0..=last` the conversion through i64 is exact
        // (a few instructions, where clamping after a saturating cast to
        // usize took dozens, six times per cell; comparisons, not
        // `f64::max` and `min`, which spend more on NaN).
        let clamp = |v: f64, last: f64| {
            let v = if v > 0.0 { v } else { 0.0 };
            (if v < last { v } else { last }) as i64 as usize
        };
        (
            clamp((p.x - self.origin.x) / self.bucket_size, self.last_column),
            clamp((p.y - self.origin.y) / self.bucket_size, self.last_row),
        )
    }

    /// The largest number of sites in one bucket.
    pub(crate) fn max_occupancy(&self) -> usize {
        self.starts
            .windows(2)
            .map(|w| (w[1] - w[0]) as usize)
            .max()
            .unwrap_or(0)
    }

    /// The largest ring index that still holds buckets, seen from `bucket`.
    pub(crate) fn last_ring(&self, bucket: (usize, usize)) -> usize {
        let (cx, cy) = bucket;
        cx.max(self.columns - 1 - cx)
            .max(cy)
            .max(self.rows - 1 - cy)
    }

    /// The site index stored in `slot` (slots are bucket-ordered).
    pub(crate) fn site_at(&self, slot: usize) -> usize {
        self.items[slot] as usize
    }

    /// The number of slots (sites).
    pub(crate) fn len(&self) -> usize {
        self.items.len()
    }

    /// Calls `visit` with the slot range of every non-empty bucket at
    /// Chebyshev distance exactly `ring` from `bucket`.
    pub(crate) fn visit_ring(
        &self,
        bucket: (usize, usize),
        ring: usize,
        visit: impl FnMut(std::ops::Range<usize>),
    ) {
        let whole = (0, self.columns - 1, 0, self.rows - 1);
        self.visit_ring_within(bucket, ring, whole, visit);
    }

    /// [`visit_ring`](Self::visit_ring) restricted to the buckets of the
    /// block `(x0, x1, y0, y1)` (inclusive), in the same order.
    pub(crate) fn visit_ring_within(
        &self,
        bucket: (usize, usize),
        ring: usize,
        block: (usize, usize, usize, usize),
        mut visit: impl FnMut(std::ops::Range<usize>),
    ) {
        let (cx, cy) = (bucket.0 as isize, bucket.1 as isize);
        let r = ring as isize;
        let (bx0, bx1) = (block.0 as isize, block.1.min(self.columns - 1) as isize);
        let (by0, by1) = (block.2 as isize, block.3.min(self.rows - 1) as isize);
        let mut visit_bucket = |x: isize, y: isize| {
            let b = y as usize * self.columns + x as usize;
            let range = self.starts[b] as usize..self.starts[b + 1] as usize;
            if !range.is_empty() {
                visit(range);
            }
        };
        if r == 0 {
            if (bx0..=bx1).contains(&cx) && (by0..=by1).contains(&cy) {
                visit_bucket(cx, cy);
            }
            return;
        }
        // Only the parts of the ring inside the grid (and the block): a
        // ring of a grid one bucket high costs two buckets, not 8 r.
        let (x_lo, x_hi) = ((cx - r).max(bx0), (cx + r).min(bx1));
        let (y_lo, y_hi) = ((cy - r + 1).max(by0), (cy + r - 1).min(by1));
        for y in [cy - r, cy + r] {
            if (by0..=by1).contains(&y) {
                for x in x_lo..=x_hi {
                    visit_bucket(x, y);
                }
            }
        }
        for x in [cx - r, cx + r] {
            if (bx0..=bx1).contains(&x) {
                for y in y_lo..=y_hi {
                    visit_bucket(x, y);
                }
            }
        }
    }

    /// The slots of the buckets `x0..=x1` of row `y` (contiguous: buckets
    /// are stored row by row).
    pub(crate) fn row_slots(&self, y: usize, x0: usize, x1: usize) -> std::ops::Range<usize> {
        let b = y * self.columns;
        self.starts[b + x0] as usize..self.starts[b + x1 + 1] as usize
    }

    /// The square covered by rings `0..=ring` around `bucket`, as the
    /// coordinates of its sides `[left, right, bottom, top]`; a side with no
    /// bucket beyond it (the grid ends there) is `None`. Every site outside
    /// those rings lies beyond one of the open sides.
    pub(crate) fn ring_square(&self, bucket: (usize, usize), ring: usize) -> [Option<f64>; 4] {
        let s = self.bucket_size;
        let (cx, cy) = bucket;
        [
            (cx > ring).then(|| self.origin.x + (cx - ring) as f64 * s),
            (cx + ring + 1 < self.columns).then(|| self.origin.x + (cx + ring + 1) as f64 * s),
            (cy > ring).then(|| self.origin.y + (cy - ring) as f64 * s),
            (cy + ring + 1 < self.rows).then(|| self.origin.y + (cy + ring + 1) as f64 * s),
        ]
    }

    /// A lower bound on the distance from `q` to any site outside rings
    /// `0..=ring` around `bucket`: such a site lies in the sites' bounding
    /// box beyond an open side of [`ring_square`](Self::ring_square), so at
    /// least the distance from `q` to the nearest of those parts of the box
    /// (infinite when the rings cover the whole grid). For sites in a row
    /// the box is a thin strip, and the bound grows with the distance from
    /// the row, not only along it.
    pub(crate) fn distance_beyond(&self, q: Vec2, bucket: (usize, usize), ring: usize) -> f64 {
        let [left, right, bottom, top] = self.ring_square(bucket, ring);
        let (lo, hi) = (self.origin, self.upper);
        let mut d2 = f64::INFINITY;
        let mut part = |lo: Vec2, hi: Vec2| d2 = d2.min(box_distance_squared(lo, hi, q));
        if let Some(x) = left {
            part(lo, Vec2::new(x, hi.y));
        }
        if let Some(x) = right {
            part(Vec2::new(x, lo.y), hi);
        }
        if let Some(y) = bottom {
            part(lo, Vec2::new(hi.x, y));
        }
        if let Some(y) = top {
            part(Vec2::new(lo.x, y), hi);
        }
        d2.sqrt()
    }
}

/// The ring past which a cell's search is handed over to the k-d tree:
/// rings `0..=5` hold about 120 buckets (about 300 sites), more than any
/// cell of evenly spread sites needs, even one along Q's boundary or with a
/// vertex far from its site (with one site per bucket, about 0.5% of the
/// cells of a million uniform sites needed ring 4, which is why the bound
/// is not 3: building the tree for them cost more than all of their
/// rings); a cell that is not complete by then is long and thin (sites in
/// a row) or meets many others at a point (sites on a circle), and the
/// tree's per-node bounds keep its search local.
const TREE_AFTER_RING: usize = 5;

/// The most buckets across (either way) of the block on which a
/// warm-started cell is certified; a cell whose block is wider (its hint
/// was poor) is searched cold instead.
const WARM_MAX_SPAN: usize = 7;

/// The candidate search of [`power_diagram`](super::power_diagram) on a
/// [`SiteGrid`]: rings of buckets around the cell's own site.
pub(crate) struct GridSearch<'s> {
    grid: SiteGrid,
    sites: &'s [Site],
    /// The sites in bucket order, with their input index.
    ordered: Vec<(usize, Site)>,
    max_weight: f64,
    /// The squared bucket size: the first candidates nearer than this are
    /// offered nearest first, the others after them.
    near_squared: f64,
    /// The search for cells that rings do not finish, built when first
    /// needed.
    tree: OnceLock<TreeSearch<'s>>,
}

impl<'s> GridSearch<'s> {
    /// The search over `sites`, bucketed by `grid` (built from their
    /// positions), whose largest weight is `max_weight`.
    pub(crate) fn new(grid: SiteGrid, sites: &'s [Site], max_weight: f64) -> Self {
        // The sites are read at random (slots are in bucket order): each is
        // asked for ORDER_LOOKAHEAD slots ahead, so that the loads overlap.
        let entry = |slot: usize| {
            if let Some(&ahead) = grid.items.get(slot + ORDER_LOOKAHEAD) {
                if let Some(site) = sites.get(ahead as usize) {
                    prefetch_site(site);
                }
            }
            let i = grid.site_at(slot);
            (i, sites[i])
        };
        let ordered = if grid.len() >= PARALLEL_BUCKETING_MIN_SITES {
            (0..grid.len()).into_par_iter().map(entry).collect()
        } else {
            (0..grid.len()).map(entry).collect()
        };
        GridSearch {
            near_squared: grid.bucket_size() * grid.bucket_size(),
            grid,
            sites,
            ordered,
            max_weight,
            tree: OnceLock::new(),
        }
    }

    /// Offers the site in `slot`; false once the cell is empty.
    #[inline]
    fn offer_slot(&self, scratch: &mut SearchScratch<'_>, site: Site, slot: usize) -> bool {
        let (j, other) = self.ordered[slot];
        scratch.offer((other.position - site.position).norm_squared(), j, other)
    }

    /// Offers the sites of rings 2, 3, ... around `bucket` that lie in
    /// `block` (from [`disc_block`](Self::disc_block), which holds every
    /// site that can still cut), ring by ring in the order of
    /// [`SiteGrid::visit_ring`], until the rings leave the block. The sites
    /// a ring-by-ring search offers and these do not (outside the block),
    /// or these offer and it does not (past the ring where its stopping
    /// rule holds), cannot cut, so the cell is the same to the last bit;
    /// this only spares the per-ring stopping tests and the buckets of a
    /// ring that no vertex's disc reaches.
    fn offer_block_by_rings(
        &self,
        scratch: &mut SearchScratch<'_>,
        site: Site,
        bucket: (usize, usize),
        block: (usize, usize, usize, usize),
    ) {
        let (x0, x1, y0, y1) = block;
        if x0 > x1 || y0 > y1 {
            return;
        }
        let (cx, cy) = bucket;
        let reach = cx
            .saturating_sub(x0)
            .max(x1.saturating_sub(cx))
            .max(cy.saturating_sub(y0))
            .max(y1.saturating_sub(cy));
        let mut alive = true;
        for ring in 2..=reach.min(self.grid.last_ring(bucket)) {
            scratch.regions += 1;
            self.grid.visit_ring_within(bucket, ring, block, |slots| {
                for s in slots {
                    if alive {
                        alive = self.offer_slot(scratch, site, s);
                    }
                }
            });
            if !alive {
                return;
            }
        }
    }

    /// The stopping rule: every site outside rings `0..=ring` lies at least
    /// `D_v` ([`SiteGrid::distance_beyond`]) from vertex v, with
    /// `w_j <= w_max`; none can cut once `D_v^2 - w_max >= |v - p_i|^2 - w_i`
    /// at every vertex.
    fn search_is_complete(
        &self,
        scratch: &SearchScratch<'_>,
        site: Site,
        bucket: (usize, usize),
        ring: usize,
    ) -> bool {
        let slack = self.max_weight - site.weight;
        scratch.clipper.vertices().all(|v| {
            let reach = self.grid.distance_beyond(site.position + v, bucket, ring);
            reach * reach >= v.norm_squared() + slack
        })
    }

    /// The buckets `(x0, x1, y0, y1)` (inclusive) that hold every site
    /// able to cut the current cell, by the stopping rule: site j cuts only
    /// if some vertex v is nearer to it in power distance, `|v - p_j|^2 <
    /// |v - p_i|^2 - w_i + w_j <= |v - p_i|^2 + w_max - w_i`, so j lies in the
    /// disc of that radius about v; the block covers every vertex's disc.
    /// (Discs about points of the cell are covered by those about its
    /// vertices: `|x - v|^2 <= |v|^2 + s` is `|x|^2 - s <= 2 x . v`, linear in
    /// v; so the block stays valid as further clips shrink the cell.) `None`
    /// when the block is wider than [`WARM_MAX_SPAN`] buckets.
    fn disc_block(
        &self,
        scratch: &SearchScratch<'_>,
        site: Site,
    ) -> Option<(usize, usize, usize, usize)> {
        let slack = self.max_weight - site.weight;
        let tol = scratch.clipper.tolerance();
        let (mut lo, mut hi) = (
            Vec2::new(f64::INFINITY, f64::INFINITY),
            Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for v in scratch.clipper.vertices() {
            let r2 = v.norm_squared() + slack;
            if r2 < 0.0 {
                continue;
            }
            let c = site.position + v;
            // Room for the round-off of r and of the coordinates.
            let r = r2.sqrt() * (1.0 + 1e-9) + tol + 1e-15 * larger(c.x.abs(), c.y.abs());
            lo = Vec2::new(smaller(lo.x, c.x - r), smaller(lo.y, c.y - r));
            hi = Vec2::new(larger(hi.x, c.x + r), larger(hi.y, c.y + r));
        }
        if !(lo.x <= hi.x && lo.y <= hi.y) {
            // No vertex any site can reach: the cell is final.
            return Some((1, 0, 1, 0));
        }
        let (x0, y0) = self.grid.bucket_of(lo);
        let (x1, y1) = self.grid.bucket_of(hi);
        (x1.saturating_sub(x0) < WARM_MAX_SPAN && y1.saturating_sub(y0) < WARM_MAX_SPAN)
            .then_some((x0, x1, y0, y1))
    }
}

impl CellSearch for GridSearch<'_> {
    fn len(&self) -> usize {
        self.ordered.len()
    }

    /// Rings 0 and 1 first, nearest first (they hold the nearest neighbors,
    /// which cut the cell down to nearly its final size), then one ring at a
    /// time until the stopping rule holds, up to [`TREE_AFTER_RING`]; the
    /// rest of a cell not finished by then comes from the k-d tree.
    fn cell(&self, slot: usize, scratch: &mut SearchScratch<'_>) {
        let grid = &self.grid;
        let (i, site) = self.ordered[slot];
        prefetch_site(&self.sites[i]);
        scratch.start(i, site);
        let bucket = grid.bucket_of(site.position);
        let last_ring = grid.last_ring(bucket);
        // Rings 0 and 1 are the 3 x 3 block around the bucket, three runs of
        // slots. The sites within a bucket size (about 8 of 22) are sorted
        // by distance and slot and offered first: they cut the cell down to
        // about its final size. The others follow in slot order, unsorted:
        // most of them are out of reach by then.
        let (cx, cy) = bucket;
        let (x0, x1) = (cx.saturating_sub(1), (cx + 1).min(grid.columns - 1));
        let rows = cy.saturating_sub(1)..=(cy + 1).min(grid.rows - 1);
        let runs = rows.map(|y| grid.row_slots(y, x0, x1));
        scratch.split.fill(runs, self.near_squared, |s| {
            let (j, other) = self.ordered[s];
            (j != i, (other.position - site.position).norm_squared())
        });
        scratch.regions += 1 + usize::from(last_ring >= 1);
        if !scratch.offer_split(|s| self.ordered[s]) {
            return;
        }
        if last_ring >= 2 {
            if let Some(block) = self.disc_block(scratch, site) {
                self.offer_block_by_rings(scratch, site, bucket, block);
                return;
            }
        }
        let mut ring = 1;
        while ring < last_ring && !self.search_is_complete(scratch, site, bucket, ring) {
            if ring >= TREE_AFTER_RING {
                let tree = self.tree.get_or_init(|| TreeSearch::new(self.sites));
                tree.complete(site, 0..0, scratch);
                return;
            }
            ring += 1;
            scratch.regions += 1;
            let mut alive = true;
            grid.visit_ring(bucket, ring, |slots| {
                for s in slots {
                    if alive {
                        alive = self.offer_slot(scratch, site, s);
                    }
                }
            });
            if !alive {
                break;
            }
        }
    }

    /// Cut by the previous neighbors first
    /// ([`SearchScratch::start_warm`]), then clipped by every
    /// other site of the buckets of [`disc_block`](GridSearch::disc_block),
    /// which the stopping rule proves to hold every site that can still
    /// cut; a cell without a hint, or whose block is too wide, is searched
    /// cold.
    fn warm_cell(
        &self,
        slot: usize,
        sites: &[Site],
        previous: &PowerDiagram,
        scratch: &mut SearchScratch<'_>,
    ) {
        let (i, site) = self.ordered[slot];
        match scratch.start_warm(i, site, sites, previous) {
            None => return self.cell(slot, scratch),
            Some(false) => return,
            Some(true) => {}
        }
        let Some((x0, x1, y0, y1)) = self.disc_block(scratch, site) else {
            return self.cell(slot, scratch);
        };
        scratch.regions += 1;
        // The previous neighbors (still in `scratch.candidates`) have cut
        // the cell already: offering them again would only test each
        // against every vertex once more.
        let hint = std::mem::take(&mut scratch.candidates);
        let offered = |j: usize| hint.iter().any(|&(_, h)| h == j);
        'rows: for y in y0..=y1 {
            if x0 > x1 {
                break;
            }
            for s in self.grid.row_slots(y, x0, x1) {
                let (j, other) = self.ordered[s];
                if j != i
                    && !offered(j)
                    && !scratch.offer((other.position - site.position).norm_squared(), j, other)
                {
                    break 'rows; // the cell is empty
                }
            }
        }
        scratch.candidates = hint;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_anywhere_fall_in_the_bucket_their_coordinates_give_clamped() {
        // Whatever grid 12 sites give, a point's bucket is floor((x -
        // origin) / size) per axis, clamped to the grid, NaN to 0: points
        // inside, on bucket edges, beyond every side, infinite and NaN.
        let positions: Vec<Vec2> = (0..12)
            .map(|k| Vec2::new((k % 4) as f64 + 0.5, (k / 4) as f64 + 0.5))
            .collect();
        let grid = SiteGrid::new(&positions);
        let truth = |v: f64, count: usize| -> usize {
            if v.is_nan() || v <= 0.0 {
                0
            } else if v >= count as f64 {
                count - 1
            } else {
                (v.floor() as usize).min(count - 1)
            }
        };
        let size = grid.bucket_size();
        let coordinates = [
            f64::NAN,
            f64::NEG_INFINITY,
            -1e300,
            -2.5,
            -0.0,
            0.0,
            f64::MIN_POSITIVE,
            0.999_999,
            1.0,
            2.5,
            3.0,
            3.999,
            4.0,
            1e15,
            f64::INFINITY,
        ];
        for &u in &coordinates {
            for &v in &coordinates {
                let p = grid.origin + Vec2::new(u, v) * size;
                let (cx, cy) = grid.bucket_of(p);
                let want_x = truth((p.x - grid.origin.x) / size, grid.columns);
                let want_y = truth((p.y - grid.origin.y) / size, grid.rows);
                assert_eq!((cx, cy), (want_x, want_y), "at ({u}, {v}) buckets");
            }
        }
    }

    #[test]
    fn rings_visit_every_site_exactly_once() {
        let positions: Vec<Vec2> = (0..200)
            .map(|k| {
                let t = k as f64;
                Vec2::new((t * 0.618).fract() * 7.0, (t * 0.377).fract() * 3.0)
            })
            .collect();
        let grid = SiteGrid::new(&positions);
        let bucket = grid.bucket_of(positions[17]);
        let mut seen = vec![0; positions.len()];
        for ring in 0..=grid.last_ring(bucket) {
            grid.visit_ring(bucket, ring, |slots| {
                for slot in slots {
                    seen[grid.site_at(slot)] += 1;
                }
            });
        }
        assert!(seen.iter().all(|&c| c == 1));
    }

    #[test]
    fn sites_beyond_a_ring_are_farther_than_its_bound() {
        let positions: Vec<Vec2> = (0..500)
            .map(|k| {
                let t = k as f64;
                Vec2::new((t * 0.7548).fract(), (t * 0.5698).fract())
            })
            .collect();
        let grid = SiteGrid::new(&positions);
        for (i, &p) in positions.iter().enumerate().step_by(37) {
            let bucket = grid.bucket_of(p);
            let last = grid.last_ring(bucket);
            assert_eq!(grid.distance_beyond(p, bucket, last), f64::INFINITY);
            for ring in 0..last {
                let bound = grid.distance_beyond(p, bucket, ring);
                assert!(bound >= ring as f64 * grid.bucket_size() - 1e-12);
                for later in ring + 1..=last {
                    grid.visit_ring(bucket, later, |slots| {
                        for slot in slots {
                            let j = grid.site_at(slot);
                            assert!(p.distance(positions[j]) >= bound, "site {i} ring {ring}");
                        }
                    });
                }
            }
        }
    }

    #[test]
    fn many_sites_bucketed_on_two_threads_keep_every_bucket_in_index_order() {
        // Above PARALLEL_BUCKETING_MIN_SITES (the two-half counting sort),
        // with many buckets holding several sites and a few empty ones.
        let positions: Vec<Vec2> = (0..3 * PARALLEL_BUCKETING_MIN_SITES + 7)
            .map(|k| {
                let t = k as f64;
                let p = Vec2::new((t * 0.7548).fract() * 4.0, (t * 0.5698).fract());
                if k % 5 == 0 {
                    Vec2::new(p.x * 0.1, p.y * 0.1) // crowded corner
                } else {
                    p
                }
            })
            .collect();
        let grid = SiteGrid::new(&positions);
        // The box from the chunks' boxes is the sites' box.
        assert_eq!((grid.origin, grid.upper), bounding_box(&positions));
        let mut seen = vec![0; positions.len()];
        for b in 0..grid.columns * grid.rows {
            let slots = grid.starts[b] as usize..grid.starts[b + 1] as usize;
            let sites: Vec<usize> = slots.map(|s| grid.site_at(s)).collect();
            assert!(
                sites.windows(2).all(|w| w[0] < w[1]),
                "bucket {b} out of order"
            );
            for &i in &sites {
                let (x, y) = grid.bucket_of(positions[i]);
                assert_eq!(y * grid.columns + x, b, "site {i} in the wrong bucket");
                seen[i] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
        assert!(grid.max_occupancy() > 1);
    }

    #[test]
    fn collinear_and_coincident_sites_are_bucketed() {
        let line: Vec<Vec2> = (0..10).map(|k| Vec2::new(k as f64, 2.0)).collect();
        let grid = SiteGrid::new(&line);
        assert!(grid.bucket_size() > 0.0);
        let same = vec![Vec2::new(1.0, 1.0); 5];
        let grid = SiteGrid::new(&same);
        let mut count = 0;
        grid.visit_ring(grid.bucket_of(same[0]), 0, |slots| count += slots.len());
        assert_eq!(count, 5);
    }
}
