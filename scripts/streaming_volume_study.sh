#!/usr/bin/env bash
# The 3D question of the streaming wake (docs/results.md): N/N0(t) of the 145 dB, 333-particle
# fly-ash volume with wake.model = "streaming", for cutoffs a = 100, 200, 400, 720 and seeds 1-4,
# with the period-averaged integrator (docs/averaged.md), to T_END seconds (default 10).
# Usage: scripts/streaming_volume_study.sh [OUT_DIR] [T_END] [EXTRA --set ...]
#   CASE (default examples/flyash/145dB_333_a720.toml), CUTOFFS (default "100 200 400 720") and
#   SEEDS (default "1 2 3 4") select other runs, e.g. two invocations on two cores with SEEDS="1 2"
#   and SEEDS="3 4" (each writes only its own run directories; the summary covers what is there).
# Each run is one thread; the a = 720 runs dominate (about 15 CPU minutes each to 10 s here).
# Runs already finished (run.json with the end time reached) are kept; interrupted ones resume.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/streaming_study}
t_end=${2:-10}
shift $(( $# > 2 ? 2 : $# ))
mkdir -p "$out"
case_file=${CASE:-examples/flyash/145dB_333_a720.toml}
for a in ${CUTOFFS:-100 200 400 720}; do
  for seed in ${SEEDS:-1 2 3 4}; do
    dir="$out/a${a}_seed${seed}"
    done_run() { grep -q '"status": "complete"' "$dir/run.json" 2>/dev/null; }
    done_run && continue
    if [ -f "$dir/checkpoint.bin" ]; then
      OMP_NUM_THREADS=1 ${SONODEM:-build/sonodem} resume "$dir" -q > /dev/null && continue
    fi
    rm -rf "$dir"
    OMP_NUM_THREADS=1 ${SONODEM:-build/sonodem} run "$case_file" -q -o "$dir" \
      --set wake.model=streaming --set wake.cutoff_factor=$a --set integrator.scheme=averaged \
      --set run.seed=$seed --set run.t_end=$t_end --set output.vtk_interval=0 --set output.interval=0.05 "$@" > /dev/null
  done
done
/usr/bin/python3 scripts/streaming_study_summary.py "$out"
