//! Encoding RGB frames as a GIF whose colours are the frames' own: each frame
//! is stored as its difference to the previous one (the box of changed
//! pixels, unchanged pixels transparent) with a palette of its own. When at
//! most 255 colours changed, the palette is exactly those colours. Otherwise
//! it holds the most frequent colours exactly (the flat areas: cells,
//! background, contours, markers) and, for the rare rest (anti-aliased edges
//! and text), colours learned from them by NeuQuant (Dekker's neural
//! quantizer, as in the gif crate); each rare colour takes the nearest entry
//! of the whole palette. A fixed palette cannot hold the colour map, the
//! density contours and the anti-aliased text at once.

use color_quant::NeuQuant;
use std::collections::HashMap;

/// Palette index of "unchanged since the previous frame".
const TRANSPARENT: u8 = 255;
/// Colours a frame's palette can hold besides the transparent index.
const COLORS: usize = 255;
/// When a frame has more colours than its palette holds, at least this many
/// palette entries are learned from its rare colours; the others are its
/// most frequent colours, kept exactly.
const LEARNED: usize = 64;
/// A colour covering at least this many pixels is a flat area's, kept
/// exactly when there is room.
const FLAT: usize = 4;
/// NeuQuant's sampling factor: 1 learns from every pixel, 30 from every
/// 30th.
const NEUQUANT_SAMPLING: i32 = 1;

/// A frame's palette and the index of each of its colours.
struct Quantizer {
    palette: Vec<[u8; 3]>,
    index: HashMap<[u8; 3], u8>,
}

impl Quantizer {
    /// The palette for the RGB `pixels` (deterministic: ties in frequency
    /// are broken by colour).
    fn new(pixels: &[[u8; 3]]) -> Quantizer {
        let mut counts: HashMap<[u8; 3], usize> = HashMap::new();
        for &c in pixels {
            *counts.entry(c).or_default() += 1;
        }
        let mut by_count: Vec<([u8; 3], usize)> = counts.into_iter().collect();
        by_count.sort_unstable_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        let exact = if by_count.len() <= COLORS {
            by_count.len()
        } else {
            by_count
                .iter()
                .take(COLORS - LEARNED)
                .take_while(|e| e.1 >= FLAT)
                .count()
        };
        let mut palette: Vec<[u8; 3]> = by_count[..exact].iter().map(|e| e.0).collect();
        let mut index: HashMap<[u8; 3], u8> = palette
            .iter()
            .enumerate()
            .map(|(i, &c)| (c, i as u8))
            .collect();
        let rare = &by_count[exact..];
        if !rare.is_empty() {
            let rgba: Vec<u8> = rare
                .iter()
                .flat_map(|&(c, k)| std::iter::repeat([c[0], c[1], c[2], 255]).take(k))
                .flatten()
                .collect();
            let nq = NeuQuant::new(NEUQUANT_SAMPLING, COLORS - exact, &rgba);
            palette.extend(
                nq.color_map_rgb()
                    .chunks_exact(3)
                    .map(|c| [c[0], c[1], c[2]]),
            );
            for &(c, _) in rare {
                index.insert(c, nearest(&palette, c));
            }
        }
        Quantizer { palette, index }
    }

    /// The colour table, 256 entries (the last one is the transparent index).
    fn table(&self) -> Vec<u8> {
        let mut t: Vec<u8> = self.palette.iter().flatten().copied().collect();
        t.resize(256 * 3, 0);
        t
    }
}

/// The index of the palette entry nearest to `c` (squared RGB distance, ties
/// to the lower index).
fn nearest(palette: &[[u8; 3]], c: [u8; 3]) -> u8 {
    let d = |p: &[u8; 3]| {
        (0..3)
            .map(|k| (p[k] as i32 - c[k] as i32).pow(2))
            .sum::<i32>()
    };
    let mut best = (i32::MAX, 0u8);
    for (i, p) in palette.iter().enumerate() {
        if d(p) < best.0 {
            best = (d(p), i as u8);
        }
    }
    best.1
}

/// The RGB frame `cur` as a GIF frame over `prev`: cropped to the box of
/// pixels that differ from `prev`, the others transparent, with a palette of
/// the colours that changed.
fn delta_frame(prev: Option<&[u8]>, cur: &[u8], w: usize, h: usize) -> gif::Frame<'static> {
    let px = |buf: &[u8], i: usize| [buf[3 * i], buf[3 * i + 1], buf[3 * i + 2]];
    let changed = |i: usize| prev.map_or(true, |p| px(p, i) != px(cur, i));
    let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0usize, 0usize);
    for y in 0..h {
        for x in 0..w {
            if changed(y * w + x) {
                (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
            }
        }
    }
    if x0 > x1 {
        // Nothing changed: one transparent pixel.
        let mut f = gif::Frame::from_indexed_pixels(1, 1, vec![TRANSPARENT], Some(TRANSPARENT));
        f.palette = Some(vec![0; 256 * 3]);
        f.dispose = gif::DisposalMethod::Keep;
        f.make_lzw_pre_encoded();
        return f;
    }
    let (bw, bh) = (x1 - x0 + 1, y1 - y0 + 1);
    let boxed = || (y0..=y1).flat_map(move |y| (x0..=x1).map(move |x| y * w + x));
    let colours: Vec<[u8; 3]> = boxed()
        .filter(|&i| changed(i))
        .map(|i| px(cur, i))
        .collect();
    let quantizer = Quantizer::new(&colours);
    let buf: Vec<u8> = boxed()
        .map(|i| {
            if changed(i) {
                quantizer.index[&px(cur, i)]
            } else {
                TRANSPARENT
            }
        })
        .collect();
    let mut frame = gif::Frame::from_indexed_pixels(bw as u16, bh as u16, buf, Some(TRANSPARENT));
    frame.palette = Some(quantizer.table());
    frame.left = x0 as u16;
    frame.top = y0 as u16;
    frame.dispose = gif::DisposalMethod::Keep;
    frame.make_lzw_pre_encoded();
    frame
}

/// Encodes RGB frames of size `(w, h)` as a looping GIF, each frame with its
/// own palette; each frame shows for `delay_cs` hundredths of a second, the
/// last one for two seconds. Frames are quantized and compressed in parallel
/// and written in order, so the bytes do not depend on the thread count.
pub fn encode_gif(
    frames: &[Vec<u8>],
    (w, h): (u32, u32),
    delay_cs: u16,
) -> Result<Vec<u8>, String> {
    use rayon::prelude::*;
    let (w16, h16) = (
        u16::try_from(w).map_err(|_| "frame too wide".to_string())?,
        u16::try_from(h).map_err(|_| "frame too tall".to_string())?,
    );
    let (wu, hu) = (w as usize, h as usize);
    if let Some(bad) = frames.iter().position(|f| f.len() != wu * hu * 3) {
        return Err(format!("frame {bad} has the wrong size"));
    }
    let encoded: Vec<gif::Frame<'static>> = (0..frames.len())
        .into_par_iter()
        .map(|k| {
            let prev = (k > 0).then(|| frames[k - 1].as_slice());
            let mut f = delta_frame(prev, &frames[k], wu, hu);
            f.delay = if k + 1 == frames.len() { 200 } else { delay_cs };
            f
        })
        .collect();
    let mut out = Vec::new();
    {
        // No global colour table: every frame brings its own.
        let mut enc = gif::Encoder::new(&mut out, w16, h16, &[]).map_err(|e| e.to_string())?;
        enc.set_repeat(gif::Repeat::Infinite)
            .map_err(|e| e.to_string())?;
        for f in &encoded {
            enc.write_lzw_pre_encoded_frame(f)
                .map_err(|e| e.to_string())?;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every frame of a GIF after compositing, as RGB.
    fn decode(bytes: &[u8], w: usize, h: usize) -> Vec<Vec<u8>> {
        let g = crate::testing::composite_gif(bytes, 0).unwrap();
        assert_eq!((g.width, g.height), (w, h));
        g.frames
    }

    #[test]
    fn frames_with_few_colours_come_back_exactly() {
        // A black bar growing on white, then an unchanged frame: at most
        // 255 colours per frame, so decoding gives the inputs bit for bit.
        let (w, h) = (8usize, 5usize);
        let mut frames = Vec::new();
        for k in 0..3u8 {
            let mut f = vec![255u8; w * h * 3];
            for x in 0..(k as usize + 2) {
                let i = (2 * w + x) * 3;
                f[i..i + 3].copy_from_slice(&[10 * k, 0, 0]);
            }
            frames.push(f);
        }
        frames.push(frames[2].clone());
        let bytes = encode_gif(&frames, (w as u32, h as u32), 5).unwrap();
        assert_eq!(decode(&bytes, w, h), frames);
    }

    #[test]
    fn with_many_colours_flat_areas_stay_exact_and_the_rest_stays_close() {
        // Four flat blocks (as cells and background are) above a strip of
        // 1024 distinct colours, one pixel each (as anti-aliased edges are):
        // more than a palette holds.
        let (w, h) = (64usize, 64usize);
        let flat = [
            [68u8, 1, 84],
            [253, 231, 37],
            [255, 255, 255],
            [33, 145, 140],
        ];
        let mut f = Vec::with_capacity(w * h * 3);
        for y in 0..h {
            for x in 0..w {
                if y < 48 {
                    f.extend(flat[(y / 24) * 2 + x / 32]);
                } else {
                    let k = (y - 48) * w + x;
                    f.extend([(4 * (k % 64)) as u8, (16 * (k / 64)) as u8, 128]);
                }
            }
        }
        let bytes = encode_gif(std::slice::from_ref(&f), (w as u32, h as u32), 5).unwrap();
        let got = &decode(&bytes, w, h)[0];
        let split = 48 * w * 3;
        assert_eq!(got[..split], f[..split], "flat colours exactly");
        let errors: Vec<f64> = got[split..]
            .chunks(3)
            .zip(f[split..].chunks(3))
            .map(|(a, b)| {
                (0..3)
                    .map(|k| (a[k] as f64 - b[k] as f64).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .collect();
        // The one-pixel colours fill a 256 x 256 square: the old fixed
        // palette (a cube of 5 levels per channel) is 20 off on average
        // there, an even 16 x 16 grid of the 251 learned colours 5.7.
        let mean = errors.iter().sum::<f64>() / errors.len() as f64;
        assert!(mean < 14.0, "mean error {mean}");
    }
}
