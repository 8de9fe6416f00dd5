//! The animation of cells and robots over a run, as a GIF: frames rendered
//! with the bitmap backend, mapped to one fixed palette, and stored as the
//! difference to the previous frame so that the file stays small.

use crate::colormap::{lighten, viridis, CELL_LIGHTEN};
use crate::figures::{CENTROID, TRAIL, VORONOI};
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// A multiplicative hash for packed RGB keys (the default SipHash dominates
/// the lookups otherwise).
#[derive(Default)]
struct RgbHasher(u64);

impl Hasher for RgbHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 << 8 | b as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15);
        }
    }
    fn write_u32(&mut self, v: u32) {
        self.0 = (v as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15) >> 20;
    }
}

/// Index of the transparent colour ("unchanged since the previous frame").
const TRANSPARENT: u8 = 255;

/// The frames' palette: the cell colour ramp, greys, the marker colours and a
/// colour cube for everything else (anti-aliased edges and text).
pub struct Palette {
    colors: Vec<[u8; 3]>,
    cache: HashMap<u32, u8, BuildHasherDefault<RgbHasher>>,
}

impl Palette {
    /// The fixed palette (255 colours plus the transparent index 255).
    pub fn new() -> Palette {
        let mut colors: Vec<[u8; 3]> = Vec::with_capacity(256);
        for k in 0..64 {
            let c = lighten(viridis(k as f64 / 63.0), CELL_LIGHTEN);
            colors.push([c.0, c.1, c.2]);
        }
        for k in 0..32u32 {
            let g = (k * 255 / 31) as u8;
            colors.push([g, g, g]);
        }
        for c in [CENTROID, TRAIL, VORONOI] {
            colors.push([c.0, c.1, c.2]);
        }
        let levels = [0u8, 64, 128, 192, 255];
        for r in levels {
            for g in levels {
                for b in levels {
                    colors.push([r, g, b]);
                }
            }
        }
        colors.truncate(255);
        Palette {
            colors,
            cache: HashMap::default(),
        }
    }

    /// The palette index nearest to `c` (squared RGB distance; ties to the
    /// lower index, so the result is deterministic).
    pub fn index(&mut self, c: [u8; 3]) -> u8 {
        let key = (c[0] as u32) << 16 | (c[1] as u32) << 8 | c[2] as u32;
        if let Some(&i) = self.cache.get(&key) {
            return i;
        }
        let mut best = (u32::MAX, 0u8);
        for (i, p) in self.colors.iter().enumerate() {
            let d = (0..3)
                .map(|k| {
                    let e = c[k] as i32 - p[k] as i32;
                    (e * e) as u32
                })
                .sum::<u32>();
            if d < best.0 {
                best = (d, i as u8);
            }
        }
        self.cache.insert(key, best.1);
        best.1
    }

    /// The palette as the GIF's global colour table (256 entries).
    pub fn table(&self) -> Vec<u8> {
        let mut t: Vec<u8> = self.colors.iter().flatten().copied().collect();
        t.resize(256 * 3, 255);
        t
    }
}

impl Default for Palette {
    fn default() -> Self {
        Palette::new()
    }
}

/// Maps an RGB buffer to palette indices.
fn to_indices(rgb: &[u8]) -> Vec<u8> {
    let mut palette = Palette::new();
    // Long runs of one colour are the rule: remember the last lookup.
    let mut last: Option<([u8; 3], u8)> = None;
    rgb.chunks_exact(3)
        .map(|c| {
            let c = [c[0], c[1], c[2]];
            match last {
                Some((lc, li)) if lc == c => li,
                _ => {
                    let i = palette.index(c);
                    last = Some((c, i));
                    i
                }
            }
        })
        .collect()
}

/// Frame `cur` as a GIF frame over `prev`: cropped to the box of changed
/// pixels, unchanged pixels inside it transparent, LZW-compressed.
fn delta_frame(prev: Option<&[u8]>, cur: &[u8], w: usize, h: usize) -> gif::Frame<'static> {
    let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0usize, 0usize);
    match prev {
        None => (x0, y0, x1, y1) = (0, 0, w - 1, h - 1),
        Some(p) => {
            for y in 0..h {
                let row = y * w;
                for x in 0..w {
                    if p[row + x] != cur[row + x] {
                        x0 = x0.min(x);
                        x1 = x1.max(x);
                        y0 = y0.min(y);
                        y1 = y1.max(y);
                    }
                }
            }
        }
    }
    if x0 > x1 {
        // Nothing changed: one transparent pixel.
        (x0, y0, x1, y1) = (0, 0, 0, 0);
    }
    let (bw, bh) = (x1 - x0 + 1, y1 - y0 + 1);
    let mut buf = Vec::with_capacity(bw * bh);
    for y in y0..=y1 {
        for x in x0..=x1 {
            let i = y * w + x;
            let v = cur[i];
            buf.push(match prev {
                Some(p) if p[i] == v => TRANSPARENT,
                _ => v,
            });
        }
    }
    let mut frame = gif::Frame::from_indexed_pixels(bw as u16, bh as u16, buf, Some(TRANSPARENT));
    frame.left = x0 as u16;
    frame.top = y0 as u16;
    frame.dispose = gif::DisposalMethod::Keep;
    frame.make_lzw_pre_encoded();
    frame
}

/// Encodes RGB frames of size `(w, h)` as a looping GIF on one fixed
/// palette; each frame shows for `delay_cs` hundredths of a second, the last
/// one for two seconds. Frames are mapped and compressed in parallel and
/// written in order, so the bytes do not depend on the thread count.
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
    let indexed: Vec<Vec<u8>> = frames.par_iter().map(|f| to_indices(f)).collect();
    let encoded: Vec<gif::Frame<'static>> = (0..indexed.len())
        .into_par_iter()
        .map(|k| {
            let prev = (k > 0).then(|| indexed[k - 1].as_slice());
            let mut f = delta_frame(prev, &indexed[k], wu, hu);
            f.delay = if k + 1 == indexed.len() {
                200
            } else {
                delay_cs
            };
            f
        })
        .collect();
    let palette = Palette::new();
    let mut out = Vec::new();
    {
        let mut enc =
            gif::Encoder::new(&mut out, w16, h16, &palette.table()).map_err(|e| e.to_string())?;
        enc.set_repeat(gif::Repeat::Infinite)
            .map_err(|e| e.to_string())?;
        for f in &encoded {
            enc.write_lzw_pre_encoded_frame(f)
                .map_err(|e| e.to_string())?;
        }
    }
    Ok(out)
}

/// Which of `count` recorded steps become frames: at most `max_frames`,
/// evenly spread, always the first and the last.
pub fn frame_indices(count: usize, max_frames: usize) -> Vec<usize> {
    if count == 0 {
        return Vec::new();
    }
    let m = max_frames.max(2).min(count);
    if m == count {
        return (0..count).collect();
    }
    let mut v: Vec<usize> = (0..m)
        .map(|k| ((k as f64) * (count - 1) as f64 / (m - 1) as f64).round() as usize)
        .collect();
    v.dedup();
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_indices_are_bounded_and_keep_the_ends() {
        for count in [1usize, 2, 5, 99, 100, 101, 1001, 5000] {
            let v = frame_indices(count, 100);
            assert!(v.len() <= 100 && !v.is_empty());
            assert_eq!(v[0], 0);
            assert_eq!(*v.last().unwrap(), count - 1);
            assert!(v.windows(2).all(|p| p[0] < p[1]));
        }
        assert_eq!(frame_indices(7, 100), (0..7).collect::<Vec<_>>());
    }

    #[test]
    fn gif_frames_compose_back_to_the_indexed_frames() {
        // Three frames; decode with compositing and compare to the palette
        // colours of the inputs.
        let (w, h) = (8usize, 5usize);
        let mut frames = Vec::new();
        for k in 0..3u8 {
            let mut f = vec![255u8; w * h * 3];
            for x in 0..(k as usize + 2) {
                let i = (2 * w + x) * 3;
                f[i] = 0;
                f[i + 1] = 0;
                f[i + 2] = 0;
            }
            frames.push(f);
        }
        frames.push(frames[2].clone()); // an unchanged frame
        let bytes = encode_gif(&frames, (w as u32, h as u32), 5).unwrap();
        let mut opts = gif::DecodeOptions::new();
        opts.set_color_output(gif::ColorOutput::RGBA);
        let mut dec = opts.read_info(std::io::Cursor::new(bytes)).unwrap();
        let mut canvas = vec![0u8; w * h * 3];
        let mut k = 0;
        while let Some(f) = dec.read_next_frame().unwrap() {
            for y in 0..f.height as usize {
                for x in 0..f.width as usize {
                    let s = (y * f.width as usize + x) * 4;
                    if f.buffer[s + 3] > 0 {
                        let d = ((y + f.top as usize) * w + x + f.left as usize) * 3;
                        canvas[d..d + 3].copy_from_slice(&f.buffer[s..s + 3]);
                    }
                }
            }
            assert_eq!(canvas, frames[k], "frame {k}");
            k += 1;
        }
        assert_eq!(k, 4);
    }

    #[test]
    fn palette_maps_its_own_colours_to_themselves() {
        let mut p = Palette::new();
        let colours = p.colors.clone();
        for (i, c) in colours.iter().enumerate() {
            let j = p.index(*c) as usize;
            assert_eq!(colours[j], *c, "colour {i}");
        }
        assert!(colours.len() <= 255);
    }
}
