# Type stub of the `tvl` package (editors complete from it). The docs are in
# the package's modules (python/tvl/_*.py) and docs/python.md.
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

PathLike = Union[str, os.PathLike[str]]
FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]

class TvlWarning(UserWarning): ...

class Diagnostic:
    code: str
    severity: str
    message: str
    file: str
    line: int
    column: int
    offset: int
    length: int
    help: Optional[str]
    rendered: str
    @property
    def is_error(self) -> bool: ...

class ModelError(ValueError):
    diagnostics: List[Diagnostic]
    name: str
    @property
    def errors(self) -> List[Diagnostic]: ...

class FileError(ModelError, OSError): ...

class SolveError(RuntimeError):
    diagnostics: List[Diagnostic]

def load(path: PathLike, *, allow_paths: Sequence[PathLike] = ...) -> Model: ...
def loads(
    text: str, name: str = "model.tvl", *, dir: Optional[PathLike] = ..., allow_paths: Sequence[PathLike] = ...
) -> Model: ...

class Component:
    name: str
    kind: str
    node: int
    parameters: Dict[str, Any]
    def __getitem__(self, param: str) -> Any: ...

class Track:
    name: str
    nodes: List[str]
    components: Dict[str, Component]
    loads: List[Tuple[str, float, float]]
    frequencies: FloatArray
    cost_per_m: Optional[float]
    def __getitem__(self, component: str) -> Component: ...

class Model:
    @property
    def name(self) -> str: ...
    @property
    def text(self) -> str: ...
    @property
    def warnings(self) -> List[Diagnostic]: ...
    @property
    def tracks(self) -> Dict[str, Track]: ...
    @property
    def comparisons(self) -> List[Tuple[str, str]]: ...
    def with_values(self, values: Mapping[str, Union[float, str]]) -> Model: ...
    def solve(self, quantity: str = "disp", *, bands: bool = True, spectra: bool = True) -> Result: ...

class InsertionLoss:
    track: str
    reference: str
    number: npt.NDArray[np.int32]
    nominal_hz: FloatArray
    force_db: FloatArray
    acceleration_db: FloatArray
    frequencies: FloatArray
    narrow_force_db: FloatArray
    narrow_acceleration_db: FloatArray
    def as_dict(self) -> Dict[float, Tuple[float, float]]: ...
    def __array__(self, dtype: Any = ..., copy: Any = ...) -> FloatArray: ...
    def __len__(self) -> int: ...

class TrackResult:
    name: str
    node_names: List[str]
    depths: List[Optional[float]]
    areas: List[Optional[float]]
    footprint_area: float
    applied_load: float
    @property
    def frequencies(self) -> FloatArray: ...
    def node(self, name: str, quantity: Optional[str] = ...) -> ComplexArray: ...
    @property
    def nodes(self) -> Dict[str, ComplexArray]: ...
    @property
    def floor_force(self) -> ComplexArray: ...
    @property
    def floor_velocity(self) -> ComplexArray: ...
    @property
    def floor_acceleration(self) -> ComplexArray: ...
    @property
    def bands(self) -> Dict[str, np.ndarray]: ...

class Sweep:
    track: str
    parameters: List[str]
    values: FloatArray
    nominal_hz: FloatArray
    floor_velocity_db: FloatArray
    floor_force_db: FloatArray
    il_acceleration_db: Dict[str, FloatArray]
    il_force_db: Dict[str, FloatArray]

class Result:
    model: Model
    quantity: str
    bands: bool
    tracks: Dict[str, TrackResult]
    @property
    def spectra(self) -> bool: ...
    @property
    def frequencies(self) -> FloatArray: ...
    @property
    def comparisons(self) -> List[InsertionLoss]: ...
    def insertion_loss(self, track: str, reference: str) -> InsertionLoss: ...
    @property
    def limit(self) -> Optional[Dict[str, Any]]: ...
    @property
    def limits(self) -> List[Dict[str, Any]]: ...
    @property
    def excitations(self) -> List[Dict[str, Any]]: ...
    @property
    def sweeps(self) -> List[Sweep]: ...
    def to_json(self) -> str: ...
    def to_pandas(self) -> Dict[str, Any]: ...
    def plot(self, what: Optional[str] = ..., *, track: Optional[str] = ..., il: str = ...) -> Any: ...

class Optimization:
    limit_dba: float
    receivers: List[Dict[str, Any]]
    designs: List[Dict[str, Any]]
    cheapest: Optional[Dict[str, Any]]
    pareto: List[Dict[str, Any]]
    shortlist: List[Dict[str, Any]]
    sensitivity: List[Dict[str, Any]]
    def to_json(self) -> str: ...
    def to_pandas(self) -> Any: ...

def optimize(model: Model) -> Optimization: ...

class Damping:
    subsystems: int
    seed: int
    material_damping: float
    cov: FloatArray
    half_power: FloatArray
    least_squares: FloatArray
    resonance_ratio: FloatArray
    def to_json(self) -> str: ...

def damping(
    subsystems: int = 1000,
    cov: Union[float, str, Tuple[float, float]] = 0.3,
    *,
    steps: int = 10,
    seed: int = 1,
    damp: Union[float, str] = 0.02,
) -> Damping: ...
