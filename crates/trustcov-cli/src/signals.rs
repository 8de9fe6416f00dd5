//! Cleanup on SIGINT, SIGTERM and SIGHUP: every temporary file and folder of
//! this process is removed (after a folder being moved into place has
//! landed), then the process exits with 128 + the signal's number, as a
//! shell reports a command killed by it: 130 for SIGINT, 143 for SIGTERM,
//! 129 for SIGHUP.
//!
//! On Unix the handler only writes the signal's number to a pipe (the one
//! thing a signal handler may safely do here); a thread waiting on the pipe
//! does the cleanup and exits. While a child program runs in trustcov's place
//! (`trustcov swarm`, see [`forward_to`]), the signal is passed on to it
//! instead, and trustcov exits with the child's code when it ends. Elsewhere
//! `ctrlc` handles Ctrl-C (exit 130).

/// Installs the handlers; a failure is a warning (the command still runs).
pub fn install_cleanup() {
    if let Err(e) = install() {
        crate::stdout::errln!("warning: cannot install the signal handler: {e}");
    }
}

/// From now on, passes the signals on to the child process `pid` instead of
/// exiting (the caller waits for the child and exits with its code).
pub fn forward_to(pid: u32) {
    #[cfg(unix)]
    unix::CHILD.store(
        i32::try_from(pid).unwrap_or(0),
        std::sync::atomic::Ordering::SeqCst,
    );
    #[cfg(not(unix))]
    let _ = pid;
}

#[cfg(unix)]
mod unix {
    use std::sync::atomic::{AtomicI32, Ordering};

    /// The write end of the pipe the handler writes the signal number to.
    static PIPE_WRITE: AtomicI32 = AtomicI32::new(-1);

    /// The child the signals are passed on to (0: none).
    pub static CHILD: AtomicI32 = AtomicI32::new(0);

    /// The signals that stop trustcov with a cleanup.
    pub const SIGNALS: [libc::c_int; 3] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];

    extern "C" fn on_signal(signal: libc::c_int) {
        let byte = signal as u8;
        let fd = PIPE_WRITE.load(Ordering::Relaxed);
        // SAFETY: write(2) is async-signal-safe; the buffer is one local byte.
        unsafe {
            libc::write(fd, (&byte as *const u8).cast(), 1);
        }
    }

    /// Creates the pipe, starts the thread that waits on it and installs
    /// the handler for [`SIGNALS`].
    pub fn install() -> std::io::Result<()> {
        let mut fds = [0 as libc::c_int; 2];
        // SAFETY: pipe(2) fills the two descriptors of a valid array.
        if unsafe { libc::pipe(fds.as_mut_ptr()) } != 0 {
            return Err(std::io::Error::last_os_error());
        }
        for fd in fds {
            // SAFETY: fcntl on descriptors we own; children must not inherit them.
            unsafe { libc::fcntl(fd, libc::F_SETFD, libc::FD_CLOEXEC) };
        }
        PIPE_WRITE.store(fds[1], Ordering::Relaxed);
        let read_fd = fds[0];
        std::thread::Builder::new()
            .name("signal-cleanup".into())
            .spawn(move || wait_and_exit(read_fd))?;
        for signal in SIGNALS {
            // SAFETY: a zeroed sigaction with a plain handler, an empty mask
            // and SA_RESTART, so that interrupted reads and writes resume.
            unsafe {
                let mut action: libc::sigaction = std::mem::zeroed();
                action.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as usize;
                action.sa_flags = libc::SA_RESTART;
                libc::sigemptyset(&mut action.sa_mask);
                if libc::sigaction(signal, &action, std::ptr::null_mut()) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
            }
        }
        Ok(())
    }

    /// Waits for a signal's number on the pipe, then passes it on to the
    /// child if there is one, else cleans up and exits.
    fn wait_and_exit(read_fd: libc::c_int) {
        let mut byte = 0u8;
        loop {
            // SAFETY: read(2) of one byte into a local.
            let r = unsafe { libc::read(read_fd, (&mut byte as *mut u8).cast(), 1) };
            if r < 0 && std::io::Error::last_os_error().kind() == std::io::ErrorKind::Interrupted {
                continue;
            }
            if r != 1 {
                return;
            }
            let child = CHILD.load(Ordering::SeqCst);
            if child <= 0 {
                break;
            }
            // SAFETY: kill(2) of our own child with the signal we received.
            unsafe { libc::kill(child, libc::c_int::from(byte)) };
        }
        trustcov::io::cleanup::remove_registered();
        std::process::exit(128 + i32::from(byte));
    }
}

#[cfg(unix)]
fn install() -> Result<(), String> {
    unix::install().map_err(|e| e.to_string())
}

#[cfg(not(unix))]
fn install() -> Result<(), String> {
    ctrlc::set_handler(|| {
        trustcov::io::cleanup::remove_registered();
        std::process::exit(130);
    })
    .map_err(|e| e.to_string())
}
