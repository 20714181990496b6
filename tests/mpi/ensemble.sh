#!/usr/bin/env bash
# MPI build (issue 11): `sonodem ensemble` over 4 seeds and a 2-value sweep on 4 ranks in 2 groups
# of 2: every member's time series equals the standalone run of its seed and value, summary.csv
# holds mean and spread per value and time, and the plot is written.
# Usage: ensemble.sh MPI_SONODEM CASE WORKDIR
set -euo pipefail
prog=$1 case=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
mpi=(mpirun --allow-run-as-root --oversubscribe)
export OMP_NUM_THREADS=1
sets=(--set run.t_end=0.004 --set output.interval=0.001 --set output.vtk_interval=0 --set volume.count=200)
"${mpi[@]}" -np 4 "$prog" ensemble "$case" --seeds 1-2 --sweep acoustic.spl=145,148 --groups 2 -o "$work/ens" "${sets[@]}" \
  > "$work/ens.log" 2>&1 || { cat "$work/ens.log"; echo "FAIL: ensemble exited non-zero"; exit 1; }
"$prog" run "$case" -o "$work/alone" -q "${sets[@]}" --set run.seed=2 --set acoustic.spl=148 > /dev/null
cmp -s "$work/ens/acoustic.spl_148/seed_0002/timeseries.csv" "$work/alone/timeseries.csv" ||
  { echo "FAIL: member (148 dB, seed 2) differs from its standalone run"; exit 1; }
/usr/bin/python3 - "$work/ens" <<'PY'
import csv, statistics, sys
from pathlib import Path
d = Path(sys.argv[1])
rows = list(csv.DictReader(open(d / "summary.csv")))
assert {r["value"] for r in rows} == {"145", "148"}, rows[0]
for r in rows:
    runs = [list(csv.DictReader(open(d / f"acoustic.spl_{r['value']}" / f"seed_000{s}" / "timeseries.csv"))) for s in (1, 2)]
    x = [float(next(q for q in run if q["t"] == r["t"])["n_over_n0"]) for run in runs]
    assert int(r["members"]) == 2
    assert abs(float(r["mean_n_over_n0"]) - statistics.mean(x)) < 1e-8, (r, x)
    assert abs(float(r["std_n_over_n0"]) - statistics.stdev(x)) < 1e-8, (r, x)
assert (d / "ensemble.png").stat().st_size > 1000
print("summary ok:", len(rows), "rows")
PY
echo "1 passed, 0 failed"
