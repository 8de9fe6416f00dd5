//! What every figure of a run shares: the records read back, the density
//! sampled for the background, and panels and trajectories built from them.

use crate::animation::frame_indices;
use crate::figures::{DensityGrid, Panel};
use crate::scene::{density_field, power_cells, voronoi_cells};
use crate::{read_run, RunData, VizError};
use std::path::Path;
use trustcov::simulation::records::Snapshot;
use trustcov::simulation::Scenario;
use trustcov::Vec2;

/// At most `max` items of `v`, evenly spread, first and last kept.
pub(crate) fn thin<T: Clone>(v: &[T], max: usize) -> Vec<T> {
    frame_indices(v.len(), max)
        .into_iter()
        .map(|i| v[i].clone())
        .collect()
}

/// How many cells the zoom panel of a large swarm's configuration shows.
pub(crate) const ZOOM_ROBOTS: usize = 300;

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
            raster: false,
            view: None,
        }
    }

    /// The panels of a large swarm's snapshot `s`: the whole environment
    /// with the power cells painted as pixels, and a zoom on the
    /// [`ZOOM_ROBOTS`] robots nearest the environment's centre, drawn as
    /// polygons with their robots and centroids. Returns the panels and
    /// the zoom's corners.
    pub(crate) fn raster_panels(&self, title: &str, s: &Snapshot) -> (Panel, Panel, (Vec2, Vec2)) {
        let env = &self.data.environment;
        let p: Vec<Vec2> = s.p.iter().map(|&v| Vec2::from(v)).collect();
        let cells = power_cells(&p, &s.w, env);
        let (lo, hi) = env.bounding_box();
        let centre = (lo + hi) * 0.5;
        let mut near: Vec<usize> = (0..p.len()).collect();
        let k = ZOOM_ROBOTS.min(near.len());
        let d = |i: &usize| (p[*i] - centre).norm_squared();
        near.select_nth_unstable_by(k.saturating_sub(1), |a, b| d(a).total_cmp(&d(b)));
        near.truncate(k);
        near.sort_unstable();
        // The zoom shows the chosen cells whole: its window is their box.
        let (mut zlo, mut zhi) = (centre, centre);
        for &i in &near {
            for v in &cells[i] {
                zlo = Vec2::new(zlo.x.min(v.x), zlo.y.min(v.y));
                zhi = Vec2::new(zhi.x.max(v.x), zhi.y.max(v.y));
            }
        }
        let zoom = Panel {
            title: format!("{title}: zoom on the {k} robots nearest the centre"),
            p: near.iter().map(|&i| p[i]).collect(),
            w: near.iter().map(|&i| s.w[i]).collect(),
            centroid: near
                .iter()
                .map(|&i| s.centroid[i].map(Vec2::from))
                .collect(),
            cells: near.iter().map(|&i| cells[i].clone()).collect(),
            voronoi: None,
            trails: None,
            raster: false,
            view: Some((zlo, zhi)),
        };
        let whole = Panel {
            title: title.to_string(),
            centroid: Vec::new(),
            voronoi: None,
            cells,
            p,
            w: s.w.clone(),
            trails: None,
            raster: true,
            view: None,
        };
        (whole, zoom, (zlo, zhi))
    }

    /// The initial positions and weights of a large run whose summary does
    /// not hold them, rebuilt from the scenario it records (seeded, so the
    /// same state), when that scenario prepares here and agrees with the
    /// recorded robots at t = 0 (`trajectory.csv`); `None` otherwise.
    pub(crate) fn initial_from_scenario(&self) -> Option<Snapshot> {
        let s = &self.data.summary;
        let scenario = Scenario::from_toml_str(
            &s.scenario_toml,
            "summary.json scenario_toml",
            Some(&self.data.dir),
        )
        .ok()?;
        let init = scenario.prepare().ok()?.initial;
        if init.len() != s.n {
            return None;
        }
        if let Some(f0) = self.data.frames.first() {
            let agree = self
                .data
                .robots
                .iter()
                .enumerate()
                .all(|(k, &i)| init.positions[i] == f0.p[k] && init.weights[i] == f0.w[k]);
            if f0.t != s.initial.t || !agree {
                return None;
            }
        }
        Some(Snapshot {
            t: s.initial.t,
            p: init.positions.iter().map(|p| p.to_array()).collect(),
            w: init.weights,
            h: Vec::new(),
            w_minus_h: Vec::new(),
            mass: Vec::new(),
            area: Vec::new(),
            centroid: vec![None; s.n],
            robots_file: None,
        })
    }

    /// The path of each recorded robot ([`RunData::robots`](crate::RunData))
    /// up to frame `upto`, at most `max_points` points each.
    pub(crate) fn trails(&self, upto: usize, max_points: usize) -> Vec<Vec<Vec2>> {
        let Some(last) = self.data.frames.len().checked_sub(1) else {
            return Vec::new();
        };
        let frames = &self.data.frames[..=upto.min(last)];
        let idx = frame_indices(frames.len(), max_points);
        (0..self.data.robots.len())
            .map(|i| idx.iter().map(|&k| frames[k].p[i]).collect())
            .collect()
    }
}
