//! `trustcov diagram`: the power diagram of sites read from CSV, as JSON.

use crate::error::CliError;

/// Arguments of `trustcov diagram`.
#[derive(clap::Args, Debug)]
pub struct DiagramArgs {}

/// Runs `trustcov diagram`.
pub fn execute(args: DiagramArgs) -> Result<(), CliError> {
    let _ = args;
    Err(CliError::Internal("not yet implemented".into()))
}
