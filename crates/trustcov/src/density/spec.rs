//! Densities as they are written in scenario files (`[density]` tables).

use super::Density;
use super::{
    read_raster_file, DensityError, GaussianComponent, GaussianError, GaussianMixture, Raster,
    Uniform,
};
use crate::geometry::{ConvexPolygon, Vec2};
use crate::io::de;
use crate::limits::{self, fmt_num};
use serde::{Deserialize, Deserializer, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn one() -> f64 {
    1.0
}

/// A density as written in a scenario file, selected by `kind`.
///
/// ```toml
/// [density]
/// kind = "gaussian-mixture"
/// floor = 0.01
/// components = [ { mean = [7.5, 7.5], sigma = 1.5, amplitude = 1.0 } ]
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
///
/// Unknown keys inside `[density]` (and inside a component) are rejected.
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum DensitySpec {
    /// `phi(q) = value` everywhere.
    Uniform {
        /// The constant value (default 1).
        #[serde(default = "one")]
        value: f64,
    },
    /// `phi(q) = floor + sum_k amplitude_k exp(-1/2 (q - mean_k)^T Sigma_k^-1 (q - mean_k))`.
    GaussianMixture {
        /// The positive floor added everywhere.
        floor: f64,
        /// The Gaussian components.
        components: Vec<GaussianSpec>,
    },
    /// Piecewise-constant values on a grid over the environment's bounding
    /// box, read from a CSV, PGM or PNG file.
    Raster {
        /// The file (relative paths are relative to the scenario file).
        path: PathBuf,
        /// Multiplies every value read from the file (default 1).
        #[serde(default = "one")]
        scale: f64,
        /// Added to every value after scaling (default 0).
        #[serde(default)]
        floor: f64,
    },
}

/// One Gaussian component of a mixture: isotropic (`sigma`) or general
/// (`covariance`), with its peak value `amplitude`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaussianSpec {
    /// The mean (peak location), exactly two values.
    #[serde(deserialize_with = "mean2")]
    pub mean: [f64; 2],
    /// Standard deviation of an isotropic component.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<f64>,
    /// Covariance matrix of a general component (symmetric positive
    /// definite), exactly 2 x 2 values.
    #[serde(
        default,
        skip_serializing_if = "Option::is_none",
        deserialize_with = "covariance2"
    )]
    pub covariance: Option<[[f64; 2]; 2]>,
    /// Peak value of the component (default 1).
    #[serde(default = "one")]
    pub amplitude: f64,
}

/// `mean = [x, y]`, exactly two numbers.
fn mean2<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    de::exact::<D, f64, 2>(d, "`mean` = [x, y]")
}

/// `covariance = [[a, b], [b, c]]`, exactly 2 x 2 numbers.
fn covariance2<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[[f64; 2]; 2]>, D::Error> {
    de::matrix2(d, "`covariance`").map(Some)
}

/// `Err` naming `field` when `x` is above [`limits::MAX_DENSITY`], the
/// largest density value whose masses and costs stay finite.
fn at_most_max_density(field: &str, x: f64) -> Result<(), DensityError> {
    if x > limits::MAX_DENSITY {
        return Err(DensityError::field(
            field,
            format!(
                "{} is outside the supported range: density values must be at most {}",
                fmt_num(x),
                fmt_num(limits::MAX_DENSITY)
            ),
        ));
    }
    Ok(())
}

impl Default for DensitySpec {
    fn default() -> Self {
        DensitySpec::Uniform { value: 1.0 }
    }
}

impl DensitySpec {
    /// Validates the specification and builds the density over `environment`
    /// (a raster is stretched over the environment's bounding box). Relative
    /// raster paths are resolved against `base_dir` (the scenario file's
    /// directory) when given.
    ///
    /// Checks: uniform `value` positive and finite; mixture `floor` positive
    /// and finite; each component's `mean` finite, exactly one of `sigma`
    /// (positive, finite) or `covariance` (symmetric positive definite),
    /// `amplitude` non-negative and finite; raster `scale` and `floor`
    /// non-negative and finite, the file readable and valid, and the density
    /// positive somewhere; every density value (uniform `value`, `floor`,
    /// `amplitude`, raster `scale` and every scaled raster value) at most
    /// [`limits::MAX_DENSITY`]. Errors name the field, e.g.
    /// `density.components[1].sigma: must be positive, got -1`.
    pub fn build(
        &self,
        environment: &ConvexPolygon,
        base_dir: Option<&Path>,
    ) -> Result<Arc<dyn Density>, DensityError> {
        match self {
            DensitySpec::Uniform { value } => {
                if !(value.is_finite() && *value > 0.0) {
                    return Err(DensityError::field(
                        "density.value",
                        format!("must be positive and finite, got {value}"),
                    ));
                }
                at_most_max_density("density.value", *value)?;
                Ok(Arc::new(Uniform { value: *value }))
            }
            DensitySpec::GaussianMixture { floor, components } => {
                if !(floor.is_finite() && *floor > 0.0) {
                    return Err(DensityError::field(
                        "density.floor",
                        format!("must be positive and finite, got {floor}"),
                    ));
                }
                at_most_max_density("density.floor", *floor)?;
                let built = components
                    .iter()
                    .enumerate()
                    .map(|(k, c)| c.build(k))
                    .collect::<Result<Vec<_>, _>>()?;
                let mixture =
                    GaussianMixture::new(*floor, built).map_err(|e| DensityError::Invalid {
                        field: "density.floor".into(),
                        source: Box::new(e),
                    })?;
                Ok(Arc::new(mixture))
            }
            DensitySpec::Raster { path, scale, floor } => {
                if !(scale.is_finite() && *scale >= 0.0) {
                    return Err(DensityError::field(
                        "density.scale",
                        format!("must be non-negative and finite, got {scale}"),
                    ));
                }
                if !(floor.is_finite() && *floor >= 0.0) {
                    return Err(DensityError::field(
                        "density.floor",
                        format!("must be non-negative and finite, got {floor}"),
                    ));
                }
                at_most_max_density("density.scale", *scale)?;
                at_most_max_density("density.floor", *floor)?;
                let resolved = match base_dir {
                    Some(dir) if path.is_relative() => dir.join(path),
                    _ => path.clone(),
                };
                let grid = read_raster_file(&resolved)?;
                let (lo, hi) = environment.bounding_box();
                let raster = Raster::from_grid(&grid, *scale, *floor, lo, hi)?;
                if raster.max_value() <= 0.0 {
                    return Err(DensityError::field(
                        "density",
                        format!(
                            "the raster density from {} is zero everywhere (scale {scale}, floor {floor}); it must be positive somewhere",
                            resolved.display()
                        ),
                    ));
                }
                at_most_max_density("density", raster.max_value()).map_err(|_| {
                    DensityError::field(
                        "density",
                        format!(
                            "the raster density from {} reaches {} (scale {scale}, floor {floor}), outside the supported range: density values must be at most {}",
                            resolved.display(),
                            fmt_num(raster.max_value()),
                            fmt_num(limits::MAX_DENSITY)
                        ),
                    )
                })?;
                Ok(Arc::new(raster))
            }
        }
    }
}

impl GaussianSpec {
    /// The component's lengths must lie in the coordinates' range: a mean
    /// within [`limits::MAX_COORDINATE`] of the origin, a sigma at most that
    /// and covariance entries at most its square (past them the whitened
    /// moments lose their digits). `field` names a key of this component.
    fn check_lengths(&self, field: &dyn Fn(&str) -> String) -> Result<(), DensityError> {
        let max = limits::MAX_COORDINATE;
        if self.mean.iter().any(|c| c.is_finite() && c.abs() > max) {
            return Err(DensityError::field(
                field("mean"),
                format!(
                    "[{}, {}] must have coordinates between {} and {}",
                    fmt_num(self.mean[0]),
                    fmt_num(self.mean[1]),
                    fmt_num(-max),
                    fmt_num(max)
                ),
            ));
        }
        if let Some(sigma) = self.sigma.filter(|s| s.is_finite() && *s > max) {
            return Err(DensityError::field(
                field("sigma"),
                format!("must be at most {}, got {}", fmt_num(max), fmt_num(sigma)),
            ));
        }
        let entries = self.covariance.iter().flatten().flatten();
        if let Some(x) = entries
            .copied()
            .find(|x| x.is_finite() && x.abs() > max * max)
        {
            return Err(DensityError::field(
                field("covariance"),
                format!(
                    "entries must be between {} and {}, got {}",
                    fmt_num(-max * max),
                    fmt_num(max * max),
                    fmt_num(x)
                ),
            ));
        }
        Ok(())
    }

    /// Validates this component (number `index` in the list, for messages)
    /// and builds it.
    pub fn build(&self, index: usize) -> Result<GaussianComponent, DensityError> {
        let field = |name: &str| format!("density.components[{index}].{name}");
        at_most_max_density(&field("amplitude"), self.amplitude)?;
        self.check_lengths(&field)?;
        let mean = Vec2::from(self.mean);
        let built = match (self.sigma, self.covariance) {
            (Some(_), Some(_)) => {
                return Err(DensityError::field(
                    format!("density.components[{index}]"),
                    "give either sigma or covariance, not both",
                ))
            }
            (None, None) => {
                return Err(DensityError::field(
                    format!("density.components[{index}]"),
                    "missing sigma (isotropic) or covariance (general)",
                ))
            }
            (Some(sigma), None) => GaussianComponent::isotropic(mean, sigma, self.amplitude),
            (None, Some(cov)) => GaussianComponent::with_covariance(mean, cov, self.amplitude),
        };
        built.map_err(|e| match e {
            GaussianError::Mean(x, y) => {
                DensityError::field(field("mean"), format!("must be finite, got [{x}, {y}]"))
            }
            GaussianError::Sigma(s) => {
                let msg = if !s.is_finite() {
                    format!("must be finite, got {s}")
                } else if s <= 0.0 {
                    format!("must be positive, got {s}")
                } else {
                    format!(
                        "must be at most {}, got {s}",
                        fmt_num(limits::MAX_COORDINATE)
                    )
                };
                DensityError::field(field("sigma"), msg)
            }
            GaussianError::Covariance(c, why) => DensityError::field(
                field("covariance"),
                format!(
                    "{why}, got [[{}, {}], [{}, {}]]",
                    c[0][0], c[0][1], c[1][0], c[1][1]
                ),
            ),
            GaussianError::Amplitude(a) => DensityError::field(
                field("amplitude"),
                format!("must be non-negative and finite, got {a}"),
            ),
        })
    }
}
