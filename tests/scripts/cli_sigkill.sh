#!/usr/bin/env bash
# Long runs lose nothing: a volume run is killed with SIGKILL at random moments five times in a
# row, resumed each time, and must end with exactly the files of a run that was never
# interrupted. Usage: cli_sigkill.sh SONODEM CASE WORKDIR [SEED]
# The run (150 particles to 0.06 s) takes about 3 s here: long enough for five rounds of a
# checkpoint and a kill up to 0.3 s later on a quiet machine (with 0.03 s one run ended after four).
set -euo pipefail
prog=$1 case=$2 work=$3
RANDOM=${4:-20261214}  # fixed seed: the same moments on every run of the test
rm -rf "$work"; mkdir -p "$work"
sets=(--set run.t_end=0.06 --set output.interval=0.0005 --set output.vtk_interval=0.005 --set volume.count=150
      --set run.checkpoint_every=0.2)
"$prog" run "$case" -o "$work/full" -q "${sets[@]}" > /dev/null
d=$work/killed
kills=0 complete=0
start() { if [ -f "$d/checkpoint.bin" ]; then "$prog" resume "$d" -q > /dev/null 2>&1 & else "$prog" run "$case" -o "$d" -q "${sets[@]}" > /dev/null 2>&1 & fi; pid=$!; }
while [ "$kills" -lt 5 ]; do
  start
  # A random moment up to 0.3 s after the next checkpoint (a new file: a new inode), so that every
  # round makes progress however fast the machine is.
  old=$(stat -c %i "$d/checkpoint.bin" 2>/dev/null || echo none)
  while kill -0 "$pid" 2>/dev/null && [ "$(stat -c %i "$d/checkpoint.bin" 2>/dev/null || echo none)" = "$old" ]; do
    sleep 0.02
  done
  sleep "0.$(printf %02d $((RANDOM % 30)))"
  if kill -9 "$pid" 2>/dev/null; then
    wait "$pid" 2>/dev/null || true
    kills=$((kills + 1))
    echo "kill $kills: $(wc -l < "$d/timeseries.csv") rows of time series written"
  else
    wait "$pid" || true
    complete=1
    break
  fi
done
[ "$complete" -eq 1 ] || "$prog" resume "$d" -q > /dev/null
grep -q '"status": "complete"' "$d/run.json" || { echo "FAIL: not complete after resuming"; exit 1; }
n=0
for f in $(cd "$work/full" && find . -type f | LC_ALL=C sort); do
  cmp -s "$work/full/$f" "$d/$f" || { echo "FAIL: $f differs from the uninterrupted run"; exit 1; }
  n=$((n + 1))
done
[ "$(cd "$d" && find . -type f | wc -l)" -eq "$n" ] || { echo "FAIL: extra files after the kills"; (cd "$d" && find . -type f); exit 1; }
echo "$kills kills with SIGKILL, resumed each time: all $n files identical to the uninterrupted run"
[ "$kills" -eq 5 ] || { echo "FAIL: the run ended after $kills kills (a very fast machine: raise run.t_end)"; exit 1; }
echo "1 passed, 0 failed"
