//! Densities as they are written in scenario files (`[density]` tables).

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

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
#[serde(tag = "kind", rename_all = "kebab-case")]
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
    /// The mean (peak location).
    pub mean: [f64; 2],
    /// Standard deviation of an isotropic component.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma: Option<f64>,
    /// Covariance matrix of a general component (symmetric positive definite).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub covariance: Option<[[f64; 2]; 2]>,
    /// Peak value of the component (default 1).
    #[serde(default = "one")]
    pub amplitude: f64,
}

impl Default for DensitySpec {
    fn default() -> Self {
        DensitySpec::Uniform { value: 1.0 }
    }
}
