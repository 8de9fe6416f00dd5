//! A k-d tree over the sites with, in every node, the bounding box of its
//! sites and their largest weight: the index of the power diagram's candidate
//! search. A node whose box and weight bound show that none of its sites can
//! cut a cell is skipped whole, so the search adapts both to clustered sites
//! and to weights that vary from place to place.

use super::diagram::{try_clip, CellSearch, Scratch};
use super::power_cell::CellClipper;
use super::{bounding_box, PowerCell, Site, Vec2};

/// The most sites a leaf holds.
const LEAF_SIZE: usize = 8;

/// One node: the sites in slots `start..end`, their bounding box and their
/// largest weight; `children` are node indices (none for a leaf).
#[derive(Clone, Debug)]
pub(crate) struct Node {
    pub(crate) lo: Vec2,
    pub(crate) hi: Vec2,
    pub(crate) max_weight: f64,
    pub(crate) start: usize,
    pub(crate) end: usize,
    pub(crate) children: Option<(usize, usize)>,
}

impl Node {
    /// The squared distance from `q` to the node's box (0 inside).
    #[inline]
    pub(crate) fn distance_squared(&self, q: Vec2) -> f64 {
        let dx = (self.lo.x - q.x).max(q.x - self.hi.x).max(0.0);
        let dy = (self.lo.y - q.y).max(q.y - self.hi.y).max(0.0);
        dx * dx + dy * dy
    }
}

/// A k-d tree of sites, split at the median of the longer side of each box.
/// The sites are stored in tree order (`slots`), so a node's sites are
/// contiguous; node 0 is the root.
#[derive(Clone, Debug)]
pub struct SiteTree {
    pub(crate) nodes: Vec<Node>,
    pub(crate) slots: Vec<(usize, Site)>,
}

impl SiteTree {
    /// Builds the tree in O(n log n).
    pub fn new(sites: &[Site]) -> Self {
        let mut tree = SiteTree {
            nodes: Vec::with_capacity(2 * sites.len() / LEAF_SIZE + 1),
            slots: sites.iter().copied().enumerate().collect(),
        };
        if !sites.is_empty() {
            tree.build(0, sites.len());
        }
        tree
    }

    /// The number of sites.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// True when the tree holds no site.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// Builds the node of slots `start..end`; returns its index.
    fn build(&mut self, start: usize, end: usize) -> usize {
        let positions: Vec<Vec2> = self.slots[start..end]
            .iter()
            .map(|s| s.1.position)
            .collect();
        let (lo, hi) = bounding_box(&positions);
        let max_weight = self.slots[start..end]
            .iter()
            .map(|s| s.1.weight)
            .fold(f64::NEG_INFINITY, f64::max);
        let index = self.nodes.len();
        self.nodes.push(Node {
            lo,
            hi,
            max_weight,
            start,
            end,
            children: None,
        });
        if end - start > LEAF_SIZE {
            let mid = start + (end - start) / 2;
            let by_x = hi.x - lo.x >= hi.y - lo.y;
            let key = |s: &(usize, Site)| if by_x { s.1.position.x } else { s.1.position.y };
            // Ties broken by site index, so the tree depends on nothing else.
            self.slots[start..end].select_nth_unstable_by(mid - start, |a, b| {
                key(a).total_cmp(&key(b)).then(a.0.cmp(&b.0))
            });
            let left = self.build(start, mid);
            let right = self.build(mid, end);
            self.nodes[index].children = Some((left, right));
        }
        index
    }

    /// The smallest node holding `slot` that has at least `size` sites (or
    /// the root when the tree is smaller).
    pub(crate) fn node_around(&self, slot: usize, size: usize) -> usize {
        let mut at = 0;
        while let Some((left, right)) = self.nodes[at].children {
            let next = if slot < self.nodes[left].end {
                left
            } else {
                right
            };
            if self.nodes[next].end - self.nodes[next].start < size {
                break;
            }
            at = next;
        }
        at
    }
}

/// The number of sites around a cell's own site that are clipped first,
/// nearest first, before the tree is searched.
const FIRST_CANDIDATES: usize = 16;

/// The candidate search of [`power_diagram`](super::power_diagram) on a
/// [`SiteTree`].
pub(crate) struct TreeSearch {
    tree: SiteTree,
}

impl TreeSearch {
    /// The search over the sites of `tree`.
    pub(crate) fn new(tree: SiteTree) -> Self {
        TreeSearch { tree }
    }

    /// The cell of the site in `slot`: first clipped by the sites of the
    /// smallest tree node around it with at least [`FIRST_CANDIDATES`] sites,
    /// nearest first, then by every other site of every tree node that the
    /// stopping rule of [`power_diagram`] cannot rule out.
    fn search(
        &self,
        slot: usize,
        clipper: &mut CellClipper<'_>,
        candidates: &mut Vec<(f64, usize)>,
        stack: &mut Vec<usize>,
    ) -> PowerCell {
        let tree = &self.tree;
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

    /// Clips by the site in `slot` (at squared distance `d2`); false once
    /// the cell is empty.
    #[inline]
    fn try_clip(&self, clipper: &mut CellClipper<'_>, d2: f64, slot: usize) -> bool {
        let (j, other) = self.tree.slots[slot];
        try_clip(clipper, d2, j, other)
    }

    /// The stopping rule for a whole tree node: a site j cuts the cell only
    /// if some vertex v has `|v - p_j|^2 - w_j < |v - p_i|^2 - w_i`. Every
    /// site of the node lies in its box, at least `dist(v, box)` from v, with
    /// `w_j` at most the node's largest weight; if no vertex passes the test
    /// with those bounds, no site of the node can cut.
    fn may_cut(&self, clipper: &CellClipper<'_>, site: Site, node: usize) -> bool {
        let node = &self.tree.nodes[node];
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
        if node.distance_squared(site.position) > reach * reach {
            return false;
        }
        clipper.vertices().any(|v| {
            let reach = v.norm_squared() + slack;
            node.distance_squared(site.position + v) < reach + 1e-9 * reach.abs() + tol * tol
        })
    }
}

impl CellSearch for TreeSearch {
    fn len(&self) -> usize {
        self.tree.len()
    }

    fn cell(&self, slot: usize, scratch: &mut Scratch<'_>) -> PowerCell {
        let (clipper, candidates, stack) = scratch;
        self.search(slot, clipper, candidates, stack)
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

    #[test]
    fn node_around_holds_the_slot() {
        let tree = SiteTree::new(&sites(500));
        for slot in [0, 7, 250, 499] {
            let node = &tree.nodes[tree.node_around(slot, 16)];
            assert!(node.start <= slot && slot < node.end);
            assert!(node.end - node.start >= 16);
        }
        let empty = SiteTree::new(&[]);
        assert!(empty.is_empty());
    }
}
