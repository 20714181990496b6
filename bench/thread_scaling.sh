#!/usr/bin/env bash
# OpenMP scaling of one volume, side by side in one run: volume_scaling with 1, 2, ... threads on
# the same case and settings, and the speed-up of each phase against one thread
# (docs/averaged.md 6, "Two threads").
# Usage: bench/thread_scaling.sh [VOLUME_SCALING] [CASE] [N] [STEPS] [THREADS] [key=value ...]
#   e.g. bench/thread_scaling.sh build/bench/volume_scaling examples/flyash/142dB_2664_a432.toml \
#        40000 40 "1 2" wake.tangential=oseen integrator.scheme=averaged integrator.predictor=history \
#        integrator.corrections=1 integrator.span_max_periods=16 integrator.span_tolerance=0.3
# On a shared machine stop the other jobs meanwhile (kill -STOP / -CONT): waiting threads spin.
set -euo pipefail
bin=${1:-build/bench/volume_scaling}
case_file=${2:-examples/flyash/142dB_2664_a432.toml}
n=${3:-40000}
steps=${4:-40}
threads=${5:-1 2}
shift $(( $# < 5 ? $# : 5 ))
printf '%-8s %9s %9s %9s %9s %9s %8s\n' threads wall_s forces_s lists_s contacts_s other_s speedup
base=""
for t in $threads; do
  # volume_scaling's row: N, threads, steps, wall, particle-steps/s, ns per particle-step, pairs/s,
  # pairs per particle-step, list builds, forces, neighbours, contacts, set-up [s]
  row=$(OMP_NUM_THREADS=$t "$bin" "$case_file" "$n" "$steps" "$@" 2> /dev/null | tail -n 1)
  IFS=, read -r _ _ _ wall _ _ _ _ _ forces lists contacts _ <<< "$row"
  [ -z "$base" ] && base=$wall
  awk -v t="$t" -v w="$wall" -v f="$forces" -v l="$lists" -v c="$contacts" -v b="$base" \
    'BEGIN { printf "%-8s %9.2f %9.2f %9.2f %9.2f %9.2f %8.2f\n", t, w, f, l, c, w - f - l - c, b / w }'
done
