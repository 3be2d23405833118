# Runs Yade's own capillary law (Law2_ScGeom_CapillaryPhys_Capillarity) on a packing at a list
# of suctions, with the M(r=...) files of `tablegen export yade`, and writes what it found as JSON.
#
#   yade -n -x scripts/yade/check_capillary.py -- --packing P.spheres --capdir DIR --suffix S \
#        --suctions 1000,10000 --theta 0 --surface-tension 0.0728 --out yade.json [--fusion]
#
# The grains do not move (no NewtonIntegrator): each suction is a fresh scene, one step, with
# createDistantMeniscii=True, i.e. the drying path of `evaluator curve` (every pair within its
# rupture distance bridged). Run by scripts/yade/check-capillary.sh; needs Yade (Debian: yade).
import argparse
import json
import math
import os
import sys

import yade

ap = argparse.ArgumentParser()
ap.add_argument("--packing", required=True)
ap.add_argument("--capdir", required=True)
ap.add_argument("--suffix", default="")
ap.add_argument("--suctions", required=True)
ap.add_argument("--theta", type=float, default=0.0)
ap.add_argument("--surface-tension", type=float, default=0.0728)
ap.add_argument("--detection", type=float, default=1.6)
ap.add_argument("--fusion", action="store_true")
ap.add_argument("--out", required=True)
a = ap.parse_args(sys.argv[1:])


def fail(msg):
    sys.stderr.write("check_capillary.py: %s\n" % msg)
    sys.exit(2)


with open(a.packing) as f:
    lines = [l for l in f if l.strip()]
head = lines[0].split()
if head[0] != "##PERIODIC::" or len(head) != 4:
    fail("%s:1: expected '##PERIODIC:: sx sy sz'" % a.packing)
cell = [float(x) for x in head[1:]]
grains = []
for k, l in enumerate(lines[1:], start=2):
    t = l.split()
    if len(t) != 4:
        fail("%s:%d: expected 'x y z r'" % (a.packing, k))
    grains.append([float(x) for x in t])
for n in range(10):
    name = os.path.join(a.capdir, "M(r=%s)%s" % (["1", "1.1", "1.25", "1.5", "1.75", "2", "3", "4", "5", "10"][n], a.suffix))
    if not os.path.isfile(name):
        fail("%s: missing (Yade would silently give zero forces)" % name)

here = os.getcwd()
out = {"packing": a.packing, "cell": cell, "grains": len(grains), "theta": a.theta,
       "surface_tension": a.surface_tension, "fusion": a.fusion, "yade": yade.config.version, "points": []}
vcell = cell[0] * cell[1] * cell[2]
for s in [float(x) for x in a.suctions.split(",")]:
    O.reset()
    O.periodic = True
    O.cell.setBox(*cell)
    mat = O.materials.append(FrictMat(young=1e8, poisson=0.3, frictionAngle=0.1, density=2650))
    for x, y, z, r in grains:
        O.bodies.append(sphere((x, y, z), r, material=mat))
    os.chdir(a.capdir)  # Yade opens M(r=...) in its working directory, when the law is made
    law = Law2_ScGeom_CapillaryPhys_Capillarity(
        capillaryPressure=s, surfaceTension=a.surface_tension, createDistantMeniscii=True,
        fusionDetection=a.fusion, binaryFusion=True, suffCapFiles=a.suffix)
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=a.detection)], verletDist=0),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=a.detection)],
                        [Ip2_FrictMat_FrictMat_CapillaryPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack(neverErase=True)]),
        law,
    ]
    O.dt = 1e-9
    O.step()
    os.chdir(here)
    h = O.cell.hSize
    bridges, vol, fsum = 0, 0.0, 0.0
    stress = [[0.0] * 3 for _ in range(3)]
    fused = 0
    contacts = []
    menisci = {}  # body id -> [(unit normal away from the body, filling angle on it, radians)]
    for i in O.interactions:
        if not i.isReal or not i.phys.meniscus:
            continue
        p = i.phys
        b1, b2 = O.bodies[i.id1], O.bodies[i.id2]
        l = b2.state.pos + h * Vector3(i.cellDist[0], i.cellDist[1], i.cellDist[2]) - b1.state.pos
        r1, r2 = b1.shape.radius, b2.shape.radius
        gap = max(0.0, l.norm() - r1 - r2)
        fmag = p.fCap.norm()
        bridges += 1
        vol += p.vMeniscus
        fsum += fmag
        if a.fusion and p.fusionNumber != 0:
            fused += 1
        n = l / l.norm()
        for u in range(3):
            for v in range(3):
                stress[u][v] += fmag * n[u] * l[v] / vcell
        contacts.append([min(r1, r2), max(r1, r2), gap, p.vMeniscus, fmag])
        # Yade stores Delta1 = the larger filling angle (on the smaller sphere) and Delta2 the
        # smaller; its fusion check gives Delta1 to body id1 whichever is smaller. Here each
        # angle goes to its own sphere, for the same overlap test done right.
        small_first = r1 <= r2
        a1 = (p.Delta1 if small_first else p.Delta2) * math.pi / 180
        a2 = (p.Delta2 if small_first else p.Delta1) * math.pi / 180
        menisci.setdefault(i.id1, []).append((n, a1, i))
        menisci.setdefault(i.id2, []).append((-n, a2, i))
    # Two menisci on a grain overlap when their filling angles add up to more than the angle
    # between their axes (Yade's criterion in checkFusion).
    overlapping = set()
    for lst in menisci.values():
        for x in range(len(lst)):
            for y in range(x + 1, len(lst)):
                c = max(-1.0, min(1.0, lst[x][0].dot(lst[y][0])))
                if lst[x][1] + lst[y][1] > math.acos(c):
                    overlapping.add((lst[x][2].id1, lst[x][2].id2))
                    overlapping.add((lst[y][2].id1, lst[y][2].id2))
    out["points"].append({
        "suction_pa": s, "bridges": bridges, "water_volume": vol, "force_sum": fsum,
        "stress_mean": (stress[0][0] + stress[1][1] + stress[2][2]) / 3.0,
        "fused": fused, "fused_own_angles": len(overlapping), "interactions": len(O.interactions), "contacts": contacts})
    sys.stderr.write("yade: suction %g Pa: %d bridges, V = %.6e m^3\n" % (s, bridges, vol))

tmp = a.out + ".tmp"
with open(tmp, "w") as f:
    json.dump(out, f)
os.replace(tmp, a.out)
