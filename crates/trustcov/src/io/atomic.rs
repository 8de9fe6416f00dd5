//! Whole-file writes that never leave a half-written file behind, and never
//! replace anything but a regular file.

use super::cleanup;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Why a destination cannot be written atomically.
#[derive(Debug, thiserror::Error)]
pub enum DestinationError {
    /// The path exists and is not a regular file (a folder, a symbolic link,
    /// a FIFO, a device...): renaming over it would destroy it.
    #[error("{path}: is {what}, not a regular file; give a new file name or a regular file (`-` writes to standard output)", path = path.display())]
    NotRegular {
        /// The path the user gave.
        path: PathBuf,
        /// What is there.
        what: &'static str,
    },
    /// The folder cannot hold the file (missing, not a folder, not writable).
    #[error("{path}: cannot write here: {source}", path = path.display())]
    Unwritable {
        /// The path the user gave.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

/// What kind of non-regular file is at `m`.
fn kind_of(m: &std::fs::Metadata) -> Option<&'static str> {
    let t = m.file_type();
    if t.is_file() {
        return None;
    }
    if t.is_dir() {
        return Some("a folder");
    }
    if t.is_symlink() {
        return Some("a symbolic link");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return Some("a FIFO (named pipe)");
        }
        if t.is_block_device() || t.is_char_device() {
            return Some("a device");
        }
        if t.is_socket() {
            return Some("a socket");
        }
    }
    Some("not a regular file")
}

/// A file being written atomically: created (empty, hidden) next to its
/// destination as soon as it is begun, so that an unwritable destination is
/// reported before any work is done, and renamed over the destination by
/// [`AtomicFile::commit`]. Dropped without commit, it is removed.
#[derive(Debug)]
pub struct AtomicFile {
    dest: PathBuf,
    temporary: PathBuf,
    file: Option<std::fs::File>,
}

impl AtomicFile {
    /// Checks `dest` (a new path or an existing regular file, in a writable
    /// folder) and creates the temporary file.
    pub fn begin(dest: &Path) -> Result<AtomicFile, DestinationError> {
        match std::fs::symlink_metadata(dest) {
            Ok(m) => {
                if let Some(what) = kind_of(&m) {
                    return Err(DestinationError::NotRegular {
                        path: dest.to_path_buf(),
                        what,
                    });
                }
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
            Err(source) => {
                return Err(DestinationError::Unwritable {
                    path: dest.to_path_buf(),
                    source,
                })
            }
        }
        let folder = match dest.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let name = dest
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "output".into());
        let temporary = folder.join(format!(".{name}.tmp-{}", std::process::id()));
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temporary)
            .map_err(|source| DestinationError::Unwritable {
                path: dest.to_path_buf(),
                source,
            })?;
        cleanup::register(&temporary);
        Ok(AtomicFile {
            dest: dest.to_path_buf(),
            temporary,
            file: Some(file),
        })
    }

    /// Writes `bytes` and renames the temporary file over the destination.
    pub fn commit(mut self, bytes: &[u8]) -> std::io::Result<()> {
        let mut file = self.file.take().expect("an uncommitted file is open");
        file.write_all(bytes)?;
        self.install(file)
    }

    /// Lets `write` stream the contents through a buffer into the temporary
    /// file, then renames it over the destination; on an error nothing is
    /// renamed (the temporary file is removed when `self` drops).
    pub fn commit_with<F>(mut self, write: F) -> std::io::Result<()>
    where
        F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
    {
        let file = self.file.take().expect("an uncommitted file is open");
        let mut buffered = std::io::BufWriter::with_capacity(1 << 20, file);
        write(&mut buffered)?;
        let file = buffered.into_inner().map_err(|e| e.into_error())?;
        self.install(file)
    }

    /// Flushes the written temporary `file` to disk and renames it over the
    /// destination.
    fn install(&mut self, file: std::fs::File) -> std::io::Result<()> {
        file.sync_all()?;
        drop(file);
        let (tmp, dest) = (&self.temporary, &self.dest);
        cleanup::critical_section(|| std::fs::rename(tmp, dest))?;
        cleanup::unregister(&self.temporary);
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.file.is_some() || self.temporary.exists() {
            let _ = std::fs::remove_file(&self.temporary);
        }
        cleanup::unregister(&self.temporary);
    }
}

/// Writes `bytes` to `path` through a temporary file in the same folder and a
/// rename, so that readers see either the old file or the whole new one.
/// Refuses a `path` that exists and is not a regular file.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    AtomicFile::begin(path)
        .map_err(std::io::Error::other)?
        .commit(bytes)
}
