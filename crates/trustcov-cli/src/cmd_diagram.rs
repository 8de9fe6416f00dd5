//! `trustcov diagram`: the power diagram of sites read from CSV, as JSON or
//! GeoJSON.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::ValueEnum;
use trustcov::density::{Density, DensitySpec, Uniform};
use trustcov::geometry::{power_diagram, validate_sites};
use trustcov::io::{
    fmt_number, parse_sites_csv_with_lines, read_data_text, read_spec_text, write_diagram,
    AtomicFile, DiagramDocument, DATA_MAX_BYTES,
};
use trustcov::{ConvexPolygon, Vec2};

use crate::error::CliError;

/// Output formats of `trustcov diagram`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum DiagramFormat {
    /// `{"cells": [...]}`, one entry per site.
    Json,
    /// A GeoJSON FeatureCollection, one Feature per site.
    Geojson,
}

/// Arguments of `trustcov diagram`.
#[derive(clap::Args, Debug)]
pub struct DiagramArgs {
    /// Sites as CSV with a header `x,y,w` (or `x,y` for equal weights); `-`
    /// reads standard input.
    pub sites: PathBuf,
    /// The environment as a box `x0,y0,x1,y1`.
    #[arg(
        long = "box",
        value_name = "X0,Y0,X1,Y1",
        conflicts_with = "polygon",
        allow_hyphen_values = true
    )]
    pub bbox: Option<String>,
    /// The environment as a convex polygon `x,y;x,y;...`, counter-clockwise.
    #[arg(long, value_name = "X,Y;X,Y;...", allow_hyphen_values = true)]
    pub polygon: Option<String>,
    /// A TOML file with a `[density]` table, as in scenario files (default:
    /// uniform density 1, so that mass = area).
    #[arg(long, value_name = "FILE.toml", conflicts_with = "raster")]
    pub density: Option<PathBuf>,
    /// A raster density (CSV, PGM or PNG) laid over the environment's
    /// bounding box; shorthand for a `kind = "raster"` density.
    #[arg(long, value_name = "FILE")]
    pub raster: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = DiagramFormat::Json)]
    pub format: DiagramFormat,
    /// Write to this file (atomically; a new path or a regular file) instead
    /// of standard output; `-` is standard output.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Write JSON on one line instead of indented.
    #[arg(long)]
    pub compact: bool,
}

/// Runs `trustcov diagram`.
pub fn execute(args: DiagramArgs) -> Result<(), CliError> {
    // The destination is checked (and its temporary file created) first.
    let out = match &args.out {
        Some(path) if path.as_os_str() != "-" => {
            Some(AtomicFile::begin(path).map_err(|e| CliError::Input(format!("--out {e}")))?)
        }
        _ => None,
    };
    let environment = parse_environment(args.bbox.as_deref(), args.polygon.as_deref())?;
    let text = read_input(&args.sites)?;
    let (sites, lines) = parse_sites_csv_with_lines(&text)
        .map_err(|e| CliError::Input(format!("{}: {e}", args.sites.display())))?;
    drop(text);
    validate_sites(&sites, &environment).map_err(|e| match e.site() {
        Some(index) => {
            let line = lines[index];
            CliError::Input(format!("{}: line {line}: {e}", args.sites.display()))
        }
        None => CliError::Input(e.to_string()),
    })?;
    let density = load_density(
        args.density.as_deref(),
        args.raster.as_deref(),
        &environment,
    )?;
    let diagram = power_diagram(&sites, &environment);
    // Streamed cell by cell: no second copy of the diagram in memory.
    let document = match args.format {
        DiagramFormat::Json => DiagramDocument::Json,
        DiagramFormat::Geojson => DiagramDocument::Geojson,
    };
    let pretty = !args.compact;
    let write = |w: &mut dyn std::io::Write| {
        write_diagram(w, document, &diagram, &sites, density.as_ref(), pretty)
    };
    match out {
        Some(file) => {
            let path = args.out.as_deref().unwrap_or(Path::new("-"));
            file.commit_with(write)
                .map_err(|e| CliError::Internal(format!("cannot write {}: {e}", path.display())))
        }
        None => {
            use std::io::Write;
            let mut stdout = std::io::BufWriter::with_capacity(1 << 20, std::io::stdout().lock());
            write(&mut stdout)
                .and_then(|_| stdout.flush())
                .map_err(crate::stdout::write_error)
        }
    }
}

/// The sites file's text, read with the size cap of data files
/// ([`DATA_MAX_BYTES`]); standard input is capped the same way.
fn read_input(path: &Path) -> Result<String, CliError> {
    if path.as_os_str() == "-" {
        let mut text = String::new();
        std::io::Read::read_to_string(
            &mut std::io::Read::take(std::io::stdin(), DATA_MAX_BYTES + 1),
            &mut text,
        )
        .map_err(|e| CliError::Input(format!("cannot read standard input: {e}")))?;
        if text.len() as u64 > DATA_MAX_BYTES {
            return Err(CliError::Input(format!(
                "standard input: more than {DATA_MAX_BYTES} bytes, the most trustcov reads as sites"
            )));
        }
        Ok(text)
    } else {
        read_data_text(path)
            .map_err(|e| CliError::Input(format!("cannot read {}: {e}", path.display())))
    }
}

/// The environment from `--box x0,y0,x1,y1` or `--polygon "x,y;x,y;..."`.
pub fn parse_environment(
    bbox: Option<&str>,
    polygon: Option<&str>,
) -> Result<ConvexPolygon, CliError> {
    match (bbox, polygon) {
        (Some(text), None) => {
            let v = parse_numbers(text, "--box")?;
            if v.len() != 4 {
                return Err(CliError::Input(format!(
                    "--box: expected 4 numbers x0,y0,x1,y1, got {} in `{text}`",
                    v.len()
                )));
            }
            ConvexPolygon::rectangle(v[0], v[1], v[2], v[3])
                .map_err(|e| CliError::Input(format!("--box {text}: {e}")))
        }
        (None, Some(text)) => {
            let mut vertices = Vec::new();
            for (k, pair) in text
                .split(';')
                .map(str::trim)
                .filter(|p| !p.is_empty())
                .enumerate()
            {
                let v = parse_numbers(pair, "--polygon")?;
                if v.len() != 2 {
                    return Err(CliError::Input(format!(
                        "--polygon: vertex {k} is `{pair}`; expected `x,y`"
                    )));
                }
                vertices.push(Vec2::new(v[0], v[1]));
            }
            ConvexPolygon::new(vertices).map_err(|e| CliError::Input(format!("--polygon: {e}")))
        }
        (None, None) => Err(CliError::Input(
            "give the environment with --box x0,y0,x1,y1 or --polygon \"x,y;x,y;...\"".into(),
        )),
        (Some(_), Some(_)) => Err(CliError::Input(
            "give either --box or --polygon, not both".into(),
        )),
    }
}

fn parse_numbers(text: &str, flag: &str) -> Result<Vec<f64>, CliError> {
    text.split(',')
        .map(|t| {
            let t = t.trim();
            match t.parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(v) => Err(CliError::Input(format!(
                    "{flag}: {} is not finite",
                    fmt_number(v)
                ))),
                Err(_) => Err(CliError::Input(format!("{flag}: `{t}` is not a number"))),
            }
        })
        .collect()
}

fn load_density(
    toml_path: Option<&Path>,
    raster: Option<&Path>,
    environment: &ConvexPolygon,
) -> Result<Arc<dyn Density>, CliError> {
    let (spec, base_dir) = match (toml_path, raster) {
        (Some(path), _) => {
            let text = read_spec_text(path)
                .map_err(|e| CliError::Input(format!("cannot read {}: {e}", path.display())))?;
            #[derive(serde::Deserialize)]
            #[serde(deny_unknown_fields)]
            struct DensityFile {
                density: DensitySpec,
            }
            let file: DensityFile = toml::from_str(&text)
                .map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
            (file.density, path.parent().map(Path::to_path_buf))
        }
        (None, Some(path)) => (
            DensitySpec::Raster {
                path: path.to_path_buf(),
                scale: 1.0,
                floor: 0.0,
            },
            None,
        ),
        (None, None) => return Ok(Arc::new(Uniform::default())),
    };
    spec.build(environment, base_dir.as_deref())
        .map_err(|e| CliError::Input(format!("density: {e}")))
}
