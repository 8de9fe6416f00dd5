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
    match input.len() {
        0 => {}
        1..=SMALL_POLYGON => clip_small(input, half_plane, label, tolerance, out),
        _ => clip_any_size(input, half_plane, label, tolerance, out),
    }
}

/// Up to how many vertices [`clip_convex`] measures every vertex first,
/// into an array on the stack ([`clip_small`]); a cell has about six.
const SMALL_POLYGON: usize = 16;

/// [`clip_convex`] of a polygon of 1 to [`SMALL_POLYGON`] vertices: each
/// vertex's signed distance computed in a first pass, then each edge
/// decided from the two at its ends. The same arithmetic as
/// [`clip_any_size`], so the same polygon to the last bit, in fewer
/// instructions (about 3% of a diagram's time).
fn clip_small(
    input: &[(Vec2, EdgeLabel)],
    half_plane: HalfPlane,
    label: EdgeLabel,
    tolerance: f64,
    out: &mut Vec<(Vec2, EdgeLabel)>,
) {
    let n = input.len();
    debug_assert!((1..=SMALL_POLYGON).contains(&n));
    let mut sides = [0.0; SMALL_POLYGON + 1];
    for (side, (v, _)) in sides.iter_mut().zip(input) {
        *side = half_plane.side(*v);
    }
    sides[n] = sides[0];
    let next = |k: usize| input[if k + 1 < n { k + 1 } else { 0 }].0;
    for (k, &a) in input.iter().enumerate() {
        let (sa, sb) = (sides[k], sides[k + 1]);
        // The edge from a to the next vertex carries a's label.
        match (Side::of(sa, tolerance), Side::of(sb, tolerance)) {
            (Side::In, Side::Out) => {
                out.push(a);
                out.push((intersect(a.0, next(k), sa, sb), label));
            }
            (Side::In, _) => out.push(a),
            (Side::On, Side::Out) => out.push((a.0, label)),
            (Side::On, _) => out.push(a),
            (Side::Out, Side::In) => out.push((intersect(a.0, next(k), sa, sb), a.1)),
            (Side::Out, _) => {}
        }
    }
}

/// [`clip_convex`] of a polygon of any number of vertices, walking it once.
/// Its decision per edge is [`clip_small`]'s, written out again: the two
/// as calls of one `#[inline(always)]` function made the diagram 2%
/// slower (1e5 sites, one thread, paired), the compiler laying out the
/// hot loop less well; one walk over a slice of sides, measured on the
/// stack or on the heap, took 3.7% more instructions than the two.
fn clip_any_size(
    input: &[(Vec2, EdgeLabel)],
    half_plane: HalfPlane,
    label: EdgeLabel,
    tolerance: f64,
    out: &mut Vec<(Vec2, EdgeLabel)>,
) {
    let n = input.len();
    let first = input[0];
    let s_first = half_plane.side(first.0);
    let mut a = first;
    let mut sa = s_first;
    for k in 0..n {
        let (b, sb) = if k + 1 < n {
            (input[k + 1], half_plane.side(input[k + 1].0))
        } else {
            (first, s_first)
        };
        // The edge from a to b carries a's label.
        match (Side::of(sa, tolerance), Side::of(sb, tolerance)) {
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

impl HalfPlane {
    /// The signed distance `normal . v - offset` of `v` (scaled by the
    /// normal's length): positive beyond the line.
    #[inline]
    fn side(&self, v: Vec2) -> f64 {
        self.normal.dot(v) - self.offset
    }
}

/// Where a vertex lies with respect to the clipping line.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    In,
    On,
    Out,
}

impl Side {
    /// Where a vertex at signed distance `s` lies: within `tolerance` of
    /// the line counts as on it.
    #[inline]
    fn of(s: f64, tolerance: f64) -> Side {
        if s > tolerance {
            Side::Out
        } else if s < -tolerance {
            Side::In
        } else {
            Side::On
        }
    }
}

/// The point where segment a-b crosses the line, given the signed distances
/// `sa` and `sb` of its ends, which have strictly opposite signs.
#[inline]
pub(crate) fn intersect(a: Vec2, b: Vec2, sa: f64, sb: f64) -> Vec2 {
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

    /// A regular polygon of `n` vertices on the circle of `radius`, the
    /// first at angle `phase`.
    fn regular(n: usize, radius: f64, phase: f64) -> Vec<(Vec2, EdgeLabel)> {
        (0..n)
            .map(|k| {
                let t = phase + std::f64::consts::TAU * k as f64 / n as f64;
                (
                    Vec2::new(radius * t.cos(), radius * t.sin()),
                    EdgeLabel::Boundary(k),
                )
            })
            .collect()
    }

    #[test]
    fn the_small_and_the_any_size_clips_give_the_same_polygon_bit_for_bit() {
        // Two ways of the same walk: polygons of 1 to 16 vertices, lines in
        // 12 directions at offsets that miss, cut, or pass exactly through
        // a vertex (which is then on the line), and the tolerance of a cell.
        let mut cases = 0;
        for n in 1..=SMALL_POLYGON {
            let polygon = regular(n, 1.0 + 0.1 * n as f64, 0.3 * n as f64);
            for direction in 0..12 {
                let t = 0.5 * direction as f64;
                let normal = Vec2::new(t.cos(), t.sin()) * (0.5 + direction as f64);
                let mut offsets: Vec<f64> = (-6..=6).map(|k| 0.3 * k as f64).collect();
                offsets.extend(polygon.iter().map(|(v, _)| normal.dot(*v)));
                for offset in offsets {
                    let half_plane = HalfPlane { normal, offset };
                    let (mut small, mut any) = (Vec::new(), Vec::new());
                    clip_small(&polygon, half_plane, EdgeLabel::Site(99), 1e-12, &mut small);
                    clip_any_size(&polygon, half_plane, EdgeLabel::Site(99), 1e-12, &mut any);
                    assert_eq!(
                        small, any,
                        "{n} vertices, normal {normal:?}, offset {offset}"
                    );
                    cases += 1;
                }
            }
        }
        assert!(cases > 2000);
    }

    #[test]
    fn a_polygon_of_many_vertices_keeps_those_inside_and_gains_two_on_the_line() {
        // A regular 24-gon on the unit circle (vertex k at 15k degrees) and
        // x <= 0.55: vertices 4 to 20 (cos 60 degrees = 0.5) stay, 0-3 and
        // 21-23 (cos 45 degrees = 0.71) go, and the line crosses edges 3
        // and 20.
        let polygon = regular(24, 1.0, 0.0);
        assert!(polygon.len() > SMALL_POLYGON);
        let mut out = Vec::new();
        let half_plane = HalfPlane {
            normal: Vec2::new(1.0, 0.0),
            offset: 0.55,
        };
        clip_convex(&polygon, half_plane, EdgeLabel::Site(7), 1e-12, &mut out);
        assert_eq!(out.len(), 17 + 2);
        // The crossing of edge 3 carries edge 3's label, and starts the
        // kept run 4..=20; the crossing of edge 20 starts the new edge.
        assert_eq!(out[0].1, EdgeLabel::Boundary(3));
        assert_eq!(&out[1..18], &polygon[4..21]);
        assert_eq!(out[18].1, EdgeLabel::Site(7));
        for (crossing, edge) in [(out[0].0, 3), (out[18].0, 20)] {
            assert!((crossing.x - 0.55).abs() < 1e-15, "{crossing:?}");
            let (a, b) = (polygon[edge].0, polygon[edge + 1].0);
            assert!((b - a).cross(crossing - a).abs() < 1e-15, "on edge {edge}");
        }
        // Vertex 20 keeps its label: the edge from it to the crossing is
        // what is left of edge 20.
        assert_eq!(out[17], polygon[20]);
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
