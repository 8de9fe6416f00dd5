//! `trustcov swarm ...`: hands over to the `trustcov-swarm` program, which
//! runs the controller as one process per robot over Zenoh.
//!
//! The swarm lives in its own crate (`crates/trustcov-swarm`) so that the
//! default build of `trustcov` does not compile Zenoh. This command finds the
//! `trustcov-swarm` executable next to the running `trustcov` (both land in
//! `target/release/`), or else on `PATH`, and runs it with the same
//! arguments, so `trustcov swarm run paper-a` is `trustcov-swarm run paper-a`;
//! `trustcov swarm paper-a ...` (a scenario instead of a command) is short for
//! `trustcov swarm run paper-a ...`.

use crate::error::CliError;
use std::ffi::OsString;
use std::path::PathBuf;

/// The arguments, passed through unchanged.
#[derive(clap::Args, Debug)]
pub struct SwarmArgs {
    /// Arguments of `trustcov-swarm` (e.g. `run paper-a --mode sync`,
    /// `keygen --team T --n 10 --dir keys`, `--help`).
    #[arg(trailing_var_arg = true, allow_hyphen_values = true, num_args = 0..)]
    args: Vec<OsString>,
}

/// The program's name.
const PROGRAM: &str = "trustcov-swarm";

/// The commands of `trustcov-swarm` (and clap's `help`).
const COMMANDS: [&str; 5] = ["run", "robot", "keygen", "attack", "help"];

/// The arguments to hand over: unchanged when they start with a command or
/// an option, else `run` is put in front (`trustcov swarm SCENARIO ...`).
fn forwarded(args: Vec<OsString>) -> Vec<OsString> {
    let names_scenario = args.first().is_some_and(|first| {
        let first = first.to_string_lossy();
        !first.starts_with('-') && !COMMANDS.contains(&first.as_ref())
    });
    if names_scenario {
        std::iter::once(OsString::from("run")).chain(args).collect()
    } else {
        args
    }
}

/// Where `trustcov-swarm` is: beside this executable, or on `PATH`.
fn locate() -> Option<PathBuf> {
    let exe_name = format!("{PROGRAM}{}", std::env::consts::EXE_SUFFIX);
    let beside = std::env::current_exe()
        .ok()
        .and_then(|p| p.parent().map(|d| d.join(&exe_name)));
    if let Some(path) = beside.filter(|p| p.is_file()) {
        return Some(path);
    }
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join(&exe_name))
            .find(|p| p.is_file())
    })
}

/// Runs `trustcov-swarm` with the given arguments and exits with its code.
pub fn execute(args: SwarmArgs) -> Result<(), CliError> {
    let program = locate().ok_or_else(|| {
        CliError::Input(format!(
            "`trustcov swarm` needs the `{PROGRAM}` program, which is not built by default \
             (it brings in Zenoh): build it with `cargo build --release -p trustcov-swarm`, \
             or run it directly with `cargo run --release -p trustcov-swarm -- ...`"
        ))
    })?;
    let mut child = std::process::Command::new(&program)
        .args(forwarded(args.args))
        .spawn()
        .map_err(|e| CliError::Internal(format!("cannot start {}: {e}", program.display())))?;
    // A SIGTERM sent to `trustcov` alone must stop the swarm too, not orphan it.
    crate::signals::forward_to(child.id());
    let status = child
        .wait()
        .map_err(|e| CliError::Internal(format!("{}: {e}", program.display())))?;
    // A child stopped by a signal has no code: report it as 128 + signal, as shells do.
    #[cfg(unix)]
    let code = {
        use std::os::unix::process::ExitStatusExt;
        status
            .code()
            .unwrap_or_else(|| 128 + status.signal().unwrap_or(0))
    };
    #[cfg(not(unix))]
    let code = status.code().unwrap_or(1);
    std::process::exit(code);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strings(args: &[&str]) -> Vec<OsString> {
        args.iter().map(OsString::from).collect()
    }

    #[test]
    fn a_scenario_first_means_run_and_commands_pass_unchanged() {
        assert_eq!(
            forwarded(strings(&["paper-a", "--mode", "async"])),
            strings(&["run", "paper-a", "--mode", "async"])
        );
        assert_eq!(
            forwarded(strings(&["my.toml"])),
            strings(&["run", "my.toml"])
        );
        for unchanged in [
            &["run", "paper-a"][..],
            &["keygen", "--team", "T"],
            &["robot", "--id", "3"],
            &["--help"],
            &["help"],
            &[],
        ] {
            assert_eq!(forwarded(strings(unchanged)), strings(unchanged));
        }
    }
}
