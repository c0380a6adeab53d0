"""taxi.sweep against `taxi sweep`, and the sweep readers against the CSV the CLI exports."""
import csv

import numpy as np
import pytest

import taxi

SPEC = """\
[case]
file = "{case}"
[case.parameters]
"gear[1].tyre.stiffness_n_per_m" = [1.2e5, 1.6e5]

[profile]
kind = "step"
start_m = 1.0
height_m = [0.01, 0.02, 0.03]

[run]
speed_m_per_s = [5.0, 10.0]
duration_s = 0.5
output_rate_hz = 200.0
histories = true
"""


@pytest.fixture()
def spec(cases_dir, tmp_path):
    p = tmp_path / "spec.toml"
    p.write_text(SPEC.format(case=cases_dir / "oscillator_2dof" / "case.toml"))
    return p


def test_sweep_equals_cli(taxi_cli, spec, tmp_path):
    cli_out, cli_csv = tmp_path / "cli.h5", tmp_path / "cli.csv"
    taxi_cli("sweep", spec, "-o", cli_out, "--csv", cli_csv, "-q")
    py_out = tmp_path / "py.h5"
    s = taxi.sweep(spec, py_out, threads=2)
    assert s["complete"] and s["case_count"] == 12 and s["failed_now"] == 0
    a, b = taxi.read(py_out), taxi.read(cli_out)
    assert isinstance(a, taxi.SweepTable)
    assert a.channels == b.channels and a.parameter_names == b.parameter_names
    np.testing.assert_array_equal(a.case_index, np.arange(12))
    for field in ("parameters", "peak", "peak_time_s", "peak_position_m", "rms", "duration_s", "stats"):
        np.testing.assert_array_equal(a[field], b[field], err_msg=field)
    # The ride and loads columns (NaN where a case has no figure: equal NaN positions pass).
    assert a.ride_columns == b.ride_columns and "cg_peak_g" in b.ride_columns
    assert b.ride.shape == (12, len(b.ride_columns))
    np.testing.assert_array_equal(a.ride, b.ride)
    # One case's history, the same in both files; its peak is the table's peak.
    h = taxi.read_sweep_history(cli_out, 7)
    np.testing.assert_array_equal(h["values"], taxi.read_sweep_history(py_out, 7)["values"])
    assert h["values"].shape == (len(b.channels), len(h["t_s"]))
    i = int(np.argmax(np.abs(h["values"][0])))
    assert h["values"][0, i] == b.peak[7, 0]
    # The table against the CLI's CSV (written by the C++ CSV export, shortest round-trip digits).
    with open(cli_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 12
    for k, row in enumerate(rows):
        assert int(row["case_index"]) == b.case_index[k]
        for j, ch in enumerate(b.channels):
            assert float(row[f"{ch}.peak"]) == b.peak[k, j]
            assert float(row[f"{ch}.rms"]) == b.rms[k, j]
        for j, name in enumerate(b.ride_columns):
            np.testing.assert_array_equal(float(row[name]), b.ride[k, j], err_msg=name)


def test_sweep_table_to_pandas(spec, tmp_path):
    pd = pytest.importorskip("pandas")  # optional dependency: the frame only where pandas is installed
    out = tmp_path / "s.h5"
    taxi.sweep(spec, out)
    t = taxi.read(out)
    df = t.to_pandas()
    assert isinstance(df, pd.DataFrame) and len(df) == 12
    np.testing.assert_array_equal(df[f"{t.channels[0]}.peak"].to_numpy(), t.peak[:, 0])
    np.testing.assert_array_equal(df["cg_peak_g"].to_numpy(), t.ride[:, t.ride_columns.index("cg_peak_g")])


def test_sweep_errors_name_the_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[case]\nbuiltin = \"yf16\"\n[run]\nspeed_m_per_s = 5.0\nbogus = 1\n")
    with pytest.raises((RuntimeError, ValueError), match="bogus"):
        taxi.sweep(bad, tmp_path / "o.h5")
