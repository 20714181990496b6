"""A 3D volume of fly ash with a live plot of N/N0 while it runs.

The paper's 145 dB, 1.4 kHz case (examples/flyash/145dB_333_a720.toml) made denser and shorter so
that it agglomerates visibly within seconds: 150 particles at N0 = 1e13 /m^3, wake cutoff
a = 200, 10 ms of simulated time. The callback runs every 0.25 ms of simulated time and redraws
the curve: in a window with --live (an interactive matplotlib backend), in Jupyter when the
figure is displayed (see docs/python.md), and into n_over_n0_live.png at the end otherwise. The
run directory (OUT_DIR/volume_live) resumes with `sonodem resume` like any other.

    /usr/bin/python3 examples/python/volume_live.py [OUT_DIR] [--live]
"""
import sys
from pathlib import Path

import matplotlib

import sonodem

HERE = Path(__file__).resolve().parent
SETTINGS = ["volume.count=150", "volume.concentration=1e13", "wake.cutoff_factor=200", "run.t_end=0.01",
            "output.interval=0.0005", "output.vtk_interval=0"]


def main(out_dir, live):
    if not live:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    out_dir.mkdir(parents=True, exist_ok=True)
    case = sonodem.Case.load(str(HERE.parent / "flyash/145dB_333_a720.toml"), SETTINGS)
    sim = sonodem.Volume(case, out_dir / "volume_live")

    fig, ax = plt.subplots(figsize=(6, 4))
    (line,) = ax.plot([0.0], [1.0], "-")
    ax.set(xlim=(0, case.t_end * 1e3), ylim=(0, 1.05), xlabel="t [ms]", ylabel="N / N0",
           title=f"fly ash, 145 dB, 1.4 kHz, N0 = {sim.n0} (sonodem {sonodem.__version__})")
    ax.title.set_fontsize(9)
    times, ratios = [0.0], [1.0]

    def redraw(s):
        times.append(s.time * 1e3)
        ratios.append(s.count / s.n0)
        line.set_data(times, ratios)
        if live:
            plt.pause(0.001)

    sim.run(callback=redraw, every=0.00025)
    fig.tight_layout()
    fig.savefig(out_dir / "n_over_n0_live.png", dpi=120)
    series = sim.timeseries
    print(f"t = {sim.time:g} s: N/N0 = {sim.count / sim.n0:.3f} ({sim.merges} merges); "
          f"timeseries.csv has {len(series)} rows, last N/N0 = {series.n_over_n0.iloc[-1]:.3f}")
    print(f"plot: {out_dir / 'n_over_n0_live.png'}")


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--live"]
    main(Path(args[0]) if args else Path("out/python"), "--live" in sys.argv[1:])
