//! The trustcov side of the peer benchmark: the power diagram (eq. 1) with
//! every cell's neighbor edges, then the mass and centroid of every cell under
//! the uniform density, timed on sites already in memory.

use crate::memory::{cpu_s, vm_mib};
use std::time::Instant;
use trustcov::density::{Density, Uniform};
use trustcov::geometry::{power_diagram_with_values, PowerDiagram, Site};
use trustcov::{ConvexPolygon, Vec2};

/// The diagram and, per cell, its mass and centroid (None for an empty
/// cell), each computed right after its cell (`power_diagram_with_values`).
pub fn diagram_and_moments(
    sites: &[Site],
    q: &ConvexPolygon,
) -> (PowerDiagram, Vec<(f64, Option<Vec2>)>) {
    let density = Uniform::default();
    power_diagram_with_values(sites, q, |i, vertices| {
        let m = density.moments(vertices, sites[i].position);
        (m.mass, m.centroid(sites[i].position))
    })
}

/// Times [`diagram_and_moments`] `repeats` times on the unit square and
/// returns one JSON line: every run's seconds, the best (wall and CPU, all
/// threads), memory before and at
/// the peak, and checks (non-empty cells, neighbor edges, total mass).
/// Dropping the result is outside the timed region (as for every peer).
pub fn time(sites: &[Site], repeats: usize) -> serde_json::Value {
    let q = ConvexPolygon::rectangle(0.0, 0.0, 1.0, 1.0).expect("unit square");
    let rss_before = vm_mib("VmRSS");
    let mut runs = Vec::with_capacity(repeats);
    let mut cpu = Vec::with_capacity(repeats);
    let mut checks = (0usize, 0usize, 0.0f64);
    for _ in 0..repeats.max(1) {
        let cpu_start = cpu_s();
        let start = Instant::now();
        let (diagram, moments) = diagram_and_moments(sites, &q);
        runs.push(start.elapsed().as_secs_f64());
        cpu.push(cpu_s() - cpu_start);
        checks = (
            diagram.len() - diagram.empty_cell_count(),
            diagram.cells().map(|c| c.neighbors.len()).sum(),
            moments.iter().map(|m| m.0).sum(),
        );
        drop((diagram, moments));
    }
    let best = runs.iter().copied().fold(f64::INFINITY, f64::min);
    serde_json::json!({
        "peer": "trustcov",
        "threads": rayon::current_num_threads(),
        "n": sites.len(),
        "best_s": best,
        "runs_s": runs,
        "best_cpu_s": cpu.iter().copied().fold(f64::INFINITY, f64::min),
        "rss_before_mib": rss_before,
        "peak_mib": vm_mib("VmHWM"),
        "nonempty_cells": checks.0,
        "neighbor_edges": checks.1,
        "total_mass": checks.2,
    })
}
