#!/usr/bin/env python3
"""Summary of scripts/streaming_volume_study.sh: N/N0 at chosen times per cutoff a and seed,
the seed mean and spread per a, and a plot of N/N0(t) (mean and range over the seeds per a).
Usage: streaming_study_summary.py OUT_DIR [TITLE_SUFFIX] (for example the integrator settings)"""
import csv
import pathlib
import re
import statistics
import sys

out = pathlib.Path(sys.argv[1])
suffix = f"\n{sys.argv[2]}" if len(sys.argv) > 2 else ""
runs = {}
for d in sorted(out.glob("a*_seed*")):
    m = re.fullmatch(r"a(\d+)_seed(\d+)", d.name)
    ts = d / "timeseries.csv"
    if not m or not ts.exists():
        continue
    rows = list(csv.DictReader(open(ts)))
    runs[(int(m.group(1)), int(m.group(2)))] = [(float(r["t"]), float(r["n_over_n0"])) for r in rows]

def at(series, t):
    best = min(series, key=lambda p: abs(p[0] - t))
    return best[1] if abs(best[0] - t) < 1e-6 else None

times = [0.1, 0.5, 1.0, 2.0, 4.0, 6.0, 8.0, 10.0]
with open(out / "summary.csv", "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["a", "t_s", "seeds", "mean", "sd", "min", "max", "per_seed"])
    for a in sorted({k[0] for k in runs}):
        for t in times:
            vals = [(s, at(runs[(a, s)], t)) for (aa, s) in sorted(runs) if aa == a]
            vals = [(s, v) for s, v in vals if v is not None]
            if not vals:
                continue
            v = [x for _, x in vals]
            w.writerow([a, t, len(v), f"{statistics.mean(v):.4f}", f"{statistics.pstdev(v):.4f}", f"{min(v):.4f}",
                        f"{max(v):.4f}", " ".join(f"{s}:{x:.4f}" for s, x in vals)])
print(open(out / "summary.csv").read())

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed for this Python: summary.csv written, no plot "
          "(run with /usr/bin/python3 after ./scripts/install-deps.sh)", file=sys.stderr)
    sys.exit(0)
# Left: the full scale, against the paper's curve; right: the same curves zoomed to their own
# range, where cutoffs that lose a few per cent apart can be told from each other.
fig, (ax, zoom) = plt.subplots(1, 2, figsize=(12, 4.5))
lowest = 1.0
for a in sorted({k[0] for k in runs}):
    series = [runs[k] for k in sorted(runs) if k[0] == a]
    n = min(len(s) for s in series)
    t = [series[0][i][0] for i in range(n)]
    vals = [[s[i][1] for s in series] for i in range(n)]
    mean = [statistics.mean(v) for v in vals]
    lowest = min([lowest] + [min(v) for v in vals])
    for axis in (ax, zoom):
        line, = axis.plot(t, mean, label=f"a = {a} ({len(series)} seed{'' if len(series) == 1 else 's'})")
        axis.fill_between(t, [min(v) for v in vals], [max(v) for v in vals], color=line.get_color(), alpha=0.2)
# The case's sound level and particle count, from a run's case.toml (the runs share the case).
case_text = next(iter(sorted(out.glob("a*_seed*/case.toml")))).read_text() if runs else ""
spl = re.search(r"^spl\s*=\s*([0-9.]+)", case_text, re.M)
count = re.search(r"^count\s*=\s*([0-9]+)", case_text, re.M)
spl_db = float(spl.group(1)) if spl else 145.0
if spl_db == 145.0:
    ax.plot([6.0], [0.5], "k*", markersize=10, label="paper, 145 dB: about 0.5 after 6 s")
for axis in (ax, zoom):
    axis.set_xlabel("t [s]")
    axis.set_ylabel("N / N0")
ax.set_ylim(0, 1.05)
zoom.set_ylim(lowest - 0.1 * (1.0 - lowest), 1.0 + 0.05 * (1.0 - lowest))
zoom.set_title("the same, zoomed")
ax.set_title(f"{spl_db:g} dB, {count.group(1) if count else '?'} particles, streaming wake: mean and range over seeds" + suffix,
             fontsize=10)
ax.legend()
fig.tight_layout()
fig.savefig(out / "n_over_n0.png", dpi=120)
print("plot:", out / "n_over_n0.png")
