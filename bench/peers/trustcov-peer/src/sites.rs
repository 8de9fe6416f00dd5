//! The benchmark's site sets: the distributions of the `random_diagram`
//! example and the `pipeline` bench (seed 7), written once and read back by
//! every peer.
//!
//! Two files per set: `NAME.bin`, little-endian f64 triples `x, y, w` (what
//! every peer loads, so that loading costs the same and the numbers are
//! bit-identical), and `NAME.csv` (`x,y,w`, shortest round-trip decimals) for
//! the `trustcov diagram` command line.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::io::{BufWriter, Read, Write};
use std::path::Path;
use trustcov::geometry::Site;
use trustcov::Vec2;

/// How the sites are spread over the unit square.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Distribution {
    /// Uniform in the unit square.
    Uniform,
    /// 90% in a Gaussian blob of sigma 0.02 around (0.3, 0.6), the rest uniform.
    Clustered,
}

impl Distribution {
    /// Parses `uniform` or `clustered`.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "uniform" => Ok(Self::Uniform),
            "clustered" => Ok(Self::Clustered),
            _ => Err(format!(
                "distribution is `{s}`; expected `uniform` or `clustered`"
            )),
        }
    }
}

/// n sites in the unit square with weights uniform in [0, 0.5 / n] (half the
/// mean cell area), drawn exactly as `crates/trustcov/examples/random_diagram.rs`
/// draws them (the same function, `crates/trustcov/tests/common/sites.rs`,
/// same seed), so that the uniform set is also the one of the `pipeline` bench.
pub fn generate(n: usize, distribution: Distribution, seed: u64) -> Vec<Site> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let clustered = distribution == Distribution::Clustered;
    crate::shared_sites::random_sites(n, clustered, true, &mut rng)
}

/// Writes `sites` as little-endian f64 triples.
pub fn write_bin(path: &Path, sites: &[Site]) -> std::io::Result<()> {
    let mut out = BufWriter::new(std::fs::File::create(path)?);
    for s in sites {
        for v in [s.position.x, s.position.y, s.weight] {
            out.write_all(&v.to_le_bytes())?;
        }
    }
    out.flush()
}

/// Writes `sites` as CSV `x,y,w` with round-trip decimals.
pub fn write_csv(path: &Path, sites: &[Site]) -> std::io::Result<()> {
    let mut out = BufWriter::new(std::fs::File::create(path)?);
    writeln!(out, "x,y,w")?;
    for s in sites {
        writeln!(out, "{},{},{}", s.position.x, s.position.y, s.weight)?;
    }
    out.flush()
}

/// Reads a file written by [`write_bin`].
pub fn read_bin(path: &Path) -> Result<Vec<Site>, String> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|mut f| f.read_to_end(&mut bytes))
        .map_err(|e| format!("{}: {e}", path.display()))?;
    if bytes.len() % 24 != 0 {
        return Err(format!(
            "{}: {} bytes is not a whole number of (x, y, w) triples",
            path.display(),
            bytes.len()
        ));
    }
    let f = |c: &[u8]| f64::from_le_bytes(c.try_into().expect("8 bytes"));
    Ok(bytes
        .chunks_exact(24)
        .map(|c| Site::new(Vec2::new(f(&c[0..8]), f(&c[8..16])), f(&c[16..24])))
        .collect())
}
