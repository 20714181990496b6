"""Shared paths for the Python tests. ctest sets PYTHONPATH to the build tree's python/ (so that the
package under test is the one just built) and SONODEM_CLI to the command-line program."""
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PAIRS_TOML = ROOT / "examples/gonzalez2003/pairs.toml"
TABLE1 = ROOT / "examples/gonzalez2003/table1.csv"
FLYASH = ROOT / "examples/flyash/145dB_333_a720.toml"
# A short fly-ash volume: 300 particles for 6 ms (2100 steps) with merges on the way.
SHORT_VOLUME = ["run.t_end=0.006", "volume.count=300", "output.interval=0.001", "output.vtk_interval=0.002",
                "run.seed=7"]


def cli_path():
    path = os.environ.get("SONODEM_CLI", str(ROOT / "build/sonodem"))
    if not Path(path).exists():
        pytest.skip(f"the command-line program {path} is not built")
    return path


@pytest.fixture
def cli():
    """Runs `sonodem ARGS...`; returns the CompletedProcess (text)."""
    path = cli_path()

    def run(*args, check=True):
        return subprocess.run([path, *map(str, args)], capture_output=True, text=True, check=check)
    return run
