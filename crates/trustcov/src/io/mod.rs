//! Reading and writing the formats the command line speaks: sites as CSV,
//! power diagrams as JSON or GeoJSON, and files written atomically.

mod atomic;
mod diagram_json;
mod sites_csv;

pub use atomic::write_atomically;
pub use diagram_json::{cell_reports, diagram_geojson, diagram_json, CellReport, NeighborReport};
pub use sites_csv::{parse_sites_csv, parse_sites_csv_with_lines, SitesCsvError};
