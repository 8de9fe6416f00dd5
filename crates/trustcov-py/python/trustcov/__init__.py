"""trustcov: multi-robot sensor coverage with adaptive inter-robot trust.

Python bindings of the Rust library (Pierson & Schwager, *Adaptive
Inter-Robot Trust for Robust Multi-Robot Sensor Coverage*): exact power
diagrams, the adaptive-trust coverage simulator, figures, and sweeps that run
on Dask.

>>> import trustcov
>>> d = trustcov.power_diagram([[2, 5], [8, 5]], weights=[4, 0], box=(0, 0, 10, 10))
>>> round(float(d.areas.sum()), 9)
100.0
>>> r = trustcov.run("paper-a", t_end=1.0, progress=False)
>>> r.summary["steps"]
100
"""

from __future__ import annotations

from . import _native
from ._diagram import Diagram, power_diagram
from ._native import DensityError, GeometryError, Scenario, ScenarioError, TrustcovError
from ._run import RunResult, Simulator, run

__version__: str = _native.__version__

__all__ = [
    "Diagram",
    "DensityError",
    "GeometryError",
    "RunResult",
    "Scenario",
    "ScenarioError",
    "Simulator",
    "TrustcovError",
    "power_diagram",
    "run",
]
