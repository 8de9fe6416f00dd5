//! Figures, animation and a self-contained HTML report for trustcov runs,
//! drawn from an output folder (`summary.json`, `trajectory.csv`,
//! `metrics.csv`).
