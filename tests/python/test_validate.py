"""sonodem.validate(): the table of `sonodem validate`."""
import pandas as pd

import sonodem
from conftest import PAIRS_TOML, TABLE1


def test_validate_is_the_command_lines_table(cli, tmp_path):
    ours = sonodem.validate()
    cli("validate", "--no-plots", "-o", tmp_path, "--case", PAIRS_TOML, "--table", TABLE1)
    theirs = pd.read_csv(tmp_path / "validation.csv", float_precision="round_trip")
    pd.testing.assert_frame_equal(ours, theirs, check_exact=True)
    assert {"t_sonodem_paper_ms", "t_sonodem_oseen_ms", "t_sonodem_mpre_ms"} <= set(ours.columns)
    assert len(ours) == len(pd.read_csv(TABLE1))


def test_validate_takes_a_case_and_a_frame():
    table = pd.read_csv(TABLE1).head(3)
    out = sonodem.validate(sonodem.Case.load(str(PAIRS_TOML)), table)
    assert len(out) == 3
    # The paper convention reproduces docs/model.md's own times (t_spec_ms, 2 decimals) on these rows.
    assert ((out["t_sonodem_paper_ms"] - out["t_spec_ms"]).abs() < 0.01 * out["t_spec_ms"]).all()
    assert (out["t_sonodem_oseen_ms"] != out["t_sonodem_paper_ms"]).any()
    # the third experiment: the viscous radiation pressure reproduces t_spec_mpre_ms
    assert ((out["t_sonodem_mpre_ms"] - out["t_spec_mpre_ms"]).abs() < 0.05 * out["t_spec_mpre_ms"]).all()
