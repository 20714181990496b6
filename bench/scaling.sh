#!/usr/bin/env bash
# Cost per particle-step as N grows at fixed concentration N0 and cutoff (a = 432, 142 dB,
# oseen convention so that N stays constant). Writes docs/bench/scaling-<host>.csv.
# Usage: bench/scaling.sh [threads]   (default: all cores)
set -euo pipefail
cd "$(dirname "$0")/.."
threads=${1:-$(nproc)}
out=docs/bench/scaling-$(hostname -s 2>/dev/null || echo host)-${threads}t.csv
mkdir -p docs/bench
echo "n,threads,steps,wall_s,particle_steps_per_s,ns_per_particle_step,pair_evals_per_s,pairs_per_particle,builds,forces_s,neighbours_s,contacts_s,setup_s" > "$out"
case=examples/flyash/142dB_2664_a432.toml
# The same 500 steps (two acoustic periods, several list builds) for every N.
for spec in 333:500 2664:500 21312:500 170496:500; do
  n=${spec%%:*} steps=${spec##*:}
  OMP_NUM_THREADS=$threads OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive} ./build/bench/volume_scaling $case "$n" "$steps" wake.tangential=oseen | tee -a "$out"
done
echo "wrote $out"
