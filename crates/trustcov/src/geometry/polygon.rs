//! Convex polygons: the environment Q and the cells cut from it.

use super::{GeometryError, Vec2};

/// A strictly convex polygon with its vertices in counter-clockwise order.
///
/// This is the type of the environment Q. Construction validates the input, so
/// every `ConvexPolygon` has at least three finite vertices, positive area and
/// a strictly left turn at every vertex.
///
/// ```
/// use trustcov::ConvexPolygon;
/// let q = ConvexPolygon::rectangle(0.0, 0.0, 10.0, 5.0).unwrap();
/// assert_eq!(q.area(), 50.0);
/// assert!(q.contains([3.0, 4.0].into()));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ConvexPolygon {
    vertices: Vec<Vec2>,
}

impl ConvexPolygon {
    /// Validates `vertices` (counter-clockwise, strictly convex, finite) and
    /// builds the polygon.
    pub fn new(vertices: Vec<Vec2>) -> Result<Self, GeometryError> {
        let n = vertices.len();
        if n < 3 {
            return Err(GeometryError::TooFewVertices(n));
        }
        if let Some(k) = vertices.iter().position(|v| !v.is_finite()) {
            return Err(GeometryError::NonFiniteVertex(k));
        }
        let signed_area = polygon_signed_area(&vertices);
        let (lo, hi) = bounding_box(&vertices);
        let scale = (hi - lo).norm();
        if scale == 0.0 || signed_area.abs() <= 1e-14 * scale * scale {
            return Err(GeometryError::Degenerate);
        }
        if signed_area < 0.0 {
            return Err(GeometryError::Clockwise);
        }
        for k in 0..n {
            let prev = vertices[(k + n - 1) % n];
            let here = vertices[k];
            let next = vertices[(k + 1) % n];
            let turn = (here - prev).cross(next - here);
            if turn < 0.0 {
                return Err(GeometryError::NotConvex(k));
            }
            if turn <= 1e-14 * scale * scale {
                return Err(GeometryError::CollinearVertex(k));
            }
        }
        // A star-shaped, self-intersecting polygon can turn left at every vertex
        // while winding twice; its turning angles then add up to more than 2 pi.
        let total_turn: f64 = (0..n)
            .map(|k| {
                let a = vertices[(k + 1) % n] - vertices[k];
                let b = vertices[(k + 2) % n] - vertices[(k + 1) % n];
                a.cross(b).atan2(a.dot(b))
            })
            .sum();
        if total_turn > 2.0 * std::f64::consts::PI + 1e-6 {
            return Err(GeometryError::SelfIntersecting);
        }
        Ok(ConvexPolygon { vertices })
    }

    /// The axis-aligned box `[x0, x1] x [y0, y1]`.
    pub fn rectangle(x0: f64, y0: f64, x1: f64, y1: f64) -> Result<Self, GeometryError> {
        if !(x0.is_finite() && y0.is_finite() && x1.is_finite() && y1.is_finite()) {
            return Err(GeometryError::NonFiniteVertex(0));
        }
        if x1 <= x0 || y1 <= y0 {
            return Err(GeometryError::EmptyBox { x0, y0, x1, y1 });
        }
        ConvexPolygon::new(vec![
            Vec2::new(x0, y0),
            Vec2::new(x1, y0),
            Vec2::new(x1, y1),
            Vec2::new(x0, y1),
        ])
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[Vec2] {
        &self.vertices
    }

    /// The area.
    pub fn area(&self) -> f64 {
        polygon_signed_area(&self.vertices)
    }

    /// Lower-left and upper-right corners of the bounding box.
    pub fn bounding_box(&self) -> (Vec2, Vec2) {
        bounding_box(&self.vertices)
    }

    /// The length of the bounding box's diagonal: the length scale used for
    /// tolerances.
    pub fn diameter(&self) -> f64 {
        let (lo, hi) = self.bounding_box();
        (hi - lo).norm()
    }

    /// The width: the least distance between two parallel lines that hold
    /// the polygon between them (for a convex polygon, the least over its
    /// edges of the distance from the edge's line to the farthest vertex),
    /// by rotating calipers in O(n).
    pub fn width(&self) -> f64 {
        let v = &self.vertices;
        let n = v.len();
        let height = |k: usize, j: usize| {
            let (a, b) = (v[k], v[(k + 1) % n]);
            (b - a).cross(v[j] - a) / (b - a).norm()
        };
        let mut far = 1;
        let mut least = f64::INFINITY;
        for k in 0..n {
            // The farthest vertex from edge k moves forwards with k.
            let mut steps = 0;
            while steps < n && height(k, (far + 1) % n) >= height(k, far) {
                far = (far + 1) % n;
                steps += 1;
            }
            least = least.min(height(k, far));
        }
        least
    }

    /// True when `p` lies in the closed polygon, up to a tolerance of
    /// `1e-12` times the diameter.
    pub fn contains(&self, p: Vec2) -> bool {
        convex_contains(&self.vertices, p, 1e-12 * self.diameter())
    }
}

/// True when `p` lies in the closed convex polygon with counter-clockwise
/// `vertices`, or within distance `tol` outside one of its edges (`tol = 0`
/// is the exact test).
pub fn convex_contains(vertices: &[Vec2], p: Vec2, tol: f64) -> bool {
    let n = vertices.len();
    (0..n).all(|k| {
        let a = vertices[k];
        let b = vertices[(k + 1) % n];
        let edge = b - a;
        edge.cross(p - a) >= -tol * edge.norm()
    })
}

/// Signed area of a polygon (positive when counter-clockwise), by the shoelace
/// formula, computed about the first vertex to limit cancellation.
pub fn polygon_signed_area(vertices: &[Vec2]) -> f64 {
    let Some(&origin) = vertices.first() else {
        return 0.0;
    };
    let mut twice = 0.0;
    for k in 1..vertices.len().saturating_sub(1) {
        twice += (vertices[k] - origin).cross(vertices[k + 1] - origin);
    }
    0.5 * twice
}

/// The index after `k` around a polygon of `len` vertices (`k < len`):
/// `(k + 1) % len`, without the integer division (tens of cycles each, on
/// the path of every cell).
#[inline]
pub(crate) fn cyclic_next(k: usize, len: usize) -> usize {
    if k + 1 < len {
        k + 1
    } else {
        0
    }
}

/// The index before `k` around a polygon of `len` vertices (`k < len`):
/// `(k + len - 1) % len`, without the integer division.
#[inline]
pub(crate) fn cyclic_previous(k: usize, len: usize) -> usize {
    if k == 0 {
        len - 1
    } else {
        k - 1
    }
}

/// Lower-left and upper-right corners of the bounding box of `points`
/// (infinite corners for no points).
pub fn bounding_box(points: &[Vec2]) -> (Vec2, Vec2) {
    let mut lo = Vec2::new(f64::INFINITY, f64::INFINITY);
    let mut hi = Vec2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
    // Comparisons, not `f64::min` and `f64::max`: the same corners (a NaN
    // coordinate is passed over either way) in fewer instructions (the tree
    // search calls this for every cell it completes).
    for v in points {
        if v.x < lo.x {
            lo.x = v.x;
        }
        if v.y < lo.y {
            lo.y = v.y;
        }
        if v.x > hi.x {
            hi.x = v.x;
        }
        if v.y > hi.y {
            hi.y = v.y;
        }
    }
    (lo, hi)
}

/// The point of the closed convex polygon `env` nearest to `p` (`p` itself
/// when it is inside).
pub fn project_into(env: &ConvexPolygon, p: Vec2) -> Vec2 {
    if env.contains(p) {
        return p;
    }
    let v = env.vertices();
    let n = v.len();
    let mut best = v[0];
    let mut best_d = f64::INFINITY;
    for k in 0..n {
        let a = v[k];
        let b = v[(k + 1) % n];
        let e = b - a;
        let t = ((p - a).dot(e) / e.norm_squared()).clamp(0.0, 1.0);
        let q = a + e * t;
        let d = (q - p).norm_squared();
        if d < best_d {
            best_d = d;
            best = q;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::{cyclic_next, cyclic_previous};

    #[test]
    fn cyclic_neighbors_are_the_modular_ones() {
        for len in 1..40 {
            for k in 0..len {
                assert_eq!(cyclic_next(k, len), (k + 1) % len, "next of {k} in {len}");
                assert_eq!(
                    cyclic_previous(k, len),
                    (k + len - 1) % len,
                    "previous of {k} in {len}"
                );
            }
        }
    }
}
