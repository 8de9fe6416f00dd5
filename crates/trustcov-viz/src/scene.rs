//! What the figures draw besides the records: the power cells and ordinary
//! Voronoi cells recomputed from (p, w), and the density for the background.

use std::path::Path;
use trustcov::density::{DensitySpec, GaussianSpec};
use trustcov::geometry::{power_diagram, Site};
use trustcov::{ConvexPolygon, Vec2};

/// The power cells (eq. 1) of robots at `p` with weights `w`, clipped to the
/// environment; an empty cell has no vertices.
pub fn power_cells(p: &[Vec2], w: &[f64], environment: &ConvexPolygon) -> Vec<Vec<Vec2>> {
    let sites: Vec<Site> = p.iter().zip(w).map(|(&p, &w)| Site::new(p, w)).collect();
    power_diagram(&sites, environment)
        .cells
        .into_iter()
        .map(|c| if c.is_empty() { Vec::new() } else { c.vertices })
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

/// The density of the scenario written in `scenario_toml`, or `None` when it
/// is uniform (no shading is drawn then). A missing `[density]` table means
/// uniform, as in scenario files.
pub fn density_field(
    scenario_toml: &str,
    _environment: &ConvexPolygon,
    _base_dir: Option<&Path>,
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
    match spec {
        DensitySpec::Uniform { .. } => Ok(None),
        DensitySpec::GaussianMixture { floor, components } => {
            let comps = components
                .iter()
                .enumerate()
                .map(|(k, c)| Gaussian::from_spec(c).ok_or(k))
                .collect::<Result<Vec<_>, usize>>()
                .map_err(|k| {
                    format!("scenario_toml: [density] component {k} needs a positive sigma or a positive definite covariance")
                })?;
            Ok(Some(Box::new(move |q| {
                floor + comps.iter().map(|g| g.value(q)).sum::<f64>()
            })))
        }
        // A raster needs its file; the core's DensitySpec::build reads it.
        // Until that is wired in, a raster density is drawn without shading.
        DensitySpec::Raster { .. } => Ok(None),
    }
}

/// One Gaussian bump `amplitude * exp(-1/2 (q - m)^T S^-1 (q - m))`.
struct Gaussian {
    mean: Vec2,
    inv: [[f64; 2]; 2],
    amplitude: f64,
}

impl Gaussian {
    fn from_spec(c: &GaussianSpec) -> Option<Gaussian> {
        let cov = match (c.sigma, c.covariance) {
            (Some(s), _) if s > 0.0 && s.is_finite() => [[s * s, 0.0], [0.0, s * s]],
            (None, Some(m)) => m,
            _ => return None,
        };
        let det = cov[0][0] * cov[1][1] - cov[0][1] * cov[1][0];
        if !(det > 0.0 && cov[0][0] > 0.0 && det.is_finite()) {
            return None;
        }
        let inv = [
            [cov[1][1] / det, -cov[0][1] / det],
            [-cov[1][0] / det, cov[0][0] / det],
        ];
        Some(Gaussian {
            mean: Vec2::from(c.mean),
            inv,
            amplitude: c.amplitude,
        })
    }

    fn value(&self, q: Vec2) -> f64 {
        let d = q - self.mean;
        let m = d.x * (self.inv[0][0] * d.x + self.inv[0][1] * d.y)
            + d.y * (self.inv[1][0] * d.x + self.inv[1][1] * d.y);
        self.amplitude * (-0.5 * m).exp()
    }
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
