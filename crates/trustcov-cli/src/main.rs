//! `trustcov`: power diagrams, adaptive-trust coverage runs, comparisons and
//! figures from the command line. A thin layer over the `trustcov` and
//! `trustcov-viz` libraries: parse, call, report errors.

mod args;
mod cmd_diagram;
mod cmd_plot;
mod cmd_run;
mod cmd_swarm;
mod cmd_sweep;
mod error;
mod progress;
mod signals;
mod source;
mod stdout;

use clap::{Parser, Subcommand};
use error::CliError;

// Every simulation step allocates one vertex list and one neighbour list per
// cell on rayon's threads and frees the previous step's; mimalloc's
// thread-local heaps make that ~15% faster than the system allocator for
// large swarms (docs/performance.md).
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// mimalloc's `mi_option_purge_delay` (the same index in its v2 and v3
/// headers: `mimalloc.h`, enum `mi_option_e`).
const MI_OPTION_PURGE_DELAY: libmimalloc_sys::mi_option_t = 15;

/// Keeps freed memory mapped for the rest of the process instead of
/// returning it to the OS a while after it is freed (mimalloc's default):
/// a step of a large run frees the previous step's cells and allocates as
/// many again, and on a VM the kernel's zeroing of the pages mapped anew
/// was 6-20% of a step (docs/performance.md). The peak memory is the same;
/// only what a finished step freed stays mapped until the next one reuses it.
fn keep_freed_memory() {
    // SAFETY: a plain setter of a global option, called at the start of
    // `main`, before any thread is started.
    unsafe { libmimalloc_sys::mi_option_set(MI_OPTION_PURGE_DELAY, -1) }
}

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
    /// Run a scenario under several laws (default point, fixed, oracle) and
    /// compare them.
    Compare(cmd_run::CompareArgs),
    /// List the built-in scenarios and the example files under `scenarios/`.
    Scenarios,
    /// Work with one scenario (`scenario show NAME` prints it as TOML).
    Scenario(cmd_run::ScenarioArgs),
    /// Regenerate every figure and the report of an output folder.
    Plot(cmd_plot::PlotArgs),
    /// Run the decentralized swarm: one process per robot over Zenoh
    /// (hands over to the `trustcov-swarm` program; see `trustcov swarm --help`).
    #[command(disable_help_flag = true)]
    Swarm(cmd_swarm::SwarmArgs),
    /// Run a sweep (scenario x parameters x seeds), or merge sweep shards.
    Sweep(cmd_sweep::SweepArgs),
}

/// The command line, or the process ends: a usage error as clap reports it
/// (exit 2); `--help` and `--version` printed through [`stdout`] when
/// standard output is not a terminal, so that a closed pipe or a full disk is
/// reported as for any other output (clap itself ignores write errors).
fn parse_arguments() -> Cli {
    use std::io::IsTerminal;
    match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if e.use_stderr() || std::io::stdout().is_terminal() => e.exit(),
        Err(e) => {
            let code = match stdout::out!("{}", e.render()) {
                Ok(()) => 0,
                Err(err) => report(&err),
            };
            std::process::exit(code);
        }
    }
}

/// Prints `err` on standard error (nothing for a closed standard output) and
/// returns its exit code.
fn report(err: &CliError) -> i32 {
    if !matches!(err, CliError::BrokenPipe) {
        stdout::errln!("error: {err}");
    }
    err.exit_code()
}

fn main() {
    keep_freed_memory();
    let cli = parse_arguments();
    signals::install_cleanup();
    let result: Result<(), CliError> = match cli.command {
        Command::Diagram(args) => cmd_diagram::execute(args),
        Command::Run(args) => cmd_run::execute_run(args),
        Command::Compare(args) => cmd_run::execute_compare(args),
        Command::Scenarios => cmd_run::execute_list(),
        Command::Scenario(args) => cmd_run::execute_scenario(args),
        Command::Plot(args) => cmd_plot::execute(args),
        Command::Swarm(args) => cmd_swarm::execute(args),
        Command::Sweep(args) => cmd_sweep::execute(args),
    };
    if let Err(err) = result {
        std::process::exit(report(&err));
    }
}

#[cfg(test)]
mod allocator_tests {
    use super::*;

    #[test]
    fn option_15_is_the_purge_delay() {
        // Unset, the purge delay has the default of mimalloc v3 (the
        // version libmimalloc-sys builds: 1000 ms, `src/options.c`) and its
        // neighbors in the enum have theirs (eager commit delay 1, NUMA
        // nodes 0), so index 15 is the purge delay.
        let get = |option| unsafe { libmimalloc_sys::mi_option_get(option) };
        assert_eq!(get(MI_OPTION_PURGE_DELAY), 1000);
        assert_eq!(get(MI_OPTION_PURGE_DELAY - 1), 1);
        assert_eq!(get(MI_OPTION_PURGE_DELAY + 1), 0);
        keep_freed_memory();
        assert_eq!(get(MI_OPTION_PURGE_DELAY), -1);
    }
}
