//! Temporary paths to remove if the process is stopped by a signal.
//!
//! Every temporary file or folder trustcov writes is registered here while it
//! exists. A signal handler (the command line installs one for SIGINT,
//! SIGTERM and SIGHUP) calls [`remove_registered`] before exiting, so that an
//! interrupted run leaves nothing hidden behind. Moving a finished folder into
//! place happens under [`critical_section`], which the handler waits for: an
//! interruption never lands between "old output moved away" and "new output
//! moved in".

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

static REGISTRY: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn registry() -> MutexGuard<'static, Vec<PathBuf>> {
    REGISTRY.lock().unwrap_or_else(|e| e.into_inner())
}

/// Registers `path` (a file or a folder) for removal on a signal.
pub fn register(path: &Path) {
    registry().push(path.to_path_buf());
}

/// Forgets `path` (it was moved into place or removed).
pub fn unregister(path: &Path) {
    registry().retain(|p| p != path);
}

/// Holds the registry while `f` runs: a signal arriving meanwhile is handled
/// only after `f` returns.
pub fn critical_section<T>(f: impl FnOnce() -> T) -> T {
    let _guard = registry();
    f()
}

/// Removes every registered path (newest first) and forgets them; returns how
/// many were removed. Called by signal handlers, and safe to call anytime.
pub fn remove_registered() -> usize {
    let mut paths = registry();
    let mut removed = 0;
    while let Some(p) = paths.pop() {
        // Another thread may still be writing into a folder: retry a few
        // times when a new file appears while it is being removed.
        let ok = (0..5).any(|_| match std::fs::symlink_metadata(&p) {
            Ok(m) if m.is_dir() => std::fs::remove_dir_all(&p).is_ok(),
            Ok(_) => std::fs::remove_file(&p).is_ok(),
            Err(_) => false,
        });
        removed += usize::from(ok);
    }
    removed
}

/// Whether a process with this id is running (on Unix: `kill(pid, 0)`
/// succeeds or fails only for lack of permission). Elsewhere every process is
/// assumed alive, so that nothing of a running process is ever removed.
pub fn process_alive(pid: u32) -> bool {
    #[cfg(unix)]
    {
        let Ok(pid) = libc::pid_t::try_from(pid) else {
            return false;
        };
        if pid <= 0 {
            return false;
        }
        // SAFETY: kill with signal 0 only checks for the process.
        let r = unsafe { libc::kill(pid, 0) };
        r == 0 || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
    }
    #[cfg(not(unix))]
    {
        let _ = pid;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registered_paths_are_removed_and_forgotten() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("f.tmp");
        let d = dir.path().join("d.tmp");
        std::fs::write(&f, "x").unwrap();
        std::fs::create_dir(&d).unwrap();
        std::fs::write(d.join("inner"), "y").unwrap();
        let kept = dir.path().join("kept");
        std::fs::write(&kept, "z").unwrap();
        register(&f);
        register(&d);
        register(&kept);
        unregister(&kept);
        assert!(remove_registered() >= 2);
        assert!(!f.exists() && !d.exists() && kept.exists());
    }

    #[test]
    fn this_process_is_alive() {
        assert!(process_alive(std::process::id()));
        assert!(!process_alive(0));
    }
}
