//! # trustcov
//!
//! Multi-robot sensor coverage with adaptive inter-robot trust, after
//! Pierson & Schwager, *Adaptive Inter-Robot Trust for Robust Multi-Robot
//! Sensor Coverage*.
//!
//! Data flows one way through the layers of this crate:
//!
//! | module | holds |
//! |---|---|
//! | [`geometry`] | 2-D vectors, convex polygons, half-plane clipping, power cells (eq. 1), the spatial index and the whole power diagram |
//! | [`density`] | importance densities phi (uniform, Gaussian mixture, raster) and their exact moments over convex polygons |
//! | [`model`] | sensor models gamma (eq. 7), the position law (eq. 8), the trust laws (eqs. 9 and 14) and the costs (eqs. 2 and 4) |
//! | [`io`] | sites from CSV, diagrams as JSON and GeoJSON, atomic file writes |
//! | [`simulation`] | scenarios, swarm state, the time step, integrators, metrics and the records a run writes |
//!
//! Every function that implements an equation of the paper names it in its
//! documentation; `docs/equations.md` maps each equation to its function.

pub mod density;
pub mod geometry;
pub mod io;
pub mod model;
pub mod simulation;

pub use geometry::{ConvexPolygon, Vec2};
