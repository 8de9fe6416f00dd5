//! Reading and writing the formats the command line speaks: sites as CSV,
//! power diagrams as JSON or GeoJSON, files written atomically, file digests,
//! numbers for messages, the temporary paths to clean up on a signal, and
//! bounded reads of the files a user names.

mod atomic;
mod bounded;
pub mod cleanup;
pub(crate) mod de;
mod diagram_json;
mod digest;
mod number;
mod sites_csv;

pub use atomic::{write_atomically, AtomicFile, DestinationError};
pub use bounded::{
    read_bounded, read_data_bytes, read_data_text, read_spec_text, read_text_bounded,
    DATA_MAX_BYTES, SPEC_MAX_BYTES,
};
pub use diagram_json::{
    cell_reports, diagram_geojson, diagram_json, write_diagram, CellReport, DiagramDocument,
    NeighborReport,
};
pub use digest::{digest_file, FileDigest, Fnv1a64, HashingWriter};
pub(crate) use number::fmt_plain_within;
pub use number::{fmt_number, round_time};
pub use sites_csv::{parse_sites_csv, parse_sites_csv_with_lines, SitesCsvError};
