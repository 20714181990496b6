"""Pair cases: one run with its trajectory (`sonodem run` on a pair case) and batches of rows
(`sonodem pairs`), run in parallel in C++ with the GIL released."""
from typing import NamedTuple, Optional

import numpy as np

from . import _sonodem
from ._tables import numeric, to_text


class Trajectory(NamedTuple):
    """Samples every output.trajectory_stride steps, as trajectory.csv of `sonodem run`."""
    t_s: np.ndarray           # (M,) time [s]
    x1_m: np.ndarray          # (M, 3) position of particle 1 [m]
    x2_m: np.ndarray          # (M, 3) position of particle 2 [m]
    separation_m: np.ndarray  # (M,) centre distance [m]
    angle_deg: np.ndarray     # (M,) atan2(dz, dx) of x2 - x1 [deg]

    def to_frame(self):
        """The trajectory as a DataFrame with trajectory.csv's columns."""
        import pandas as pd
        return pd.DataFrame({"t_s": self.t_s, "x1_m": self.x1_m[:, 0], "y1_m": self.x1_m[:, 1],
                             "z1_m": self.x1_m[:, 2], "x2_m": self.x2_m[:, 0], "y2_m": self.x2_m[:, 1],
                             "z2_m": self.x2_m[:, 2], "separation_m": self.separation_m,
                             "angle_deg": self.angle_deg})


class PairRun(NamedTuple):
    """The result of run_pair: unpacks as (t_agg_s, trajectory)."""
    t_agg_s: Optional[float]   # end of the step of first contact [s]; None if not agglomerated by run.t_end
    trajectory: Trajectory
    steps: int = 0
    final_separation_m: Optional[float] = None  # when not agglomerated

    def __iter__(self):
        return iter((self.t_agg_s, self.trajectory))


def run_pair(case):
    """Runs one pair case until first contact or run.t_end (docs/model.md 9)."""
    if case.type != "pair":
        raise _sonodem.ConfigError('run_pair needs a pair case: case.type = "pair"')
    met, t_agg, steps, final_sep, rows = _sonodem.run_pair(case)
    rows.setflags(write=False)
    traj = Trajectory(rows[:, 0], rows[:, 1:4], rows[:, 4:7], rows[:, 7], rows[:, 8])
    return PairRun(t_agg if met else None, traj, int(steps), None if met else final_sep)


def pairs(case, table):
    """Runs every row of table on the base case, in parallel, as `sonodem pairs` does.

    table: a DataFrame or a dict of columns: f_hz, r_um, theta_deg (required) and qp (optional,
    NaN = the base case's) override acoustic.frequency, pair.separation and pair.angle; other
    columns are copied. Returns the table with t_agg_ms (NaN when not agglomerated, rounded to
    4 decimals as in the CLI's CSV) and agglomerated (bool) added.
    """
    import pandas as pd
    frame, header, rows = to_text(table)
    out_header, out_rows = _sonodem.pairs(case, header, rows, "table")
    out = frame.reset_index(drop=True).copy()
    t_col, a_col = out_header.index("t_agg_ms"), out_header.index("agglomerated")
    out["t_agg_ms"] = numeric([r[t_col] for r in out_rows])
    out["agglomerated"] = pd.Series([r[a_col] == "true" for r in out_rows], dtype=bool)
    out.index = frame.index
    return out
