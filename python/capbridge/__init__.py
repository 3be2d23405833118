"""capbridge: capillary liquid bridges between spheres and water-retention curves of granular
packings, from the project's bridge tables (the same Rust code as the C ABI and the CLIs).

Dimensionless conventions everywhere (as ``tablegen solve``): lengths over R2, the larger
radius; r = R1/R2 in (0, 1]; gap D* = D/R2; theta in degrees; reduced suction H = s R2/sigma;
volume V* = V/R2^3; force F* = F/(2 pi sigma R2), attractive positive; filling angles delta1
(smaller sphere) and delta2 (larger) in degrees. Packing-level inputs and outputs
(``retention_curve``) are SI: metres, Pa, N/m, m^3.

    import numpy as np, capbridge
    t = capbridge.Table.open("tables/default.h5")
    b = t.bridge_at_suction(r=0.5, gap=np.linspace(0, 0.05, 11), theta=30.0, suction=10.0)
    b["force"], b["status"]          # arrays of shape (11,); status 0 bridge, 1 none, 2 outside

Every vectorised call broadcasts its arguments with numpy's rules and returns a dict of arrays
of the broadcast shape, with a per-element ``status`` (BRIDGE, NO_BRIDGE, OUT_OF_RANGE, the C
ABI's codes) and an ``exists`` mask; invalid input raises ValueError naming the argument and
the element. See python/README.md.
"""

from ._native import (
    BRIDGE,
    NO_BRIDGE,
    OUT_OF_RANGE,
    CurveError,
    PackingError,
    Table,
    TableFileError,
    VolumeTable,
    build_scene_table,
    build_table,
    retention_curve,
    version,
)

__version__ = version()

__all__ = [
    "BRIDGE",
    "NO_BRIDGE",
    "OUT_OF_RANGE",
    "CurveError",
    "PackingError",
    "Table",
    "TableFileError",
    "VolumeTable",
    "build_scene_table",
    "build_table",
    "retention_curve",
    "version",
    "__version__",
]
