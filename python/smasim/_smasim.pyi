"""Type stubs of the native module smasim._smasim (pyo3). Use the `smasim` package, which wraps it."""

from os import PathLike
from typing import List, Optional, Sequence, Tuple, Union

__version__: str

class SmasimError(Exception):
    """Base class of every error smasim raises."""
    message: str

class InputError(SmasimError):
    """Bad input: a malformed or impossible value (the command line's exit status 2)."""

class ConfigError(InputError):
    """A configuration error: where (file and line, or the `--set` that gave it), which key, what."""
    file: str
    line: Optional[int]
    key: Optional[str]
    message: str

class RunError(SmasimError):
    """The run itself failed: no equilibrium, no convergence, overheating, no feasible design."""

RunData = Tuple[List[str], int, bytes, str]

class NativeScenario:
    @property
    def name(self) -> str: ...
    @property
    def warnings(self) -> List[str]: ...
    @property
    def antagonist(self) -> bool: ...
    @property
    def duration(self) -> float: ...
    def get_number(self, key: str) -> Optional[float]: ...
    def check(self) -> str: ...
    def simulate(self) -> RunData: ...
    def simulate_summary(self) -> str: ...
    def bands(self, samples: int, seed: int) -> Tuple[List[str], int, bytes, str]: ...
    def time_simulate(self, n: int) -> float: ...
    def curves(
        self,
        fractions: Optional[str] = None,
        temperatures: Optional[str] = None,
        extension: Optional[str] = None,
    ) -> str: ...
    def sweep(self, vary: Sequence[str], metrics: Sequence[str], stroke: Optional[str] = None) -> str: ...
    def simulation(self) -> NativeSimulation: ...

class NativeSimulation:
    @property
    def time(self) -> float: ...
    @property
    def duration(self) -> float: ...
    def advance_to(self, t: float) -> float: ...
    def set_current(self, current: float, unit: int = 0) -> None: ...
    def sample(self) -> List[float]: ...
    def rows(self) -> int: ...
    def finish(self) -> RunData: ...

def build(
    name: str,
    text: str,
    base_dir: Optional[Union[str, PathLike]],
    sets: Sequence[str],
    scenario_name: str,
    fragments: Sequence[Tuple[str, str]] = ...,
) -> NativeScenario: ...
def examples() -> List[Tuple[str, str]]: ...
def example_text(name: str) -> str: ...
def parse_quantity(text: str, dim: str) -> float: ...
def format_f64(v: float) -> str: ...
def read_input(path: str) -> Tuple[Optional[str], Optional[str]]: ...
def trace_header(antagonist: bool) -> List[str]: ...
def compare(
    diameter: str,
    length: str,
    stroke: str,
    force: Optional[str],
    pressure: str,
    current: Optional[str],
    fiber: Sequence[str],
    material: str,
    max_stress: str,
    top: int,
    medium: str,
    flow_speed: Optional[str],
) -> str: ...
def fit_isobaric(
    files: Sequence[str],
    config: Optional[NativeScenario],
    material: str,
    moduli: bool,
    params: Sequence[str],
    fix: Sequence[str],
    starts: int,
    seed: int,
) -> Tuple[str, str, str]: ...
def fit_trace(
    kind: str,
    scenario: NativeScenario,
    data: Union[str, PathLike],
    params: Sequence[str],
    targets: Sequence[str],
    starts: int,
    seed: int,
) -> Tuple[Tuple[str, str, str], Optional[str]]: ...
def design_request(kind: str, request: str) -> Tuple[str, List[str], Optional[str]]: ...
def design_material(scenario: NativeScenario, request: str) -> Tuple[str, Optional[str]]: ...
