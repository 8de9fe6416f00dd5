//! Plane geometry: vectors, convex polygons, half-plane clipping and the power
//! diagram (weighted Voronoi partition, eq. 1 of the paper).

mod cell_search;
mod cells;
mod certified;
mod clip;
mod diagram;
mod hilbert;
mod neighbors;
mod polygon;
mod power_cell;
mod site_grid;
mod site_tree;
mod vec2;

pub use cells::PowerDiagram;
pub use certified::{certified_power_cell, CertifiedCell};
pub use clip::{clip_convex, EdgeLabel, HalfPlane};
pub use diagram::{
    power_cell_values, power_cell_values_warm, power_diagram, power_diagram_warm,
    power_diagram_warm_with_cells, power_diagram_warm_with_stats, power_diagram_with_cells,
    power_diagram_with_stats, power_diagram_with_values, thin_environment, validate_sites,
    DiagramStats, SiteError,
};
pub use hilbert::{hilbert_index, hilbert_sort, HILBERT_ORDER};
pub use neighbors::{NeighborIter, Neighbors};
pub use polygon::{
    bounding_box, convex_contains, polygon_signed_area, project_into, ConvexPolygon,
};
pub use power_cell::{power_cell, CellRef, NeighborEdge, PowerCell, Site};
pub use vec2::Vec2;

/// Why a polygon or a set of sites was rejected.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// Fewer than three vertices.
    #[error("a polygon needs at least 3 vertices, got {0}")]
    TooFewVertices(usize),
    /// A vertex with a NaN or infinite coordinate.
    #[error("vertex {0} has a non-finite coordinate")]
    NonFiniteVertex(usize),
    /// Zero area (all vertices on one line or one point).
    #[error("the polygon is degenerate: it has (nearly) zero area")]
    Degenerate,
    /// Vertices given clockwise.
    #[error("the polygon's vertices are clockwise; give them counter-clockwise")]
    Clockwise,
    /// A right turn at a vertex.
    #[error("the polygon is not convex at vertex {0}")]
    NotConvex(usize),
    /// A vertex on the line through its neighbors (or repeated).
    #[error("vertex {0} is repeated or collinear with its neighbors; remove it")]
    CollinearVertex(usize),
    /// A polygon that winds around more than once.
    #[error("the polygon intersects itself")]
    SelfIntersecting,
    /// A neighbor edge that does not run from a vertex of its cell to the
    /// next ([`PowerDiagram::from_cells`]).
    #[error(
        "cell {cell}: neighbor edge {edge} does not run from a vertex of the cell to the next"
    )]
    EdgeOffCell {
        /// The cell's position in the list.
        cell: usize,
        /// The edge's position among the cell's neighbor edges.
        edge: usize,
    },
    /// A box whose upper corner is not above and right of its lower corner.
    #[error("the box [{x0}, {x1}] x [{y0}, {y1}] is empty: need x0 < x1 and y0 < y1")]
    EmptyBox {
        /// Lower x.
        x0: f64,
        /// Lower y.
        y0: f64,
        /// Upper x.
        x1: f64,
        /// Upper y.
        y1: f64,
    },
}
