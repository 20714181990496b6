#!/usr/bin/python3
"""Checks a volume run's CSV outputs against their specification (issue: 3D volumes): the time
series has exactly the specified columns, its first row is at t = 0 and its last at run.t_end,
rows are evenly spaced by output.interval; each size-distribution snapshot counts every particle.
Usage: check_outputs.py RUN_DIR"""
import csv
import json
import sys
from pathlib import Path

d = Path(sys.argv[1])
cfg = json.loads((d / "run.json").read_text())["config"]
rows = list(csv.DictReader(open(d / "timeseries.csv")))
assert list(rows[0].keys()) == ["t", "n", "n_over_n0", "total_volume", "mean_radius", "max_radius", "merges"], rows[0].keys()
t = [float(r["t"]) for r in rows]
assert t[0] == 0.0 and abs(t[-1] - cfg["run.t_end"]) < 1e-12, (t[0], t[-1])
steps = [b - a for a, b in zip(t, t[1:])]
assert all(abs(s - cfg["output.interval"]) < 1e-9 for s in steps[:-1]), steps
n0 = int(rows[0]["n"])
assert all(abs(float(r["n_over_n0"]) - int(r["n"]) / n0) < 1e-8 for r in rows)
v0 = float(rows[0]["total_volume"])
assert all(abs(float(r["total_volume"]) - v0) < 1e-12 * v0 for r in rows), "total volume must be conserved"
n_at = {round(float(r["t"]), 9): int(r["n"]) for r in rows}
dist = list(csv.DictReader(open(d / "size_distribution.csv")))
assert list(dist[0].keys()) == ["t", "bin", "r_lo_m", "r_hi_m", "count"]
totals = {}
for r in dist:
    totals[round(float(r["t"]), 9)] = totals.get(round(float(r["t"]), 9), 0) + int(r["count"])
assert 0.0 in totals and round(cfg["run.t_end"], 9) in totals, totals.keys()
for tk, c in totals.items():
    assert c == n_at[tk], f"t = {tk}: the distribution counts {c} particles, the time series {n_at[tk]}"
print(f"outputs ok: {len(rows)} time-series rows, {len(totals)} size distributions")
