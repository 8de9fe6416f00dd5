//! Measures how long plotting takes: writes a paper-a-sized synthetic run
//! (10 robots, 1001 recorded steps) or uses the folder given as argument, then
//! times `plot_run` on it.
//!
//! `cargo run --release -p trustcov-viz --example plot_timing [DIR]`

use std::time::Instant;
use trustcov_viz::testing::{write_run_fixture, FixtureSpec};

fn main() {
    let arg = std::env::args().nth(1);
    let tmp;
    let dir = match arg {
        Some(d) => std::path::PathBuf::from(d),
        None => {
            tmp = std::env::temp_dir().join(format!("trustcov-plot-timing-{}", std::process::id()));
            let t = Instant::now();
            write_run_fixture(&tmp, &FixtureSpec::paper_a_like(10, 1000)).expect("write fixture");
            println!("synthetic run (10 robots, 1001 recorded steps) written in {:.2} s", t.elapsed().as_secs_f64());
            tmp.clone()
        }
    };
    for (name, opts) in [
        ("figures + report, no animation", trustcov_viz::PlotOptions { animation: false, ..Default::default() }),
        ("figures + animation + report", trustcov_viz::PlotOptions::default()),
    ] {
        let t = Instant::now();
        let files = trustcov_viz::plot_run_with(&dir, &opts).expect("plot");
        println!("{name}: {:.2} s, {} files", t.elapsed().as_secs_f64(), files.len());
    }
    for f in ["configuration.png", "cost.png", "weights.png", "animation.gif", "report.html"] {
        if let Ok(m) = std::fs::metadata(dir.join(f)) {
            println!("  {f}: {} kB", m.len() / 1024);
        }
    }
    println!("output in {}", dir.display());
}
