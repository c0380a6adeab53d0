"""Result classes around the dicts of the extension, and the solver calls that make them."""
import json

from . import _taxi


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pandas is optional (Debian python3-pandas)
        raise ImportError("to_pandas() needs pandas (apt-get install python3-pandas)") from e
    return pandas


class _Result:
    """Attribute access to the fields of a result dict (``r.freq_hz`` as ``r["freq_hz"]``)."""

    def __init__(self, data):
        self._data = data

    def __getattr__(self, name):
        try:
            return self._data[name]
        except KeyError:
            raise AttributeError(f"{type(self).__name__} has no field {name!r} "
                                 f"(fields: {', '.join(self._data)})") from None

    def __getitem__(self, name):
        return self._data[name]

    def keys(self):
        return self._data.keys()

    def __repr__(self):
        return f"<taxi.{type(self).__name__}: {', '.join(self._data)}>"


class FrfResult(_Result):
    """A frequency response: ``freq_hz`` [freq], ``H`` complex [channel, freq] per metre of
    shaker amplitude, ``channels``, ``units``, ``method``, ``lines`` (per-line data of the
    multi-harmonic balance: {name: {"unit", "values"}})."""

    def channel(self, name):
        """The complex FRF of one channel, by name."""
        return self.H[self.channels.index(name)]

    def to_pandas(self):
        """A DataFrame indexed by frequency, one complex column per channel."""
        pd = _pandas()
        return pd.DataFrame({c: self.H[i] for i, c in enumerate(self.channels)},
                            index=pd.Index(self.freq_hz, name="freq_hz"))


class TimeResult(_Result):
    """A time response: ``t_s`` [sample], ``values`` [channel, sample] (forces and strokes
    minus static), ``channels``, ``units``, ``gear_states`` and ``energy`` ({name: array}),
    ``stats`` (integrator counters)."""

    def channel(self, name):
        return self.values[self.channels.index(name)]

    def to_pandas(self):
        """A DataFrame indexed by time, one column per channel."""
        pd = _pandas()
        return pd.DataFrame({c: self.values[i] for i, c in enumerate(self.channels)},
                            index=pd.Index(self.t_s, name="t_s"))


class Comparison(_Result):
    """Locked against unlocked (``taxi compare``): ``locked``, ``unlocked`` (FrfResult or
    TimeResult), ``difference`` (unlocked - locked), ``peaks`` and ``modes`` (dicts of arrays)."""

    def __init__(self, data):
        cls = FrfResult if data["kind"] == "frf" else TimeResult
        data = dict(data, locked=cls(data["locked"]), unlocked=cls(data["unlocked"]))
        super().__init__(data)

    def peaks_to_pandas(self):
        return _pandas().DataFrame(self.peaks)


class MeasuredFile(_Result):
    """A taxi-measured file: ``aircraft``, ``description``, ``tests`` (list of dicts: id,
    kind, configuration, channels, and freq_hz + H [channel, freq] or t_s + values)."""

    def test(self, test_id):
        for t in self.tests:
            if t["id"] == test_id:
                return t
        raise KeyError(f"no test {test_id!r} (tests: {', '.join(t['id'] for t in self.tests)})")


class SweepTable(_Result):
    """The summary table of a taxi-sweep file: one row per case in index order (``case_index``,
    ``parameters`` [case, axis], ``status`` 0 ok / 1 failed, ``peak``, ``peak_time_s``,
    ``peak_position_m``, ``rms`` [case, channel] (NaN for failed cases), ``stats``, and the ride
    and loads columns ``ride`` [case, ride column] named by ``ride_columns``: NaN where a case has
    no figure or failed; none in files before taxi-sweep v3)."""

    def to_pandas(self):
        """One row per case: case_index, the parameters, status, then <channel>.peak/.rms..."""
        pd = _pandas()
        cols = {"case_index": self.case_index}
        for j, name in enumerate(self.parameter_names):
            cols[name] = self.parameters[:, j]
        cols["status"] = self.status
        cols["error"] = self.error
        cols["tyre_left_ground"] = self.tyre_left_ground
        cols["duration_s"] = self.duration_s
        for i, ch in enumerate(self.channels):
            for q in ("peak", "peak_time_s", "peak_position_m", "rms"):
                cols[f"{ch}.{q}"] = self[q][:, i]
        for i, name in enumerate(self.ride_columns):
            cols[name] = self.ride[:, i]
        return pd.DataFrame(cols)


def frf(case=None, config="unlocked", drive=None, amplitude=0.01, freq=None, method="auto",
        output=None, phase_deg=None, channels=None, as_measured=False, unconverged="time",
        time_check=0.005):
    """The shaker FRF of `case` (a Case, a path, or None for the built-in YF-16), as ``taxi
    frf`` computes it. freq: frequencies in Hz (default the CLI's 0.5:0.05:20); drive: gear
    points (default every gear); method as ``taxi frf --method`` (auto, pole-residue, direct,
    multi-harmonic-balance, harmonic-balance, stepped-sine: in time, the accurate FRF with strut
    friction sticking at small amplitude). unconverged as ``taxi frf --unconverged``: "time"
    measures the lines the multi-harmonic balance does not converge on in time (stepped sine;
    ``lines["measured_in_time"]``), "keep" leaves its last iterate. time_check as ``taxi frf
    --time-check``: with strut friction, the converged lines whose response 3 periods in time
    from the balance's state is off the balance by more than this (|ln ratio|) are measured in
    time too (``lines["time_check"]``; 0: no check). output: also write the taxi-result file (or,
    with as_measured=True, a taxi-measured file)."""
    return FrfResult(_taxi._frf(case, config=config, drive=drive, phase_deg=phase_deg,
                                amplitude=amplitude, freq=freq, channels=channels, method=method,
                                output=None if output is None else str(output),
                                as_measured=as_measured, unconverged=unconverged, time_check=time_check))


def run(case=None, profile="repair-mat", speed=25.0, accel=0.0, start=0.0, duration=None,
        config="unlocked", rate=1000.0, rtol=1e-6, atol=1e-9, footprint=0.0, shaker=False,
        channels=None, friction="karnopp", output=None, as_measured=None):
    """A time run as ``taxi run`` makes it: over a runway profile SPEC (``taxi run --help``
    lists them, e.g. "repair-mat + roughness:phi0=1e-6") at `speed` m/s, or on the case's
    shakers (shaker=True). duration: default until every gear is past a finite profile + 3 s.
    output / as_measured: also write the taxi-result / taxi-measured file."""
    return TimeResult(_taxi._run(case, profile=profile, speed=speed, accel=accel, start=start,
                                 duration=duration, config=config, rate=rate, rtol=rtol,
                                 atol=atol, footprint=footprint, shaker=shaker,
                                 channels=channels, friction=friction,
                                 output=None if output is None else str(output),
                                 as_measured=None if as_measured is None else str(as_measured)))


def compare(case=None, drive=None, amplitude=0.01, freq=None, method="auto", output=None,
            phase_deg=None, channels=None, modes_fmax=0.0, profile=None, speed=10.0, start=0.0,
            duration=0.0, rate=500.0, footprint=0.0):
    """Locked against unlocked as ``taxi compare``: the shaker FRF (default), or with `profile`
    a run over that runway at constant `speed`. output: also write the compare file."""
    return Comparison(_taxi._compare(case, drive=drive, phase_deg=phase_deg, amplitude=amplitude,
                                     freq=freq, channels=channels, method=method,
                                     modes_fmax=modes_fmax, profile=profile, speed=speed,
                                     start=start, duration=duration, rate=rate,
                                     footprint=footprint,
                                     output=None if output is None else str(output)))


def sweep(spec, output, threads=1, overwrite=False, csv=None, progress=False):
    """Runs the sweep spec (TOML, docs/sweep.md) as ``taxi sweep SPEC -o OUTPUT --threads N``
    (resuming from OUTPUT.journal like the CLI) and returns its summary (cases run, failed,
    complete, wall time). Read the results with taxi.read(output)."""
    return _taxi._sweep(str(spec), str(output), threads=threads, overwrite=overwrite,
                        csv=None if csv is None else str(csv), progress=progress)


def diagnose(case, measured, out, method="auto", candidates=True, plots=False,
             candidate_threads=0):
    """The diagnosis chain of ``taxi diagnose CASE MEASURED --out OUT``: writes
    OUT/diagnosis.json, report.md, replay.h5, extended_case/ (plots=True: plots/ too) and
    returns diagnosis.json as a dict. candidates=False: the baseline replay and scores only;
    a list of names (``["gear_asymmetry", "missing_mode"]``): only those, as ``--candidates``."""
    text = _taxi._diagnose(case, str(measured), str(out), method=method, candidates=candidates,
                           plots=plots, candidate_threads=candidate_threads)
    return json.loads(text)
