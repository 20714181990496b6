#!/usr/bin/env bash
# Checkpoints that detect damage, through the real program: `sonodem resume` refuses a corrupted,
# truncated, foreign-version or mismatched checkpoint with exit status 2 and one error line, and
# changes nothing in the run directory; a full disk (ulimit -f) while writing a checkpoint is a
# clear error that keeps the previous checkpoint, and the run then resumes to the files of an
# uninterrupted run. A finished run extended with `resume --t-end` ends with the files of one run to
# the new end; a checkpoint whose hash covers the whole case.toml (written before the hash left out
# run.t_end) still resumes. Usage: cli_checkpoint.sh SONODEM CASE WORKDIR
set -euo pipefail
prog=$1 case=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
sets=(--set run.t_end=0.005 --set output.interval=0.0005 --set volume.count=300 --set run.checkpoint_every=1000)
"$prog" run "$case" -o "$work/full" -q "${sets[@]}" > /dev/null
set +e; "$prog" run "$case" -o "$work/cut" -q "${sets[@]}" --interrupt-at-step 700 > /dev/null 2>&1; rc=$?; set -e
[ "$rc" -eq 130 ] || { echo "FAIL: interrupted run gave $rc"; exit 1; }
ck=$work/cut/checkpoint.bin
size=$(stat -c %s "$ck")
digest() { (cd "$1" && find . -type f | LC_ALL=C sort | xargs -d '\n' md5sum); }
passed=0

# Each damage is applied to a copy; resume must refuse it (exit 2, one line naming the problem)
# and leave every file of the copy as it was.
refuse() {  # name, expected message, command that damages "$d"
  local name=$1 want=$2 d=$work/$1
  rm -rf "$d"; cp -r "$work/cut" "$d"
  (cd "$d" && eval "$3")
  local before; before=$(digest "$d")
  set +e; "$prog" resume "$d" -q > "$d.out" 2> "$d.err"; local rc=$?; set -e
  [ "$rc" -eq 2 ] || { echo "FAIL: $name: exit status $rc, expected 2"; cat "$d.err"; exit 1; }
  [ "$(wc -l < "$d.err")" -eq 1 ] && grep -q "$want" "$d.err" || { echo "FAIL: $name: message"; cat "$d.err"; exit 1; }
  [ "$before" = "$(digest "$d")" ] || { echo "FAIL: $name: resume changed the run directory"; exit 1; }
  echo "$name: refused ($(cut -c1-110 "$d.err"))"
  passed=$((passed + 1))
}
flip() { python3 -c "import sys; f=open('checkpoint.bin','r+b'); f.seek(int(sys.argv[1])); b=f.read(1); f.seek(-1,1); f.write(bytes([b[0]^0x10]))" "$1"; }
refuse flip_middle "is corrupted: CRC-32" "flip $((size / 2))"
refuse flip_particles "is corrupted: CRC-32" "flip 200"
refuse flip_crc "is corrupted: CRC-32" "flip $((size - 2))"
refuse truncated "is truncated" "head -c $((size / 3)) checkpoint.bin > t && mv t checkpoint.bin"
refuse empty "is not a sonodem checkpoint" ": > checkpoint.bin"
refuse foreign_version "format version 4; this sonodem reads version 3" \
  "python3 -c \"f=open('checkpoint.bin','r+b'); f.seek(12); f.write((4).to_bytes(4,'little'))\""
refuse version_2 "format version 2; this sonodem reads version 3" \
  "python3 -c \"f=open('checkpoint.bin','r+b'); f.seek(12); f.write((2).to_bytes(4,'little'))\""
refuse version_1 "format version 1 (before checksums)" \
  "python3 -c \"f=open('checkpoint.bin','r+b'); f.seek(12); f.write(b'-01\\\\0')\""
refuse other_case "belongs to another case" "sed -i 's/^seed = 1$/seed = 2/' case.toml"
refuse short_series "timeseries.csv' is shorter than at the checkpoint" \
  "head -c 100 timeseries.csv > t && mv t timeseries.csv"

# A full disk: the checkpoint written at the end of the resumed run does not fit under ulimit -f.
d=$work/disk_full; rm -rf "$d"; cp -r "$work/cut" "$d"; cp "$d/checkpoint.bin" "$work/previous.bin"
set +e; (ulimit -f $((size / 1024 / 2)); "$prog" resume "$d" -q > /dev/null 2> "$d.err"); rc=$?; set -e
[ "$rc" -eq 1 ] && grep -q "cannot write checkpoint .*File too large; the previous checkpoint is kept" "$d.err" \
  || { echo "FAIL: full disk: exit $rc"; cat "$d.err"; exit 1; }
cmp -s "$d/checkpoint.bin" "$work/previous.bin" && [ ! -e "$d/checkpoint.bin.tmp" ] \
  || { echo "FAIL: full disk: the previous checkpoint was not kept"; exit 1; }
echo "full disk: $(tail -1 "$d.err" | cut -c1-120)"
passed=$((passed + 1))
"$prog" resume "$d" -q > /dev/null
for f in timeseries.csv size_distribution.csv checkpoint.bin; do
  cmp -s "$work/full/$f" "$d/$f" || { echo "FAIL: after the full disk, $f differs from the uninterrupted run"; exit 1; }
done
echo "full disk, then resumed: identical to the uninterrupted run"
passed=$((passed + 1))

# Extending a finished run (resolved scheme: whole steps, so the path is that of one longer run).
# Without snapshots: the first run's end writes one at 0.005 s, which the longer run has not.
longer=("${sets[@]}" --set output.vtk_interval=0); longer[1]=run.t_end=0.008
"$prog" run "$case" -o "$work/long" -q "${longer[@]}" > /dev/null
d=$work/extended
"$prog" run "$case" -o "$d" -q "${sets[@]}" --set output.vtk_interval=0 > /dev/null
for bad in 0.001 -1 abc; do
  set +e; "$prog" resume "$d" -q --t-end "$bad" > /dev/null 2> "$d.err"; rc=$?; set -e
  [ "$rc" -eq 2 ] && [ "$(wc -l < "$d.err")" -eq 1 ] && grep -q -- "--t-end" "$d.err" && grep -q "run.t_end\|at t = " "$d.err" \
    || { echo "FAIL: --t-end $bad: exit $rc"; cat "$d.err"; exit 1; }
  grep -q "^t_end = 0.005$" "$d/case.toml" || { echo "FAIL: --t-end $bad changed case.toml"; exit 1; }
  echo "--t-end $bad: refused ($(cut -c1-110 "$d.err"))"
done
"$prog" resume "$d" -q --t-end 0.008 > /dev/null
for f in case.toml timeseries.csv; do
  cmp -s "$work/long/$f" "$d/$f" || { echo "FAIL: extended to 0.008 s, $f differs from the run to 0.008 s"; exit 1; }
done
# The first run's end wrote a size distribution at 0.005 s, which the run to 0.008 s has not; so
# the checkpoints differ in that file's recorded length (8 bytes) and in their CRC-32 alone:
# the state itself is the same.
cmp -s "$work/long/size_distribution.csv" <(grep -v '^0\.005,' "$d/size_distribution.csv") \
  || { echo "FAIL: extended to 0.008 s, size_distribution.csv is not the longer run's and the one at 0.005 s"; exit 1; }
python3 - "$work/long/checkpoint.bin" "$d/checkpoint.bin" <<'PY' || { echo "FAIL: extended to 0.008 s, checkpoint"; exit 1; }
import sys
a, b = (open(f, "rb").read() for f in sys.argv[1:3])
diff = [k for k in range(len(a)) if a[k] != b[k]] if len(a) == len(b) else None
assert diff is not None and diff[-1] >= len(a) - 4, "sizes or CRC"
body = [k for k in diff if k < len(a) - 4]
assert body and body[-1] - body[0] < 8, f"{len(body)} bytes differ from {body[0]} to {body[-1]}"
PY
echo "finished at 0.005 s, extended with --t-end 0.008: the series, the state and the case of the run to 0.008 s"
passed=$((passed + 1))

# A checkpoint of the earlier hash (FNV-1a of the whole case.toml), its CRC-32 made anew.
d=$work/earlier_hash; rm -rf "$d"; cp -r "$work/cut" "$d"
python3 - "$d" <<'PY'
import sys, zlib
d = sys.argv[1]
h = 1469598103934665603
for c in open(d + "/case.toml", "rb").read():
    h = ((h ^ c) * 1099511628211) % 2**64
b = bytearray(open(d + "/checkpoint.bin", "rb").read())
b[32:40] = h.to_bytes(8, "little")
b[-4:] = zlib.crc32(bytes(b[:-4])).to_bytes(4, "little")
open(d + "/checkpoint.bin", "wb").write(bytes(b))
PY
"$prog" resume "$d" -q > /dev/null
cmp -s "$work/full/timeseries.csv" "$d/timeseries.csv" || { echo "FAIL: the earlier hash's checkpoint"; exit 1; }
echo "checkpoint with the earlier case hash: resumed to the uninterrupted run's series"
passed=$((passed + 1))
echo "$passed passed, 0 failed"
