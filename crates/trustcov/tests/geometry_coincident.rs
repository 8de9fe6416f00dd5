//! Coincident sites in any number: of the sites at one position the
//! heaviest, then the lowest index, owns the common cell and the others are
//! empty, so the cells tile Q without overlap (hundreds of copies of one
//! site used to give several full cells). Checked in the whole diagram,
//! cold and warm-started, in the cell values and in a run.

mod common;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trustcov::geometry::{
    convex_contains, power_cell_values, power_diagram, power_diagram_warm, PowerDiagram, Site,
};
use trustcov::{ConvexPolygon, Vec2};

fn q() -> ConvexPolygon {
    ConvexPolygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap()
}

/// The owner of each site's position among `sites`, by the rule: the
/// heaviest of the sites there, the lowest index among equals.
fn owners(sites: &[Site]) -> Vec<usize> {
    (0..sites.len())
        .map(|i| {
            (0..sites.len())
                .filter(|&j| sites[j].position == sites[i].position)
                .fold(i, |best, j| {
                    let (b, c) = (sites[best].weight, sites[j].weight);
                    if c > b || (c == b && j < best) {
                        j
                    } else {
                        best
                    }
                })
        })
        .collect()
}

/// The cells tile Q: areas sum to |Q|, and each of 3,000 random points lies
/// in exactly one non-empty cell (points within `1e-9` of a cell's edge
/// counted for either side), the cell of the site of least power distance.
fn assert_tiles(d: &PowerDiagram, sites: &[Site], q: &ConvexPolygon, what: &str) {
    let total: f64 = d.cells().map(|c| c.area()).sum();
    assert!(
        (total - q.area()).abs() < 1e-10 * q.area(),
        "{what}: the areas sum to {total}"
    );
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..3000 {
        let p = Vec2::new(rng.gen_range(0.0..10.0), rng.gen_range(0.0..10.0));
        let inside: Vec<usize> = d
            .cells()
            .filter(|c| !c.is_empty() && convex_contains(c.vertices, p, -1e-9))
            .map(|c| c.site)
            .collect();
        let near: Vec<usize> = d
            .cells()
            .filter(|c| !c.is_empty() && convex_contains(c.vertices, p, 1e-9))
            .map(|c| c.site)
            .collect();
        assert!(
            inside.len() <= 1,
            "{what}: {p:?} lies inside cells {inside:?}"
        );
        assert!(!near.is_empty(), "{what}: {p:?} lies in no cell");
        let least = sites
            .iter()
            .map(|s| s.power_distance(p))
            .fold(f64::INFINITY, f64::min);
        for k in near {
            assert!(
                sites[k].power_distance(p) <= least + 1e-8,
                "{what}: {p:?} in the cell of {k}, not of least power distance"
            );
        }
    }
}

#[test]
fn hundreds_and_thousands_of_copies_of_one_site_give_one_full_cell() {
    let q = q();
    for n in [2, 257, 300, 10_000] {
        let sites = vec![Site::new(Vec2::new(5.0, 5.0), 0.0); n];
        let d = power_diagram(&sites, &q);
        assert!((d.cell(0).area() - 100.0).abs() < 1e-12, "{n} copies");
        let full = d.cells().filter(|c| !c.is_empty()).count();
        assert_eq!(full, 1, "{n} copies: {full} non-empty cells");
        let areas = power_cell_values(&sites, &q, |_, v| v.len());
        assert_eq!(areas.iter().filter(|&&k| k > 0).count(), 1, "{n} copies");
    }
}

/// Random sites in Q and groups of coincident copies of some of them (2,
/// 30, 300 and 1,000 copies, with equal weights or with one copy heavier), the
/// copies' indices spread over the list.
fn mixed(seed: u64, heavier_copy: bool) -> Vec<Site> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut sites: Vec<Site> = (0..200)
        .map(|_| {
            Site::new(
                Vec2::new(rng.gen_range(0.0..10.0), rng.gen_range(0.0..10.0)),
                rng.gen_range(0.0..0.2),
            )
        })
        .collect();
    for (source, copies) in [(5, 2), (60, 30), (120, 300), (150, 1000)] {
        for c in 0..copies {
            let mut copy = sites[source];
            if heavier_copy && c == copies / 2 {
                copy.weight += 0.05;
            }
            let at = rng.gen_range(0..=sites.len());
            sites.insert(at, copy);
        }
    }
    sites
}

#[test]
fn coincident_groups_among_other_sites_follow_the_owner_rule_and_tile_q() {
    let q = q();
    for (seed, heavier_copy) in [(1, false), (2, true)] {
        let sites = mixed(seed, heavier_copy);
        let owner = owners(&sites);
        let cold = power_diagram(&sites, &q);
        // A previous diagram in which the copies' cells were not empty: the
        // sites shuffled.
        let mut shuffled = sites.clone();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for k in (1..shuffled.len()).rev() {
            shuffled.swap(k, rng.gen_range(0..=k));
        }
        let warm = power_diagram_warm(&sites, &q, &power_diagram(&shuffled, &q));
        for (d, what) in [(&cold, "cold"), (&warm, "warm")] {
            for (i, &o) in owner.iter().enumerate() {
                if o != i {
                    assert!(d.cell(i).is_empty(), "{what}: site {i} owned by {o}");
                }
            }
            // No edge leads to an empty cell: the neighbor relation is that
            // of the owners.
            for cell in d.cells() {
                for j in cell.neighbors.sites() {
                    assert_eq!(owner[j], j, "{what}: cell {} has an edge to {j}", cell.site);
                }
            }
            assert_tiles(d, &sites, &q, what);
        }
    }
}

#[test]
fn a_run_with_three_hundred_coincident_robots_counts_q_once() {
    // 300 robots at one point: cost W = the cost of one robot owning Q,
    // 1/2 int_Q |q - p|^2 - w, with p = (5, 5), w = 1, phi = 1:
    // 1/2 (2 * 10 * 1000/12 - 100) = 783.33...
    let positions = vec![[5.0, 5.0]; 300];
    let text = common::box_scenario_text(
        "coincident",
        1,
        [0.0, 0.0, 10.0, 10.0],
        &format!("n = 300\npositions = {positions:?}\nw0 = 1.0\nh = 1.0"),
        "[integration]\ndt = 0.01\nt_end = 0.02\n",
    );
    let setup = trustcov::simulation::Scenario::from_toml_str(&text, "c.toml", None)
        .unwrap()
        .prepare()
        .unwrap();
    let eval = setup.simulator.evaluate(&setup.initial);
    let total: f64 = eval.diagram.cells().map(|c| c.area()).sum();
    assert!((total - 100.0).abs() < 1e-10, "the cells cover {total}");
    let w = eval.cost_w(&setup.initial.weights);
    let truth = 0.5 * (2.0 * 10.0 * 1000.0 / 12.0 - 100.0);
    assert!((w - truth).abs() < 1e-9 * truth, "W = {w}, not {truth}");
}
