"""Vectorised bridge queries: against the exact solver (tablegen solve --json) within the
table's own measured accuracy, against the C ABI bit for bit, broadcasting, statuses, errors."""

import math
import numpy as np
import pytest

import capbridge
from conftest import ROOT, run_json


def stated(table, quantity):
    """The table's measured max relative error of a quantity (from its file)."""
    for s in table.accuracy:
        if s["quantity"] == quantity:
            assert s["points"] > 0
            return s["max"]
    raise AssertionError(f"the table states no accuracy for {quantity}: {table.accuracy}")


def test_metadata_of_the_shipped_table(table):
    # The README's figures for the default table: 90,272 nodes, r 0.1-1, theta 0-60, H 0.1-1e5.
    n = table.nodes
    assert n["r"] * n["theta"] * n["suction"] * n["gap"] == 90272
    assert table.r_range == (0.1, 1.0)
    assert table.theta_range == (0.0, 60.0)
    assert table.suction_range == (0.1, 1e5)
    assert table.order == 6
    assert "tablegen build" in table.provenance["command"]
    assert {s["quantity"] for s in table.accuracy} >= {"volume", "force", "delta1", "delta2"}
    assert table.failed_nodes == 0


def test_bridges_agree_with_the_exact_solver_within_the_stated_accuracy(table, tablegen):
    rng = np.random.default_rng(14)
    n = 24
    r = rng.uniform(0.15, 1.0, n)
    theta = rng.choice([0.0, 12.5, 30.0, 47.0], n)
    h = np.exp(rng.uniform(np.log(0.5), np.log(5e4), n))
    frac = rng.uniform(0.0, 0.98, n)
    d_rupt = table.rupture_gap(r, theta, h)
    assert d_rupt["status"].tolist() == [0] * n
    gap = frac * d_rupt["rupture_gap"]
    b = table.bridge_at_suction(r, gap, theta, h)
    assert b["status"].tolist() == [capbridge.BRIDGE] * n
    tol = {q: 2.0 * stated(table, q) for q in ("volume", "force", "delta1", "delta2",
                                                "rupture_gap")}
    for i in range(n):
        e = run_json([tablegen, "solve", "--r", repr(float(r[i])), "--gap", repr(float(gap[i])), "--theta",
                      repr(float(theta[i])), "--h", repr(float(h[i])), "--json"])
        assert e["status"] == "ok"
        for q in ("volume", "force", "delta1", "delta2", "rupture_gap"):
            rel = abs(b[q][i] - e[q]) / abs(e[q])
            assert rel <= tol[q], (i, q, b[q][i], e[q], rel, tol[q])


def test_beyond_rupture_is_no_bridge_with_zeros_and_the_rupture_gap(table, tablegen):
    d = table.rupture_gap(0.5, 30.0, 10.0)["rupture_gap"]
    b = table.bridge_at_suction(0.5, d * np.array([0.999, 1.001]), 30.0, 10.0)
    assert b["status"].tolist() == [capbridge.BRIDGE, capbridge.NO_BRIDGE]
    assert b["exists"].tolist() == [True, False]
    assert b["force"][1] == 0.0 and b["volume"][1] == 0.0
    assert b["rupture_gap"][1] == d
    e = run_json([tablegen, "solve", "--r", "0.5", "--gap", repr(float(d * 1.001)), "--theta",
                  "30", "--h", "10", "--json"])
    assert e["status"] == "no_bridge"
    assert abs(e["rupture_gap"] - d) / d <= 2 * stated(table, "rupture_gap")


def test_outside_the_table_is_status_2_with_nan_never_zero(table):
    b = table.bridge_at_suction([0.05, 0.5, 0.5, 0.5], 0.001, [30.0, 30.0, 70.0, 30.0],
                                [10.0, 1e7, 10.0, 10.0])
    assert b["status"].tolist() == [2, 2, 2, 0]
    for q in ("volume", "force", "delta1", "delta2", "rupture_gap"):
        assert np.isnan(b[q][:3]).all() and np.isfinite(b[q][3])
    assert not b["exists"][:3].any()


def test_broadcasting_shapes_and_layouts(table):
    r = np.array([0.3, 0.6, 1.0])[:, None]          # (3, 1)
    gap = np.linspace(0.0, 0.02, 4)                  # (4,)
    b = table.bridge_at_suction(r, gap, 20.0, 50.0)
    for k in ("volume", "force", "delta1", "delta2", "rupture_gap", "status", "exists"):
        assert b[k].shape == (3, 4), k
    for i in range(3):
        for j in range(4):
            one = table.bridge_at_suction(float(r[i, 0]), float(gap[j]), 20.0, 50.0)
            assert one["force"].shape == ()
            assert one["force"] == b["force"][i, j] and one["status"] == b["status"][i, j]
    # Non-contiguous views, lists and integers give the same numbers as contiguous floats.
    big = np.linspace(0.2, 1.0, 24).reshape(4, 6)
    t = table.bridge_at_suction(big.T, 0.001, 20, 50)
    c = table.bridge_at_suction(np.ascontiguousarray(big.T), 0.001, 20.0, 50.0)
    assert t["force"].shape == (6, 4)
    np.testing.assert_array_equal(t["force"], c["force"])
    s = table.bridge_at_suction(big[:, ::2], 0.001, 20.0, 50.0)
    np.testing.assert_array_equal(s["force"], c["force"].T[:, ::2])
    lst = table.bridge_at_suction([0.5, 1], [0, 0], [20, 20], [50, 50])
    np.testing.assert_array_equal(lst["force"], table.bridge_at_suction(
        np.array([0.5, 1.0]), 0.0, 20.0, 50.0)["force"])
    empty = table.bridge_at_suction(np.zeros((0, 3)), 0.0, 20.0, 50.0)
    assert empty["force"].shape == (0, 3)


def test_invalid_input_raises_naming_the_argument_and_element(table):
    cases = [
        (dict(r=[0.5, math.nan], gap=0.0, theta=0.0, suction=1.0), "r", "(1,)"),
        (dict(r=0.5, gap=[[0.0, 0.1], [-0.1, 0.0]], theta=0.0, suction=1.0), "gap", "(1, 0)"),
        (dict(r=1.5, gap=0.0, theta=0.0, suction=1.0), "r", "()"),
        (dict(r=0.5, gap=0.0, theta=95.0, suction=1.0), "theta", "()"),
        (dict(r=0.5, gap=0.0, theta=0.0, suction=math.inf), "suction", "()"),
    ]
    for kw, name, idx in cases:
        with pytest.raises(ValueError) as e:
            table.bridge_at_suction(**kw)
        msg = str(e.value)
        assert (msg.startswith(f"{name}: ") or f"invalid {name} =" in msg) and idx in msg, msg
    with pytest.raises(ValueError, match="gap: shape"):
        table.bridge_at_suction(np.ones(3) * 0.5, np.zeros(4), 0.0, 1.0)
    with pytest.raises(ValueError, match="^suction: cannot be read"):
        table.bridge_at_suction(0.5, 0.0, 0.0, "ten")


def test_numpy_answers_are_the_c_abis_bit_for_bit(table, libcapbridge):
    import importlib.util
    # The old ctypes wrapper, under another name (it is also called capbridge).
    spec = importlib.util.spec_from_file_location("capbridge_ctypes",
                                                  ROOT / "tests" / "c" / "capbridge.py")
    cb = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(cb)
    rng = np.random.default_rng(7)
    n = 500
    r = rng.uniform(0.1, 1.0, n)
    gap = rng.uniform(0.0, 0.05, n)
    h = np.exp(rng.uniform(0.0, np.log(1e4), n))
    b = table.bridge_at_suction(r, gap, 30.0, h)
    assert set(b["status"].tolist()) == {0, 1}  # both answers are exercised
    with cb.Table(str(ROOT / "tables" / "default.h5"), lib=str(libcapbridge)) as t:
        for i in range(n):
            c = t.at_suction(r[i], gap[i], 30.0, h[i])
            assert c.status == b["status"][i]
            if c.status == 0:
                for q in ("volume", "force", "delta1", "delta2", "rupture_gap"):
                    assert getattr(c, q) == b[q][i], (i, q)
            else:
                assert c.rupture_gap == b["rupture_gap"][i]
        c = t.at_volume(0.5, 0.01, 30.0, 0.004)
        v = table.bridge_at_volume(0.5, 0.01, 30.0, 0.004)
        assert c.status == 0 and v["status"] == 0
        assert (c.force, c.suction, c.delta1) == (v["force"], v["suction"], v["delta1"])


def test_volume_inversion_recovers_the_suction(table):
    r = np.array([0.3, 0.7, 1.0])
    gap = np.array([0.0, 0.005, 0.001])
    h = np.array([3.0, 30.0, 300.0])
    b = table.bridge_at_suction(r, gap, 10.0, h)
    assert (b["status"] == 0).all()
    v = table.bridge_at_volume(r, gap, 10.0, b["volume"])
    assert (v["status"] == 0).all()
    np.testing.assert_allclose(v["suction"], h, rtol=1e-9)
    np.testing.assert_allclose(v["force"], b["force"], rtol=1e-9)
    with pytest.raises(ValueError, match="invalid volume"):
        table.bridge_at_volume(0.5, 0.0, 10.0, [1e-3, -1.0])


def test_volume_table_against_the_exact_constant_volume_solver(volume_table, tablegen):
    vt = volume_table
    assert vt.r_range == (0.0, 1.0) and vt.failed_nodes == 0
    tol_f = 2 * stated(vt, "force")
    tol_d = 2 * stated(vt, "rupture_gap")
    cases = [(0.5, 20.0, 1e-3, 0.01), (1.0, 0.0, 1e-4, 0.02), (0.3, 40.0, 2e-5, 0.001),
             (0.0, 20.0, 1e-3, 0.01)]
    r, th, v, g = (np.array(c) for c in zip(*cases))
    b = vt.bridge_at_volume(r, g, th, v)
    rg = vt.rupture_gap(r, th, v)
    assert b["status"].tolist() == [0] * 4 and rg["status"].tolist() == [0] * 4
    np.testing.assert_array_equal(b["rupture_gap"], rg["rupture_gap"])
    np.testing.assert_array_equal(b["volume"], v)
    for i, (ri, ti, vi, gi) in enumerate(cases):
        geo = ["--wall"] if ri == 0.0 else ["--r", repr(float(ri))]
        e = run_json([tablegen, "solve-volume", *geo, "--theta", repr(float(ti)), "--volume", repr(float(vi)),
                      "--gap", repr(float(gi)), "--json"])
        assert e["status"] == "ok", e
        assert abs(b["force"][i] - e["force"]) / abs(e["force"]) <= tol_f, (i, b["force"][i], e)
        assert abs(b["rupture_gap"][i] - e["rupture_gap"]) / e["rupture_gap"] <= tol_d
        assert abs(b["delta1"][i] - e["delta1"]) <= 1e-2 * e["delta1"]
        if ri == 0.0:
            assert b["delta2"][i] == 0.0
    # Beyond the constant-volume rupture: no bridge, zeros, the rupture gap kept.
    past = vt.bridge_at_volume(r, rg["rupture_gap"] * 1.0001, th, v)
    assert past["status"].tolist() == [1] * 4 and (past["force"] == 0).all()
    np.testing.assert_array_equal(past["rupture_gap"], rg["rupture_gap"])
    out = vt.bridge_at_volume(0.5, 0.01, 20.0, [1e-12, 1e-3])
    assert out["status"].tolist() == [2, 0] and np.isnan(out["force"][0])
    with pytest.raises(ValueError, match=r"invalid r = .*\(0,\)"):
        vt.bridge_at_volume([-0.5, 0.5], 0.01, 20.0, 1e-3)


def test_files_that_cannot_be_read_are_named(tmp_path):
    missing = tmp_path / "nope.h5"
    with pytest.raises(capbridge.TableFileError, match="nope.h5"):
        capbridge.Table.open(missing)
    junk = tmp_path / "junk.h5"
    junk.write_bytes(b"not an HDF5 file at all" * 10)
    with pytest.raises(OSError, match="junk.h5"):
        capbridge.VolumeTable.open(junk)
    # A volume table is not a suction table.
    with pytest.raises(capbridge.TableFileError, match="volume.h5"):
        capbridge.Table.open(ROOT / "tables" / "volume.h5")


def test_threads_share_one_table(table):
    from concurrent.futures import ThreadPoolExecutor
    r = np.linspace(0.1, 1.0, 20000)
    ref = table.bridge_at_suction(r, 0.002, 30.0, 20.0)
    with ThreadPoolExecutor(4) as ex:
        outs = list(ex.map(lambda _: table.bridge_at_suction(r, 0.002, 30.0, 20.0), range(8)))
    for o in outs:
        np.testing.assert_array_equal(o["force"], ref["force"])
