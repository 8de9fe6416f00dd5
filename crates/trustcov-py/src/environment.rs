//! The environment Q from `box=(x0, y0, x1, y1)` or `polygon=[[x, y], ...]`.

use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use trustcov::{ConvexPolygon, Vec2};

use crate::errors::GeometryError;

/// Q from exactly one of a box and a polygon (an `(k, 2)` array,
/// counter-clockwise); errors name `box` or `polygon`.
pub fn environment(
    bbox: Option<(f64, f64, f64, f64)>,
    polygon: Option<PyReadonlyArray2<'_, f64>>,
) -> PyResult<ConvexPolygon> {
    match (bbox, polygon) {
        (Some((x0, y0, x1, y1)), None) => ConvexPolygon::rectangle(x0, y0, x1, y1)
            .map_err(|e| GeometryError::new_err(format!("box: {e}"))),
        (None, Some(p)) => {
            if p.shape()[1] != 2 {
                return Err(GeometryError::new_err(format!(
                    "polygon: expected an array of shape (k, 2), got {:?}",
                    p.shape()
                )));
            }
            let a = p.as_array();
            let vertices = a
                .rows()
                .into_iter()
                .map(|r| Vec2::new(r[0], r[1]))
                .collect();
            ConvexPolygon::new(vertices)
                .map_err(|e| GeometryError::new_err(format!("polygon: {e}")))
        }
        (Some(_), Some(_)) => Err(GeometryError::new_err(
            "give either box or polygon, not both",
        )),
        (None, None) => Err(GeometryError::new_err(
            "the environment is missing: give box=(x0, y0, x1, y1) or polygon=[[x, y], ...]",
        )),
    }
}
