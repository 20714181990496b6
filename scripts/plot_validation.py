#!/usr/bin/python3
"""Plots of `sonodem validate`: agglomeration time against frequency, the relative deviation
from experiment per row without mutual radiation pressure (the paper's Figure 3a) and with it
(Figure 3b). Usage: plot_validation.py validation.csv OUT_DIR"""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def column(rows, name):
    return np.array([float(r[name]) if r[name] != "" else np.nan for r in rows])


def main(csv_path, out_dir):
    rows = list(csv.DictReader(open(csv_path)))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    f = column(rows, "f_hz")
    series = [
        ("experiment (González et al. 2003)", column(rows, "t_exp_ms"), dict(marker="o", color="k", mfc="none")),
        ("paper DEM (Maknickas et al. 2016)", column(rows, "t_dem_ms"), dict(marker="s", color="tab:blue")),
        ("sonodem, paper convention", column(rows, "t_sonodem_paper_ms"), dict(marker="^", color="tab:red")),
        ("sonodem, oseen convention", column(rows, "t_sonodem_oseen_ms"), dict(marker="v", color="tab:green")),
    ]
    if "t_sonodem_streaming_ms" in rows[0]:
        series.append(("sonodem, streaming wake", column(rows, "t_sonodem_streaming_ms"),
                       dict(marker="P", color="tab:brown")))
    mpre = [
        ("paper DEM + MPRE", column(rows, "t_dem_mpre_ms"), dict(marker="D", color="tab:purple", mfc="none")),
        ("sonodem + MPRE (viscous)", column(rows, "t_sonodem_mpre_ms"), dict(marker="D", color="tab:orange")),
    ]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for label, t, style in series + mpre:
        ok = ~np.isnan(t)
        ax.plot(f[ok], t[ok], ls="none", ms=6, label=f"{label} ({ok.sum()} rows)", **style)
    ax.set_xscale("log")
    ax.set_xticks([700, 1000, 1500, 2000, 3000, 5000], ["700", "1000", "1500", "2000", "3000", "5000"])
    ax.minorticks_off()
    ax.set_xlabel("frequency f [Hz]")
    ax.set_ylabel("agglomeration time [ms]")
    ax.set_title("Two 8 µm glass spheres, U0 = 0.44 m/s (Table 1)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(out / "agglomeration_time.png", dpi=130)

    t_exp = series[0][1]
    deviation_bars(rows, t_exp, series[1:], "Relative deviation from experiment per row, Orth+AWK "
                   "(× = did not agglomerate)", out / "deviation.png")
    deviation_bars(rows, t_exp, mpre, "With mutual radiation pressure, Orth+AWK+MPRE (the paper's Figure 3b)",
                   out / "deviation_mpre.png")


def deviation_bars(rows, t_exp, series, title, path):
    fig, ax = plt.subplots(figsize=(9, 4.5))
    x = np.arange(len(rows))
    width = 0.8 / len(series)
    for k, (label, t, style) in enumerate(series):
        dev = 100 * (t_exp - t) / t_exp
        offset = (k - (len(series) - 1) / 2) * width
        ax.bar(x + offset, np.nan_to_num(dev), width, label=label, color=style["color"])
        for i in np.where(np.isnan(dev))[0]:
            ax.text(x[i] + offset, 0, "×", ha="center", va="bottom", color=style["color"], fontsize=8)
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xticks(x, [f"{int(r['f_hz'])}\n{r['theta_deg']}°" for r in rows], fontsize=7)
    ax.set_xlabel("row: frequency [Hz] and initial angle")
    ax.set_ylabel("(t_exp − t) / t_exp [%]")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
