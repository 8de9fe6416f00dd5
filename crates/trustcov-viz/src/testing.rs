//! Small synthetic output folders, written through the record types exactly
//! as `trustcov run` and `compare` write them, for tests, benchmarks and
//! demonstrations of the figures without the simulator.
//!
//! The synthetic run is a real, if simplified, coverage run on a uniform
//! density: robots move to the centroids of their power cells (computed with
//! the core's geometry) and each weight relaxes exponentially towards
//! `h_i + c`, so that `w - h` converges to a common value as Theorem 1 says.
//! Costs W, H and S are integrated exactly over the cells; W and S are the
//! core's own `trustcov::model::cost_w` and `sensing_cost` of the cells'
//! moments.

use std::path::Path;
use trustcov::density::{polygon_area_moments, Moments};
use trustcov::model::{cost_w, sensing_cost};
use trustcov::simulation::records::{
    CompareEntry, CompareSummary, MetricsRow, Snapshot, Summary, SummaryMetrics, TrajectoryRow,
};
use trustcov::{ConvexPolygon, Vec2};

use crate::scene::{power_cells, voronoi_cells};

/// What to write.
#[derive(Clone, Debug)]
pub struct FixtureSpec {
    /// Scenario name.
    pub scenario: String,
    /// Law name written in the summary.
    pub law: String,
    /// Side of the square environment `[0, side]^2`.
    pub side: f64,
    /// Initial positions.
    pub p0: Vec<[f64; 2]>,
    /// Initial weights.
    pub w0: Vec<f64>,
    /// Sensor healths.
    pub h: Vec<f64>,
    /// Number of recorded steps after t = 0 (rows per robot = steps + 1).
    pub steps: usize,
    /// End time, seconds.
    pub t_end: f64,
    /// Move-to-centroid gain (0: robots stay put).
    pub gain: f64,
    /// Rate of the weights' relaxation towards `h + offset` (0: fixed weights).
    pub trust_rate: f64,
    /// Common final offset of `w - h`.
    pub offset: f64,
    /// The `[density]` table of the scenario TOML (default uniform).
    pub density_toml: String,
}

impl FixtureSpec {
    /// A scenario-A-like run: `n` robots starting clustered in the lower left
    /// of a 10 x 10 box, equal initial weights, robot 2 (index 1) with health
    /// 0.2, `steps` recorded steps over 100 s.
    pub fn paper_a_like(n: usize, steps: usize) -> FixtureSpec {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let p0 = (0..n)
            .map(|_| [0.5 + 4.0 * next(), 0.5 + 4.0 * next()])
            .collect();
        let mut h = vec![1.0; n];
        if n > 1 {
            h[1] = 0.2;
        }
        FixtureSpec {
            scenario: "fixture-a".into(),
            law: "point".into(),
            side: 10.0,
            p0,
            w0: vec![1.0; n],
            h,
            steps,
            t_end: 100.0,
            gain: 0.15,
            trust_rate: 0.06,
            offset: 0.07,
            density_toml: "[density]\nkind = \"uniform\"\n".into(),
        }
    }

    fn scenario_toml(&self) -> String {
        format!(
            "name = \"{}\"\ndescription = \"Synthetic test run: {} robots in a {}x{} box.\"\n\n{}",
            self.scenario,
            self.p0.len(),
            self.side,
            self.side,
            self.density_toml
        )
    }
}

struct State {
    t: f64,
    p: Vec<Vec2>,
    w: Vec<f64>,
}

struct Measured {
    cells: Vec<Vec<Vec2>>,
    mass: Vec<f64>,
    area: Vec<f64>,
    centroid: Vec<Option<Vec2>>,
    cost_w: f64,
    cost_h: f64,
    sensing: f64,
}

fn measure(s: &State, h: &[f64], env: &ConvexPolygon) -> Measured {
    let cells = power_cells(&s.p, &s.w, env);
    let mut m = Measured {
        cells: Vec::new(),
        mass: vec![],
        area: vec![],
        centroid: vec![],
        cost_w: 0.0,
        cost_h: 0.0,
        sensing: 0.0,
    };
    // Moments of the unit density over each cell about its robot.
    let moments: Vec<Moments> = cells
        .iter()
        .zip(&s.p)
        .map(|(c, &p)| polygon_area_moments(c, p))
        .collect();
    for (mo, &p) in moments.iter().zip(&s.p) {
        m.mass.push(mo.mass);
        m.area.push(mo.mass);
        m.centroid.push(mo.centroid(p));
    }
    m.cost_w = cost_w(&moments, &s.w);
    m.sensing = sensing_cost(&moments, h);
    for (i, c) in voronoi_cells(&s.p, env).iter().enumerate() {
        m.cost_h += 0.5 * polygon_area_moments(c, s.p[i]).second;
    }
    m.cells = cells;
    m
}

fn snapshot(s: &State, h: &[f64], m: &Measured) -> Snapshot {
    Snapshot {
        t: s.t,
        p: s.p.iter().map(|v| [v.x, v.y]).collect(),
        w: s.w.clone(),
        h: h.to_vec(),
        w_minus_h: s.w.iter().zip(h).map(|(w, h)| w - h).collect(),
        mass: m.mass.clone(),
        area: m.area.clone(),
        centroid: m.centroid.iter().map(|c| c.map(|v| [v.x, v.y])).collect(),
        robots_file: None,
    }
}

fn spread(w: &[f64], h: &[f64]) -> f64 {
    let d: Vec<f64> = w.iter().zip(h).map(|(w, h)| w - h).collect();
    d.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - d.iter().cloned().fold(f64::INFINITY, f64::min)
}

/// Writes `summary.json`, `trajectory.csv` and `metrics.csv` of the synthetic
/// run `spec` into `dir` (created if needed).
pub fn write_run_fixture(dir: &Path, spec: &FixtureSpec) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let n = spec.p0.len();
    let env =
        ConvexPolygon::rectangle(0.0, 0.0, spec.side, spec.side).map_err(std::io::Error::other)?;
    let dt = spec.t_end / spec.steps.max(1) as f64;
    let mut s = State {
        t: 0.0,
        p: spec.p0.iter().map(|&v| Vec2::from(v)).collect(),
        w: spec.w0.clone(),
    };
    let target: Vec<f64> = {
        // w_i -> h_i + c with c chosen so that the mean weight minus the mean
        // health ends at `offset`.
        spec.h.iter().map(|h| h + spec.offset).collect()
    };
    let mut traj = csv::Writer::from_path(dir.join("trajectory.csv"))?;
    let mut metrics = csv::Writer::from_path(dir.join("metrics.csv"))?;
    let mut initial = None;
    let mut first_w = 0.0;
    let mut max_inc: f64 = 0.0;
    let mut prev_w: Option<f64> = None;
    let mut empty_steps = 0u64;
    let mut last = None;
    for step in 0..=spec.steps {
        let m = measure(&s, &spec.h, &env);
        for i in 0..n {
            traj.serialize(TrajectoryRow {
                t: s.t,
                step: step as u64,
                robot: i,
                x: s.p[i].x,
                y: s.p[i].y,
                w: s.w[i],
                h: spec.h[i],
                mass: m.mass[i],
                cx: m.centroid[i].map(|c| c.x),
                cy: m.centroid[i].map(|c| c.y),
            })?;
        }
        let empty = m.cells.iter().filter(|c| c.len() < 3).count();
        if empty > 0 {
            empty_steps += 1;
        }
        let maxd = (0..n)
            .filter_map(|i| m.centroid[i].map(|c| c.distance(s.p[i])))
            .fold(0.0, f64::max);
        metrics.serialize(MetricsRow {
            t: s.t,
            step: step as u64,
            cost_W: m.cost_w,
            cost_H: m.cost_h,
            sensing_cost: m.sensing,
            w_minus_h_spread: spread(&s.w, &spec.h),
            max_centroid_distance: maxd,
            empty_cells: empty,
        })?;
        if let Some(p) = prev_w {
            max_inc = max_inc.max(m.cost_w - p);
        } else {
            first_w = m.cost_w;
        }
        prev_w = Some(m.cost_w);
        if step == 0 {
            initial = Some(snapshot(&s, &spec.h, &m));
        }
        if step == spec.steps {
            last = Some((snapshot(&s, &spec.h, &m), m, maxd));
            break;
        }
        // One explicit Euler step of move-to-centroid and the weight relaxation.
        for (p, c) in s.p.iter_mut().zip(&m.centroid) {
            if let Some(c) = c {
                *p = *p + (*c - *p) * (spec.gain * dt).min(1.0);
            }
        }
        for (w, t) in s.w.iter_mut().zip(&target) {
            *w += (t - *w) * (spec.trust_rate * dt).min(1.0);
        }
        s.t = (step + 1) as f64 * dt;
    }
    traj.flush()?;
    metrics.flush()?;
    let (final_state, m, maxd) = last.expect("the loop ends on the last step");
    let summary = Summary {
        scenario: spec.scenario.clone(),
        n,
        law: spec.law.parse().map_err(std::io::Error::other)?,
        dt,
        t_end: spec.t_end,
        steps: spec.steps as u64,
        initial: initial.expect("step 0 is recorded"),
        metrics: SummaryMetrics {
            cost_W_initial: first_w,
            cost_W_final: m.cost_w,
            cost_W_max_increase: max_inc,
            cost_H_final: m.cost_h,
            sensing_cost_final: m.sensing,
            w_minus_h_spread_final: spread(&final_state.w, &spec.h),
            max_centroid_distance_final: maxd,
            empty_cell_steps: empty_steps,
            converged: maxd < 1e-2,
        },
        final_state,
        environment: env.vertices().iter().map(|v| [v.x, v.y]).collect(),
        scenario_toml: spec.scenario_toml(),
        trustcov_version: String::new(),
        command: String::new(),
        files: Default::default(),
    };
    let json = serde_json::to_string_pretty(&summary).map_err(std::io::Error::other)?;
    std::fs::write(dir.join("summary.json"), json)
}

/// Writes a comparison folder like `trustcov compare`: `point/` (adaptive
/// weights), `fixed/` (weights never change) and `oracle/` (weights equal to
/// the health from the start) runs of `spec`, and `compare.json`.
pub fn write_compare_fixture(dir: &Path, spec: &FixtureSpec) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut runs = Vec::new();
    for law in ["point", "fixed", "oracle"] {
        let mut s = spec.clone();
        s.law = law.into();
        match law {
            "fixed" => s.trust_rate = 0.0,
            "oracle" => {
                s.w0 = s.h.clone();
                s.trust_rate = 0.0;
            }
            _ => {}
        }
        let sub = dir.join(law);
        write_run_fixture(&sub, &s)?;
        let text = std::fs::read_to_string(sub.join("summary.json"))?;
        let summary: Summary = serde_json::from_str(&text).map_err(std::io::Error::other)?;
        runs.push(CompareEntry {
            law: law.into(),
            dir: law.into(),
            sensing_cost_final: summary.metrics.sensing_cost_final,
            cost_W_final: summary.metrics.cost_W_final,
            w_minus_h_spread_final: summary.metrics.w_minus_h_spread_final,
        });
    }
    let cmp = CompareSummary {
        scenario: spec.scenario.clone(),
        runs,
        trustcov_version: String::new(),
        command: String::new(),
        files: Default::default(),
    };
    let json = serde_json::to_string_pretty(&cmp).map_err(std::io::Error::other)?;
    std::fs::write(dir.join("compare.json"), json)
}

/// A decoded GIF animation: its size and every frame after compositing (as a
/// viewer shows it), as RGB bytes row by row.
#[derive(Clone, Debug)]
pub struct GifFrames {
    /// Width, pixels.
    pub width: usize,
    /// Height, pixels.
    pub height: usize,
    /// One `width * height * 3` RGB buffer per frame.
    pub frames: Vec<Vec<u8>>,
}

/// Decodes the GIF `bytes`, drawing each frame over the previous ones
/// (transparent pixels keep what was there; the canvas starts filled with
/// the grey level `background`).
pub fn composite_gif(bytes: &[u8], background: u8) -> Result<GifFrames, gif::DecodingError> {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(std::io::Cursor::new(bytes))?;
    let (w, h) = (dec.width() as usize, dec.height() as usize);
    let mut canvas = vec![background; w * h * 3];
    let mut frames = Vec::new();
    while let Some(f) = dec.read_next_frame()? {
        for y in 0..f.height as usize {
            for x in 0..f.width as usize {
                let s = (y * f.width as usize + x) * 4;
                if f.buffer[s + 3] > 0 {
                    let d = ((y + f.top as usize) * w + x + f.left as usize) * 3;
                    canvas[d..d + 3].copy_from_slice(&f.buffer[s..s + 3]);
                }
            }
        }
        frames.push(canvas.clone());
    }
    Ok(GifFrames {
        width: w,
        height: h,
        frames,
    })
}
