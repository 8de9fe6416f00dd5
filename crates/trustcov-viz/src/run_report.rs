//! The report page of a run: scenario, summary table, per-robot table
//! (capped for large swarms) and every figure.

use crate::format::fmt;
use crate::report::{Report, ReportFigure, Table, TableNote};
use crate::run_scene::RunScene;
use trustcov::simulation::records::Summary;

/// Up to this many robots the report lists every robot; beyond, the table is
/// capped at this many rows (the first robots, the last one and the extremes
/// of each column) with a note and links to the files holding every robot.
pub const MAX_ROBOT_ROWS: usize = 40;

/// How many robots from the start of the numbering a capped table keeps.
const FIRST_ROWS: usize = 10;

/// The scenario's `description`, when it has one.
pub(crate) fn scenario_description(toml_text: &str) -> Option<String> {
    let t: toml::Table = toml_text.parse().ok()?;
    t.get("description")
        .and_then(|v| v.as_str())
        .map(str::to_string)
}

/// The report of a run: intro, summary and robot tables, the figures and the
/// scenario TOML.
pub(crate) fn run_report(scene: &RunScene, figures: Vec<ReportFigure>) -> Report {
    let s = &scene.data.summary;
    let m0 = &scene.data.metrics[0];
    let ml = scene.data.metrics.last().expect("metrics are not empty");
    let mut intro = Vec::new();
    if let Some(d) = scenario_description(&s.scenario_toml) {
        intro.push(d);
    }
    if let Some(note) = &scene.density_note {
        intro.push(note.clone());
    }
    intro.push(format!("{} robots, trust law '{}', dt = {} s, t_end = {} s, {} steps. Robots are numbered 1..{} as in the paper (robot index + 1).", s.n, s.law, s.dt, s.t_end, s.steps, s.n));
    let mt = &s.metrics;
    let summary = Table {
        header: vec!["quantity".into(), "initial".into(), "final".into()],
        rows: vec![
            vec![
                "cost W (eq. 4)".into(),
                fmt(mt.cost_W_initial),
                fmt(mt.cost_W_final),
            ],
            vec![
                "cost H (eq. 2)".into(),
                fmt(m0.cost_H),
                fmt(mt.cost_H_final),
            ],
            vec![
                "sensing cost S".into(),
                fmt(m0.sensing_cost),
                fmt(mt.sensing_cost_final),
            ],
            vec![
                "spread of w - h".into(),
                fmt(m0.w_minus_h_spread),
                fmt(mt.w_minus_h_spread_final),
            ],
            vec![
                "max |p_i - C_Wi|".into(),
                fmt(m0.max_centroid_distance),
                fmt(mt.max_centroid_distance_final),
            ],
            vec![
                "empty cells".into(),
                m0.empty_cells.to_string(),
                ml.empty_cells.to_string(),
            ],
            vec![
                "largest single-step increase of W".into(),
                "".into(),
                fmt(mt.cost_W_max_increase),
            ],
            vec![
                "steps with an empty cell".into(),
                "".into(),
                mt.empty_cell_steps.to_string(),
            ],
            vec![
                "converged".into(),
                "".into(),
                mt.convergence_text(scene.data.summary.law),
            ],
        ],
        note: None,
    };
    let robots = robot_table(&scene.data.summary);
    Report {
        title: format!("trustcov run: {}", s.scenario),
        intro,
        tables: vec![("Summary".into(), summary), ("Robots".into(), robots)],
        links: Vec::new(),
        figures,
        scenario_toml: Some(s.scenario_toml.clone()),
        provenance: crate::report::provenance(&s.trustcov_version, &s.command),
    }
}

/// The per-robot table: every robot up to [`MAX_ROBOT_ROWS`] robots;
/// beyond, robots 1..=10, the last robot and, for each column, the robots
/// with its smallest and largest value (a "shown for" column says which), the
/// robots left out summarized in rows of their own.
fn robot_table(s: &Summary) -> Table {
    let (i0, fl) = (&s.initial, &s.final_state);
    // A large run's summary holds no initial state: h is the final one.
    let columns: Vec<(&str, &[f64])> = if i0.has_no_robots() {
        vec![
            ("final h", &fl.h),
            ("final w", &fl.w),
            ("final w - h", &fl.w_minus_h),
            ("final mass", &fl.mass),
            ("final area", &fl.area),
        ]
    } else {
        vec![
            ("h", &i0.h),
            ("initial w", &i0.w),
            ("final w", &fl.w),
            ("final w - h", &fl.w_minus_h),
            ("final mass", &fl.mass),
            ("final area", &fl.area),
        ]
    };
    let mut header = vec!["robot".to_string()];
    header.extend(columns.iter().map(|(name, _)| name.to_string()));
    let row = |i: usize| {
        let mut r = vec![(i + 1).to_string()];
        r.extend(columns.iter().map(|(_, v)| fmt(v[i])));
        r
    };
    let n = s.n;
    if n <= MAX_ROBOT_ROWS {
        return Table {
            header,
            rows: (0..n).map(row).collect(),
            note: None,
        };
    }
    // Why each kept robot is shown.
    let mut reasons: Vec<Vec<String>> = vec![Vec::new(); n];
    for &(name, v) in &columns {
        let order = |a: &usize, b: &usize| v[*a].total_cmp(&v[*b]).then(a.cmp(b));
        let (lo, hi) = (
            (0..n).min_by(order).expect("n > 0"),
            (0..n)
                .max_by(|a, b| order(a, b).then(b.cmp(a)))
                .expect("n > 0"),
        );
        if v[lo] == v[hi] {
            continue; // all equal: no extreme to show
        }
        reasons[lo].push(format!("smallest {name}"));
        reasons[hi].push(format!("largest {name}"));
    }
    let kept: Vec<usize> = (0..n)
        .filter(|&i| i < FIRST_ROWS || i == n - 1 || !reasons[i].is_empty())
        .collect();
    header.push("shown for".into());
    let mut rows = Vec::new();
    let mut next = 0;
    for &i in &kept {
        if i > next {
            rows.push(vec![skipped(next, i - 1)]);
        }
        let mut r = row(i);
        r.push(reasons[i].join(", "));
        rows.push(r);
        next = i + 1;
    }
    let (text, file) = match &fl.robots_file {
        Some(file) => (
            format!("Every robot's final state is in {file}, every recorded step of the recorded robots in trajectory.csv:"),
            file.clone(),
        ),
        None => (
            "Every robot's initial and final state is in summary.json, every recorded step in trajectory.csv:".to_string(),
            "summary.json".to_string(),
        ),
    };
    Table {
        header,
        rows,
        note: Some(TableNote {
            text: format!(
                "{} of {n} robots shown: robots 1-{FIRST_ROWS}, robot {n} and those with the smallest and largest value of each column. {text}",
                kept.len()
            ),
            links: vec![
                (file.clone(), file),
                ("trajectory.csv".into(), "trajectory.csv".into()),
            ],
        }),
    }
}

/// The text of a row standing for robots `a..=b` (0-based) left out.
fn skipped(a: usize, b: usize) -> String {
    if a == b {
        format!("robot {} not shown", a + 1)
    } else {
        format!("robots {}-{} not shown", a + 1, b + 1)
    }
}
