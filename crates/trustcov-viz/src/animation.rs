//! The animation of cells and robots over a run, as a GIF: frames rendered
//! with the bitmap backend, mapped to one fixed palette, and stored as the
//! difference to the previous frame so that the file stays small.

use crate::colormap::{lighten, viridis, CELL_LIGHTEN};
use crate::figures::{CENTROID, TRAIL, VORONOI};
use std::collections::HashMap;

/// Index of the transparent colour ("unchanged since the previous frame").
const TRANSPARENT: u8 = 255;

/// The frames' palette: the cell colour ramp, greys, the marker colours and a
/// colour cube for everything else (anti-aliased edges and text).
pub struct Palette {
    colors: Vec<[u8; 3]>,
    cache: HashMap<[u8; 3], u8>,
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
            cache: HashMap::new(),
        }
    }

    /// The palette index nearest to `c` (squared RGB distance; ties to the
    /// lower index, so the result is deterministic).
    pub fn index(&mut self, c: [u8; 3]) -> u8 {
        if let Some(&i) = self.cache.get(&c) {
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
        self.cache.insert(c, best.1);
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

/// Encodes RGB frames of size `(w, h)` as a looping GIF; each frame shows for
/// `delay_cs` hundredths of a second, the last one for two seconds.
pub fn encode_gif(
    frames: &[Vec<u8>],
    (w, h): (u32, u32),
    delay_cs: u16,
) -> Result<Vec<u8>, String> {
    let mut palette = Palette::new();
    let mut out = Vec::new();
    {
        let (w16, h16) = (
            u16::try_from(w).map_err(|_| "frame too wide".to_string())?,
            u16::try_from(h).map_err(|_| "frame too tall".to_string())?,
        );
        let mut enc =
            gif::Encoder::new(&mut out, w16, h16, &palette.table()).map_err(|e| e.to_string())?;
        enc.set_repeat(gif::Repeat::Infinite)
            .map_err(|e| e.to_string())?;
        let mut prev: Option<Vec<u8>> = None;
        for (k, rgb) in frames.iter().enumerate() {
            // Long runs of one colour are the rule: remember the last lookup.
            let mut last: Option<([u8; 3], u8)> = None;
            let idx: Vec<u8> = rgb
                .chunks_exact(3)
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
                .collect();
            let mut buffer = idx.clone();
            if let Some(prev) = &prev {
                for (b, p) in buffer.iter_mut().zip(prev) {
                    if *b == *p {
                        *b = TRANSPARENT;
                    }
                }
            }
            let mut frame = gif::Frame::from_indexed_pixels(w16, h16, buffer, Some(TRANSPARENT));
            frame.dispose = gif::DisposalMethod::Keep;
            frame.delay = if k + 1 == frames.len() { 200 } else { delay_cs };
            enc.write_frame(&frame).map_err(|e| e.to_string())?;
            prev = Some(idx);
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
