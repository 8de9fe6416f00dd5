//! Densities: `None` (uniform 1), a `[density]` table as a dict (exact
//! moments, as in scenario files), or a Python callable `density(x, y)`
//! whose moments come from a fixed quadrature rule.
//!
//! The quadrature rule: the convex cell is split into the triangles of a fan
//! from its first vertex; each triangle is mapped from the unit square by the
//! collapsed (Duffy) map `q = a + u (b - a) + u v (c - b)`, Jacobian
//! `2 |T| u`, with an `order`-point Gauss-Legendre rule in `u` and in `v`
//! (`order^2` points per triangle). It is exact for polynomial densities of
//! degree up to `2 order - 2` and converges fast for smooth ones; a density
//! with features much smaller than a cell needs a higher order. The callable
//! is called once per cell with all the cell's points as numpy arrays.

use std::sync::Arc;

use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trustcov::density::{Density, DensitySpec, Moments, Uniform};
use trustcov::{ConvexPolygon, Vec2};

use crate::callback::ErrorSlot;
use crate::convert::to_toml;
use crate::errors::DensityError;

/// The default number of Gauss-Legendre points per direction.
pub const DEFAULT_ORDER: usize = 8;

/// A density given on the Python side.
pub struct PyDensity {
    func: Py<PyAny>,
    /// Points `(s, t)` of the reference triangle `{s, t >= 0, s + t <= 1}`
    /// and their weights (summing to 1/2, the triangle's area).
    rule: Vec<(f64, f64, f64)>,
    errors: Arc<ErrorSlot>,
}

impl std::fmt::Debug for PyDensity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "PyDensity({} points per triangle)", self.rule.len())
    }
}

impl PyDensity {
    /// A density calling `func(x, y)` (numpy arrays in, an array of the
    /// same length out), with an `order`-point rule per direction.
    pub fn new(func: Py<PyAny>, order: usize, errors: Arc<ErrorSlot>) -> Self {
        let (nodes, weights) = gauss_legendre(order.max(1));
        let mut rule = Vec::with_capacity(nodes.len() * nodes.len());
        for (u, wu) in nodes.iter().zip(&weights) {
            for (v, wv) in nodes.iter().zip(&weights) {
                rule.push((u * (1.0 - v), u * v, wu * wv * u));
            }
        }
        PyDensity { func, rule, errors }
    }

    /// phi at the points `(xs[k], ys[k])`; on a Python error or a bad value
    /// the error is kept and zeros are returned.
    fn values(&self, xs: Vec<f64>, ys: Vec<f64>) -> Vec<f64> {
        let n = xs.len();
        let result = Python::attach(|py| -> PyResult<Vec<f64>> {
            let x = PyArray1::from_vec(py, xs);
            let y = PyArray1::from_vec(py, ys);
            let out = self.func.call1(py, (x.clone(), y.clone()))?;
            let arr: PyReadonlyArray1<'_, f64> = out.extract(py).map_err(|_| {
                DensityError::new_err("the density must return a float array the shape of x")
            })?;
            let values = arr.as_slice()?.to_vec();
            if values.len() != n {
                return Err(DensityError::new_err(format!(
                    "the density returned {} values for {n} points",
                    values.len()
                )));
            }
            if let Some(k) = values.iter().position(|v| !(v.is_finite() && *v >= 0.0)) {
                let (xa, ya) = (x.readonly(), y.readonly());
                return Err(DensityError::new_err(format!(
                    "the density must be finite and non-negative; got {} at ({}, {})",
                    values[k],
                    xa.as_slice()?[k],
                    ya.as_slice()?[k]
                )));
            }
            Ok(values)
        });
        result.unwrap_or_else(|e| {
            self.errors.set(e);
            vec![0.0; n]
        })
    }
}

impl Density for PyDensity {
    fn value(&self, q: Vec2) -> f64 {
        self.values(vec![q.x], vec![q.y])[0]
    }

    fn moments(&self, vertices: &[Vec2], origin: Vec2) -> Moments {
        if vertices.len() < 3 || self.errors.is_set() {
            return Moments::ZERO;
        }
        let a = vertices[0];
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        let mut ws = Vec::new();
        for pair in vertices[1..].windows(2) {
            let (b, c) = (pair[0], pair[1]);
            let jac = (b - a).cross(c - a).abs();
            for &(s, t, w) in &self.rule {
                let q = a + (b - a) * s + (c - a) * t;
                xs.push(q.x);
                ys.push(q.y);
                ws.push(w * jac);
            }
        }
        let points: Vec<Vec2> = xs.iter().zip(&ys).map(|(&x, &y)| Vec2::new(x, y)).collect();
        let phi = self.values(xs, ys);
        let mut m = Moments::ZERO;
        for ((q, f), w) in points.iter().zip(&phi).zip(&ws) {
            let d = *q - origin;
            let wf = w * f;
            m.mass += wf;
            m.first += d * wf;
            m.second += d.norm_squared() * wf;
        }
        m
    }
}

/// The `n`-point Gauss-Legendre rule on `[0, 1]` (Newton on the Legendre
/// recurrence), nodes and weights.
pub fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (p, d) = legendre(n, x);
            dp = d;
            let dx = p / d;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        // Map [-1, 1] to [0, 1].
        nodes[n - 1 - i] = 0.5 * (x + 1.0);
        weights[n - 1 - i] = 1.0 / ((1.0 - x * x) * dp * dp);
    }
    (nodes, weights)
}

/// `P_n(x)` and `P_n'(x)` from the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    for k in 2..=n {
        let k = k as f64;
        let p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
    }
    if n == 0 {
        return (1.0, 0.0);
    }
    (p1, n as f64 * (x * p1 - p0) / (x * x - 1.0))
}

/// What a `density=` argument became.
pub struct DensityChoice {
    /// The density.
    pub density: Arc<dyn Density>,
    /// The error slot of a Python callable (None for built-in densities).
    pub errors: Option<Arc<ErrorSlot>>,
}

/// Turns a `density=` argument into a density over `environment`: None is
/// uniform 1, a dict is a `[density]` table, a callable is a [`PyDensity`].
pub fn density_from_py(
    obj: Option<&Bound<'_, PyAny>>,
    environment: &ConvexPolygon,
    order: usize,
) -> PyResult<DensityChoice> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(DensityChoice {
            density: Arc::new(Uniform::default()),
            errors: None,
        });
    };
    if let Ok(dict) = obj.cast::<PyDict>() {
        let value = to_toml(dict.as_any(), "density")?;
        let spec: DensitySpec = value.try_into().map_err(|e: toml::de::Error| {
            DensityError::new_err(format!("density: {}", e.message()))
        })?;
        let density = spec
            .build(environment, None)
            .map_err(|e| DensityError::new_err(e.to_string()))?;
        return Ok(DensityChoice {
            density,
            errors: None,
        });
    }
    if obj.is_callable() {
        let errors = Arc::new(ErrorSlot::default());
        let density = PyDensity::new(obj.clone().unbind(), order, errors.clone());
        return Ok(DensityChoice {
            density: Arc::new(density),
            errors: Some(errors),
        });
    }
    Err(DensityError::new_err(
        "density: expected None, a dict like {'kind': 'gaussian-mixture', ...} or a callable density(x, y)",
    ))
}
