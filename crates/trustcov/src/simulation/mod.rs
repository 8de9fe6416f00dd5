//! Scenarios, the swarm state, the time step, the integrators, the metrics and
//! the records a run writes.

pub mod records;
