#!/usr/bin/python3
"""N/N0(t) of several volume runs in one plot. Usage: plot_compare.py OUT.png DIR [DIR ...]
Each curve is labelled from the run's run.json (N, sound level, a, convention)."""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def label(d):
    c = json.loads((d / "run.json").read_text())["config"]
    level = f"{c['acoustic.spl']:g} dB" if c.get("acoustic.spl") else f"{c['acoustic.u0']:g} m/s"
    return f"N = {c['volume.count']}, {level}, a = {c['wake.cutoff_factor']:g}, {c['wake.tangential']}"


def main(out, dirs):
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    for d in map(Path, dirs):
        rows = list(csv.DictReader(open(d / "timeseries.csv")))
        ls = "-" if json.loads((d / "run.json").read_text())["config"]["wake.tangential"] == "paper" else "--"
        ax.plot([float(r["t"]) for r in rows], [float(r["n_over_n0"]) for r in rows], ls, label=label(d))
    ax.axhline(0.5, color="grey", lw=0.8, ls=":")
    ax.annotate("paper: about 0.5 after 6 s at 145 dB", (6, 0.5), (3.5, 0.58), fontsize=8, color="grey",
                arrowprops=dict(arrowstyle="->", color="grey"))
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("N(t) / N(0)")
    ax.set_ylim(0, 1.05)
    ax.set_xlim(0, 10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="center right")
    ax.set_title("Fly ash at 1.4 kHz: the paper's 3D cases in both tangential conventions", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=130)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
