"""Capillary forces and saturation of a Yade packing from capbridge's tables, inside Yade.

Run with Yade's own Python (the capbridge wheel installed where that Python finds it, e.g.
``pip install --no-deps --target DIR capbridge-*.whl`` and ``PYTHONPATH=DIR``)::

    yade -n -x python/examples/yade_capillary.py

It loads a shipped periodic packing into O.bodies, lets Yade's collider find the interactions
(with a detection factor from the table's rupture gaps, so that every pair that can hold a
bridge at the suction interacts), reads O.bodies and O.interactions, and at one suction asks
capbridge for every interaction's bridge in one vectorised call (dimensionless: r = R1/R2,
D* = D/R2, H = s R2/sigma; F = F* 2 pi sigma R2, V = V* R2^3), applies the forces with
O.forces.addF, and prints them with the saturation: from the bridges of Yade's interactions,
and from capbridge.retention_curve on the same bodies (all pairs within the rupture distance,
as `evaluator curve`). See python/examples/run-yade-example.

Environment: CAPBRIDGE_TABLE (default tables/default.h5), CAPBRIDGE_PACKING (default
tests/data/packings/yade-uniform-0.3-0.4mm-3000.spheres), CAPBRIDGE_SUCTION_PA (default 5000).
"""

import math
import os
import sys

import numpy as np

import capbridge

try:  # Yade's Python puts its names in the script's globals; as a module, import them.
    O  # noqa: B018
except NameError:  # pragma: no cover
    from yade import *  # noqa: F401,F403



def repository_root():
    """The checkout this example belongs to: from its own path when Python knows it (Yade's
    execfile sets __file__ to /usr/bin/yade), else the working directory or a parent of it."""
    here = globals().get("__file__", "")
    starts = [os.path.dirname(os.path.abspath(here))] if here.endswith(".py") else []
    for d in starts + [os.getcwd()]:
        while True:
            if os.path.exists(os.path.join(d, "tables", "default.h5")):
                return d
            if os.path.dirname(d) == d:
                break
            d = os.path.dirname(d)
    return os.getcwd()


ROOT = repository_root()
TABLE = os.environ.get("CAPBRIDGE_TABLE", os.path.join(ROOT, "tables", "default.h5"))
PACKING = os.environ.get("CAPBRIDGE_PACKING", os.path.join(
    ROOT, "tests", "data", "packings", "yade-uniform-0.3-0.4mm-3000.spheres"))
SUCTION = float(os.environ.get("CAPBRIDGE_SUCTION_PA", "5000"))
SIGMA, THETA = 0.0728, 0.0  # water: N/m, contact angle in degrees


def load_packing(path):
    """A Yade sphere export (##PERIODIC:: Lx Ly Lz, then x y z r per line) into O.bodies."""
    with open(path) as f:
        head = f.readline().split()
        rows = [ln.split() for ln in f if ln.strip() and not ln.startswith("#")]
    assert head[0] == "##PERIODIC::", f"{path}: not a periodic Yade export"
    O.periodic = True
    O.cell.setBox(*(float(x) for x in head[1:4]))
    mat = O.materials.append(FrictMat(young=1e8, poisson=0.3, frictionAngle=0.5, density=2650))
    for x, y, z, rad in ((float(v) for v in row[:4]) for row in rows):
        O.bodies.append(sphere((x, y, z), rad, material=mat))


load_packing(PACKING)
table = capbridge.Table.open(TABLE)
# Yade makes an interaction where the centre distance is below f (R1 + R2). A bridge spans
# D <= D*_rupt R2 < D*_rupt (R1 + R2), and D*_rupt is largest at the smallest H = s R_min/sigma:
# f = 1 + max over r of D*_rupt(r, theta, H_min) finds every pair that can hold a bridge.
rad = np.array([bd.shape.radius for bd in O.bodies])
r_grid = np.linspace(max(rad.min() / rad.max(), table.r_range[0]), 1.0, 64)
reach = table.rupture_gap(r_grid, THETA, SUCTION * rad.min() / SIGMA)
assert reach["exists"].all(), "the packing's radius ratios are outside the table"
factor = 1.0 + 1.01 * reach["rupture_gap"].max()
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=factor)], verletDist=0),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=factor)],
                    [Ip2_FrictMat_FrictMat_FrictPhys()],
                    # neverErase: keep interactions whose grains do not touch (bridges span gaps)
                    [Law2_ScGeom_FrictPhys_CundallStrack(neverErase=True)]),
]
O.dt = 1e-9
O.step()  # collision detection: O.interactions holds the pairs within the detection distance

table = capbridge.Table.open(TABLE)
ids, radii2, rstar, gap, normal = [], [], [], [], []
for i in O.interactions:
    if not i.isReal:
        continue
    R1, R2 = O.bodies[i.id1].shape.radius, O.bodies[i.id2].shape.radius
    big = max(R1, R2)
    ids.append((i.id1, i.id2))
    radii2.append(big)
    rstar.append(min(R1, R2) / big)
    gap.append(max(-i.geom.penetrationDepth, 0.0) / big)  # overlap counts as contact
    normal.append(tuple(i.geom.normal))
radii2 = np.array(radii2)
b = table.bridge_at_suction(np.array(rstar), np.array(gap), THETA, SUCTION * radii2 / SIGMA)
force_n = b["force"] * 2 * math.pi * SIGMA * radii2      # 0 where no bridge (status 1)
volume_m3 = b["volume"] * radii2**3
if (b["status"] == capbridge.OUT_OF_RANGE).any():
    sys.exit(f"{int((b['status'] == 2).sum())} interactions outside the table {TABLE}")
for (a, c), f, n in zip(ids, force_n, normal):  # attractive: pulls body a towards body c
    if f > 0:
        O.forces.addF(a, Vector3(*n) * f)
        O.forces.addF(c, -Vector3(*n) * f)

cell = O.cell.size
spheres = [bd for bd in O.bodies if isinstance(bd.shape, Sphere)]
centres = np.array([tuple(bd.state.pos) for bd in spheres])
rad = np.array([bd.shape.radius for bd in spheres])
curve = capbridge.retention_curve(centres=centres, radii=rad, cell=tuple(cell),
                                  suction=[SUCTION], theta=THETA, surface_tension=SIGMA,
                                  table=table)
void = cell[0] * cell[1] * cell[2] - np.sum(4.0 / 3.0 * math.pi * rad**3)

print(f"capbridge {capbridge.__version__} in Yade {version}, Python {sys.version.split()[0]}, "
      f"numpy {np.__version__}")
print(f"packing {os.path.basename(PACKING)}: {len(O.bodies)} bodies, {len(ids)} real "
      f"interactions (detection factor {factor:.4f}); suction {SUCTION:g} Pa, theta {THETA:g} deg, "
      f"sigma {SIGMA} N/m")
print(f"bridges on Yade's interactions: {int(b['exists'].sum())} "
      f"({int((b['status'] == capbridge.NO_BRIDGE).sum())} interactions beyond rupture)")
order = np.argsort(-force_n)
print("largest capillary forces (N):")
for k in order[:5]:
    print(f"  bodies {ids[k][0]:5d}-{ids[k][1]:5d}  r = {rstar[k]:.3f}  D/R2 = {gap[k]:.2e}  "
          f"F = {force_n[k]:.4e} N  V = {volume_m3[k]:.3e} m3")
print(f"total |F| {force_n.sum():.6e} N, mean per bridge {force_n[b['exists']].mean():.4e} N; "
      f"O.forces on body {ids[order[0]][0]}: {O.forces.f(ids[order[0]][0])}")
sr_yade, sr_curve = volume_m3.sum() / void, curve["saturation"][0]
print(f"saturation from Yade's interactions: Sr = {sr_yade:.8f} ({int(b['exists'].sum())} bridges)")
print(f"saturation from capbridge.retention_curve (all pairs, as evaluator curve): "
      f"Sr = {sr_curve:.8f} ({int(curve['bridges'][0])} bridges); relative difference "
      f"{abs(sr_yade - sr_curve) / sr_curve:.1e}")
