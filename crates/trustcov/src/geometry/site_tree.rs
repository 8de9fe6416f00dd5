//! A k-d tree over the sites with, in every node, the bounding box of its
//! sites, their largest weight and a lower bound on their power distances
//! that is linear in the lifted sites (with the sector of the sites about
//! the lifted plane's centre): the index of the power diagram's candidate
//! search. A node whose bounds show that none of its sites can cut a cell
//! is skipped whole, so the search adapts to clustered sites, to weights
//! that vary from place to place and to degenerate layouts (sites in a row,
//! on a circle). A cell whose search grows expensive ([`RELAX_AFTER`]
//! candidates) ignores cuts below the uncertainty of the vertex they cut
//! (docs/geometry.md, "Degenerate layouts").

use super::cell_search::{box_distance_squared, prefetch_site, CellSearch, SearchScratch};
use super::clip::EdgeLabel;
use super::power_cell::CellClipper;
use super::vec2::{larger, smaller};
use super::{PowerDiagram, Site, Vec2};

/// The most sites a leaf holds.
const LEAF_SIZE: usize = 8;

/// A plane below the lifted sites of a node. Lift site j to
/// `z_j = |p_j - o|^2 - w_j` (o: the node's box centre); then for every
/// site of the node `z_j >= slope . (p_j - o) + offset`. Power distances are
/// linear in the lifted sites, `|v - p_j|^2 - w_j = |v - o|^2 - 2 (v - o) .
/// (p_j - o) + z_j`, so the plane gives a lower bound on the power distance
/// from any point to the node's sites. It is exact when the lifted sites are
/// coplanar, as for sites on a circle (whose centre is a vertex of every
/// cell, at the same power distance from every site: a bound from the box
/// alone can never rule such a node out).
///
/// The plane's sites lie on the circle of centre `c = o + slope / 2`
/// (`|p - c|^2 = const + w`), and the power distance from q to a site on
/// the plane is `|q - o|^2 + offset + t . (p_j - o)` with `t = 2 (c - q)`.
/// The bound needs the least `t . (p_j - o)` over the node: from its box
/// it is loose by `|t|` times the box's size, which near the centre of sites
/// on a circle is far more than the cuts the clipper ignores (nodes would
/// have to shrink until the looseness fell below them, O(n) sites a cell);
/// so the node also keeps the sector about c that holds its sites (an axis,
/// the half-angle, the least and largest distance from c), over which that
/// least value is exact for sites on a circle.
///
/// Only nodes whose sites lie in a thin ring about c keep a sector (see
/// [`SECTOR_THICKNESS`]); the others bound `t . (p_j - o)` from the box
/// alone, which is just as true a bound (below).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lift {
    pub(crate) origin: Vec2,
    pub(crate) slope: Vec2,
    pub(crate) offset: f64,
    /// The largest `|z_j| + |slope . (p_j - o)|` (the round-off scale).
    pub(crate) scale: f64,
    /// The sector about `c` (`o + slope / 2`) holding the sites, or `None`
    /// where it could not be much tighter than the box (the sites' distances
    /// from c spread over more than [`SECTOR_THICKNESS`] times the node's
    /// extent): then the node's bound is the box's.
    pub(crate) sector: Option<Sector>,
}

/// A node keeps the sector of its sites about c (o + slope / 2) only when
/// their distances from c spread over at most this fraction of the node's
/// extent (half its box's diagonal): `rho_max - rho_min <=
/// SECTOR_THICKNESS * extent`.
///
/// Why: for `t . (p - c)` the sector's bound is loose by up to `|t|
/// (rho_max - rho_min)` (it takes the outer or the inner radius for every
/// direction), the box's by up to `|t|` times the box's size, so a thick
/// ring cannot be much tighter than the box, while fitting the sector costs
/// two more passes over the sites with a square root and a division each
/// (it made the tree's build 2.5 times as expensive). For sites on a circle
/// (a ring of thickness zero, up to round-off) and arcs with small jitter
/// every node keeps it; for random sites few do (at n = 20,000 clustered,
/// 3 % of the nodes) and the candidates per cell barely change (29.0 ->
/// 29.1, from nodes whose thick ring still beat the box in some direction).
/// The thickness comes from the squared distances `|p_j - c|^2`, computed
/// in the pass that lowers the plane: no square root per site. For
/// unweighted sites it is the spread of the plane's residuals `z_j - slope
/// . (p_j - o) - offset = |p_j - c|^2 - const`, over `rho_max + rho_min`;
/// weights move the residuals but not the sector, whose tightness depends
/// on the positions alone (weighted sites on a thick ring can have
/// coplanar lifts, and their sector is no tighter than their box).
///
/// Dropping the sector never makes a decision unsafe: it only removes the
/// second of two lower bounds that [`Node::lifted_bound`] takes the better
/// of, so the node's bound is the box's, a true lower bound on its own (see
/// [`Node::boxed_bound`]). It can only open more nodes (more candidates,
/// each of which the clipper checks exactly), never skip one that cuts. A
/// NaN thickness (an overflowing slope) fails the test: no sector.
const SECTOR_THICKNESS: f64 = 0.1;

/// The sites' directions from a centre `c` lie within the half-angle h of
/// `axis` (cosine `cos_half`, sine `sin_half`, rounded so the sector only
/// grows) and their distances from c within `[rho_min, rho_max]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sector {
    pub(crate) axis: Vec2,
    pub(crate) cos_half: f64,
    pub(crate) sin_half: f64,
    pub(crate) rho_min: f64,
    pub(crate) rho_max: f64,
}

impl Sector {
    /// Every direction: no information.
    const FULL: Sector = Sector {
        axis: Vec2 { x: 1.0, y: 0.0 },
        cos_half: -1.0,
        sin_half: 0.0,
        rho_min: 0.0,
        rho_max: f64::INFINITY,
    };

    /// The sector about `centre` holding the points `r` (relative to the
    /// same origin).
    fn around(centre: Vec2, points: impl Iterator<Item = Vec2> + Clone) -> Self {
        let mut sum = Vec2::ZERO;
        let (mut rho_min, mut rho_max) = (f64::INFINITY, 0.0f64);
        for r in points.clone() {
            let d = r - centre;
            let rho = d.norm();
            rho_min = smaller(rho_min, rho);
            rho_max = larger(rho_max, rho);
            if rho > 0.0 {
                sum += d / rho;
            }
        }
        let length = sum.norm();
        if !(length > 1e-6 && rho_max.is_finite()) {
            return Sector {
                rho_min: if rho_min.is_finite() { rho_min } else { 0.0 },
                rho_max,
                ..Sector::FULL
            };
        }
        let axis = sum / length;
        let (mut cos_half, mut sin_half) = (1.0f64, 0.0f64);
        for r in points {
            let d = r - centre;
            let rho = d.norm();
            if rho > 0.0 {
                let e = d / rho;
                cos_half = cos_half.min(axis.dot(e));
                if axis.dot(e) > 0.0 {
                    sin_half = sin_half.max(axis.cross(e).abs());
                }
            }
        }
        // Widen by the round-off of the directions (a few units in the last
        // place each); the sine also from the cosine, for h past 90 degrees.
        cos_half = (cos_half - 1e-15).max(-1.0);
        sin_half = sin_half.max((1.0 - cos_half * cos_half).max(0.0).sqrt()) + 1e-15;
        Sector {
            axis,
            cos_half,
            sin_half,
            rho_min,
            rho_max,
        }
    }

    /// The least `t . (p - c)` over points p of the sector (exact for points
    /// spread along the sector's arc).
    #[inline]
    fn least_along(&self, t: Vec2) -> f64 {
        let length = t.norm();
        // Zero (or NaN) tilt: no slope to follow.
        if length.is_nan() || length <= 0.0 {
            return 0.0;
        }
        // The sector's direction nearest to -t: -t itself when within the
        // half-angle, else an edge of the sector (angle gamma - h from -t).
        let along = -t.dot(self.axis) / length;
        let least = if along >= self.cos_half {
            -1.0
        } else {
            let across = (1.0 - along * along).max(0.0).sqrt();
            -(along * self.cos_half + across * self.sin_half)
        };
        let rho = if least < 0.0 {
            self.rho_max
        } else {
            self.rho_min
        };
        length * rho * least
    }
}

impl Lift {
    /// The least-squares plane through the lifted `sites` (slope zero when
    /// their positions are collinear), from their [`NodeSums`], lowered to
    /// lie below every one, and the sector of the sites about its centre
    /// where their ring is thin ([`SECTOR_THICKNESS`]). One more pass over
    /// the sites (the lowering needs the slope).
    fn fit(sites: &[(usize, Site)], sums: &NodeSums) -> Self {
        let (lo, hi) = (sums.lo, sums.hi);
        let origin = lo.lerp(hi, 0.5);
        let slope = sums
            .least_squares_slope(sites.len())
            .map_or(Vec2::ZERO, |about_reference| {
                about_reference + (sums.reference - origin) * 2.0
            });
        let lifted = |s: &Site| {
            let r = s.position - origin;
            (r, r.norm_squared() - s.weight)
        };
        let centre = slope * 0.5;
        let (mut offset, mut scale) = (f64::INFINITY, 0.0f64);
        // The least and largest squared distance from c (comparisons, not
        // `f64::min`: the positions are finite, and this loop is the build's
        // inner one).
        let (mut ring_min, mut ring_max) = (f64::INFINITY, 0.0f64);
        for (_, s) in sites {
            let (r, z) = lifted(s);
            let along = slope.dot(r);
            offset = smaller(offset, z - along);
            scale = larger(scale, z.abs() + along.abs());
            let rho2 = (r - centre).norm_squared();
            if rho2 < ring_min {
                ring_min = rho2;
            }
            if rho2 > ring_max {
                ring_max = rho2;
            }
        }
        let thickness = ring_max.sqrt() - ring_min.sqrt();
        let extent = (hi - lo).norm() * 0.5;
        let sector = (thickness <= SECTOR_THICKNESS * extent)
            .then(|| Sector::around(centre, sites.iter().map(move |(_, s)| s.position - origin)));
        Lift {
            origin,
            slope,
            offset,
            scale,
            sector,
        }
    }
}

/// What one pass over a node's sites gathers: their bounding box and
/// largest weight, and the sums of the least-squares plane through their
/// lifts, about the first site (`reference`, a point of the node known
/// before its box is). About a point a, site j lifts to
/// `z_a = |p_j - a|^2 - w_j`; about the box centre o,
/// `z_o = z_a + 2 (a - o) . (p_j - a) + const`, so the plane's slope about
/// o is that about a plus `2 (a - o)`, and [`Lift::fit`] needs no pass of
/// its own to find it. The sums are raw, not about the mean: they lose a
/// few digits (measured: at most 1e-10 of the slope over the nodes of a
/// million clustered sites), and the plane only needs to be a good one, as
/// it is lowered below every lifted site afterwards.
struct NodeSums {
    lo: Vec2,
    hi: Vec2,
    max_weight: f64,
    /// The input index of the first site of weight `max_weight`.
    heaviest: usize,
    reference: Vec2,
    /// The sums of `r = p - reference` and `z = |r|^2 - w`.
    r: Vec2,
    z: f64,
    /// The sums of `r.x^2`, `r.x r.y`, `r.y^2`, `r.x z` and `r.y z`.
    xx: f64,
    xy: f64,
    yy: f64,
    xz: f64,
    yz: f64,
}

impl NodeSums {
    /// The sums of `sites` (at least one).
    fn of(sites: &[(usize, Site)]) -> Self {
        let reference = sites[0].1.position;
        let mut sums = NodeSums {
            lo: Vec2::new(f64::INFINITY, f64::INFINITY),
            hi: Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
            max_weight: f64::NEG_INFINITY,
            heaviest: sites[0].0,
            reference,
            r: Vec2::ZERO,
            z: 0.0,
            xx: 0.0,
            xy: 0.0,
            yy: 0.0,
            xz: 0.0,
            yz: 0.0,
        };
        for &(i, ref s) in sites {
            let p = s.position;
            sums.lo.x = smaller(sums.lo.x, p.x);
            sums.lo.y = smaller(sums.lo.y, p.y);
            sums.hi.x = larger(sums.hi.x, p.x);
            sums.hi.y = larger(sums.hi.y, p.y);
            if s.weight > sums.max_weight {
                sums.max_weight = s.weight;
                sums.heaviest = i;
            }
            let r = p - reference;
            let z = r.norm_squared() - s.weight;
            sums.r += r;
            sums.z += z;
            sums.xx += r.x * r.x;
            sums.xy += r.x * r.y;
            sums.yy += r.y * r.y;
            sums.xz += r.x * z;
            sums.yz += r.y * z;
        }
        sums
    }

    /// The slope of the least-squares plane `z = slope . r + c` through the
    /// `count` lifted sites, about the reference; `None` when their
    /// positions are collinear (the normal equations singular).
    fn least_squares_slope(&self, count: usize) -> Option<Vec2> {
        let n = count as f64;
        let (mx, my, mz) = (self.r.x / n, self.r.y / n, self.z / n);
        let sxx = self.xx - n * mx * mx;
        let sxy = self.xy - n * mx * my;
        let syy = self.yy - n * my * my;
        let sxz = self.xz - n * mx * mz;
        let syz = self.yz - n * my * mz;
        let det = sxx * syy - sxy * sxy;
        (det > 1e-15 * (sxx + syy) * (sxx + syy) && det.is_finite())
            .then(|| Vec2::new((syy * sxz - sxy * syz) / det, (sxx * syz - sxy * sxz) / det))
    }
}

/// One node: the sites in slots `start..end`, their bounding box, their
/// largest weight (and the input index of a site that has it) and the
/// plane below their lifts; `children` are node indices (none for a leaf).
#[derive(Clone, Debug)]
pub(crate) struct Node {
    pub(crate) lo: Vec2,
    pub(crate) hi: Vec2,
    pub(crate) max_weight: f64,
    pub(crate) heaviest: usize,
    pub(crate) lift: Lift,
    pub(crate) start: usize,
    pub(crate) end: usize,
    pub(crate) children: Option<(usize, usize)>,
}

impl Node {
    /// The squared distance from `q` to the node's box (0 inside).
    #[inline]
    pub(crate) fn distance_squared(&self, q: Vec2) -> f64 {
        box_distance_squared(self.lo, self.hi, q)
    }

    /// The box part of [`lifted_bound`](Self::lifted_bound) alone (the same
    /// numbers): the plane's bound with `t . (p_j - o)` taken from the box.
    /// Cheaper than the sector's, and never above the bound
    /// `lifted_bound` returns after round-off, so a node it rules out is
    /// ruled out by that one too; for a node without a sector it is
    /// `lifted_bound`.
    ///
    /// It holds for every node, sector or not: with `u = q - o` and `r_j =
    /// p_j - o`, `|q - p_j|^2 - w_j = |u|^2 - 2 u . r_j + z_j >= |u|^2 +
    /// offset + (slope - 2 u) . r_j` (the plane lies below every lifted
    /// site), and `r_j` lies in the box (half-sides `half` about o), so
    /// `(slope - 2 u) . r_j >= -spread`. The round-off of the plane's
    /// offset and of this sum is a few units in the last place of `scale`
    /// and the other terms, inside the allowance `ROUND_OFF` times the
    /// second number.
    #[inline]
    fn boxed_bound(&self, q: Vec2) -> (f64, f64) {
        let lift = &self.lift;
        let u = q - lift.origin;
        let half = (self.hi - self.lo) * 0.5;
        let tilt = lift.slope - u * 2.0;
        let spread = tilt.x.abs() * half.x + tilt.y.abs() * half.y;
        let base = u.norm_squared() + lift.offset;
        (
            base - spread,
            u.norm_squared() + lift.offset.abs() + spread + lift.scale,
        )
    }

    /// A lower bound on `|q - p_j|^2 - w_j` over the node's sites from its
    /// [`Lift`], and the size of its round-off: the least of
    /// `t . (p_j - o)` from the box or from the sector, whichever bound is
    /// higher after its round-off (`ROUND_OFF` times its scale); the box's
    /// for a node without a sector.
    #[inline]
    fn lifted_bound(&self, q: Vec2) -> (f64, f64) {
        let lift = &self.lift;
        let boxed = self.boxed_bound(q);
        let Some(ring) = &lift.sector else {
            return boxed;
        };
        let u = q - lift.origin;
        let tilt = lift.slope - u * 2.0;
        let base = u.norm_squared() + lift.offset;
        let centre = lift.slope * 0.5;
        let arc = tilt.dot(centre) + ring.least_along(tilt);
        let sector = (
            base + arc,
            boxed.1 + tilt.norm() * (centre.norm() + ring.rho_max),
        );
        let sure = |(bound, scale): (f64, f64)| bound - ROUND_OFF * scale;
        if sure(sector) > sure(boxed) {
            sector
        } else {
            boxed
        }
    }
}

/// A k-d tree of sites, split at the median of the longer side of each box.
/// The sites are stored in tree order (`slots`), so a node's sites are
/// contiguous; node 0 is the root.
#[derive(Clone, Debug)]
pub(crate) struct SiteTree {
    pub(crate) nodes: Vec<Node>,
    pub(crate) slots: Vec<(usize, Site)>,
    /// The slot of every site, by input index.
    slot_of: Vec<u32>,
}

impl SiteTree {
    /// Builds the tree in O(n log n), subtrees of more than
    /// [`PARALLEL_BUILD`] sites on two threads (rayon); the tree (its nodes,
    /// their order and the order of the slots) does not depend on the
    /// number of threads.
    pub(crate) fn new(sites: &[Site]) -> Self {
        Self::of_slots(sites.iter().copied().enumerate().collect(), sites.len())
    }

    /// [`new`](Self::new) of some of the sites: `slots` holds `(i, site i)`
    /// for input indices `i` below `indices`.
    fn of_slots(mut slots: Vec<(usize, Site)>, indices: usize) -> Self {
        let mut counts = std::collections::HashMap::new();
        let total = node_count(slots.len(), &mut counts);
        let placeholder = Node {
            lo: Vec2::ZERO,
            hi: Vec2::ZERO,
            max_weight: 0.0,
            heaviest: 0,
            lift: Lift {
                origin: Vec2::ZERO,
                slope: Vec2::ZERO,
                offset: 0.0,
                scale: 0.0,
                sector: None,
            },
            start: 0,
            end: 0,
            children: None,
        };
        let mut nodes = vec![placeholder; if slots.is_empty() { 0 } else { total }];
        if !slots.is_empty() {
            build(&mut slots, &mut nodes, 0, 0, &counts);
        }
        let mut slot_of = vec![0; indices];
        for (slot, &(i, _)) in slots.iter().enumerate() {
            slot_of[i] = slot as u32;
        }
        SiteTree {
            nodes,
            slots,
            slot_of,
        }
    }

    /// Whether two sites may share a position: two in one leaf do, or the
    /// closed boxes of two children of some node meet (two sites at one
    /// position in different leaves put it in both children's boxes).
    /// False for evenly spread or clustered random sites, at the cost of
    /// one pass over the nodes.
    fn may_hold_coincident_sites(&self) -> bool {
        self.nodes.iter().any(|node| match node.children {
            Some((left, right)) => {
                let (a, b) = (&self.nodes[left], &self.nodes[right]);
                a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y
            }
            None => {
                let leaf = &self.slots[node.start..node.end];
                (1..leaf.len()).any(|k| {
                    let p = leaf[k].1.position;
                    leaf[..k].iter().any(|(_, other)| other.position == p)
                })
            }
        })
    }

    /// The site of input index `i`.
    fn site(&self, i: usize) -> Site {
        self.slots[self.slot_of[i] as usize].1
    }

    /// The number of sites.
    pub(crate) fn len(&self) -> usize {
        self.slots.len()
    }

    /// The smallest node holding `slot` that has at least `size` sites (or
    /// the root when the tree is smaller), and in `siblings` the other child
    /// of each node on the way down to it, from the root's down (so the
    /// deepest, nearest the slot, is last).
    pub(crate) fn node_around(&self, slot: usize, size: usize, siblings: &mut Vec<usize>) -> usize {
        siblings.clear();
        let mut at = 0;
        while let Some((left, right)) = self.nodes[at].children {
            let (next, other) = if slot < self.nodes[left].end {
                (left, right)
            } else {
                (right, left)
            };
            if self.nodes[next].end - self.nodes[next].start < size {
                break;
            }
            siblings.push(other);
            at = next;
        }
        at
    }
}

impl SiteTree {
    /// The `k` sites nearest to `q` (fewer when the tree is smaller), as
    /// (squared distance, slot), in `out`, by a depth-first search that
    /// skips nodes farther than the k-th nearest found so far.
    fn nearest(&self, q: Vec2, k: usize, out: &mut Vec<(f64, usize)>) {
        out.clear();
        if self.nodes.is_empty() || k == 0 {
            return;
        }
        let mut stack = vec![0];
        while let Some(n) = stack.pop() {
            let node = &self.nodes[n];
            let d2 = node.distance_squared(q);
            if out.len() == k && d2 >= out[k - 1].0 {
                continue;
            }
            match node.children {
                Some((left, right)) => {
                    let (l, r) = (&self.nodes[left], &self.nodes[right]);
                    if l.distance_squared(q) <= r.distance_squared(q) {
                        stack.extend([right, left]);
                    } else {
                        stack.extend([left, right]);
                    }
                }
                None => {
                    for slot in node.start..node.end {
                        let d2 = (self.slots[slot].1.position - q).norm_squared();
                        if out.len() == k && d2 >= out[k - 1].0 {
                            continue;
                        }
                        let at = out.partition_point(|e| e.0 <= d2);
                        out.insert(at, (d2, slot));
                        out.truncate(k);
                    }
                }
            }
        }
    }
}

/// Subtrees of at least this many sites are built on two threads.
const PARALLEL_BUILD: usize = 4096;

/// The number of nodes of the tree of `m` sites (a leaf up to
/// [`LEAF_SIZE`] sites, else the node and the trees of its `m / 2` and
/// `m - m / 2` sites), remembered in `counts` (a few sizes per level).
fn node_count(m: usize, counts: &mut std::collections::HashMap<usize, usize>) -> usize {
    if m <= LEAF_SIZE {
        return 1;
    }
    if let Some(&c) = counts.get(&m) {
        return c;
    }
    let c = 1 + node_count(m / 2, counts) + node_count(m - m / 2, counts);
    counts.insert(m, c);
    c
}

/// Builds the node of `slots` (the tree's slots `start..start + len`;
/// `counts` from [`node_count`] of the whole tree) into
/// `nodes[0]` (node `index`), its subtrees into the rest of `nodes` in
/// preorder: the left child is node `index + 1`, the right one follows the
/// left subtree's [`node_count`] nodes.
fn build(
    slots: &mut [(usize, Site)],
    nodes: &mut [Node],
    start: usize,
    index: usize,
    counts: &std::collections::HashMap<usize, usize>,
) {
    let m = slots.len();
    let sums = NodeSums::of(slots);
    let (lo, hi, max_weight, heaviest) = (sums.lo, sums.hi, sums.max_weight, sums.heaviest);
    let lift = Lift::fit(slots, &sums);
    let (this, rest) = nodes.split_at_mut(1);
    this[0] = Node {
        lo,
        hi,
        max_weight,
        heaviest,
        lift,
        start,
        end: start + m,
        children: None,
    };
    if m <= LEAF_SIZE {
        return;
    }
    let half = m / 2;
    let by_x = hi.x - lo.x >= hi.y - lo.y;
    if by_x {
        split_at_median(slots, half, |p| p.x);
    } else {
        split_at_median(slots, half, |p| p.y);
    }
    let left_count = if half <= LEAF_SIZE { 1 } else { counts[&half] };
    let (left, right) = (index + 1, index + 1 + left_count);
    this[0].children = Some((left, right));
    let (left_slots, right_slots) = slots.split_at_mut(half);
    let (left_nodes, right_nodes) = rest.split_at_mut(left_count);
    if m >= PARALLEL_BUILD {
        rayon::join(
            || build(left_slots, left_nodes, start, left, counts),
            || build(right_slots, right_nodes, start + half, right, counts),
        );
    } else {
        build(left_slots, left_nodes, start, left, counts);
        build(right_slots, right_nodes, start + half, right, counts);
    }
}

/// Puts the site of rank `half` along `coordinate` in slot `half`, those
/// before it in the slots before, ties broken by site index so that the
/// tree depends on nothing else. Generic in the coordinate, so each axis
/// gets its own comparison (not one that picks the axis every time).
fn split_at_median(slots: &mut [(usize, Site)], half: usize, coordinate: impl Fn(Vec2) -> f64) {
    slots.select_nth_unstable_by(half, |a, b| {
        coordinate(a.1.position)
            .total_cmp(&coordinate(b.1.position))
            .then(a.0.cmp(&b.0))
    });
}

/// The smallest node around a cell's own site with at least this many
/// sites gives the cell's first candidates, clipped by nearest first before
/// the tree is searched (nodes of 8-15 sites). It was 16 until the heavy
/// neighbors came first ([`TreeSearch::clip_by_heavy_neighbors`]): they
/// do much of what the larger first nodes did for clustered sites, and
/// with them 8 is faster (paired, clustered sites on 2 threads: 0.975 at
/// 1e5, 0.960 at 1e6).
const FIRST_CANDIDATES: usize = 8;

/// The candidate search of [`power_diagram`](super::power_diagram) on a
/// [`SiteTree`].
pub(crate) struct TreeSearch<'s> {
    tree: SiteTree,
    /// The sites the tree was built from, in index order.
    sites: &'s [Site],
    /// The sites left out of the tree, each at the position of another
    /// site that owns their common cell ([`hidden_coincident`]): their
    /// cells are empty, in the slots after the tree's.
    hidden: Vec<(usize, Site)>,
}

impl<'s> TreeSearch<'s> {
    /// The search over `sites`. Coincident sites are left out of the tree
    /// but for the one that owns their cell (the heavier, then the lower
    /// index), and the others get empty cells: the search of a cell could
    /// otherwise rule out the node of a site at its own position (the
    /// bound is then exactly the cell's own power distance, a tie) and
    /// never meet it, and each of hundreds of copies of one site would
    /// keep the whole cell. Positions are compared only when the tree may
    /// hold coincident sites ([`SiteTree::may_hold_coincident_sites`]).
    pub(crate) fn new(sites: &'s [Site]) -> Self {
        let tree = SiteTree::new(sites);
        if !tree.may_hold_coincident_sites() {
            return TreeSearch {
                tree,
                sites,
                hidden: Vec::new(),
            };
        }
        let hidden_flags = hidden_coincident(sites);
        let split = |hide: bool| -> Vec<(usize, Site)> {
            (0..sites.len())
                .filter(|&i| hidden_flags[i] == hide)
                .map(|i| (i, sites[i]))
                .collect()
        };
        let hidden = split(true);
        let tree = if hidden.is_empty() {
            tree
        } else {
            SiteTree::of_slots(split(false), sites.len())
        };
        TreeSearch {
            tree,
            sites,
            hidden,
        }
    }

    /// Completes the current cell of `scratch` (site `site`, already
    /// clipped by the sites in slots `seen`): clips it by every other site
    /// of every tree node that the stopping rule cannot rule out, nearer
    /// child first; the cell is left in the clipper. The index search of
    /// [`SiteGrid`](super::site_grid::SiteGrid) hands its hard cells over
    /// to this.
    pub(crate) fn complete(
        &self,
        site: Site,
        seen: std::ops::Range<usize>,
        scratch: &mut SearchScratch<'_>,
    ) {
        scratch.stack.clear();
        scratch.stack.push(0);
        self.search_stacked(site, seen, scratch);
    }

    /// Clips the cell of `site` (just started) by the heaviest site of each
    /// node on `scratch.stack` (the siblings of the way down to the cell's
    /// first candidates, [`SiteTree::node_around`]), smallest first, whose
    /// box and largest weight allow a site that covers `site` (`|p_j -
    /// p_i|^2 < w_j - w_i`: at p_i itself, j is nearer in power distance
    /// than i); false once the cell is empty. Far nodes never pass the test,
    /// so only a few nodes next to the cell's first candidates give a site.
    ///
    /// Where weights are large against the squared spacing of the sites,
    /// most cells are empty, each hidden by a heavy site some spacings away
    /// that is often not among its nearest sites: such a cell used to stay
    /// open until the search met that site in another node. (The peer
    /// benchmark's clustered sites weigh up to 0.5 / n, 180 times the
    /// squared spacing at the blob's centre: the heaviest cover some 13
    /// spacings around them.) Clipped first, the heavy sites empty many
    /// of those cells at once. At 1e5 clustered sites, 22,000 of the 77,000
    /// empty cells are emptied by them alone; the cells searched past their
    /// first candidates fell from 57,000 to 34,000, the candidates per cell
    /// from 27.4 to 21.4. A heavy site is offered again when the search
    /// meets it, and cuts nothing more then; each cell is the same up to
    /// round-off.
    fn clip_by_heavy_neighbors(&self, site: Site, scratch: &mut SearchScratch<'_>) -> bool {
        let tree = &self.tree;
        let SearchScratch {
            stack,
            clipper,
            examined,
            ..
        } = scratch;
        for &n in stack.iter().rev() {
            let node = &tree.nodes[n];
            let heavier = node.max_weight - site.weight;
            if heavier > 0.0 && node.distance_squared(site.position) < heavier {
                let other = self.sites[node.heaviest];
                let d2 = (other.position - site.position).norm_squared();
                *examined += 1;
                clipper.clip_at_keeping_radius(node.heaviest, other, d2.sqrt());
            }
        }
        clipper.update_radius();
        !clipper.is_empty()
    }

    /// [`complete`](Self::complete) from the nodes on `scratch.stack`
    /// (searched last one first) instead of the root: with the nodes of
    /// `seen`, they must hold every site but the cell's own.
    ///
    /// From the siblings of the way down to the node of `seen`
    /// ([`SiteTree::node_around`]) the search visits the nodes the root's
    /// does in the same order (nearer child first), but without the root's
    /// tests of the nodes on that way: those hold the cell's site and its
    /// first candidates, the cell's edges lie on the bisectors of some of
    /// them, and so their bounds never rule them out. They were a third of
    /// the nodes a clustered cell examined.
    fn search_stacked(
        &self,
        site: Site,
        seen: std::ops::Range<usize>,
        scratch: &mut SearchScratch<'_>,
    ) {
        let tree = &self.tree;
        let mut expensive = false;
        while let Some(n) = scratch.stack.pop() {
            if scratch.clipper.edges().len() > LARGE_CELL && scratch.examined >= NEAREST_AFTER {
                return self.finish_large_cell(site, scratch);
            }
            if !expensive && scratch.examined >= NEAREST_AFTER {
                // The first candidates were those of the node around the
                // site; next to a split they lie on one side of it only,
                // and the cell stays open (and costly) on the other side
                // until the nearest sites there come: clip by them now.
                expensive = true;
                tree.nearest(
                    site.position,
                    NEAREST_WHEN_EXPENSIVE,
                    &mut scratch.candidates,
                );
                if !scratch.offer_nearest_first(|s| tree.slots[s]) {
                    return;
                }
            }
            let node = &tree.nodes[n];
            scratch.regions += 1;
            if (node.start >= seen.start && node.end <= seen.end)
                || !may_cut(scratch, tree, site, node)
            {
                continue;
            }
            match node.children {
                Some((left, right)) => {
                    // Nearer child on top: it shrinks the cell first.
                    let (l, r) = (&tree.nodes[left], &tree.nodes[right]);
                    if l.distance_squared(site.position) <= r.distance_squared(site.position) {
                        scratch.stack.push(right);
                        scratch.stack.push(left);
                    } else {
                        scratch.stack.push(left);
                        scratch.stack.push(right);
                    }
                }
                None => {
                    for s in node.start..node.end {
                        if seen.contains(&s) {
                            continue;
                        }
                        let (j, other) = tree.slots[s];
                        let d2 = (other.position - site.position).norm_squared();
                        if !scratch.offer(d2, j, other) {
                            return;
                        }
                    }
                }
            }
        }
    }
}

impl TreeSearch<'_> {
    /// Completes a cell of more than [`LARGE_CELL`] vertices: every site
    /// whose distance from the cell's site does not rule it out (`d < R +
    /// sqrt(R^2 + w_j - w_i)`, the coarse form of the stopping rule, with R
    /// the cell's largest vertex distance now, which only shrinks) is
    /// collected from the tree, and the cell clipped by all of them in
    /// angular order ([`CellClipper::clip_by_many`]). The node tests and
    /// clips of the search cost O(m) each for a cell of m vertices, which
    /// made the cell of a site at the centre of n sites on a circle (an
    /// n-gon) cost O(n^2); this costs O(k log k) for the k sites
    /// collected. The cell is exact (nothing that can cut is left out).
    fn finish_large_cell(&self, site: Site, scratch: &mut SearchScratch<'_>) {
        let tree = &self.tree;
        let clipper = &scratch.clipper;
        let (radius, tolerance) = (clipper.radius(), clipper.tolerance());
        let index = clipper.index();
        let mut found: Vec<(usize, Site)> = Vec::new();
        scratch.stack.clear();
        scratch.stack.push(0);
        while let Some(n) = scratch.stack.pop() {
            let node = &tree.nodes[n];
            scratch.regions += 1;
            let coarse = radius * radius + (node.max_weight - site.weight);
            if coarse < 0.0 {
                continue;
            }
            let reach = radius + coarse.sqrt() + tolerance;
            if node.distance_squared(site.position) > reach * reach {
                continue;
            }
            match node.children {
                Some((left, right)) => scratch.stack.extend([right, left]),
                None => {
                    for &(j, other) in &tree.slots[node.start..node.end] {
                        let d2 = (other.position - site.position).norm_squared();
                        if j != index
                            && !clipper.out_of_reach(d2, other.weight)
                            && clipper.may_cut(d2.sqrt(), other.weight)
                        {
                            found.push((j, other));
                        }
                    }
                }
            }
        }
        scratch.examined += found.len();
        scratch.clipper.clip_by_many(&found);
    }
}

/// The number of vertices from which a cell that has examined
/// [`NEAREST_AFTER`] candidates is completed by
/// [`TreeSearch::finish_large_cell`]: far more than any cell of a
/// non-degenerate input has (about 6 on average, 20-odd at most), so only
/// cells with very many neighbors take it (the candidate budget keeps out
/// the few cells of sites in two rows that have that many vertices for a
/// while, and whose searches stay short).
const LARGE_CELL: usize = 128;

/// The number of nearest sites a cell is clipped by once it has examined
/// [`NEAREST_AFTER`] candidates.
const NEAREST_WHEN_EXPENSIVE: usize = 16;

/// The number of candidates after which a cell is clipped by its
/// [`NEAREST_WHEN_EXPENSIVE`] nearest sites (which changes the order of its
/// clips, and so its vertices in their last bits: far above what cells of
/// non-degenerate inputs need, 190 at most at n = 1e5).
const NEAREST_AFTER: usize = 512;

/// The relative round-off allowed for in a node's lifted bound.
const ROUND_OFF: f64 = 1e-13;

/// The number of candidates after which a cell's search is expensive: the
/// rest of it skips a node when its bound, without its round-off allowance,
/// shows that no site of it cuts a vertex deeper than the larger of the
/// clipping tolerance and the vertex's [`vertex_uncertainty`]. Cells of
/// evenly spread sites take about 27 candidates (up to about 110 at
/// n = 1e5; clustered and weighted sites up to 190): those that pass
/// the budget have well-conditioned vertices and tight bounds, so the rule
/// skips nothing the exact one would not (`relaxed_cells` stays 0, tested).
/// Sites on a circle need ever more candidates as n grows without it.
pub(crate) const RELAX_AFTER: usize = 128;

/// The stopping rule for a whole tree node: a site j cuts the cell only if
/// some vertex v has `|v - p_j|^2 - w_j < |v - p_i|^2 - w_i` by more than
/// `2 |p_j - p_i| tol` (the clipper ignores cuts within its tolerance). Two
/// lower bounds on the left side hold for every site of the node: the
/// distance from v to its box less its largest weight, and its [`Lift`]; if
/// at no vertex both bounds fall short, no site of the node can cut.
///
/// Once the cell has examined [`RELAX_AFTER`] candidates, `tol` at vertex v
/// becomes the larger of `tol` and [`vertex_uncertainty`] (a cut of v
/// shallower than the distance v moves when the sites move by half a unit
/// in the last place is not meaningful), and a node ruled out only by that
/// marks the cell as relaxed. At well-conditioned vertices the uncertainty
/// is far below `tol`, so the rule is the exact one.
fn may_cut(scratch: &mut SearchScratch<'_>, tree: &SiteTree, site: Site, node: &Node) -> bool {
    let clipper = &scratch.clipper;
    let slack = node.max_weight - site.weight;
    let tol = clipper.tolerance();
    // The coarse test first: with R the cell's largest vertex distance,
    // a site at distance d can only cut if d < R + sqrt(R^2 + slack).
    let radius = clipper.radius();
    let coarse = radius * radius + slack;
    if coarse < 0.0 {
        return false;
    }
    let reach = radius + coarse.sqrt() + tol;
    let gap2 = node.distance_squared(site.position);
    if gap2 > reach * reach {
        return false;
    }
    let gap = gap2.sqrt();
    // A cut within the tolerance is no cut: `2 |d| tol` in power distance.
    let cuts_at = |v: Vec2, tol_v: f64, round_off: f64| {
        let own = v.norm_squared() + slack;
        let q = site.position + v;
        if node.distance_squared(q) >= own + 1e-9 * own.abs() + tol * tol {
            return false;
        }
        let own_power = v.norm_squared() - site.weight;
        let threshold = own_power - 2.0 * gap * tol_v;
        if round_off > 0.0 {
            // The box bound first: when it rules the node out, so does the
            // better of the two that `lifted_bound` picks by their value
            // after round-off (the test below is that value, less
            // `round_off |own_power|`), and the sector's costs four square
            // roots.
            let (bound, scale) = node.boxed_bound(q);
            let cuts = bound - round_off * (scale + own_power.abs()) < threshold;
            if !cuts || node.lift.sector.is_none() {
                // Without a sector `lifted_bound` is this bound.
                return cuts;
            }
        }
        let (bound, scale) = node.lifted_bound(q);
        bound - round_off * (scale + own_power.abs()) < threshold
    };
    let exact_cut = clipper.vertices().any(|v| cuts_at(v, tol, ROUND_OFF));
    let m = clipper.edges().len();
    scratch.clipper.count_vertices(m);
    if !exact_cut {
        return false;
    }
    if scratch.examined < RELAX_AFTER {
        return true;
    }
    scratch.clipper.count_vertices(m);
    let clipper = &scratch.clipper;
    let edges = clipper.edges();
    let relaxed_cut = (0..edges.len()).any(|k| {
        let tol_v = larger(vertex_uncertainty(clipper, tree, site, k), tol);
        cuts_at(edges[k].0, tol_v, 0.0)
    });
    if !relaxed_cut {
        scratch.relaxed = true;
    }
    relaxed_cut
}

/// Half a unit in the last place, relative: the rounding of an input
/// coordinate.
const HALF_ULP: f64 = f64::EPSILON / 2.0;

/// How far vertex `k` of the current cell of `site` (clipped by `clipper`)
/// can move when every site's coordinates and weight move by half a unit
/// in their last place (Q's vertices are exact), to first order: the two
/// lines meeting at the vertex each move by `u_a`, `u_b`, and the vertex by
/// at most `(u_a + u_b) / |sin theta|`, theta the angle between them. The
/// bisector of sites i and j, `|x - p_i|^2 - w_i = |x - p_j|^2 - w_j`,
/// moves at v by `(2 |v - p_i| e_i + 2 |v - p_j| e_j + h (|w_i| + |w_j|)) /
/// (2 |p_j - p_i|)`, `e` a site's displacement (`sqrt 2 h |p|_inf`, h half
/// an ulp); each line also gets `e_i` for the rounding of the vertex's own
/// coordinates. Large where two nearly parallel bisectors meet far from
/// close sites: the centre of sites on a circle, where it is about
/// `4 e / alpha^2` (alpha the angle between neighbors seen from the centre).
fn vertex_uncertainty(clipper: &CellClipper<'_>, tree: &SiteTree, site: Site, k: usize) -> f64 {
    let edges = clipper.edges();
    let m = edges.len();
    let v = edges[k].0;
    let displacement = |p: Vec2| std::f64::consts::SQRT_2 * HALF_ULP * larger(p.x.abs(), p.y.abs());
    let e_i = displacement(site.position);
    // The unit normal of an edge's line and how far the line moves at v.
    let line = |label: EdgeLabel| -> (Vec2, f64) {
        match label {
            EdgeLabel::Boundary(b) => {
                let q = clipper.environment().vertices();
                let along = q[(b + 1) % q.len()] - q[b];
                (along.perp() / along.norm(), e_i)
            }
            EdgeLabel::Site(j) => {
                let other = tree.site(j);
                let d = other.position - site.position;
                let distance = d.norm();
                let shift = 2.0 * v.norm() * e_i
                    + 2.0 * (v - d).norm() * displacement(other.position)
                    + HALF_ULP * (site.weight.abs() + other.weight.abs());
                (d / distance, shift / (2.0 * distance) + e_i)
            }
        }
    };
    let (n_a, u_a) = line(edges[super::polygon::cyclic_previous(k, m)].1);
    let (n_b, u_b) = line(edges[k].1);
    let sin = n_a.cross(n_b).abs();
    let moved = (u_a + u_b) / sin;
    // Parallel lines (sin 0, or NaN from a zero-length normal): the vertex
    // is not determined at all; bound it by the diameter of Q.
    let diameter = clipper.environment().diameter();
    if moved.is_nan() {
        diameter
    } else {
        smaller(moved, diameter)
    }
}

/// For each site, whether another site at the same position owns their
/// common cell: a heavier one, or one of equal weight and lower index.
fn hidden_coincident(sites: &[Site]) -> Vec<bool> {
    // `+ 0.0` makes -0.0 into 0.0: equal positions, equal keys.
    let key = |s: &Site| {
        (
            (s.position.x + 0.0).to_bits(),
            (s.position.y + 0.0).to_bits(),
        )
    };
    let mut owner: std::collections::HashMap<(u64, u64), usize> =
        std::collections::HashMap::with_capacity(sites.len());
    for (i, site) in sites.iter().enumerate() {
        owner
            .entry(key(site))
            .and_modify(|o| {
                if site.weight > sites[*o].weight {
                    *o = i;
                }
            })
            .or_insert(i);
    }
    sites
        .iter()
        .enumerate()
        .map(|(i, site)| owner[&key(site)] != i)
        .collect()
}

impl CellSearch for TreeSearch<'_> {
    fn len(&self) -> usize {
        self.tree.len() + self.hidden.len()
    }

    /// First clipped by the heaviest sites of the nodes next to it that can
    /// hide it ([`TreeSearch::clip_by_heavy_neighbors`]), then by the sites
    /// of the smallest tree node around its site with at least
    /// [`FIRST_CANDIDATES`] sites, nearest first, then
    /// completed from the other children of the nodes on the way down to it
    /// ([`TreeSearch::search_stacked`]).
    fn cell(&self, slot: usize, scratch: &mut SearchScratch<'_>) {
        let tree = &self.tree;
        if let Some(&(i, site)) = slot.checked_sub(tree.len()).map(|k| &self.hidden[k]) {
            scratch.start(i, site);
            scratch.clipper.empty();
            return;
        }
        let (i, site) = tree.slots[slot];
        prefetch_site(&self.sites[i]);
        scratch.start(i, site);
        let first = &tree.nodes[tree.node_around(slot, FIRST_CANDIDATES, &mut scratch.stack)];
        let seen = first.start..first.end;
        scratch.candidates.clear();
        scratch
            .candidates
            .extend(seen.clone().filter(|&s| s != slot).map(|s| {
                let d2 = (tree.slots[s].1.position - site.position).norm_squared();
                (d2, s)
            }));
        if self.clip_by_heavy_neighbors(site, scratch)
            && scratch.offer_nearest_first(|s| tree.slots[s])
        {
            self.search_stacked(site, seen, scratch);
        }
    }

    /// Clipped by the previous neighbors first, then
    /// [`complete`](TreeSearch::complete)d from the root (the hint sites
    /// come again there and cut nothing more).
    fn warm_cell(
        &self,
        slot: usize,
        sites: &[Site],
        previous: &PowerDiagram,
        scratch: &mut SearchScratch<'_>,
    ) {
        if slot >= self.tree.len() {
            return self.cell(slot, scratch);
        }
        let (i, site) = self.tree.slots[slot];
        match scratch.start_warm(i, site, sites, previous) {
            None => self.cell(slot, scratch),
            Some(false) => {}
            Some(true) => self.complete(site, 0..0, scratch),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sites(n: usize) -> Vec<Site> {
        (0..n)
            .map(|k| {
                let t = k as f64;
                Site::new(
                    Vec2::new((t * 0.7548).fract() * 5.0, (t * 0.5698).fract()),
                    (t * 1.3).sin(),
                )
            })
            .collect()
    }

    /// `n` sites spread evenly over a disc of radius 0.05 about (0.5, 0.5),
    /// with weights up to 100 times the squared spacing of the sites (as
    /// the peer benchmark's clustered sites, whose heaviest weights are
    /// some 180 times it): most cells are empty, each hidden by a heavy
    /// site a few spacings away.
    fn heavy_blob(n: usize) -> Vec<Site> {
        let spacing_squared = std::f64::consts::PI * 0.05 * 0.05 / n as f64;
        (0..n)
            .map(|k| {
                let t = k as f64;
                let r = 0.05 * (t * 0.7548).fract().sqrt();
                let a = std::f64::consts::TAU * (t * 0.5698).fract();
                let p = Vec2::new(0.5 + r * a.cos(), 0.5 + r * a.sin());
                Site::new(p, 100.0 * spacing_squared * (t * 0.2871).fract())
            })
            .collect()
    }

    /// The neighbors of `cell` along edges longer than `1e-8`, sorted.
    fn long_edge_neighbors(cell: &crate::geometry::PowerCell) -> Vec<usize> {
        let mut sites: Vec<usize> = cell
            .neighbors
            .iter()
            .filter(|e| e.length() > 1e-8)
            .map(|e| e.site)
            .collect();
        sites.sort_unstable();
        sites
    }

    #[test]
    fn heavy_neighbors_hide_many_cells_and_every_cell_is_the_brute_force_one() {
        // The truth: each cell clipped by every other site, in index order
        // (`power_cell`), with the neighbor along each edge; the tree's
        // cells, whose heaviest neighbors are clipped by first, must have
        // the same polygons and the same neighbors (a heavy site's label
        // lost or swapped would show here).
        let n = 1_500;
        let sites = heavy_blob(n);
        let q = crate::ConvexPolygon::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
        let search = TreeSearch::new(&sites);
        let mut scratch = SearchScratch::new(&q);
        let (mut hidden, mut hidden_by_heavy_neighbors) = (0, 0);
        for slot in 0..n {
            let (i, site) = search.tree.slots[slot];
            scratch.start(i, site);
            search
                .tree
                .node_around(slot, FIRST_CANDIDATES, &mut scratch.stack);
            if !search.clip_by_heavy_neighbors(site, &mut scratch) {
                hidden_by_heavy_neighbors += 1;
            }
            search.cell(slot, &mut scratch);
            let cell = scratch.clipper.finish();
            let others: Vec<(usize, Site)> =
                (0..n).filter(|&j| j != i).map(|j| (j, sites[j])).collect();
            let truth = crate::geometry::power_cell(i, site, &others, &q);
            assert_eq!(cell.is_empty(), truth.is_empty(), "cell {i}");
            if truth.is_empty() {
                hidden += 1;
                continue;
            }
            let (u, v) = (&cell.vertices, &truth.vertices);
            assert_eq!(u.len(), v.len(), "cell {i}");
            let same = (0..v.len())
                .any(|shift| (0..u.len()).all(|k| u[k].distance(v[(k + shift) % v.len()]) < 1e-12));
            assert!(same, "cell {i}: {u:?} against {v:?}");
            assert_eq!(
                long_edge_neighbors(&cell),
                long_edge_neighbors(&truth),
                "cell {i}"
            );
        }
        // The layout is the hard case the heavy neighbors are for: most
        // cells hidden, and many of them by those alone.
        assert!(hidden > n / 2, "{hidden} hidden cells of {n}");
        assert!(
            hidden_by_heavy_neighbors > hidden / 4,
            "{hidden_by_heavy_neighbors} of {hidden} hidden by the heavy neighbors alone"
        );
    }

    /// Sites whose lifts about any origin lie on one plane: weights
    /// `w_j = |p_j - c|^2 - rho^2` make `|p_j - o|^2 - w_j = 2 (c - o) .
    /// (p_j - o) + const`, so the least-squares plane is that one, of slope
    /// `2 (c - o)`, and every lift lies on it.
    fn coplanar_lifts(count: usize, centre: Vec2, corner: Vec2, size: f64) -> Vec<(usize, Site)> {
        (0..count)
            .map(|k| {
                let t = k as f64;
                let p = corner + Vec2::new((t * 0.7548).fract(), (t * 0.5698).fract()) * size;
                (
                    k,
                    Site::new(p, (p - centre).norm_squared() - 0.3 * size * size),
                )
            })
            .collect()
    }

    #[test]
    fn the_plane_through_coplanar_lifts_has_their_circle_s_slope_and_lies_on_them() {
        // Unit boxes near the origin, and a small box far from it (the sums
        // are taken about the first site, the slope moved to the box centre).
        for (corner, size) in [
            (Vec2::new(0.0, 0.0), 1.0),
            (Vec2::new(-3.0, 2.0), 1.0),
            (Vec2::new(1.0e3, -2.0e3), 1.0e-3),
        ] {
            let centre = corner + Vec2::new(2.7, -1.3) * size;
            let sites = coplanar_lifts(200, centre, corner, size);
            let lift = Lift::fit(&sites, &NodeSums::of(&sites));
            let expected = (centre - lift.origin) * 2.0;
            let error = (lift.slope - expected).norm();
            assert!(
                error <= 1e-9 * expected.norm(),
                "corner {corner:?}: slope {:?} against {expected:?}",
                lift.slope
            );
            // Lowered below every lift, and by no more than round-off.
            for (_, site) in &sites {
                let r = site.position - lift.origin;
                let gap = r.norm_squared() - site.weight - lift.slope.dot(r) - lift.offset;
                assert!(gap >= 0.0 && gap <= 1e-9 * lift.scale, "gap {gap:e}");
            }
        }
    }

    #[test]
    fn sites_in_a_row_get_a_flat_plane() {
        let sites: Vec<(usize, Site)> = (0..50)
            .map(|k| {
                (
                    k,
                    Site::new(Vec2::new(0.1 * k as f64, 0.25), 0.01 * k as f64),
                )
            })
            .collect();
        let lift = Lift::fit(&sites, &NodeSums::of(&sites));
        assert_eq!(lift.slope, Vec2::ZERO);
    }

    #[test]
    fn every_node_bounds_its_sites_and_children_partition_it() {
        let s = sites(300);
        let tree = SiteTree::new(&s);
        let mut seen: Vec<usize> = tree.slots.iter().map(|e| e.0).collect();
        seen.sort_unstable();
        assert_eq!(seen, (0..300).collect::<Vec<_>>());
        for node in &tree.nodes {
            for (_, site) in &tree.slots[node.start..node.end] {
                assert_eq!(node.distance_squared(site.position), 0.0);
                assert!(site.weight <= node.max_weight);
            }
            match node.children {
                Some((l, r)) => {
                    assert_eq!(tree.nodes[l].start, node.start);
                    assert_eq!(tree.nodes[l].end, tree.nodes[r].start);
                    assert_eq!(tree.nodes[r].end, node.end);
                }
                None => assert!(node.end - node.start <= LEAF_SIZE),
            }
        }
    }

    /// Sites evenly on the circle of radius 4 about (5, 5).
    fn circle(n: usize) -> Vec<Site> {
        (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * (k as f64 + 0.5) / n as f64;
                Site::new(Vec2::new(5.0 + 4.0 * a.cos(), 5.0 + 4.0 * a.sin()), 0.0)
            })
            .collect()
    }

    #[test]
    fn lifted_bounds_lie_below_every_power_distance() {
        // Random sites with weights, and sites on a circle queried near its
        // centre (where the sector bound is the tight one).
        for (s, near) in [(sites(400), false), (circle(2000), true)] {
            let tree = SiteTree::new(&s);
            for (m, node) in tree.nodes.iter().enumerate() {
                for k in 0..12 {
                    let t = (m * 12 + k) as f64;
                    let q = if near {
                        Vec2::new(5.0, 5.0)
                            + Vec2::new((t * 0.618).fract() - 0.5, (t * 0.414).fract() - 0.5) * 1e-6
                    } else {
                        Vec2::new(
                            (t * 0.618).fract() * 7.0 - 1.0,
                            (t * 0.414).fract() * 3.0 - 1.0,
                        )
                    };
                    let (bound, scale) = node.lifted_bound(q);
                    let least = tree.slots[node.start..node.end]
                        .iter()
                        .map(|(_, site)| site.power_distance(q))
                        .fold(f64::INFINITY, f64::min);
                    assert!(
                        bound - ROUND_OFF * (scale + least.abs()) <= least,
                        "node {m}, q {q:?}: bound {bound} above {least}"
                    );
                    if near {
                        // Exact for sites on a circle, but for the gaps
                        // between them (the nearest direction to -t is at
                        // most alpha / 2 from a site): |t| rho alpha^2 / 8.
                        let alpha = std::f64::consts::TAU / s.len() as f64;
                        let gaps =
                            2.0 * q.distance(Vec2::new(5.0, 5.0)) * 4.0 * alpha * alpha / 8.0;
                        assert!(
                            least - bound <= gaps + 1e-12,
                            "node {m}: {bound} vs {least}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn nearest_finds_the_k_nearest_sites() {
        let s = sites(500);
        let tree = SiteTree::new(&s);
        let mut out = Vec::new();
        for k in [1, 16, 40] {
            let q = Vec2::new(2.3, 0.4);
            tree.nearest(q, k, &mut out);
            let mut all: Vec<f64> = s.iter().map(|p| (p.position - q).norm_squared()).collect();
            all.sort_by(f64::total_cmp);
            let found: Vec<f64> = out.iter().map(|e| e.0).collect();
            assert_eq!(found, all[..k].to_vec());
            assert!(out
                .iter()
                .all(|&(d2, slot)| (tree.slots[slot].1.position - q).norm_squared() == d2));
        }
    }

    #[test]
    fn vertex_uncertainty_is_large_only_where_bisectors_meet_at_a_small_angle() {
        let q = super::super::ConvexPolygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap();
        let e = std::f64::consts::SQRT_2 * HALF_ULP * 9.0;
        // The wedge of a site on a circle: its tip, where the bisectors with
        // both neighbors meet, is uncertain by about 4 e / alpha^2.
        let n = 2000;
        let s = circle(n);
        let tree = SiteTree::new(&s);
        let mut clipper = CellClipper::new(&q);
        clipper.start(0, s[0]);
        clipper.clip(1, s[1]);
        clipper.clip(n - 1, s[n - 1]);
        let alpha = std::f64::consts::TAU / n as f64;
        let tip = (0..clipper.edges().len())
            .map(|k| vertex_uncertainty(&clipper, &tree, s[0], k))
            .fold(0.0, f64::max);
        let expected = 4.0 * e / (alpha * alpha);
        assert!(
            tip > 0.5 * expected && tip < 2.0 * expected,
            "{tip} vs {expected}"
        );
        // A vertex of a square lattice cell: a few units in the last place.
        let lattice = [(0, 5.0, 5.0), (1, 6.0, 5.0), (2, 5.0, 6.0)]
            .map(|(_, x, y)| Site::new(Vec2::new(x, y), 0.0));
        let tree = SiteTree::new(&lattice);
        clipper.start(0, lattice[0]);
        clipper.clip(1, lattice[1]);
        clipper.clip(2, lattice[2]);
        for k in 0..clipper.edges().len() {
            assert!(vertex_uncertainty(&clipper, &tree, lattice[0], k) < 100.0 * e);
        }
    }

    #[test]
    fn node_around_holds_the_slot_and_its_siblings_hold_the_rest() {
        let tree = SiteTree::new(&sites(500));
        for slot in [0, 7, 250, 499] {
            let mut siblings = vec![usize::MAX]; // forgotten
            let node = &tree.nodes[tree.node_around(slot, 16, &mut siblings)];
            assert!(node.start <= slot && slot < node.end);
            assert!(node.end - node.start >= 16);
            // The siblings and the node partition the slots: the search
            // from them meets every site once.
            let mut ranges: Vec<(usize, usize)> = siblings
                .iter()
                .map(|&n| (tree.nodes[n].start, tree.nodes[n].end))
                .chain([(node.start, node.end)])
                .collect();
            ranges.sort_unstable();
            assert_eq!(ranges[0].0, 0, "slot {slot}");
            assert!(ranges.windows(2).all(|w| w[0].1 == w[1].0), "slot {slot}");
            assert_eq!(ranges.last().unwrap().1, tree.len(), "slot {slot}");
            // Deepest last: every sibling's node is smaller than the one before.
            let sizes: Vec<usize> = siblings
                .iter()
                .map(|&n| tree.nodes[n].end - tree.nodes[n].start)
                .collect();
            assert!(
                sizes.windows(2).all(|w| w[0] > w[1]),
                "slot {slot}: {sizes:?}"
            );
        }
        let empty = SiteTree::new(&[]);
        assert_eq!(empty.len(), 0);
    }

    /// Layouts for the brute-force checks of the bounds, from one seeded
    /// generator: clustered, weighted, an exact circle, arcs with radial
    /// jitter from far below to far above the sector's gate, a flat arc of
    /// a large far-away circle, and weighted sites on a thick ring whose
    /// lifts are coplanar (a "power circle": `|p - C|^2 - w` constant).
    fn bound_layouts() -> Vec<(&'static str, Vec<Site>, Option<Vec2>)> {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let n = 1500;
        let centres: Vec<Vec2> = (0..6)
            .map(|_| Vec2::new(rng.gen::<f64>(), rng.gen::<f64>()))
            .collect();
        let blob = |rng: &mut rand_chacha::ChaCha8Rng, weighted: bool| {
            let c = centres[rng.gen_range(0..centres.len())];
            // A bell of width 0.02 (sum of uniforms).
            let mut bell = || (0..4).map(|_| rng.gen::<f64>() - 0.5).sum::<f64>() * 0.02;
            let p = c + Vec2::new(bell(), bell());
            let w = if weighted { 1e-4 * bell() / 0.02 } else { 0.0 };
            Site::new(p, w)
        };
        let clustered: Vec<Site> = (0..n).map(|_| blob(&mut rng, false)).collect();
        let clustered_weighted: Vec<Site> = (0..n).map(|_| blob(&mut rng, true)).collect();
        let weighted: Vec<Site> = (0..n)
            .map(|_| {
                let p = Vec2::new(rng.gen::<f64>(), rng.gen::<f64>());
                Site::new(p, rng.gen_range(-0.05..0.05))
            })
            .collect();
        let centre = Vec2::new(5.0, 5.0);
        let mut layouts = vec![
            ("clustered", clustered, None),
            ("clustered weighted", clustered_weighted, None),
            ("weighted", weighted, None),
            ("circle", circle(n), Some(centre)),
        ];
        for (name, jitter) in [
            ("arc, jitter 1e-12", 1e-12),
            ("arc, jitter 1e-7", 1e-7),
            ("arc, jitter 1e-4", 1e-4),
            ("arc, jitter 1e-2", 1e-2),
        ] {
            let arc = (0..n)
                .map(|k| {
                    let a = 0.3 + 1.7 * k as f64 / n as f64;
                    let rho = 4.0 * (1.0 + jitter * rng.gen_range(-1.0..1.0));
                    Site::new(centre + Vec2::new(a.cos(), a.sin()) * rho, 0.0)
                })
                .collect();
            layouts.push((name, arc, Some(centre)));
        }
        let far = Vec2::new(-300.0, 200.0);
        let flat = (0..n)
            .map(|k| {
                let a = -0.6 + 0.002 * k as f64 / n as f64;
                Site::new(far + Vec2::new(a.cos(), a.sin()) * 400.0, 0.0)
            })
            .collect();
        layouts.push(("flat arc", flat, Some(far)));
        let ring = (0..n)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / n as f64;
                let rho = 4.0 + rng.gen_range(0.0..0.5);
                let p = centre + Vec2::new(a.cos(), a.sin()) * rho;
                Site::new(p, (p - centre).norm_squared() - 16.0)
            })
            .collect();
        layouts.push(("power circle", ring, Some(centre)));
        layouts
    }

    #[test]
    fn both_bounds_lie_below_the_least_power_distance_with_or_without_a_sector() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let mut with_sector = 0;
        let mut without = 0;
        for (name, s, centre) in bound_layouts() {
            let tree = SiteTree::new(&s);
            let root = &tree.nodes[0];
            let (lo, hi) = (root.lo, root.hi);
            let size = (hi - lo).norm();
            for (m, node) in tree.nodes.iter().enumerate() {
                match node.lift.sector {
                    Some(_) => with_sector += 1,
                    None => without += 1,
                }
                let c = node.lift.origin + node.lift.slope * 0.5;
                let mut queries = Vec::new();
                for _ in 0..4 {
                    // Anywhere around the sites.
                    let (x, y) = (rng.gen_range(-0.5..1.5), rng.gen_range(-0.5..1.5));
                    queries.push(lo + Vec2::new((hi.x - lo.x) * x, (hi.y - lo.y) * y));
                }
                for k in [1, 3, 6, 9] {
                    // Near the node's centre c and the layout's centre,
                    // where the sector bound is the tighter one.
                    let a = rng.gen_range(0.0..std::f64::consts::TAU);
                    let step = Vec2::new(a.cos(), a.sin()) * (size * 10f64.powi(-k));
                    queries.push(c + step);
                    if let Some(centre) = centre {
                        queries.push(centre + step);
                    }
                }
                for q in queries {
                    let least = tree.slots[node.start..node.end]
                        .iter()
                        .map(|(_, site)| site.power_distance(q))
                        .fold(f64::INFINITY, f64::min);
                    for (which, (bound, scale)) in [
                        ("boxed", node.boxed_bound(q)),
                        ("lifted", node.lifted_bound(q)),
                    ] {
                        assert!(
                            bound - ROUND_OFF * (scale + least.abs()) <= least,
                            "{name}, node {m}, q {q:?}: {which} bound {bound} above {least}"
                        );
                    }
                }
            }
        }
        // Both kinds of nodes were checked.
        assert!(
            with_sector > 1000 && without > 1000,
            "{with_sector} {without}"
        );
    }

    #[test]
    fn nodes_keep_their_sector_exactly_where_their_ring_is_thin() {
        // The ring's thickness about the node's centre c, from the distances
        // themselves (not their squares), and the node's extent; near the gate
        // (within a factor 2) either decision is fine.
        let mut fitted = std::collections::HashMap::new();
        for (name, s, _) in bound_layouts() {
            let tree = SiteTree::new(&s);
            let mut count = (0, 0);
            for (m, node) in tree.nodes.iter().enumerate() {
                let lift = &node.lift;
                let c = lift.origin + lift.slope * 0.5;
                let sites = &tree.slots[node.start..node.end];
                let rho = sites.iter().map(|(_, p)| p.position.distance(c));
                let thickness = rho.clone().fold(0.0, f64::max) - rho.fold(f64::INFINITY, f64::min);
                // Half the diagonal of the sites' bounding box.
                let coordinate = |f: fn(Vec2) -> f64| {
                    let values = sites.iter().map(move |(_, p)| f(p.position));
                    values.clone().fold(f64::NEG_INFINITY, f64::max)
                        - values.fold(f64::INFINITY, f64::min)
                };
                let extent = 0.5 * coordinate(|p| p.x).hypot(coordinate(|p| p.y));
                let thin = thickness <= 0.5 * SECTOR_THICKNESS * extent;
                let thick = thickness >= 2.0 * SECTOR_THICKNESS * extent;
                assert!(
                    (lift.sector.is_some() || !thin) && (lift.sector.is_none() || !thick),
                    "{name}, node {m}: thickness {thickness}, extent {extent}, sector {:?}",
                    lift.sector
                );
                count.1 += 1;
                if lift.sector.is_some() {
                    count.0 += 1;
                }
            }
            fitted.insert(name, count);
        }
        // Every node of the circle and the nearly exact arcs keeps its
        // sector (the search on a circle needs it), few of the random
        // layouts' do (the build stays cheap).
        for name in [
            "circle",
            "arc, jitter 1e-12",
            "arc, jitter 1e-7",
            "flat arc",
        ] {
            let (with, all) = fitted[name];
            assert_eq!(with, all, "{name}");
        }
        for name in [
            "clustered",
            "clustered weighted",
            "weighted",
            "power circle",
        ] {
            let (with, all) = fitted[name];
            assert!(with * 5 < all, "{name}: {with} of {all}");
        }
    }
}
