//! Reading the files a user names, with a bound.
//!
//! Every file trustcov reads because a scenario, a sweep file or a command
//! line names it goes through [`read_bounded`] or [`read_text_bounded`]:
//!
//! - **Regular files only.** A FIFO, a device (`/dev/zero`), a socket or a
//!   folder is refused with a message naming the path and what it is. The
//!   file is opened without blocking (`O_NONBLOCK` on Unix) and checked on the
//!   open handle, so a FIFO put in place after the check cannot hang the read.
//! - **A size cap.** The length is checked before reading, and at most
//!   `cap + 1` bytes are read, so a file that grows while it is read is caught
//!   too. [`SPEC_MAX_BYTES`] bounds scenario, sweep and density files and
//!   JSON records; [`DATA_MAX_BYTES`] bounds sites and positions CSV files and
//!   raster densities.
//!
//! Errors are [`std::io::Error`]s whose message says what is wrong; the
//! caller adds the path, as for any other read error.

use std::io::Read;
use std::path::Path;

/// Largest scenario, sweep or density TOML file, and largest JSON record
/// (`summary.json`, `compare.json`, `plan.json`, a marker): 64 MiB, far above
/// any hand-written file.
pub const SPEC_MAX_BYTES: u64 = 64 << 20;

/// Largest sites CSV (`trustcov diagram`), positions CSV or raster density:
/// 1 GiB, room for ten million sites at a hundred bytes a line.
pub const DATA_MAX_BYTES: u64 = 1 << 30;

/// What a non-regular file is, for messages.
fn kind_of(t: std::fs::FileType) -> &'static str {
    if t.is_dir() {
        return "a folder";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// `bytes` for messages: `64 MiB`, `1 GiB`, or the plain count below 1 KiB.
fn fmt_size(bytes: u64) -> String {
    const UNITS: [(&str, u64); 3] = [("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)];
    for (unit, size) in UNITS {
        if bytes >= size {
            let v = bytes as f64 / size as f64;
            return if bytes % size == 0 {
                format!("{} {unit}", bytes / size)
            } else {
                format!("{v:.1} {unit}")
            };
        }
    }
    format!("{bytes} bytes")
}

fn too_large(cap: u64, len: Option<u64>) -> std::io::Error {
    let size = match len {
        Some(len) if len < 1 << 10 => format!("is {len} bytes"),
        Some(len) => format!("is {} ({len} bytes)", fmt_size(len)),
        None => format!("grew past {} while it was read", fmt_size(cap)),
    };
    std::io::Error::new(
        std::io::ErrorKind::InvalidData,
        format!(
            "{size}, more than trustcov reads from one file ({} at most)",
            fmt_size(cap)
        ),
    )
}

/// Opens `path` for reading without blocking on a FIFO.
fn open(path: &Path) -> std::io::Result<std::fs::File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    options.open(path)
}

/// Opens the regular file `path` (symbolic links followed); anything else is an error saying what it is.
pub(crate) fn open_regular(path: &Path) -> std::io::Result<std::fs::File> {
    let file = open(path)?;
    let t = file.metadata()?.file_type();
    if !t.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("is {}, not a regular file", kind_of(t)),
        ));
    }
    Ok(file)
}

/// The bytes of the regular file `path` (symbolic links followed), at most
/// `cap` of them; anything else is an error (see the module documentation).
pub fn read_bounded(path: &Path, cap: u64) -> std::io::Result<Vec<u8>> {
    let file = open_regular(path)?;
    let meta = file.metadata()?;
    if meta.len() > cap {
        return Err(too_large(cap, Some(meta.len())));
    }
    // The length is a hint (the file may change): read at most one byte more
    // than the cap to tell a file at the cap from a larger one.
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    file.take(cap + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > cap {
        return Err(too_large(cap, None));
    }
    Ok(bytes)
}

/// [`read_bounded`] as UTF-8 text; a file that is not UTF-8 is an error
/// naming the byte and line of the first bad byte.
pub fn read_text_bounded(path: &Path, cap: u64) -> std::io::Result<String> {
    let bytes = read_bounded(path, cap)?;
    String::from_utf8(bytes).map_err(|e| {
        let valid = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..valid]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("line {line}: not UTF-8 text (byte {valid})"),
        )
    })
}

/// A scenario, sweep or density TOML file, or a JSON record, as text
/// ([`read_text_bounded`] with [`SPEC_MAX_BYTES`]).
pub fn read_spec_text(path: &Path) -> std::io::Result<String> {
    read_text_bounded(path, SPEC_MAX_BYTES)
}

/// A sites or positions CSV file as text ([`read_text_bounded`] with
/// [`DATA_MAX_BYTES`]).
pub fn read_data_text(path: &Path) -> std::io::Result<String> {
    read_text_bounded(path, DATA_MAX_BYTES)
}

/// A raster density's bytes ([`read_bounded`] with [`DATA_MAX_BYTES`]).
pub fn read_data_bytes(path: &Path) -> std::io::Result<Vec<u8>> {
    read_bounded(path, DATA_MAX_BYTES)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_at_the_cap_is_read_and_one_byte_more_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f");
        std::fs::write(&path, vec![b'a'; 100]).unwrap();
        assert_eq!(read_bounded(&path, 100).unwrap().len(), 100);
        let e = read_bounded(&path, 99).unwrap_err().to_string();
        assert!(
            e.contains("100 bytes") && e.contains("99 bytes at most"),
            "{e}"
        );
    }

    #[test]
    fn devices_folders_and_fifos_are_refused_without_blocking() {
        let e = read_bounded(Path::new("/dev/zero"), 10).unwrap_err();
        assert!(e.to_string().contains("is a device"), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let e = read_bounded(dir.path(), 10).unwrap_err();
        assert!(e.to_string().contains("is a folder"), "{e}");
        #[cfg(unix)]
        {
            let fifo = dir.path().join("fifo");
            let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
            // SAFETY: mkfifo on a NUL-terminated path.
            assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
            let e = read_bounded(&fifo, 10).unwrap_err();
            assert!(e.to_string().contains("FIFO"), "{e}");
        }
    }

    #[test]
    fn text_that_is_not_utf8_names_its_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f");
        std::fs::write(&path, b"ok\nok\n\xff").unwrap();
        let e = read_text_bounded(&path, 100).unwrap_err().to_string();
        assert!(e.contains("line 3"), "{e}");
        assert_eq!(fmt_size(SPEC_MAX_BYTES), "64 MiB");
        assert_eq!(fmt_size(DATA_MAX_BYTES), "1 GiB");
    }
}
