//! The animation of cells and robots over a run: frames rendered with the
//! bitmap backend from at most `max_frames` recorded steps, encoded as a GIF
//! (see `gif_encode`), with frames dropped until the file fits its bound.

use crate::figures::{ConfigurationFigure, Panel};
use crate::gif_encode::encode_gif;
use crate::run_scene::{cells_of_the_living, RunScene};
use crate::{render, ColorScale, VizError, MAX_DETAILED_ROBOTS};

/// Size of a frame in pixels.
pub const FRAME_SIZE: (u32, u32) = (720, 600);

/// The animation GIF of `scene` and its number of frames: at most
/// `max_frames` frames; while the file is larger than `max_bytes`, every
/// other frame is dropped (the first and the last kept), down to two.
pub(crate) fn animate(
    scene: &RunScene,
    max_frames: usize,
    max_bytes: usize,
) -> Result<(Vec<u8>, usize), VizError> {
    let frames = &scene.data.frames;
    let idx = frame_indices(frames.len(), max_frames);
    let scale = ColorScale::spanning(frames.iter().flat_map(|f| f.w.iter().copied()));
    // Frames are independent: render them in parallel, collected in order,
    // so the bytes do not depend on the thread count.
    use rayon::prelude::*;
    let mut rgb_frames = idx
        .par_iter()
        .map(|&k| {
            let f = &frames[k];
            let down = scene.down_at(f.t, f.p.len());
            let panel = Panel {
                title: format!("{}  ·  t = {:.1} s", scene.data.summary.scenario, f.t),
                p: f.p.clone(),
                w: f.w.clone(),
                centroid: f.centroid.clone(),
                cells: cells_of_the_living(&f.p, &f.w, &scene.data.environment, &down),
                voronoi: None,
                trails: (scene.data.summary.n <= MAX_DETAILED_ROBOTS).then(|| scene.trails(k, 200)),
                raster: false,
                view: None,
                down,
            };
            let fig = ConfigurationFigure {
                env: &scene.data.environment,
                density: scene.density.as_ref(),
                panels: vec![panel],
                scale,
                size: FRAME_SIZE,
                text: 0.75,
                legend: false,
                down_label: None,
            };
            render::render_rgb(&fig, 1).map_err(|m| VizError::Render(format!("animation: {m}")))
        })
        .collect::<Result<Vec<_>, VizError>>()?;
    loop {
        // About eight seconds of animation, whatever the number of frames.
        let delay = (800 / rgb_frames.len().max(1)).clamp(4, 50) as u16;
        let gif = encode_gif(&rgb_frames, FRAME_SIZE, delay)
            .map_err(|m| VizError::Render(format!("animation: {m}")))?;
        if gif.len() <= max_bytes || rgb_frames.len() <= 2 {
            return Ok((gif, rgb_frames.len()));
        }
        let last = rgb_frames.len() - 1;
        rgb_frames = rgb_frames
            .into_iter()
            .enumerate()
            .filter(|(k, _)| k % 2 == 0 || *k == last)
            .map(|(_, f)| f)
            .collect();
    }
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
}
