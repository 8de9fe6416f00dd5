//! Measures how long plotting takes. With no argument, writes a
//! paper-a-sized synthetic run (10 robots, 1001 recorded steps) and times
//! `plot_run_with` on it; with `compare`, a synthetic comparison folder
//! (three such runs) and times `plot_compare_with`; with a folder, times
//! plotting that folder (a run or a comparison).
//!
//! `cargo run --release -p trustcov-viz --example plot_timing [compare|DIR]`

use std::path::PathBuf;
use std::time::Instant;
use trustcov_viz::testing::{write_compare_fixture, write_run_fixture, FixtureSpec};
use trustcov_viz::{plot_dir, PlotOptions};

fn main() {
    let arg = std::env::args().nth(1);
    let dir = match arg.as_deref() {
        None | Some("compare") => {
            let compare = arg.is_some();
            let dir = std::env::temp_dir().join(format!(
                "trustcov-plot-timing-{}{}",
                std::process::id(),
                if compare { "-compare" } else { "" }
            ));
            let spec = FixtureSpec::paper_a_like(10, 1000);
            let t = Instant::now();
            if compare {
                write_compare_fixture(&dir, &spec).expect("write fixture");
            } else {
                write_run_fixture(&dir, &spec).expect("write fixture");
            }
            println!(
                "synthetic {} (10 robots, 1001 recorded steps) written in {:.2} s",
                if compare { "comparison" } else { "run" },
                t.elapsed().as_secs_f64()
            );
            dir
        }
        Some(d) => PathBuf::from(d),
    };
    for (name, opts) in [
        (
            "figures + report, no animation",
            PlotOptions {
                animation: false,
                ..Default::default()
            },
        ),
        ("figures + animation + report", PlotOptions::default()),
    ] {
        let t = Instant::now();
        match plot_dir(&dir, &opts) {
            Ok(files) => println!(
                "{name}: {:.2} s, {} files",
                t.elapsed().as_secs_f64(),
                files.len()
            ),
            Err(e) => {
                eprintln!("error: {e}");
                std::process::exit(2);
            }
        }
    }
    for f in [
        "configuration.png",
        "cost.png",
        "weights.png",
        "animation.gif",
        "compare_configuration.png",
        "report.html",
    ] {
        if let Ok(m) = std::fs::metadata(dir.join(f)) {
            println!("  {f}: {} kB", m.len() / 1024);
        }
    }
    println!("output in {}", dir.display());
}
