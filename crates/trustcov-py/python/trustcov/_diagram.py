"""``power_diagram`` and the ``Diagram`` it returns."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Dict, Optional, Sequence, Tuple

import numpy as np

from . import _native
from ._density import DensityArg, wrap_density


@dataclass(frozen=True)
class Cell:
    """One cell of a ``Diagram`` (views into the diagram's arrays)."""

    site: int
    position: np.ndarray
    weight: float
    area: float
    mass: float
    centroid: Optional[np.ndarray]
    vertices: np.ndarray
    neighbors: np.ndarray
    edge_lengths: np.ndarray
    edge_midpoints: np.ndarray

    @property
    def is_empty(self) -> bool:
        """True when the cell has no area (a dominated site)."""
        return len(self.vertices) == 0


class Diagram:
    """A power diagram (eq. 1) as flat numpy arrays, one entry per site in
    input order.

    Per site (length n): ``points`` (n, 2), ``weights``, ``areas``,
    ``masses``, ``centroids`` (n, 2; NaN for empty cells).

    Cells' vertices, counter-clockwise, CSR style: cell i's are
    ``vertices[vertex_offsets[i]:vertex_offsets[i + 1]]`` (``vertices`` is
    (V, 2), ``vertex_offsets`` (n + 1,)).

    Shared edges, CSR style: cell i's are the rows
    ``neighbor_offsets[i]:neighbor_offsets[i + 1]`` of ``neighbors`` (the
    index j of the site on the other side), ``edge_lengths``,
    ``edge_starts``, ``edge_ends`` and ``edge_midpoints`` ((E, 2) each).
    """

    points: np.ndarray
    weights: np.ndarray
    areas: np.ndarray
    masses: np.ndarray
    centroids: np.ndarray
    vertex_offsets: np.ndarray
    vertices: np.ndarray
    neighbor_offsets: np.ndarray
    neighbors: np.ndarray
    edge_lengths: np.ndarray
    edge_starts: np.ndarray
    edge_ends: np.ndarray
    edge_midpoints: np.ndarray

    _FIELDS = (
        "points",
        "weights",
        "areas",
        "masses",
        "centroids",
        "vertex_offsets",
        "vertices",
        "neighbor_offsets",
        "neighbors",
        "edge_lengths",
        "edge_starts",
        "edge_ends",
        "edge_midpoints",
    )

    def __init__(self, arrays: Dict[str, np.ndarray]) -> None:
        for name in self._FIELDS:
            setattr(self, name, arrays[name])

    def __len__(self) -> int:
        return len(self.areas)

    def __repr__(self) -> str:
        return f"Diagram({len(self)} cells, {self.n_empty} empty, total area {self.areas.sum():.6g})"

    @property
    def n_empty(self) -> int:
        """The number of empty cells."""
        return int(np.count_nonzero(np.diff(self.vertex_offsets) == 0))

    def cell(self, i: int) -> Cell:
        """Cell ``i`` (0-based; negative indices count from the end)."""
        n = len(self)
        if not -n <= i < n:
            raise IndexError(f"cell {i} out of range for {n} cells")
        i %= n
        v0, v1 = self.vertex_offsets[i], self.vertex_offsets[i + 1]
        e0, e1 = self.neighbor_offsets[i], self.neighbor_offsets[i + 1]
        c = self.centroids[i]
        return Cell(
            site=i,
            position=self.points[i],
            weight=float(self.weights[i]),
            area=float(self.areas[i]),
            mass=float(self.masses[i]),
            centroid=None if np.isnan(c).any() else c,
            vertices=self.vertices[v0:v1],
            neighbors=self.neighbors[e0:e1],
            edge_lengths=self.edge_lengths[e0:e1],
            edge_midpoints=self.edge_midpoints[e0:e1],
        )

    def to_pandas(self) -> Any:
        """One row per cell: site, x, y, weight, area, mass, cx, cy,
        n_vertices, n_neighbors (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(
            {
                "site": np.arange(len(self)),
                "x": self.points[:, 0],
                "y": self.points[:, 1],
                "weight": self.weights,
                "area": self.areas,
                "mass": self.masses,
                "cx": self.centroids[:, 0],
                "cy": self.centroids[:, 1],
                "n_vertices": np.diff(self.vertex_offsets),
                "n_neighbors": np.diff(self.neighbor_offsets),
            }
        )


def power_diagram(
    points: Any,
    weights: Any = None,
    *,
    box: Optional[Tuple[float, float, float, float]] = None,
    polygon: Any = None,
    density: DensityArg = None,
    order: int = 8,
) -> Diagram:
    """The power diagram (weighted Voronoi partition, eq. 1) of ``points``
    with ``weights`` inside a convex environment.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The sites.
    weights : array_like, shape (n,), optional
        Power weights (default 0: the ordinary Voronoi diagram).
    box : (x0, y0, x1, y1), optional
        A rectangular environment. Give exactly one of ``box`` and ``polygon``.
    polygon : array_like, shape (k, 2), optional
        A convex environment, counter-clockwise.
    density : None, dict or callable, optional
        The density for ``masses`` and ``centroids``: None is uniform 1 (mass
        = area); a dict is a ``[density]`` table as in scenario files (e.g.
        ``{"kind": "gaussian-mixture", "components": [...]}``; exact moments);
        a callable ``density(x, y)`` takes numpy arrays and returns values of
        the same shape, integrated with a Gauss-Legendre rule of ``order``
        points per direction on each triangle of the cell (exact for
        polynomials of degree ``2 order - 2``; slower: the cells are then
        computed on one thread).

    Returns
    -------
    Diagram
        Equal to ``trustcov diagram`` bit for bit. The GIL is released while
        the diagram is computed (except for calls to a Python density).

    Raises
    ------
    GeometryError
        Sites that are not finite or lie outside Q, a bad box or polygon.
    DensityError
        An invalid density table or a Python density returning negative,
        non-finite or wrongly shaped values.
    """
    pts = np.ascontiguousarray(points, dtype=np.float64)
    if pts.ndim != 2 or (pts.size and pts.shape[1] != 2):
        raise GeometryError(f"points: expected an array of shape (n, 2), got {pts.shape}")
    pts = pts.reshape(-1, 2)
    w = None if weights is None else np.ascontiguousarray(weights, dtype=np.float64).reshape(-1)
    poly = None if polygon is None else np.ascontiguousarray(polygon, dtype=np.float64)
    if poly is not None and poly.ndim != 2:
        raise GeometryError(f"polygon: expected an array of shape (k, 2), got {poly.shape}")
    bbox = None if box is None else tuple(float(v) for v in box)
    if bbox is not None and len(bbox) != 4:
        raise GeometryError(f"box: expected 4 numbers (x0, y0, x1, y1), got {len(bbox)}")
    arrays = _native.power_diagram(pts, w, bbox, poly, wrap_density(density), order)
    return Diagram(arrays)


GeometryError = _native.GeometryError
