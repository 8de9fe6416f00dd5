"""Python densities: wrapping a user's ``density(x, y)`` for the native side."""

from __future__ import annotations

from typing import Any, Callable, Mapping, Optional, Union

import numpy as np

DensityArg = Union[None, Mapping[str, Any], Callable[[np.ndarray, np.ndarray], Any]]


def wrap_density(density: DensityArg) -> Any:
    """Pass dicts and None through; wrap a callable so that it always returns
    a contiguous float64 array of the points' shape (a scalar is broadcast)."""
    if density is None or isinstance(density, Mapping):
        return dict(density) if density is not None else None
    if not callable(density):
        raise TypeError("density: expected None, a [density] dict or a callable density(x, y)")

    def values(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        out = np.asarray(density(x, y), dtype=np.float64)
        return np.ascontiguousarray(np.broadcast_to(out, x.shape))

    return values
