//! How a [`PowerDiagram`] stores its cells: flat, the vertices and edges of
//! a run of cells in one pair of buffers (a block), instead of two heap
//! vectors per cell. A million cells are then about two thousand
//! allocations instead of two million, made and freed in a few calls.

use rayon::prelude::*;

use super::neighbors::{Neighbors, PackedEdge};
use super::polygon::cyclic_next;
use super::{CellRef, GeometryError, NeighborEdge, PowerCell, Vec2};

/// Where the vertices and edges of one cell are: its block, and its runs
/// in the block's two buffers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Span {
    block: u32,
    vertex_start: u32,
    vertex_count: u32,
    edge_start: u32,
    edge_count: u32,
}

/// The vertices and neighbor edges of a run of cells, back to back; each
/// edge packed, naming its first vertex by its index among its cell's
/// vertices ([`PackedEdge`]).
#[derive(Clone, Debug, Default)]
pub(crate) struct CellBlock {
    vertices: Vec<Vec2>,
    neighbors: Vec<PackedEdge>,
}

/// A buffer offset as a span stores it. A block holds the cells of at
/// most [`MAX_CELLS_PER_BLOCK`] sites, so its buffers stay far below
/// 2^32 entries (that many vertices would take 64 GiB).
fn offset(n: usize) -> u32 {
    u32::try_from(n).expect("a block of cells holds fewer than 2^32 vertices and edges")
}

/// The most cells computed into one block.
pub(crate) const MAX_CELLS_PER_BLOCK: usize = 128;

impl CellBlock {
    /// An empty block with room for `vertices` vertices and `edges` edges.
    pub(crate) fn with_capacity(vertices: usize, edges: usize) -> Self {
        CellBlock {
            vertices: Vec::with_capacity(vertices),
            neighbors: Vec::with_capacity(edges),
        }
    }

    /// The numbers of vertices and edges stored.
    pub(crate) fn sizes(&self) -> (usize, usize) {
        (self.vertices.len(), self.neighbors.len())
    }

    /// The cell of site `site` stored at `span`, which is in this block.
    pub(crate) fn cell(&self, site: usize, span: Span) -> CellRef<'_> {
        let v = span.vertex_start as usize;
        let e = span.edge_start as usize;
        let vertices = &self.vertices[v..v + span.vertex_count as usize];
        CellRef {
            site,
            vertices,
            neighbors: Neighbors::packed(
                &self.neighbors[e..e + span.edge_count as usize],
                vertices,
            ),
        }
    }

    /// Appends a cell whose vertices and edges `fill` appends to the two
    /// buffers it is given; returns its span in block `index`.
    pub(crate) fn push_with(
        &mut self,
        index: usize,
        fill: impl FnOnce(&mut Vec<Vec2>, &mut Vec<PackedEdge>),
    ) -> Span {
        let (v0, e0) = self.sizes();
        fill(&mut self.vertices, &mut self.neighbors);
        let (v1, e1) = self.sizes();
        Span {
            block: offset(index),
            vertex_start: offset(v0),
            vertex_count: offset(v1 - v0),
            edge_start: offset(e0),
            edge_count: offset(e1 - e0),
        }
    }
}

/// The cell of site `site` stored at `span` in `blocks`.
pub(crate) fn cell_at(blocks: &[CellBlock], site: usize, span: Span) -> CellRef<'_> {
    blocks[span.block as usize].cell(site, span)
}

/// The power diagram of a set of sites in an environment: one cell per
/// site, in input order ([`cell`](Self::cell)`(i)` belongs to site i).
#[derive(Clone, Default)]
pub struct PowerDiagram {
    blocks: Vec<CellBlock>,
    /// The cell of site i is at `spans[i]`.
    spans: Vec<Span>,
}

impl PowerDiagram {
    /// The diagram of cells stored in `blocks`, the cell of site i at
    /// `spans[i]`.
    pub(crate) fn from_parts(blocks: Vec<CellBlock>, spans: Vec<Span>) -> Self {
        PowerDiagram { blocks, spans }
    }

    /// A diagram of the given cells, the k-th being the cell of site k
    /// (their `site` fields are not read: the cells handed out carry their
    /// position in `cells` as their site).
    ///
    /// Every neighbor edge must run from a vertex of its cell to the next
    /// one, counter-clockwise, as the edges of every cell this crate
    /// computes do (the diagram stores an edge as the index of its first
    /// vertex); [`GeometryError::EdgeOffCell`] names the first that does
    /// not.
    pub fn from_cells(cells: impl IntoIterator<Item = PowerCell>) -> Result<Self, GeometryError> {
        let mut blocks: Vec<CellBlock> = Vec::new();
        let mut spans = Vec::new();
        for (k, cell) in cells.into_iter().enumerate() {
            let packed = pack_edges(&cell.vertices, &cell.neighbors)
                .map_err(|edge| GeometryError::EdgeOffCell { cell: k, edge })?;
            let b = k / MAX_CELLS_PER_BLOCK;
            if b == blocks.len() {
                blocks.push(CellBlock::default());
            }
            spans.push(blocks[b].push_with(b, |vertices, neighbors| {
                vertices.extend_from_slice(&cell.vertices);
                neighbors.extend(packed);
            }));
        }
        Ok(PowerDiagram { blocks, spans })
    }

    /// The number of cells (one per site).
    pub fn len(&self) -> usize {
        self.spans.len()
    }

    /// True for the diagram of no sites.
    pub fn is_empty(&self) -> bool {
        self.spans.is_empty()
    }

    /// The cell of site `i`.
    ///
    /// # Panics
    ///
    /// When `i` is not below [`len`](Self::len) (as indexing a slice
    /// does); [`get`](Self::get) returns `None` instead.
    pub fn cell(&self, i: usize) -> CellRef<'_> {
        cell_at(&self.blocks, i, self.spans[i])
    }

    /// The cell of site `i`, `None` past the last site.
    pub fn get(&self, i: usize) -> Option<CellRef<'_>> {
        self.spans
            .get(i)
            .map(|&span| cell_at(&self.blocks, i, span))
    }

    /// Every cell, in site order.
    pub fn cells(
        &self,
    ) -> impl ExactSizeIterator<Item = CellRef<'_>> + DoubleEndedIterator + Clone + '_ {
        self.spans
            .iter()
            .enumerate()
            .map(|(i, &span)| cell_at(&self.blocks, i, span))
    }

    /// Every cell, in site order, as a parallel iterator (rayon).
    pub fn par_cells(&self) -> impl IndexedParallelIterator<Item = CellRef<'_>> + '_ {
        self.spans
            .par_iter()
            .enumerate()
            .map(|(i, &span)| cell_at(&self.blocks, i, span))
    }

    /// Every cell as an owned [`PowerCell`], in site order.
    pub fn to_cells(&self) -> Vec<PowerCell> {
        self.cells().map(|c| c.to_cell()).collect()
    }

    /// The number of empty cells (sites that own no area).
    pub fn empty_cell_count(&self) -> usize {
        self.cells().filter(|c| c.is_empty()).count()
    }

    /// The sum of the cells' areas (the area of Q, up to round-off).
    pub fn total_area(&self) -> f64 {
        self.cells().map(|c| c.area()).sum()
    }

    /// The packed neighbor edges of site `i`'s cell, to be changed in
    /// place.
    fn neighbors_mut(&mut self, i: usize) -> &mut [PackedEdge] {
        let span = self.spans[i];
        let e = span.edge_start as usize;
        &mut self.blocks[span.block as usize].neighbors[e..e + span.edge_count as usize]
    }

    /// Gives every neighbor edge of site `i`'s cell the neighbor
    /// `relabel(j)` instead of its neighbor j; returns whether one changed.
    pub(crate) fn relabel_neighbors(&mut self, i: usize, relabel: impl Fn(usize) -> usize) -> bool {
        let mut changed = false;
        for edge in self.neighbors_mut(i) {
            let j = relabel(edge.site());
            changed |= j != edge.site();
            *edge = PackedEdge::new(j, edge.vertex as usize);
        }
        changed
    }

    /// Keeps only the neighbor edges of site `i`'s cell whose neighbor j
    /// has `keep(j)`, in their order.
    pub(crate) fn retain_neighbors(&mut self, i: usize, mut keep: impl FnMut(usize) -> bool) {
        let edges = self.neighbors_mut(i);
        let mut kept = 0;
        for k in 0..edges.len() {
            if keep(edges[k].site()) {
                edges[kept] = edges[k];
                kept += 1;
            }
        }
        self.spans[i].edge_count = offset(kept);
    }
}

/// `edges` packed against the cell's `vertices`: each as the index of the
/// vertex it starts at, which the next vertex must end (compared exactly);
/// the index of the first edge that is not such a pair is the error. Each
/// edge is looked for from where the one before it was found, so that
/// edges in counter-clockwise order (as computed cells give them) are
/// packed in one pass over the vertices, however many a cell has.
fn pack_edges(vertices: &[Vec2], edges: &[NeighborEdge]) -> Result<Vec<PackedEdge>, usize> {
    let m = vertices.len();
    let side = |k: usize| (vertices[k], vertices[cyclic_next(k, m)]);
    let mut from = 0;
    let mut packed = Vec::with_capacity(edges.len());
    for (index, e) in edges.iter().enumerate() {
        let k = (0..m)
            .map(|step| (from + step) % m)
            .find(|&k| side(k) == (e.start, e.end))
            .ok_or(index)?;
        packed.push(PackedEdge::new(e.site, k));
        from = k;
    }
    Ok(packed)
}

impl PartialEq for PowerDiagram {
    /// The same cells (however they are stored).
    fn eq(&self, other: &Self) -> bool {
        self.len() == other.len() && self.cells().eq(other.cells())
    }
}

impl std::fmt::Debug for PowerDiagram {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PowerDiagram")
            .field("cells", &self.cells().collect::<Vec<_>>())
            .finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cell with 3 + k % 4 vertices and k % 3 edges, each from vertex m
    /// to vertex m + 1 (to site k + m), as computed cells' edges run.
    fn cell(k: usize) -> PowerCell {
        let vertices: Vec<Vec2> = (0..3 + k % 4)
            .map(|m| Vec2::new(k as f64, m as f64))
            .collect();
        let neighbors = (0..k % 3)
            .map(|m| NeighborEdge {
                site: k + m,
                start: vertices[m],
                end: vertices[(m + 1) % vertices.len()],
            })
            .collect();
        PowerCell {
            site: 99,
            vertices,
            neighbors,
        }
    }

    #[test]
    fn cells_stored_flat_come_back_as_given_across_blocks() {
        let n = 2 * MAX_CELLS_PER_BLOCK + 7;
        let given: Vec<PowerCell> = (0..n).map(cell).collect();
        let diagram = PowerDiagram::from_cells(given.clone()).unwrap();
        assert_eq!(diagram.len(), n);
        assert_eq!(diagram.blocks.len(), 3);
        for (k, c) in diagram.cells().enumerate() {
            assert_eq!(c.site, k);
            assert_eq!(c.vertices, &given[k].vertices[..]);
            assert_eq!(c.neighbors, given[k].neighbors);
        }
        assert!(diagram.get(n).is_none());
        assert_eq!(diagram.get(5), Some(diagram.cell(5)));
    }

    #[test]
    fn retaining_edges_changes_that_cell_only() {
        let given: Vec<PowerCell> = (0..40).map(cell).collect();
        let mut diagram = PowerDiagram::from_cells(given.clone()).unwrap();
        // Cell 5 has edges to 5 and 6; keep the one to 6.
        diagram.retain_neighbors(5, |j| j == 6);
        for (k, c) in diagram.cells().enumerate() {
            let mut expected = given[k].neighbors.clone();
            if k == 5 {
                expected.retain(|e| e.site == 6);
                assert_eq!(expected.len(), 1);
            }
            assert_eq!(c.neighbors, expected, "cell {k}");
            assert_eq!(c.vertices, &given[k].vertices[..], "cell {k}");
        }
    }

    #[test]
    fn relabelling_edges_changes_their_sites_only() {
        let given: Vec<PowerCell> = (0..40).map(cell).collect();
        let mut diagram = PowerDiagram::from_cells(given.clone()).unwrap();
        // Cell 8 has edges to 8 and 9: 9 becomes 3, 8 stays.
        assert!(diagram.relabel_neighbors(8, |j| if j == 9 { 3 } else { j }));
        assert!(!diagram.relabel_neighbors(4, |j| j));
        let mut expected = given[8].neighbors.clone();
        expected[1].site = 3;
        assert_eq!(diagram.cell(8).neighbors, expected);
        assert_eq!(diagram.cell(4).neighbors, given[4].neighbors);
    }

    #[test]
    fn edges_are_packed_in_any_order_and_on_cells_of_many_vertices() {
        // A 100,000-gon with an edge on every side, given in order, and a
        // cell whose edges come in reverse order: both come back as given.
        let m = 100_000;
        let ring: Vec<Vec2> = (0..m)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / m as f64;
                Vec2::new(t.cos(), t.sin())
            })
            .collect();
        let edges: Vec<NeighborEdge> = (0..m)
            .map(|k| NeighborEdge {
                site: k + 1,
                start: ring[k],
                end: ring[(k + 1) % m],
            })
            .collect();
        let mut reversed = cell(8);
        reversed.neighbors.reverse();
        let given = vec![
            PowerCell {
                site: 0,
                vertices: ring,
                neighbors: edges,
            },
            reversed,
        ];
        let diagram = PowerDiagram::from_cells(given.clone()).unwrap();
        assert_eq!(diagram.cell(0).neighbors, given[0].neighbors);
        assert_eq!(diagram.cell(1).neighbors, given[1].neighbors);
    }

    #[test]
    fn an_edge_that_is_not_a_side_of_its_cell_is_named() {
        let mut given: Vec<PowerCell> = (0..10).map(cell).collect();
        // Cell 5's second edge (vertex 1 to 2) reversed: no side runs so.
        let edge = &mut given[5].neighbors[1];
        std::mem::swap(&mut edge.start, &mut edge.end);
        assert_eq!(
            PowerDiagram::from_cells(given),
            Err(GeometryError::EdgeOffCell { cell: 5, edge: 1 })
        );
    }
}
