"""Type stubs of the native module (see the pure-Python wrappers for docs)."""

from os import PathLike
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import numpy as np

__version__: str

class TrustcovError(ValueError): ...

class ScenarioError(TrustcovError):
    field: Optional[str]
    line: Optional[int]

class GeometryError(TrustcovError): ...
class DensityError(TrustcovError): ...

class Scenario:
    @staticmethod
    def builtin(name: str) -> Scenario: ...
    @staticmethod
    def builtin_names() -> List[str]: ...
    @staticmethod
    def example_names() -> List[str]: ...
    @staticmethod
    def load(name: str) -> Scenario: ...
    @staticmethod
    def from_toml(source: Union[str, PathLike[str]]) -> Scenario: ...
    @staticmethod
    def from_dict(d: Dict[str, Any]) -> Scenario: ...
    def to_toml(self) -> str: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def with_overrides(
        self,
        *,
        law: Optional[str] = ...,
        t_end: Optional[float] = ...,
        dt: Optional[float] = ...,
        seed: Optional[int] = ...,
    ) -> Scenario: ...
    @property
    def name(self) -> str: ...
    @property
    def n(self) -> int: ...
    @property
    def law(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def t_end(self) -> float: ...

class NativeRun:
    def summary_json(self) -> str: ...
    def trajectory(self) -> Dict[str, np.ndarray]: ...
    def metrics(self) -> Dict[str, np.ndarray]: ...
    def write(self, dir: str, force: bool = ...) -> None: ...
    def plot(self, dir: str, force: bool = ...) -> List[str]: ...

class Simulator:
    def __init__(
        self,
        scenario: Scenario,
        law: Optional[str] = ...,
        dt: Optional[float] = ...,
        seed: Optional[int] = ...,
        sensor: Optional[Callable[..., float]] = ...,
        sensor_gain: Optional[float] = ...,
        density: Any = ...,
        order: int = ...,
    ) -> None: ...
    def step(self, n: int = ...) -> None: ...
    time: float
    steps: int
    dt: float
    n: int
    positions: np.ndarray
    weights: np.ndarray
    health: np.ndarray
    velocities: np.ndarray
    weight_rates: np.ndarray
    cost_w: float
    def cells(self) -> Dict[str, np.ndarray]: ...
    def set_positions(self, positions: np.ndarray) -> None: ...
    def set_weights(self, weights: np.ndarray) -> None: ...

def power_diagram(
    points: np.ndarray,
    weights: Optional[np.ndarray] = ...,
    bbox: Optional[Tuple[float, float, float, float]] = ...,
    polygon: Optional[np.ndarray] = ...,
    density: Any = ...,
    order: int = ...,
) -> Dict[str, np.ndarray]: ...
def run(
    scenario: Scenario,
    law: Optional[str] = ...,
    t_end: Optional[float] = ...,
    dt: Optional[float] = ...,
    seed: Optional[int] = ...,
    progress: Optional[Callable[[int, int], Any]] = ...,
    sensor: Optional[Callable[..., float]] = ...,
    sensor_gain: Optional[float] = ...,
    density: Any = ...,
    order: int = ...,
) -> NativeRun: ...
