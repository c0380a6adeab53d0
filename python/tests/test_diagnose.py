"""taxi.diagnose against `taxi diagnose`: the same diagnosis.json numbers."""
import json

import numpy as np
import pytest

import taxi


@pytest.fixture()
def measured(taxi_cli, cases_dir, tmp_path):
    # "Measured" data made by another path than the one under test: the CLI's FRF of a case
    # file whose tyre is 25 % stiffer (a text edit), written as a taxi-measured file.
    text = (cases_dir / "oscillator_2dof" / "case.toml").read_text()
    stiff = tmp_path / "stiff" / "case.toml"
    stiff.parent.mkdir()
    stiff.write_text(text.replace("stiffness_n_per_m = 1.6e5", "stiffness_n_per_m = 2.0e5"))
    out = tmp_path / "measured.h5"
    taxi_cli("frf", stiff, "--fmin", 0.5, "--fmax", 15, "--df", 0.25, "--as-measured", "-o", out)
    return out


def test_diagnose_equals_cli(taxi_cli, cases_dir, measured, tmp_path):
    case = cases_dir / "oscillator_2dof" / "case.toml"
    taxi_cli("diagnose", "--case", case, "--measured", measured, "--out", tmp_path / "cli", "--no-candidates",
             "--no-plots")
    d = taxi.diagnose(case, measured, tmp_path / "py", candidates=False)
    with open(tmp_path / "py" / "diagnosis.json") as f:
        assert d == json.load(f)
    cli = taxi.read(tmp_path / "cli" / "diagnosis.json")
    assert d["format"] == "taxi-diagnosis" and d["case"] == cli["case"]
    # Everything but the output folder's paths is the CLI's, number for number.
    assert d["discrepancies"] == cli["discrepancies"]
    assert d["error_metric"] == cli["error_metric"] and d["decision"] == cli["decision"]
    assert d["cause"] == cli["cause"] == "none"  # no candidates run
    # The case's tyre is not the measured one: the replay of the case is off somewhere.
    assert max(x["error"] for x in d["discrepancies"]) > 0.0
    m = taxi.read(measured)
    assert m.tests[0]["kind"] == "frf"
    assert np.iscomplexobj(m.tests[0]["H"])


def test_diagnose_bad_measured_file_names_it(cases_dir, tmp_path):
    missing = tmp_path / "nothing.h5"
    with pytest.raises((RuntimeError, ValueError), match="nothing.h5"):
        taxi.diagnose(cases_dir / "oscillator_2dof", missing, tmp_path / "out", candidates=False)


def test_diagnose_named_candidates_equal_cli(taxi_cli, cases_dir, measured, tmp_path):
    # A list of names fits only those, as `taxi diagnose --candidates`.
    case = cases_dir / "oscillator_2dof" / "case.toml"
    names = ["gear_asymmetry", "tyre_stiffening"]
    taxi_cli("diagnose", "--case", case, "--measured", measured, "--out", tmp_path / "cli", "--candidates",
             ",".join(names), "--no-plots", "--max-causes", 1)
    d = taxi.diagnose(case, measured, tmp_path / "py", candidates=names)
    cli = taxi.read(tmp_path / "cli" / "diagnosis.json")
    fitted = sorted(c["cause"] for c in d["candidates"])
    assert fitted == sorted(c["cause"] for c in cli["candidates"])
    assert set(fitted) <= set(names) and "tyre_stiffening" in fitted
    with pytest.raises(ValueError, match="no candidate 'tyre_stiffnes'.*gear_asymmetry"):
        taxi.diagnose(case, measured, tmp_path / "bad", candidates=["tyre_stiffnes"])
    with pytest.raises(ValueError, match="list of candidate names"):
        taxi.diagnose(case, measured, tmp_path / "bad", candidates="tyre_stiffening")
