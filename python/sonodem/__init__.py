"""sonodem: discrete element simulation of acoustic agglomeration, from Python.

The same C++ library, schema and file formats as the `sonodem` command line; units are SI as in
the case keys (`sonodem.keys()`), and times in tables are in ms as in `sonodem pairs`.

    case = sonodem.Case.load("examples/gonzalez2003/pairs.toml")
    t_agg_s, trajectory = sonodem.run_pair(case)
    results = sonodem.pairs(case, pandas.read_csv("examples/gonzalez2003/table1.csv"))
    sim = sonodem.Volume(sonodem.Case.load("examples/flyash/145dB_333_a720.toml")).run(until=0.01)
"""
from ._sonodem import Case, ConfigError, __version__
from ._pair import PairRun, Trajectory, pairs, run_pair
from ._validation import keys, validate
from ._volume import Volume

__all__ = ["Case", "ConfigError", "PairRun", "Trajectory", "Volume", "__version__", "keys", "pairs", "run_pair",
           "validate"]
