//! What every figure of a run shares: the records read back, the density
//! sampled for the background, and panels and trajectories built from them.

use crate::animation::frame_indices;
use crate::figures::{DensityGrid, Panel};
use crate::scene::{density_field, power_cells};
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

/// The power cells of the robots at `p` with weights `w` that are not
/// `down`, computed without the down ones (whose cells are empty): the
/// partition the living robots had.
pub(crate) fn cells_of_the_living(
    p: &[Vec2],
    w: &[f64],
    env: &trustcov::ConvexPolygon,
    down: &[bool],
) -> Vec<Vec<Vec2>> {
    if !down.contains(&true) {
        return power_cells(p, w, env);
    }
    let up: Vec<usize> = (0..p.len()).filter(|&i| !down[i]).collect();
    let sub_p: Vec<Vec2> = up.iter().map(|&i| p[i]).collect();
    let sub_w: Vec<f64> = up.iter().map(|&i| w[i]).collect();
    let mut cells = vec![Vec::new(); p.len()];
    for (cell, &i) in power_cells(&sub_p, &sub_w, env).into_iter().zip(&up) {
        cells[i] = cell;
    }
    cells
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
        let down = self.down_at(s.t, p.len());
        let cells = cells_of_the_living(&p, &s.w, env, &down);
        let zeros = vec![0.0; p.len()];
        Panel {
            title,
            centroid: s
                .centroid
                .iter()
                .zip(&down)
                .map(|(c, &d)| c.filter(|_| !d).map(Vec2::from))
                .collect(),
            voronoi: voronoi.then(|| cells_of_the_living(&p, &zeros, env, &down)),
            cells,
            p,
            w: s.w.clone(),
            trails,
            raster: false,
            view: None,
            down,
        }
    }

    /// Which of the `n` robots were down at the recorded time `t` (a swarm
    /// run's crashes, from `summary.json`); all false for other runs.
    pub(crate) fn down_at(&self, t: f64, n: usize) -> Vec<bool> {
        let step = crate::data::step_of(t, self.data.summary.dt);
        self.data.downtime.down_at(n, step)
    }

    /// The legend's words for the robots that crashed for good, e.g.
    /// "robot 4 crashed at t = 20 s: no cell after"; `None` when none did.
    pub(crate) fn crash_label(&self) -> Option<String> {
        let crashes = self.data.downtime.crashes();
        if crashes.is_empty() {
            return None;
        }
        let each: Vec<String> = crashes
            .iter()
            .map(|&(i, t)| {
                format!(
                    "robot {} crashed at t = {} s",
                    i + 1,
                    crate::figures::tick(&t)
                )
            })
            .collect();
        Some(format!("{}: no cell after", each.join(", ")))
    }

    /// The panels of a large swarm's snapshot `s`: the whole environment
    /// with the power cells painted as pixels, and a zoom on the
    /// [`ZOOM_ROBOTS`] robots nearest the environment's centre, drawn as
    /// polygons with their robots and centroids. Returns the panels and
    /// the zoom's corners.
    pub(crate) fn raster_panels(&self, title: &str, s: &Snapshot) -> (Panel, Panel, (Vec2, Vec2)) {
        let env = &self.data.environment;
        let p: Vec<Vec2> = s.p.iter().map(|&v| Vec2::from(v)).collect();
        let down = self.down_at(s.t, p.len());
        let cells = cells_of_the_living(&p, &s.w, env, &down);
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
            down: near.iter().map(|&i| down[i]).collect(),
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
            down,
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
