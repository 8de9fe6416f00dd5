//! `trustcov run`, `compare`, `scenarios` and `scenario show`.

use crate::error::CliError;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use trustcov::model::TrustLaw;
use trustcov::simulation::output::{
    write_compare_file, write_folder_atomically, write_run_files, OutputError,
};
use trustcov::simulation::records::Summary;
use trustcov::simulation::scenario::default_out_dir;
use trustcov::simulation::{compare, run, Overrides, Scenario, ScenarioError, COMPARE_LAWS};

/// Arguments of `trustcov run`.
#[derive(clap::Args, Debug)]
pub struct RunArgs {
    /// A built-in scenario (`trustcov scenarios` lists them) or a TOML file.
    pub scenario: String,
    /// Output folder (default `out/NAME`). Replaced only when the run succeeds.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Trust law: point (eq. 14), boundary (eq. 9), fixed or oracle.
    #[arg(long)]
    pub law: Option<TrustLaw>,
    /// Options shared with `compare`.
    #[command(flatten)]
    pub options: RunOptions,
}

/// Arguments of `trustcov compare`.
#[derive(clap::Args, Debug)]
pub struct CompareArgs {
    /// A built-in scenario or a TOML file.
    pub scenario: String,
    /// Output folder (default `out/NAME-compare`), with one subfolder per law
    /// (`point/`, `fixed/`, `oracle/`) and `compare.json`.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Options shared with `run`.
    #[command(flatten)]
    pub options: RunOptions,
}

/// The options `run` and `compare` share.
#[derive(clap::Args, Debug)]
pub struct RunOptions {
    /// End time, seconds.
    #[arg(long, value_name = "T", allow_hyphen_values = true)]
    pub t_end: Option<f64>,
    /// Time step, seconds.
    #[arg(long, value_name = "DT", allow_hyphen_values = true)]
    pub dt: Option<f64>,
    /// Seed of the random initial placement.
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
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
        /// A built-in scenario or a TOML file.
        name: String,
    },
}

fn input(e: ScenarioError) -> CliError {
    CliError::Input(e.to_string())
}

fn internal(e: OutputError) -> CliError {
    CliError::Internal(e.to_string())
}

impl From<OutputError> for CliError {
    fn from(e: OutputError) -> Self {
        internal(e)
    }
}

fn load(name: &str, o: &Overrides) -> Result<Scenario, CliError> {
    let mut s = Scenario::load(name).map_err(input)?;
    s.apply_overrides(o).map_err(input)?;
    Ok(s)
}

fn progress_bar(total: u64, quiet: bool, label: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
    if quiet || !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    if let Ok(style) =
        ProgressStyle::with_template("{prefix:>10} [{bar:40}] {pos}/{len} steps ({eta} left)")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(label.to_string());
    bar
}

fn plot_warning(what: &str, r: Result<Vec<PathBuf>, trustcov_viz::VizError>) {
    if let Err(e) = r {
        eprintln!("warning: the {what} figures could not be drawn: {e}");
    }
}

fn print_summary(s: &Summary, dir: &Path) {
    let m = &s.metrics;
    let x = &s.final_state.w_minus_h;
    let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    println!(
        "{}: {} law, {} robots, {} steps of {} s, t = {} s",
        s.scenario, s.law, s.n, s.steps, s.dt, s.final_state.t
    );
    println!(
        "  w - h         {lo:.4} .. {hi:.4} (spread {:.2e})",
        m.w_minus_h_spread_final
    );
    println!(
        "  cost W        {:.6} -> {:.6} (largest one-step increase {:.2e})",
        m.cost_W_initial, m.cost_W_final, m.cost_W_max_increase
    );
    println!("  cost H        {:.6}", m.cost_H_final);
    println!("  sensing cost  {:.6}", m.sensing_cost_final);
    println!("  max |p - C|   {:.2e}", m.max_centroid_distance_final);
    println!(
        "  empty cells   {} step(s); converged: {}",
        m.empty_cell_steps,
        if m.converged { "yes" } else { "no" }
    );
    println!("  outputs       {}", dir.display());
    print_report_line(dir, "  report        ");
}

/// Points at the HTML report when the run drew one.
fn print_report_line(dir: &Path, label: &str) {
    let report = dir.join("report.html");
    if report.exists() {
        println!("{label}{} (open it in a browser)", report.display());
    }
}

/// Runs `trustcov run`.
pub fn execute_run(args: RunArgs) -> Result<(), CliError> {
    let scenario = load(
        &args.scenario,
        &Overrides {
            law: args.law,
            t_end: args.options.t_end,
            dt: args.options.dt,
            seed: args.options.seed,
        },
    )?;
    let setup = scenario.prepare().map_err(input)?;
    let dir = args.out.unwrap_or_else(|| default_out_dir(&scenario.name));
    let bar = progress_bar(
        setup.steps,
        args.options.quiet,
        setup.simulator.control.law.name(),
    );
    let out = run(&setup, &mut |step, _| bar.set_position(step));
    bar.finish_and_clear();
    write_folder_atomically(&dir, |tmp| -> Result<(), CliError> {
        write_run_files(tmp, &out)?;
        if !args.options.no_plots {
            plot_warning("run", trustcov_viz::plot_run(tmp));
        }
        Ok(())
    })?;
    if !args.options.quiet {
        print_summary(&out.summary, &dir);
    }
    Ok(())
}

/// Runs `trustcov compare`.
pub fn execute_compare(args: CompareArgs) -> Result<(), CliError> {
    let scenario = load(
        &args.scenario,
        &Overrides {
            law: None,
            t_end: args.options.t_end,
            dt: args.options.dt,
            seed: args.options.seed,
        },
    )?;
    // Validate every law's setup before running any of them.
    for law in COMPARE_LAWS {
        let mut s = scenario.clone();
        s.apply_overrides(&Overrides {
            law: Some(law),
            ..Overrides::default()
        })
        .and_then(|()| s.prepare().map(|_| ()))
        .map_err(input)?;
    }
    let dir = args
        .out
        .unwrap_or_else(|| default_out_dir(&format!("{}-compare", scenario.name)));
    let total = scenario.prepare().map_err(input)?.steps;
    let bars: Vec<ProgressBar> = COMPARE_LAWS
        .iter()
        .map(|l| progress_bar(total, args.options.quiet, l.name()))
        .collect();
    let result = compare(&scenario, &COMPARE_LAWS, &mut |k, step, _| {
        bars[k].set_position(step);
        if step == total {
            bars[k].finish_and_clear();
        }
    })
    .map_err(input)?;
    for b in &bars {
        b.finish_and_clear();
    }
    write_folder_atomically(&dir, |tmp| -> Result<(), CliError> {
        for (law, out) in &result.runs {
            let sub = tmp.join(law.name());
            std::fs::create_dir(&sub).map_err(|e| OutputError::new(&sub, e))?;
            write_run_files(&sub, out)?;
        }
        write_compare_file(tmp, &result.summary)?;
        if !args.options.no_plots {
            plot_warning("comparison", trustcov_viz::plot_compare(tmp));
        }
        Ok(())
    })?;
    if !args.options.quiet {
        println!(
            "{} compared under {} laws:",
            result.summary.scenario,
            result.runs.len()
        );
        println!(
            "  {:<9} {:>16} {:>16} {:>12}",
            "law", "sensing cost S", "cost W", "spread w-h"
        );
        for e in &result.summary.runs {
            println!(
                "  {:<9} {:>16.6} {:>16.6} {:>12.2e}",
                e.law, e.sensing_cost_final, e.cost_W_final, e.w_minus_h_spread_final
            );
        }
        println!("  outputs   {}", dir.display());
        print_report_line(&dir, "  report    ");
    }
    Ok(())
}

/// Runs `trustcov scenarios`.
pub fn execute_list() -> Result<(), CliError> {
    for name in Scenario::builtin_names() {
        let s = Scenario::builtin(name).map_err(|e| CliError::Internal(e.to_string()))?;
        println!("{name:<10} {}", s.description);
    }
    Ok(())
}

/// Runs `trustcov scenario`.
pub fn execute_scenario(args: ScenarioArgs) -> Result<(), CliError> {
    match args.action {
        ScenarioAction::Show { name } => {
            if let Some(text) = Scenario::builtin_toml(&name) {
                print!("{text}");
            } else {
                let s = Scenario::load(&name).map_err(input)?;
                print!("{}", s.to_toml());
            }
            Ok(())
        }
    }
}
