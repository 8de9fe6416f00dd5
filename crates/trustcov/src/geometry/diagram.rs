//! The whole power diagram: a parallel map of [`power_cell`] over the sites,
//! with candidates from a spatial index and a provable stopping rule.

use super::{ConvexPolygon, PowerCell, Site};

/// The power diagram of a set of sites in an environment: one cell per site,
/// in input order.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PowerDiagram {
    /// The cells, `cells[i]` belonging to site i.
    pub cells: Vec<PowerCell>,
}

/// Computes the power diagram (eq. 1) of `sites` inside `environment`.
pub fn power_diagram(sites: &[Site], environment: &ConvexPolygon) -> PowerDiagram {
    let _ = (sites, environment);
    todo!()
}
