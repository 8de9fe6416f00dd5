//! Power diagrams as JSON (`{"cells": [...]}`) and as GeoJSON.
//!
//! [`diagram_json`] and [`diagram_geojson`] build the whole document as a
//! [`Value`]; [`write_diagram`] writes the same bytes cell by cell, holding
//! one cell's report at a time, so that a diagram of a million sites is
//! written without a second copy of it in memory.

use std::io::Write;

use serde::ser::{SerializeMap, SerializeSeq};
use serde::{Serialize, Serializer};
use serde_json::{json, Value};

use crate::density::Density;
use crate::geometry::{CellRef, PowerDiagram, Site};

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
        .cells()
        .zip(sites)
        .map(|(cell, site)| cell_report(cell, site, density))
        .collect()
}

/// The report of one cell.
fn cell_report(cell: CellRef<'_>, site: &Site, density: &dyn Density) -> CellReport {
    let moments = density.moments(cell.vertices, site.position);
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

/// The two documents [`write_diagram`] writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DiagramDocument {
    /// `{"cells": [...]}`, as [`diagram_json`].
    Json,
    /// A GeoJSON FeatureCollection, as [`diagram_geojson`].
    Geojson,
}

/// Writes the diagram as `document` to `out`, indented (`pretty`) or on one
/// line, followed by a newline: byte for byte what `serde_json` writes for
/// [`diagram_json`] or [`diagram_geojson`], built one cell at a time (the
/// memory it holds is one cell's report, not the document). `out` should be
/// buffered.
pub fn write_diagram<W: Write + ?Sized>(
    out: &mut W,
    document: DiagramDocument,
    diagram: &PowerDiagram,
    sites: &[Site],
    density: &dyn Density,
    pretty: bool,
) -> std::io::Result<()> {
    let streamed = Streamed {
        document,
        diagram,
        sites,
        density,
    };
    if pretty {
        serde_json::to_writer_pretty(&mut *out, &streamed)
    } else {
        serde_json::to_writer(&mut *out, &streamed)
    }
    .map_err(std::io::Error::other)?;
    out.write_all(b"\n")
}

/// The whole document, serialized lazily.
struct Streamed<'a> {
    document: DiagramDocument,
    diagram: &'a PowerDiagram,
    sites: &'a [Site],
    density: &'a dyn Density,
}

/// The sequence of cells (or Features), each report built when it is written.
struct LazyCells<'a>(&'a Streamed<'a>);

impl Serialize for Streamed<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        // Keys in the order of the `json!` documents (serde_json keeps
        // insertion order in this workspace: feature `preserve_order`).
        match self.document {
            DiagramDocument::Json => {
                let mut map = serializer.serialize_map(Some(1))?;
                map.serialize_entry("cells", &LazyCells(self))?;
                map.end()
            }
            DiagramDocument::Geojson => {
                let mut map = serializer.serialize_map(Some(2))?;
                map.serialize_entry("type", "FeatureCollection")?;
                map.serialize_entry("features", &LazyCells(self))?;
                map.end()
            }
        }
    }
}

impl Serialize for LazyCells<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let s = self.0;
        let mut seq = serializer.serialize_seq(Some(s.diagram.len()))?;
        for (cell, site) in s.diagram.cells().zip(s.sites) {
            let report = cell_report(cell, site, s.density);
            match s.document {
                DiagramDocument::Json => seq.serialize_element(&report)?,
                DiagramDocument::Geojson => seq.serialize_element(&Feature(&report))?,
            }
        }
        seq.end()
    }
}

/// One GeoJSON Feature, keys as in [`diagram_geojson`].
struct Feature<'a>(&'a CellReport);

/// A cell's closed ring as a GeoJSON Polygon geometry.
struct Polygon<'a>(&'a [[f64; 2]]);

/// A Feature's properties.
struct Properties<'a>(&'a CellReport);

impl Serialize for Feature<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(3))?;
        map.serialize_entry("type", "Feature")?;
        if self.0.vertices.is_empty() {
            map.serialize_entry("geometry", &())?;
        } else {
            map.serialize_entry("geometry", &Polygon(&self.0.vertices))?;
        }
        map.serialize_entry("properties", &Properties(self.0))?;
        map.end()
    }
}

impl Serialize for Polygon<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        struct Ring<'a>(&'a [[f64; 2]]);
        impl Serialize for Ring<'_> {
            fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                let mut seq = serializer.serialize_seq(Some(self.0.len() + 1))?;
                for v in self.0.iter().chain(self.0.first()) {
                    seq.serialize_element(v)?;
                }
                seq.end()
            }
        }
        let mut map = serializer.serialize_map(Some(2))?;
        map.serialize_entry("type", "Polygon")?;
        map.serialize_entry("coordinates", &[Ring(self.0)])?;
        map.end()
    }
}

impl Serialize for Properties<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let c = self.0;
        let mut map = serializer.serialize_map(Some(7))?;
        map.serialize_entry("site", &c.site)?;
        map.serialize_entry("position", &c.position)?;
        map.serialize_entry("weight", &c.weight)?;
        map.serialize_entry("area", &c.area)?;
        map.serialize_entry("mass", &c.mass)?;
        map.serialize_entry("centroid", &c.centroid)?;
        map.serialize_entry("neighbors", &c.neighbors)?;
        map.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::density::{GaussianComponent, GaussianMixture, Uniform};
    use crate::geometry::power_diagram;
    use crate::{ConvexPolygon, Vec2};

    /// Small layouts: random sites, a site hidden by a heavy neighbor (an
    /// empty cell: `null` geometry and centroid), a single site.
    fn layouts() -> Vec<Vec<Site>> {
        let mut state = 12345u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let random: Vec<Site> = (0..40)
            .map(|_| Site::new(Vec2::new(next(), next()), 0.01 * next()))
            .collect();
        let hidden = vec![
            Site::new(Vec2::new(0.5, 0.5), 1.0),
            Site::new(Vec2::new(0.52, 0.5), 0.0),
            Site::new(Vec2::new(0.1, 0.9), 0.0),
        ];
        vec![random, hidden, vec![Site::new(Vec2::new(0.3, 0.3), 0.0)]]
    }

    fn streamed(
        document: DiagramDocument,
        diagram: &PowerDiagram,
        sites: &[Site],
        density: &dyn Density,
        pretty: bool,
    ) -> Vec<u8> {
        let mut bytes = Vec::new();
        write_diagram(&mut bytes, document, diagram, sites, density, pretty).unwrap();
        bytes
    }

    #[test]
    fn streamed_bytes_equal_the_value_documents() {
        let q = ConvexPolygon::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
        let densities: Vec<Box<dyn Density>> = vec![
            Box::new(Uniform::default()),
            Box::new(
                GaussianMixture::new(
                    0.01,
                    vec![GaussianComponent::isotropic(Vec2::new(0.4, 0.6), 0.2, 3.0).unwrap()],
                )
                .unwrap(),
            ),
        ];
        for sites in layouts() {
            let diagram = power_diagram(&sites, &q);
            for density in &densities {
                let d = density.as_ref();
                for pretty in [false, true] {
                    for (document, value) in [
                        (DiagramDocument::Json, diagram_json(&diagram, &sites, d)),
                        (
                            DiagramDocument::Geojson,
                            diagram_geojson(&diagram, &sites, d),
                        ),
                    ] {
                        let mut expected = if pretty {
                            serde_json::to_vec_pretty(&value).unwrap()
                        } else {
                            serde_json::to_vec(&value).unwrap()
                        };
                        expected.push(b'\n');
                        assert_eq!(streamed(document, &diagram, &sites, d, pretty), expected);
                    }
                }
            }
        }
    }

    /// Equal to within 2 ulps: serde_json's default number parser (without
    /// its `float_roundtrip` feature) may miss the nearest double by one ulp,
    /// although the written text is the shortest round-trip form.
    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 2.0 * f64::EPSILON * a.abs().max(b.abs())
    }

    /// An independent check of content: the streamed JSON, parsed back,
    /// holds the library's cells (vertices, neighbor indices, area).
    #[test]
    fn streamed_json_parses_back_to_the_library_cells() {
        let q = ConvexPolygon::rectangle(0.0, 0.0, 1.0, 1.0).unwrap();
        let density = Uniform::default();
        for sites in layouts() {
            let diagram = power_diagram(&sites, &q);
            for document in [DiagramDocument::Json, DiagramDocument::Geojson] {
                let bytes = streamed(document, &diagram, &sites, &density, true);
                let value: Value = serde_json::from_slice(&bytes).unwrap();
                let items = match document {
                    DiagramDocument::Json => value["cells"].as_array().unwrap().clone(),
                    DiagramDocument::Geojson => {
                        assert_eq!(value["type"], "FeatureCollection");
                        value["features"].as_array().unwrap().clone()
                    }
                };
                assert_eq!(items.len(), diagram.len());
                for (item, cell) in items.iter().zip(diagram.cells()) {
                    let (props, vertices) = match document {
                        DiagramDocument::Json => (item, item["vertices"].clone()),
                        DiagramDocument::Geojson => {
                            let props = &item["properties"];
                            let ring = if cell.vertices.is_empty() {
                                assert!(item["geometry"].is_null());
                                Value::Array(vec![])
                            } else {
                                let mut ring = item["geometry"]["coordinates"][0]
                                    .as_array()
                                    .unwrap()
                                    .clone();
                                assert_eq!(ring.first(), ring.last(), "closed ring");
                                ring.pop();
                                Value::Array(ring)
                            };
                            (props, ring)
                        }
                    };
                    assert_eq!(props["site"].as_u64().unwrap() as usize, cell.site);
                    let got: Vec<[f64; 2]> = serde_json::from_value(vertices).unwrap();
                    assert_eq!(got.len(), cell.vertices.len());
                    for (g, v) in got.iter().zip(cell.vertices) {
                        assert!(close(g[0], v.x) && close(g[1], v.y), "{g:?} vs {v:?}");
                    }
                    let neighbors: Vec<usize> = props["neighbors"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(|n| n["site"].as_u64().unwrap() as usize)
                        .collect();
                    let want: Vec<usize> = cell.neighbors.iter().map(|e| e.site).collect();
                    assert_eq!(neighbors, want);
                    assert!(close(props["area"].as_f64().unwrap(), cell.area()));
                }
            }
        }
    }
}
