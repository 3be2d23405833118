#!/usr/bin/env python3
"""Per-bridge cost of capbridge's vectorised calls against the C ABI, measured side by side in
one run: the numpy call (Table.bridge_at_suction on arrays), the C batch call
(cb_bridges_at_suction, one call through ctypes on the same arrays: the C loop itself), and the
old ctypes wrapper's per-call path (tests/c/capbridge.py, one Python call per bridge). Same
contacts as tests/c/bench_capbridge.c: 20,000 seeded contacts, r in [0.1, 1], D* in [0, 0.05],
H log-uniform in [1, 1000], theta 30 deg. Repetitions alternate between the ways; the table
prints the median (and fastest) ns per bridge. Constant volume: VolumeTable.bridge_at_volume on
arrays against cb_volume_bridge per call (the C ABI has no batch call for it).

usage: python bench.py [--lib target/release/libcapbridge.so] [--reps 21]
(run with the capbridge package installed, e.g. target/pyvenv/bin/python python/bench.py)
"""

import argparse
import ctypes
import importlib.util
import os
import statistics
import time
from pathlib import Path

import sys

# This file sits beside the package's source (python/capbridge, without its compiled part):
# import the installed package, not that directory.
sys.path = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]

import numpy as np  # noqa: E402

import capbridge  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    ap.add_argument("--lib", default=str(target / "release" / "libcapbridge.so"))
    ap.add_argument("--reps", type=int, default=21)
    ap.add_argument("--n", type=int, default=20000)
    a = ap.parse_args()

    spec = importlib.util.spec_from_file_location("capbridge_ctypes",
                                                  ROOT / "tests" / "c" / "capbridge.py")
    old = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(old)
    lib = old.load_library(a.lib)

    rng = np.random.default_rng(42)
    n = a.n
    r = 0.1 + 0.9 * rng.random(n)
    gap = 0.05 * rng.random(n)
    h = np.exp(np.log(1000.0) * rng.random(n))
    table_path = str(ROOT / "tables" / "default.h5")
    t = capbridge.Table.open(table_path)
    ct = old.Table(table_path, lib=lib)
    out = (old.Bridge * n)()
    dp = ctypes.POINTER(ctypes.c_double)

    # Constant volume: the volumes of the first 2000 contacts with a bridge, stretched 1.5x.
    b0 = t.bridge_at_suction(r, gap, 30.0, h)
    ok = np.flatnonzero(b0["exists"])[:2000]
    vr, vg, vv = r[ok], 1.5 * gap[ok], b0["volume"][ok]
    vt_path = str(ROOT / "tables" / "volume.h5")
    vt = capbridge.VolumeTable.open(vt_path)
    cvt = old.VolumeTable(vt_path, lib=lib)

    def numpy_call():
        t.bridge_at_suction(r, gap, 30.0, h)
        return n

    def c_batch():
        rc = lib.cb_bridges_at_suction(ct._handle, n, r.ctypes.data_as(dp),
                                       gap.ctypes.data_as(dp), 30.0, h.ctypes.data_as(dp), out)
        assert rc == 0
        return n

    def ctypes_per_call():
        at = ct.at_suction
        for i in range(n):
            at(r[i], gap[i], 30.0, h[i])
        return n

    def numpy_volume():
        vt.bridge_at_volume(vr, vg, 30.0, vv)
        return len(vr)

    def ctypes_volume():
        bridge = cvt.bridge
        for i in range(len(vr)):
            bridge(vr[i], vg[i], 30.0, vv[i])
        return len(vr)

    # The answers agree before anything is timed.
    c_batch()
    for i in range(0, n, 997):
        assert out[i].status == b0["status"][i] and out[i].force == b0["force"][i]

    ways = [("numpy: Table.bridge_at_suction(arrays)", numpy_call),
            ("C: cb_bridges_at_suction, one batch call", c_batch),
            ("old ctypes wrapper: Table.at_suction per bridge", ctypes_per_call),
            ("numpy: VolumeTable.bridge_at_volume(arrays)", numpy_volume),
            ("old ctypes wrapper: VolumeTable.bridge per bridge (cb_volume_bridge)",
             ctypes_volume)]
    times = {name: [] for name, _ in ways}
    for _, f in ways:
        f()  # warm up
    for _ in range(a.reps):
        for name, f in ways:
            t0 = time.perf_counter()
            k = f()
            times[name].append((time.perf_counter() - t0) * 1e9 / k)
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"{n} contacts ({int(b0['exists'].sum())} with a bridge), theta 30 deg; constant volume: "
          f"{len(vr)} contacts; median (fastest) of {a.reps} alternating runs\n")
    print("| call | ns per bridge, median | fastest | vs C batch |")
    print("|---|---|---|---|")
    cb = med["C: cb_bridges_at_suction, one batch call"]
    for name, _ in ways:
        print(f"| {name} | {med[name]:.0f} | {min(times[name]):.0f} | {med[name] / cb:.2f}x |")
    ratio = med["numpy: Table.bridge_at_suction(arrays)"] / cb
    print(f"\nnumpy call / C batch call: {ratio:.2f} (goal: <= 1.5)")


if __name__ == "__main__":
    main()
