//! One power cell (eq. 1), computed from its site and a set of candidate
//! neighbours: the function every robot can call with what it knows.

use super::{ConvexPolygon, Vec2};

/// A site of the power diagram: a robot's position and trust weight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Site {
    /// Position p_i.
    pub position: Vec2,
    /// Weight w_i.
    pub weight: f64,
}

impl Site {
    /// A site from its position and weight.
    pub fn new(position: Vec2, weight: f64) -> Self {
        Site { position, weight }
    }

    /// The power distance `|q - p|^2 - w` of a point to this site.
    pub fn power_distance(&self, q: Vec2) -> f64 {
        (q - self.position).norm_squared() - self.weight
    }
}

/// The boundary `b_ij` that cell i shares with neighbour j.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NeighborEdge {
    /// The neighbour's index j.
    pub site: usize,
    /// First endpoint (in the counter-clockwise order of cell i).
    pub start: Vec2,
    /// Second endpoint.
    pub end: Vec2,
}

impl NeighborEdge {
    /// Length `d_ij` of the shared boundary.
    pub fn length(&self) -> f64 {
        self.start.distance(self.end)
    }

    /// Midpoint of the shared boundary (the paper's `q_c` of eq. 14).
    pub fn midpoint(&self) -> Vec2 {
        self.start.lerp(self.end, 0.5)
    }
}

/// The power cell `W_i` of one site, clipped to the environment.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PowerCell {
    /// The site's index i.
    pub site: usize,
    /// Vertices counter-clockwise; empty when the cell is empty.
    pub vertices: Vec<Vec2>,
    /// The shared boundaries with neighbouring cells, counter-clockwise.
    pub neighbors: Vec<NeighborEdge>,
}

impl PowerCell {
    /// True when the cell has no area.
    pub fn is_empty(&self) -> bool {
        self.vertices.len() < 3
    }

    /// The cell's area.
    pub fn area(&self) -> f64 {
        super::polygon_signed_area(&self.vertices)
    }
}

/// Computes the power cell (eq. 1)
/// `W_i = { q in Q : |q - p_i|^2 - w_i <= |q - p_j|^2 - w_j for all candidates j }`
/// of site `index` from the candidate sites `(j, site_j)`, clipping Q by one
/// half-plane per candidate.
pub fn power_cell(
    index: usize,
    site: Site,
    candidates: &[(usize, Site)],
    environment: &ConvexPolygon,
) -> PowerCell {
    let _ = (index, site, candidates, environment);
    todo!()
}
