//! Initial positions: random (and its bounded work on slivers), grid,
//! cluster, CSV.

use trustcov::geometry::{hilbert_index, HILBERT_ORDER};
use trustcov::simulation::scenario::placement::{
    uniform_in, REJECTION_MIN_FILL, SPATIAL_NUMBERING_MIN_ROBOTS,
};
use trustcov::simulation::scenario::values::{stream_rng, STREAM_POSITIONS};
use trustcov::simulation::scenario::Positions;
use trustcov::simulation::Scenario;
use trustcov::{ConvexPolygon, Vec2};

fn scenario(n: usize, positions: &str, env: &str) -> String {
    format!(
        "name = \"p\"\nseed = 3\n[environment]\n{env}\n[robots]\nn = {n}\npositions = {positions}\nw0 = 1.0\nh = 1.0\n"
    )
}

fn positions(text: &str) -> Vec<Vec2> {
    Scenario::from_toml_str(text, "test.toml", None)
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
        .prepare()
        .unwrap()
        .initial
        .positions
}

fn err(text: &str) -> String {
    match Scenario::from_toml_str(text, "test.toml", None) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

const BOX: &str = "box = [0.0, 0.0, 4.0, 2.0]";
const TRIANGLE: &str = "polygon = [[0.0, 0.0], [10.0, 3.0], [4.0, 10.0]]";

fn tri() -> ConvexPolygon {
    ConvexPolygon::new(vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(10.0, 3.0),
        Vec2::new(4.0, 10.0),
    ])
    .unwrap()
}

#[test]
fn area_uniform_sampling_on_thin_q_is_uniform() {
    // Fill 44 / 100 < 0.5: the triangle fan is used.
    let q = tri();
    assert!(q.area() < REJECTION_MIN_FILL * 100.0);
    let n = 20_000;
    let s = uniform_in(&q, n, &mut stream_rng(1, 0));
    assert!(s.points.iter().all(|&p| q.contains(p)));
    assert!(s.attempts <= n as u64 + 10, "{}", s.attempts);
    // Mean at the centroid (14/3, 13/3) within 5 standard errors (sd < 3).
    let mean = s.points.iter().fold(Vec2::ZERO, |a, &p| a + p) / n as f64;
    let tol = 5.0 * 3.0 / (n as f64).sqrt();
    assert!(
        (mean - Vec2::new(14.0 / 3.0, 13.0 / 3.0)).norm() < tol,
        "{mean:?}"
    );
    // The sub-triangle cut by the midpoints of two edges from (0,0) holds
    // a quarter of the area, so about a quarter of the points.
    let corner = ConvexPolygon::new(vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(5.0, 1.5),
        Vec2::new(2.0, 5.0),
    ])
    .unwrap();
    let frac = s.points.iter().filter(|&&p| corner.contains(p)).count() as f64 / n as f64;
    assert!(
        (frac - 0.25).abs() < 5.0 * (0.25f64 * 0.75 / n as f64).sqrt(),
        "{frac}"
    );
}

#[test]
fn random_placement_on_a_thin_sliver_takes_bounded_work() {
    // A 1e-6-thin diagonal sliver fills 5e-7 of its box: rejection sampling
    // would take ~2e6 draws per robot.
    let q = ConvexPolygon::new(vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(0.0, 1e-6),
    ])
    .unwrap();
    let n = 1000;
    let s = uniform_in(&q, n, &mut stream_rng(9, 0));
    assert_eq!(s.points.len(), n);
    assert!(s.points.iter().all(|&p| q.contains(p)));
    assert!(s.attempts <= 2 * n as u64, "attempts {}", s.attempts);
    // And through a scenario file, 4e-6 thin (fill 2e-6): a scenario's Q
    // may be at most 1e6 times longer than wide (`MAX_ASPECT_RATIO`).
    let text = scenario(
        200,
        "\"random\"",
        "polygon = [[0.0, 0.0], [1.0, 1.0], [0.0, 0.000004]]",
    );
    assert_eq!(positions(&text).len(), 200);
}

#[test]
fn box_placement_is_rejection_sampling_as_before() {
    // On a box every candidate is accepted: the i-th point is the i-th pair
    // of uniforms of stream 0, the historical placement.
    use rand::Rng;
    let q = ConvexPolygon::rectangle(0.0, 0.0, 4.0, 2.0).unwrap();
    let s = uniform_in(&q, 100, &mut stream_rng(3, 0));
    assert_eq!(s.attempts, 100);
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(3);
    for p in &s.points {
        let (x, y) = (4.0 * rng.gen::<f64>(), 2.0 * rng.gen::<f64>());
        assert_eq!((p.x, p.y), (x, y));
    }
    assert_eq!(positions(&scenario(100, "\"random\"", BOX)), s.points);
}

#[test]
fn a_grid_is_the_cell_centres() {
    // 4 x 2 cells of 1 x 1 over [0,4] x [0,2]: centres (i + 0.5, j + 0.5).
    let p = positions(&scenario(8, "{ grid = [4, 2] }", BOX));
    let expect: Vec<Vec2> = (0..2)
        .flat_map(|j| (0..4).map(move |i| Vec2::new(i as f64 + 0.5, j as f64 + 0.5)))
        .collect();
    assert_eq!(p, expect);
    // "grid" on a square with n = 9: 3 x 3 with spacing 10/3.
    let p = positions(&scenario(9, "\"grid\"", "box = [0.0, 0.0, 10.0, 10.0]"));
    for (k, q) in p.iter().enumerate() {
        let (i, j) = ((k % 3) as f64, (k / 3) as f64);
        let c = Vec2::new(10.0 / 6.0 + i * 10.0 / 3.0, 10.0 / 6.0 + j * 10.0 / 3.0);
        assert!((*q - c).norm() < 1e-12, "{k}: {q:?} vs {c:?}");
    }
    // Fewer robots than cells: the first n in rows from the bottom.
    let p = positions(&scenario(5, "{ grid = [4, 2] }", BOX));
    assert_eq!(p[4], Vec2::new(0.5, 1.5));
    // On a triangle: n points inside, on the lattice of some grid.
    let q = tri();
    for n in [1, 7, 50, 333] {
        let p = positions(&scenario(n, "\"grid\"", TRIANGLE));
        assert_eq!(p.len(), n);
        assert!(p.iter().all(|&x| q.contains(x)));
        let mut distinct = p.clone();
        distinct.dedup();
        assert_eq!(distinct.len(), n);
    }
    let e = err(&scenario(9, "{ grid = [4, 2] }", BOX));
    assert!(
        e.contains("robots.positions") && e.contains("line 7") && e.contains("fewer"),
        "{e}"
    );
    let e = err(&scenario(8, "{ grid = [4, 2, 1] }", BOX));
    assert!(e.contains("grid") && e.contains("line 7"), "{e}");
    let e = err(&scenario(8, "{ grid = [0, 2] }", BOX));
    assert!(
        e.contains("robots.positions") && e.contains("line 7"),
        "{e}"
    );
}

#[test]
fn a_cluster_is_gaussian_around_its_centre_and_inside_q() {
    let n = 4000;
    let text = scenario(
        n,
        "{ cluster = [5.0, 4.0], sigma = 0.5 }",
        "box = [0.0, 0.0, 10.0, 10.0]",
    );
    let p = positions(&text);
    assert_eq!(p, positions(&text), "seeded");
    assert!(p
        .iter()
        .all(|&x| x.x >= 0.0 && x.x <= 10.0 && x.y >= 0.0 && x.y <= 10.0));
    // The mean is the centre within 5 standard errors (sigma / sqrt(n)).
    let mean = p.iter().fold(Vec2::ZERO, |a, &x| a + x) / n as f64;
    let tol = 5.0 * 0.5 / (n as f64).sqrt();
    assert!(
        (mean.x - 5.0).abs() < tol && (mean.y - 4.0).abs() < tol,
        "{mean:?}"
    );
    // Mean squared distance 2 sigma^2 = 0.5 (chi-square with 2 dof, sd 0.5 / sqrt(n) * 2).
    let msd = p
        .iter()
        .map(|&x| (x - Vec2::new(5.0, 4.0)).norm_squared())
        .sum::<f64>()
        / n as f64;
    assert!((msd - 0.5).abs() < 5.0 * 0.5 / (n as f64).sqrt(), "{msd}");
    // Near a wall every robot is still inside.
    let p = positions(&scenario(
        500,
        "{ cluster = [0.1, 0.1], sigma = 1.0 }",
        "box = [0.0, 0.0, 10.0, 10.0]",
    ));
    assert!(p.iter().all(|&x| x.x >= 0.0 && x.y >= 0.0));
    for (bad, what) in [
        ("{ cluster = [20.0, 1.0], sigma = 1.0 }", "outside"),
        ("{ cluster = [1.0, 1.0], sigma = 0.0 }", "positive"),
        ("{ cluster = [1.0, 1.0], sigma = 1e300 }", "at most 1e9"),
        ("{ cluster = [1.0, 1.0] }", "sigma"),
        ("{ cluster = [1.0, 1.0, 3.0], sigma = 1.0 }", "cluster"),
        (
            "{ cluster = [1.0, 1.0], sigma = 1.0, csv = \"a.csv\" }",
            "one of",
        ),
        ("\"everywhere\"", "everywhere"),
    ] {
        let e = err(&scenario(5, bad, BOX));
        assert!(e.contains("line 7") && e.contains(what), "{bad}: {e}");
    }
    // sigma = 1e6 on a thin strip: the draws almost never land inside; an
    // error after a bounded number of draws, not a hang.
    let e = err(&scenario(
        50,
        "{ cluster = [2.0, 0.5], sigma = 1e6 }",
        "box = [0.0, 0.0, 4.0, 1.0]",
    ));
    assert!(e.contains("smaller sigma"), "{e}");
}

#[test]
fn positions_from_a_csv_file_next_to_the_scenario() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("start.csv"),
        "x,y\n1.0, 0.5\n3.5,1.5\n\n2,1\n",
    )
    .unwrap();
    let file = dir.path().join("s.toml");
    std::fs::write(&file, scenario(3, "{ csv = \"start.csv\" }", BOX)).unwrap();
    let s = Scenario::from_file(&file).unwrap();
    assert!(matches!(&s.robots.positions, Positions::Csv(p) if p.is_absolute()));
    let p = s.prepare().unwrap().initial.positions;
    assert_eq!(
        p,
        vec![
            Vec2::new(1.0, 0.5),
            Vec2::new(3.5, 1.5),
            Vec2::new(2.0, 1.0)
        ]
    );
    // Read once: the file can go.
    std::fs::remove_file(dir.path().join("start.csv")).unwrap();
    s.prepare().unwrap();
    let write = |csv: &str, n: usize| {
        std::fs::write(dir.path().join("start.csv"), csv).unwrap();
        std::fs::write(&file, scenario(n, "{ csv = \"start.csv\" }", BOX)).unwrap();
        Scenario::from_file(&file).unwrap_err().to_string()
    };
    let e = write("x,y\n1,1\n9,1\n", 2);
    assert!(
        e.contains("start.csv line 3") && e.contains("outside"),
        "{e}"
    );
    let e = write("x,y\n1,1\n2,1\n", 3);
    assert!(
        e.contains("has 2 positions, expected n = 3") && e.contains("line 7"),
        "{e}"
    );
    let e = write("x,y,w\n1,1,0\n", 1);
    assert!(e.contains("header must be `x,y`"), "{e}");
    let e = write("x,y\n1,1\n2,abc\n", 2);
    assert!(
        e.contains("line 3") && e.contains("abc") && e.contains("robots.positions"),
        "{e}"
    );
    std::fs::remove_file(dir.path().join("start.csv")).unwrap();
    std::fs::write(&file, scenario(1, "{ csv = \"start.csv\" }", BOX)).unwrap();
    let e = Scenario::from_file(&file).unwrap_err();
    assert!(e.to_string().contains("start.csv"), "{e}");
    assert!(
        std::error::Error::source(&e).is_some(),
        "the io::Error is kept"
    );
}

/// The length of the path through `points` in their order.
fn path_length(points: &[Vec2]) -> f64 {
    points.windows(2).map(|w| w[0].distance(w[1])).sum()
}

#[test]
fn from_ten_thousand_robots_the_drawn_points_are_numbered_along_a_hilbert_curve() {
    let n = SPATIAL_NUMBERING_MIN_ROBOTS;
    let q = ConvexPolygon::rectangle(0.0, 0.0, 4.0, 2.0).unwrap();
    let drawn = uniform_in(&q, n, &mut stream_rng(3, STREAM_POSITIONS)).points;
    let numbered = positions(&scenario(n, "\"random\"", BOX));
    // The same points...
    let sorted = |mut p: Vec<Vec2>| {
        p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        p
    };
    assert_eq!(sorted(drawn.clone()), sorted(numbered.clone()));
    // ... in the order of their squares along the curve, which walks from
    // one point to a nearby one: the path through them in robot order is
    // about sqrt(n area) long, against about n times the mean distance
    // between two random points (~1.5) in the order drawn.
    let cells = f64::from((1u32 << HILBERT_ORDER) - 1);
    let (lo, hi) = trustcov::geometry::bounding_box(&numbered);
    let keys: Vec<u64> = numbered
        .iter()
        .map(|p| {
            hilbert_index(
                HILBERT_ORDER,
                ((p.x - lo.x) / (hi.x - lo.x) * cells) as u32,
                ((p.y - lo.y) / (hi.y - lo.y) * cells) as u32,
            )
        })
        .collect();
    assert!(keys.windows(2).all(|w| w[0] <= w[1]));
    assert!(path_length(&drawn) > 0.5 * n as f64);
    assert!(path_length(&numbered) < 3.0 * (n as f64 * 8.0).sqrt());
    // A cluster is numbered the same way.
    let cluster = positions(&scenario(n, "{ cluster = [2.0, 1.0], sigma = 0.5 }", BOX));
    assert!(path_length(&cluster) < 3.0 * (n as f64 * 8.0).sqrt());
}

#[test]
fn below_ten_thousand_robots_the_points_keep_the_order_drawn() {
    let n = SPATIAL_NUMBERING_MIN_ROBOTS - 1;
    let q = ConvexPolygon::rectangle(0.0, 0.0, 4.0, 2.0).unwrap();
    let drawn = uniform_in(&q, n, &mut stream_rng(3, STREAM_POSITIONS)).points;
    assert_eq!(positions(&scenario(n, "\"random\"", BOX)), drawn);
}
