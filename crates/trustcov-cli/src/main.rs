//! `trustcov`: power diagrams, adaptive-trust coverage runs, comparisons and
//! figures from the command line. A thin layer over the `trustcov` and
//! `trustcov-viz` libraries: parse, call, report errors.

mod cmd_diagram;
mod cmd_plot;
mod cmd_run;
mod cmd_sweep;
mod error;

use clap::{Parser, Subcommand};
use error::CliError;

// Every simulation step allocates one vertex list and one neighbour list per
// cell on rayon's threads and frees the previous step's; mimalloc's
// thread-local heaps make that ~15% faster than the system allocator for
// large swarms (docs/performance.md).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Multi-robot sensor coverage with adaptive inter-robot trust.
#[derive(Parser, Debug)]
#[command(name = "trustcov", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Compute the power diagram of sites read from CSV and print it as JSON.
    Diagram(cmd_diagram::DiagramArgs),
    /// Run a scenario (built-in name or TOML file) and write its outputs.
    Run(cmd_run::RunArgs),
    /// Run a scenario under the point, fixed and oracle laws and compare them.
    Compare(cmd_run::CompareArgs),
    /// List the built-in scenarios.
    Scenarios,
    /// Work with one scenario (`scenario show NAME` prints it as TOML).
    Scenario(cmd_run::ScenarioArgs),
    /// Regenerate every figure and the report of an output folder.
    Plot(cmd_plot::PlotArgs),
    /// Run a sweep (scenario x parameters x seeds), or merge sweep shards.
    Sweep(cmd_sweep::SweepArgs),
}

fn main() {
    let cli = Cli::parse();
    let result: Result<(), CliError> = match cli.command {
        Command::Diagram(args) => cmd_diagram::execute(args),
        Command::Run(args) => cmd_run::execute_run(args),
        Command::Compare(args) => cmd_run::execute_compare(args),
        Command::Scenarios => cmd_run::execute_list(),
        Command::Scenario(args) => cmd_run::execute_scenario(args),
        Command::Plot(args) => cmd_plot::execute(args),
        Command::Sweep(args) => cmd_sweep::execute(args),
    };
    if let Err(err) = result {
        eprintln!("error: {err}");
        std::process::exit(err.exit_code());
    }
}
