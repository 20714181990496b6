"""Table 1 from Python (`sonodem validate`) and the list of case keys (`sonodem keys`)."""
import os
from pathlib import Path

from . import _sonodem
from ._tables import numeric, to_text

DATA = Path(__file__).resolve().parent / "data"


def keys():
    """Every case key with its type, unit, default, accepted values and meaning, as a DataFrame."""
    import pandas as pd
    return pd.DataFrame(_sonodem.schema())


def validate(case=None, table=None):
    """The two-particle experiment of Table 1: Orth+AWK in both tangential conventions and
    Orth+AWK+MPRE (the viscous mutual radiation pressure), as `sonodem validate` runs them.

    case: a Case or a case file (default: the repository's examples/gonzalez2003/pairs.toml);
    table: a DataFrame or a CSV file (default: examples/gonzalez2003/table1.csv). Returns the
    table with t_sonodem_paper_ms, t_sonodem_oseen_ms and t_sonodem_mpre_ms (NaN = not
    agglomerated by run.t_end), the columns of validation.csv written by `sonodem validate`.
    """
    if case is None:
        case = DATA / "pairs.toml"
    if isinstance(case, (str, os.PathLike)):
        case = _sonodem.Case.load(str(case))
    import pandas as pd
    source = "table"
    if table is None:
        table = DATA / "table1.csv"
    if isinstance(table, (str, os.PathLike)):
        source = str(table)
        table = pd.read_csv(table)
    frame, header, rows = to_text(table)
    out_header, out_rows = _sonodem.validation(case, header, rows, source)
    out = frame.reset_index(drop=True).copy()
    for k, name in enumerate(out_header[len(header):], start=len(header)):
        out[name] = numeric([r[k] for r in out_rows])
    return out
