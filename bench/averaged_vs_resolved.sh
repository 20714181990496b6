#!/usr/bin/env bash
# The averaged and the resolved scheme side by side in one run: the 145 dB, 333-particle fly-ash
# volume to T_END (default 0.2 s), wall time, pair evaluations and N/N0 of each; the averaged
# scheme once per value in CORRECTIONS (integrator.corrections, default "3": the default only; "hK":
# the history predictor with K corrections, docs/averaged.md 2; "hKsT": the same with per-particle
# effect spans of at most 16 periods and span_tolerance T, docs/averaged.md 3; a suffix "qQ", as in
# "h1s0.3q8", sets Q = integrator.phase_points, and "qQfF" also integrator.close_pair_sweep = F,
# as in "h2s0.3q8f0.4").
# Usage: bench/averaged_vs_resolved.sh [SONODEM] [T_END] [CONVENTION] [CORRECTIONS...]
set -euo pipefail
prog=${1:-build/sonodem}
t_end=${2:-0.2}
conv=${3:-paper}
shift $(( $# < 3 ? $# : 3 ))
corrections=("${@:-3}")
case_file=$(dirname "$0")/../examples/flyash/145dB_333_a720.toml
out=$(mktemp -d)
printf '%-12s %10s %14s %14s %8s\n' scheme wall_s pair_evals evals_per_sim_s N/N0
run() {  # label, then the --set arguments
  local label=$1
  shift
  local start end evals n
  start=$(date +%s.%N)
  "$prog" run "$case_file" -o "$out/$label" --set run.t_end="$t_end" --set wake.tangential="$conv" "$@" \
    2> "$out/$label.err" > "$out/$label.out"
  end=$(date +%s.%N)
  evals=$(grep -o 'wake pair evaluations: [0-9.e+]*' "$out/$label.err" | awk '{print $4}')
  n=$(grep -o 'N/N0 = [0-9.]*' "$out/$label.out" | awk '{print $3}')
  awk -v s="$label" -v a="$start" -v b="$end" -v e="$evals" -v t="$t_end" -v n="$n" \
    'BEGIN { printf "%-12s %10.2f %14.4g %14.4g %8s\n", s, b - a, e, e / t, n }'
}
run exponential --set integrator.scheme=exponential
for k in "${corrections[@]}"; do
  q=()
  if [[ $k =~ ^(.*)q([0-9]+)f([0-9.]+)$ ]]; then
    q=(--set integrator.phase_points="${BASH_REMATCH[2]}" --set integrator.close_pair_sweep="${BASH_REMATCH[3]}")
    k_base=${BASH_REMATCH[1]}
  elif [[ $k =~ ^(.*)q([0-9]+)$ ]]; then
    q=(--set integrator.phase_points="${BASH_REMATCH[2]}")
    k_base=${BASH_REMATCH[1]}
  else
    k_base=$k
  fi
  if [[ $k_base =~ ^h([0-9]+)s(.+)$ ]]; then
    run "averaged-$k" --set integrator.scheme=averaged --set integrator.predictor=history \
      --set integrator.corrections="${BASH_REMATCH[1]}" --set integrator.span_max_periods=16 \
      --set integrator.span_tolerance="${BASH_REMATCH[2]}" "${q[@]}"
  elif [[ $k_base == h* ]]; then
    run "averaged-$k" --set integrator.scheme=averaged --set integrator.predictor=history \
      --set integrator.corrections="${k_base#h}" "${q[@]}"
  else
    run "averaged-c$k" --set integrator.scheme=averaged --set integrator.corrections="$k_base" "${q[@]}"
  fi
done
rm -rf "$out"
