#!/usr/bin/python3
"""Plots of a volume run directory (`sonodem plot DIR`): N/N0 against time, the size distribution
at several times, and, when VTK snapshots exist (output.vtk_interval > 0, N <= 3000), the
orientation of the pairs within r_c relative to the acoustic axis. Usage: plot_volume.py DIR"""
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


def orientation(d, info, out):
    """Fraction of the pairs within r_c that are side by side (|cos theta| < 0.1) or aligned with
    the acoustic axis (|cos theta| > 0.9), per VTK snapshot; isotropic pairs give 0.1 each."""
    import xml.etree.ElementTree as ET
    pvd = d / "particles.pvd"
    derived = info.get("derived", {})
    if not pvd.exists() or "box_edge_m" not in derived:
        return False
    edge, rc = derived["box_edge_m"], derived["wake_cutoff_m"]
    times, side, aligned = [], [], []
    for e in ET.parse(pvd).getroot().find("Collection").findall("DataSet"):
        text = (d / e.get("file")).read_text()
        points = text.split("<Points>", 1)[1]
        block = points.split(">", 1)[1].split("</DataArray>", 1)[0]  # after the DataArray tag
        x = np.array(block.split(), dtype=float).reshape(-1, 3)
        if len(x) > 3000:
            return False  # O(N^2) per snapshot: only for small volumes
        base = x[:, None, :] - x[None, :, :]
        base -= edge * np.round(base / edge)
        reach = int(np.ceil(rc / edge))
        total = s_count = a_count = 0
        for a in range(-reach, reach + 1):
            for b in range(-reach, reach + 1):
                for c in range(-reach, reach + 1):
                    dd = base + edge * np.array([a, b, c])
                    r = np.linalg.norm(dd, axis=2)
                    m = (r <= rc) & (r > 0)
                    cos = np.abs(dd[..., 0]) / np.where(r > 0, r, 1.0)
                    total += m.sum()
                    s_count += (m & (cos < 0.1)).sum()
                    a_count += (m & (cos > 0.9)).sum()
        times.append(float(e.get("timestep")))
        side.append(s_count / max(total, 1))
        aligned.append(a_count / max(total, 1))
    fig, ax = plt.subplots(figsize=(6.5, 4.2))
    ax.plot(times, side, "o-", label="side by side, |cos θ| < 0.1")
    ax.plot(times, aligned, "s-", label="along the axis, |cos θ| > 0.9")
    ax.axhline(0.1, color="grey", lw=0.8, ls=":", label="isotropic")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("fraction of pairs within r_c")
    ax.set_ylim(0, 1)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Pair orientation relative to the acoustic axis", fontsize=9)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    return True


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
    if orientation(d, info, d / "orientation.png"):
        print(f"orientation: {d / 'orientation.png'}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
