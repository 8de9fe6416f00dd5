//! The command's errors and their exit codes.

/// A failure of a `trustcov` command.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The user's input is wrong (a file, a flag, a value): exit code 2.
    #[error("{0}")]
    Input(String),
    /// Something failed that is not the input's fault (disk full, ...): exit code 1.
    #[error("{0}")]
    Internal(String),
    /// Standard output is a pipe whose reader has gone (`| head -1`): the
    /// command stops without a message and exits with 141 (128 + SIGPIPE),
    /// as a tool killed by SIGPIPE reports.
    #[error("standard output is closed")]
    BrokenPipe,
}

/// The exit code of a command whose standard output was closed.
pub const BROKEN_PIPE_EXIT: i32 = 128 + 13;

impl CliError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Input(_) => 2,
            CliError::Internal(_) => 1,
            CliError::BrokenPipe => BROKEN_PIPE_EXIT,
        }
    }
}
