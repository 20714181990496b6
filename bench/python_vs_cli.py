"""The Python package against the command line, as whole processes, in one run (issue 10, point 7).

1. `sonodem pairs` on the Table 1 rows against a python3 process that reads the same CSV with
   pandas, calls sonodem.pairs and writes the result (target: within 1.2 times); the same on the
   rows repeated 20 times, where the simulation weighs more against the start-up of python3 with
   numpy and pandas. The time of the sonodem.pairs call itself is printed too.
2. A volume run (fly ash, 145 dB, 333 particles, 10 ms = 3500 steps, one OpenMP thread) through
   `sonodem run` against sonodem.Volume(...).run(): the loop time per step (the CLI's
   "Loop time" line, time.perf_counter around run() in Python), the CPU time (the whole CLI
   process against time.process_time around run(): less sensitive to a loaded machine) and the
   whole processes (target: within 2 %).
Runs alternate between the two paths; medians of --repeat runs are reported.

    /usr/bin/python3 bench/python_vs_cli.py [--build build] [--repeat 5]
"""
import argparse
import os
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PAIRS = ROOT / "examples/gonzalez2003/pairs.toml"
TABLE1 = ROOT / "examples/gonzalez2003/table1.csv"
FLYASH = ROOT / "examples/flyash/145dB_333_a720.toml"
VOLUME_SETS = ["run.t_end=0.01", "output.vtk_interval=0"]

PY_PAIRS = """
import sys, time, pandas as pd, sonodem
t = time.perf_counter()
out = sonodem.pairs(sonodem.Case.load(sys.argv[1]), pd.read_csv(sys.argv[2]))
print("call", time.perf_counter() - t)
out.to_csv(sys.argv[3], index=False)
"""
PY_VOLUME = """
import sys, time, sonodem
sim = sonodem.Volume(sonodem.Case.load(sys.argv[1], sys.argv[3:]), sys.argv[2])
t, c = time.perf_counter(), time.process_time()
sim.run(progress=False)
print("loop", time.perf_counter() - t, sim.steps, "cpu", time.process_time() - c)
"""


def timed(cmd, env):
    """(wall time, CPU time = user + system, output) of one process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    res = subprocess.run(cmd, capture_output=True, text=True, env=env, check=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, res.stdout + res.stderr


def median(xs):
    return statistics.median(xs)


def bench_pairs(cli, env, table, repeat, work):
    cli_t, py_t, call_t = [], [], []
    for _ in range(repeat):
        t, _, _ = timed([cli, "pairs", "--config", PAIRS, "--table", table, "--output", work / "cli.csv"], env)
        cli_t.append(t)
        t, _, out = timed([sys.executable, "-c", PY_PAIRS, PAIRS, table, work / "py.csv"], env)
        py_t.append(t)
        call_t.append(float(re.search(r"call (\S+)", out).group(1)))
    import pandas as pd  # only here: the timed python3 processes import it themselves
    a = pd.read_csv(work / "cli.csv", float_precision="round_trip")
    b = pd.read_csv(work / "py.csv", float_precision="round_trip")
    same = a.equals(b)
    return median(cli_t), median(py_t), median(call_t), same


def bench_volume(cli, env, repeat, work):
    sets = [a for kv in VOLUME_SETS for a in ("--set", kv)]
    cli_loop, py_loop, cli_proc, py_proc, cli_cpu, py_cpu = [], [], [], [], [], []
    for _ in range(repeat):
        t, cpu, out = timed([cli, "run", FLYASH, "-o", work / "cli_volume", *sets], env)
        m = re.search(r"Loop time (\S+) s for (\d+) steps", out)
        cli_loop.append(float(m.group(1)) / int(m.group(2)))
        cli_proc.append(t)
        cli_cpu.append(cpu)
        t, _, out = timed([sys.executable, "-c", PY_VOLUME, FLYASH, work / "py_volume", *VOLUME_SETS], env)
        m = re.search(r"loop (\S+) (\d+)", out)
        py_loop.append(float(m.group(1)) / int(m.group(2)))
        py_proc.append(t)
        py_cpu.append(float(re.search(r"cpu (\S+)", out).group(1)))
    same = all((work / "cli_volume" / f).read_bytes() == (work / "py_volume" / f).read_bytes()
               for f in ("timeseries.csv", "checkpoint.bin"))
    return median(cli_loop), median(py_loop), median(cli_proc), median(py_proc), median(cli_cpu), median(py_cpu), same


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    build = Path(args.build).resolve()
    cli = str(build / "sonodem")
    env = dict(os.environ, PYTHONPATH=str(build / "python"))
    work = Path(tempfile.mkdtemp(prefix="sonodem-bench-"))
    print(f"sonodem {cli} against {sys.executable} with PYTHONPATH={env['PYTHONPATH']}; "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f}, medians of {args.repeat}")

    big = work / "table1_x20.csv"
    lines = TABLE1.read_text().splitlines()
    big.write_text("\n".join([lines[0]] + lines[1:] * 20) + "\n")
    for name, table in (("Table 1 (20 rows)", TABLE1), ("Table 1 x 20 (400 rows)", big)):
        c, p, call, same = bench_pairs(cli, env, table, args.repeat, work)
        print(f"pairs, {name}: CLI {c:.3f} s, python3 process {p:.3f} s ({p / c:.2f}x; sonodem.pairs call "
              f"{call:.3f} s, {call / c:.2f}x the CLI process); output identical: {same}")

    venv = dict(env, OMP_NUM_THREADS="1")
    cl, pl, cp, pp, cc, pc, same = bench_volume(cli, venv, args.repeat, work)
    print(f"volume step (333 particles, 3500 steps, 1 thread): CLI {cl * 1e6:.1f} us, Python {pl * 1e6:.1f} us "
          f"({100 * (pl / cl - 1):+.1f} %); whole processes CLI {cp:.2f} s, python3 {pp:.2f} s "
          f"({100 * (pp / cp - 1):+.1f} %); CPU time of the CLI process {cc:.2f} s, of the Python run() call {pc:.2f} s "
          f"({100 * (pc / cc - 1):+.1f} %); "
          f"timeseries.csv and checkpoint.bin identical: {same}")


if __name__ == "__main__":
    main()
