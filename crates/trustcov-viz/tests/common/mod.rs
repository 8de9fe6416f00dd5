//! Checks of produced files that do not rely on the code under test.
#![allow(dead_code)]

use std::path::Path;

/// Elements of an XML document (name, attribute text) after checking that
/// tags are balanced and the root is `root`. Panics with a message otherwise.
pub fn xml_elements(text: &str, root: &str) -> Vec<(String, String)> {
    let mut stack: Vec<String> = Vec::new();
    let mut out = Vec::new();
    let mut rest = text;
    let mut saw_root = false;
    while let Some(start) = rest.find('<') {
        let after = &rest[start + 1..];
        if after.starts_with("?") {
            let end = after.find("?>").expect("unterminated <?");
            rest = &after[end + 2..];
            continue;
        }
        if after.starts_with("!--") {
            let end = after.find("-->").expect("unterminated comment");
            rest = &after[end + 3..];
            continue;
        }
        let end = after.find('>').expect("unterminated tag");
        let tag = &after[..end];
        rest = &after[end + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack
                .pop()
                .unwrap_or_else(|| panic!("closing </{name}> without an opening tag"));
            assert_eq!(open, name.trim(), "mismatched tags");
            continue;
        }
        let self_closing = tag.ends_with('/');
        let tag = tag.trim_end_matches('/');
        let name: String = tag
            .split_whitespace()
            .next()
            .expect("empty tag")
            .to_string();
        let attrs = tag[name.len()..].to_string();
        if !saw_root {
            assert_eq!(name, root, "root element");
            saw_root = true;
        } else {
            assert!(!stack.is_empty(), "element <{name}> outside the root");
        }
        out.push((name.clone(), attrs));
        if !self_closing {
            stack.push(name);
        }
    }
    assert!(saw_root, "no root element");
    assert!(stack.is_empty(), "unclosed elements: {stack:?}");
    out
}

/// Number of elements called `name`.
pub fn count(elements: &[(String, String)], name: &str) -> usize {
    elements.iter().filter(|(n, _)| n == name).count()
}

/// The number of points of every `<polyline>`.
pub fn polyline_lengths(elements: &[(String, String)]) -> Vec<usize> {
    elements
        .iter()
        .filter(|(n, _)| n == "polyline")
        .map(|(_, a)| {
            let p = a.split("points=\"").nth(1).expect("points attribute");
            let p = &p[..p.find('"').unwrap()];
            p.split_whitespace().count()
        })
        .collect()
}

/// Decodes a PNG file and returns (width, height, RGB(A) bytes, channels).
pub fn decode_png(path: &Path) -> (u32, u32, Vec<u8>, usize) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    let channels = info.color_type.samples();
    (info.width, info.height, buf, channels)
}

/// Decodes a GIF and returns (width, height, number of frames).
pub fn decode_gif(path: &Path) -> (u16, u16, usize) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.starts_with(b"GIF89a") || bytes.starts_with(b"GIF87a"),
        "not a GIF"
    );
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::Indexed);
    let mut dec = opts.read_info(std::io::Cursor::new(bytes)).unwrap();
    let (w, h) = (dec.width(), dec.height());
    let mut frames = 0;
    while let Some(_f) = dec.read_next_frame().unwrap() {
        frames += 1;
    }
    (w, h, frames)
}

/// How many of the sites own at least one sample point of a fine grid over
/// the box `[0, side]^2` under the power distance `|q - p|^2 - w`: brute force,
/// independent of the power-diagram code.
pub fn owners_by_sampling(p: &[[f64; 2]], w: &[f64], side: f64, res: usize) -> usize {
    let mut owned = vec![false; p.len()];
    for r in 0..res {
        for c in 0..res {
            let q = [
                (c as f64 + 0.5) * side / res as f64,
                (r as f64 + 0.5) * side / res as f64,
            ];
            let mut best = (f64::INFINITY, 0);
            for (i, (pi, wi)) in p.iter().zip(w).enumerate() {
                let d = (q[0] - pi[0]).powi(2) + (q[1] - pi[1]).powi(2) - wi;
                if d < best.0 {
                    best = (d, i);
                }
            }
            owned[best.1] = true;
        }
    }
    owned.iter().filter(|o| **o).count()
}

/// Plot options without the animation (the slow part), otherwise default.
pub fn still_options() -> trustcov_viz::PlotOptions {
    trustcov_viz::PlotOptions {
        animation: false,
        ..trustcov_viz::PlotOptions::default()
    }
}

/// Writes the run fixture `spec` into `dir` and draws its figures and
/// report, without the animation.
pub fn plot_still(dir: &Path, spec: &trustcov_viz::testing::FixtureSpec) {
    trustcov_viz::testing::write_run_fixture(dir, spec).unwrap();
    trustcov_viz::plot_run_with(dir, &still_options()).unwrap();
}

/// Every frame of a GIF file after compositing (as a viewer shows it), as
/// RGB bytes, with the width and height.
pub fn gif_frames_rgb(path: &Path) -> (usize, usize, Vec<Vec<u8>>) {
    let g = trustcov_viz::testing::composite_gif(&std::fs::read(path).unwrap(), 255).unwrap();
    (g.width, g.height, g.frames)
}

/// Viridis at 0, 0.1, ..., 1: the published anchor values of the map
/// (matplotlib's `viridis`), written out here as the specification.
pub const VIRIDIS_ANCHORS: [[f64; 3]; 11] = [
    [68.0, 1.0, 84.0],
    [72.0, 36.0, 117.0],
    [65.0, 68.0, 135.0],
    [53.0, 95.0, 141.0],
    [42.0, 120.0, 142.0],
    [33.0, 145.0, 140.0],
    [34.0, 168.0, 132.0],
    [68.0, 191.0, 112.0],
    [122.0, 209.0, 81.0],
    [189.0, 223.0, 38.0],
    [253.0, 231.0, 37.0],
];

/// The cell colours the README promises: viridis (linear between the
/// anchors) mixed 25 % with white, sampled at `count` points.
pub fn cell_colour_curve(count: usize) -> Vec<[f64; 3]> {
    (0..count)
        .map(|k| {
            let x = k as f64 / (count - 1) as f64 * 10.0;
            let j = (x.floor() as usize).min(9);
            let f = x - j as f64;
            let (a, b) = (VIRIDIS_ANCHORS[j], VIRIDIS_ANCHORS[j + 1]);
            [0, 1, 2].map(|c| {
                let v = a[c] + (b[c] - a[c]) * f;
                v + (255.0 - v) * 0.25
            })
        })
        .collect()
}

/// Euclidean RGB distance.
pub fn rgb_distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
}

/// Distance from `c` to the segment from `a` to `b` (the colours an
/// anti-aliased edge between them can take).
pub fn distance_to_segment(c: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let ab = [0, 1, 2].map(|k| b[k] - a[k]);
    let len2: f64 = ab.iter().map(|v| v * v).sum();
    let t = if len2 == 0.0 {
        0.0
    } else {
        ((0..3).map(|k| (c[k] - a[k]) * ab[k]).sum::<f64>() / len2).clamp(0.0, 1.0)
    };
    rgb_distance(c, [0, 1, 2].map(|k| a[k] + t * ab[k]))
}

/// Distance from `c` to the triangle of colours `p`, `q`, `r`: every blend of
/// the three (a line anti-aliased over an edge between two others).
pub fn distance_to_triangle(c: [f64; 3], p: [f64; 3], q: [f64; 3], r: [f64; 3]) -> f64 {
    // c - p ~ a (q - p) + b (r - p) with a, b >= 0, a + b <= 1 (least squares).
    let sub = |u: [f64; 3], v: [f64; 3]| [0, 1, 2].map(|k| u[k] - v[k]);
    let dot = |u: [f64; 3], v: [f64; 3]| (0..3).map(|k| u[k] * v[k]).sum::<f64>();
    let (u, v, x) = (sub(q, p), sub(r, p), sub(c, p));
    let (uu, uv, vv) = (dot(u, u), dot(u, v), dot(v, v));
    let (xu, xv) = (dot(x, u), dot(x, v));
    let det = uu * vv - uv * uv;
    if det.abs() > 1e-9 * (uu * vv).max(1.0) {
        let a = (xu * vv - xv * uv) / det;
        let b = (xv * uu - xu * uv) / det;
        if a >= 0.0 && b >= 0.0 && a + b <= 1.0 {
            return rgb_distance(c, [0, 1, 2].map(|k| p[k] + a * u[k] + b * v[k]));
        }
    }
    distance_to_segment(c, p, q)
        .min(distance_to_segment(c, q, r))
        .min(distance_to_segment(c, p, r))
}

/// Distance from `c` to the colours of `base` blended with any grey
/// (anti-aliased black or white lines, grey contours or text over it).
pub fn distance_to_greyed(c: [f64; 3], base: [f64; 3]) -> f64 {
    distance_to_triangle(c, base, [0.0; 3], [255.0; 3])
}

/// `#RRGGBB` as RGB.
pub fn parse_hex(s: &str) -> [f64; 3] {
    let s = s.trim_start_matches('#');
    [0, 2, 4].map(|k| u8::from_str_radix(&s[k..k + 2], 16).unwrap() as f64)
}

/// The value of attribute `name` in an element's attribute text.
pub fn attr<'a>(attrs: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = attrs.find(&key)? + key.len();
    Some(&attrs[start..start + attrs[start..].find('"')?])
}
