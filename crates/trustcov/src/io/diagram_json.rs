//! Power diagrams as JSON (`{"cells": [...]}`) and as GeoJSON.

use serde::Serialize;
use serde_json::{json, Value};

use crate::density::Density;
use crate::geometry::{PowerDiagram, Site};

/// One neighbour of a cell in the JSON report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NeighborReport {
    /// The neighbour's index j.
    pub site: usize,
    /// Length `d_ij` of the shared edge.
    pub length: f64,
    /// Midpoint of the shared edge.
    pub midpoint: [f64; 2],
}

/// One cell in the JSON report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CellReport {
    /// The site's index i (input order).
    pub site: usize,
    /// The site's position.
    pub position: [f64; 2],
    /// The site's weight.
    pub weight: f64,
    /// Area of the cell.
    pub area: f64,
    /// Mass of the density over the cell.
    pub mass: f64,
    /// Centroid, `None` (JSON `null`) when the cell is empty or massless.
    pub centroid: Option<[f64; 2]>,
    /// Vertices, counter-clockwise.
    pub vertices: Vec<[f64; 2]>,
    /// Shared edges, counter-clockwise.
    pub neighbors: Vec<NeighborReport>,
}

/// The per-cell reports of a diagram: area, mass and centroid under
/// `density`, vertices and neighbours.
pub fn cell_reports(
    diagram: &PowerDiagram,
    sites: &[Site],
    density: &dyn Density,
) -> Vec<CellReport> {
    diagram
        .cells
        .iter()
        .zip(sites)
        .map(|(cell, site)| {
            let moments = density.moments(&cell.vertices, site.position);
            CellReport {
                site: cell.site,
                position: site.position.to_array(),
                weight: site.weight,
                area: cell.area(),
                mass: moments.mass,
                centroid: moments.centroid(site.position).map(|c| c.to_array()),
                vertices: cell.vertices.iter().map(|v| v.to_array()).collect(),
                neighbors: cell
                    .neighbors
                    .iter()
                    .map(|e| NeighborReport {
                        site: e.site,
                        length: e.length(),
                        midpoint: e.midpoint().to_array(),
                    })
                    .collect(),
            }
        })
        .collect()
}

/// The diagram as `{"cells": [{"site", "position", "weight", "area", "mass",
/// "centroid", "vertices", "neighbors": [{"site", "length", "midpoint"}]}]}`,
/// one entry per site in input order.
pub fn diagram_json(diagram: &PowerDiagram, sites: &[Site], density: &dyn Density) -> Value {
    json!({ "cells": cell_reports(diagram, sites, density) })
}

/// The diagram as a GeoJSON FeatureCollection: one Feature per site, in input
/// order, with the cell as a Polygon (closed counter-clockwise ring; `null`
/// geometry when the cell is empty) and the report's numbers as properties.
pub fn diagram_geojson(diagram: &PowerDiagram, sites: &[Site], density: &dyn Density) -> Value {
    let features: Vec<Value> = cell_reports(diagram, sites, density)
        .into_iter()
        .map(|cell| {
            let geometry = if cell.vertices.is_empty() {
                Value::Null
            } else {
                let mut ring = cell.vertices.clone();
                ring.push(cell.vertices[0]);
                json!({ "type": "Polygon", "coordinates": [ring] })
            };
            json!({
                "type": "Feature",
                "geometry": geometry,
                "properties": {
                    "site": cell.site,
                    "position": cell.position,
                    "weight": cell.weight,
                    "area": cell.area,
                    "mass": cell.mass,
                    "centroid": cell.centroid,
                    "neighbors": cell.neighbors,
                },
            })
        })
        .collect();
    json!({ "type": "FeatureCollection", "features": features })
}
