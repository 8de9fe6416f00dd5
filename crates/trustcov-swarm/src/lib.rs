//! The trust-adaptive coverage controller of Pierson & Schwager as a real
//! swarm: one robot per process, exchanging signed messages over Zenoh (or
//! an in-memory bus for deterministic tests), with injected faults.
//!
//! | module | holds |
//! |---|---|
//! | [`attack`] | a non-member that forges or replays messages (security tests) |
//! | [`config`] | the scenario with its `[swarm]` and `[faults]` tables |
//! | [`keys`] | ed25519 key files and the team file |
//! | [`protocol`] | messages, their wire format, signing and the receiver's checks |
//! | [`transport`] | the [`transport::Transport`] trait and the in-memory bus |
//! | [`robot`] | one robot's step: cell from heard states, certificate, readings, update |
//! | [`memory`] | a whole swarm in one process over the in-memory bus (sync mode) |
//! | [`records`] | run-folder records from the collected states |
//! | [`zenoh_transport`] | the Zenoh transport (loopback only unless allowed) |
//! | [`node`] | the `robot` subcommand: one robot over Zenoh |
//! | [`launcher`] | the `run` subcommand: a router, one process per robot, the run folder |
#![warn(missing_docs)]

pub mod attack;
pub mod config;
pub mod keys;
pub mod launcher;
pub mod memory;
pub mod node;
pub mod protocol;
pub mod records;
pub mod robot;
pub mod transport;
pub mod zenoh_transport;

/// An error of the swarm tools: bad input (exit 2) or a failure at run time.
#[derive(Debug, thiserror::Error)]
pub enum SwarmError {
    /// Bad input: a file, a flag, a scenario value (exit code 2).
    #[error("{0}")]
    Input(String),
    /// A failure while running (exit code 1).
    #[error("{0}")]
    Runtime(String),
}

impl SwarmError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            SwarmError::Input(_) => 2,
            SwarmError::Runtime(_) => 1,
        }
    }
}

/// Shorthand for a bad-input error.
pub(crate) fn input(msg: impl std::fmt::Display) -> SwarmError {
    SwarmError::Input(msg.to_string())
}
