#!/usr/bin/env bash
# Per-particle effect spans (integrator.span_max_periods, docs/averaged.md 3) against the
# averaged scheme without them, side by side in one run: for each seed the plain averaged run,
# then one run per tolerance; a table of CPU time, wake pair evaluations and N/N0 at TIMES.
# Usage: bench/effect_spans.sh SONODEM CASE T_END "SEEDS" "TOLERANCES" [--set ...]
#   e.g. bench/effect_spans.sh build/sonodem examples/flyash/142dB_2664_a432.toml 2 1 "3e-5 1e-4"
# Env: OUT (default out/effect_spans), TIMES (default "0.05 0.1 0.2 0.5 1 2 5 10"), SPAN_MAX (16).
# Each run is one thread; the averaged runs use the history predictor with 2 corrections.
set -euo pipefail
bin=$1 case_file=$2 t_end=$3 seeds=$4 tols=$5
shift 5
out=${OUT:-out/effect_spans}
times=${TIMES:-0.05 0.1 0.2 0.5 1 2 5 10}
mkdir -p "$out"
run() {  # run DIR [--set ...]: prints "cpu_s evaluations N/N0 at each time"
  local dir=$1
  shift
  rm -rf "$dir"
  /usr/bin/time -f "%U" -o "$dir.cpu" env OMP_NUM_THREADS=1 "$bin" run "$case_file" -o "$dir" \
    --set integrator.scheme=averaged --set integrator.predictor=history --set integrator.corrections=2 \
    --set run.t_end="$t_end" --set output.vtk_interval=0 --set output.interval=0.05 "$@" > "$dir.log" 2>&1
  local ev
  ev=$(awk '/wake pair evaluations/ {print $4}' "$dir.log")
  printf '%s %s' "$(cat "$dir.cpu")" "$ev"
  for t in $times; do
    awk -F, -v t="$t" 'NR > 1 && $1 + 0 == t + 0 {printf " %.4f", $3}' "$dir/timeseries.csv"
  done
  echo
}
echo "run seed cpu_s evaluations N/N0 at: $times"
for seed in $seeds; do
  echo "plain $seed $(run "$out/plain_s$seed" --set run.seed="$seed" "$@")"
  for tol in $tols; do
    echo "spans_$tol $seed $(run "$out/spans_${tol}_s$seed" --set run.seed="$seed" \
      --set integrator.span_max_periods="${SPAN_MAX:-16}" --set integrator.span_tolerance="$tol" "$@")"
  done
done
