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
