"""Every script in examples/python runs from the source tree and writes its plot."""
import subprocess
import sys

import pandas as pd

from conftest import ROOT

EXAMPLES = ROOT / "examples/python"


def run(script, out):
    res = subprocess.run([sys.executable, EXAMPLES / script, out], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    return res.stdout


def test_frequency_sweep(tmp_path):
    out = run("frequency_sweep.py", tmp_path)
    assert "plot:" in out and (tmp_path / "frequency_sweep.png").stat().st_size > 10000
    table = pd.read_csv(tmp_path / "frequency_sweep.csv")
    assert sorted(table.spl_db.unique()) == [130.0, 136.0, 142.0]
    # A louder sound agglomerates sooner at every frequency.
    t = table.pivot(index="f_hz", columns="spl_db", values="t_agg_ms")
    assert (t[142.0] < t[136.0]).all() and (t[136.0] < t[130.0]).all()


def test_size_ratio_sweep(tmp_path):
    run("size_ratio_sweep.py", tmp_path)
    assert (tmp_path / "size_ratio_sweep.png").stat().st_size > 10000
    table = pd.read_csv(tmp_path / "size_ratio_sweep.csv")
    assert table.t_agg_ms.notna().sum() >= len(table) // 2


def test_volume_live(tmp_path, cli):
    out = run("volume_live.py", tmp_path)
    assert (tmp_path / "n_over_n0_live.png").stat().st_size > 10000
    series = pd.read_csv(tmp_path / "volume_live/timeseries.csv")
    assert series.n_over_n0.iloc[-1] < 0.95  # it agglomerated
    assert f"N/N0 = {series.n_over_n0.iloc[-1]:.3f}" in out
    assert "already complete" in cli("resume", tmp_path / "volume_live").stdout


def test_every_example_is_tested():
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == ["frequency_sweep.py", "size_ratio_sweep.py",
                                                             "volume_live.py"]
