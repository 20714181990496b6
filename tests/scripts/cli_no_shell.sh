#!/usr/bin/env bash
# No shell anywhere: the plotting scripts get their paths as an argument vector, so output
# directories with quotes, spaces, dollar signs, backquotes and non-ASCII characters work and run
# nothing; a failing script is reported. Usage: cli_no_shell.sh SONODEM WORKDIR
set -euo pipefail
prog=$1 work=$2
rm -rf "$work"; mkdir -p "$work"; cd "$work"
dir="out/x'\$(touch INJECTED)'y it's \"q\" \`touch INJECTED2\` \$HOME ünïcødé"
"$prog" validate -o "$dir" > validate.log
for f in validation.csv agglomeration_time.png deviation.png; do
  [ -s "$dir/$f" ] || { echo "FAIL: no $f in the directory with special characters"; exit 1; }
done
[ ! -e INJECTED ] && [ ! -e INJECTED2 ] && [ -z "$(find . -name 'INJECTED*')" ] || { echo "FAIL: a command in the path ran"; exit 1; }
echo "validate: plots written, nothing injected"

# A plotting script that fails is reported with its status (here: a time series it cannot read).
mkdir -p "bad dir"; printf 'not,a\ntime,series\n' > "bad dir/timeseries.csv"
set +e; "$prog" plot "bad dir" > plot.log 2>&1; rc=$?; set -e
[ "$rc" -eq 1 ] && grep -q "plot_volume.py exited with status" plot.log || { echo "FAIL: plot failure not reported (rc $rc)"; cat plot.log; exit 1; }
echo "plot failure: reported"
echo "2 passed, 0 failed"
