//! `trustcov run`, `compare`, `scenarios` and `scenario show`.

use crate::args;
use crate::error::CliError;
use crate::progress::progress_bar;
use crate::source::{self, Source};
use crate::stdout::{out, outln};
use std::path::{Path, PathBuf};
use trustcov::io::fmt_number;
use trustcov::model::TrustLaw;
use trustcov::simulation::output::{
    write_compare_file, write_marker, OutputError, PendingFolder, RunFilesWriter,
};
use trustcov::simulation::records::{CompareSummary, Summary, TRUSTCOV_VERSION};
use trustcov::simulation::{
    compare_entry, run_into, with_law, Overrides, Scenario, ScenarioError, Setup, COMPARE_LAWS,
};

/// Runs longer than this many steps are refused unless `--max-steps` allows
/// them.
pub const DEFAULT_MAX_STEPS: u64 = 10_000_000;

/// Arguments of `trustcov run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// A built-in scenario, an example under `scenarios/` by name
    /// (`trustcov scenarios` lists both) or a TOML file.
    pub scenario: String,
    /// Output folder (default `out/NAME` for a built-in, `out/STEM` for a
    /// file). Replaced only when the run succeeds, and only when it is empty or
    /// holds nothing but an earlier run of the same scenario (see `--force`).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Trust law: point (eq. 14), boundary (eq. 9), fixed, oracle, resilient
    /// or heavy-ball (eq. 14 with momentum, `control.momentum`).
    #[arg(long)]
    pub law: Option<TrustLaw>,
    /// Options shared with `compare`.
    #[command(flatten)]
    pub options: RunOptions,
}

/// Arguments of `trustcov compare`.
#[derive(clap::Args, Debug)]
pub struct CompareArgs {
    /// A built-in scenario, an example by name or a TOML file.
    pub scenario: String,
    /// Output folder (default `out/NAME-compare`), with one subfolder per law
    /// and `compare.json`.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// The laws to compare, in order.
    #[arg(long, value_delimiter = ',', default_values_t = COMPARE_LAWS)]
    pub laws: Vec<TrustLaw>,
    /// Options shared with `run`.
    #[command(flatten)]
    pub options: RunOptions,
}

/// The options `run` and `compare` share.
#[derive(clap::Args, Debug)]
pub struct RunOptions {
    /// End time, seconds.
    #[arg(long, value_name = "T", allow_hyphen_values = true, value_parser = args::real)]
    pub t_end: Option<f64>,
    /// Time step, seconds.
    #[arg(long, value_name = "DT", allow_hyphen_values = true, value_parser = args::real)]
    pub dt: Option<f64>,
    /// Seed of the random initial placement (a non-negative integer).
    #[arg(long, value_name = "S", allow_hyphen_values = true, value_parser = args::seed)]
    pub seed: Option<u64>,
    /// Refuse runs of more steps than this (t_end / dt); default 1e7.
    #[arg(long, value_name = "N", allow_hyphen_values = true, value_parser = args::step_count)]
    pub max_steps: Option<u64>,
    /// Write into the output folder even when it holds files trustcov did not
    /// write (they are kept; only trustcov's own files are replaced), or the
    /// output of another scenario (of the same command).
    #[arg(long)]
    pub force: bool,
    /// Robots to highlight in the weights and w - h plots, numbered from 1 as
    /// in the figures (e.g. `--highlight 2,3`).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true, value_parser = args::robot)]
    pub highlight: Option<Vec<usize>>,
    /// No progress bar and no summary on the terminal.
    #[arg(long)]
    pub quiet: bool,
    /// Do not draw the figures.
    #[arg(long)]
    pub no_plots: bool,
}

/// Arguments of `trustcov scenario`.
#[derive(clap::Args, Debug)]
pub struct ScenarioArgs {
    /// What to do with the scenario.
    #[command(subcommand)]
    pub action: ScenarioAction,
}

/// `trustcov scenario` subcommands.
#[derive(clap::Subcommand, Debug)]
pub enum ScenarioAction {
    /// Print a scenario as TOML, to copy and edit.
    Show {
        /// A built-in scenario, an example by name or a TOML file.
        name: String,
    },
}

fn input(e: ScenarioError) -> CliError {
    CliError::Input(e.to_string())
}

impl From<OutputError> for CliError {
    fn from(e: OutputError) -> Self {
        if e.refused {
            CliError::Input(format!("--out {e}"))
        } else {
            CliError::Internal(e.to_string())
        }
    }
}

fn load(name: &str, o: &Overrides) -> Result<Source, CliError> {
    let mut src = source::load(name)?;
    src.scenario.apply_overrides(o).map_err(input)?;
    Ok(src)
}

fn overrides(o: &RunOptions, law: Option<TrustLaw>) -> Overrides {
    Overrides {
        law,
        t_end: o.t_end,
        dt: o.dt,
        seed: o.seed,
    }
}

/// Refuses a run longer than the step limit, naming dt and the step count.
fn check_steps(setup: &Setup, o: &RunOptions) -> Result<(), CliError> {
    let limit = o.max_steps.unwrap_or(DEFAULT_MAX_STEPS);
    if setup.steps > limit {
        let i = &setup.scenario.integration;
        return Err(CliError::Input(format!(
            "t_end = {} s with dt = {} s is {} steps, more than the limit of {}; \
             use a larger dt or a smaller t_end, or allow it with --max-steps {}",
            fmt_number(i.t_end),
            fmt_number(i.dt),
            setup.steps,
            limit,
            setup.steps
        )));
    }
    Ok(())
}

/// The plot options of `run` and `compare`: `--highlight` (1-based, checked
/// against the number of robots).
fn plot_options(o: &RunOptions, n: usize) -> Result<trustcov_viz::PlotOptions, CliError> {
    let highlight = match &o.highlight {
        Some(list) => {
            if let Some(bad) = list.iter().find(|&&i| i > n) {
                return Err(CliError::Input(format!(
                    "--highlight {bad}: there are {n} robots, numbered 1 to {n}"
                )));
            }
            Some(list.iter().map(|i| i - 1).collect())
        }
        None => None,
    };
    Ok(trustcov_viz::PlotOptions {
        highlight,
        ..trustcov_viz::PlotOptions::default()
    })
}

fn plot_warning(what: &str, r: Result<Vec<PathBuf>, trustcov_viz::VizError>) {
    if let Err(e) = r {
        crate::stdout::errln!("warning: the {what} figures could not be drawn: {e}");
    }
}

/// Runs one prepared setup into `dir`, streaming its records, with a
/// progress bar of its own; returns the summary as written.
fn run_to_folder(
    setup: &Setup,
    dir: &Path,
    command: &str,
    quiet: bool,
) -> Result<Summary, CliError> {
    let mut writer = RunFilesWriter::create(dir)?;
    let bar = progress_bar(setup.steps, quiet, setup.simulator.control.law.name());
    let result = run_into(setup, &mut writer, &mut |step, _| bar.set_position(step));
    bar.finish_and_clear();
    let mut summary = result.map_err(|e| CliError::Internal(format!("{}: {e}", dir.display())))?;
    summary.command = command.to_string();
    writer.finish(&mut summary)?;
    Ok(summary)
}

fn print_summary(s: &Summary, dir: &Path) -> Result<(), CliError> {
    let m = &s.metrics;
    let x = &s.final_state.w_minus_h;
    let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    outln!(
        "{}: {} law, {} robots, {} steps of {} s, t = {} s",
        s.scenario,
        s.law,
        s.n,
        s.steps,
        s.dt,
        s.final_state.t
    )?;
    outln!(
        "  w - h         {lo:.4} .. {hi:.4} (spread {:.2e})",
        m.w_minus_h_spread_final
    )?;
    outln!(
        "  cost W        {:.6} -> {:.6} (largest one-step increase {:.2e})",
        m.cost_W_initial,
        m.cost_W_final,
        m.cost_W_max_increase
    )?;
    outln!("  cost H        {:.6}", m.cost_H_final)?;
    outln!("  sensing cost  {:.6}", m.sensing_cost_final)?;
    outln!("  max |p - C|   {:.2e}", m.max_centroid_distance_final)?;
    outln!(
        "  empty cells   {} step(s); converged: {}",
        m.empty_cell_steps,
        m.convergence_text(s.law)
    )?;
    outln!("  outputs       {}", dir.display())?;
    print_report_line(dir, "  report        ")
}

/// Points at the HTML report when the run drew one.
fn print_report_line(dir: &Path, label: &str) -> Result<(), CliError> {
    let report = dir.join("report.html");
    if report.exists() {
        outln!("{label}{} (open it in a browser)", report.display())?;
    }
    Ok(())
}

fn drawing_line(quiet: bool) {
    if !quiet {
        crate::stdout::errln!("drawing figures and the report...");
    }
}

/// Runs `trustcov run`.
pub fn execute_run(args: RunArgs) -> Result<(), CliError> {
    let o = &args.options;
    let src = load(&args.scenario, &overrides(o, args.law))?;
    let setup = src.scenario.prepare().map_err(input)?;
    check_steps(&setup, o)?;
    let plot = plot_options(o, setup.initial.len())?;
    let dir = args.out.clone().unwrap_or_else(|| src.default_out_dir(""));
    // The destination is checked, locked and given its temporary folder
    // before the simulation starts.
    let pending = PendingFolder::begin(&dir, &src.marker("run"), o.force)?;
    let summary = run_to_folder(&setup, pending.path(), &args::command_line(), o.quiet)?;
    if !o.no_plots {
        drawing_line(o.quiet);
        plot_warning("run", trustcov_viz::plot_run_with(pending.path(), &plot));
    }
    pending.commit()?;
    if !o.quiet {
        print_summary(&summary, &dir)?;
    }
    Ok(())
}

/// Runs `trustcov compare`.
pub fn execute_compare(args: CompareArgs) -> Result<(), CliError> {
    let o = &args.options;
    let src = load(&args.scenario, &overrides(o, None))?;
    for (k, law) in args.laws.iter().enumerate() {
        if args.laws[..k].contains(law) {
            return Err(CliError::Input(format!("--laws: `{law}` is given twice")));
        }
    }
    if args.laws.is_empty() {
        return Err(CliError::Input("--laws: give at least one law".into()));
    }
    // Validate every law's setup before running any of them.
    let mut setups = Vec::new();
    for &law in &args.laws {
        let setup = with_law(&src.scenario, law)
            .and_then(|s| s.prepare())
            .map_err(input)?;
        check_steps(&setup, o)?;
        setups.push(setup);
    }
    let plot = plot_options(o, setups[0].initial.len())?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| src.default_out_dir("-compare"));
    let pending = PendingFolder::begin(&dir, &src.marker("compare"), o.force)?;
    let command = args::command_line();
    let mut entries = Vec::new();
    for setup in &setups {
        let law = setup.simulator.control.law;
        let sub = pending.path().join(law.name());
        std::fs::create_dir(&sub).map_err(|e| OutputError::new(&sub, e))?;
        let summary = run_to_folder(setup, &sub, &command, o.quiet)?;
        write_marker(&sub, &src.marker("run"))?;
        entries.push(compare_entry(&summary));
    }
    let table = CompareSummary {
        scenario: src.scenario.name.clone(),
        runs: entries,
        trustcov_version: TRUSTCOV_VERSION.to_string(),
        command,
        files: Default::default(),
    };
    write_compare_file(pending.path(), &table)?;
    if !o.no_plots {
        drawing_line(o.quiet);
        plot_warning(
            "comparison",
            trustcov_viz::plot_compare_with(pending.path(), &plot),
        );
    }
    pending.commit()?;
    if !o.quiet {
        outln!(
            "{} compared under {} laws:",
            table.scenario,
            table.runs.len()
        )?;
        outln!(
            "  {:<9} {:>16} {:>16} {:>12}",
            "law",
            "sensing cost S",
            "cost W",
            "spread w-h"
        )?;
        for e in &table.runs {
            outln!(
                "  {:<9} {:>16.6} {:>16.6} {:>12.2e}",
                e.law,
                e.sensing_cost_final,
                e.cost_W_final,
                e.w_minus_h_spread_final
            )?;
        }
        outln!("  outputs   {}", dir.display())?;
        print_report_line(&dir, "  report    ")?;
    }
    Ok(())
}

/// Runs `trustcov scenarios`: the built-ins, then the example files.
pub fn execute_list() -> Result<(), CliError> {
    for name in Scenario::builtin_names() {
        let s = Scenario::builtin(name).map_err(|e| CliError::Internal(e.to_string()))?;
        outln!("{name:<16} {}", s.description)?;
    }
    for (name, path) in source::examples() {
        let description = Scenario::load(&path.to_string_lossy())
            .map(|s| s.description)
            .unwrap_or_else(|e| format!("(does not load: {e})"));
        outln!("{name:<16} {description} [{}]", path.display())?;
    }
    Ok(())
}

/// Runs `trustcov scenario`.
pub fn execute_scenario(args: ScenarioArgs) -> Result<(), CliError> {
    match args.action {
        ScenarioAction::Show { name } => {
            if let Some(text) = Scenario::builtin_toml(&name) {
                out!("{text}")?;
            } else {
                out!("{}", source::load(&name)?.scenario.to_toml())?;
            }
            Ok(())
        }
    }
}
