"""Volume runs (docs/model.md 10) from Python, in the run directories of `sonodem run` and
`sonodem resume`: a run started here resumes with `sonodem resume DIR` and the reverse."""
import math
import os
import shutil
import sys
import tempfile
from pathlib import Path
from typing import NamedTuple

import numpy as np

from . import _sonodem


class Vectors(NamedTuple):
    """Three read-only views, one per component (the particles are stored as arrays of x, y, z)."""
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray

    def stack(self):
        """An (N, 3) copy."""
        return np.column_stack(self)


def _progress_wanted():
    return sys.stderr.isatty() or "ipykernel" in sys.modules


class Volume:
    """A volume case run in its directory (dir=None: a temporary one, removed with the object).

    The directory holds what `sonodem run` writes: case.toml, timeseries.csv,
    size_distribution.csv, run.json, checkpoint.bin (after save(), the end of the run or Ctrl-C),
    and VTK snapshots when output.vtk_interval > 0.
    """

    def __init__(self, case, dir=None, *, _run=None):
        if _run is not None:
            self._run = _run
            return
        if isinstance(case, (str, os.PathLike)):
            case = _sonodem.Case.load(str(case))
        if case.type != "volume":
            raise _sonodem.ConfigError('Volume needs a volume case: case.type = "volume"')
        if dir is None:
            self._tmp = tempfile.TemporaryDirectory(prefix="sonodem-volume-")
            dir = self._tmp.name
        self._run = _sonodem.VolumeRun.start(case, str(dir))

    @classmethod
    def resume(cls, dir, t_end=None):
        """Continues the run in dir (from `sonodem run`, `sonodem resume` or save()) from its checkpoint.

        t_end [s]: continue to this run.t_end instead of the case's (extends a finished run, as
        `sonodem resume DIR --t-end T`; case.toml is rewritten with it).
        """
        dir = Path(dir)
        if not (dir / "checkpoint.bin").exists():
            raise _sonodem.ConfigError(f"'{dir}' holds no checkpoint.bin: not a volume run directory")
        case = _sonodem.Case.load(str(dir / "case.toml"))
        # As text, validated as run.t_end is: a bad value gets the CLI's ConfigError, key and range named.
        t_end = "" if t_end is None else str(t_end)
        return cls(None, _run=_sonodem.VolumeRun.resume(case, str(dir), t_end))

    def run(self, until=None, callback=None, every=None, progress=None):
        """Steps to simulated time `until` [s] (default and at most: run.t_end).

        callback(sim) is called every `every` seconds of simulated time (default output.interval)
        and when the run stops; a true return value stops the run there. progress: a tqdm bar
        (default: on a terminal or in Jupyter). Ctrl-C raises KeyboardInterrupt between two steps,
        after writing a checkpoint: the object stays usable and the directory resumable.
        Returns self.
        """
        r = self._run
        target = r.total_steps if until is None else min(r.total_steps, math.ceil(until / r.dt - 1e-9))
        stride = max(1, round((every if every is not None else self.case.get("output.interval")) / r.dt))
        bar = self._bar(target, progress)
        r.write_info("running")
        try:
            while r.steps < target:
                stop_at = target if callback is None else min(target, (r.steps // stride + 1) * stride)
                before = r.steps
                r.advance(stop_at)
                if bar is not None:
                    bar.update(r.steps - before)
                    bar.set_postfix_str(f"t = {r.time:.4g} s, N/N0 = {r.count / self.n0:.4f}", refresh=False)
                if callback is not None and r.steps == stop_at and (callback(self) or r.steps == target):
                    break
        except KeyboardInterrupt:
            self.save()
            raise
        finally:
            if bar is not None:
                bar.close()
        if r.complete:
            r.checkpoint()
            r.write_info("complete")
        return self

    def _bar(self, target, progress):
        if progress is None:
            progress = _progress_wanted()
        if not progress or target <= self._run.steps:
            return None
        from tqdm.auto import tqdm
        return tqdm(total=target - self._run.steps, unit="step", unit_scale=True, desc="sonodem")

    def save(self, dir=None):
        """Writes checkpoint.bin and run.json; with dir, copies the whole run directory there
        (resumable there with Volume.resume(dir) or `sonodem resume dir`). The run goes on in its
        own directory."""
        r = self._run
        r.checkpoint()
        r.write_info("complete" if r.complete else "interrupted")
        if dir is not None and Path(dir).resolve() != Path(r.dir).resolve():
            shutil.copytree(r.dir, dir, dirs_exist_ok=True)
        return self

    # --- the state ----------------------------------------------------------------------------
    # The arrays are views of the simulation's own memory: no copy, read-only, and valid until the
    # next step (merges and neighbour-list rebuilds reorder the particles); copy what you keep.
    @property
    def positions(self):
        """(x, y, z) [m], unwrapped (the box is periodic with edge box_edge_m)."""
        r = self._run
        return Vectors(r.x, r.y, r.z)

    @property
    def velocities(self):
        """(vx, vy, vz) [m/s]."""
        r = self._run
        return Vectors(r.vx, r.vy, r.vz)

    @property
    def radii(self):
        """Radii [m]."""
        return self._run.radius

    @property
    def densities(self):
        """Densities [kg/m^3]."""
        return self._run.density

    @property
    def ids(self):
        """Persistent ids (a merged particle keeps its cluster's lowest)."""
        return self._run.id

    case = property(lambda self: self._run.case, doc="The case (a copy).")
    dir = property(lambda self: Path(self._run.dir), doc="The run directory.")
    time = property(lambda self: self._run.time, doc="Simulated time [s].")
    dt = property(lambda self: self._run.dt, doc="Time step [s].")
    steps = property(lambda self: self._run.steps, doc="Steps done.")
    total_steps = property(lambda self: self._run.total_steps, doc="Steps at run.t_end.")
    count = property(lambda self: self._run.count, doc="Particles now, N.")
    n0 = property(lambda self: self.case.get("volume.count"), doc="Particles at t = 0, N0.")
    merges = property(lambda self: self._run.merges, doc="Merge events so far.")
    complete = property(lambda self: self._run.complete, doc="Whether run.t_end is reached.")
    box_edge_m = property(lambda self: self._run.box_edge_m, doc="Edge L of the periodic box [m].")

    def state_hash(self):
        """A hash of the state (positions, velocities, radii, densities, ids, counters): equal
        hashes mean bit-identical states, here or in a run of the command line."""
        return self._run.state_hash()

    @property
    def timeseries(self):
        """timeseries.csv as a DataFrame: t, n, n_over_n0, total_volume, mean_radius, max_radius, merges."""
        import pandas as pd
        self._run.flush()
        return pd.read_csv(Path(self._run.dir) / "timeseries.csv")

    @property
    def size_distribution(self):
        """size_distribution.csv as a DataFrame: t, bin, r_lo_m, r_hi_m, count."""
        import pandas as pd
        self._run.flush()
        return pd.read_csv(Path(self._run.dir) / "size_distribution.csv")

    def __repr__(self):
        return (f"<sonodem.Volume t = {self.time:.6g} s of {self.case.t_end:g} s, N = {self.count} of {self.n0}, "
                f"dir {self._run.dir}>")
