"""Agglomeration time of two 8 um glass spheres against frequency, at several sound levels.

The base case is the Table 1 experiment (examples/gonzalez2003/pairs.toml); each level and
frequency is one row of a sonodem.pairs table, run in parallel. Writes frequency_sweep.png and
frequency_sweep.csv into the output directory (default out/python).

    /usr/bin/python3 examples/python/frequency_sweep.py [OUT_DIR]
"""
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import sonodem

HERE = Path(__file__).resolve().parent
LEVELS_DB = [130.0, 136.0, 142.0]
FREQUENCIES_HZ = np.geomspace(300.0, 5000.0, 13)


def main(out_dir):
    out_dir.mkdir(parents=True, exist_ok=True)
    base = sonodem.Case.load(str(HERE.parent / "gonzalez2003/pairs.toml"))
    frames = []
    for level in LEVELS_DB:
        case = base.copy()
        case.update({"acoustic.u0": None, "acoustic.spl": level})  # the level instead of U0
        table = pd.DataFrame({"f_hz": FREQUENCIES_HZ, "r_um": 150.0, "theta_deg": 20.0})
        result = sonodem.pairs(case, table)
        result["spl_db"] = level
        frames.append(result)
    results = pd.concat(frames, ignore_index=True)
    results.to_csv(out_dir / "frequency_sweep.csv", index=False)

    fig, ax = plt.subplots(figsize=(6, 4))
    for level, rows in results.groupby("spl_db"):
        met = rows[rows.agglomerated]
        ax.plot(met.f_hz, met.t_agg_ms, "o-", label=f"{level:g} dB")
    ax.set(xscale="log", yscale="log", xlabel="frequency f [Hz]", ylabel="agglomeration time [ms]",
           title=f"two 8 um glass spheres, r0 = 150 um, theta0 = 20 deg (sonodem {sonodem.__version__})")
    ax.title.set_fontsize(9)
    ax.legend(title="sound level")
    fig.tight_layout()
    fig.savefig(out_dir / "frequency_sweep.png", dpi=120)
    met = results.agglomerated.sum()
    print(f"{met} of {len(results)} pairs agglomerated within run.t_end = {base.t_end:g} s")
    print(f"plot: {out_dir / 'frequency_sweep.png'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out/python"))
