"""Orthokinetic agglomeration: time to collision against the size ratio R2/R1.

A 4 um sphere with a smaller one 150 um upstream on the acoustic axis (1 kHz, 140 dB; the case
examples/orthokinetic_pair.toml). The radius is not a `sonodem pairs` column, so each ratio is its
own Case, and run_pair (which releases the GIL) runs them in a thread pool. Writes
size_ratio_sweep.png and size_ratio_sweep.csv (default out/python).

    /usr/bin/python3 examples/python/size_ratio_sweep.py [OUT_DIR]
"""
import os
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

import sonodem

HERE = Path(__file__).resolve().parent
RATIOS = np.linspace(0.1, 0.9, 17)


def run(base, ratio):
    case = base.copy()
    case.set("pair.radius_2", ratio * base["pair.radius_1"])
    result = sonodem.run_pair(case)
    return {"ratio": ratio, "r2_um": case["pair.radius_2"] * 1e6,
            "t_agg_ms": np.nan if result.t_agg_s is None else result.t_agg_s * 1e3,
            "min_separation_um": result.trajectory.separation_m.min() * 1e6}


def main(out_dir):
    out_dir.mkdir(parents=True, exist_ok=True)
    base = sonodem.Case.load(str(HERE.parent / "orthokinetic_pair.toml"))
    with ThreadPoolExecutor(max_workers=os.cpu_count()) as pool:
        results = pd.DataFrame(pool.map(lambda r: run(base, r), RATIOS))
    results.to_csv(out_dir / "size_ratio_sweep.csv", index=False)

    fig, ax = plt.subplots(figsize=(6, 4))
    met = results.dropna(subset=["t_agg_ms"])
    ax.plot(met.ratio, met.t_agg_ms, "o-")
    ax.set(yscale="log", xlabel="size ratio R2 / R1", ylabel="collision time [ms]",
           title=f"orthokinetic pair, R1 = 4 um, 1 kHz, 140 dB (sonodem {sonodem.__version__})")
    ax.title.set_fontsize(9)
    fig.tight_layout()
    fig.savefig(out_dir / "size_ratio_sweep.png", dpi=120)
    print(f"{len(met)} of {len(results)} ratios collided within run.t_end = {base.t_end:g} s")
    print(f"plot: {out_dir / 'size_ratio_sweep.png'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("out/python"))
