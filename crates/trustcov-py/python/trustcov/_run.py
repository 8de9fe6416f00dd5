"""``run``, its ``RunResult``, and the step-by-step ``Simulator``."""

from __future__ import annotations

import json
import os
import sys
from typing import Any, Callable, Dict, List, Optional, Union

import numpy as np

from . import _native
from ._density import DensityArg, wrap_density
from ._diagram import Diagram
from ._native import Scenario

ScenarioArg = Union[Scenario, str, "os.PathLike[str]", Dict[str, Any]]
Progress = Union[bool, None, Callable[[int, int], Any]]
Sensor = Callable[[int, tuple, float, tuple], float]


def _is_toml_text(text: str) -> bool:
    """Whether a str is TOML text rather than a name or a path (a TOML
    document has a key = value or a table header)."""
    return "\n" in text or "=" in text or text.lstrip().startswith("[")


def as_scenario(scenario: ScenarioArg) -> Scenario:
    """A ``Scenario`` from a Scenario, a name (as ``trustcov run NAME``: a
    built-in, a TOML file, or an example file under ``scenarios/``), TOML
    text, or a dict."""
    if isinstance(scenario, Scenario):
        return scenario
    if isinstance(scenario, dict):
        return Scenario.from_dict(scenario)
    if isinstance(scenario, str) and not _is_toml_text(scenario):
        return Scenario.load(scenario)
    if isinstance(scenario, (str, os.PathLike)):
        return Scenario.from_toml(scenario)
    raise TypeError(f"scenario: expected a Scenario, name, path, TOML text or dict, got {type(scenario).__name__}")


class _Bar:
    """A one-line progress display on standard error (terminals only)."""

    def __init__(self, label: str) -> None:
        self.label = label
        self.shown = -1

    def __call__(self, step: int, total: int) -> None:
        pct = 100 * step // max(total, 1)
        if pct != self.shown:
            self.shown = pct
            end = "\n" if step >= total else ""
            sys.stderr.write(f"\r{self.label}: {pct:3d}% ({step}/{total} steps){end}")
            sys.stderr.flush()


def _progress(progress: Progress, label: str) -> Optional[Callable[[int, int], Any]]:
    if callable(progress):
        return progress
    if progress and sys.stderr is not None and sys.stderr.isatty():
        return _Bar(label)
    return None


class RunResult:
    """The records of a run, as ``trustcov run`` writes them.

    Attributes
    ----------
    summary : dict
        ``summary.json`` (same values): ``scenario``, ``n``, ``law``, ``dt``,
        ``t_end``, ``steps``, ``initial`` and ``final`` states, ``metrics``,
        ``environment``, ``scenario_toml``.
    trajectory : dict of numpy arrays
        ``trajectory.csv`` by column: ``t, robot, x, y, w, h, mass, cx, cy``
        (a row per robot per recorded step; ``cx, cy`` NaN for empty cells).
    metrics : dict of numpy arrays
        ``metrics.csv`` by column: ``t, step, cost_W, cost_H, sensing_cost,
        w_minus_h_spread, max_centroid_distance, empty_cells``.
    """

    def __init__(self, native: Any) -> None:
        self._native = native
        self.summary: Dict[str, Any] = json.loads(native.summary_json())
        self.trajectory: Dict[str, np.ndarray] = dict(native.trajectory())
        self.metrics: Dict[str, np.ndarray] = dict(native.metrics())

    def __repr__(self) -> str:
        s = self.summary
        return f"RunResult({s['scenario']!r}, law={s['law']!r}, n={s['n']}, steps={s['steps']})"

    @property
    def n(self) -> int:
        """The number of robots."""
        return int(self.summary["n"])

    @property
    def times(self) -> np.ndarray:
        """The recorded times, shape (T,)."""
        return self.metrics["t"]

    def _by_robot(self, column: str) -> np.ndarray:
        return self.trajectory[column].reshape(-1, self.n)

    @property
    def positions(self) -> np.ndarray:
        """Positions at the recorded times, shape (T, n, 2)."""
        return np.stack([self._by_robot("x"), self._by_robot("y")], axis=-1)

    @property
    def weights(self) -> np.ndarray:
        """Trust weights at the recorded times, shape (T, n)."""
        return self._by_robot("w")

    @property
    def w_minus_h(self) -> np.ndarray:
        """``w - h`` at the recorded times, shape (T, n)."""
        return self._by_robot("w") - self._by_robot("h")

    def to_pandas(self) -> Dict[str, Any]:
        """``{"trajectory": DataFrame, "metrics": DataFrame}`` (needs pandas)."""
        import pandas as pd

        return {
            "trajectory": pd.DataFrame(self.trajectory),
            "metrics": pd.DataFrame(self.metrics),
        }

    def write(self, directory: Union[str, "os.PathLike[str]"], force: bool = False) -> None:
        """Writes ``summary.json``, ``trajectory.csv``, ``metrics.csv`` into
        ``directory`` (replaced atomically).

        A directory that holds files trustcov did not write, or another
        scenario's output, is refused with an OSError unless ``force=True``
        (as ``trustcov run --force``)."""
        self._native.write(os.fspath(directory), bool(force))

    def plot(self, directory: Union[str, "os.PathLike[str]"], force: bool = False) -> List[str]:
        """Writes the run folder with its figures (SVG + PNG), animation and
        ``report.html``, as ``trustcov run`` does; returns the files drawn.

        ``force`` as for ``write``."""
        return [os.fspath(p) for p in self._native.plot(os.fspath(directory), bool(force))]


def run(
    scenario: ScenarioArg,
    law: Optional[str] = None,
    t_end: Optional[float] = None,
    seed: Optional[int] = None,
    progress: Progress = True,
    *,
    dt: Optional[float] = None,
    sensor: Optional[Sensor] = None,
    sensor_gain: Optional[float] = None,
    density: DensityArg = None,
    order: int = 8,
) -> RunResult:
    """Runs the adaptive-trust controller, as ``trustcov run`` does.

    Parameters
    ----------
    scenario : Scenario, str, path or dict
        A Scenario; a name as ``trustcov run NAME`` takes it: a built-in
        (``"paper-a"``), a TOML file, or an example file under
        ``scenarios/`` (``"swarm-100"``); TOML text; or a dict of the TOML
        tables. An unknown name is a ``ScenarioError`` (a ValueError) that
        lists the known ones.
    law, t_end, seed, dt : optional
        Overrides, as ``--law``, ``--t-end``, ``--seed``, ``--dt``. The laws:
        ``point`` (eq. 14), ``boundary`` (eq. 9), ``fixed`` (weights kept at
        w0), ``oracle`` (weights equal to the true health), ``resilient``
        (eq. 14 with W-MSR trimming, ``control.resilient_f``) and
        ``heavy-ball`` (eq. 14 with momentum, ``control.momentum``; Euler
        only). ``seed`` is a whole number from 0 to 2**63 - 1; a bad value is
        a ValueError naming the argument.
    progress : bool or callable
        True shows a progress line on standard error when it is a terminal;
        a callable ``progress(step, total)`` is called about every 50 ms.
    sensor : callable, optional
        A Python sensor model ``sensor(robot, position, health, q) ->
        reading`` (``position`` and ``q`` are ``(x, y)`` tuples) in place of
        the quadratic model (eq. 7). Called with the GIL for every reading,
        so a run is much slower (see docs/python.md).
    sensor_gain : float, optional
        The consensus gain of ``sensor`` (the ``alpha`` of eq. 7), which
        sizes the vanishing-cell limiter; default the scenario's ``alpha``.
    density : dict or callable, optional
        A density in place of the scenario's: a ``[density]`` dict, or
        ``density(x, y)`` on numpy arrays with Gauss-Legendre moments of
        ``order`` points per direction (1 to 64; slower; one thread).

    Ctrl-C stops the run within about 50 ms and raises KeyboardInterrupt.
    The GIL is released while the core runs.
    """
    sc = as_scenario(scenario)
    native = _native.run(
        sc,
        law,
        t_end,
        dt,
        seed,
        _progress(progress, sc.name),
        sensor,
        sensor_gain,
        wrap_density(density),
        order,
    )
    return RunResult(native)


class Simulator:
    """The controller one step at a time, for your own loop.

    >>> sim = Simulator("paper-a")
    >>> sim.step(10)
    >>> sim.time
    0.1

    ``state`` gives ``t``, ``step``, ``positions`` (n, 2), ``weights`` and
    ``health``; ``velocities`` and ``weight_rates`` are the controller's
    commands at the current state (eqs. 8 and 14/9); ``cells`` is the current
    power diagram. ``set_positions`` / ``set_weights`` put measured values
    in (e.g. from real robots). Stepping k times from the start gives the
    state ``run`` reaches at step k. Keyword arguments as for ``run``.
    """

    def __init__(
        self,
        scenario: ScenarioArg,
        law: Optional[str] = None,
        seed: Optional[int] = None,
        *,
        dt: Optional[float] = None,
        sensor: Optional[Sensor] = None,
        sensor_gain: Optional[float] = None,
        density: DensityArg = None,
        order: int = 8,
    ) -> None:
        self.scenario = as_scenario(scenario)
        self._sim = _native.Simulator(
            self.scenario, law, dt, seed, sensor, sensor_gain, wrap_density(density), order
        )

    def __repr__(self) -> str:
        return f"Simulator({self.scenario.name!r}, n={self.n}, t={self.time})"

    def step(self, n: int = 1) -> None:
        """Advances ``n`` steps of length ``dt`` (Ctrl-C raises
        KeyboardInterrupt at the last whole step)."""
        self._sim.step(int(n))

    @property
    def n(self) -> int:
        """The number of robots."""
        return int(self._sim.n)

    @property
    def time(self) -> float:
        """The time t."""
        return float(self._sim.time)

    @property
    def steps(self) -> int:
        """The number of steps taken."""
        return int(self._sim.steps)

    @property
    def dt(self) -> float:
        """The time step."""
        return float(self._sim.dt)

    @property
    def positions(self) -> np.ndarray:
        """Positions, shape (n, 2)."""
        return self._sim.positions

    @property
    def weights(self) -> np.ndarray:
        """Trust weights, shape (n,)."""
        return self._sim.weights

    @property
    def health(self) -> np.ndarray:
        """Sensor health (known to the simulator, never to the controller)."""
        return self._sim.health

    @property
    def velocities(self) -> np.ndarray:
        """Commanded velocities at the current state, shape (n, 2)."""
        return self._sim.velocities

    @property
    def weight_rates(self) -> np.ndarray:
        """Weight rates at the current state, shape (n,)."""
        return self._sim.weight_rates

    @property
    def cost_w(self) -> float:
        """The cost W (eq. 4) at the current state."""
        return float(self._sim.cost_w)

    @property
    def state(self) -> Dict[str, Any]:
        """``{"t", "step", "positions", "weights", "health"}``."""
        return {
            "t": self.time,
            "step": self.steps,
            "positions": self.positions,
            "weights": self.weights,
            "health": self.health,
        }

    @property
    def cells(self) -> Diagram:
        """The current power diagram, masses and centroids under the density."""
        return Diagram(self._sim.cells())

    def set_positions(self, positions: Any) -> None:
        """Replaces the positions (finite, inside Q) and re-evaluates."""
        self._sim.set_positions(np.ascontiguousarray(positions, dtype=np.float64))

    def set_weights(self, weights: Any) -> None:
        """Replaces the trust weights and re-evaluates."""
        self._sim.set_weights(np.ascontiguousarray(weights, dtype=np.float64).reshape(-1))
