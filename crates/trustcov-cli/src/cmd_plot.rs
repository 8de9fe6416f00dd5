//! `trustcov plot DIR`: regenerate figures and report of an output folder.

use crate::error::CliError;

/// Arguments of `trustcov plot`.
#[derive(clap::Args, Debug)]
pub struct PlotArgs {}

/// Runs `trustcov plot`.
pub fn execute(args: PlotArgs) -> Result<(), CliError> {
    let _ = args;
    Err(CliError::Internal("not yet implemented".into()))
}
