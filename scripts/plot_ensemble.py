#!/usr/bin/python3
"""Plots an ensemble's N/N0(t): the mean over the seeds of each swept value with a band of one
standard deviation and the min-max range (summary.csv written by `sonodem ensemble`).
Usage: plot_ensemble.py ENSEMBLE_DIR [SWEPT_KEY]; writes ENSEMBLE_DIR/ensemble.png."""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

d = Path(sys.argv[1])
key = sys.argv[2] if len(sys.argv) > 2 else ""
rows = list(csv.DictReader(open(d / "summary.csv")))
values = list(dict.fromkeys(r["value"] for r in rows))
fig, ax = plt.subplots(figsize=(6.4, 4.2))
for v in values:
    sel = [r for r in rows if r["value"] == v]
    t = [float(r["t"]) for r in sel]
    mean = [float(r["mean_n_over_n0"]) for r in sel]
    sd = [float(r["std_n_over_n0"]) for r in sel]
    lo = [float(r["min_n_over_n0"]) for r in sel]
    hi = [float(r["max_n_over_n0"]) for r in sel]
    members = max(int(r["members"]) for r in sel)
    label = f"{key} = {v}, " if v else ""
    (line,) = ax.plot(t, mean, label=f"{label}mean of {members}")
    ax.fill_between(t, [m - s for m, s in zip(mean, sd)], [m + s for m, s in zip(mean, sd)], color=line.get_color(), alpha=0.3)
    ax.fill_between(t, lo, hi, color=line.get_color(), alpha=0.12)
ax.set_xlabel("t [s]")
ax.set_ylabel("N / N0")
ax.set_title("Ensemble: mean, ±1 standard deviation, min-max")
ax.legend()
fig.tight_layout()
fig.savefig(d / "ensemble.png", dpi=120)
