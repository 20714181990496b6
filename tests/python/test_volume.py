"""sonodem.Volume: the run directories of `sonodem run` / `sonodem resume`, both ways, bit for bit."""
import json
import os
import signal
import threading

import numpy as np
import pytest

import sonodem
from conftest import FLYASH, SHORT_VOLUME, cli_path

FILES = ["timeseries.csv", "size_distribution.csv", "checkpoint.bin", "particles.pvd", "case.toml",
         "snapshots/particles_00003.vtp"]


def short_case():
    return sonodem.Case.load(str(FLYASH), SHORT_VOLUME)


def sets():
    return [a for kv in SHORT_VOLUME for a in ("--set", kv)]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """An uninterrupted run of the command line."""
    import subprocess
    out = tmp_path_factory.mktemp("cli") / "full"
    subprocess.run([cli_path(), "run", FLYASH, "-q", "-o", out, *sets()], check=True, capture_output=True)
    return out


def assert_same_files(a, b):
    for f in FILES:
        assert (a / f).read_bytes() == (b / f).read_bytes(), f"{f} differs"


def test_a_python_run_is_the_command_lines(reference, tmp_path):
    sim = sonodem.Volume(short_case(), tmp_path / "py").run(progress=False)
    assert sim.complete and sim.time == pytest.approx(0.006)
    assert_same_files(reference, tmp_path / "py")
    assert json.loads((tmp_path / "py/run.json").read_text())["status"] == "complete"
    assert sim.count < sim.n0  # some merged: the comparison covered merges
    series = sim.timeseries
    assert list(series.columns[:3]) == ["t", "n", "n_over_n0"]
    assert series["n"].iloc[-1] == sim.count and len(series) == 7


def test_python_half_then_sonodem_resume(cli, reference, tmp_path):
    sim = sonodem.Volume(short_case(), tmp_path / "work").run(until=0.0031, progress=False)
    assert not sim.complete and sim.steps == int(np.ceil(0.0031 / sim.dt - 1e-9))
    sim.save(tmp_path / "saved")
    cli("resume", tmp_path / "saved", "-q")
    assert_same_files(reference, tmp_path / "saved")
    # The original goes on in its own directory to the same end.
    sim.run(progress=False)
    assert_same_files(reference, tmp_path / "work")


def test_sonodem_interrupted_then_python_resume(cli, reference, tmp_path):
    res = cli("run", FLYASH, "-q", "-o", tmp_path / "run", *sets(), "--interrupt-at-step", 900, check=False)
    assert res.returncode == 130
    sim = sonodem.Volume.resume(tmp_path / "run")
    assert sim.steps == 900
    sim.run(progress=False)
    assert_same_files(reference, tmp_path / "run")
    done = sonodem.Volume.resume(reference)
    assert done.complete and done.state_hash() == sim.state_hash()


def test_a_finished_run_extended_is_the_longer_run(tmp_path):
    """Volume.resume(dir, t_end=T) continues a finished run to T (`sonodem resume DIR --t-end T`)."""
    base = [kv for kv in SHORT_VOLUME if not kv.startswith(("run.t_end=", "output.vtk_interval="))]
    case = lambda t_end: sonodem.Case.load(str(FLYASH), base + [f"run.t_end={t_end}", "output.vtk_interval=0"])
    sonodem.Volume(case(0.003), tmp_path / "short").run(progress=False)
    longer = sonodem.Volume(case(0.006), tmp_path / "long").run(progress=False)
    extended = sonodem.Volume.resume(tmp_path / "short", t_end=0.006)
    assert not extended.complete
    extended.run(progress=False)
    assert extended.complete and extended.state_hash() == longer.state_hash()
    for f in ("timeseries.csv", "case.toml"):
        assert (tmp_path / "short" / f).read_bytes() == (tmp_path / "long" / f).read_bytes(), f
    with pytest.raises(sonodem.ConfigError, match="at t = 0.006 s already"):
        sonodem.Volume.resume(tmp_path / "short", t_end=0.004)
    with pytest.raises(sonodem.ConfigError, match="run.t_end = nan is not a finite number"):
        sonodem.Volume.resume(tmp_path / "short", t_end=float("nan"))
    with pytest.raises(sonodem.ConfigError, match="--t-end: .*expected a number"):
        sonodem.Volume.resume(tmp_path / "short", t_end="abc")


def test_views_are_read_only_and_not_copies(tmp_path):
    sim = sonodem.Volume(short_case())
    x, y, z = sim.positions
    r, ids = sim.radii, sim.ids
    assert len(x) == len(r) == len(ids) == sim.count == 300
    assert not any(a.flags.writeable for a in (x, y, z, r, ids, *sim.velocities))
    with pytest.raises(ValueError):
        r[0] = 1.0
    # Two reads share the simulation's memory: views, not copies.
    assert np.shares_memory(sim.radii, r) and np.shares_memory(sim.positions.x, x)
    assert ids.dtype == np.int64 and len(set(ids.tolist())) == 300
    assert sim.positions.stack().shape == (300, 3)
    assert 0.5e-6 < np.median(r) < 1.2e-6
    lo, hi = x.min(), x.max()
    assert 0 <= lo and hi <= sim.box_edge_m


def test_callback_every_and_stop(tmp_path):
    seen = []

    def cb(sim):
        seen.append((sim.steps, sim.count))
        return sim.time >= 0.002
    sim = sonodem.Volume(short_case()).run(callback=cb, every=0.0005, progress=False)
    stride = round(0.0005 / sim.dt)
    assert [s for s, _ in seen] == [stride * k for k in range(1, len(seen) + 1)]
    assert sim.time >= 0.002 and sim.time < 0.002 + 0.0005 + sim.dt
    assert not sim.complete


def test_ctrl_c_keeps_the_state_and_resumes(reference, tmp_path):
    sim = sonodem.Volume(short_case(), tmp_path / "run")
    sent = []

    def at_first_callback(s):  # SIGINT 50 ms later, while the steps run in C++ without the GIL
        if not sent:
            sent.append(s.steps)
            threading.Timer(0.05, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    with pytest.raises(KeyboardInterrupt):
        sim.run(callback=at_first_callback, every=0.0005, progress=False)
    assert sent[0] < sim.steps < sim.total_steps
    assert json.loads((tmp_path / "run/run.json").read_text())["status"] == "interrupted"
    assert sonodem.Volume.resume(tmp_path / "run").steps == sim.steps  # the checkpoint of Ctrl-C
    sim.run(progress=False)
    assert_same_files(reference, tmp_path / "run")


def test_progress_bar(capsys):
    sonodem.Volume(short_case()).run(until=0.0005, progress=True)
    err = capsys.readouterr().err
    assert "sonodem" in err and "step" in err and "N/N0" in err


def test_wrong_inputs():
    with pytest.raises(ValueError, match="needs a volume case"):
        sonodem.Volume(sonodem.Case({"acoustic.spl": 140}))
    with pytest.raises(ValueError, match="holds no checkpoint.bin"):
        sonodem.Volume.resume("/nonexistent")
