//! One power cell (eq. 1), computed from its site and a set of candidate
//! neighbors: the function every robot can call with what it knows.

use super::clip::{clip_convex, EdgeLabel, HalfPlane};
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

/// The boundary `b_ij` that cell i shares with neighbor j.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NeighborEdge {
    /// The neighbor's index j.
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
    /// The shared boundaries with neighboring cells, counter-clockwise.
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
/// half-plane per candidate (an entry with `j == index` is skipped).
///
/// This is the function a robot calls with what it knows of its neighbors;
/// [`power_diagram`](super::power_diagram) calls it for every site with
/// candidates from a spatial index. The cell is exact up to floating-point
/// round-off: vertices closer than `1e-12` times the diameter of Q to a
/// bisector count as lying on it, so four cells meeting at one point give no
/// zero-length edges.
///
/// Coincident sites (exactly equal positions): the one with the larger weight
/// owns the common cell; with equal weights too, the lower index owns it and
/// the other's cell is empty.
///
/// ```
/// use trustcov::geometry::{power_cell, Site};
/// use trustcov::{ConvexPolygon, Vec2};
/// let q = ConvexPolygon::rectangle(0.0, 0.0, 2.0, 1.0).unwrap();
/// let left = Site::new(Vec2::new(0.5, 0.5), 0.0);
/// let right = Site::new(Vec2::new(1.5, 0.5), 0.0);
/// let cell = power_cell(0, left, &[(1, right)], &q);
/// assert!((cell.area() - 1.0).abs() < 1e-12);
/// assert_eq!(cell.neighbors.len(), 1);
/// assert!((cell.neighbors[0].length() - 1.0).abs() < 1e-12);
/// ```
pub fn power_cell(
    index: usize,
    site: Site,
    candidates: &[(usize, Site)],
    environment: &ConvexPolygon,
) -> PowerCell {
    let mut clipper = CellClipper::new(environment);
    clipper.start(index, site);
    for &(j, other) in candidates {
        if !clipper.clip(j, other) {
            break;
        }
    }
    clipper.finish()
}

/// Clips Q into one power cell, half-plane by half-plane, in coordinates
/// centred on the site (which keeps the arithmetic well conditioned far from
/// the origin). The buffers are reused from cell to cell.
#[derive(Debug)]
pub(crate) struct CellClipper<'a> {
    environment: &'a ConvexPolygon,
    tolerance: f64,
    index: usize,
    site: Site,
    polygon: Vec<(Vec2, EdgeLabel)>,
    scratch: Vec<(Vec2, EdgeLabel)>,
    radius: f64,
    /// `(2 radius + tolerance)^2`: a site farther than this (with a weight
    /// at most the cell's own) cannot cut, see
    /// [`out_of_reach`](Self::out_of_reach).
    reach_squared: f64,
    /// Whether [`finish`](Self::finish) builds the neighbor edges (off when
    /// only the vertices are wanted).
    neighbor_edges: bool,
}

impl<'a> CellClipper<'a> {
    /// A clipper for cells of `environment`.
    pub(crate) fn new(environment: &'a ConvexPolygon) -> Self {
        CellClipper {
            environment,
            tolerance: 1e-12 * environment.diameter(),
            index: 0,
            site: Site::new(Vec2::ZERO, 0.0),
            polygon: Vec::with_capacity(16),
            scratch: Vec::with_capacity(16),
            radius: 0.0,
            reach_squared: 0.0,
            neighbor_edges: true,
        }
    }

    /// Whether finished cells carry their neighbor edges (the default) or
    /// only their vertices, which are the same either way.
    pub(crate) fn set_neighbor_edges(&mut self, on: bool) {
        self.neighbor_edges = on;
    }

    /// Starts the cell of site `index`: the whole of Q.
    pub(crate) fn start(&mut self, index: usize, site: Site) {
        self.index = index;
        self.site = site;
        self.polygon.clear();
        self.polygon.extend(
            self.environment
                .vertices()
                .iter()
                .enumerate()
                .map(|(k, &v)| (v - site.position, EdgeLabel::Boundary(k))),
        );
        self.update_radius();
    }

    fn update_radius(&mut self) {
        self.radius = self
            .polygon
            .iter()
            .map(|(v, _)| v.norm_squared())
            .fold(0.0, f64::max)
            .sqrt();
        let reach = 2.0 * self.radius + self.tolerance;
        self.reach_squared = reach * reach;
    }

    /// True when the cell is empty.
    pub(crate) fn is_empty(&self) -> bool {
        self.polygon.len() < 3
    }

    /// The vertices of the current cell, relative to the site.
    pub(crate) fn vertices(&self) -> impl Iterator<Item = Vec2> + '_ {
        self.polygon.iter().map(|&(v, _)| v)
    }

    /// The vertices of the current cell, relative to the site, each with
    /// the label of the edge leaving it.
    pub(crate) fn edges(&self) -> &[(Vec2, EdgeLabel)] {
        &self.polygon
    }

    /// The environment Q the cells are clipped to.
    pub(crate) fn environment(&self) -> &ConvexPolygon {
        self.environment
    }

    /// The clipping tolerance (a distance).
    pub(crate) fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The largest distance R from the site to a vertex of the current cell.
    pub(crate) fn radius(&self) -> f64 {
        self.radius
    }

    /// False when a site at `distance` with weight `weight` provably cannot
    /// cut the current cell: it cuts only if `2 distance R > distance^2 +
    /// w_i - w_j` (the bisector's offset exceeds the cell's reach).
    #[inline]
    pub(crate) fn may_cut(&self, distance: f64, weight: f64) -> bool {
        2.0 * distance * self.radius + self.tolerance * distance
            >= distance * distance + self.site.weight - weight
    }

    /// A test that needs no square root and rejects only sites that
    /// [`may_cut`](Self::may_cut) rejects too: true when a site at squared
    /// distance `distance_squared` with weight `weight` lies beyond the
    /// cell's reach, `d^2 > (2R + tol)^2 + 2 max(0, w_j - w_i)` with a
    /// relative margin of `1e-9`. Then, with `c = 2R + tol`, `d > c` and
    /// `d (d - c) >= (d^2 - c^2) / 2 > max(0, w_j - w_i)`, so the bisector
    /// misses the cell by more than round-off.
    #[inline]
    pub(crate) fn out_of_reach(&self, distance_squared: f64, weight: f64) -> bool {
        let heavier = (weight - self.site.weight).max(0.0);
        distance_squared * (1.0 - 1e-9) > self.reach_squared + 2.0 * heavier
    }

    /// Clips by the bisector with site `j`; returns false once the cell is
    /// empty (no further clip can change it).
    pub(crate) fn clip(&mut self, j: usize, other: Site) -> bool {
        let distance = (other.position - self.site.position).norm();
        self.clip_at(j, other, distance)
    }

    /// [`clip`](Self::clip) given the distance `|p_j - p_i|` (as
    /// `(p_j - p_i).norm()` computes it, so that the cell is the same to the
    /// last bit).
    pub(crate) fn clip_at(&mut self, j: usize, other: Site, distance: f64) -> bool {
        if j == self.index || self.is_empty() {
            return !self.is_empty();
        }
        let d = other.position - self.site.position;
        if distance == 0.0 {
            let other_wins = other.weight > self.site.weight
                || (other.weight == self.site.weight && j < self.index);
            if other_wins {
                self.polygon.clear();
            }
            return !self.is_empty();
        }
        // |x|^2 - w_i <= |x - d|^2 - w_j  <=>  2 d.x <= |d|^2 + w_i - w_j.
        let half_plane = HalfPlane {
            normal: d / distance,
            offset: 0.5 * (distance + (self.site.weight - other.weight) / distance),
        };
        // Most candidates that pass `may_cut` still miss the cell: check the
        // vertices before building a new polygon.
        let cuts = self
            .polygon
            .iter()
            .any(|(v, _)| half_plane.normal.dot(*v) - half_plane.offset > self.tolerance);
        if !cuts {
            return true;
        }
        clip_convex(
            &self.polygon,
            half_plane,
            EdgeLabel::Site(j),
            self.tolerance,
            &mut self.scratch,
        );
        std::mem::swap(&mut self.polygon, &mut self.scratch);
        if self.polygon.len() < 3 {
            self.polygon.clear();
        }
        self.update_radius();
        !self.is_empty()
    }

    /// The finished cell in global coordinates, with its neighbor edges.
    pub(crate) fn finish(&mut self) -> PowerCell {
        merge_close_vertices(&mut self.polygon, self.tolerance);
        let origin = self.site.position;
        let mut cell = PowerCell {
            site: self.index,
            vertices: Vec::new(),
            neighbors: Vec::new(),
        };
        if self.polygon.len() < 3 {
            return cell;
        }
        cell.vertices = self.polygon.iter().map(|&(v, _)| origin + v).collect();
        if cell.area() <= 0.0 {
            cell.vertices.clear();
            return cell;
        }
        if !self.neighbor_edges {
            return cell;
        }
        let m = self.polygon.len();
        let shared = self
            .polygon
            .iter()
            .filter(|(_, label)| matches!(label, EdgeLabel::Site(_)))
            .count();
        cell.neighbors.reserve_exact(shared);
        for k in 0..m {
            if let EdgeLabel::Site(j) = self.polygon[k].1 {
                let start = self.polygon[k].0;
                let end = self.polygon[(k + 1) % m].0;
                if start.distance(end) > self.tolerance {
                    cell.neighbors.push(NeighborEdge {
                        site: j,
                        start: origin + start,
                        end: origin + end,
                    });
                }
            }
        }
        cell
    }
}

/// Removes vertices closer than `tolerance` to their predecessor; the edge
/// leaving the kept vertex takes the label of the edge leaving the removed
/// one, so every surviving edge keeps its true origin.
fn merge_close_vertices(polygon: &mut Vec<(Vec2, EdgeLabel)>, tolerance: f64) {
    let mut k = 0;
    while polygon.len() >= 3 && k < polygon.len() {
        let next = (k + 1) % polygon.len();
        if polygon[k].0.distance(polygon[next].0) <= tolerance {
            polygon[k].1 = polygon[next].1;
            polygon.remove(next);
            if next < k {
                k -= 1;
            }
        } else {
            k += 1;
        }
    }
    if polygon.len() < 3 {
        polygon.clear();
    }
}
