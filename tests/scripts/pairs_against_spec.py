#!/usr/bin/python3
"""`sonodem pairs` through the real program against a reference column of the table: every row
must agglomerate within TOL (relative) of the column. Usage:
pairs_against_spec.py SONODEM CASE TABLE OUT.csv COLUMN TOL [--set key=value ...]"""
import csv
import subprocess
import sys


def main(prog, case, table, out, column, tol, *sets):
    subprocess.run([prog, "pairs", "--config", case, "--table", table, "--output", out, *sets], check=True)
    rows = list(csv.DictReader(open(out)))
    assert len(rows) == 20, f"expected 20 rows, got {len(rows)}"
    worst = 0.0
    for k, r in enumerate(rows, 1):
        assert r["agglomerated"] == "true", f"row {k} did not agglomerate"
        dev = (float(r["t_agg_ms"]) - float(r[column])) / float(r[column])
        assert abs(dev) <= float(tol), f"row {k}: {r['t_agg_ms']} ms against {column} = {r[column]} ms ({dev:+.2%})"
        worst = max(worst, abs(dev))
    print(f"{len(rows)} rows within {float(tol):.0%} of {column} (worst {worst:.3%})")


if __name__ == "__main__":
    if len(sys.argv) < 7:
        sys.exit(__doc__)
    main(*sys.argv[1:])
