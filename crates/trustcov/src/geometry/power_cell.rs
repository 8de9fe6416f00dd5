//! One power cell (eq. 1), computed from its site and a set of candidate
//! neighbors: the function every robot can call with what it knows.

use super::clip::{clip_convex, intersect, EdgeLabel, HalfPlane};
use super::neighbors::{Neighbors, PackedEdge};
use super::polygon::{cyclic_next, cyclic_previous};
use super::vec2::larger;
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
        self.view().is_empty()
    }

    /// The cell's area.
    pub fn area(&self) -> f64 {
        self.view().area()
    }

    /// The cell as borrowed slices, the form in which a
    /// [`PowerDiagram`](super::PowerDiagram) hands out its cells.
    pub fn view(&self) -> CellRef<'_> {
        CellRef {
            site: self.site,
            vertices: &self.vertices,
            neighbors: Neighbors::from_edges(&self.neighbors),
        }
    }
}

/// A power cell borrowed from where it is stored (a
/// [`PowerDiagram`](super::PowerDiagram) keeps the vertices and edges of
/// many cells in a few flat buffers): the fields of [`PowerCell`], as
/// slices.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CellRef<'a> {
    /// The site's index i.
    pub site: usize,
    /// Vertices counter-clockwise; empty when the cell is empty.
    pub vertices: &'a [Vec2],
    /// The shared boundaries with neighboring cells, counter-clockwise.
    pub neighbors: Neighbors<'a>,
}

impl CellRef<'_> {
    /// True when the cell has no area.
    pub fn is_empty(&self) -> bool {
        self.vertices.len() < 3
    }

    /// The cell's area.
    pub fn area(&self) -> f64 {
        super::polygon_signed_area(self.vertices)
    }

    /// The cell as an owned [`PowerCell`].
    pub fn to_cell(&self) -> PowerCell {
        PowerCell {
            site: self.site,
            vertices: self.vertices.to_vec(),
            neighbors: self.neighbors.to_vec(),
        }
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
/// Weights larger than the squared diameter of Q are taken relative to the
/// largest of them (a common offset does not change the cell), so that the
/// cell is exact to round-off for every `|w|` up to
/// [`MAX_WEIGHT`](crate::limits::MAX_WEIGHT).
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
    let range = candidates
        .iter()
        .fold((site.weight, site.weight), |(lo, hi), (_, s)| {
            (lo.min(s.weight), hi.max(s.weight))
        });
    // Relative to the largest weight, as the whole diagram's cells are.
    let offset = super::diagram::weight_offset(range, environment);
    let relative = |s: Site| Site::new(s.position, s.weight - offset);
    let mut clipper = CellClipper::new(environment);
    clipper.start(index, relative(site));
    for &(j, other) in candidates {
        if !clipper.clip(j, relative(other)) {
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
    /// The bisectors of [`start_from_ring`](Self::start_from_ring): `(d,
    /// s, j)` for the line `2 d . x = s` of neighbor j.
    lines: Vec<(Vec2, f64, usize)>,
    /// Each edge of Q as its first vertex and its outward unit normal, for
    /// [`clip_by_environment`](Self::clip_by_environment).
    boundary: Vec<(Vec2, Vec2)>,
    /// `tolerance^2`, for the length tests of [`finish_into`](Self::finish_into).
    tolerance_squared: f64,
    radius: f64,
    /// At least `(2 radius + tolerance)^2`: a site farther than this (with
    /// a weight at most the cell's own) cannot cut, see
    /// [`out_of_reach`](Self::out_of_reach).
    reach_squared: f64,
    /// Whether [`finish`](Self::finish) builds the neighbor edges (off when
    /// only the vertices are wanted).
    neighbor_edges: bool,
    /// Whether some cell clipped so far met a site at its own position.
    met_coincident: bool,
    /// Vertices examined for the current cell
    /// ([`vertices_examined`](Self::vertices_examined)).
    vertices_examined: usize,
}

impl<'a> CellClipper<'a> {
    /// A clipper for cells of `environment`.
    pub(crate) fn new(environment: &'a ConvexPolygon) -> Self {
        let tolerance = clipping_tolerance(environment);
        CellClipper {
            environment,
            tolerance,
            index: 0,
            site: Site::new(Vec2::ZERO, 0.0),
            polygon: Vec::with_capacity(16),
            scratch: Vec::with_capacity(16),
            lines: Vec::with_capacity(16),
            boundary: boundary_normals(environment),
            tolerance_squared: tolerance * tolerance,
            radius: 0.0,
            reach_squared: 0.0,
            neighbor_edges: true,
            met_coincident: false,
            vertices_examined: 0,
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
        self.vertices_examined = 0;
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

    /// Updates the radius R and the reach of [`out_of_reach`](Self::out_of_reach)
    /// (after every clip, or once after a run of
    /// [`clip_at_keeping_radius`](Self::clip_at_keeping_radius)).
    pub(crate) fn update_radius(&mut self) {
        let radius_squared = self
            .polygon
            .iter()
            .map(|(v, _)| v.norm_squared())
            .fold(0.0, larger);
        self.radius = radius_squared.sqrt();
        // (2R + tol)^2 = 4R^2 + 4R tol + tol^2 <= 4R^2 (1 + k) + tol^2 (1 + 1/k)
        // for any k > 0 (as 4R tol <= 4kR^2 + tol^2 / k); with k = 1e-9 the
        // bound is within a relative 1e-9 of the square, and it does not
        // wait for the square root: the test of every later candidate
        // against it is then settled sooner.
        self.reach_squared =
            4.0 * radius_squared * (1.0 + 1e-9) + self.tolerance_squared * (1.0 + 1e9);
    }

    /// Whether a site at the position of the cell's own site (a coincident
    /// site, which only [`clip_at`](Self::clip_at)'s tie rule separates)
    /// was offered to any cell this clipper has clipped since it was made.
    pub(crate) fn met_coincident_site(&self) -> bool {
        self.met_coincident
    }

    /// The index of the site whose cell is being clipped.
    pub(crate) fn index(&self) -> usize {
        self.index
    }

    /// Empties the current cell: that of a site whose position another
    /// site owns, which counts as meeting it (other cells' edges may carry
    /// its label, to be given the owner's).
    pub(crate) fn empty(&mut self) {
        self.polygon.clear();
        self.met_coincident = true;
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
    /// relative margin of `1e-9` (against a bound of `(2R + tol)^2` from
    /// above, `reach_squared`). Then, with `c = 2R + tol`, `d > c` and
    /// `d (d - c) >= (d^2 - c^2) / 2 > max(0, w_j - w_i)`, so the bisector
    /// misses the cell by more than round-off.
    #[inline]
    pub(crate) fn out_of_reach(&self, distance_squared: f64, weight: f64) -> bool {
        let heavier = larger(weight - self.site.weight, 0.0);
        distance_squared * (1.0 - 1e-9) > self.reach_squared + 2.0 * heavier
    }

    /// Builds the cell of the site just [`start`](Self::start)ed directly
    /// from a ring of neighbors, counter-clockwise (typically the cell's
    /// neighbors one step earlier): vertex k where the bisectors of
    /// neighbors k and k + 1 cross, then clipped by Q. No clip per
    /// neighbor, as long as the ring is still the cell's combinatorics: it
    /// is used only when every two consecutive bisectors turn left by less
    /// than half a turn, their normals wind once around, and every edge has
    /// positive length in its line's direction. Then the polygon is convex
    /// and equals the intersection of the ring's half-planes, as clipping by
    /// them would give (up to round-off). Else false, with the cell left as
    /// Q, to be clipped neighbor by neighbor.
    pub(crate) fn start_from_ring(&mut self, ring: impl Iterator<Item = (usize, Site)>) -> bool {
        let lines = &mut self.lines;
        lines.clear();
        for (j, other) in ring {
            if j == self.index {
                continue;
            }
            let d = other.position - self.site.position;
            if d == Vec2::ZERO {
                // A coincident site: which one owns the cell is the clips'
                // rule (`clip_at`), and the site is not offered again.
                return false;
            }
            // The bisector 2 d . x = |d|^2 + w_i - w_j.
            lines.push((d, d.norm_squared() + self.site.weight - other.weight, j));
        }
        let m = lines.len();
        if m < 3 {
            return false;
        }
        let mut windings = 0;
        let ring = &mut self.scratch;
        ring.clear();
        for k in 0..m {
            let (a, sa, _) = lines[k];
            let (b, sb, j) = lines[cyclic_next(k, m)];
            let det = 2.0 * a.cross(b);
            if det.is_nan() || det <= 0.0 {
                return false;
            }
            windings += usize::from(a.y < 0.0 && b.y >= 0.0);
            // Cramer's rule for 2 a . x = sa, 2 b . x = sb.
            let vertex = Vec2::new(sa * b.y - a.y * sb, a.x * sb - sa * b.x) / det;
            ring.push((vertex, EdgeLabel::Site(j)));
        }
        if windings != 1 {
            return false;
        }
        // The edge from vertex k - 1 to vertex k lies on line k and runs
        // along it counter-clockwise about the cell.
        for k in 0..m {
            let edge = ring[k].0 - ring[cyclic_previous(k, m)].0;
            let along = lines[k].0.cross(edge);
            if along.is_nan() || along <= 0.0 {
                return false;
            }
        }
        std::mem::swap(&mut self.polygon, &mut self.scratch);
        self.clip_by_environment();
        true
    }

    /// Clips the current cell by every edge of Q that cuts it.
    fn clip_by_environment(&mut self) {
        for k in 0..self.boundary.len() {
            let (a, normal) = self.boundary[k];
            let half_plane = HalfPlane {
                normal,
                offset: normal.dot(a - self.site.position),
            };
            if self.cut_by(half_plane, EdgeLabel::Boundary(k), self.tolerance) && self.is_empty() {
                break;
            }
        }
        self.update_radius();
    }

    /// Clips the current cell by `half_plane`, the new edge labelled
    /// `label`, when some vertex lies beyond it by more than `tolerance`
    /// (the clipping tolerance times the length of the half-plane's normal,
    /// by which its signed distances are scaled). Most half-planes offered
    /// miss the cell, so the vertices are checked before a new polygon is
    /// built. A cell left with fewer than three vertices is emptied.
    /// Returns whether it clipped; the radius is the caller's to update.
    fn cut_by(&mut self, half_plane: HalfPlane, label: EdgeLabel, tolerance: f64) -> bool {
        self.vertices_examined += self.polygon.len();
        let cuts = self
            .polygon
            .iter()
            .any(|(v, _)| half_plane.normal.dot(*v) - half_plane.offset > tolerance);
        if cuts {
            clip_convex(
                &self.polygon,
                half_plane,
                label,
                tolerance,
                &mut self.scratch,
            );
            std::mem::swap(&mut self.polygon, &mut self.scratch);
            if self.polygon.len() < 3 {
                self.polygon.clear();
            }
        }
        cuts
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
        if self.clip_at_keeping_radius(j, other, distance) {
            self.update_radius();
        }
        !self.is_empty()
    }

    /// [`clip_at`](Self::clip_at), leaving the radius R (and the reach of
    /// [`out_of_reach`](Self::out_of_reach)) as it was: a bound from
    /// above, as the cell only shrinks, so every test that rests on it
    /// stays true, if less sharp, until [`update_radius`](Self::update_radius).
    /// For runs of candidates that mostly cut, as the nearest do: one
    /// update after them instead of one per cut. Returns whether it clipped.
    pub(crate) fn clip_at_keeping_radius(&mut self, j: usize, other: Site, distance: f64) -> bool {
        if j == self.index || self.is_empty() {
            return false;
        }
        let d = other.position - self.site.position;
        if distance == 0.0 {
            self.met_coincident = true;
            let other_wins = other.weight > self.site.weight
                || (other.weight == self.site.weight && j < self.index);
            if other_wins {
                self.polygon.clear();
            }
            return false;
        }
        // |x|^2 - w_i <= |x - d|^2 - w_j  <=>  d.x <= (|d|^2 + w_i - w_j) / 2.
        // The normal d is not made a unit vector: the signed distances to
        // this line are |d| times those to the unit one, so the tolerance is
        // scaled by |d| instead, which spares three divisions per candidate
        // (the crossings of `clip_convex` are ratios of signed distances,
        // which the scale does not change).
        let half_plane = HalfPlane {
            normal: d,
            offset: 0.5 * (d.norm_squared() + self.site.weight - other.weight),
        };
        // Most candidates that pass `may_cut` still miss the cell.
        self.cut_by(half_plane, EdgeLabel::Site(j), self.tolerance * distance)
    }

    /// Vertices examined for the current cell (by the clips, and by the
    /// node tests of the tree search, which add to it): the work that
    /// grows with the number of its vertices, as the candidates offered
    /// do not.
    pub(crate) fn vertices_examined(&self) -> usize {
        self.vertices_examined
    }

    /// Counts `count` vertices examined outside the clipper (node tests).
    pub(crate) fn count_vertices(&mut self, count: usize) {
        self.vertices_examined += count;
    }

    /// Clips the current cell by the bisector of every one of `candidates`
    /// (`(j, site j)`), taken in the angular order of their normals, in
    /// O(k log k + m) for k candidates and m vertices, where clipping by
    /// each in turn costs O(k m): for a cell with very many neighbors (a
    /// site at the centre of n sites on a circle has an n-gon). Each clip
    /// is that of [`clip_at`](Self::clip_at) (the same tolerance, the same
    /// crossings, the same labels); only the vertices beyond the line are
    /// visited: they are a run of the polygon around its vertex farthest
    /// along the normal, and that vertex moves forwards around the polygon
    /// as the normal turns, so it is found by walking on from the last one.
    pub(crate) fn clip_by_many(&mut self, candidates: &[(usize, Site)]) {
        let mut lines: Vec<(f64, usize, HalfPlane, f64)> = Vec::with_capacity(candidates.len());
        for &(j, other) in candidates {
            if j == self.index || self.is_empty() {
                continue;
            }
            let d = other.position - self.site.position;
            let distance = d.norm();
            if distance == 0.0 {
                // The tie rule of coincident sites, as `clip_at` applies it.
                self.clip_at(j, other, distance);
                continue;
            }
            let half_plane = HalfPlane {
                normal: d,
                offset: 0.5 * (d.norm_squared() + self.site.weight - other.weight),
            };
            lines.push((d.y.atan2(d.x), j, half_plane, self.tolerance * distance));
        }
        if self.is_empty() || lines.is_empty() {
            return;
        }
        lines.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut ring = Ring::of(&self.polygon);
        let mut at = 0;
        let mut last_angle = f64::NEG_INFINITY;
        for &(angle, j, half_plane, tolerance) in &lines {
            // The walk forwards finds the farthest vertex when the normal
            // turned by less than half a turn; after a quarter turn or more
            // (at most four times) it is looked for among all vertices.
            if angle - last_angle >= std::f64::consts::FRAC_PI_2 {
                at = ring.farthest_along(at, half_plane.normal);
                self.vertices_examined += ring.alive;
            }
            last_angle = angle;
            match ring.clip_around(at, half_plane, EdgeLabel::Site(j), tolerance) {
                Some((next, visited)) => {
                    at = next;
                    self.vertices_examined += visited;
                }
                None => {
                    self.polygon.clear();
                    return;
                }
            }
        }
        ring.into_polygon(at, &mut self.polygon);
        if self.polygon.len() < 3 {
            self.polygon.clear();
        }
        self.update_radius();
    }

    /// The finished cell in global coordinates, with its neighbor edges.
    pub(crate) fn finish(&mut self) -> PowerCell {
        let mut vertices = Vec::new();
        let mut edges = Vec::new();
        self.finish_into(&mut vertices, &mut edges);
        let neighbors = Neighbors::packed(&edges, &vertices).to_vec();
        PowerCell {
            site: self.index,
            vertices,
            neighbors,
        }
    }

    /// [`finish`](Self::finish) into buffers shared with other cells: the
    /// cell's vertices (none when it is empty) are appended to `vertices`
    /// and its neighbor edges to `neighbors`, packed (each names its first
    /// vertex by its index among the cell's own vertices).
    pub(crate) fn finish_into(
        &mut self,
        vertices: &mut Vec<Vec2>,
        neighbors: &mut Vec<PackedEdge>,
    ) {
        merge_close_vertices(&mut self.polygon, self.tolerance_squared);
        if self.polygon.len() < 3 {
            return;
        }
        let origin = self.site.position;
        let first = vertices.len();
        vertices.extend(self.polygon.iter().map(|&(v, _)| origin + v));
        if super::polygon_signed_area(&vertices[first..]) <= 0.0 {
            vertices.truncate(first);
            return;
        }
        if !self.neighbor_edges {
            return;
        }
        let m = self.polygon.len();
        for k in 0..m {
            if let EdgeLabel::Site(j) = self.polygon[k].1 {
                let start = self.polygon[k].0;
                let end = self.polygon[cyclic_next(k, m)].0;
                if (end - start).norm_squared() > self.tolerance_squared {
                    neighbors.push(PackedEdge::new(j, k));
                }
            }
        }
    }
}

/// A convex polygon as a doubly linked ring of `(vertex, label of the edge
/// leaving it)`, for [`CellClipper::clip_by_many`]: a clip removes a run of
/// vertices and inserts at most two, in time proportional to the run.
struct Ring {
    nodes: Vec<(Vec2, EdgeLabel)>,
    next: Vec<usize>,
    prev: Vec<usize>,
    alive: usize,
}

impl Ring {
    /// The ring of `polygon` (at least three vertices).
    fn of(polygon: &[(Vec2, EdgeLabel)]) -> Self {
        let m = polygon.len();
        Ring {
            nodes: polygon.to_vec(),
            next: (0..m).map(|k| cyclic_next(k, m)).collect(),
            prev: (0..m).map(|k| cyclic_previous(k, m)).collect(),
            alive: m,
        }
    }

    /// The vertex with the largest `normal . v`, all of them looked at
    /// (from `start`, a vertex of the ring).
    fn farthest_along(&self, start: usize, normal: Vec2) -> usize {
        let (mut best, mut k) = (start, start);
        for _ in 0..self.alive {
            if normal.dot(self.nodes[k].0) > normal.dot(self.nodes[best].0) {
                best = k;
            }
            k = self.next[k];
        }
        best
    }

    /// Clips the ring by `half_plane` (the new edge labelled `label`,
    /// vertices within `tolerance` of the line kept as on it), as
    /// [`clip_convex`] does, starting from `at`, the vertex farthest along
    /// a normal a little clockwise of this one: the farthest vertex along
    /// this normal is found by walking forwards from it, and only the run of
    /// vertices beyond the line around it is visited. Returns the vertex to
    /// start the next clip from and the number of vertices visited, or
    /// `None` when the ring is left with fewer than three vertices.
    fn clip_around(
        &mut self,
        mut at: usize,
        half_plane: HalfPlane,
        label: EdgeLabel,
        tolerance: f64,
    ) -> Option<(usize, usize)> {
        let side =
            |ring: &Ring, k: usize| half_plane.normal.dot(ring.nodes[k].0) - half_plane.offset;
        let mut visited = 1;
        while self.alive > 1 && side(self, self.next[at]) > side(self, at) {
            at = self.next[at];
            visited += 1;
        }
        if side(self, at) <= tolerance {
            return Some((at, visited));
        }
        // The run of vertices beyond the line: first..=last.
        let (mut first, mut last) = (at, at);
        let mut run = 1;
        while run < self.alive && side(self, self.prev[first]) > tolerance {
            first = self.prev[first];
            run += 1;
        }
        while run < self.alive && side(self, self.next[last]) > tolerance {
            last = self.next[last];
            run += 1;
        }
        visited += run + 1;
        if run >= self.alive {
            return None;
        }
        let (before, after) = (self.prev[first], self.next[last]);
        let (s_before, s_after) = (side(self, before), side(self, after));
        let (s_first, s_last) = (side(self, first), side(self, last));
        let mut chain = before;
        if s_before < -tolerance {
            // In, then out: the edge leaving `before` ends on the line,
            // where the new edge starts.
            let a = self.nodes[before].0;
            let crossing = intersect(a, self.nodes[first].0, s_before, s_first);
            chain = self.insert_after(chain, (crossing, label));
        } else {
            // On the line: the new edge leaves `before` itself.
            self.nodes[before].1 = label;
        }
        let mut resume = after;
        if s_after < -tolerance {
            // Out, then in: the rest of the edge leaving `last`.
            let b = self.nodes[after].0;
            let crossing = intersect(self.nodes[last].0, b, s_last, s_after);
            let kept = self.nodes[last].1;
            chain = self.insert_after(chain, (crossing, kept));
            resume = chain;
        }
        self.next[chain] = after;
        self.prev[after] = chain;
        self.alive -= run;
        (self.alive >= 3).then_some((resume, visited))
    }

    /// Adds `node` after `k`, linked to it only (the caller links its
    /// successor); returns its index.
    fn insert_after(&mut self, k: usize, node: (Vec2, EdgeLabel)) -> usize {
        let new = self.nodes.len();
        self.nodes.push(node);
        self.next.push(new);
        self.prev.push(k);
        self.next[k] = new;
        self.alive += 1;
        new
    }

    /// The ring's vertices in order from `start` into `polygon`.
    fn into_polygon(self, start: usize, polygon: &mut Vec<(Vec2, EdgeLabel)>) {
        polygon.clear();
        let mut k = start;
        for _ in 0..self.alive {
            polygon.push(self.nodes[k]);
            k = self.next[k];
        }
    }
}

/// The clipping tolerance of the cells of `environment`: `1e-12` times its
/// diameter (vertices closer than this to a bisector count as on it).
pub(crate) fn clipping_tolerance(environment: &ConvexPolygon) -> f64 {
    1e-12 * environment.diameter()
}

/// Each edge k of `environment` (counter-clockwise) as its first vertex and
/// its outward unit normal.
fn boundary_normals(environment: &ConvexPolygon) -> Vec<(Vec2, Vec2)> {
    let vertices = environment.vertices();
    let count = vertices.len();
    (0..count)
        .map(|k| {
            let (a, b) = (vertices[k], vertices[(k + 1) % count]);
            let edge = b - a;
            (a, Vec2::new(edge.y, -edge.x) / edge.norm())
        })
        .collect()
}

/// Removes vertices within the tolerance of their predecessor (its square,
/// `tolerance_squared`, against squared distances: no square root per
/// vertex); the edge leaving the kept vertex takes the label of the edge
/// leaving the removed one, so every surviving edge keeps its true origin.
fn merge_close_vertices(polygon: &mut Vec<(Vec2, EdgeLabel)>, tolerance_squared: f64) {
    let mut k = 0;
    while polygon.len() >= 3 && k < polygon.len() {
        let next = cyclic_next(k, polygon.len());
        if (polygon[next].0 - polygon[k].0).norm_squared() <= tolerance_squared {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn q() -> ConvexPolygon {
        ConvexPolygon::rectangle(-10.0, -10.0, 10.0, 10.0).unwrap()
    }

    fn at(x: f64, y: f64) -> Site {
        Site::new(Vec2::new(x, y), 0.0)
    }

    /// The ring `(j, site)` of the sites at these positions, j from 1.
    fn ring(points: &[(f64, f64)]) -> Vec<(usize, Site)> {
        points
            .iter()
            .enumerate()
            .map(|(k, &(x, y))| (k + 1, at(x, y)))
            .collect()
    }

    #[test]
    fn four_lattice_neighbors_build_the_unit_square_directly() {
        let q = q();
        let mut clipper = CellClipper::new(&q);
        clipper.start(0, at(0.0, 0.0));
        let ring = ring(&[(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]);
        assert!(clipper.start_from_ring(ring.iter().copied()));
        // Vertex k between the bisectors of neighbors k and k + 1, leaving
        // along the bisector of neighbor k + 1 (labels 2, 3, 4, 1).
        let expected = [
            ((0.5, 0.5), 2),
            ((-0.5, 0.5), 3),
            ((-0.5, -0.5), 4),
            ((0.5, -0.5), 1),
        ];
        let got: Vec<((f64, f64), EdgeLabel)> = clipper
            .edges()
            .iter()
            .map(|&(v, label)| ((v.x, v.y), label))
            .collect();
        let want: Vec<((f64, f64), EdgeLabel)> = expected
            .iter()
            .map(|&(v, j)| (v, EdgeLabel::Site(j)))
            .collect();
        assert_eq!(got, want);
        assert!((clipper.radius() - 0.5f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn a_ring_built_directly_is_the_cell_the_clips_give() {
        // A hexagonal ring around a weighted site near Q's corner: the
        // direct build, clipped by Q, against clipping Q by each neighbor.
        let q = q();
        let site = Site::new(Vec2::new(9.2, 9.5), 0.1);
        let neighbors: Vec<(usize, Site)> = (0..6)
            .map(|k| {
                let angle = k as f64 * std::f64::consts::FRAC_PI_3 + 0.1;
                let r = 1.0 + 0.1 * k as f64;
                let p = site.position + Vec2::new(angle.cos(), angle.sin()) * r;
                (k + 1, Site::new(p, 0.05 * k as f64))
            })
            .collect();
        let mut direct = CellClipper::new(&q);
        direct.start(0, site);
        assert!(direct.start_from_ring(neighbors.iter().copied()));
        let clipped = power_cell(0, site, &neighbors, &q);
        let built = direct.finish();
        assert_eq!(built.vertices.len(), clipped.vertices.len());
        let k0 = (0..built.vertices.len())
            .find(|&k| built.vertices[k].distance(clipped.vertices[0]) < 1e-12)
            .expect("a common vertex");
        for (k, v) in clipped.vertices.iter().enumerate() {
            let w = built.vertices[(k + k0) % built.vertices.len()];
            assert!(v.distance(w) < 1e-12, "vertex {k}: {v:?} against {w:?}");
        }
        let labels = |c: &PowerCell| {
            let mut s: Vec<usize> = c.neighbors.iter().map(|e| e.site).collect();
            s.sort_unstable();
            s
        };
        assert_eq!(labels(&built), labels(&clipped));
    }

    #[test]
    fn a_neighbor_that_no_longer_bounds_the_cell_sends_it_to_the_clips() {
        // (2, 2)'s bisector x + y = 2 misses the square of the four lattice
        // neighbors: between (1, 0) and (0, 1) it would give an edge running
        // backwards.
        let q = q();
        let mut clipper = CellClipper::new(&q);
        clipper.start(0, at(0.0, 0.0));
        let ring = ring(&[(1.0, 0.0), (2.0, 2.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]);
        assert!(!clipper.start_from_ring(ring.iter().copied()));
        assert_eq!(clipper.edges().len(), 4, "the cell is left as Q");
    }

    #[test]
    fn a_ring_winding_twice_sends_the_cell_to_the_clips() {
        // Five neighbors on a regular pentagon visited in star order: each
        // turn is left and under half a turn, but the normals wind twice.
        let q = q();
        let mut clipper = CellClipper::new(&q);
        clipper.start(0, at(0.0, 0.0));
        let star: Vec<(f64, f64)> = [0, 2, 4, 1, 3]
            .iter()
            .map(|&k| {
                let angle = k as f64 * 2.0 * std::f64::consts::PI / 5.0 + 0.05;
                (angle.cos(), angle.sin())
            })
            .collect();
        assert!(!clipper.start_from_ring(ring(&star).iter().copied()));
        // The same neighbors in their true order do build the pentagon.
        let mut clipper = CellClipper::new(&q);
        clipper.start(0, at(0.0, 0.0));
        let mut sorted = star.clone();
        sorted.sort_by(|a, b| a.1.atan2(a.0).total_cmp(&b.1.atan2(b.0)));
        assert!(clipper.start_from_ring(ring(&sorted).iter().copied()));
        assert_eq!(clipper.edges().len(), 5);
    }

    #[test]
    fn a_ring_turning_right_sends_the_cell_to_the_clips() {
        // The square [-1, 1]^2 with a notch in its top side: below the two
        // lines through (1, 1) and (-1, 1) that dip 10 degrees towards the
        // middle. In this order the ring's normals wind once and every edge
        // runs forwards, but the notch is a right turn: the polygon is not
        // convex, so it is not the intersection of the half-planes.
        let q = q();
        let mut clipper = CellClipper::new(&q);
        clipper.start(0, at(0.0, 0.0));
        // The site whose bisector with the origin is the line n . x = n . p.
        let mirror = |degrees: f64, p: (f64, f64)| {
            let n = Vec2::new(degrees.to_radians().cos(), degrees.to_radians().sin());
            let site = n * (2.0 * n.dot(Vec2::new(p.0, p.1)));
            (site.x, site.y)
        };
        let notched = [
            (0.0, -2.0),
            (2.0, 0.0),
            mirror(100.0, (1.0, 1.0)),
            mirror(80.0, (-1.0, 1.0)),
            (-2.0, 0.0),
        ];
        assert!(!clipper.start_from_ring(ring(&notched).iter().copied()));
    }

    /// Whether two finished cells are the same polygon (the same vertices up
    /// to `tol`, whichever vertex each starts at) with the same neighbors.
    fn same_cell(a: &PowerCell, b: &PowerCell, tol: f64) -> bool {
        let m = a.vertices.len();
        if m != b.vertices.len() {
            return false;
        }
        if m == 0 {
            return true;
        }
        let Some(k0) = (0..m).find(|&k| a.vertices[k].distance(b.vertices[0]) <= tol) else {
            return false;
        };
        let sites = |c: &PowerCell| {
            let mut s: Vec<usize> = c.neighbors.iter().map(|e| e.site).collect();
            s.sort_unstable();
            s
        };
        (0..m).all(|k| a.vertices[(k + k0) % m].distance(b.vertices[k]) <= tol)
            && sites(a) == sites(b)
    }

    proptest::proptest! {
        /// Soundness against clipping, the independent truth: whatever ring
        /// it is given (a random subset of sites, in index order or sorted
        /// by angle), a direct build that is taken gives the cell that
        /// clipping Q by the same sites gives. Completeness: the true
        /// neighbors of an inner cell, in its counter-clockwise order, are
        /// always taken.
        #[test]
        fn a_ring_built_directly_is_the_clipped_cell_or_refused(
            sites in proptest::collection::vec((-5.0f64..5.0, -5.0f64..5.0, 0.0f64..0.5), 4..14),
            mask in 0u32..(1 << 13),
            by_angle in proptest::bool::ANY,
        ) {
            let q = q();
            let sites: Vec<Site> = sites
                .iter()
                .map(|&(x, y, w)| Site::new(Vec2::new(x, y), w))
                .collect();
            let own = sites[0];
            let mut ring: Vec<(usize, Site)> = (1..sites.len())
                .filter(|k| mask & (1 << (k - 1)) != 0)
                .map(|k| (k, sites[k]))
                .collect();
            let angle = |s: &Site| {
                let d = s.position - own.position;
                d.y.atan2(d.x)
            };
            if by_angle {
                ring.sort_by(|a, b| angle(&a.1).total_cmp(&angle(&b.1)));
            }
            let mut direct = CellClipper::new(&q);
            direct.start(0, own);
            if direct.start_from_ring(ring.iter().copied()) {
                let clipped = power_cell(0, own, &ring, &q);
                let built = direct.finish();
                proptest::prop_assert!(same_cell(&built, &clipped, 1e-9), "{built:?}\n{clipped:?}");
            }
            // The true cell's own ring, counter-clockwise as it comes.
            let others: Vec<(usize, Site)> = sites.iter().copied().enumerate().skip(1).collect();
            let cell = power_cell(0, own, &others, &q);
            let inner = cell.vertices.iter().all(|v| v.x.abs() < 9.99 && v.y.abs() < 9.99);
            if inner && !cell.is_empty() && cell.neighbors.len() >= 3 {
                let true_ring: Vec<(usize, Site)> =
                    cell.neighbors.iter().map(|e| (e.site, sites[e.site])).collect();
                let mut direct = CellClipper::new(&q);
                direct.start(0, own);
                proptest::prop_assert!(direct.start_from_ring(true_ring.iter().copied()));
                let built = direct.finish();
                proptest::prop_assert!(same_cell(&built, &cell, 1e-9), "{built:?}\n{cell:?}");
            }
        }
    }

    proptest::proptest! {
        /// Clipping by many sites at once, in angular order, gives the cell
        /// that clipping by each in turn gives (the independent truth:
        /// `clip_convex` on the whole polygon every time): sites on a
        /// circle around the cell's site or scattered, some out of reach.
        #[test]
        fn clipping_by_many_sites_at_once_gives_the_cell_of_clipping_by_each(
            scattered in proptest::collection::vec((-9.0f64..9.0, -9.0f64..9.0, 0.0f64..2.0), 0..60),
            ring in 0usize..400,
            radius in 0.5f64..8.0,
            centre in (-2.0f64..2.0, -2.0f64..2.0, -1.0f64..3.0),
        ) {
            let q = q();
            let own = Site::new(Vec2::new(centre.0, centre.1), centre.2);
            let mut others: Vec<(usize, Site)> = (0..ring)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / ring as f64;
                    let p = own.position + Vec2::new(a.cos(), a.sin()) * radius;
                    (k + 1, Site::new(p, 0.0))
                })
                .collect();
            others.extend(scattered.iter().enumerate().map(|(k, &(x, y, w))| {
                (ring + k + 1, Site::new(Vec2::new(x, y), w))
            }));
            let each = power_cell(0, own, &others, &q);
            let mut many = CellClipper::new(&q);
            many.start(0, own);
            many.clip_by_many(&others);
            let many = many.finish();
            let tol = 1e-9;
            proptest::prop_assert!(
                (many.area() - each.area()).abs() <= tol * q.area(),
                "areas {} and {}", many.area(), each.area()
            );
            let sites = |c: &PowerCell| {
                let mut s: Vec<usize> = c.neighbors.iter().map(|e| e.site).collect();
                s.sort_unstable();
                s
            };
            proptest::prop_assert_eq!(sites(&many), sites(&each));
        }
    }

    #[test]
    fn a_coincident_site_in_the_ring_sends_the_cell_to_the_clips() {
        // Site 5 sits on the cell's own site with a larger weight: it owns
        // the common cell, which only the clips' rule decides.
        let q = q();
        let mut clipper = CellClipper::new(&q);
        clipper.start(0, at(0.0, 0.0));
        let mut ring = ring(&[(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)]);
        ring.push((5, Site::new(Vec2::ZERO, 1.0)));
        assert!(!clipper.start_from_ring(ring.iter().copied()));
        assert!(power_cell(0, at(0.0, 0.0), &ring, &q).is_empty());
    }

    #[test]
    fn a_ring_open_on_one_side_sends_the_cell_to_the_clips() {
        // Neighbors on one side only: the turn from the last back to the
        // first is more than half a turn, and the cell would be unbounded.
        let q = q();
        let mut clipper = CellClipper::new(&q);
        clipper.start(0, at(0.0, 0.0));
        let ring = ring(&[(1.0, -0.2), (1.0, 1.0), (0.0, 1.0)]);
        assert!(!clipper.start_from_ring(ring.iter().copied()));
    }
}
