#!/usr/bin/env bash
# MPI build (issue 11): a volume run gives byte-identical outputs and checkpoints on 1, 2, 3 and 4
# ranks (and, when a single-machine build is given, the same as that build); a run stopped by a
# signal on one rank resumes on another rank count to the same files; SIGTERM sent to one rank
# process stops all ranks with a checkpoint.
# Usage: rank_independence.sh MPI_SONODEM CASE WORKDIR [SERIAL_SONODEM]
set -euo pipefail
prog=$1 case=$2 work=$3 serial=${4:-}
rm -rf "$work"; mkdir -p "$work"
mpi=(mpirun --allow-run-as-root --oversubscribe)
export OMP_NUM_THREADS=1
# 300 particles at 155 dB: a few merges in 2100 steps; the wake cutoff exceeds L/2 (every
# periodic image counts).
sets=(--set run.t_end=0.006 --set output.interval=0.0005 --set output.vtk_interval=0.0015 --set volume.count=300
      --set acoustic.spl=155 --set run.checkpoint_every=1000)
files=(timeseries.csv size_distribution.csv checkpoint.bin particles.pvd snapshots/particles_00004.vtp)
same() {  # same DIR_A DIR_B LABEL
  for f in "${files[@]}"; do
    cmp -s "$1/$f" "$2/$f" || { echo "FAIL: $3: $f differs"; exit 1; }
  done
}
# A 2-rank run stopped by a signal at step 10 and resumed on 3 ranks gives the files of REF_DIR.
stop_and_resume() {  # REF_DIR DIR LABEL SETS...
  local ref=$1 dir=$2 label=$3 rc
  shift 3
  set +e
  "${mpi[@]}" -np 2 "$prog" run "$case" -o "$dir" -q --interrupt-at-step 10 "$@" > /dev/null 2>&1
  rc=$?
  set -e
  [ "$rc" -eq 130 ] || { echo "FAIL: interrupted 2-rank run ($label) exited $rc, expected 130"; exit 1; }
  "${mpi[@]}" -np 3 "$prog" resume "$dir" -q > /dev/null 2>&1
  same "$ref" "$dir" "$label, stopped on 2 ranks, resumed on 3"
}
passed=0
for np in 1 2 3 4; do
  "${mpi[@]}" -np $np "$prog" run "$case" -o "$work/np$np" -q "${sets[@]}" > "$work/np$np.log" 2>&1
done
merges=$(tail -1 "$work/np1/timeseries.csv" | cut -d, -f7)
[ "$merges" -gt 0 ] || { echo "FAIL: no merges in the test run"; exit 1; }
for np in 2 3 4; do same "$work/np1" "$work/np$np" "$np ranks against 1"; done
echo "1, 2, 3, 4 ranks: identical time series, size distributions, VTK and checkpoints ($merges merges)"
passed=$((passed + 1))
# Bricks given instead of chosen: 4 ranks as 1 x 2 x 2 and as 4 x 1 x 1.
"${mpi[@]}" -np 4 "$prog" run "$case" -o "$work/np4_122" -q --bricks 1x2x2 "${sets[@]}" > /dev/null 2>&1
same "$work/np1" "$work/np4_122" "4 ranks as 1x2x2"
echo "4 ranks as 1 x 2 x 2 bricks: identical"
passed=$((passed + 1))
if [ -n "$serial" ]; then
  OMP_NUM_THREADS=2 "$serial" run "$case" -o "$work/serial" -q "${sets[@]}" > /dev/null
  same "$work/np1" "$work/serial" "single-machine build against MPI"
  echo "single-machine build (2 threads): identical to the MPI runs"
  passed=$((passed + 1))
fi

# Signal on the last rank at step 1000 of 2100; resume on 3 ranks.
set +e
"${mpi[@]}" -np 2 "$prog" run "$case" -o "$work/stop" -q --interrupt-at-step 1000 "${sets[@]}" > /dev/null 2>&1
rc=$?
set -e
[ "$rc" -eq 130 ] || { echo "FAIL: interrupted 2-rank run exited $rc, expected 130"; exit 1; }
grep -q '"status": "interrupted"' "$work/stop/run.json" || { echo "FAIL: run.json not marked interrupted"; exit 1; }
"${mpi[@]}" -np 3 "$prog" resume "$work/stop" -q > /dev/null 2>&1
same "$work/np1" "$work/stop" "stopped on 2 ranks, resumed on 3"
echo "SIGINT on one of 2 ranks: checkpoint, resumed on 3 ranks, identical"
passed=$((passed + 1))

# A checkpoint that cannot be written (its temporary file's name taken by a directory): every
# rank stops with the error, the previous checkpoint stays, and the run resumes once it can.
set +e
"${mpi[@]}" -np 2 "$prog" run "$case" -o "$work/blocked" -q --interrupt-at-step 1000 "${sets[@]}" > /dev/null 2>&1
cp "$work/blocked/checkpoint.bin" "$work/blocked_previous.bin"
mkdir "$work/blocked/checkpoint.bin.tmp"
timeout 300 "${mpi[@]}" -np 3 "$prog" resume "$work/blocked" -q > /dev/null 2> "$work/blocked.err"
rc=$?
set -e
[ "$rc" -eq 1 ] && grep -q "cannot write checkpoint .*the previous checkpoint is kept" "$work/blocked.err" \
  || { echo "FAIL: unwritable checkpoint on 3 ranks: exit $rc"; cat "$work/blocked.err"; exit 1; }
cmp -s "$work/blocked/checkpoint.bin" "$work/blocked_previous.bin" || { echo "FAIL: the previous checkpoint was not kept"; exit 1; }
rmdir "$work/blocked/checkpoint.bin.tmp"
"${mpi[@]}" -np 2 "$prog" resume "$work/blocked" -q > /dev/null 2>&1
same "$work/np1" "$work/blocked" "resumed after an unwritable checkpoint"
echo "unwritable checkpoint on 3 ranks: all stopped (exit 1), previous checkpoint kept, resumed to identical files"
passed=$((passed + 1))

# Runs SETS on 1 rank and on each rank count of RANKS and compares each with 1 rank and with the
# single-machine build (when given); then stops a 2-rank run at step 10 and resumes it on 3.
agree_across_ranks() {  # NAME LABEL "RANKS" SETS...
  local name=$1 label=$2 ranks=$3 np
  shift 3
  for np in 1 $ranks; do
    "${mpi[@]}" -np $np "$prog" run "$case" -o "$work/$name$np" -q "$@" > "$work/$name$np.log" 2>&1
  done
  for np in $ranks; do same "$work/${name}1" "$work/$name$np" "$label, $np ranks against 1"; done
  if [ -n "$serial" ]; then
    OMP_NUM_THREADS=2 "$serial" run "$case" -o "$work/${name}_serial" -q "$@" > /dev/null
    same "$work/${name}1" "$work/${name}_serial" "$label, single-machine build against MPI"
  fi
  stop_and_resume "$work/${name}1" "$work/${name}_stop" "$label" "$@"
  echo "$label on 1, ${ranks// /, } ranks${serial:+ and the single-machine build}: identical; stopped on 2, resumed on 3: identical"
  passed=$((passed + 1))
}

# The period-averaged integrator (whole periods per step, effects at Q phase points).
avg=("${sets[@]}" --set integrator.scheme=averaged --set run.t_end=0.015 --set output.interval=0.0025 --set output.vtk_interval=0.00375)
agree_across_ranks avg "averaged scheme" "2 3" "${avg[@]}"
merges=$(tail -1 "$work/avg1/timeseries.csv" | cut -d, -f7)
[ "$merges" -gt 0 ] || { echo "FAIL: no merges in the averaged test run"; exit 1; }
echo "(averaged scheme: $merges merges)"

# The history predictor (its kept paths travel in the checkpoint).
hist=("${avg[@]}" --set integrator.predictor=history --set integrator.corrections=1)
agree_across_ranks hist "history predictor" "2" "${hist[@]}"

# Per-particle effect spans (docs/averaged.md 3): 145 dB, 42 periods, where the spans cut the pair
# evaluations by 2.7 times and particles change owner at the list builds.
spans=(--set run.t_end=0.03 --set output.interval=0.005 --set output.vtk_interval=0.0075 --set volume.count=300
       --set run.checkpoint_every=1000 --set integrator.scheme=averaged --set integrator.predictor=history
       --set integrator.corrections=2 --set integrator.span_max_periods=16 --set integrator.span_tolerance=0.3)
agree_across_ranks spans "effect spans" "2 3" "${spans[@]}"
# ...where the spans are at work: fewer than half the pair evaluations of every particle at every
# step (a case without inactive particles would compare nothing of what the ranks share).
evaluations() {  # SETS...: the wake pair evaluations of a 1-rank run
  "${mpi[@]}" -np 1 "$prog" run "$case" -o "$work/evaluations" "$@" 2>&1 |
    sed -n 's/^wake pair evaluations: \([0-9.e+]*\) in this run.*/\1/p'
}
with=$(evaluations "${spans[@]}")
without=$(evaluations "${spans[@]}" --set integrator.span_max_periods=1)
awk -v a="$with" -v b="$without" 'BEGIN { exit !(a > 0 && a < 0.5 * b) }' ||
  { echo "FAIL: effect spans evaluated $with pairs against $without without them"; exit 1; }
echo "effect spans: $with pair evaluations against $without without them"

# The near-pair corrector (docs/averaged.md 2) with the spans: the far part each owner holds.
near=("${spans[@]}" --set integrator.corrector_reach=0.3)
agree_across_ranks near "near-pair corrector" "2 3" "${near[@]}"

# A real SIGTERM to one rank process of 4 (not to mpirun): all stop with a checkpoint.
"${mpi[@]}" -np 4 "$prog" run "$case" -o "$work/term" -q "${sets[@]}" --set run.t_end=0.2 > "$work/term.log" 2>&1 &
launcher=$!
for _ in $(seq 100); do
  [ -f "$work/term/timeseries.csv" ] && [ "$(wc -l < "$work/term/timeseries.csv")" -gt 3 ] && break
  sleep 0.2
done
rank=$(pgrep -P "$launcher" -f sonodem | tail -1)
[ -n "$rank" ] || { echo "FAIL: no rank process found"; exit 1; }
kill -TERM "$rank"
set +e; wait "$launcher"; rc=$?; set -e
grep -q '"status": "interrupted"' "$work/term/run.json" || { echo "FAIL: SIGTERM to one rank (exit $rc): run.json not marked interrupted"; exit 1; }
[ "$(grep -c 'checkpoint written' "$work/term.log")" -eq 1 ] || { echo "FAIL: no single checkpoint message"; cat "$work/term.log"; exit 1; }
echo "SIGTERM to one of 4 rank processes: all stopped (exit $rc) with one checkpoint"
passed=$((passed + 1))
echo "$passed passed, 0 failed"
