#!/usr/bin/env bash
# Cost per particle-period of the period-averaged scheme as N grows, every size timed over the
# same window of its run (periods WARMUP+1 .. WARMUP+STEPS after the first build): the first
# periods cost less than later ones, so sizes run for different lengths do not compare. The
# sizes are run in turn, REPEATS times, so that a drift of the shared host shows as spread rather
# than as a trend in N. Setting: the one recommended for quasi-steady volumes (docs/averaged.md 6),
# 142 dB, a = 432, oseen convention. Writes docs/bench/averaged-flatness-<host>-<threads>t.csv with
# volume_scaling's columns plus repeat, periods_per_step and peak_rss_kib.
# Usage: bench/averaged_flatness.sh [threads] [sizes] [WARMUP+STEPS]
#   e.g. bench/averaged_flatness.sh 2 "1000 10000 100000 1000000" 30+10   (10^6: about 4.5 min each)
set -euo pipefail
cd "$(dirname "$0")/.."
threads=${1:-$(nproc)}
sizes=${2:-"1000 10000 100000"}
window=${3:-30+10}
repeats=${REPEATS:-2}
out=docs/bench/averaged-flatness-$(hostname -s 2>/dev/null || echo host)-${threads}t.csv
mkdir -p docs/bench
keys=(wake.tangential=oseen integrator.scheme=averaged integrator.predictor=history integrator.corrections=2
      integrator.phase_points=8 integrator.close_pair_sweep=0.4 integrator.span_max_periods=16
      integrator.span_tolerance=0.3 integrator.corrector_reach=0.3)
echo "repeat,n,threads,steps,wall_s,particle_steps_per_s,ns_per_particle_step,pair_evals_per_s,pairs_per_particle,builds,forces_s,neighbours_s,contacts_s,setup_s,periods_per_step,peak_rss_kib" > "$out"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for r in $(seq 1 "$repeats"); do
  for n in $sizes; do
    row=$(OMP_NUM_THREADS=$threads ./build/bench/volume_scaling examples/flyash/142dB_2664_a432.toml "$n" "$window" \
          "${keys[@]}" 2> "$log")
    rss=$(sed -n 's/.*peak_rss_kib=\([0-9]*\).*/\1/p' "$log")
    periods=$(sed -n 's/.*ticks_per_step=\([0-9.]*\).*/\1/p' "$log")
    echo "$r,$row,$periods,$rss" | tee -a "$out"
  done
done
echo "wrote $out (ns_per_particle_step is per period where periods_per_step is 1)"
