//! `trustcov-peer`: the trustcov side of the peer benchmark
//! (`bench/peers/run.sh`) and the measurement studies of docs/performance.md.
//!
//! ```text
//! trustcov-peer sites DIR N uniform|clustered   # writes DIR/{uniform,clustered}_N.{bin,csv}
//! trustcov-peer time FILE.bin REPEATS           # one JSON line (threads: RAYON_NUM_THREADS)
//! trustcov-peer riemann                         # exact vs grid sums, JSON
//! trustcov-peer convergence N TOL SIM_CAP WALL_CAP SERIES.csv   # JSON
//! ```

mod convergence;
mod memory;
mod pipeline;
mod riemann_study;
mod sites;
// The benchmarks' site generator, shared with the core's tests and examples.
#[path = "../../../../crates/trustcov/tests/common/sites.rs"]
#[allow(dead_code)] // the lattice is for the tests
mod shared_sites;

use std::path::{Path, PathBuf};

// The allocator the `trustcov` binary and the criterion benches use,
// configured as the binary configures it (freed memory stays mapped:
// `mi_option_purge_delay`, index 15, set to -1; see crates/trustcov-cli's
// main.rs), so that the best of K runs reuses the pages of the runs
// before it, as the peers' allocators let them do.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn arg<T: std::str::FromStr>(args: &[String], i: usize, what: &str) -> Result<T, String> {
    let raw = args
        .get(i)
        .ok_or_else(|| format!("missing argument {i}: {what}"))?;
    raw.parse()
        .map_err(|_| format!("argument {i} ({what}) is `{raw}`, not valid"))
}

fn main_result() -> Result<(), String> {
    // SAFETY: a plain setter of a global option, before any thread starts.
    unsafe { libmimalloc_sys::mi_option_set(15, -1) };
    let args: Vec<String> = std::env::args().collect();
    match args.get(1).map(String::as_str) {
        Some("sites") => {
            let dir = PathBuf::from(arg::<String>(&args, 2, "output folder")?);
            let n: usize = arg(&args, 3, "number of sites")?;
            let name: String = arg(&args, 4, "distribution")?;
            let distribution = sites::Distribution::parse(&name)?;
            let set = sites::generate(n, distribution, 7);
            let stem = dir.join(format!("{name}_{n}"));
            let io = |e: std::io::Error| format!("{}: {e}", stem.display());
            sites::write_bin(&stem.with_extension("bin"), &set).map_err(io)?;
            sites::write_csv(&stem.with_extension("csv"), &set).map_err(io)?;
            Ok(())
        }
        Some("time") => {
            let path: String = arg(&args, 2, "sites .bin file")?;
            let repeats: usize = arg(&args, 3, "repeats")?;
            let set = sites::read_bin(Path::new(&path))?;
            println!("{}", pipeline::time(&set, repeats));
            Ok(())
        }
        Some("riemann") => {
            println!("{}", riemann_study::run(&[100, 200, 400, 800]));
            Ok(())
        }
        Some("convergence") => {
            let n: usize = arg(&args, 2, "robots")?;
            let tolerance: f64 = arg(&args, 3, "tolerance")?;
            let sim_cap: f64 = arg(&args, 4, "simulated-time cap, s")?;
            let wall_cap: f64 = arg(&args, 5, "wall-time cap, s")?;
            let series: String = arg(&args, 6, "series CSV")?;
            let summary = convergence::run(n, tolerance, sim_cap, wall_cap, Path::new(&series));
            println!("{summary}");
            Ok(())
        }
        _ => {
            Err("usage: trustcov-peer sites|time|riemann|convergence ... (see src/main.rs)".into())
        }
    }
}

fn main() {
    if let Err(e) = main_result() {
        eprintln!("trustcov-peer: {e}");
        std::process::exit(2);
    }
}
