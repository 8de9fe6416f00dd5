//! What every figure of a run shares: the records read back, the density
//! sampled for the background, and panels and trajectories built from them.

use crate::animation::frame_indices;
use crate::figures::{DensityGrid, Panel};
use crate::scene::{density_field, power_cells, voronoi_cells};
use crate::{read_run, RunData, VizError};
use std::path::Path;
use trustcov::simulation::records::Snapshot;
use trustcov::Vec2;

/// At most `max` items of `v`, evenly spread, first and last kept.
pub(crate) fn thin<T: Clone>(v: &[T], max: usize) -> Vec<T> {
    frame_indices(v.len(), max)
        .into_iter()
        .map(|i| v[i].clone())
        .collect()
}

/// Everything shared by a run's figures.
pub(crate) struct RunScene {
    pub(crate) data: RunData,
    pub(crate) density: Option<DensityGrid>,
    /// Why the density could not be drawn, when it could not.
    pub(crate) density_note: Option<String>,
}

impl RunScene {
    pub(crate) fn load(dir: &Path) -> Result<RunScene, VizError> {
        let data = read_run(dir)?;
        // The background is an aid, not a record: a density that cannot be
        // rebuilt here (say, a raster file that did not travel with the
        // folder) leaves the background blank and says so in the report.
        let (density, density_note) =
            match density_field(&data.summary.scenario_toml, &data.environment, Some(dir)) {
                Ok(field) => (
                    field.map(|f| DensityGrid::sample(&data.environment, &*f, 72)),
                    None,
                ),
                Err(m) => (None, Some(format!("The density is not shaded: {m}"))),
            };
        Ok(RunScene {
            data,
            density,
            density_note,
        })
    }

    pub(crate) fn snapshot_panel(
        &self,
        title: String,
        s: &Snapshot,
        voronoi: bool,
        trails: Option<Vec<Vec<Vec2>>>,
    ) -> Panel {
        let env = &self.data.environment;
        let p: Vec<Vec2> = s.p.iter().map(|&v| Vec2::from(v)).collect();
        let cells = power_cells(&p, &s.w, env);
        Panel {
            title,
            centroid: s.centroid.iter().map(|c| c.map(Vec2::from)).collect(),
            voronoi: voronoi.then(|| voronoi_cells(&p, env)),
            cells,
            p,
            w: s.w.clone(),
            trails,
        }
    }

    pub(crate) fn trails(&self, upto: usize, max_points: usize) -> Vec<Vec<Vec2>> {
        let frames = &self.data.frames[..=upto.min(self.data.frames.len() - 1)];
        let idx = frame_indices(frames.len(), max_points);
        (0..self.data.summary.n)
            .map(|i| idx.iter().map(|&k| frames[k].p[i]).collect())
            .collect()
    }
}
