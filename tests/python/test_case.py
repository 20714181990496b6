"""sonodem.Case: the command line's schema, defaults, types and messages."""
import copy
import pickle
import subprocess

import pytest

import sonodem
from conftest import PAIRS_TOML


def test_version_is_the_programs(cli):
    assert cli("--version").stdout.strip() == f"sonodem {sonodem.__version__}"


def test_load_matches_the_file():
    case = sonodem.Case.load(PAIRS_TOML)  # a str or a pathlib.Path
    assert case == sonodem.Case.load(str(PAIRS_TOML))
    assert case.type == "pair"
    assert case["acoustic.frequency"] == 700.0
    assert case["acoustic.u0"] == 0.44
    assert case.get("acoustic.spl") is None
    assert case.dt == pytest.approx(1 / (700 * 250))


def test_nested_and_dotted_dicts_give_the_same_case():
    nested = sonodem.Case({"acoustic": {"frequency": 2000, "spl": 140}, "pair": {"angle": 30}})
    dotted = sonodem.Case({"acoustic.frequency": 2000, "acoustic.spl": 140, "pair.angle": 30})
    assert nested == dotted
    assert nested.to_dict()["acoustic"]["frequency"] == 2000.0
    assert dotted.to_dict(flat=True)["pair.angle"] == 30.0


def test_defaults_are_the_schemas():
    case = sonodem.Case({"acoustic.spl": 140})
    keys = sonodem.keys().set_index("key")
    assert len(keys) > 30
    for key, row in keys.iterrows():
        if row["default"]:
            assert sonodem.Case({"acoustic.spl": 140, key: case[key]})[key] == case[key]
    assert keys.loc["integrator.steps_per_period", "default"] == str(case["integrator.steps_per_period"])


def test_round_trip_through_dict_toml_and_pickle(tmp_path):
    case = sonodem.Case.load(str(PAIRS_TOML), ["wake.tangential=oseen"])
    assert sonodem.Case(case.to_dict()) == case
    (tmp_path / "c.toml").write_text(case.to_toml())
    assert sonodem.Case.load(str(tmp_path / "c.toml")) == case
    assert pickle.loads(pickle.dumps(case)) == case
    assert copy.deepcopy(case) == case


def test_set_validates_and_keeps_the_case_on_error():
    case = sonodem.Case.load(str(PAIRS_TOML))
    case.set("acoustic.frequency", 2000)
    assert case["acoustic.frequency"] == 2000.0
    with pytest.raises(ValueError, match="acoustic.spl = 140 and acoustic.u0 = 0.44 are both given"):
        case.set("acoustic.spl", 140)
    assert case["acoustic.spl"] is None
    case.update({"acoustic.spl": 140, "acoustic.u0": None})
    assert case["acoustic.spl"] == 140.0 and case["acoustic.u0"] is None


@pytest.mark.parametrize("key, value, cli_value", [
    ("acoustic.frequency", -5, "-5"),
    ("acoustic.freq", 700, "700"),
    ("drag.law", "newton", "newton"),
    ("volume.count", 2.5, "2.5"),
])
def test_errors_carry_the_command_lines_message(cli, key, value, cli_value):
    with pytest.raises(sonodem.ConfigError) as err:
        sonodem.Case.load(str(PAIRS_TOML)).set(key, value)
    assert isinstance(err.value, ValueError)
    res = cli("run", PAIRS_TOML, "--set", f"{key}={cli_value}", check=False)
    assert res.returncode == 2
    message = res.stderr.strip().removeprefix("sonodem: error: ").removeprefix("--set: ")
    if key == "volume.count":  # the CLI parses text; Python gets a float: the same rule, worded for each
        assert "volume.count" in str(err.value) and "expected an integer" in str(err.value)
    else:
        assert str(err.value) == message


def test_types_are_checked():
    case = sonodem.Case.load(str(PAIRS_TOML))
    with pytest.raises(ValueError, match=r"wake.enabled = 1: expected a boolean"):
        case.set("wake.enabled", 1)
    with pytest.raises(ValueError, match=r"pair.angle = \[1\]: expected a number"):
        case.set("pair.angle", [1])
    with pytest.raises(ValueError, match="only an optional key can be unset"):
        case.set("pair.angle", None)


def test_cross_key_validation_and_load_errors(tmp_path):
    with pytest.raises(ValueError, match="neither acoustic.spl nor acoustic.u0 is given"):
        sonodem.Case({})
    with pytest.raises(ValueError, match="cannot open case file"):
        sonodem.Case.load(str(tmp_path / "missing.toml"))
    bad = tmp_path / "bad.toml"
    bad.write_text("[acoustic]\nfrequency = -1\nu0 = 0.4\n")
    with pytest.raises(ValueError, match=r"bad.toml:2: acoustic.frequency = -1 is out of range"):
        sonodem.Case.load(str(bad))


def test_import_needs_no_environment_beyond_the_build_tree():
    out = subprocess.run(["/usr/bin/python3", "-c", "import sonodem, sys; print(sonodem.__version__); "
                          "print('pandas' in sys.modules)"], capture_output=True, text=True, check=True)
    version, pandas_loaded = out.stdout.split()
    assert version == sonodem.__version__
    assert pandas_loaded == "False"  # imported when a table is first made
