#!/usr/bin/env python3
"""Compares Yade's capillary law (JSON of check_capillary.py, one per sampling of the capillary
files) with `evaluator curve --direct --json` (the exact solver for every pair) on the same
packing, per suction, and per contact on a seeded sample with `tablegen solve`.

  compare_capillary.py --evaluator E.json --yade NAME=Y.json [--yade NAME=Y.json...] \
      --tablegen BIN --theta T --surface-tension S --sample 200 --csv OUT.csv --measured-dir DIR

Prints a Markdown table; writes the CSV (atomically) and, per sampling, a two-column file
(suction in Pa, Yade's Sr) for `evaluator curve --measured` to overlay on the chart.
Exit 1 when an input is malformed, naming it."""
import argparse
import json
import os
import random
import statistics
import subprocess
import sys


def die(msg):
    sys.stderr.write("compare_capillary.py: %s\n" % msg)
    sys.exit(1)


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        die("%s: %s" % (path, e))


def write_atomic(path, text):
    tmp = path + ".tmp%d" % os.getpid()
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def rel(a, b):
    return (a - b) / b if b != 0 else float("nan")


ap = argparse.ArgumentParser()
ap.add_argument("--evaluator", required=True)
ap.add_argument("--yade", action="append", required=True)
ap.add_argument("--tablegen", required=True)
ap.add_argument("--theta", type=float, default=0.0)
ap.add_argument("--surface-tension", type=float, default=0.0728)
ap.add_argument("--sample", type=int, default=200)
ap.add_argument("--csv", required=True)
ap.add_argument("--measured-dir", required=True)
a = ap.parse_args()

ev = load(a.evaluator)
try:
    epts = {round(p["suction_pa"], 6): p for p in ev["points"]}
    vvoid = ev["porosity"] * ev["sample_volume_m3"]
except (KeyError, TypeError) as e:
    die("%s: missing field %s" % (a.evaluator, e))

rows = []
md = []
md.append("| sampling | suction (kPa) | bridges Yade / exact | water volume: Yade vs exact | mean capillary stress: Yade vs exact | sampled contacts: V* error median / max | F* error median / max | sampled Yade bridges beyond the exact rupture |")
md.append("|---|---|---|---|---|---|---|---|")
for spec in a.yade:
    if "=" not in spec:
        die("--yade %r: expected NAME=FILE" % spec)
    name, path = spec.split("=", 1)
    y = load(path)
    meas = ["# suction_pa  Sr (Yade's Law2_ScGeom_CapillaryPhys_Capillarity, %s capillary files)" % name]
    for p in y["points"]:
        s = p["suction_pa"]
        e = epts.get(round(s, 6))
        if e is None:
            die("%s: suction %g Pa is not in %s" % (path, s, a.evaluator))
        rng = random.Random(2023)
        sample = rng.sample(p["contacts"], min(a.sample, len(p["contacts"])))
        ev_err, fv_err, beyond = [], [], 0
        for r1, r2, gap, vol, force in sample:
            h = s * r2 / a.surface_tension
            out = subprocess.run(
                [a.tablegen, "solve", "--r", repr(r1 / r2), "--theta", repr(a.theta), "--h",
                 repr(h), "--gap", repr(gap / r2), "--json"], capture_output=True, text=True)
            if out.returncode != 0:
                die("tablegen solve failed (exit %d): %s" % (out.returncode, out.stderr.strip()))
            j = json.loads(out.stdout)
            if j["status"] == "no_bridge":
                beyond += 1
                continue
            v_exact = j["volume"] * r2 ** 3
            f_exact = j["force"] * 2 * 3.141592653589793 * a.surface_tension * r2
            ev_err.append(abs(rel(vol, v_exact)))
            fv_err.append(abs(rel(force, f_exact)))
        row = {
            "sampling": name, "suction_pa": s,
            "bridges_yade": p["bridges"], "bridges_exact": e["bridges"],
            "water_volume_yade": p["water_volume"], "water_volume_exact": e["water_volume_m3"],
            "water_volume_rel_diff": rel(p["water_volume"], e["water_volume_m3"]),
            "stress_mean_yade": p["stress_mean"], "stress_mean_exact": e["capillary_stress_mean_pa"],
            "stress_mean_rel_diff": rel(p["stress_mean"], e["capillary_stress_mean_pa"]),
            "sr_yade": p["water_volume"] / vvoid, "sr_exact": e["saturation"],
            "fused_yade": p.get("fused", 0), "fused_own_angles": p.get("fused_own_angles", 0), "merged_fraction_exact": e["merged_fraction"],
            "sample": len(sample), "sample_beyond_rupture": beyond,
            "v_err_median": statistics.median(ev_err) if ev_err else float("nan"),
            "v_err_max": max(ev_err) if ev_err else float("nan"),
            "f_err_median": statistics.median(fv_err) if fv_err else float("nan"),
            "f_err_max": max(fv_err) if fv_err else float("nan"),
        }
        rows.append(row)
        meas.append("%.17g %.17g" % (s, row["sr_yade"]))
        md.append("| %s | %g | %d / %d | %+.2e | %+.2e | %.1e / %.1e | %.1e / %.1e | %d of %d |" % (
            name, s / 1000, p["bridges"], e["bridges"], row["water_volume_rel_diff"],
            row["stress_mean_rel_diff"], row["v_err_median"], row["v_err_max"],
            row["f_err_median"], row["f_err_max"], beyond, len(sample)))
    write_atomic(os.path.join(a.measured_dir, "yade-sr-%s.dat" % name), "\n".join(meas) + "\n")

keys = list(rows[0].keys())
csv = ",".join(keys) + "\n" + "".join(
    ",".join(("%.10g" % r[k]) if isinstance(r[k], float) else str(r[k]) for k in keys) + "\n"
    for r in rows)
write_atomic(a.csv, csv)
print("\n".join(md))
