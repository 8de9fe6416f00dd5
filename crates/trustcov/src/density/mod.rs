//! Importance densities phi over the environment and their moments over convex
//! polygons: mass `M = int phi`, first moment `int (q - o) phi` and second
//! moment `int |q - o|^2 phi` about an origin `o` (section 2.1 of the paper;
//! the costs (2) and (4) need the second moment about the robot's position).
//!
//! | density | moments |
//! |---|---|
//! | [`Uniform`] | closed form ([`polygon_area_moments`]) |
//! | [`GaussianMixture`] | whitened polar / local reductions, ~1e-13 relative |
//! | [`Raster`] | exact for the piecewise-constant field, cost ~ pixels overlapped |
//!
//! [`DensitySpec::build`] turns a scenario's `[density]` table into one of
//! these, with errors ([`DensityError`]) that name the field or file line.
//! [`riemann_moments`] and [`riemann_diagram_moments`] are the grid
//! Riemann sums of the paper's Matlab code, kept as a reference.

mod error;
mod gaussian;
mod quadrature;
mod raster;
mod riemann;
mod spec;
mod uniform;

pub use error::DensityError;
pub use gaussian::{FloorError, GaussianComponent, GaussianError, GaussianMixture, MAX_CONDITION};
pub use raster::{parse_csv, parse_pgm, parse_png, read_raster_file, Raster, RasterGrid};
pub use riemann::{riemann_diagram_moments, riemann_moments};
pub use spec::{DensitySpec, GaussianSpec};
pub use uniform::{polygon_area_moments, Uniform};

use crate::geometry::Vec2;

/// Moments of a density over a region, taken about an origin `o`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Moments {
    /// Mass `int phi dq`.
    pub mass: f64,
    /// First moment about the origin, `int (q - o) phi dq`.
    pub first: Vec2,
    /// Second moment about the origin, `int |q - o|^2 phi dq`.
    pub second: f64,
}

impl Moments {
    /// All three moments zero (the moments of an empty region).
    pub const ZERO: Moments = Moments {
        mass: 0.0,
        first: Vec2::ZERO,
        second: 0.0,
    };

    /// The centroid `o + first / mass`, or `None` when the mass is zero.
    pub fn centroid(&self, origin: Vec2) -> Option<Vec2> {
        (self.mass > 0.0).then(|| origin + self.first / self.mass)
    }
}

impl std::ops::Add for Moments {
    type Output = Moments;
    fn add(self, o: Moments) -> Moments {
        Moments {
            mass: self.mass + o.mass,
            first: self.first + o.first,
            second: self.second + o.second,
        }
    }
}

/// Multiplies all three moments by `k` (the moments of `k * phi`).
impl std::ops::Mul<f64> for Moments {
    type Output = Moments;
    fn mul(self, k: f64) -> Moments {
        Moments {
            mass: self.mass * k,
            first: self.first * k,
            second: self.second * k,
        }
    }
}

impl std::ops::AddAssign for Moments {
    fn add_assign(&mut self, o: Moments) {
        *self = *self + o;
    }
}

/// An importance density phi: Q -> R_{>0} and its moments over convex polygons.
pub trait Density: Send + Sync + std::fmt::Debug {
    /// The value phi(q).
    fn value(&self, q: Vec2) -> f64;

    /// The moments of phi over the convex polygon with counter-clockwise
    /// `vertices`, about `origin`. An empty slice (or fewer than three
    /// vertices) has zero moments.
    fn moments(&self, vertices: &[Vec2], origin: Vec2) -> Moments;
}
