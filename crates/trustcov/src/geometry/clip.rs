//! Clipping a convex polygon by a half-plane, keeping track of where each edge
//! came from.

use super::Vec2;

/// The closed half-plane `{ x : normal . x <= offset }`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfPlane {
    /// Outward normal (unit length for the tolerance to be a distance).
    pub normal: Vec2,
    /// Offset along the normal.
    pub offset: f64,
}

/// Where an edge of a clipped polygon comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EdgeLabel {
    /// Edge `k` of the environment Q (from vertex k to vertex k+1).
    Boundary(usize),
    /// The boundary shared with site `j`.
    Site(usize),
}

/// Clips the convex polygon `input` by the half-plane `half_plane` into `out`.
/// Entry `k` of a polygon is its vertex k with the label of the edge from
/// vertex k to vertex k+1; the edge that the clip creates gets `label`.
/// Vertices within `tolerance` of the clipping line count as on it and stay.
pub fn clip_convex(
    input: &[(Vec2, EdgeLabel)],
    half_plane: HalfPlane,
    label: EdgeLabel,
    tolerance: f64,
    out: &mut Vec<(Vec2, EdgeLabel)>,
) {
    let _ = (input, half_plane, label, tolerance, out);
    todo!()
}
