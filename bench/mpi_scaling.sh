#!/usr/bin/env bash
# Strong and weak scaling of the MPI build on 1 and 2 ranks (issue 11, docs/mpi.md): 142 dB,
# a = 432 (examples/flyash/142dB_2664_a432.toml), oseen convention (few merges, N nearly
# constant), one OpenMP thread per rank, the same number of steps for every run.
#   weak:   N = NPER on 1 rank against N = 2 NPER on 2 ranks (same concentration: box volume doubles)
#   strong: N = 2 NPER on 1 rank against 2 ranks (the second weak run)
# Reports loop wall time per step, the forces phase, the MPI bytes sent per step (all ranks) and
# each rank's peak memory (max RSS). Writes docs/bench/mpi_scaling-<host>.csv.
# Usage: bench/mpi_scaling.sh [NPER (default 200000)] [STEPS (default 40)]
set -euo pipefail
cd "$(dirname "$0")/.."
nper=${1:-200000} steps=${2:-40}
prog=build-mpi/sonodem
[ -x "$prog" ] || { echo "build the MPI program first: make mpi"; exit 1; }
case=examples/flyash/142dB_2664_a432.toml
dt=$(python3 -c "print(1 / (1400.0 * 250))")
t_end=$(python3 -c "print($steps * $dt)")
out=docs/bench/mpi_scaling-$(hostname -s 2>/dev/null || echo host).csv
work=${TMPDIR:-/tmp}/sonodem_mpi_scaling
mkdir -p docs/bench "$work"
echo "kind,ranks,n,steps,loop_s,s_per_step,forces_s,neighbours_s,bytes_per_step,max_rss_mb_per_rank" > "$out"
run() {  # run KIND RANKS N
  local kind=$1 np=$2 n=$3 log="$work/$1_$2_$3.log"
  OMP_NUM_THREADS=1 mpirun --allow-run-as-root --oversubscribe -np "$np" /usr/bin/time -f "rss_kb %M" \
    "$prog" run "$case" -o "$work/$kind-$np-$n" --set volume.count="$n" --set wake.tangential=oseen \
    --set run.t_end="$t_end" --set output.interval="$t_end" --set output.histogram_interval="$t_end" \
    --set output.vtk_interval=0 > "$log" 2>&1
  local loop forces neigh bytes rss
  loop=$(sed -n 's/^Loop time \([0-9.]*\) s.*/\1/p' "$log")
  forces=$(awk '$1 == "forces" {print $2}' "$log")
  neigh=$(awk '$1 == "neighbours" {print $2}' "$log")
  bytes=$(sed -n 's/.*; \([0-9.e+]*\) bytes sent per step.*/\1/p' "$log"); bytes=${bytes:-0}
  rss=$(awk '$1 == "rss_kb" {printf "%s%.0f", sep, $2 / 1024; sep = "/"}' "$log")
  echo "$kind,$np,$n,$steps,$loop,$(python3 -c "print(f'{$loop / $steps:.4g}')"),$forces,$neigh,$bytes,$rss" | tee -a "$out"
}
run weak 1 "$nper"
run weak 2 $((2 * nper))
run strong 1 $((2 * nper))
python3 - "$out" <<'PY'
import csv, sys
rows = {(r["kind"], int(r["ranks"])): r for r in csv.DictReader(open(sys.argv[1]))}
t = lambda k, p: float(rows[(k, p)]["s_per_step"])
print(f"weak scaling efficiency 1 -> 2 ranks:   {t('weak', 1) / t('weak', 2):.1%}")
print(f"strong scaling efficiency 1 -> 2 ranks: {t('strong', 1) / (2 * t('weak', 2)):.1%}")
PY
echo "wrote $out"
