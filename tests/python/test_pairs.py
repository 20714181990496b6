"""sonodem.run_pair and sonodem.pairs against the command line."""
import numpy as np
import pandas as pd
import pytest

import sonodem
from conftest import PAIRS_TOML, TABLE1


def test_run_pair_matches_sonodem_run(cli, tmp_path):
    case = sonodem.Case.load(str(PAIRS_TOML))
    t_agg, traj = sonodem.run_pair(case)
    out = cli("run", PAIRS_TOML, "-o", tmp_path).stdout
    assert f"agglomeration time: {t_agg * 1e3:.3f} ms" in out
    ref = pd.read_csv(tmp_path / "trajectory.csv")
    assert len(traj.t_s) == len(ref)
    np.testing.assert_allclose(traj.t_s, ref["t_s"], rtol=1e-8)
    np.testing.assert_allclose(traj.x2_m[:, 0], ref["x2_m"], rtol=1e-8, atol=1e-15)
    np.testing.assert_allclose(traj.separation_m, ref["separation_m"], rtol=1e-8)
    assert traj.separation_m[0] == pytest.approx(142e-6)
    assert not traj.t_s.flags.writeable


def test_run_pair_that_does_not_meet():
    case = sonodem.Case.load(str(PAIRS_TOML), ["run.t_end=0.002"])
    run = sonodem.run_pair(case)
    assert run.t_agg_s is None
    assert run.final_separation_m > 8e-6
    assert run.trajectory.to_frame()["t_s"].iloc[-1] == pytest.approx(0.002, rel=1e-6)


def test_pairs_is_the_command_lines_table(cli, tmp_path):
    cli("pairs", "--config", PAIRS_TOML, "--table", TABLE1, "--output", tmp_path / "cli.csv")
    ours = sonodem.pairs(sonodem.Case.load(str(PAIRS_TOML)), pd.read_csv(TABLE1))
    theirs = pd.read_csv(tmp_path / "cli.csv", float_precision="round_trip")
    pd.testing.assert_frame_equal(ours, theirs, check_exact=True)
    assert ours["agglomerated"].dtype == bool and ours["agglomerated"].all()
    # Row by row it is run_pair, rounded as the CSV is.
    first = ours.iloc[0]
    single = sonodem.Case.load(str(PAIRS_TOML), [f"acoustic.frequency={first.f_hz}", f"pair.separation={first.r_um}e-6",
                                                 f"pair.angle={first.theta_deg}"])
    assert first.t_agg_ms == round(sonodem.run_pair(single).t_agg_s * 1e3, 4)


def test_pairs_takes_a_dict_and_reports_missing_rows():
    case = sonodem.Case.load(str(PAIRS_TOML), ["run.t_end=0.01"])
    out = sonodem.pairs(case, {"f_hz": [700, 700], "r_um": [30.0, 400.0], "theta_deg": [0, 0], "label": ["a", "b"]})
    assert list(out.columns) == ["f_hz", "r_um", "theta_deg", "label", "t_agg_ms", "agglomerated"]
    assert out["agglomerated"].tolist() == [True, False]
    assert np.isnan(out["t_agg_ms"][1])


def test_pairs_errors_name_row_and_column():
    case = sonodem.Case.load(str(PAIRS_TOML))
    with pytest.raises(ValueError, match="missing column 'theta_deg'"):
        sonodem.pairs(case, {"f_hz": [700], "r_um": [100]})
    with pytest.raises(ValueError, match=r"data row 2 \(.*r_um = 1.*\): pair.separation"):
        sonodem.pairs(case, {"f_hz": [700, 700], "r_um": [100, 1], "theta_deg": [0, 0]})


def test_pairs_releases_the_gil():
    import threading
    import time
    case = sonodem.Case.load(str(PAIRS_TOML))
    table = pd.concat([pd.read_csv(TABLE1)] * 3, ignore_index=True)
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.005)
    t = threading.Thread(target=tick)
    t.start()
    start = time.perf_counter()
    sonodem.pairs(case, table)
    end = time.perf_counter()
    done.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    assert end - start > 0.05
    assert len(during) >= 3  # the other thread ran while the rows did
