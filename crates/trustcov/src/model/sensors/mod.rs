//! Sensor models beyond the paper's quadratic one (eq. 7), one per file:
//!
//! | model | reading |
//! |---|---|
//! | [`Noisy`] | eq. (7) plus zero-mean Gaussian noise, counter-based (deterministic, thread-independent) |
//! | [`Drift`] | eq. (7) with a per-robot health schedule `h_i(t)` (a step or a linear creep) |
//! | [`Power`] | `-alpha (|q - p|^e - h)`, `e != 2`: the reading difference along a shared edge is not constant |
//!
//! The scenario's `[sensor]` table chooses one
//! ([`crate::simulation::scenario::sensor_spec`]).

pub mod drift;
pub mod noisy;
pub mod power;

pub use drift::{Drift, HealthSchedule};
pub use noisy::{standard_normal, Noisy};
pub use power::Power;
