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
    out.clear();
    let n = input.len();
    if n == 0 {
        return;
    }
    let side = |v: Vec2| half_plane.normal.dot(v) - half_plane.offset;
    let classify = |s: f64| {
        if s > tolerance {
            Side::Out
        } else if s < -tolerance {
            Side::In
        } else {
            Side::On
        }
    };
    let first = input[0];
    let s_first = side(first.0);
    let mut a = first;
    let mut sa = s_first;
    for k in 0..n {
        let (b, sb) = if k + 1 < n {
            (input[k + 1], side(input[k + 1].0))
        } else {
            (first, s_first)
        };
        // The edge from a to b carries a's label.
        match (classify(sa), classify(sb)) {
            (Side::In, Side::Out) => {
                out.push(a);
                out.push((intersect(a.0, b.0, sa, sb), label));
            }
            (Side::In, _) => out.push(a),
            (Side::On, Side::Out) => out.push((a.0, label)),
            (Side::On, _) => out.push(a),
            (Side::Out, Side::In) => out.push((intersect(a.0, b.0, sa, sb), a.1)),
            (Side::Out, _) => {}
        }
        a = b;
        sa = sb;
    }
}

/// Where a vertex lies with respect to the clipping line.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    In,
    On,
    Out,
}

/// The point where segment a-b crosses the line, given the signed distances
/// `sa` and `sb` of its ends, which have strictly opposite signs.
#[inline]
fn intersect(a: Vec2, b: Vec2, sa: f64, sb: f64) -> Vec2 {
    a.lerp(b, sa / (sa - sb))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<(Vec2, EdgeLabel)> {
        [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .iter()
            .enumerate()
            .map(|(k, &(x, y))| (Vec2::new(x, y), EdgeLabel::Boundary(k)))
            .collect()
    }

    #[test]
    fn clipping_the_unit_square_at_half_keeps_the_left_half_with_a_new_edge() {
        let mut out = Vec::new();
        let hp = HalfPlane {
            normal: Vec2::new(1.0, 0.0),
            offset: 0.5,
        };
        clip_convex(&square(), hp, EdgeLabel::Site(7), 1e-12, &mut out);
        let expected = vec![
            (Vec2::new(0.0, 0.0), EdgeLabel::Boundary(0)),
            (Vec2::new(0.5, 0.0), EdgeLabel::Site(7)),
            (Vec2::new(0.5, 1.0), EdgeLabel::Boundary(2)),
            (Vec2::new(0.0, 1.0), EdgeLabel::Boundary(3)),
        ];
        assert_eq!(out, expected);
    }

    #[test]
    fn a_line_through_a_vertex_only_leaves_the_polygon_unchanged() {
        let mut out = Vec::new();
        // x + y <= 2 touches the square at (1, 1) only.
        let hp = HalfPlane {
            normal: Vec2::new(1.0, 1.0) / 2f64.sqrt(),
            offset: 2f64.sqrt(),
        };
        clip_convex(&square(), hp, EdgeLabel::Site(1), 1e-12, &mut out);
        assert_eq!(out, square());
    }

    #[test]
    fn a_line_missing_the_polygon_empties_it() {
        let mut out = Vec::new();
        let hp = HalfPlane {
            normal: Vec2::new(-1.0, 0.0),
            offset: -2.0,
        };
        clip_convex(&square(), hp, EdgeLabel::Site(1), 1e-12, &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn a_line_through_two_vertices_cuts_along_the_diagonal() {
        let mut out = Vec::new();
        // y <= x keeps the lower-right triangle.
        let hp = HalfPlane {
            normal: Vec2::new(-1.0, 1.0) / 2f64.sqrt(),
            offset: 0.0,
        };
        clip_convex(&square(), hp, EdgeLabel::Site(3), 1e-12, &mut out);
        let expected = vec![
            (Vec2::new(0.0, 0.0), EdgeLabel::Boundary(0)),
            (Vec2::new(1.0, 0.0), EdgeLabel::Boundary(1)),
            (Vec2::new(1.0, 1.0), EdgeLabel::Site(3)),
        ];
        assert_eq!(out, expected);
    }
}
