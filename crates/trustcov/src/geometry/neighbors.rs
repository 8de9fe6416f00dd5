//! The neighbor edges of a cell as [`CellRef::neighbors`](super::CellRef)
//! hands them out: a view that reads either whole [`NeighborEdge`]s (an
//! owned [`PowerCell`](super::PowerCell)) or the packed edges a
//! [`PowerDiagram`](super::PowerDiagram) stores, each a neighbor's index and
//! the index of the edge's first vertex, eight bytes instead of forty (the
//! edge runs from that vertex to the next one, counter-clockwise, so its
//! endpoints are the cell's vertices bit for bit).

use super::polygon::cyclic_next;
use super::{NeighborEdge, Vec2};

/// An edge stored in a [`PowerDiagram`](super::PowerDiagram): the neighbor
/// `site` and the index `vertex` of the edge's first vertex in its cell's
/// vertices (the second is the next one, cyclically).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PackedEdge {
    /// The neighbor's index j.
    pub(crate) site: u32,
    /// The index of the first endpoint among the cell's vertices.
    pub(crate) vertex: u32,
}

impl PackedEdge {
    /// The edge to neighbor `site` leaving the cell's vertex `vertex`.
    ///
    /// # Panics
    ///
    /// When `site` or `vertex` is 2^32 or more: a diagram holds fewer than
    /// 2^32 sites (that many would take 96 GiB as input alone).
    pub(crate) fn new(site: usize, vertex: usize) -> Self {
        let index = |k: usize| u32::try_from(k).expect("a diagram holds fewer than 2^32 sites");
        PackedEdge {
            site: index(site),
            vertex: index(vertex),
        }
    }

    /// The neighbor's index j.
    pub(crate) fn site(self) -> usize {
        self.site as usize
    }

    /// The whole edge, read from its cell's `vertices`.
    #[inline]
    fn unpack(self, vertices: &[Vec2]) -> NeighborEdge {
        let k = self.vertex as usize;
        NeighborEdge {
            site: self.site(),
            start: vertices[k],
            end: vertices[cyclic_next(k, vertices.len())],
        }
    }
}

/// Where the edges of a [`Neighbors`] view are stored.
#[derive(Clone, Copy, Debug)]
enum Store<'a> {
    /// Whole edges (an owned cell's).
    Whole(&'a [NeighborEdge]),
    /// Packed edges, and the vertices of their cell.
    Packed {
        edges: &'a [PackedEdge],
        vertices: &'a [Vec2],
    },
}

/// The shared boundaries of a cell with its neighbors, counter-clockwise:
/// a borrowed view that hands out each edge as a [`NeighborEdge`] (by value;
/// see the module's documentation for why the edges are not a slice).
/// Printed with `{:?}`, it is the list of those edges.
#[derive(Clone, Copy)]
pub struct Neighbors<'a> {
    store: Store<'a>,
}

impl<'a> Neighbors<'a> {
    /// A view of whole edges (how an owned
    /// [`PowerCell`](super::PowerCell) lends its own).
    pub fn from_edges(edges: &'a [NeighborEdge]) -> Self {
        Neighbors {
            store: Store::Whole(edges),
        }
    }

    /// A view of packed edges of the cell with these `vertices`.
    pub(crate) fn packed(edges: &'a [PackedEdge], vertices: &'a [Vec2]) -> Self {
        Neighbors {
            store: Store::Packed { edges, vertices },
        }
    }

    /// The number of edges.
    pub fn len(&self) -> usize {
        match self.store {
            Store::Whole(edges) => edges.len(),
            Store::Packed { edges, .. } => edges.len(),
        }
    }

    /// True when the cell has no neighbor.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Edge `k`, `None` past the last.
    pub fn get(&self, k: usize) -> Option<NeighborEdge> {
        (k < self.len()).then(|| self.edge(k))
    }

    /// The neighbor of edge `k`, `None` past the last (without reading the
    /// edge's endpoints).
    pub fn site(&self, k: usize) -> Option<usize> {
        (k < self.len()).then(|| self.site_of(k))
    }

    /// The edges in order.
    pub fn iter(&self) -> NeighborIter<'a> {
        NeighborIter {
            view: *self,
            front: 0,
            back: self.len(),
        }
    }

    /// The neighbors' indices in order (without reading the endpoints).
    pub fn sites(&self) -> impl ExactSizeIterator<Item = usize> + DoubleEndedIterator + 'a {
        let view = *self;
        (0..view.len()).map(move |k| view.site_of(k))
    }

    /// Asks the processor to bring the stored edges into cache (see
    /// [`prefetch_slice`](crate::prefetch::prefetch_slice)).
    pub(crate) fn prefetch(&self) {
        match self.store {
            Store::Whole(edges) => crate::prefetch::prefetch_slice(edges),
            Store::Packed { edges, .. } => crate::prefetch::prefetch_slice(edges),
        }
    }

    /// The edges as an owned vector.
    pub fn to_vec(&self) -> Vec<NeighborEdge> {
        self.iter().collect()
    }

    /// Edge `k`, which is below [`len`](Self::len).
    #[inline]
    fn edge(&self, k: usize) -> NeighborEdge {
        match self.store {
            Store::Whole(edges) => edges[k],
            Store::Packed { edges, vertices } => edges[k].unpack(vertices),
        }
    }

    /// The neighbor of edge `k`, which is below [`len`](Self::len).
    #[inline]
    fn site_of(&self, k: usize) -> usize {
        match self.store {
            Store::Whole(edges) => edges[k].site,
            Store::Packed { edges, .. } => edges[k].site(),
        }
    }
}

impl std::fmt::Debug for Neighbors<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl PartialEq for Neighbors<'_> {
    /// The same edges in the same order, however they are stored.
    fn eq(&self, other: &Self) -> bool {
        self.len() == other.len() && self.iter().eq(other.iter())
    }
}

impl PartialEq<[NeighborEdge]> for Neighbors<'_> {
    fn eq(&self, other: &[NeighborEdge]) -> bool {
        self.len() == other.len() && self.iter().eq(other.iter().copied())
    }
}

impl PartialEq<Vec<NeighborEdge>> for Neighbors<'_> {
    fn eq(&self, other: &Vec<NeighborEdge>) -> bool {
        *self == other[..]
    }
}

impl<'a> IntoIterator for Neighbors<'a> {
    type Item = NeighborEdge;
    type IntoIter = NeighborIter<'a>;

    fn into_iter(self) -> NeighborIter<'a> {
        self.iter()
    }
}

/// The edges of a [`Neighbors`] view, in order.
#[derive(Clone, Debug)]
pub struct NeighborIter<'a> {
    view: Neighbors<'a>,
    front: usize,
    back: usize,
}

impl Iterator for NeighborIter<'_> {
    type Item = NeighborEdge;

    #[inline]
    fn next(&mut self) -> Option<NeighborEdge> {
        (self.front < self.back).then(|| {
            self.front += 1;
            self.view.edge(self.front - 1)
        })
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.back - self.front;
        (left, Some(left))
    }
}

impl DoubleEndedIterator for NeighborIter<'_> {
    fn next_back(&mut self) -> Option<NeighborEdge> {
        (self.front < self.back).then(|| {
            self.back -= 1;
            self.view.edge(self.back)
        })
    }
}

impl ExactSizeIterator for NeighborIter<'_> {}

impl std::iter::FusedIterator for NeighborIter<'_> {}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<Vec2> {
        vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ]
    }

    #[test]
    fn packed_edges_read_consecutive_vertices_and_wrap_at_the_last() {
        let vertices = square();
        let packed = [PackedEdge::new(7, 1), PackedEdge::new(9, 3)];
        let view = Neighbors::packed(&packed, &vertices);
        // Written out by hand: edge 1 -> 2 to site 7, edge 3 -> 0 to site 9.
        let expected = [
            NeighborEdge {
                site: 7,
                start: Vec2::new(1.0, 0.0),
                end: Vec2::new(1.0, 1.0),
            },
            NeighborEdge {
                site: 9,
                start: Vec2::new(0.0, 1.0),
                end: Vec2::new(0.0, 0.0),
            },
        ];
        assert_eq!(view.len(), 2);
        assert_eq!(view.to_vec(), expected);
        assert_eq!(view, expected[..]);
        assert_eq!(view, Neighbors::from_edges(&expected));
        assert_eq!(view.get(1), Some(expected[1]));
        assert_eq!(view.get(2), None);
        assert_eq!(view.site(0), Some(7));
        assert_eq!(view.sites().collect::<Vec<_>>(), [7, 9]);
        assert_eq!(
            view.iter().rev().map(|e| e.site).collect::<Vec<_>>(),
            [9, 7]
        );
        assert_eq!(view.iter().len(), 2);
        assert_eq!(format!("{view:?}"), format!("{expected:?}"));
    }

    #[test]
    fn views_with_other_edges_differ() {
        let vertices = square();
        let packed = [PackedEdge::new(7, 1)];
        let other = [PackedEdge::new(7, 2)];
        assert_ne!(
            Neighbors::packed(&packed, &vertices),
            Neighbors::packed(&other, &vertices)
        );
        assert_ne!(
            Neighbors::packed(&packed, &vertices),
            Neighbors::from_edges(&[])
        );
        assert!(Neighbors::from_edges(&[]).is_empty());
    }
}
