//! Gaussian-mixture densities `phi(q) = floor + sum_k a_k exp(-1/2 (q - m_k)^T
//! Sigma_k^-1 (q - m_k))`, integrated over convex polygons to about 1e-13
//! relative accuracy.
//!
//! # Method
//!
//! Each component is integrated in *whitened* coordinates `u = L^-1 (q - m)`,
//! where `Sigma = L L^T` is the Cholesky factorisation: the map is affine with
//! positive Jacobian `det L`, so the polygon stays a counter-clockwise convex
//! polygon and the integrand becomes the isotropic `exp(-|u|^2 / 2)`. The
//! moments are then transformed back exactly: with `d = m - o`,
//! `int (q - o) = det L * L int (u - u_o)` and
//! `int |q - o|^2 = det L * tr(L J L^T)` where `J = int (u - u_o)(u - u_o)^T`
//! is the full second-moment tensor about the whitened origin `u_o`.
//!
//! Three reductions are used, chosen per polygon:
//!
//! * **Slab** (the usual one for cells much smaller than the Gaussian: the
//!   whitened polygon lies within 2 of the line through the centre and its
//!   vertex mean `c` — or of the line through the centre along one of its
//!   vertices or edges — and within 6 of `c` along it). In the frame
//!   `u = c + x e1 + y e2` (`e1` along that line, `c` the foot of the vertex
//!   mean on it, `rho = c . e1`), the integrand factors as
//!   `exp(-(rho + x)^2 / 2) exp(-y^2 / 2)`. The polygon is cut at its
//!   vertices' `x` into trapezoidal slabs; on each, the `y` integrals over the
//!   chord (`int y^j exp(-y^2/2)`, j = 0, 1, 2) are summed from the Taylor
//!   series of `exp(-y^2/2)` (`|y| <= 2`, alternating, truncated at 1e-16
//!   relative) through divided differences of the chord's ends, so short
//!   chords cancel nothing, and the `x` integral takes a Gauss–Legendre rule
//!   of the smallest order whose *proven* error bound (Taylor majorants of
//!   the integrand, exact remainder constants of the rule; see `slab_order`)
//!   is below 1e-15 relative, halving slabs that would need more than 24
//!   points. One `exp` per node; about 30 nodes for a small power cell.
//!   A polygon that strays farther than 2 from every such line is cut in two
//!   by the line through the centre and its vertex mean, and each half is
//!   tried again (at most twice), which brings most cells of a 10-robot
//!   swarm to this reduction too.
//! * **Local** (otherwise, if the whitened polygon is small, `delta <= 2.5` and
//!   `2 delta (rho_c + delta) <= 12`, with `delta` its radius about its vertex
//!   mean and `rho_c` the distance of that mean from the Gaussian's centre):
//!   over such a polygon the integrand is an entire function that varies by a
//!   bounded factor, and a 16 x 16 collapsed Gauss–Legendre rule per fan
//!   triangle is exact to far below 1e-16 (its error term scales like
//!   `kappa^32 / 32!` with `kappa <= 12`). The moments about `u_o` are summed
//!   directly, so nothing cancels.
//! * **Polar** (otherwise): the signed triangle fan from the Gaussian's centre.
//!   Along each ray the radial integrals `R_k(r) = int_0^r s^(k+1) e^(-s^2/2) ds`
//!   (k = 0, 1, 2) are closed forms in `exp` and `erf` (power series for
//!   `r <= 2`, where the closed forms cancel), leaving a smooth integral over
//!   the angle per edge, done by adaptive Gauss–Legendre bisection to 1e-14.
//!   Each edge is split at the foot of the perpendicular from the centre and
//!   parametrised by the angle measured from its point nearest the centre, so
//!   the integrand's peak sits at an end of the interval where the rule's
//!   nodes cluster and angles stay accurate near collinearity. When the centre
//!   is farther than 1 from the polygon the tails `T_k = R_k(inf) - R_k` are
//!   integrated instead (the constants cancel because the winding number is 0),
//!   which avoids subtracting nearly equal numbers.
//!
//! Components farther than 40 whitened units from a polygon contribute
//! nothing (`exp(-800)` underflows). [`GaussianMixture`] also skips a
//! component whose largest value on the polygon is below 1e-17 of the floor:
//! it changes no moment of the mixture by more than 1e-17 relative (the
//! moments of a single [`GaussianComponent`] are never cut off that way).

mod component;
#[cfg(test)]
mod conditioning_tests;
mod local;
mod mixture;
mod polar;
mod slab;
mod tables;
#[cfg(test)]
mod tests;
mod whitened;

pub use component::{GaussianComponent, GaussianError, MAX_CONDITION};
pub use mixture::{FloorError, GaussianMixture};
