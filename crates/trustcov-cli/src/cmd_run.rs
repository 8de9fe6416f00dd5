//! `trustcov run`, `compare`, `scenarios` and `scenario show`.

use crate::error::CliError;

/// Arguments of `trustcov run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {}

/// Arguments of `trustcov compare`.
#[derive(clap::Args, Debug)]
pub struct CompareArgs {}

/// Arguments of `trustcov scenario`.
#[derive(clap::Args, Debug)]
pub struct ScenarioArgs {}

/// Runs `trustcov run`.
pub fn execute_run(args: RunArgs) -> Result<(), CliError> {
    let _ = args;
    Err(CliError::Internal("not yet implemented".into()))
}

/// Runs `trustcov compare`.
pub fn execute_compare(args: CompareArgs) -> Result<(), CliError> {
    let _ = args;
    Err(CliError::Internal("not yet implemented".into()))
}

/// Runs `trustcov scenarios`.
pub fn execute_list() -> Result<(), CliError> {
    Err(CliError::Internal("not yet implemented".into()))
}

/// Runs `trustcov scenario`.
pub fn execute_scenario(args: ScenarioArgs) -> Result<(), CliError> {
    let _ = args;
    Err(CliError::Internal("not yet implemented".into()))
}
