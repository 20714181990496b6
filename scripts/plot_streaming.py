#!/usr/bin/python3
"""Streamlines of the mean streaming wake next to the period-averaged quasi-steady wake
(docs/streaming.md), from the x-z grid CSV that `sonodem streaming --plot` writes.
Usage: plot_streaming.py GRID.csv OUT.png RADIUS_UM DELTA_UM"""
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    grid, out, radius, delta = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
    d = np.genfromtxt(grid, delimiter=",", names=True)
    xs, zs = np.unique(d["x_um"]), np.unique(d["z_um"])
    xs, zs = np.linspace(xs[0], xs[-1], len(xs)), np.linspace(zs[0], zs[-1], len(zs))  # undo the rounding
    shape = (len(zs), len(xs))
    x, z = d["x_um"].reshape(shape), d["z_um"].reshape(shape)
    th = np.radians(d["theta_deg"]).reshape(shape)
    fig, axes = plt.subplots(2, 1, figsize=(8, 8), constrained_layout=True)
    for ax, (cr, ct, title) in zip(axes, [("u_r_mm_s", "u_theta_mm_s", "streaming wake u_s (period average)"),
                                          ("u_r_quasi_steady_mm_s", "u_theta_quasi_steady_mm_s",
                                           "quasi-steady wake (5.1), period average")]):
        ur, ut = d[cr].reshape(shape), d[ct].reshape(shape)
        ux = ur * np.cos(th) - ut * np.sin(th)
        uz = ur * np.sin(th) + ut * np.cos(th)
        inside = np.hypot(x, z) < radius
        ux[inside] = np.nan
        uz[inside] = np.nan
        speed = np.hypot(ux, uz)
        ax.streamplot(xs, zs, ux, uz, color=np.log10(speed + 1e-9), cmap="viridis", density=1.4, linewidth=0.8)
        ax.add_patch(plt.Circle((0, 0), radius, color="k"))
        ax.add_patch(plt.Circle((0, 0), 2.27 * delta, fill=False, ls="--", color="gray"))
        ax.set_aspect("equal")
        ax.set_xlabel("x (acoustic axis) [um]")
        ax.set_ylabel("z [um]")
        ax.set_title(f"{title}; colour log10 |u| [mm/s]; dashed r = 2.27 delta")
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
