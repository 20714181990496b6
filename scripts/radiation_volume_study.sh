#!/usr/bin/env bash
# N/N0 at 0.1 s of the 145 dB, 333-particle fly-ash volume (a = 720) with and without the viscous
# mutual radiation pressure (docs/model.md 6.1), both wake conventions, seeds 1-4.
# Usage: scripts/radiation_volume_study.sh [OUT_DIR]   (about 20 one-thread runs of 35 000 steps)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/radiation_study}
mkdir -p "$out"
summary="$out/summary.csv"
echo "convention,radiation_pressure,seed,t_s,n_over_n0" > "$summary"
for conv in paper oseen; do
  for rp in true false; do
    for seed in 1 2 3 4; do
      dir="$out/${conv}_rp${rp}_seed${seed}"
      OMP_NUM_THREADS=1 build/sonodem run examples/flyash/145dB_333_a720.toml -q -o "$dir" \
        --set wake.tangential=$conv --set radiation_pressure.enabled=$rp --set run.seed=$seed \
        --set run.t_end=0.1 --set output.vtk_interval=0 --set output.interval=0.01 > /dev/null
      /usr/bin/python3 - "$dir/timeseries.csv" "$conv" "$rp" "$seed" >> "$summary" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
last = rows[-1]
print(f"{sys.argv[2]},{sys.argv[3]},{sys.argv[4]},{float(last['t']):.3f},{float(last['n_over_n0']):.4f}")
PY
    done
  done
done
cat "$summary"
