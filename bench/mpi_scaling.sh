#!/usr/bin/env bash
# Strong and weak scaling of the MPI build on 1 and 2 ranks (issue 11, docs/mpi.md): 142 dB,
# a = 432 (examples/flyash/142dB_2664_a432.toml), oseen convention (few merges, N nearly
# constant), one OpenMP thread per rank, the same number of steps for every run.
#   weak:   N = NPER on 1 rank against N = 2 NPER on 2 ranks (same concentration: box volume doubles)
#   strong: N = 2 NPER on 1 rank against 2 ranks (the second weak run)
# Reports loop wall time per step, the forces and neighbour phases, the loop's CPU time (busiest
# rank and all ranks: on a shared machine wall time mostly measures the other users), the MPI bytes sent per step (all ranks) and
# each rank's peak memory (max RSS). Writes docs/bench/mpi_scaling-<host>.csv.
# Usage: bench/mpi_scaling.sh [NPER (default 200000)] [STEPS (default 40)] [SCHEME (default exponential)]
#   SCHEME averaged: the period-averaged integrator with the settings docs/configuration.md
#   recommends for volumes (history predictor, 2 corrections); a step is one acoustic period.
#   Writes docs/bench/mpi_scaling-<host>[-averaged].csv.
#   SETS="key=value ..." adds settings to every run (e.g. the spans and the near-pair correction
#   of docs/averaged.md 6); SUFFIX=-name is added to the CSV's name.
#   REPEATS=R (default 1) runs the three configurations R times, in turn (1 rank, 2 ranks, 1 rank
#   with 2N; then again), and the efficiencies and the model use each configuration's median:
#   single runs on a shared host scatter by up to 10 %.
set -euo pipefail
cd "$(dirname "$0")/.."
nper=${1:-200000} steps=${2:-40} scheme=${3:-exponential}
prog=build-mpi/sonodem
[ -x "$prog" ] || { echo "build the MPI program first: make mpi"; exit 1; }
case=examples/flyash/142dB_2664_a432.toml
extra=()
if [ "$scheme" = averaged ]; then
  dt=$(python3 -c "print(1 / 1400.0)")
  extra=(--set integrator.scheme=averaged --set integrator.predictor=history --set integrator.corrections=2)
  suffix=-averaged
else
  dt=$(python3 -c "print(1 / (1400.0 * 250))")
  extra=(--set integrator.scheme="$scheme")
  suffix=
fi
for kv in ${SETS:-}; do extra+=(--set "$kv"); done
t_end=$(python3 -c "print($steps * $dt)")
out=docs/bench/mpi_scaling-$(hostname -s 2>/dev/null || echo host)$suffix${SUFFIX:-}.csv
work=${TMPDIR:-/tmp}/sonodem_mpi_scaling
mkdir -p docs/bench "$work"
echo "kind,ranks,n,steps,loop_s,s_per_step,forces_s,neighbours_s,cpu_max_s,cpu_sum_s,cpu_s_per_step,bytes_per_step,max_rss_mb_per_rank,repeat" > "$out"
run() {  # run KIND RANKS N REPEAT
  local kind=$1 np=$2 n=$3 repeat=$4 log="$work/$1_$2_$3.log"
  OMP_NUM_THREADS=1 mpirun --allow-run-as-root --oversubscribe -np "$np" /usr/bin/time -f "rss_kb %M" \
    "$prog" run "$case" -o "$work/$kind-$np-$n" --set volume.count="$n" --set wake.tangential=oseen \
    --set run.t_end="$t_end" --set output.interval="$t_end" --set output.histogram_interval="$t_end" \
    --set output.vtk_interval=0 "${extra[@]}" > "$log" 2>&1
  local loop forces neigh bytes rss cpu_max cpu_sum
  loop=$(sed -n 's/^Loop time \([0-9.]*\) s.*/\1/p' "$log")
  forces=$(awk '$1 == "forces" {print $2}' "$log")
  neigh=$(awk '$1 == "neighbours" {print $2}' "$log")
  cpu_max=$(sed -n 's/^loop CPU time: \([0-9.]*\) s on the busiest rank, \([0-9.]*\) s.*/\1/p' "$log")
  cpu_sum=$(sed -n 's/^loop CPU time: \([0-9.]*\) s on the busiest rank, \([0-9.]*\) s.*/\2/p' "$log")
  bytes=$(sed -n 's/.*; \([0-9.e+]*\) bytes sent per step.*/\1/p' "$log"); bytes=${bytes:-0}
  rss=$(awk '$1 == "rss_kb" {printf "%s%.0f", sep, $2 / 1024; sep = "/"}' "$log")
  echo "$kind,$np,$n,$steps,$loop,$(python3 -c "print(f'{$loop / $steps:.4g}')"),$forces,$neigh,$cpu_max,$cpu_sum,$(python3 -c "print(f'{$cpu_max / $steps:.4g}')"),$bytes,$rss,$repeat" | tee -a "$out"
}
for repeat in $(seq "${REPEATS:-1}"); do
  run weak 1 "$nper" "$repeat"
  run weak 2 $((2 * nper)) "$repeat"
  run strong 1 $((2 * nper)) "$repeat"
done
python3 - "$out" "$nper" <<'PY'
# Cost model per step on P ranks (docs/mpi.md), fitted to the three runs:
#   implemented (replicated data): T(N, P) = a N + b N / P, where a = replicated per-particle work
#   plus the allgathers (from the 2-rank run), b = the pair work per particle
#   (rows, wake, contacts), from the 1-rank runs;
#   halo exchange (brick decomposition with ghosts, not implemented): T = b N / P + ghost traffic,
#   ghosts = halo fraction f(brick) = ((l + 2h)^3 - l^3) / l^3 of the brick's particles,
#   l = (N / (P N0))^(1/3), h = r_c + skin.
import csv, statistics, sys
groups = {}
for r in csv.DictReader(open(sys.argv[1])):
    groups.setdefault((r["kind"], int(r["ranks"])), []).append(r)
rows = {k: v[0] for k, v in groups.items()}
nper = int(sys.argv[2])
median = lambda k, p, col: statistics.median(float(r[col]) for r in groups[(k, p)])
wall = lambda k, p: median(k, p, "s_per_step")
t = lambda k, p: median(k, p, "cpu_s_per_step")  # busiest rank's CPU time per step (median of the repeats)
if max(len(v) for v in groups.values()) > 1:
    for (k, p), v in sorted(groups.items()):
        print(f"{k}, {p} rank(s): busiest rank's CPU per step " + ", ".join(r["cpu_s_per_step"] for r in v) + " s")
print(f"weak scaling efficiency 1 -> 2 ranks:   wall {wall('weak', 1) / wall('weak', 2):.1%}, "
      f"busiest rank's CPU {t('weak', 1) / t('weak', 2):.1%}")
print(f"strong scaling efficiency 1 -> 2 ranks: wall {wall('strong', 1) / (2 * wall('weak', 2)):.1%}, "
      f"busiest rank's CPU {t('strong', 1) / (2 * t('weak', 2)):.1%}")
n2 = 2 * nper
per1 = t("strong", 1) / n2                 # a + b [s per particle-step], 1 rank
a = max(0.0, 2 * t("weak", 2) / n2 - per1)  # from T(2N, 2) = a 2N + b N
b = per1 - a
bytes_step = float(rows[("weak", 2)]["bytes_per_step"])
print(f"model: a = {a * 1e9:.0f} ns (replicated + allgather), b = {b * 1e9:.0f} ns (pair work) per particle-step")
print(f"measured allgather traffic: {bytes_step / n2:.0f} bytes per particle-step (all ranks)")
N, P = 1e8, 1000
print(f"projection, replicated data, N = 1e8 on P = 1000: {a * N + b * N / P:.3g} s per step "
      f"(pair work alone {b * N / P:.3g} s); every rank also holds all 1e8 particles")
n0, rc, skin = 3.33e11, 432 * 0.8e-6, 3.92e-5
l = (N / P / n0) ** (1 / 3)
f = ((l + 2 * (rc + skin)) ** 3 - l ** 3) / l ** 3
ghost_bytes = f * N / P * 2 * 48  # positions and velocities in, rates of nobody: 2 exchanges per step
print(f"halo exchange, N = 1e8 on P = 1000: brick {l * 1e3:.2f} mm, halo {(rc + skin) * 1e3:.3f} mm, "
      f"ghosts {f:.0%} of the brick's particles, {ghost_bytes / 1e6:.1f} MB per rank per step; "
      f"pair work {b * N / P * (1 + 0):.3g} s per step, ghost traffic {ghost_bytes / 10e9 * 1e3:.2f} ms at 10 GB/s")
PY
echo "wrote $out"
