//! The colours of the figures and the animation: cells keep the colour
//! map's colours (so they read on the colour bar), and the animation's
//! frames hold only those, the background, the density contours' greys and
//! the markers, each possibly darkened by anti-aliased black text or edges.

mod common;

use common::*;
use std::collections::HashMap;
use std::path::Path;
use trustcov_viz::testing::{write_run_fixture, FixtureSpec};
use trustcov_viz::{plot_run_with, PlotOptions};

/// Scenario C's density: two Gaussians on a floor.
const PAPER_C_DENSITY: &str = "[density]\nkind = \"gaussian-mixture\"\nfloor = 0.05\ncomponents = [ { mean = [7.5, 7.5], sigma = 1.5 }, { mean = [2.5, 2.5], sigma = 1.5 } ]\n";

/// Centroid crosses and trajectories, as the README describes them.
const CENTROID_RED: [f64; 3] = [214.0, 39.0, 40.0];
const TRAIL_GREY: [f64; 3] = [85.0, 85.0, 85.0];

fn spec(n: usize, steps: usize, density: &str) -> FixtureSpec {
    let mut s = FixtureSpec::paper_a_like(n, steps);
    s.t_end = 20.0;
    s.gain = 0.4;
    s.trust_rate = 0.3;
    // Spread weights so that the cells take many colours of the map.
    s.h = (0..n).map(|i| 0.2 + 0.8 * i as f64 / n as f64).collect();
    s.density_toml = density.into();
    s
}

/// How far `c` is from every colour a frame may hold: a cell colour or a
/// marker colour, blended with a grey (white or black lines, grey contours,
/// anti-aliased text), or a marker blended with a cell colour and black (a
/// centroid cross or a trajectory over a cell, next to a robot's disc).
fn off_palette(c: [f64; 3], curve: &[[f64; 3]]) -> f64 {
    let markers = [CENTROID_RED, TRAIL_GREY];
    let greyed = curve
        .iter()
        .chain(markers.iter())
        .map(|&b| distance_to_greyed(c, b));
    let over_cells = curve
        .iter()
        .flat_map(|&b| markers.map(|m| distance_to_triangle(c, m, b, [0.0; 3])));
    greyed.chain(over_cells).fold(f64::INFINITY, f64::min)
}

/// Per distinct colour of the animation: (pixel count, distance off the
/// allowed colours, distance to the nearest cell colour).
fn animation_colours(dir: &Path) -> Vec<(usize, f64, f64, [f64; 3])> {
    let (_, _, frames) = gif_frames_rgb(&dir.join("animation.gif"));
    assert!(frames.len() >= 2);
    let mut counts: HashMap<[u8; 3], usize> = HashMap::new();
    for f in &frames {
        for p in f.chunks_exact(3) {
            *counts.entry([p[0], p[1], p[2]]).or_default() += 1;
        }
    }
    let curve = cell_colour_curve(2001);
    let coarse = cell_colour_curve(401);
    counts
        .into_iter()
        .map(|(c, k)| {
            let c = c.map(|v| v as f64);
            let to_cell = curve
                .iter()
                .map(|&b| rgb_distance(c, b))
                .fold(f64::INFINITY, f64::min);
            (k, off_palette(c, &coarse), to_cell, c)
        })
        .collect()
}

fn check_animation(n: usize, steps: usize, density: &str, tolerance: f64) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    write_run_fixture(dir, &spec(n, steps, density)).unwrap();
    plot_run_with(
        dir,
        &PlotOptions {
            max_frames: 5,
            ..PlotOptions::default()
        },
    )
    .unwrap();
    let colours = animation_colours(dir);
    let total: usize = colours.iter().map(|c| c.0).sum();
    let worst = colours.iter().map(|c| c.1).fold(0.0, f64::max);
    assert!(
        worst <= tolerance,
        "{n} robots: a colour {worst:.1} away from every allowed colour"
    );
    // The cells are drawn in the colour map's own colours (within the
    // quantization), not greyed: they cover a good part of every frame.
    let on_map: usize = colours.iter().filter(|c| c.2 <= 4.0).map(|c| c.0).sum();
    assert!(
        on_map as f64 > 0.4 * total as f64,
        "{n} robots: only {on_map} of {total} pixels in cell colours"
    );
}

#[test]
fn animation_frames_keep_the_colour_map_over_a_shaded_density() {
    // Ten robots: few colours per frame, stored exactly.
    check_animation(10, 12, PAPER_C_DENSITY, 6.0);
}

#[test]
fn animation_frames_of_a_large_swarm_keep_the_colour_map() {
    // 300 robots: more colours than a palette holds, quantized per frame.
    check_animation(300, 3, PAPER_C_DENSITY, 12.0);
}

#[test]
fn cells_are_filled_opaque_with_colour_bar_colours_even_with_a_density() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    plot_still(dir, &spec(8, 6, PAPER_C_DENSITY));
    let text = std::fs::read_to_string(dir.join("configuration.svg")).unwrap();
    let elements = xml_elements(&text, "svg");
    let curve = cell_colour_curve(2001);
    let polygons: Vec<&String> = elements
        .iter()
        .filter(|(n, _)| n == "polygon")
        .map(|(_, a)| a)
        .collect();
    assert_eq!(polygons.len(), 16, "8 cells in each of two panels");
    for a in polygons {
        let opacity: f64 = attr(a, "opacity").unwrap_or("1").parse().unwrap();
        assert_eq!(opacity, 1.0, "cells are not blended with anything: {a}");
        let fill = parse_hex(attr(a, "fill").unwrap());
        let d = curve
            .iter()
            .map(|&b| rgb_distance(fill, b))
            .fold(f64::INFINITY, f64::min);
        assert!(d <= 2.0, "fill {fill:?} is {d:.1} off the colour map");
    }
    // The density is there, as contour lines (polylines beyond the axes,
    // cell edges and trajectories of the uniform case).
    let lines = |d: &Path| count(&svg_elements(d), "polyline");
    let flat = tmp.path().join("flat");
    plot_still(&flat, &spec(8, 6, "[density]\nkind = \"uniform\"\n"));
    assert!(
        lines(dir) >= lines(&flat) + 2 * 2 * 5 * 2,
        "two panels x five levels x two Gaussians x (casing + line)"
    );
}

fn svg_elements(dir: &Path) -> Vec<(String, String)> {
    xml_elements(
        &std::fs::read_to_string(dir.join("configuration.svg")).unwrap(),
        "svg",
    )
}
