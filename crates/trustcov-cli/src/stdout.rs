//! Standard output, written without panicking.
//!
//! Every command prints through [`outln!`]/[`out!`] or [`write_error`], never
//! `println!` (which panics when the write fails). A closed pipe (`trustcov
//! scenarios | head -1`) becomes [`CliError::BrokenPipe`]: the command stops
//! and exits with 141 without a message, as a Unix tool killed by SIGPIPE
//! reports under `pipefail`. Any other failure (a full disk: `> /dev/full`)
//! is an internal error, one line on standard error and exit code 1.
//! Notes on standard error go through [`errln!`], which ignores a failed
//! write (there is nowhere left to report it) instead of panicking.

use crate::error::CliError;
use std::io::Write;

/// Writes `args` to standard output and flushes it, so that an error is
/// seen here and not lost when the process exits.
pub fn print(args: std::fmt::Arguments<'_>) -> Result<(), CliError> {
    let mut out = std::io::stdout().lock();
    out.write_fmt(args)
        .and_then(|()| out.flush())
        .map_err(write_error)
}

/// The error of a failed write to standard output.
pub fn write_error(e: std::io::Error) -> CliError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        CliError::BrokenPipe
    } else {
        CliError::Internal(format!("cannot write standard output: {e}"))
    }
}

/// `print!` to standard output, returning `Result<(), CliError>`.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::stdout::print(format_args!($($arg)*))
    };
}

/// `println!` to standard output, returning `Result<(), CliError>`.
macro_rules! outln {
    () => {
        $crate::stdout::print(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::stdout::print(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `eprintln!` that ignores a failed write instead of panicking.
macro_rules! errln {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

pub(crate) use {errln, out, outln};
