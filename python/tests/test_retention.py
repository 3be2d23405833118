"""retention_curve against `evaluator curve --json` on shipped packings (the same library
calls, so the same bits), from arrays as from the file, errors named; build_table."""

import numpy as np
import pytest

import capbridge
from conftest import ROOT, run_json

PACKINGS = ROOT / "tests" / "data" / "packings"
FIELDS = [  # the keys of `evaluator curve --json`'s points, the same in Python
    "suction_pa", "bridges", "coordination_number", "water_volume_m3", "saturation",
    "water_content_volumetric", "water_content_gravimetric", "merged_fraction",
    "capillary_stress_mean_pa", "capillary_stress_deviator_pa", "exact_fallback_pairs",
]
TENSOR = ["xx", "xy", "xz", "yy", "yz", "zz"]


def cli_curve(evaluator, packing, *args):
    return run_json([evaluator, "curve", packing, "--table", ROOT / "tables" / "default.h5",
                     "--json", *args])


def assert_same_curve(py, cli):
    pts = cli["points"]
    assert len(py["suction_pa"]) == len(pts) > 0
    for k in FIELDS:
        want = [p[k] for p in pts]
        if want[0] is None:
            assert py[k] is None, k
        else:
            assert py[k].tolist() == want, k
    if pts[0]["capillary_stress_xx_pa"] is not None:
        for ij in TENSOR:
            i, j = "xyz".index(ij[0]), "xyz".index(ij[1])
            got = py["capillary_stress_tensor_pa"][:, i, j]
            assert got.tolist() == [p[f"capillary_stress_{ij}_pa"] for p in pts], ij
            np.testing.assert_array_equal(got, py["capillary_stress_tensor_pa"][:, j, i])
    else:
        assert py["capillary_stress_tensor_pa"] is None
    assert py["grains"] == cli["grains"]
    assert py["candidate_pairs"] == cli["candidate_pairs"]
    assert py["sample_volume_m3"] == cli["sample_volume_m3"]
    assert py["sample_volume_source"] == cli["sample_volume_source"]
    assert py["porosity"] == cli["porosity"]


@pytest.mark.parametrize("name,theta,path", [
    ("yade-uniform-0.3-0.4mm-3000.spheres", 0.0, "drying"),
    ("yade-hostun-hn31-4000.spheres", 20.0, "drying"),
    ("gsd-a-4000.spheres", 0.0, "wetting"),
])
def test_curve_is_the_evaluators(evaluator, table, name, theta, path):
    p = PACKINGS / name
    py = capbridge.retention_curve(p, suction="1:1000:12kPa", theta=theta, table=table,
                                   path=path)
    cli = cli_curve(evaluator, p, "--suction", "1:1000:12kPa", "--theta", str(theta),
                    "--path", path)
    assert_same_curve(py, cli)
    # A non-trivial curve: bridges fall with suction, and the saturation with them.
    assert py["bridges"][0] > 0 and py["saturation"][0] > py["saturation"][-1] > 0
    assert py["method"] == "Chebyshev path"


def test_contact_list_has_no_stress_and_matches(evaluator, table):
    p = PACKINGS / "gsd-a-4000.contacts"
    # The volumes of the packing the list was taken from (its spheres file).
    _, radii, cell = read_yade(PACKINGS / "gsd-a-4000.spheres")
    vols = dict(cell_volume=float(np.prod(cell)),
                grains_volume=float(np.sum(4.0 / 3.0 * np.pi * radii**3)), grains=len(radii))
    py = capbridge.retention_curve(p, suction=[2e3, 2e4, 2e5], table=table, **vols)
    cli = cli_curve(evaluator, p, "--suction", "2000,20000,200000",
                    "--cell-volume", repr(vols["cell_volume"]),
                    "--grains-volume", repr(vols["grains_volume"]), "--grains", str(len(radii)))
    assert_same_curve(py, cli)
    assert py["capillary_stress_tensor_pa"] is None and py["merged_fraction"] is None


def read_yade(path):
    lines = path.read_text().splitlines()
    assert lines[0].startswith("##PERIODIC::")
    cell = [float(x) for x in lines[0].split()[1:4]]
    data = np.array([[float(x) for x in ln.split()[:4]] for ln in lines[1:] if ln.strip()])
    return data[:, :3], data[:, 3], cell


def test_arrays_give_the_files_curve(table):
    p = PACKINGS / "yade-uniform-0.3-0.4mm-3000.spheres"
    centres, radii, cell = read_yade(p)
    from_file = capbridge.retention_curve(p, suction="1:500:7kPa", table=table)
    from_arrays = capbridge.retention_curve(centres=centres, radii=radii, cell=cell,
                                            suction=np.geomspace(1e3, 5e5, 7), table=table)
    for k in FIELDS:
        np.testing.assert_allclose(from_arrays[k], from_file[k], rtol=1e-12, err_msg=k)
    # Millimetres in, the same curve.
    mm = capbridge.retention_curve(centres=centres * 1e3, radii=radii * 1e3,
                                   cell=[c * 1e3 for c in cell], length_unit="mm",
                                   suction=np.geomspace(1e3, 5e5, 7), table=table)
    np.testing.assert_allclose(mm["saturation"], from_file["saturation"], rtol=1e-9)


def test_exact_solver_reference_agrees_with_the_table(table):
    p = PACKINGS / "yade-uniform-0.3-0.4mm-3000.spheres"
    fast = capbridge.retention_curve(p, suction=[5e3, 5e4], table=table)
    exact = capbridge.retention_curve(p, suction=[5e3, 5e4], direct=True)
    assert exact["method"] == "exact solver"
    # README: Sr within 1e-5 of the exact solver on shipped packings, bridge counts identical.
    np.testing.assert_allclose(fast["saturation"], exact["saturation"], rtol=1e-5)
    assert fast["bridges"].tolist() == exact["bridges"].tolist()


def test_bad_inputs_are_named(tmp_path, table):
    bad = tmp_path / "bad.spheres"
    bad.write_text("##PERIODIC:: 1 1 1\n0.1 0.2 0.3 0.01\n0.5 0.5 zz 0.01\n")
    with pytest.raises(capbridge.PackingError, match=r"bad.spheres.*2|bad.spheres:3"):
        capbridge.retention_curve(bad, table=table)
    with pytest.raises(ValueError, match="suction"):
        capbridge.retention_curve(PACKINGS / "mono-2000.spheres", suction=[1e3, -5.0],
                                  table=table)
    with pytest.raises(ValueError, match="theta"):
        capbridge.retention_curve(PACKINGS / "mono-2000.spheres", theta=95.0, table=table)
    c = np.zeros((2, 3))
    with pytest.raises(capbridge.PackingError, match="cell= .* or box="):
        capbridge.retention_curve(centres=c + [[0.1, 0.1, 0.1], [0.5, 0.5, 0.5]],
                                  radii=np.array([0.01, 0.01]), table=table)
    with pytest.raises(capbridge.PackingError, match="radii: shape"):
        capbridge.retention_curve(centres=c, radii=np.ones(3), cell=[1, 1, 1], table=table)
    with pytest.raises(capbridge.PackingError, match="same centre"):
        capbridge.retention_curve(centres=c, radii=np.array([0.01, 0.01]), cell=[1, 1, 1],
                                  table=table)
    # A table at another contact angle is refused, not extrapolated (as the CLI).
    small = tmp_path / "t20.h5"
    t20 = capbridge.build_table(small, r=(0.5, 1.0, 4), theta=(20.0, 20.0, 1),
                                suction=(10.0, 100.0, 5), gap_nodes=6, order=4, check_points=0)
    with pytest.raises(capbridge.TableFileError, match="theta"):
        capbridge.retention_curve(PACKINGS / "mono-2000.spheres", theta=0.0, table=t20)


def test_built_table_round_trips_and_meets_its_measured_accuracy(tmp_path, tablegen):
    out = tmp_path / "scene.h5"
    t = capbridge.build_table(out, r=(0.5, 1.0, 5), theta=(20.0, 20.0, 1),
                              suction=(10.0, 100.0, 7), gap_nodes=8, order=4, check_points=400)
    assert out.exists() and t.nodes == {"r": 5, "theta": 1, "suction": 7, "gap": 8}
    assert "capbridge.build_table" in t.provenance["command"]
    again = capbridge.Table.open(out)
    r = np.array([0.55, 0.8, 0.95])
    h = np.array([12.0, 40.0, 90.0])
    gap = 0.5 * t.rupture_gap(r, 20.0, h)["rupture_gap"]
    a, b = t.bridge_at_suction(r, gap, 20.0, h), again.bridge_at_suction(r, gap, 20.0, h)
    np.testing.assert_array_equal(a["force"], b["force"])
    fmax = next(s["max"] for s in t.accuracy if s["quantity"] == "force")
    assert 0 < fmax < 1e-2
    for i in range(3):
        e = run_json([tablegen, "solve", "--r", repr(float(r[i])), "--gap", repr(float(gap[i])),
                      "--theta", "20", "--h", repr(float(h[i])), "--json"])
        assert abs(a["force"][i] - e["force"]) / e["force"] <= 2 * fmax
    # Outside its grid: status 2.
    assert t.bridge_at_suction(0.3, 0.0, 20.0, 50.0)["status"] == 2
    with pytest.raises(ValueError, match="order"):
        capbridge.build_table(tmp_path / "x.h5", r=(0.5, 1.0, 5), theta=(20.0, 20.0, 1),
                              suction=(10.0, 100.0, 7), order=5)


def test_scene_table_is_tablegens_and_serves_the_curve(tmp_path, tablegen, table):
    p = PACKINGS / "yade-uniform-0.3-0.4mm-3000.spheres"
    ours = capbridge.build_scene_table(tmp_path / "py.h5", p, theta=20.0, suction=(5e3, 5e4),
                                       tolerance=1e-3)
    cli = tmp_path / "cli.h5"
    run = __import__("subprocess").run(
        [str(tablegen), "build", "--scene", str(p), "--theta", "20", "--suction", "5:50kPa",
         "--tolerance", "1e-3", "--quiet", "--out", str(cli)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    theirs = capbridge.Table.open(cli)
    assert ours.nodes == theirs.nodes and ours.r_range == theirs.r_range
    assert ours.suction_range == theirs.suction_range and ours.theta_range == (20.0, 20.0)
    assert ours.r_range[0] < 1.0  # a polydisperse packing: a range of radius ratios
    rng = np.random.default_rng(3)
    r = rng.uniform(*ours.r_range, 50)
    h = np.exp(rng.uniform(*np.log(ours.suction_range), 50))
    gap = rng.uniform(0, 1, 50) * ours.rupture_gap(r, 20.0, h)["rupture_gap"]
    a, b = ours.bridge_at_suction(r, gap, 20.0, h), theirs.bridge_at_suction(r, gap, 20.0, h)
    assert (a["status"] == 0).all()
    for q in ("volume", "force", "delta1", "rupture_gap"):
        np.testing.assert_array_equal(a[q], b[q])
    err = next(s for s in ours.accuracy if s["quantity"] == "force")
    assert 0 < err["max"] <= 1e-3
    # The scene's curve from its own table and from the shipped one agree to the tables'
    # accuracy, with the same bridges.
    s = np.geomspace(5e3, 5e4, 5)
    c1 = capbridge.retention_curve(p, suction=s, theta=20.0, table=ours)
    c2 = capbridge.retention_curve(p, suction=s, theta=20.0, table=table)
    np.testing.assert_allclose(c1["saturation"], c2["saturation"], rtol=2e-3)
    assert c1["bridges"].tolist() == c2["bridges"].tolist()
    with pytest.raises(capbridge.PackingError, match="gsd-a-4000.contacts"):
        capbridge.build_scene_table(tmp_path / "x.h5", PACKINGS / "gsd-a-4000.contacts",
                                    theta=20.0, suction=(5e3, 5e4))


@pytest.mark.parametrize("py_kw,cli_args", [
    (dict(porosity=0.42), ["--porosity", "0.42"]),
    (dict(grains_box=True), ["--grains-box"]),
    (dict(sample_volume=2e-7), ["--sample-volume", "2e-7"]),
])
def test_sample_volume_options_are_the_clis(evaluator, table, py_kw, cli_args):
    p = PACKINGS / "yade-uniform-0.3-0.4mm-3000.spheres"
    py = capbridge.retention_curve(p, suction=[3e3, 3e4], table=table, **py_kw)
    cli = cli_curve(evaluator, p, "--suction", "3000,30000", *cli_args)
    assert_same_curve(py, cli)
    assert py["sample_volume_source"] != "periodic cell"
    with pytest.raises(ValueError, match="at most one"):
        capbridge.retention_curve(p, table=table, porosity=0.4, grains_box=True)
