#!/usr/bin/python3
"""Fuzzes the sonodem program with mutated example cases and pair tables (fixed seed).

Each input is a mutated copy of one of examples/**/*.toml (run through `sonodem run`), of
examples/gonzalez2003/table1.csv (through `sonodem pairs`), a `--set` override or a broken command
line. Every run must exit 0 with finite numbers in every output file, or exit 2 with exactly one
line on standard error ("sonodem: error: ..."); never a signal, another status, a hang (per-run
timeout), a stack trace or a sanitizer report. Valid runs are kept short by capping run.t_end and
volume.count with `--set` (the mutated values are still parsed and range-checked from the file).

Usage: fuzz_cli.py SONODEM [--iterations N] [--seed S] [--jobs J] [--timeout SECONDS]
"""
import argparse
import collections
import json
import math
import os
import random
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import tomllib
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CASES = sorted((ROOT / "examples").rglob("*.toml"))
TABLE = ROOT / "examples/gonzalez2003/table1.csv"

# Values by kind. Numbers that are valid but would make a run long are not drawn for the keys
# that set its cost (COST_KEYS); those keys are capped by --set instead.
VALUES = {
    "wrong_type": ['"text"', "true", "[1, 2]", "{ a = 1 }", "1979-05-27", "07:32:00", "'x'"],
    "nan": ["nan", "-nan", "+nan"],
    "inf": ["inf", "-inf", "+inf"],
    "huge": ["1e308", "1.7976931348623157e308", "1e400", "-1e400", "9223372036854775807", "99999999999999999999",
             "1e19", "4e9", "1e30"],
    "tiny": ["1e-300", "5e-324", "1e-400", "2.2250738585072014e-308", "1e-12", "0.0"],
    "negative": ["-1", "-0.0", "-1e-9", "-250", "-9223372036854775808"],
    "integral_float": ["250.0", "1e3", "2.0", "10.0", "1.0"],
    "empty_string": ['""'],
    "non_utf8": [b'"\xff\xfe"', b'"\xc3\x28"', b"\xed\xa0\x80", b'"caf\xe9"'],
    "other_number": ["0", "1", "3", "0.5", "180.0", "181", "1e-3", "0.3", "1e7", "+5", "1_000", "0x10", "1e", ".5"],
}
SET_VALUES = {k: [v.strip('"') if isinstance(v, str) else v for v in vs] for k, vs in VALUES.items()}
SET_VALUES["garbage"] = ["", "=", "abc", "1.2.3", "1e", "--", " 5", "5 ", "true", "oseen", "\t"]
COST_KEYS = {"run.t_end", "volume.count", "integrator.steps_per_period", "acoustic.frequency"}
# A cheap valid or an invalid value for the keys that set the cost of a run.
COST_SET_VALUES = ["1e20", "1e400", "-1", "0", "nan", "inf", "1e-9", "1e-300", "abc", "", "1e9", "5e7", "5e7.5",
                   "1e10", "4", "3", "2.5", "1e-3", "0.0001"]


def keys_of(prog):
    out = subprocess.run([prog, "keys"], capture_output=True, text=True, check=True).stdout
    return re.findall(r"^\| `([a-z_0-9.]+)` \|", out, re.M)


def lines_of(text):
    return text.split(b"\n")


def key_lines(lines):
    return [i for i, l in enumerate(lines) if re.match(rb"^\s*[a-z_0-9]+\s*=", l)]


def mutate_toml(rng, data, all_keys):
    """Returns (mutated bytes, kind, key or None)."""
    lines = lines_of(data)
    kl = key_lines(lines)
    kind = rng.choice(["delete", "duplicate", "value", "value", "value", "value", "broken", "unknown_key",
                       "duplicate_section", "truncate"])
    if kind == "delete" and kl:
        i = rng.choice(kl)
        del lines[i]
        return b"\n".join(lines), kind, None
    if kind == "duplicate" and kl:
        i = rng.choice(kl)
        lines.insert(i + 1, lines[i])
        return b"\n".join(lines), kind, None
    if kind == "duplicate_section":
        secs = [i for i, l in enumerate(lines) if l.startswith(b"[")]
        if secs:
            lines.append(lines[rng.choice(secs)])
            return b"\n".join(lines), kind, None
    if kind == "unknown_key":
        lines.append(rng.choice([b"[acoustic]", b"[nosuch]", b""]) + b"\n" + rng.choice([b"freq = 1", b"x.y = 2", b"a = 'b'"]))
        return b"\n".join(lines), kind, None
    if kind == "broken":
        text = bytearray(b"\n".join(lines))
        for _ in range(rng.randint(1, 4)):
            op = rng.randint(0, 3)
            pos = rng.randrange(len(text) + 1)
            if op == 0:
                text[pos:pos] = bytes([rng.choice(b"[]=\"'{},#\\\n\x00\xff")])
            elif op == 1 and pos < len(text):
                del text[pos]
            elif op == 2:
                text[pos:pos] = os.urandom(rng.randint(1, 8))
            else:
                text = text.replace(b"=", b" ", 1) if rng.random() < 0.5 else text.replace(b"]", b"", 1)
        return bytes(text), kind, None
    if kind == "truncate":
        return data[: rng.randrange(len(data) + 1)], kind, None
    # A value of some kind for an existing key, or for any key added under its section.
    vkind = rng.choice(list(VALUES))
    value = rng.choice(VALUES[vkind])
    value = value.encode() if isinstance(value, str) else value
    if kl and rng.random() < 0.7:
        i = rng.choice(kl)
        name = lines[i].split(b"=")[0].strip()
        comment = b"  # c" if rng.random() < 0.3 else b""
        lines[i] = name + b" = " + value + comment
        section = next((l for l in reversed(lines[:i]) if l.startswith(b"[")), b"[]").strip(b"[] ")
        return b"\n".join(lines), vkind, (section + b"." + name).decode(errors="replace")
    key = rng.choice(all_keys)
    sec, name = key.split(".")
    lines.append(f"[{sec}]".encode())
    lines.append(name.encode() + b" = " + value)
    return b"\n".join(lines), vkind, key


def mutate_csv(rng, data):
    rows = [r.split(b",") for r in data.split(b"\n") if r]
    keep = [rows[0]] + rng.sample(rows[1:], rng.randint(1, 3))  # a few rows: short runs
    kind = rng.choice(["cell", "cell", "cell", "delete_cell", "add_cell", "delete_column", "duplicate_header",
                       "header", "blank", "broken", "truncate"])
    r = rng.randrange(1, len(keep))
    if kind == "cell":
        vkind = rng.choice(list(SET_VALUES))
        c = rng.randrange(len(keep[r]))
        v = rng.choice(SET_VALUES[vkind])
        if c == 1 and vkind in ("huge", "integral_float", "other_number"):  # f_hz: keep valid runs short
            v = rng.choice(["1e9", "1e400", "0", "-700", "900", "1e-300"])
        keep[r][c] = v.encode() if isinstance(v, str) else v
        kind = "csv_" + vkind
    elif kind == "delete_cell":
        del keep[r][rng.randrange(len(keep[r]))]
    elif kind == "add_cell":
        keep[r].append(b"1")
    elif kind == "delete_column":
        c = rng.randrange(len(keep[0]))
        for row in keep:
            del row[c]
    elif kind == "duplicate_header":
        keep.insert(1, list(keep[0]))
    elif kind == "header":
        keep[0][rng.randrange(len(keep[0]))] = rng.choice([b"", b"f_Hz", b"r_um ", b"\xff", b"qp"])
    elif kind == "blank":
        keep = [keep[0]]
    text = b"\n".join(b",".join(row) for row in keep) + b"\n"
    if kind == "broken":
        text = bytearray(text)
        text[rng.randrange(len(text)):0] = rng.choice([b'"', b"\x00", b"\r", b",,,", b"\xff\xfe", b"\n\n"])
        text = bytes(text)
    if kind == "truncate":
        text = text[: rng.randrange(len(text) + 1)]
    return text, "csv_" + kind if not kind.startswith("csv_") else kind


def base_params(path):
    try:
        d = tomllib.loads(Path(path).read_text())
    except Exception:
        d = {}
    f = d.get("acoustic", {}).get("frequency", 1400.0)
    n = d.get("integrator", {}).get("steps_per_period", 250)
    volume = d.get("case", {}).get("type", "pair") == "volume"
    return float(f), float(n), volume


def number(text, default):
    try:
        v = float(text)
        return v if math.isfinite(v) and v > 0 else default
    except (TypeError, ValueError):
        return default


def make_input(rng, index, work, prog_keys):
    """Returns (argv list of bytes/str, kind, description)."""
    out = work / "out"
    r = rng.random()
    if r < 0.04:  # a broken command line
        argv = rng.choice([["run"], ["run", str(CASES[0]), "--set"], ["run", str(CASES[0]), "--bogus"],
                           ["resume", str(work / "nowhere")], ["plot", str(work / "nowhere")], ["nosuch"],
                           ["pairs", "--config", str(CASES[0])], ["run", str(work / "missing.toml")],
                           ["run", str(work)], ["run", str(CASES[0]), "--set", "=1"]])
        return argv, "command_line", " ".join(argv)
    if r < 0.16:  # a pair table
        data, kind = mutate_csv(rng, TABLE.read_bytes())
        table = work / "table.csv"
        table.write_bytes(data)
        argv = ["pairs", "--config", str(ROOT / "examples/gonzalez2003/pairs.toml"), "--table", str(table),
                "--output", str(out / "pairs.csv"), "--set", "run.t_end=0.004"]
        return argv, kind, data[:200]
    case = rng.choice(CASES)
    f, n, volume = base_params(case)
    data = case.read_bytes()
    sets = []
    kind, key, value = "set", None, None
    if r < 0.32:  # one --set override of any key
        key = rng.choice(prog_keys)
        vkind = rng.choice(list(SET_VALUES))
        value = rng.choice(COST_SET_VALUES if key in COST_KEYS else SET_VALUES[vkind])
        value = value.encode() if isinstance(value, str) else value
        sets.append(key.encode() + b"=" + value)
        kind = "set_" + ("cost" if key in COST_KEYS else vkind)
    else:
        data, kind, key = mutate_toml(rng, data, prog_keys)
        if key in ("acoustic.frequency", "integrator.steps_per_period"):
            m = re.search(rb"=\s*([^#\n]*)", data.split(key.split(".")[1].encode())[-1])
            v = number(m.group(1).decode(errors="replace").strip() if m else "", None)
            if key == "acoustic.frequency" and v:
                f = v
            elif v:
                n = v
    path = work / "case.toml"
    path.write_bytes(data)
    # Caps: about 400 steps for volumes (40 particles), 4000 for pairs; at least one step.
    if key == "acoustic.frequency" and sets:
        f = number(value.decode(errors="replace"), f)
    if key == "integrator.steps_per_period" and sets:
        n = number(value.decode(errors="replace"), n)
    steps = 400 if volume else 4000
    t_end = max(steps / (f * n), 1.0 / (f * n))
    caps = [] if (sets and key == "run.t_end") else [f"run.t_end={t_end:.6g}"]
    if volume and not (sets and key == "volume.count"):
        caps.append("volume.count=40")
    argv = ["run", str(path), "-o", str(out), "-q"]
    for s in sets + caps:
        argv += ["--set", s]
    return argv, kind, data[:0] if sets else key


BAD_TEXT = re.compile(rb"Traceback|terminate called|Sanitizer|runtime error:|Segmentation|Aborted|what\(\)")
NONFINITE = re.compile(rb"(?i)(^|[,\s])[-+]?(nan|inf|infinity)($|[,\s])")


def check_outputs(out):
    problems = []
    for p in out.rglob("*"):
        if not p.is_file():
            continue
        data = p.read_bytes()
        if p.suffix == ".json":
            try:
                json.loads(data, parse_constant=lambda c: (_ for _ in ()).throw(ValueError(c)))
            except ValueError as e:
                problems.append(f"{p.name}: {e}")
        elif p.name == "pairs.csv":
            # Columns other than the two sonodem adds are copied from the input table as they were.
            for row in data.split(b"\n")[1:]:
                if NONFINITE.search(b",".join(row.split(b",")[-2:])):
                    problems.append(f"{p.name}: non-finite number")
        elif p.suffix in (".csv", ".vtp", ".pvd") and NONFINITE.search(data):
            problems.append(f"{p.name}: non-finite number")
    return problems


def limit_child():
    resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))  # a shared machine: 3 GiB at most
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))


def run_one(prog, argv, work, timeout):
    out = work / "out"
    shutil.rmtree(out, ignore_errors=True)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    try:
        p = subprocess.run([prog] + argv, capture_output=True, timeout=timeout, env=env, cwd=work)
    except subprocess.TimeoutExpired:
        return "timeout", None
    err = p.stderr
    if p.returncode < 0:
        return f"signal {-p.returncode}", err
    if BAD_TEXT.search(err) or BAD_TEXT.search(p.stdout):
        return "stack trace or sanitizer report", err
    if p.returncode == 2:
        lines = err.strip(b"\n").split(b"\n")
        if len(lines) != 1 or not lines[0].startswith(b"sonodem: error: "):
            return f"exit 2 with {len(lines)} stderr lines", err
        return "ok2", err
    if p.returncode != 0:
        return f"exit {p.returncode}", err
    problems = check_outputs(out)
    if problems:
        return "non-finite output: " + "; ".join(problems[:3]), err
    return "ok0", err


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("prog")
    ap.add_argument("--iterations", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=30.0)
    ap.add_argument("--sanitized", action="store_true", help="an ASan build: memory capped by ASan, not RLIMIT_AS")
    args = ap.parse_args()
    prog = str(Path(args.prog).resolve())
    if args.sanitized:  # ASan reserves terabytes of address space; it caps the resident size itself
        os.environ["ASAN_OPTIONS"] = "hard_rss_limit_mb=3072:detect_leaks=0"
        os.environ["UBSAN_OPTIONS"] = "print_stacktrace=1:halt_on_error=1"
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    else:
        limit_child()  # inherited by every run (no preexec_fn: it would make each start slower)
    prog_keys = keys_of(prog)
    rng = random.Random(args.seed)
    base = Path(tempfile.mkdtemp(prefix="sonodem_fuzz_"))
    # Inputs are drawn in order from the one seeded generator, so the set is fixed by --seed.
    inputs = []
    for i in range(args.iterations):
        work = base / f"w{i}"
        work.mkdir()
        inputs.append((i, work, *make_input(rng, i, work, prog_keys)))

    def job(item):
        i, work, argv, kind, desc = item
        verdict, err = run_one(prog, argv, work, args.timeout)
        shutil.rmtree(work, ignore_errors=True)
        return i, kind, verdict, argv, err, desc

    counts = collections.defaultdict(collections.Counter)
    failures = []
    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        for i, kind, verdict, argv, err, desc in pool.map(job, inputs):
            counts[kind]["exit 0" if verdict == "ok0" else "exit 2" if verdict == "ok2" else "FAIL"] += 1
            if verdict not in ("ok0", "ok2"):
                failures.append((i, kind, verdict, argv, err, desc))
    shutil.rmtree(base, ignore_errors=True)
    print(f"{'kind of input':<26} {'inputs':>7} {'exit 0':>7} {'exit 2':>7} {'FAIL':>5}")
    for kind in sorted(counts):
        c = counts[kind]
        print(f"{kind:<26} {sum(c.values()):>7} {c['exit 0']:>7} {c['exit 2']:>7} {c['FAIL']:>5}")
    for i, kind, verdict, argv, err, desc in failures[:20]:
        print(f"FAIL input {i} ({kind}): {verdict}\n  argv: {argv}\n  input: {desc!r}\n  stderr: {(err or b'')[-600:]!r}")
    print(f"{args.iterations} inputs, {len(failures)} failures (seed {args.seed})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
