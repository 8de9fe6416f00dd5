//! File digests: the byte length and a 64-bit FNV-1a hash of a file, recorded
//! in `summary.json` so that `trustcov plot` can tell whether the data files
//! beside it are the ones the run wrote.

use serde::{Deserialize, Serialize};
use std::io::{Read, Write};
use std::path::Path;

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

/// An incremental 64-bit FNV-1a hash with a byte count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fnv1a64 {
    hash: u64,
    bytes: u64,
}

impl Default for Fnv1a64 {
    fn default() -> Self {
        Fnv1a64 {
            hash: FNV_OFFSET,
            bytes: 0,
        }
    }
}

impl Fnv1a64 {
    /// Feeds `data` into the hash.
    pub fn update(&mut self, data: &[u8]) {
        for &b in data {
            self.hash ^= u64::from(b);
            self.hash = self.hash.wrapping_mul(FNV_PRIME);
        }
        self.bytes += data.len() as u64;
    }

    /// The digest of everything fed so far.
    pub fn digest(&self) -> FileDigest {
        FileDigest {
            bytes: self.bytes,
            fnv1a64: format!("{:016x}", self.hash),
        }
    }
}

/// The length and hash of a file's bytes, as written in `summary.json`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FileDigest {
    /// Length in bytes.
    pub bytes: u64,
    /// 64-bit FNV-1a hash of the bytes, 16 lowercase hex digits.
    pub fnv1a64: String,
}

/// The digest of a file's bytes; anything but a regular file (a FIFO, a
/// device) is an error, so that a planted FIFO cannot hang the check.
pub fn digest_file(path: &Path) -> std::io::Result<FileDigest> {
    let mut file = super::bounded::open_regular(path)?;
    let mut h = Fnv1a64::default();
    let mut buf = vec![0u8; 1 << 16];
    loop {
        let n = file.read(&mut buf)?;
        if n == 0 {
            return Ok(h.digest());
        }
        h.update(&buf[..n]);
    }
}

/// A writer that hashes and counts what passes through it.
#[derive(Debug)]
pub struct HashingWriter<W: Write> {
    inner: W,
    hash: Fnv1a64,
}

impl<W: Write> HashingWriter<W> {
    /// Wraps `inner`.
    pub fn new(inner: W) -> Self {
        HashingWriter {
            inner,
            hash: Fnv1a64::default(),
        }
    }

    /// The digest of the bytes written so far.
    pub fn digest(&self) -> FileDigest {
        self.hash.digest()
    }

    /// The wrapped writer.
    pub fn get_mut(&mut self) -> &mut W {
        &mut self.inner
    }
}

impl<W: Write> Write for HashingWriter<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.hash.update(&buf[..n]);
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_matches_the_published_test_vectors() {
        // Test vectors of the FNV reference (Fowler, Noll, Vo).
        let hex = |s: &[u8]| {
            let mut h = Fnv1a64::default();
            h.update(s);
            h.digest().fnv1a64
        };
        assert_eq!(hex(b""), "cbf29ce484222325");
        assert_eq!(hex(b"a"), "af63dc4c8601ec8c");
        assert_eq!(hex(b"foobar"), "85944171f73967e8");
    }

    #[test]
    fn chunked_updates_equal_one_update() {
        let mut a = Fnv1a64::default();
        a.update(b"hello world");
        let mut b = Fnv1a64::default();
        b.update(b"hello ");
        b.update(b"world");
        assert_eq!(a, b);
        assert_eq!(a.digest().bytes, 11);
    }
}
