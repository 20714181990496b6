#!/usr/bin/python3
"""Plots of a volume run directory (`sonodem plot DIR`): N/N0 against time, and the size
distribution at several times. Usage: plot_volume.py DIR"""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main(run_dir):
    d = Path(run_dir)
    info = json.loads((d / "run.json").read_text()) if (d / "run.json").exists() else {}
    cfg = info.get("config", {})
    title = (f"N = {cfg.get('volume.count', '?')}, {cfg.get('acoustic.spl') or cfg.get('acoustic.u0')}"
             f"{' dB' if cfg.get('acoustic.spl') else ' m/s'}, f = {cfg.get('acoustic.frequency', '?')} Hz, "
             f"a = {cfg.get('wake.cutoff_factor', '?')}, {cfg.get('wake.tangential', '?')} convention")

    rows = read(d / "timeseries.csv")
    t = np.array([float(r["t"]) for r in rows])
    n = np.array([float(r["n_over_n0"]) for r in rows])
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    ax.plot(t, n, color="tab:red", label="sonodem")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("N(t) / N(0)")
    ax.set_ylim(0, 1.05)
    ax.grid(alpha=0.3)
    ax.set_title(title, fontsize=9)
    ax.legend()
    fig.tight_layout()
    fig.savefig(d / "n_over_n0.png", dpi=130)

    dist = read(d / "size_distribution.csv")
    times = sorted({float(r["t"]) for r in dist})
    pick = times if len(times) <= 6 else [times[int(k)] for k in np.linspace(0, len(times) - 1, 6)]
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    for tk in pick:
        sel = [r for r in dist if float(r["t"]) == tk]
        lo = np.array([float(r["r_lo_m"]) for r in sel])
        hi = np.array([float(r["r_hi_m"]) for r in sel])
        c = np.array([float(r["count"]) for r in sel])
        centre = np.sqrt(lo * hi) * 1e6
        ax.step(centre, c / np.log10(hi / lo), where="mid", label=f"t = {tk:g} s")
    ax.set_xscale("log")
    ax.set_xlabel("radius [µm]")
    ax.set_ylabel("dN / dlog10 R [particles]")
    ax.grid(alpha=0.3, which="both")
    ax.set_title("Size distribution", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(d / "size_distribution.png", dpi=130)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
