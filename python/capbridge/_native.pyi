"""Type stubs of capbridge._native, the compiled part of capbridge (PyO3)."""

import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike
PathLike = Union[str, "os.PathLike[str]"]
Answer = Dict[str, np.ndarray]
"""Arrays of the broadcast shape: float64 columns, ``status`` (int32), ``exists`` (bool)."""

BRIDGE: int
"""status 0: a stable bridge; every field holds its value."""
NO_BRIDGE: int
"""status 1: no bridge (beyond rupture); volume, force, delta1, delta2 are 0."""
OUT_OF_RANGE: int
"""status 2: outside the table (or no valid data there); every float is NaN."""

class TableFileError(OSError):
    """A table file that cannot be read or written (the message names the file)."""

class PackingError(ValueError):
    """A packing file (file, line, field named) or arrays that do not make a packing."""

class CurveError(RuntimeError):
    """A retention curve that could not be computed (the pair named)."""

class Table:
    """A bridge table at constant suction (HDF5 from ``tablegen build``); immutable."""

    @staticmethod
    def open(path: PathLike) -> "Table":
        """Opens a table (e.g. tables/default.h5); TableFileError names the file."""
    @property
    def path(self) -> str: ...
    @property
    def r_range(self) -> Tuple[float, float]:
        """(min, max) of r = R1/R2."""
    @property
    def theta_range(self) -> Tuple[float, float]:
        """(min, max) contact angle, degrees."""
    @property
    def suction_range(self) -> Tuple[float, float]:
        """(min, max) reduced suction H = s R2/sigma."""
    @property
    def nodes(self) -> Dict[str, int]:
        """Node counts: r, theta, suction, gap."""
    @property
    def order(self) -> int: ...
    @property
    def provenance(self) -> Dict[str, str]:
        """generator, command, solver: how the table was made."""
    @property
    def accuracy(self) -> List[Dict[str, Any]]:
        """Measured interpolation errors at held-out points (quantity, points, max, median, p99)."""
    @property
    def failed_nodes(self) -> int: ...
    def bridge_at_suction(
        self, r: ArrayLike, gap: ArrayLike, theta: ArrayLike, suction: ArrayLike
    ) -> Answer:
        """Stable bridges at reduced suction H, broadcast: keys volume, force, delta1, delta2,
        rupture_gap, status, exists. NO_BRIDGE: zeros with rupture_gap given; OUT_OF_RANGE: NaN.
        ValueError names the invalid argument and element."""
    def bridge_at_volume(
        self, r: ArrayLike, gap: ArrayLike, theta: ArrayLike, volume: ArrayLike
    ) -> Answer:
        """Bridges of volume V* on the suction table's stable branch (H found in ``suction``);
        reports NO_BRIDGE before the true constant-volume rupture: prefer VolumeTable."""
    def rupture_gap(self, r: ArrayLike, theta: ArrayLike, suction: ArrayLike) -> Answer:
        """D*_rupt(r, theta, H): keys rupture_gap, status (0 or 2), exists."""

class VolumeTable:
    """A constant-volume bridge table (HDF5 from ``tablegen build-volume``); immutable."""

    @staticmethod
    def open(path: PathLike) -> "VolumeTable":
        """Opens a volume table (e.g. tables/volume.h5)."""
    @property
    def path(self) -> str: ...
    @property
    def r_range(self) -> Tuple[float, float]:
        """(min, max) r = R1/R2; 0 is a sphere at a flat wall."""
    @property
    def theta_range(self) -> Tuple[float, float]: ...
    @property
    def volume_r1_range(self) -> Tuple[float, float]:
        """(min, max) V/R1^3 (V* = r^3 V/R1^3 over R2)."""
    @property
    def nodes(self) -> Dict[str, int]: ...
    @property
    def order(self) -> int: ...
    @property
    def provenance(self) -> Dict[str, str]: ...
    @property
    def accuracy(self) -> List[Dict[str, Any]]: ...
    @property
    def failed_nodes(self) -> int: ...
    def bridge_at_volume(
        self, r: ArrayLike, gap: ArrayLike, theta: ArrayLike, volume: ArrayLike
    ) -> Answer:
        """Constant-volume bridges (r = 0: wall, lengths over the sphere's radius): keys volume,
        force, delta1, delta2, rupture_gap, suction, status, exists."""
    def rupture_gap(self, r: ArrayLike, theta: ArrayLike, volume: ArrayLike) -> Answer:
        """The constant-volume rupture gap: keys rupture_gap, status (0 or 2), exists."""

def retention_curve(
    packing: Optional[PathLike] = None,
    *,
    centres: Optional[npt.NDArray[np.float64]] = None,
    radii: Optional[npt.NDArray[np.float64]] = None,
    cell: Optional[Sequence[float]] = None,
    box: Optional[Sequence[float]] = None,
    suction: Union[str, ArrayLike, None] = None,
    theta: float = 0.0,
    surface_tension: float = 0.0728,
    grain_density: float = 2650.0,
    path: str = "drying",
    contact_tolerance: float = 1e-9,
    table: Union[Table, PathLike, None] = None,
    direct: bool = False,
    fallback_exact: bool = False,
    format: Optional[str] = None,
    length_unit: str = "m",
    cell_volume: Optional[float] = None,
    grains_volume: Optional[float] = None,
    grains: Optional[int] = None,
    sample_volume: Optional[float] = None,
    porosity: Optional[float] = None,
    grains_box: bool = False,
) -> Dict[str, Any]:
    """The retention curve of a packing file or of centres/radii arrays, as ``evaluator curve``
    (suction default "1:1000:50kPa"): arrays per suction and scalars (see python/README.md)."""

def build_table(
    out: PathLike,
    *,
    r: Tuple[float, float, int],
    theta: Tuple[float, float, int],
    suction: Tuple[float, float, int],
    gap_nodes: int = 16,
    order: int = 6,
    check_points: int = 2000,
) -> Table:
    """Builds a suction table with the exact solver, checks it, writes it, returns it."""

def build_scene_table(
    out: PathLike,
    packing: Optional[PathLike] = None,
    *,
    centres: Optional[npt.NDArray[np.float64]] = None,
    radii: Optional[npt.NDArray[np.float64]] = None,
    cell: Optional[Sequence[float]] = None,
    box: Optional[Sequence[float]] = None,
    theta: float,
    suction: Union[str, Sequence[float]],
    surface_tension: float = 0.0728,
    tolerance: float = 1e-4,
    format: Optional[str] = None,
    length_unit: str = "m",
) -> Table:
    """The smallest table a packing needs at one contact angle over a suction range (Pa),
    refined until its measured V*, F* error is within ``tolerance`` (tablegen build --scene)."""

def version() -> str: ...
