#!/usr/bin/env bash
# Long-run safety through the real program: SIGTERM and SIGINT stop a volume run with a checkpoint
# (exit 143 and 130), kill -9 leaves the last checkpoint usable, and `sonodem resume` then gives
# exactly the files of a run that was never interrupted. Usage: cli_volume.sh SONODEM CASE WORKDIR
set -euo pipefail
prog=$1 case=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
# One checkpoint_every for all runs: it is part of the case, and so of the checkpoint.
sets=(--set run.t_end=0.02 --set output.interval=0.001 --set output.vtk_interval=0.004 --set volume.count=300
      --set run.checkpoint_every=0.3)
"$prog" run "$case" -o "$work/full" -q "${sets[@]}" > /dev/null

check_same() {
  for f in timeseries.csv size_distribution.csv checkpoint.bin particles.pvd snapshots/particles_00003.vtp; do
    cmp -s "$work/full/$f" "$1/$f" || { echo "FAIL: $1/$f differs from the uninterrupted run"; exit 1; }
  done
}

for sig in TERM INT; do
  "$prog" run "$case" -o "$work/$sig" -q "${sets[@]}" > /dev/null 2>&1 &
  pid=$!
  sleep 0.6
  kill -s "$sig" "$pid"
  set +e; wait "$pid"; rc=$?; set -e
  want=143; [ "$sig" = INT ] && want=130
  if [ "$rc" -ne "$want" ]; then echo "FAIL: SIG$sig gave exit status $rc, expected $want"; exit 1; fi
  grep -q '"status": "interrupted"' "$work/$sig/run.json" || { echo "FAIL: run.json not marked interrupted"; exit 1; }
  "$prog" resume "$work/$sig" -q > /dev/null
  check_same "$work/$sig"
  echo "SIG$sig: exit $rc, resumed, identical"
done

# kill -9 after at least one periodic checkpoint (every 0.3 s of wall time).
"$prog" run "$case" -o "$work/KILL" -q "${sets[@]}" > /dev/null 2>&1 &
pid=$!
sleep 1.0
kill -9 "$pid" 2>/dev/null || echo "note: the run ended before kill -9 (a fast machine); resume must then say complete"
wait "$pid" 2>/dev/null || true
[ -f "$work/KILL/checkpoint.bin" ] || { echo "FAIL: no checkpoint after kill -9"; exit 1; }
"$prog" resume "$work/KILL" -q > /dev/null
check_same "$work/KILL"
echo "kill -9: resumed from the last checkpoint, identical"
echo "3 passed, 0 failed"
