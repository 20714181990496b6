#!/usr/bin/env bash
# Peak resident set per particle (issue 8) for both integrator families at a = 432 (142 dB) and
# a = 720 (145 dB), at two sizes each: the fixed overhead of the process cancels in the slope
# (RSS(N2) - RSS(N1)) / (N2 - N1). One run at a time (each is a separate process, so that its
# peak is its own). Writes docs/bench/memory-<host>.csv.
# Usage: bench/memory.sh [threads]   (default: all cores); SIZES_432 / SIZES_720 override the sizes.
set -euo pipefail
cd "$(dirname "$0")/.."
threads=${1:-$(nproc)}
out=docs/bench/memory-$(hostname -s 2>/dev/null || echo host)-${threads}t.csv
mkdir -p docs/bench
echo "a,scheme,n,steps,peak_rss_kib,kib_per_particle,list_entries_per_particle" > "$out"
run() {  # case a scheme n steps
  local log; log=$(mktemp)
  OMP_NUM_THREADS=$threads /usr/bin/time -f "%M" -o "$log.time" "${VOLUME_SCALING:-./build/bench/volume_scaling}" "$1" "$4" "$5" \
    wake.tangential=oseen integrator.scheme="$3" > "$log" 2> "$log.err" || { cat "$log.err"; exit 1; }
  local rss; rss=$(tail -1 "$log.time")
  local entries; entries=$(grep -o "list_entries_per_particle=[0-9.]*" "$log.err" | cut -d= -f2 || true)
  echo "$2,$3,$4,$5,$rss,$(python3 -c "print(f'{$rss / $4:.3f}')"),${entries:-}" | tee -a "$out"
  rm -f "$log" "$log.time" "$log.err"
}
for n in ${SIZES_432:-21312 170496}; do
  run examples/flyash/142dB_2664_a432.toml 432 exponential "$n" 40
  run examples/flyash/142dB_2664_a432.toml 432 averaged "$n" 3
done
for n in ${SIZES_720:-5328 42624}; do
  run examples/flyash/145dB_333_a720.toml 720 exponential "$n" 40
  run examples/flyash/145dB_333_a720.toml 720 averaged "$n" 3
done
python3 - "$out" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for a in ("432", "720"):
    for s in ("exponential", "averaged"):
        r = sorted((int(x["n"]), int(x["peak_rss_kib"])) for x in rows if x["a"] == a and x["scheme"] == s)
        if len(r) >= 2:
            (n1, m1), (n2, m2) = r[0], r[-1]
            print(f"a = {a}, {s}: {m2 / n2:.2f} KiB per particle at N = {n2} (peak RSS), slope {(m2 - m1) / (n2 - n1):.2f} KiB")
PY
echo "wrote $out"
