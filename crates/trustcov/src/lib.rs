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
//! | [`limits`] | the ranges of numbers accepted everywhere (coordinates, densities, weights, steps) |
//! | [`simulation`] | scenarios, swarm state, the time step, integrators, metrics and the records a run writes |
//!
//! Every function that implements an equation of the paper names it in its
//! documentation; `docs/equations.md` maps each equation to its function.
//!
//! ```
//! use trustcov::density::{Density, Uniform};
//! use trustcov::geometry::{power_diagram, Site};
//! use trustcov::{ConvexPolygon, Vec2};
//!
//! let q = ConvexPolygon::rectangle(0.0, 0.0, 10.0, 10.0)?;
//! let sites = vec![Site::new(Vec2::new(2.0, 5.0), 4.0), Site::new(Vec2::new(8.0, 5.0), 0.0)];
//! let diagram = power_diagram(&sites, &q); // eq. (1), all cells in parallel
//! let m = Uniform::default().moments(diagram.cell(0).vertices, sites[0].position);
//! let centroid = m.centroid(sites[0].position).unwrap(); // C_W0 of eq. (8)
//! assert!((m.mass - 160.0 / 3.0).abs() < 1e-12); // the bisector is at x = 16/3
//! assert!((centroid.x - 8.0 / 3.0).abs() < 1e-12);
//! # Ok::<(), trustcov::geometry::GeometryError>(())
//! ```

#![warn(missing_docs)]

pub mod density;
pub mod geometry;
pub mod io;
pub mod limits;
pub mod model;
mod prefetch;
pub mod simulation;

pub use geometry::{ConvexPolygon, Vec2};
