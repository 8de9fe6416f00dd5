//! The coverage costs: H on the ordinary Voronoi cells (eq. 2), W on the power
//! cells (eq. 4), and the sensing cost S with the sensors' true health.
//!
//! All three take the moments of phi over each cell about the robot's own
//! position (`Moments::second = int_{cell} |q - p_i|^2 phi dq`) and sum in
//! index order, so the result does not depend on how the moments were
//! computed in parallel.

use crate::density::{Density, Moments};
use crate::geometry::{
    power_cell_values, power_cell_values_warm, ConvexPolygon, PowerDiagram, Site, Vec2,
};

/// Cost W (eq. 4): `sum_i int_{W_i} 1/2 (|q - p_i|^2 - w_i) phi dq
/// = sum_i 1/2 (second_i - w_i M_i)`, from each power cell's moments about p_i.
pub fn cost_w(moments: &[Moments], weights: &[f64]) -> f64 {
    cost_w_of(moments, weights)
}

/// [`cost_w`] from the cells' moments in index order, wherever they are
/// stored (no vector of them needed), summed in the same order: the same
/// number to the last bit.
pub fn cost_w_of<'a>(moments: impl IntoIterator<Item = &'a Moments>, weights: &[f64]) -> f64 {
    moments
        .into_iter()
        .zip(weights)
        .map(|(m, w)| 0.5 * (m.second - w * m.mass))
        .sum()
}

/// The sensing cost `S = sum_i int_{W_i} 1/2 (|q - p_i|^2 - h_i) phi dq`: eq.
/// (4)'s integrand with the true health `h_i` in place of the trust weight, on
/// the power cells actually used. It measures how good the partition is given
/// the sensors' real quality.
pub fn sensing_cost(moments: &[Moments], health: &[f64]) -> f64 {
    cost_w(moments, health)
}

/// Cost H (eq. 2): `sum_i int_{V_i} 1/2 |q - p_i|^2 phi dq` on the ordinary
/// Voronoi cells `V_i` (the power diagram with all weights equal).
///
/// Each cell's term is computed where the cell is (in parallel, the cell then
/// dropped, no neighbor edges built: [`power_cell_values`]) and the terms are
/// summed in index order, so the value is the same, bit for bit, as summing
/// over the cells of `power_diagram` of the unweighted sites.
pub fn cost_h(positions: &[Vec2], environment: &ConvexPolygon, density: &dyn Density) -> f64 {
    let sites: Vec<Site> = positions.iter().map(|&p| Site::new(p, 0.0)).collect();
    power_cell_values(&sites, environment, |i, vertices| {
        0.5 * density.moments(vertices, positions[i]).second
    })
    .into_iter()
    .sum()
}

/// [`cost_h`] with each Voronoi cell warm-started from the cell of the same
/// robot in `hint` (any diagram of the same robots; the power diagram of the
/// same positions is an excellent one, its cells differing from the Voronoi
/// cells only by the weights): the same cells, their vertices and so H to
/// round-off ([`power_cell_values_warm`]).
pub fn cost_h_warm(
    positions: &[Vec2],
    environment: &ConvexPolygon,
    density: &dyn Density,
    hint: &PowerDiagram,
) -> f64 {
    let sites: Vec<Site> = positions.iter().map(|&p| Site::new(p, 0.0)).collect();
    power_cell_values_warm(&sites, environment, hint, |i, vertices| {
        0.5 * density.moments(vertices, positions[i]).second
    })
    .into_iter()
    .sum()
}
