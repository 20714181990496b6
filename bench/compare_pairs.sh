#!/usr/bin/env bash
# `sonodem pairs` as a whole process (start-up included) against the minimal single-threaded
# two-particle loop over the same rows. Requirement: ratio <= 1.5. Usage: bench/compare_pairs.sh [runs]
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-20}
table=examples/gonzalez2003/table1.csv
best() {  # best wall time of $runs runs of the command, in seconds
  local best=1e9
  for _ in $(seq "$runs"); do
    local t0 t1; t0=$(date +%s.%N); "$@" > /dev/null; t1=$(date +%s.%N)
    best=$(echo "$t1 - $t0" | bc -l | awk -v b="$best" '{print ($1 < b) ? $1 : b}')
  done
  echo "$best"
}
minimal=$(best ./build/bench/minimal_pair_loop "$table")
pairs=$(best ./build/sonodem pairs --config examples/gonzalez2003/pairs.toml --table "$table" --output /tmp/sonodem_pairs_bench.csv)
pairs1=$(OMP_NUM_THREADS=1 best ./build/sonodem pairs --config examples/gonzalez2003/pairs.toml --table "$table" --output /tmp/sonodem_pairs_bench.csv)
printf 'minimal loop (1 thread)        %.4f s\n' "$minimal"
printf 'sonodem pairs (all threads)    %.4f s   ratio %.2f\n' "$pairs" "$(echo "$pairs / $minimal" | bc -l)"
printf 'sonodem pairs (OMP_NUM_THREADS=1) %.4f s   ratio %.2f\n' "$pairs1" "$(echo "$pairs1 / $minimal" | bc -l)"
