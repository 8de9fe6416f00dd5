//! What the warm start gives: the power diagram of n sites moved by a small
//! step, computed cold (`power_diagram`) and warm-started from the diagram
//! before the step (`power_diagram_warm`), and H's Voronoi cells cold
//! (`cost_h`) and warm-started from the power diagram (`cost_h_warm`), in
//! process CPU seconds (all threads summed, `/proc/self/stat`) per diagram,
//! so that the figures mean something on a shared machine.
//!
//! ```text
//! cargo run --release -p trustcov --example warm_start -- N [REPEATS] [uniform|clustered] [unweighted]
//! ```
//!
//! Sites as in the `pipeline` bench and the `random_diagram` example (unit
//! square, seed 7, weights uniform in [0, 0.5/n]; clustered: 90% in a
//! Gaussian blob of sigma 0.02), then every site moved by up to 1e-3 of the
//! mean spacing in each coordinate (a simulator step) and its weight by up to
//! 1e-3 of the mean cell area.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use trustcov::density::Uniform;
use trustcov::geometry::{
    power_diagram, power_diagram_warm_with_stats, power_diagram_with_stats, Site,
};
use trustcov::model::cost::cost_h_warm;
use trustcov::model::cost_h;
use trustcov::{ConvexPolygon, Vec2};

// The allocator of the `trustcov` binary, so that the figures are the CLI's.
mod common;

#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// CPU seconds per call of `f`, over `repeats` calls.
use common::cpu_seconds;

fn per_call<T>(repeats: usize, mut f: impl FnMut() -> T) -> (T, f64) {
    let c0 = cpu_seconds();
    let mut out = f();
    for _ in 1..repeats {
        out = f();
    }
    (out, (cpu_seconds() - c0) / repeats as f64)
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let repeats: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(5);
    let clustered = args.next().as_deref() == Some("clustered");
    let weighted = args.next().as_deref() != Some("unweighted");
    let q = ConvexPolygon::rectangle(0.0, 0.0, 1.0, 1.0).expect("unit square");
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let before = common::random_sites(n, clustered, weighted, &mut rng);
    let step = 1e-3 / (n as f64).sqrt();
    let after: Vec<Site> = before
        .iter()
        .map(|s| {
            let p =
                s.position + Vec2::new(rng.gen_range(-step..=step), rng.gen_range(-step..=step));
            let dw = rng.gen_range(-1.0..=1.0) * 1e-3 / n as f64;
            let w = if weighted { s.weight + dw } else { 0.0 };
            Site::new(Vec2::new(p.x.clamp(0.0, 1.0), p.y.clamp(0.0, 1.0)), w)
        })
        .collect();
    let previous = power_diagram(&before, &q);
    let ((cold, cold_work), t_cold) = per_call(repeats, || power_diagram_with_stats(&after, &q));
    let ((warm, warm_work), t_warm) = per_call(repeats, || {
        power_diagram_warm_with_stats(&after, &q, &previous)
    });
    let same = cold.cells().zip(warm.cells()).all(|(a, b)| {
        a.vertices.len() == b.vertices.len()
            && a.neighbors
                .iter()
                .map(|e| e.site)
                .collect::<std::collections::BTreeSet<_>>()
                == b.neighbors.iter().map(|e| e.site).collect()
    });
    let bitwise = cold
        .cells()
        .zip(warm.cells())
        .filter(|(a, b)| a.vertices == b.vertices)
        .count();
    let positions: Vec<Vec2> = after.iter().map(|s| s.position).collect();
    let density = Uniform::default();
    let (h_cold, th_cold) = per_call(repeats, || cost_h(&positions, &q, &density));
    let (h_warm, th_warm) = per_call(repeats, || cost_h_warm(&positions, &q, &density, &warm));
    println!(
        "n = {n} {}: CPU s per diagram cold {t_cold:.4}, warm {t_warm:.4} ({:.2}x); \
         candidates per cell cold {:.1}, warm {:.1}; same neighbor sets: {same}; \
         {bitwise} of {n} cells bit for bit",
        match (clustered, weighted) {
            (false, true) => "uniform",
            (true, true) => "clustered",
            (false, false) => "uniform, unweighted",
            (true, false) => "clustered, unweighted",
        },
        t_cold / t_warm,
        cold_work.candidates_examined as f64 / n as f64,
        warm_work.candidates_examined as f64 / n as f64,
    );
    println!(
        "  cost H: cold {th_cold:.4}, warm from the power diagram {th_warm:.4} ({:.2}x); \
         relative difference {:.1e}",
        th_cold / th_warm,
        ((h_cold - h_warm) / h_cold).abs()
    );
}
