//! Eq. (7) with a sensor health that changes during the run: each listed
//! robot follows a [`HealthSchedule`] (a step from its initial health to a new
//! value at a time, or a linear creep from a time on, bounded below).
//!
//! The schedule is the truth the simulator applies to the swarm state
//! ([`SensorModel::health`]): the robot's readings, the sensing cost and the
//! reported `w - h` all use `h_i(t)`; the controller never sees it, and the
//! trust weights must track it through the readings alone.

use crate::geometry::Vec2;
use crate::io::round_time;
use crate::model::sensor::{Quadratic, SensorContext, SensorModel};

/// How one robot's health changes with time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HealthSchedule {
    /// `h(t) = h0` before `t`, `h` from `t` on.
    Step {
        /// The switching time, seconds.
        t: f64,
        /// The health from then on.
        h: f64,
    },
    /// `h(t) = max(min, h0 + rate (t - from))` from `from` on (`h0` before).
    /// A positive rate is bounded above by nothing; give `min` as the floor
    /// for negative rates.
    Creep {
        /// Health change per second.
        rate: f64,
        /// When the creep starts, seconds.
        from: f64,
        /// The floor of the health.
        min: f64,
    },
}

impl HealthSchedule {
    /// The health at time `t` of a robot whose health was `h0` at the start.
    /// A step takes effect at the first time that is `ts` as the records
    /// write it ([`round_time`]), so that a time `k dt` which floating point
    /// puts just below `ts` (`3 * 0.3 = 0.8999999999999999`) does not switch
    /// one step late.
    pub fn at(&self, h0: f64, t: f64) -> f64 {
        match *self {
            HealthSchedule::Step { t: ts, h } => {
                if t >= ts || round_time(t) >= ts {
                    h
                } else {
                    h0
                }
            }
            HealthSchedule::Creep { rate, from, min } => {
                if t >= from {
                    (h0 + rate * (t - from)).max(min)
                } else {
                    h0
                }
            }
        }
    }
}

/// The quadratic model with per-robot health schedules.
#[derive(Clone, Debug, PartialEq)]
pub struct Drift {
    /// The reading model.
    pub base: Quadratic,
    /// Every robot's initial health (the scenario's `h`).
    pub initial: Vec<f64>,
    /// `(robot, schedule)`: at most one schedule per robot.
    pub schedules: Vec<(usize, HealthSchedule)>,
}

impl SensorModel for Drift {
    /// Eq. (7) with the health the simulator keeps current.
    fn reading(&self, ctx: &SensorContext, q: Vec2) -> f64 {
        self.base.reading(ctx, q)
    }

    fn edge_integral(&self, ctx: &SensorContext, a: Vec2, b: Vec2) -> f64 {
        self.base.edge_integral(ctx, a, b)
    }

    fn consensus_gain(&self) -> f64 {
        self.base.alpha
    }

    /// The base model: the readings are its readings with the context's
    /// health, which the simulator keeps at `h_i(t)`.
    fn as_quadratic(&self) -> Option<Quadratic> {
        Some(self.base)
    }

    fn health(&self, robot: usize, t: f64) -> Option<f64> {
        let h0 = *self.initial.get(robot)?;
        self.schedules
            .iter()
            .find(|(r, _)| *r == robot)
            .map(|(_, s)| s.at(h0, t))
    }
}
