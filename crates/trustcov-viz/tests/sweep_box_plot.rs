//! The sweep report's box plot, read back from its SVG and checked against
//! the numbers: box edges at the quartiles, caps at the whisker ends (Tukey,
//! 1.5 IQR), one circle per outlier, everything inside the plotting area,
//! and the configurations named under the axis. Quartiles, whiskers and
//! outliers are computed here by a plain sort, independently of the crate.

use std::collections::BTreeMap;
use std::path::Path;
use trustcov::simulation::sweep::execute::{PlanFile, RunFile};
use trustcov::simulation::sweep::{Merged, RunMetrics};

/// Linear interpolation between order statistics (numpy's default).
fn quartile(sorted: &[f64], p: f64) -> f64 {
    let pos = p * (sorted.len() - 1) as f64;
    let i = pos.floor() as usize;
    let frac = pos - i as f64;
    if i + 1 == sorted.len() {
        sorted[i]
    } else {
        sorted[i] + frac * (sorted[i + 1] - sorted[i])
    }
}

/// (q1, q3, low whisker, high whisker, outliers) by Tukey's rule.
fn tukey(values: &[f64]) -> (f64, f64, f64, f64, Vec<f64>) {
    let mut s = values.to_vec();
    s.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let (q1, q3) = (quartile(&s, 0.25), quartile(&s, 0.75));
    let iqr = q3 - q1;
    let inside: Vec<f64> = s
        .iter()
        .copied()
        .filter(|&x| x >= q1 - 1.5 * iqr && x <= q3 + 1.5 * iqr)
        .collect();
    let low = inside.iter().copied().fold(q1, f64::min);
    let high = inside.iter().copied().fold(q3, f64::max);
    let outliers = s.iter().copied().filter(|&x| x < low || x > high).collect();
    (q1, q3, low, high, outliers)
}

fn metrics(s: f64) -> RunMetrics {
    RunMetrics {
        sensing_cost: s,
        honest_sensing_cost: s,
        cost_w: s,
        spread: 0.01 * s,
        honest_spread: 0.01 * s,
        max_centroid_distance: 0.0,
        empty_cell_steps: 0,
        converged: true,
    }
}

/// A merged sweep: configuration `i` has the sensing costs `samples[i]`.
fn merged(configs: &[(&str, &str)], samples: &[Vec<f64>]) -> Merged {
    let mut runs = Vec::new();
    for ((law, adversary), values) in configs.iter().zip(samples) {
        for (seed, &s) in values.iter().enumerate() {
            let config = BTreeMap::from([
                ("law".to_string(), law.to_string()),
                ("adversary".to_string(), adversary.to_string()),
                ("t_end".to_string(), "10.0".to_string()),
            ]);
            runs.push(RunFile {
                spec_hash: "0".into(),
                index: runs.len(),
                config,
                seed: seed as u64 + 1,
                metrics: metrics(s),
            });
        }
    }
    Merged {
        plan: PlanFile {
            spec_hash: "0".into(),
            total: runs.len(),
            columns: vec!["law".into(), "adversary".into(), "t_end".into()],
            spec: None,
        },
        runs,
    }
}

/// An SVG element: name, attributes, text content.
struct El {
    name: String,
    attrs: BTreeMap<String, String>,
    text: String,
}

fn parse_svg(svg: &str) -> Vec<El> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        let after = &rest[start + 1..];
        let end = after.find('>').unwrap();
        let tag = &after[..end];
        rest = &after[end + 1..];
        if tag.starts_with('/') || tag.starts_with('?') || tag.starts_with('!') {
            continue;
        }
        let tag = tag.trim_end_matches('/');
        let name = tag.split_whitespace().next().unwrap().to_string();
        let mut attrs = BTreeMap::new();
        let mut a = &tag[name.len()..];
        while let Some(eq) = a.find("=\"") {
            let key = a[..eq].trim().to_string();
            let v = &a[eq + 2..];
            let close = v.find('"').unwrap();
            attrs.insert(key, v[..close].to_string());
            a = &v[close + 1..];
        }
        let text = if name == "text" {
            rest[..rest.find("</text>").unwrap()].trim().to_string()
        } else {
            String::new()
        };
        out.push(El { name, attrs, text });
    }
    out
}

fn num(e: &El, key: &str) -> f64 {
    e.attrs[key].parse().unwrap()
}

fn points(e: &El) -> Vec<(f64, f64)> {
    e.attrs["points"]
        .split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect()
}

/// The plotting area (left, right, top, bottom) from the two axis lines.
fn plot_area(els: &[El]) -> (f64, f64, f64, f64) {
    let lines: Vec<Vec<(f64, f64)>> = els
        .iter()
        .filter(|e| e.name == "polyline")
        .map(points)
        .filter(|p| p.len() == 2)
        .collect();
    let y_axis = lines
        .iter()
        .filter(|p| p[0].0 == p[1].0)
        .max_by(|a, b| (a[1].1 - a[0].1).abs().total_cmp(&(b[1].1 - b[0].1).abs()))
        .unwrap();
    let x_axis = lines
        .iter()
        .filter(|p| p[0].1 == p[1].1)
        .max_by(|a, b| (a[1].0 - a[0].0).abs().total_cmp(&(b[1].0 - b[0].0).abs()))
        .unwrap();
    let (top, bottom) = (y_axis[0].1.min(y_axis[1].1), x_axis[0].1);
    (y_axis[0].0, x_axis[0].0.max(x_axis[1].0), top, bottom)
}

/// The map value -> pixel row, fitted to the y tick labels (their text is
/// the value, their `y` the row); checked to be linear within a pixel.
fn y_map(els: &[El], left: f64) -> impl Fn(f64) -> f64 {
    let ticks: Vec<(f64, f64)> = els
        .iter()
        .filter(|e| {
            e.name == "text" && e.attrs.get("text-anchor").map(String::as_str) == Some("end")
        })
        .filter(|e| num(e, "x") < left)
        .map(|e| (e.text.parse::<f64>().unwrap(), num(e, "y")))
        .collect();
    assert!(ticks.len() >= 3, "too few y ticks");
    let (v0, y0) = ticks[0];
    let (v1, y1) = ticks[ticks.len() - 1];
    let slope = (y1 - y0) / (v1 - v0);
    for &(v, y) in &ticks {
        assert!(
            (y0 + slope * (v - v0) - y).abs() <= 1.0,
            "y ticks are not linear"
        );
    }
    move |v| y0 + slope * (v - v0)
}

fn check_box_plot(svg_path: &Path, samples: &[Vec<f64>], names: &[&str]) {
    let svg = std::fs::read_to_string(svg_path).unwrap();
    assert!(!svg.contains("NaN"));
    let els = parse_svg(&svg);
    let (left, right, top, bottom) = plot_area(&els);
    let y = y_map(&els, left);
    let inside = |px: f64, py: f64| {
        px >= left - 0.5 && px <= right + 0.5 && py >= top - 0.5 && py <= bottom + 0.5
    };
    let mut boxes: Vec<&El> = els
        .iter()
        .filter(|e| e.name == "rect" && e.attrs["fill"] == "#A0BEE6")
        .collect();
    boxes.sort_by(|a, b| num(a, "x").total_cmp(&num(b, "x")));
    assert_eq!(boxes.len(), samples.len());
    let circles: Vec<&El> = els.iter().filter(|e| e.name == "circle").collect();
    let total_outliers: usize = samples.iter().map(|s| tukey(s).4.len()).sum();
    assert_eq!(circles.len(), total_outliers, "one circle per outlier");
    let horizontal: Vec<Vec<(f64, f64)>> = els
        .iter()
        .filter(|e| e.name == "polyline")
        .map(points)
        .filter(|p| p.len() == 2 && p[0].1 == p[1].1)
        .collect();
    for ((b, values), name) in boxes.iter().zip(samples).zip(names) {
        let (q1, q3, low, high, outliers) = tukey(values);
        let (bx, by, bw, bh) = (num(b, "x"), num(b, "y"), num(b, "width"), num(b, "height"));
        let centre = bx + bw / 2.0;
        // box edges at the quartiles
        assert!(
            (by - y(q3)).abs() <= 1.0,
            "{name}: box top {by} vs Q3 {q3} at {}",
            y(q3)
        );
        assert!(
            (by + bh - y(q1)).abs() <= 1.0,
            "{name}: box bottom vs Q1 {q1}"
        );
        assert!(
            inside(bx, by) && inside(bx + bw, by + bh),
            "{name}: box outside the axes"
        );
        // caps: the short horizontal lines centred on the box, at the whisker ends
        let mut caps: Vec<f64> = horizontal
            .iter()
            .filter(|p| {
                let (a, z) = (p[0].0.min(p[1].0), p[0].0.max(p[1].0));
                ((a + z) / 2.0 - centre).abs() <= 1.0 && z - a > 0.25 * bw && z - a < 0.75 * bw
            })
            .map(|p| p[0].1)
            .collect();
        caps.sort_by(f64::total_cmp);
        assert_eq!(caps.len(), 2, "{name}: caps {caps:?}");
        assert!(
            (caps[0] - y(high)).abs() <= 1.0,
            "{name}: upper cap vs {high}"
        );
        assert!(
            (caps[1] - y(low)).abs() <= 1.0,
            "{name}: lower cap vs {low}"
        );
        assert!(caps.iter().all(|&c| inside(centre, c)));
        // the whisker ends are never inside the box
        assert!(high >= q3 && low <= q1);
        // outliers: a circle each, at its value, over its box
        let mut mine: Vec<f64> = circles
            .iter()
            .filter(|c| (num(c, "cx") - centre).abs() <= 1.0)
            .map(|c| {
                let (cx, cy, r) = (num(c, "cx"), num(c, "cy"), num(c, "r"));
                assert!(
                    inside(cx, cy - r) && inside(cx, cy + r),
                    "{name}: outlier outside"
                );
                cy
            })
            .collect();
        mine.sort_by(|a, b| b.total_cmp(a));
        assert_eq!(mine.len(), outliers.len(), "{name}: outliers {outliers:?}");
        for (cy, o) in mine.iter().zip(&outliers) {
            assert!((cy - y(*o)).abs() <= 1.0, "{name}: outlier {o}");
        }
        // the name under the axis: its lines, top to bottom
        let mut lines: Vec<(f64, &str)> = els
            .iter()
            .filter(|e| e.name == "text" && num(e, "y") > bottom)
            .filter(|e| (num(e, "x") - centre).abs() <= 1.0)
            .map(|e| (num(e, "y"), e.text.as_str()))
            .collect();
        lines.sort_by(|a, b| a.0.total_cmp(&b.0));
        let shown: Vec<&str> = lines.iter().map(|l| l.1).collect();
        assert_eq!(shown.join(", "), *name);
    }
}

#[test]
fn box_plot_geometry_matches_quartiles_whiskers_and_outliers() {
    let configs = [
        ("point", "none"),
        ("resilient", "none"),
        ("point", "constant"),
        ("resilient", "constant"),
    ];
    let samples = vec![
        vec![38.9, 38.95, 39.0, 38.92, 40.6, 40.5, 38.91, 45.19],
        // Q3 falls between 39 and 40 with nothing up to its fence: the upper
        // whisker has length zero and 40 and 45 are outliers
        vec![39.0, 39.0, 39.0, 39.0, 39.0, 39.0, 40.0, 45.0],
        vec![40.76, 43.0, 43.1, 44.1, 44.2, 46.4, 46.5, 52.30],
        vec![38.8, 39.4, 39.0, 40.1, 39.7, 40.3, 39.9, 39.2],
    ];
    // the tricky sample, by hand: Q1 = 39, Q3 = 39 + 0.25 (40 - 39) = 39.25
    let (q1, q3, low, high, out) = tukey(&samples[1]);
    assert_eq!((q1, q3, low, high), (39.0, 39.25, 39.0, 39.25));
    assert_eq!(out, vec![40.0, 45.0]);
    let tmp = tempfile::tempdir().unwrap();
    let m = merged(&configs, &samples);
    trustcov_viz::sweep_figures::write_sweep_figures(&m, tmp.path()).unwrap();
    let names = [
        "point, none",
        "resilient, none",
        "point, constant",
        "resilient, constant",
    ];
    check_box_plot(&tmp.path().join("sweep_sensing_cost.svg"), &samples, &names);
    let spread: Vec<Vec<f64>> = samples
        .iter()
        .map(|s| s.iter().map(|x| 0.01 * x).collect())
        .collect();
    check_box_plot(&tmp.path().join("sweep_spread.svg"), &spread, &names);
    let report = std::fs::read_to_string(tmp.path().join("report.html")).unwrap();
    assert!(report.contains("1.5 IQR") && report.contains("circles"));
}

#[test]
fn many_long_configuration_names_are_drawn_vertically_under_their_boxes() {
    let laws = ["point", "boundary", "fixed", "oracle", "resilient"];
    let adversaries = ["none", "inflate", "constant", "weight-grab"];
    let configs: Vec<(&str, &str)> = laws
        .iter()
        .flat_map(|l| adversaries.iter().map(move |a| (*l, *a)))
        .collect();
    let samples: Vec<Vec<f64>> = (0..configs.len())
        .map(|i| {
            (0..6)
                .map(|s| 38.0 + i as f64 * 0.1 + (s * s) as f64 * 0.3)
                .collect()
        })
        .collect();
    let tmp = tempfile::tempdir().unwrap();
    trustcov_viz::sweep_figures::write_sweep_figures(&merged(&configs, &samples), tmp.path())
        .unwrap();
    let svg = std::fs::read_to_string(tmp.path().join("sweep_sensing_cost.svg")).unwrap();
    let els = parse_svg(&svg);
    let (_, right, _, bottom) = plot_area(&els);
    let width: f64 = els[0].attrs["width"].parse().unwrap();
    let height: f64 = els[0].attrs["height"].parse().unwrap();
    assert!(right <= width);
    for (law, adversary) in &configs {
        let name = format!("{law}, {adversary}");
        let label = els
            .iter()
            .find(|e| e.name == "text" && e.text == name)
            .unwrap_or_else(|| panic!("no label {name}"));
        assert!(label.attrs["transform"].starts_with("rotate(270"), "{name}");
        // it starts under the axis and, vertical, stays inside the figure
        let y = num(label, "y");
        assert!(
            y > bottom && y + 7.5 * name.len() as f64 <= height,
            "{name}"
        );
    }
}
