//! The warm-started power diagram (`power_diagram_warm`: last step's
//! neighbors as the first candidates, then completed and certified by the
//! stopping rule) is the cold diagram: for random and clustered sites, moved
//! by small and by large displacements, with weights changed, with sites
//! added and removed, and with a meaningless hint, every cell has exactly
//! the cold cell's neighbors, in the same counter-clockwise order, and its
//! vertices agree to round-off (`1e-12` of Q's diameter).
//!
//! Round-off, not bit for bit: a clip computes its new vertices from the
//! polygon it cuts, so clipping by the same sites in another order (the warm
//! start offers the old neighbors first, the cold search the nearest sites
//! first) can move a vertex by a few units in its last place. The cold
//! diagram is computed independently of the hint, so a warm start that
//! missed a cutting site or kept a wrong one would show as a different
//! neighbor list.

mod common;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trustcov::density::{Density, Uniform};
use trustcov::geometry::{
    power_cell_values_warm, power_diagram, power_diagram_warm, power_diagram_warm_with_stats,
    power_diagram_with_stats, CellRef, PowerDiagram, Site,
};
use trustcov::model::cost_h;
use trustcov::{ConvexPolygon, Vec2};

/// Vertices may differ by this (relative to Q's diameter, here 10).
const ROUND_OFF: f64 = 1e-12;

fn environment() -> ConvexPolygon {
    ConvexPolygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap()
}

/// Where the sites are.
#[derive(Clone, Copy, Debug)]
enum Layout {
    /// Uniform in Q (the bucket grid's case).
    Uniform,
    /// 90% in a Gaussian blob of sigma 0.2 about (3, 6) (the k-d tree's case).
    Clustered,
}

/// `n` sites of `layout` with weights uniform in `[0, spread)` times the
/// mean cell area: the benchmarks' sites (`common::random_sites`, a blob of
/// sigma 0.02 in the unit square) scaled to Q = [0, 10]^2.
fn sites(layout: Layout, n: usize, spread: f64, seed: u64) -> Vec<Site> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let clustered = matches!(layout, Layout::Clustered);
    // random_sites draws weights in [0, 0.5 / n); the mean cell area is 100 / n.
    let weight_scale = spread * 100.0 / 0.5;
    common::random_sites(n, clustered, true, &mut rng)
        .into_iter()
        .map(|s| Site::new(s.position * 10.0, s.weight * weight_scale))
        .collect()
}

/// Every site moved by up to `step` in each coordinate (kept in Q), its
/// weight changed by up to `dw`.
fn moved(sites: &[Site], step: f64, dw: f64, seed: u64) -> Vec<Site> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    sites
        .iter()
        .map(|s| {
            let d = Vec2::new(rng.gen_range(-step..=step), rng.gen_range(-step..=step));
            let p = s.position + d;
            Site::new(
                Vec2::new(p.x.clamp(0.0, 10.0), p.y.clamp(0.0, 10.0)),
                s.weight + rng.gen_range(-dw..=dw),
            )
        })
        .collect()
}

/// The rotation of cell `b`'s vertex list that lines it up with `a`'s, if
/// the two cells have the same neighbors in the same cyclic order and the
/// same vertices to round-off.
fn same_cell(a: CellRef<'_>, b: CellRef<'_>, tol: f64) -> bool {
    let (u, v) = (a.vertices, b.vertices);
    let (na, nb): (Vec<usize>, Vec<usize>) = (
        a.neighbors.iter().map(|e| e.site).collect(),
        b.neighbors.iter().map(|e| e.site).collect(),
    );
    if a.site != b.site || u.len() != v.len() || na.len() != nb.len() {
        return false;
    }
    if u.is_empty() {
        return na.is_empty() && nb.is_empty();
    }
    let rotated_neighbors = (0..nb.len().max(1))
        .any(|shift| (0..na.len()).all(|k| na[k] == nb[(k + shift) % nb.len()]));
    let rotated_vertices = (0..v.len())
        .any(|shift| (0..u.len()).all(|k| u[k].distance(v[(k + shift) % v.len()]) <= tol));
    rotated_neighbors && rotated_vertices
}

/// Asserts that the warm diagram equals the cold one; returns how many
/// cells are equal bit for bit (vertex lists identical).
fn assert_same(cold: &PowerDiagram, warm: &PowerDiagram, what: &str) -> usize {
    let tol = ROUND_OFF * environment().diameter();
    assert_eq!(cold.len(), warm.len(), "{what}");
    for (c, w) in cold.cells().zip(warm.cells()) {
        assert!(
            same_cell(c, w, tol),
            "{what}: cell {} differs\ncold {:?}\nwarm {:?}",
            c.site,
            c,
            w
        );
    }
    cold.cells()
        .zip(warm.cells())
        .filter(|(c, w)| c.vertices == w.vertices)
        .count()
}

#[test]
fn a_moved_diagram_warm_started_from_the_old_one_is_the_cold_diagram() {
    let q = environment();
    for layout in [Layout::Uniform, Layout::Clustered] {
        for spread in [0.0, 0.5, 3.0] {
            let n = 3000;
            let before = sites(layout, n, spread, 11);
            let previous = power_diagram(&before, &q);
            let spacing = (100.0 / n as f64).sqrt();
            // dt-sized moves, moves of half a spacing, and moves of three
            // spacings (most neighbors change).
            for (step, dw) in [
                (1e-4 * spacing, 0.0),
                (0.5 * spacing, 1e-3),
                (3.0 * spacing, 0.0),
            ] {
                let after = moved(&before, step, dw * spacing * spacing, 12);
                let cold = power_diagram(&after, &q);
                let warm = power_diagram_warm(&after, &q, &previous);
                let what = format!("{layout:?}, spread {spread}, step {step}");
                assert_same(&cold, &warm, &what);
            }
        }
    }
}

#[test]
fn the_warm_start_really_starts_from_the_hint() {
    // Not only equal: with the old neighbors first, far fewer candidates
    // are offered (the cold search is not being run behind the scenes).
    let q = environment();
    for layout in [Layout::Uniform, Layout::Clustered] {
        let before = sites(layout, 5000, 0.5, 3);
        let previous = power_diagram(&before, &q);
        let after = moved(&before, 1e-5, 0.0, 4);
        let (cold, cold_work) = power_diagram_with_stats(&after, &q);
        let (warm, warm_work) = power_diagram_warm_with_stats(&after, &q, &previous);
        assert_same(&cold, &warm, &format!("{layout:?}"));
        assert!(
            warm_work.candidates_examined < cold_work.candidates_examined,
            "{layout:?}: warm {warm_work:?}, cold {cold_work:?}"
        );
    }
}

#[test]
fn sites_added_removed_or_renumbered_still_give_the_cold_diagram() {
    let q = environment();
    for layout in [Layout::Uniform, Layout::Clustered] {
        let before = sites(layout, 2000, 0.5, 21);
        let previous = power_diagram(&before, &q);
        let extra = sites(layout, 300, 0.5, 22);
        // New robots at the end: they have no hint and are searched cold.
        let added: Vec<Site> = before.iter().chain(&extra).copied().collect();
        // Robots lost at the end: hints naming them are ignored.
        let truncated = before[..1500].to_vec();
        // A robot lost in the middle: every later index shifts by one, so
        // the hints of half the cells name the wrong sites.
        let mut shifted = before.clone();
        shifted.remove(700);
        // Every index permuted: no hint is right.
        let mut rng = ChaCha8Rng::seed_from_u64(23);
        let mut shuffled = before.clone();
        for k in (1..shuffled.len()).rev() {
            shuffled.swap(k, rng.gen_range(0..=k));
        }
        for (what, now) in [
            ("added", added),
            ("truncated", truncated),
            ("shifted", shifted),
            ("shuffled", shuffled),
        ] {
            let cold = power_diagram(&now, &q);
            let warm = power_diagram_warm(&now, &q, &previous);
            assert_same(&cold, &warm, &format!("{layout:?}, {what}"));
        }
    }
}

#[test]
fn without_a_hint_the_warm_start_is_the_cold_search_bit_for_bit() {
    let q = environment();
    for layout in [Layout::Uniform, Layout::Clustered] {
        let now = sites(layout, 1000, 0.5, 31);
        let cold = power_diagram(&now, &q);
        let warm = power_diagram_warm(&now, &q, &PowerDiagram::default());
        assert_eq!(cold, warm, "{layout:?}");
    }
}

#[test]
fn degenerate_layouts_warm_start_to_the_cold_diagram() {
    let q = environment();
    // A lattice (four cells meeting at every interior vertex), sites in a
    // row and coincident pairs, each moved by nothing and by a little.
    let lattice: Vec<Site> = (0..400)
        .map(|k| {
            let (x, y) = ((k % 20) as f64, (k / 20) as f64);
            Site::new(Vec2::new(0.25 + 0.5 * x, 0.25 + 0.5 * y), 0.0)
        })
        .collect();
    let row: Vec<Site> = (0..300)
        .map(|k| Site::new(Vec2::new(0.01 + k as f64 * 0.033, 5.0), 0.0))
        .collect();
    let mut pairs = sites(Layout::Uniform, 300, 0.0, 41);
    let copies: Vec<Site> = pairs.iter().step_by(3).copied().collect();
    pairs.extend(copies);
    for (what, layout) in [("lattice", lattice), ("row", row), ("pairs", pairs)] {
        let previous = power_diagram(&layout, &q);
        let warm = power_diagram_warm(&layout, &q, &previous);
        assert_same(&previous, &warm, &format!("{what}, unmoved"));
        let shifted: Vec<Site> = layout
            .iter()
            .map(|s| Site::new(s.position + Vec2::new(1e-3, 2e-3), s.weight))
            .collect();
        let cold = power_diagram(&shifted, &q);
        let warm = power_diagram_warm(&shifted, &q, &previous);
        assert_same(&cold, &warm, &format!("{what}, shifted"));
    }
}

#[test]
fn warm_voronoi_cell_values_give_cost_h_to_round_off() {
    // H of the Voronoi cells, each warm-started from the power diagram of
    // the same positions (the simulator's use), against the cold cost_h.
    let q = environment();
    let density = Uniform::default();
    let now = sites(Layout::Uniform, 4000, 0.5, 51);
    let power = power_diagram(&now, &q);
    let positions: Vec<Vec2> = now.iter().map(|s| s.position).collect();
    let voronoi: Vec<Site> = positions.iter().map(|&p| Site::new(p, 0.0)).collect();
    let terms = power_cell_values_warm(&voronoi, &q, &power, |i, vertices| {
        0.5 * density.moments(vertices, positions[i]).second
    });
    let warm: f64 = terms.into_iter().sum();
    let cold = cost_h(&positions, &q, &density);
    assert!((warm - cold).abs() <= 1e-12 * cold, "{warm} vs {cold}");
    // And the cells themselves equal the cold Voronoi cells.
    let cold_cells = power_diagram(&voronoi, &q);
    let vertices = power_cell_values_warm(&voronoi, &q, &power, |_, v| v.to_vec());
    let tol = ROUND_OFF * q.diameter();
    for (c, v) in cold_cells.cells().zip(vertices) {
        let u = &c.vertices;
        assert_eq!(u.len(), v.len());
        assert!(
            u.is_empty()
                || (0..v.len())
                    .any(|s| (0..u.len()).all(|k| u[k].distance(v[(k + s) % v.len()]) <= tol))
        );
    }
}
