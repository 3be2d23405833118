"""The GIL is released during long calls, and nothing errors at interpreter exit (the old
ctypes wrapper's __del__ raised TypeError at shutdown, inside Yade too)."""

import subprocess
import sys
import threading
import time

import numpy as np

import capbridge
from conftest import ROOT


def test_the_gil_is_released_during_a_long_call(table):
    r = np.linspace(0.1, 1.0, 3_000_000)
    span = {}

    def work():
        span["t0"] = time.perf_counter()
        table.bridge_at_suction(r, 0.001, 30.0, 20.0)
        span["t1"] = time.perf_counter()

    th = threading.Thread(target=work)
    stamps = []
    th.start()
    while th.is_alive():
        stamps.append(time.perf_counter())  # Python bytecode: needs the GIL
    th.join()
    t0, t1 = span["t0"], span["t1"]
    inside = [s for s in stamps if t0 < s < t1]
    assert t1 - t0 > 0.1, "the call is too short to tell"
    # Holding the GIL, this thread could run only at the call's two ends (one switch interval,
    # 5 ms, each); released, it runs all along.
    assert inside and inside[-1] - inside[0] > 0.5 * (t1 - t0), (t1 - t0, len(inside))


def test_no_error_at_interpreter_exit(tmp_path):
    script = tmp_path / "exit.py"
    script.write_text(
        "import capbridge, numpy as np\n"
        f"t = capbridge.Table.open({str(ROOT / 'tables' / 'default.h5')!r})\n"
        f"v = capbridge.VolumeTable.open({str(ROOT / 'tables' / 'volume.h5')!r})\n"
        "b = t.bridge_at_suction(np.full((3, 2), 0.5), 0.01, 30.0, 10.0)\n"
        "c = v.bridge_at_volume(0.5, 0.01, 20.0, 1e-3)\n"
        "keep = [t, v, b, c]  # alive until the interpreter tears down\n"
        "print('ok', float(b['force'][0, 0]))\n")
    p = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                       cwd=tmp_path)
    assert p.returncode == 0 and p.stderr == "", p.stderr
    assert p.stdout.startswith("ok 0.4")


def test_version():
    assert capbridge.__version__ == capbridge.version() and capbridge.__version__.count(".") == 2
