"""Type stubs of the native module (python/src/*.rs)."""

from os import PathLike
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

Path = Union[str, "PathLike[str]"]
Quantity = Union[float, str]

__version__: str

class BadInput(ValueError):
    """Bad input: a record, its metadata or an argument (the command line's exit code 2)."""

class Error(RuntimeError):
    """A failure on sound input."""

class Record:
    """One shot: metadata and channels (volts)."""

    def __init__(
        self,
        meta: Dict[str, Union[int, float, str]],
        channels: Dict[str, npt.ArrayLike],
        attrs: Optional[Dict[str, Dict[str, Union[int, float, str]]]] = None,
    ) -> None: ...
    @property
    def meta(self) -> Dict[str, Union[int, float, str]]: ...
    @property
    def channels(self) -> Dict[str, npt.NDArray[np.float32]]:
        """Read-only float32 views of the samples the reader filled (not copies)."""
    @property
    def channel_attrs(self) -> Dict[str, Dict[str, Union[int, float, str]]]: ...
    @property
    def t(self) -> npt.NDArray[np.float64]:
        """Seconds from the trigger."""
    @property
    def sample_rate_hz(self) -> float: ...
    @property
    def shot_id(self) -> str: ...
    @property
    def kind(self) -> str: ...
    @property
    def n_samples(self) -> int: ...
    @property
    def path(self) -> Optional[str]: ...
    @property
    def layout(self) -> Optional[str]: ...
    def write(self, path: Path) -> None:
        """Write in the layout the extension names (.csv, .h5, .mcap)."""
    def to_pandas(self) -> Any:
        """A pandas DataFrame indexed by t_s (needs pandas)."""
    def __len__(self) -> int: ...

class Reduction:
    """A shot reduced; attributes are the top-level keys of to_dict()."""

    shot_id: str
    kind: str
    rod_id: Optional[str]
    date: Optional[str]
    calibration: Dict[str, Any]
    ring_period_s: Optional[float]
    filter_window_s: float
    window_source: str
    bending_ratio: float
    specimen: Optional[Dict[str, Any]]
    applied: Optional[Dict[str, Any]]
    transmitted: Optional[Dict[str, Any]]
    impulse_ratio: Optional[float]
    models: Dict[str, Any]
    direct: Optional[Dict[str, Any]]
    source: Optional[Dict[str, Any]]
    threat: Optional[Dict[str, Any]]
    def to_dict(self) -> Dict[str, Any]:
        """Equal to `blastlab reduce FILE --json`."""
    @property
    def warnings(self) -> List[str]: ...
    @property
    def instruments(self) -> List[Dict[str, Any]]: ...
    @property
    def traces(self) -> Dict[str, npt.NDArray[np.float64]]:
        """t_s, applied_pa, transmitted_pa, raw_gauges_pa, the running impulses, rppl_pa, fv_pa."""
    def _repr_html_(self) -> str: ...
    def __str__(self) -> str:
        """The text `blastlab reduce` prints for this shot."""
    def __getattr__(self, name: str) -> Any: ...

class Campaign:
    def to_dict(self) -> Dict[str, Any]:
        """Equal to `blastlab campaign ... --json`."""
    @property
    def shots(self) -> List[Reduction]: ...
    @property
    def groups(self) -> List[Dict[str, Any]]: ...
    @property
    def rods(self) -> List[Dict[str, Any]]: ...
    @property
    def warnings(self) -> List[str]: ...
    def to_pandas(self) -> Any: ...
    def _repr_html_(self) -> str: ...
    def __len__(self) -> int: ...

def read(path: Path) -> Record: ...
def reduce(
    record: Union[Record, Path],
    *,
    factor: Optional[float] = None,
    calibration: Optional[str] = None,
    calibration_dir: Optional[Path] = None,
    rods_dir: Optional[Path] = None,
    models: Sequence[str] = ("rppl", "fv"),
    sweep: bool = True,
    window: str = "calibration",
    threat: Optional[str] = None,
    cells: Union[int, str, None] = None,
) -> Reduction: ...
def campaign(
    inputs: Union[Path, Sequence[Path]],
    *,
    factor: Optional[float] = None,
    calibration: Optional[str] = None,
    calibration_dir: Optional[Path] = None,
    rods_dir: Optional[Path] = None,
    models: Sequence[str] = ("rppl", "fv"),
    sweep: bool = True,
    window: str = "calibration",
    bisection: bool = True,
    blast_tolerance: float = 0.15,
    cells: Union[int, str, None] = None,
    uncertainty: str = "linear",
    fv_spread: Optional[int] = None,
) -> Campaign: ...
def calibrate(
    files: Sequence[Path],
    *,
    rod: str,
    reference: str = "P2",
    window: str = "auto",
    save: bool = False,
    date: Optional[str] = None,
    calibration_dir: Optional[Path] = None,
    rods_dir: Optional[Path] = None,
) -> Dict[str, Any]: ...
def rppl(
    material: Optional[str] = None,
    *,
    load: str,
    rho: Optional[Quantity] = None,
    sigma0: Optional[Quantity] = None,
    eps_d: Optional[Quantity] = None,
    length: Optional[Quantity] = None,
) -> Dict[str, Any]: ...
def fv(
    material: str,
    length: Quantity,
    cells: Union[int, str],
    load: Optional[str] = None,
    *,
    t_end: Quantity,
    impactor: Optional[Tuple[Quantity, Quantity]] = None,
    boundary: str = "fixed",
    cfl: float = 0.6,
    scheme: str = "waf",
    limiter: str = "vanleer",
    initial_stress: Optional[Quantity] = None,
    profiles: Sequence[Quantity] = (),
    xt: int = 0,
    max_work: float = 2e9,
    max_memory: float = 2147483648.0,
    tensile_strength: Optional[Quantity] = None,
    bond: Optional[Quantity] = None,
    crushed_strain: Optional[float] = None,
) -> Dict[str, Any]: ...
def verify(only: Optional[str] = None) -> Dict[str, Any]: ...

class BarShot:
    """A split-Hopkinson bar shot reduced; attributes are the top-level keys of to_dict()."""

    shot_id: str
    bar: str
    method: str
    mode: str
    peak_stress_pa: float
    peak_strain: float
    peak_strain_rate_per_s: float
    balance: Dict[str, Any]
    timing: Dict[str, Any]
    foam: Optional[Dict[str, Any]]
    warnings: List[str]
    def to_dict(self) -> Dict[str, Any]:
        """Equal to `blastlab shpb FILE --json`."""
    @property
    def curve(self) -> Dict[str, "np.ndarray"]: ...
    @property
    def material_toml(self) -> Optional[str]: ...
    def _repr_html_(self) -> str: ...

def shpb(
    record: Union[Record, Path, str],
    *,
    bar: str,
    specimen: Tuple[float, float],
    incident: Optional[Sequence[str]] = None,
    transmitted: Optional[Sequence[str]] = None,
    mode: str = "compression",
    method: str = "one-wave",
    dispersion: Optional[str] = None,
    align_bound: Union[str, float, None] = None,
    density: Optional[float] = None,
    eps_d: Optional[float] = None,
) -> BarShot: ...

class StudyPlan:
    """A design study in progress: each round's runs as bytes, their answers fed back."""
    def __init__(self, path: str, cache: Optional[str] = None) -> None: ...
    def tasks(self) -> List[bytes]: ...
    def feed(self, answers: List[bytes]) -> None: ...
    def run_here(self) -> None: ...
    def answer_json(self) -> str: ...
    def text(self) -> str: ...
    def write(self, out: str) -> str: ...
    @property
    def made(self) -> int: ...
    @property
    def kept(self) -> int: ...

def study_run(task: bytes) -> bytes:
    """One study run from its task's bytes, without the interpreter lock."""
