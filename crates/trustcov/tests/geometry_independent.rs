//! Power cells checked against a cell computed a different way, with none of
//! the library's geometry: the cell of site i is the set of points satisfying
//! every constraint `pow_i(q) <= pow_j(q)` (a half-plane `n . q <= c`) and
//! every edge of Q; its vertices are the pairwise intersections of the
//! constraint lines that satisfy all constraints, and the cell is their convex
//! hull (Andrew's monotone chain). Neighbor j is the constraint line that
//! carries an edge of positive length. The library's `power_diagram` (spatial
//! index, stopping rule, Sutherland-Hodgman-style clipping, edge labels) must
//! give the same areas, vertices, neighbor sets and edge lengths.

use trustcov::geometry::{power_diagram, Site};
use trustcov::{ConvexPolygon, Vec2};

/// SplitMix64: a fixed-seed generator independent of the library and of
/// proptest.
struct SplitMix(u64);

impl SplitMix {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// `n . q <= c`, tagged with the neighbor it comes from (`None` for an edge
/// of Q).
#[derive(Clone, Copy, Debug)]
struct Constraint {
    n: (f64, f64),
    c: f64,
    site: Option<usize>,
}

impl Constraint {
    fn slack(&self, q: (f64, f64)) -> f64 {
        self.c - (self.n.0 * q.0 + self.n.1 * q.1)
    }
    fn norm(&self) -> f64 {
        self.n.0.hypot(self.n.1)
    }
}

/// The constraints of cell i: for every j != i,
/// `|q - p_i|^2 - w_i <= |q - p_j|^2 - w_j`, i.e.
/// `2 (p_j - p_i) . q <= |p_j|^2 - |p_i|^2 + w_i - w_j`; and for each
/// counter-clockwise edge a -> b of Q, `cross(b - a, q - a) >= 0`.
fn constraints(i: usize, sites: &[(f64, f64, f64)], q: &[(f64, f64)]) -> Vec<Constraint> {
    let (xi, yi, wi) = sites[i];
    let mut out = Vec::new();
    for (j, &(xj, yj, wj)) in sites.iter().enumerate() {
        if j == i {
            continue;
        }
        out.push(Constraint {
            n: (2.0 * (xj - xi), 2.0 * (yj - yi)),
            c: xj * xj + yj * yj - xi * xi - yi * yi + wi - wj,
            site: Some(j),
        });
    }
    for k in 0..q.len() {
        let a = q[k];
        let b = q[(k + 1) % q.len()];
        // cross(b - a, q - a) >= 0  <=>  (b.y - a.y) q.x - (b.x - a.x) q.y <= (b.y - a.y) a.x - (b.x - a.x) a.y
        let n = (b.1 - a.1, -(b.0 - a.0));
        out.push(Constraint {
            n,
            c: n.0 * a.0 + n.1 * a.1,
            site: None,
        });
    }
    out
}

fn cross(o: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
}

/// Andrew's monotone chain, counter-clockwise, collinear points dropped.
fn convex_hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

fn shoelace(v: &[(f64, f64)]) -> f64 {
    let n = v.len();
    (0..n)
        .map(|k| {
            let a = v[k];
            let b = v[(k + 1) % n];
            a.0 * b.1 - a.1 * b.0
        })
        .sum::<f64>()
        * 0.5
}

/// The independent cell: hull vertices, and for each neighbor the length of
/// the edge it carries.
struct IndependentCell {
    hull: Vec<(f64, f64)>,
    neighbors: Vec<(usize, f64)>,
}

fn independent_cell(
    i: usize,
    sites: &[(f64, f64, f64)],
    q: &[(f64, f64)],
    tol: f64,
) -> IndependentCell {
    let cons = constraints(i, sites, q);
    let mut pts = Vec::new();
    for a in 0..cons.len() {
        for b in a + 1..cons.len() {
            let (ca, cb) = (cons[a], cons[b]);
            let det = ca.n.0 * cb.n.1 - ca.n.1 * cb.n.0;
            if det.abs() <= 1e-14 * ca.norm() * cb.norm() {
                continue; // parallel
            }
            let x = (ca.c * cb.n.1 - ca.n.1 * cb.c) / det;
            let y = (ca.n.0 * cb.c - ca.c * cb.n.0) / det;
            if cons.iter().all(|k| k.slack((x, y)) >= -tol * k.norm()) {
                pts.push((x, y));
            }
        }
    }
    let hull = convex_hull(pts);
    let mut neighbors = Vec::new();
    if hull.len() >= 3 && shoelace(&hull) > 0.0 {
        for k in cons.iter().filter(|k| k.site.is_some()) {
            let on: Vec<(f64, f64)> = hull
                .iter()
                .copied()
                .filter(|&v| k.slack(v).abs() <= tol * k.norm())
                .collect();
            let mut len: f64 = 0.0;
            for a in &on {
                for b in &on {
                    len = len.max((a.0 - b.0).hypot(a.1 - b.1));
                }
            }
            if len > 0.0 {
                neighbors.push((k.site.unwrap(), len));
            }
        }
    }
    IndependentCell { hull, neighbors }
}

fn distance_to_polygon(v: &[(f64, f64)], p: (f64, f64)) -> f64 {
    let n = v.len();
    (0..n)
        .map(|k| {
            let a = v[k];
            let b = v[(k + 1) % n];
            let e = (b.0 - a.0, b.1 - a.1);
            let len2 = e.0 * e.0 + e.1 * e.1;
            let t = (((p.0 - a.0) * e.0 + (p.1 - a.1) * e.1) / len2).clamp(0.0, 1.0);
            (p.0 - a.0 - t * e.0).hypot(p.1 - a.1 - t * e.1)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Compares the library's diagram with the independent cells.
fn check(sites: &[(f64, f64, f64)], q: &[(f64, f64)]) {
    let env = ConvexPolygon::new(q.iter().map(|&(x, y)| Vec2::new(x, y)).collect()).unwrap();
    let scale = env.diameter();
    let tol = 1e-9 * scale;
    let lib_sites: Vec<Site> = sites
        .iter()
        .map(|&(x, y, w)| Site::new(Vec2::new(x, y), w))
        .collect();
    let diagram = power_diagram(&lib_sites, &env);
    let mut total = 0.0;
    for (i, cell) in diagram.cells().enumerate() {
        let ind = independent_cell(i, sites, q, 1e-12 * scale);
        let area = if ind.hull.len() >= 3 {
            shoelace(&ind.hull)
        } else {
            0.0
        };
        total += area;
        assert!(
            (cell.area() - area).abs() <= 1e-9 * scale * scale,
            "cell {i}: library area {} vs independent {area}",
            cell.area()
        );
        if area <= 1e-9 * scale * scale {
            continue; // empty or a sliver below the tolerance: no shape to compare
        }
        let lib: Vec<(f64, f64)> = cell.vertices.iter().map(|v| (v.x, v.y)).collect();
        for &h in &ind.hull {
            let d = lib
                .iter()
                .map(|l| (l.0 - h.0).hypot(l.1 - h.1))
                .fold(f64::INFINITY, f64::min);
            assert!(d <= tol, "cell {i}: vertex {h:?} missing ({d:e})");
        }
        for &l in &lib {
            assert!(
                distance_to_polygon(&ind.hull, l) <= tol,
                "cell {i}: library vertex {l:?} off the independent cell"
            );
        }
        // Neighbors with edges clearly longer than the tolerance must agree,
        // with the same lengths.
        let long = |len: f64| len > 1e-6 * scale;
        let mut want: Vec<(usize, f64)> = ind
            .neighbors
            .iter()
            .copied()
            .filter(|&(_, l)| long(l))
            .collect();
        let mut got: Vec<(usize, f64)> = cell
            .neighbors
            .iter()
            .map(|e| (e.site, e.length()))
            .filter(|&(_, l)| long(l))
            .collect();
        want.sort_by_key(|e| e.0);
        got.sort_by_key(|e| e.0);
        let ids = |v: &[(usize, f64)]| v.iter().map(|e| e.0).collect::<Vec<_>>();
        assert_eq!(ids(&got), ids(&want), "cell {i}: neighbors");
        for (g, w) in got.iter().zip(&want) {
            assert!(
                (g.1 - w.1).abs() <= tol,
                "cell {i}: edge to {}: {} vs {}",
                g.0,
                g.1,
                w.1
            );
        }
    }
    assert!((total - env.area()).abs() <= 1e-9 * env.area());
}

fn random_sites(
    rng: &mut SplitMix,
    n: usize,
    lo: (f64, f64),
    hi: (f64, f64),
    w: f64,
) -> Vec<(f64, f64, f64)> {
    (0..n)
        .map(|_| {
            (
                rng.uniform(lo.0, hi.0),
                rng.uniform(lo.1, hi.1),
                rng.uniform(0.0, w),
            )
        })
        .collect()
}

#[test]
fn random_diagrams_in_a_box_match_the_half_plane_intersection() {
    let mut rng = SplitMix(0x7275_7374_636f_7631);
    let q = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)];
    for round in 0..40 {
        let n = 2 + round % 38;
        // Weight spreads from "nearly Voronoi" to "many empty cells".
        let w = [0.1, 2.0, 20.0][round % 3];
        let sites = random_sites(&mut rng, n, (0.0, 0.0), (10.0, 10.0), w);
        check(&sites, &q);
    }
}

#[test]
fn clustered_sites_match_the_half_plane_intersection() {
    let mut rng = SplitMix(42);
    let q = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)];
    for _ in 0..20 {
        let mut sites = random_sites(&mut rng, 25, (1.0, 1.0), (1.5, 1.5), 0.01);
        sites.extend(random_sites(&mut rng, 5, (0.0, 0.0), (10.0, 10.0), 1.0));
        check(&sites, &q);
    }
}

#[test]
fn diagrams_in_a_convex_polygon_match_the_half_plane_intersection() {
    let mut rng = SplitMix(7);
    // A convex heptagon (counter-clockwise).
    let q: Vec<(f64, f64)> = (0..7)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / 7.0 + 0.3;
            (3.0 + 2.5 * t.cos(), -1.0 + 2.0 * t.sin())
        })
        .collect();
    for round in 0..30 {
        let n = 1 + round % 20;
        let sites: Vec<_> = random_sites(&mut rng, 4 * n, (0.5, -3.0), (5.5, 1.0), 0.5)
            .into_iter()
            .filter(|&(x, y, _)| {
                (0..7).all(|k| {
                    let a = q[k];
                    let b = q[(k + 1) % 7];
                    cross(a, b, (x, y)) > 0.0
                })
            })
            .take(n)
            .collect();
        if !sites.is_empty() {
            check(&sites, &q);
        }
    }
}
