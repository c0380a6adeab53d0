"""taxi.frf against `taxi frf`: the same options give the same arrays (the same C++ path, so
equal to the last bit), and the file it writes reads back as the CLI's does."""
import h5py
import numpy as np
import pytest

import taxi


def test_frf_equals_cli_file(taxi_cli, cases_dir, tmp_path):
    case = cases_dir / "oscillator_2dof"
    cli_file = tmp_path / "cli.h5"
    taxi_cli("frf", case, "--fmin", 0.5, "--fmax", 12, "--df", 0.5, "-o", cli_file)
    freq = taxi.frequency_grid(0.5, 12.0, 0.5)
    py_file = tmp_path / "py.h5"
    r = taxi.frf(taxi.Case.load(case), freq=freq, output=py_file)
    cli = taxi.read(cli_file)
    assert r.channels == cli.channels and r.units == cli.units
    # At the CLI's 10 mm the quarter car's tyre leaves the ground: "auto" is the multi-harmonic
    # balance, with its per-line data.
    assert r.method == cli.method == "multi-harmonic-balance"
    assert set(r.lines) == set(cli.lines) and "harmonics" in r.lines
    for name in r.lines:
        np.testing.assert_array_equal(r.lines[name]["values"], cli.lines[name]["values"])
    np.testing.assert_array_equal(r.freq_hz, cli.freq_hz)
    np.testing.assert_array_equal(r.H, cli.H)
    assert r.H.dtype == np.complex128 and r.H.shape == (len(r.channels), len(freq))
    again = taxi.read(py_file)
    np.testing.assert_array_equal(again.H, cli.H)
    assert again.metadata["case_name"] == "oscillator_2dof"


def test_reader_matches_hdf5_datasets(taxi_cli, cases_dir, tmp_path):
    # The reader's numbers against the file's datasets read by h5py (another reader).
    out = tmp_path / "f.h5"
    taxi_cli("frf", cases_dir / "oscillator_1dof", "--fmin", 1, "--fmax", 4, "--df", 1, "-o", out)
    r = taxi.read(out)
    with h5py.File(out, "r") as f:
        np.testing.assert_array_equal(r.freq_hz, f["freq_hz"][()])
        for i, ch in enumerate(r.channels):
            d = f["channels"][ch][()]  # [N, 2]: real, imaginary
            np.testing.assert_array_equal(r.H[i].real, d[:, 0])
            np.testing.assert_array_equal(r.H[i].imag, d[:, 1])
            unit = f["channels"][ch].attrs["unit"]
            assert r.units[i] == (unit.decode() if isinstance(unit, bytes) else unit)


def test_frf_of_quarter_car_is_closed_form(cases_dir):
    # Quarter car of cases/oscillator_2dof (its header): base displacement y under the tyre.
    # [-w^2 M + i w C + K] x = [0, k_t] y gives the sprung and wheel displacements per metre;
    # Same equations, solved here by numpy. The case's 250 kg modal mass holds the 40 kg wheel
    # in its locked position (Freymann's M): the sprung mass is 210 kg. At 0.1 mm the tyre
    # stays on the ground at every frequency, so the case is linear ("auto": pole-residue).
    ms, mu, ks, cs, kt = 210.0, 40.0, 1.6e4, 1.0e3, 1.6e5
    freq = np.array([0.7, 1.3, 2.9, 6.1, 10.0, 14.5])
    r = taxi.frf(cases_dir / "oscillator_2dof", freq=freq, amplitude=1e-4, channels=["wheel.strut_stroke"])
    assert r.method == "pole-residue"
    w = 2 * np.pi * freq
    expect = []
    for wk in w:
        a = np.array([[-wk**2 * ms + 1j * wk * cs + ks, -1j * wk * cs - ks],
                      [-1j * wk * cs - ks, -wk**2 * mu + 1j * wk * cs + ks + kt]])
        xs, xu = np.linalg.solve(a, np.array([0.0, kt]))
        expect.append(xu - xs)  # strut compression = wheel travel relative to the airframe
    # Relative 1e-9: the two solve the same 2x2 system in double precision (the pole-residue
    # sum adds round-off of order 1e-12 relative at these well-separated modes).
    np.testing.assert_allclose(r.H[0], np.array(expect), rtol=1e-9)


def test_stepped_sine_equals_cli_file(taxi_cli, cases_dir, tmp_path):
    # The stepped sine in time (the nonlinear FRF a rig measures), as `taxi frf --method
    # stepped-sine` computes it: the same C++ path, so equal arrays.
    case = cases_dir / "oscillator_2dof"
    cli_file = tmp_path / "cli_stepped.h5"
    taxi_cli("frf", case, "--fmin", 2, "--fmax", 4, "--df", 1, "--method", "stepped-sine", "-o", cli_file)
    py_file = tmp_path / "py_stepped.h5"
    r = taxi.frf(case, freq=taxi.frequency_grid(2.0, 4.0, 1.0), method="stepped-sine", output=py_file)
    cli = taxi.read(cli_file)
    assert r.method == cli.method == "stepped-sine"
    np.testing.assert_array_equal(r.H, cli.H)
    # The file says how the gears were modelled in the CLI's words (it once said "linearized").
    with h5py.File(cli_file) as a, h5py.File(py_file) as b:
        model = a["settings"].attrs["gear_model"]
        assert b["settings"].attrs["gear_model"] == model
        assert "integrated in time" in str(model)
        keys = [k for k in a["settings"].attrs if k.startswith("stepped_sine_")]
        assert "stepped_sine_periods_to_steady" in keys
        for k in keys:
            assert b["settings"].attrs[k] == a["settings"].attrs[k], k


def test_bad_options_raise_with_message(cases_dir):
    with pytest.raises(ValueError, match="amplitude must be a positive length"):
        taxi.frf(cases_dir / "oscillator_2dof", amplitude=-1.0, freq=[1.0, 2.0])
    with pytest.raises(ValueError, match="increasing positive frequencies"):
        taxi.frf(cases_dir / "oscillator_2dof", freq=[2.0, 1.0])
    with pytest.raises(RuntimeError, match="no_such_case"):
        taxi.Case.load(cases_dir / "no_such_case" / "case.toml")


def test_unconverged_lines_in_time_as_the_cli(taxi_cli, tmp_path):
    # The shipped YF-16 at 2 mm, 1.75-2 Hz: lines its multi-harmonic balance does not converge on
    # (strut friction). The default measures them in time, as `taxi frf` does; "keep" writes the
    # balance's last iterate. The same C++ path as the CLI: equal arrays.
    args = dict(amplitude=0.002, freq=[1.75, 2.0], channels=["cg.acc_z", "left_main.strut_stroke"])
    py_file = tmp_path / "py.h5"
    timed = taxi.frf(**args, output=py_file)
    kept = taxi.frf(**args, unconverged="keep")
    assert "measured_in_time" in timed.lines and "measured_in_time" not in kept.lines
    flagged = timed.lines["measured_in_time"]["values"] == 1.0
    assert flagged.any(), "the balance converges on these lines now: the test needs others"
    # In time: the lines the balance did not converge on, and (strut friction) the converged lines
    # whose check in time is above time_check (none of these two lines is kept from the balance).
    unconverged = timed.lines["converged"]["values"] == 0.0
    check = timed.lines["time_check"]["values"]
    np.testing.assert_array_equal(check[unconverged], -1.0)
    np.testing.assert_array_equal(flagged, unconverged | (check > 0.005))
    unchecked = taxi.frf(**args, time_check=0.0)
    assert "time_check" not in unchecked.lines
    np.testing.assert_array_equal(unchecked.lines["measured_in_time"]["values"] == 1.0, unconverged)
    assert not np.array_equal(timed.H[:, flagged], kept.H[:, flagged])
    cli_file = tmp_path / "cli.h5"
    taxi_cli("frf", "--amplitude", 0.002, "--fmin", 1.75, "--fmax", 2.0, "--df", 0.25,
             "--channels", "cg.acc_z,left_main.strut_stroke", "-o", cli_file)
    np.testing.assert_array_equal(timed.H, taxi.read(cli_file).H)
    # The file's settings name the same lines in the same words (io/frf_run_settings.hpp): the
    # lines measured in time, those where a strut sticks, H, the gear model.
    with h5py.File(cli_file) as a, h5py.File(py_file) as b:
        keys = [k for k in a["settings"].attrs if k.startswith("multi_harmonic_")]
        assert "multi_harmonic_in_time" in keys and "multi_harmonic_struts_sticking" in keys
        for k in keys + ["gear_model"]:
            assert b["settings"].attrs[k] == a["settings"].attrs[k], k
    with pytest.raises(ValueError, match='unconverged must be "time" or "keep"'):
        taxi.frf(**args, unconverged="sometimes")
    with pytest.raises(ValueError, match="time_check must be a number >= 0"):
        taxi.frf(**args, time_check=-1.0)
