//! What the figures draw besides the records: the power cells and ordinary
//! Voronoi cells recomputed from (p, w), and the density for the background.

use std::path::Path;
use trustcov::density::DensitySpec;
use trustcov::geometry::{power_diagram, Site};
use trustcov::{ConvexPolygon, Vec2};

/// The power cells (eq. 1) of robots at `p` with weights `w`, clipped to the
/// environment; an empty cell has no vertices.
pub fn power_cells(p: &[Vec2], w: &[f64], environment: &ConvexPolygon) -> Vec<Vec<Vec2>> {
    let sites: Vec<Site> = p.iter().zip(w).map(|(&p, &w)| Site::new(p, w)).collect();
    power_diagram(&sites, environment)
        .cells()
        .map(|c| {
            if c.is_empty() {
                Vec::new()
            } else {
                c.vertices.to_vec()
            }
        })
        .collect()
}

/// The ordinary Voronoi cells (eq. 1 with equal weights) of robots at `p`.
pub fn voronoi_cells(p: &[Vec2], environment: &ConvexPolygon) -> Vec<Vec<Vec2>> {
    power_cells(p, &vec![0.0; p.len()], environment)
}

/// A density that can be evaluated at a point, for the background shading.
pub type DensityField = Box<dyn Fn(Vec2) -> f64 + Send + Sync>;

/// Why the density of a scenario could not be read.
pub type DensityProblem = String;

/// The density of the scenario written in `scenario_toml`, built by the core
/// (`DensitySpec::build`, relative raster paths resolved against `base_dir`),
/// or `None` when it is uniform (no shading is drawn then). A missing
/// `[density]` table means uniform, as in scenario files.
pub fn density_field(
    scenario_toml: &str,
    environment: &ConvexPolygon,
    base_dir: Option<&Path>,
) -> Result<Option<DensityField>, DensityProblem> {
    let doc: toml::Table = scenario_toml
        .parse()
        .map_err(|e| format!("scenario_toml is not valid TOML: {e}"))?;
    let Some(table) = doc.get("density") else {
        return Ok(None);
    };
    let spec: DensitySpec = table
        .clone()
        .try_into()
        .map_err(|e| format!("scenario_toml: [density]: {e}"))?;
    if matches!(spec, DensitySpec::Uniform { .. }) {
        return Ok(None);
    }
    let density = spec
        .build(environment, base_dir)
        .map_err(|e| format!("scenario_toml: {e}"))?;
    Ok(Some(Box::new(move |q| density.value(q))))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env() -> ConvexPolygon {
        ConvexPolygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap()
    }

    #[test]
    fn uniform_or_missing_density_has_no_shading() {
        assert!(density_field("name = 'x'", &env(), None).unwrap().is_none());
        let t = "[density]\nkind = 'uniform'\nvalue = 2.0\n";
        assert!(density_field(t, &env(), None).unwrap().is_none());
    }

    #[test]
    fn gaussian_mixture_matches_its_formula() {
        let t = "[density]\nkind = 'gaussian-mixture'\nfloor = 0.1\ncomponents = [ { mean = [2.0, 3.0], sigma = 1.5, amplitude = 2.0 } ]\n";
        let f = density_field(t, &env(), None).unwrap().unwrap();
        assert!((f(Vec2::new(2.0, 3.0)) - 2.1).abs() < 1e-12);
        let q = Vec2::new(3.0, 1.0);
        let r2 = 1.0 + 4.0;
        let expect = 0.1 + 2.0 * (-0.5 * r2 / 2.25f64).exp();
        assert!((f(q) - expect).abs() < 1e-12);
    }

    #[test]
    fn bad_density_is_an_error_not_a_panic() {
        assert!(density_field("[density]\nkind = 'nope'\n", &env(), None).is_err());
        let t = "[density]\nkind = 'gaussian-mixture'\nfloor = 0.1\ncomponents = [ { mean = [2.0, 3.0], sigma = -1.0 } ]\n";
        assert!(density_field(t, &env(), None).is_err());
        assert!(density_field("not toml [", &env(), None).is_err());
    }
}
