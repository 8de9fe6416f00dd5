//! `power_diagram(points, weights, box | polygon, density)`: the power
//! diagram (eq. 1) as flat numpy arrays (CSR offsets for the cells' vertices
//! and shared edges). Values are computed by the same functions as
//! `trustcov diagram` (area, moments, centroid, edge length and midpoint), so
//! they agree with its JSON to the last bit.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use trustcov::density::Moments;
use trustcov::geometry::{power_diagram as core_power_diagram, validate_sites, PowerDiagram, Site};
use trustcov::Vec2;

use crate::callback::with_threads;
use crate::environment::environment;
use crate::errors::GeometryError;
use crate::py_density::density_from_py;

/// Sites from an `(n, 2)` array of points and optional `(n,)` weights
/// (default 0: the ordinary Voronoi diagram).
pub fn sites_from_arrays(
    points: &PyReadonlyArray2<'_, f64>,
    weights: Option<&PyReadonlyArray1<'_, f64>>,
) -> PyResult<Vec<Site>> {
    let shape = points.shape();
    if shape[1] != 2 {
        return Err(GeometryError::new_err(format!(
            "points: expected an array of shape (n, 2), got {shape:?}"
        )));
    }
    let p = points.as_array();
    let n = shape[0];
    let w: Vec<f64> = match weights {
        Some(w) => {
            if w.len() != n {
                return Err(GeometryError::new_err(format!(
                    "weights: expected {n} values (one per point), got {}",
                    w.len()
                )));
            }
            w.as_array().to_vec()
        }
        None => vec![0.0; n],
    };
    Ok(p.rows()
        .into_iter()
        .zip(w)
        .map(|(r, w)| Site::new(Vec2::new(r[0], r[1]), w))
        .collect())
}

/// The diagram's arrays as a dict (see `trustcov.Diagram`); `moments[i]` are
/// cell i's moments about its site.
pub fn diagram_dict<'py>(
    py: Python<'py>,
    diagram: &PowerDiagram,
    sites: &[Site],
    moments: &[Moments],
) -> PyResult<Bound<'py, PyDict>> {
    let n = sites.len();
    let mut points = Array2::<f64>::zeros((n, 2));
    let mut centroids = Array2::<f64>::from_elem((n, 2), f64::NAN);
    let mut vertex_offsets = Vec::with_capacity(n + 1);
    let mut neighbor_offsets = Vec::with_capacity(n + 1);
    let (mut vertices, mut neighbors, mut lengths, mut starts, mut ends, mut mids) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    vertex_offsets.push(0i64);
    neighbor_offsets.push(0i64);
    let mut areas = Vec::with_capacity(n);
    let mut masses = Vec::with_capacity(n);
    for (i, ((cell, site), m)) in diagram.cells().zip(sites).zip(moments).enumerate() {
        points[[i, 0]] = site.position.x;
        points[[i, 1]] = site.position.y;
        areas.push(cell.area());
        masses.push(m.mass);
        if let Some(c) = m.centroid(site.position) {
            centroids[[i, 0]] = c.x;
            centroids[[i, 1]] = c.y;
        }
        vertices.extend(cell.vertices.iter().flat_map(|v| [v.x, v.y]));
        vertex_offsets.push((vertices.len() / 2) as i64);
        for e in cell.neighbors {
            neighbors.push(e.site as i64);
            lengths.push(e.length());
            starts.extend([e.start.x, e.start.y]);
            ends.extend([e.end.x, e.end.y]);
            let mid = e.midpoint();
            mids.extend([mid.x, mid.y]);
        }
        neighbor_offsets.push(neighbors.len() as i64);
    }
    let pairs = |v: Vec<f64>| Array2::from_shape_vec((v.len() / 2, 2), v).expect("pairs");
    let d = PyDict::new(py);
    d.set_item("points", points.into_pyarray(py))?;
    d.set_item(
        "weights",
        PyArray1::from_iter(py, sites.iter().map(|s| s.weight)),
    )?;
    d.set_item("areas", areas.into_pyarray(py))?;
    d.set_item("masses", masses.into_pyarray(py))?;
    d.set_item("centroids", centroids.into_pyarray(py))?;
    d.set_item("vertex_offsets", vertex_offsets.into_pyarray(py))?;
    d.set_item("vertices", pairs(vertices).into_pyarray(py))?;
    d.set_item("neighbor_offsets", neighbor_offsets.into_pyarray(py))?;
    d.set_item("neighbors", neighbors.into_pyarray(py))?;
    d.set_item("edge_lengths", lengths.into_pyarray(py))?;
    d.set_item("edge_starts", pairs(starts).into_pyarray(py))?;
    d.set_item("edge_ends", pairs(ends).into_pyarray(py))?;
    d.set_item("edge_midpoints", pairs(mids).into_pyarray(py))?;
    Ok(d)
}

/// The native `power_diagram`; the Python wrapper normalises the arguments.
#[pyfunction]
#[pyo3(signature = (points, weights=None, bbox=None, polygon=None, density=None, order=None))]
pub fn power_diagram<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<'py, f64>,
    weights: Option<PyReadonlyArray1<'py, f64>>,
    bbox: Option<(f64, f64, f64, f64)>,
    polygon: Option<PyReadonlyArray2<'py, f64>>,
    density: Option<Bound<'py, PyAny>>,
    order: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let env = environment(bbox, polygon)?;
    let sites = sites_from_arrays(&points, weights.as_ref())?;
    validate_sites(&sites, &env).map_err(|e| GeometryError::new_err(e.to_string()))?;
    let order = crate::args::order_arg(order.as_ref())?;
    let choice = density_from_py(density.as_ref(), &env, order)?;
    let density = choice.density.clone();
    let sequential = choice.errors.is_some();
    let (diagram, moments) = py.detach(|| {
        with_threads(sequential, || {
            let diagram = core_power_diagram(&sites, &env);
            let moments: Vec<Moments> = diagram
                .par_cells()
                .zip(&sites)
                .map(|(cell, site)| density.moments(cell.vertices, site.position))
                .collect();
            (diagram, moments)
        })
    });
    if let Some(e) = choice.errors.as_ref().and_then(|s| s.take()) {
        return Err(e);
    }
    diagram_dict(py, &diagram, &sites, &moments)
}
