#!/usr/bin/python3
"""Bode plots of taxi frequency responses, and time histories of taxi runs.

    taxi_plot.py RESULT.h5 [--measured MEASURED.h5 [--test ID]] [--channels a,b] -o FIG.png

A `taxi-result` of kind "time" (taxi run) is drawn as time histories: the ground under each
tyre, the strut strokes, the tyre forces and a few accelerations (--channels chooses them, one
panel per quantity).

RESULT.h5 is a `taxi-result` file of kind "frf" (docs/results-format.md) or a `taxi-measured`
file: its FRF tests in one Bode grid and each time test as time histories (the runway under the
nose gear or the shaker inputs, strokes and tyre forces from static, accelerations), all in the
one figure; --test picks one test. With --measured, the FRF tests of a taxi-measured file are drawn
over the simulation: the test named by --test, otherwise every FRF test of the result's
configuration. One magnitude (log) / phase pair per channel; simulated solid, measured dashed with
markers. The bands a harmonic balance recorded in its settings are shaded: where a tyre leaves the
ground over part of the cycle (orange) and where the fixed point did not converge (red). Exit status 2 for a missing file, an unknown format or a bad option.

Needs numpy, h5py and matplotlib (Debian: python3-numpy python3-h5py python3-matplotlib).
"""
import argparse
import functools
import math
import os
import sys

import taxi_plot_common as common
from taxi_plot_common import as_text, attr_number, attr_text, np, plt, pretty_unit
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

PROG = "taxi_plot.py"
fail = functools.partial(common.fail, prog=PROG)
h5py = common.import_h5py()

# Unit of each channel quantity of taxi-measured (spec/measured-data.md), as an FRF per metre of
# shaker displacement.
QUANTITY_FRF_UNIT = {
    "acc_z": "m/s^2/m",
    "axle_acc_z": "m/s^2/m",
    "disp_z": "m/m",
    "strut_stroke": "m/m",
    "tyre_force": "N/m",
    "strut_force": "N/m",
}


# ---- reading ---------------------------------------------------------------------------------

def as_complex(dataset, path, n):
    data = np.asarray(dataset[()], dtype=float)
    if data.shape != (n, 2):
        fail(f"{path}: {dataset.name}: shape {data.shape}, expected ({n}, 2)")
    return data[:, 0] + 1j * data[:, 1]


class Series:
    """One set of FRF curves sharing a frequency axis: a simulation or one measured test."""

    def __init__(self, label, freq, measured):
        self.label = label
        self.freq = freq
        self.measured = measured
        self.channels = {}  # name -> complex array, in file order
        self.units = {}     # name -> unit text
        self.shaded = []    # (label, color, [(f_lo, f_hi), ...]): frequency bands to shade
        self.unstable = None  # bool array per line (multi-harmonic balance /lines/stability != 0)
        self.harmonics = None  # H per line (multi-harmonic balance /lines/harmonics)


# The bands `taxi frf` records for a harmonic balance (docs/results-format.md): where a tyre
# leaves the ground (the first harmonic is approximate) and where the fixed point did not converge.
HB_BANDS = (("harmonic_balance_contact_lost", "tyre off the ground over part of the cycle", "tab:orange"),
            ("harmonic_balance_unconverged", "harmonic balance not converged", "tab:red"),
            ("multi_harmonic_contact_lost", "tyre off the ground over part of the cycle", "tab:orange"),
            ("multi_harmonic_several_solutions", "several periodic solutions (folds)", "tab:purple"),
            ("multi_harmonic_unstable", "no stable periodic solution", "tab:red"),
            ("multi_harmonic_unconverged", "balance not converged", "tab:gray"),
            ("multi_harmonic_in_time", "balance not converged: stepped sine in time", "tab:cyan"))


def parse_bands(text):
    """'4-4.3, 4.7-5.55 Hz (...)' -> [(4.0, 4.3), (4.7, 5.55)]; [] for anything else."""
    head = text.split(" Hz", 1)[0]
    bands = []
    for part in head.split(","):
        bounds = part.strip().split("-")
        try:
            values = [float(b) for b in bounds]
        except ValueError:
            return []
        if len(values) == 1:
            values = values * 2
        if len(values) != 2:
            return []
        bands.append((values[0], values[1]))
    return bands


def open_h5(path):
    if not os.path.exists(path):
        fail(f"no such file: {path}")
    if os.path.isdir(path):
        fail(f"{path}: is a directory")
    try:
        return h5py.File(path, "r")
    except OSError as exc:
        fail(f"{path}: not a readable HDF5 file ({exc})")


def file_format(h5, path):
    fmt = attr_text(h5, "format")
    if fmt is None:
        fail(f"{path}: no 'format' attribute: not a taxi-result or taxi-measured file")
    if fmt not in ("taxi-result", "taxi-measured"):
        fail(f"{path}: unknown format '{fmt}' (expected taxi-result or taxi-measured)")
    version = attr_number(h5, "version")
    if version != 1:
        fail(f"{path}: {fmt} version {version} is not supported (this tool reads version 1)")
    return fmt


def read_result(h5, path):
    kind = attr_text(h5, "kind")
    if kind != "frf":
        fail(f"{path}: taxi-result of kind '{kind}': only 'frf' results can be plotted")
    try:
        freq = np.asarray(h5["freq_hz"][()], dtype=float)
        series = Series("simulated (taxi)", freq, measured=False)
        for name, dset in h5["channels"].items():
            series.channels[name] = as_complex(dset, path, freq.size)
            series.units[name] = attr_text(dset, "unit", "")
        settings = h5["settings"] if "settings" in h5 else None
        if "lines" in h5:
            lines = h5["lines"]
            if "stability" in lines and lines["stability"].shape == (freq.size,):
                stability = np.asarray(lines["stability"][()], dtype=float)
                series.unstable = stability > 0
            if "harmonics" in lines and lines["harmonics"].shape == (freq.size,):
                series.harmonics = np.asarray(lines["harmonics"][()], dtype=float)
    except KeyError as exc:
        fail(f"{path}: malformed taxi-result file: {exc}")
    info = {
        "case_name": attr_text(h5, "case_name", "?"),
        "configuration": attr_text(h5, "configuration", "?"),
    }
    if settings is not None:
        info["method"] = attr_text(settings, "method")
        info["driven_gears"] = attr_text(settings, "driven_gears")
        info["phases"] = attr_text(settings, "shaker_phase_deg")
        info["amplitude_m"] = attr_number(settings, "shaker_amplitude_m")
        if series.harmonics is not None and series.harmonics.size:
            info["harmonics"] = (int(np.nanmin(series.harmonics)), int(np.nanmax(series.harmonics)))
        for key, label, color in HB_BANDS:
            bands = parse_bands(attr_text(settings, key, ""))
            if bands:
                series.shaded.append((label, color, bands))
    return series, info


def read_measured_tests(h5, path):
    """The FRF tests of a taxi-measured file: list of (id, configuration, Series, attrs)."""
    if "tests" not in h5:
        fail(f"{path}: malformed taxi-measured file: no /tests group")
    tests = []
    for test_id, group in h5["tests"].items():
        if not isinstance(group, h5py.Group) or attr_text(group, "kind") != "frf":
            continue
        try:
            freq = np.asarray(group["freq_hz"][()], dtype=float)
            amplitude = attr_number(group, "shaker_amplitude_m")
            label = f"measured {test_id}"
            if amplitude is not None:
                label += f" ({amplitude * 1e3:g} mm)"
            series = Series(label, freq, measured=True)
            for name, dset in group["channels"].items():
                series.channels[name] = as_complex(dset, path, freq.size)
                series.units[name] = QUANTITY_FRF_UNIT.get(name.rpartition(".")[2], "")
        except KeyError as exc:
            fail(f"{path}: test '{test_id}': malformed: {exc}")
        tests.append((test_id, attr_text(group, "configuration", "?"), series,
                      {"driven_gears": attr_text(group, "driven_gears"),
                       "phases": attr_text(group, "shaker_phase_deg"),
                       "amplitude_m": amplitude,
                       "description": attr_text(group, "description", "")}))
    return tests


# ---- drawing ---------------------------------------------------------------------------------

def draw_channel(ax_mag, ax_phase, name, series_list, colors, logx):
    unit = ""
    n_measured = sum(1 for s in series_list if s.measured)
    i_measured = -1
    for series in series_list:
        if name not in series.channels:
            continue
        h = series.channels[name]
        unit = unit or series.units.get(name, "")
        color = colors[id(series)]
        mag = common.positive_or_nan(np.abs(h))
        if series.measured:
            # About 25 markers per curve, staggered between tests so they do not hide each other.
            i_measured += 1
            every = max(1, int(math.ceil(len(h) / 25)))
            first = (i_measured * every) // max(1, n_measured)
            marks = dict(marker="o", markersize=3.8, markerfacecolor="white", markeredgewidth=1.0)
            ax_mag.plot(series.freq, mag, color=color, linestyle="--", linewidth=1.2,
                        markevery=(first, every), zorder=2, **marks)
            # The phase line has NaN breaks inserted: put its markers on the original samples.
            common.plot_phase(ax_phase, series.freq, h, color=color, linestyle="--", linewidth=1.2, zorder=2)
            ax_phase.plot(series.freq[first::every], np.angle(h, deg=True)[first::every],
                          linestyle="none", color=color, zorder=2, **marks)
        else:
            ax_mag.plot(series.freq, mag, color=color, linewidth=1.7, zorder=3)
            common.plot_phase(ax_phase, series.freq, h, color=color, linewidth=1.7, zorder=3)
            if series.unstable is not None and series.unstable.any():
                # Lines whose periodic solution is unstable: a stepped sine does not settle there.
                ax_mag.plot(series.freq[series.unstable], mag[series.unstable], linestyle="none", marker="x",
                            color="tab:red", markersize=6, zorder=4)

    common.style_bode(ax_mag, ax_phase, name, unit)
    if logx:
        ax_mag.set_xscale("log")


def grid_shape(n):
    ncols = 1 if n <= 2 else 2 if n <= 8 else 3 if n <= 15 else 4
    return int(math.ceil(n / ncols)), ncols


def frf_figure_size(n_channels):
    """(width, height) in inches of the Bode grid of n channels."""
    nrows, ncols = grid_shape(n_channels)
    return (8.6 if ncols == 1 else 6.0 * ncols), 4.3 * nrows + 1.15


def make_figure(channels, series_list, title, subtitle, logx, fig=None):
    """The Bode grid of the channels; in fig (a subfigure of frf_figure_size's height) if given."""
    nrows, ncols = grid_shape(len(channels))
    width, height = frf_figure_size(len(channels))
    header = 1.15
    if fig is None:
        fig = plt.figure(figsize=(width, height))
    outer = fig.add_gridspec(nrows, ncols, left=0.09 if ncols == 1 else 0.07, right=0.98,
                             bottom=0.45 / height + 0.03, top=1.0 - header / height,
                             hspace=0.30, wspace=0.26)
    palette = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    colors = {id(s): palette[i % len(palette)] for i, s in enumerate(series_list)}
    fmin = min(float(np.nanmin(s.freq)) for s in series_list if s.freq.size)
    fmax = max(float(np.nanmax(s.freq)) for s in series_list if s.freq.size)
    shaded = [band for s in series_list for band in s.shaded]
    # Half a line either side, so that a single flagged line shows as a band.
    half_line = min((float(np.min(np.diff(s.freq))) for s in series_list if s.freq.size > 1), default=0.0) / 2
    for i, name in enumerate(channels):
        ax_mag, ax_phase = common.bode_axes(fig, outer[i // ncols, i % ncols])
        draw_channel(ax_mag, ax_phase, name, series_list, colors, logx)
        for _, color, bands in shaded:
            for f_lo, f_hi in bands:
                for ax in (ax_mag, ax_phase):
                    ax.axvspan(f_lo - half_line, f_hi + half_line, color=color, alpha=0.13, linewidth=0)
        if fmax > fmin:
            ax_mag.set_xlim(fmin, fmax)

    fig.suptitle(title, fontsize=13, fontweight="bold", y=1.0 - 0.22 / height)
    if subtitle:
        fig.text(0.5, 1.0 - 0.5 / height, subtitle, ha="center", va="center", fontsize=9,
                 color="0.3")
    handles = []
    for s in series_list:
        if s.measured:
            handles.append(Line2D([], [], color=colors[id(s)], linestyle="--", marker="o",
                                  markersize=4, markerfacecolor="white", label=s.label))
        else:
            handles.append(Line2D([], [], color=colors[id(s)], linewidth=1.8, label=s.label))
    for label, color, _ in shaded:
        handles.append(Patch(facecolor=color, alpha=0.25, edgecolor="none", label=label))
    fig.legend(handles=handles, loc="center", ncol=min(len(handles), 4), fontsize=9,
               frameon=False, bbox_to_anchor=(0.5, 1.0 - 0.82 / height))
    return fig


def describe_excitation(info):
    parts = []
    if info.get("driven_gears"):
        gears = [g.strip() for g in info["driven_gears"].split(",")]
        phases = [p.strip() for p in (info.get("phases") or "").split(",")]
        if len(phases) == len(gears):
            parts.append("driven: " + ", ".join(f"{g} {p}°" for g, p in zip(gears, phases)))
        else:
            parts.append("driven: " + ", ".join(gears))
    if info.get("amplitude_m") is not None:
        parts.append(f"amplitude {info['amplitude_m'] * 1e3:g} mm")
    if info.get("method"):
        parts.append(f"method {info['method']}")
    if info.get("harmonics"):
        lo, hi = info["harmonics"]
        parts.append(f"H {lo}" if lo == hi else f"H {lo}-{hi}")
    return "   ·   ".join(parts)


# ---- time histories (taxi-result kind "time", taxi-measured time tests) ---------------------

# Points whose accelerations are drawn by default, in this order of preference.
PREFERRED_ACC_POINTS = ("cg", "cockpit", "pilot", "nose_tip", "left_wingtip", "right_wingtip", "tail")

# Panel (axis label) and scale from SI of each channel quantity; channels are minus static.
TIME_QUANTITY_PANEL = {
    "acc_z": ("acceleration [m/s²]", 1.0),
    "axle_acc_z": ("acceleration [m/s²]", 1.0),
    "disp_z": ("displacement from static [mm]", 1e3),
    "strut_stroke": ("strut stroke from static [mm]", 1e3),
    "tyre_force": ("tyre force from static [kN]", 1e-3),
    "strut_force": ("strut force from static [kN]", 1e-3),
}


class TimeHistories:
    """One run or time test, ready to draw: times, gear names (colours) and panels, each an axis
    label and {curve name: values}."""

    def __init__(self, t, gears, panels, title, subtitle):
        self.t = t
        self.gears = gears
        self.panels = panels
        self.title = title
        self.subtitle = subtitle

    def height(self):
        return 2.35 * len(self.panels) + 1.0


def read_group_series(h5, group, path, n):
    """{name: values} of a group of [N] datasets, in file order (empty if the group is missing)."""
    out = {}
    if group not in h5:
        return out
    for name, dset in h5[group].items():
        values = np.asarray(dset[()], dtype=float)
        if values.shape != (n,):
            fail(f"{path}: {dset.name}: shape {values.shape}, expected ({n},)")
        out[name] = values
    return out


def default_accelerations(channels):
    acc = [c for c in channels if c.endswith(".acc_z")]
    chosen = [f"{p}.acc_z" for p in PREFERRED_ACC_POINTS if f"{p}.acc_z" in acc]
    chosen += [c for c in acc if c not in chosen]
    return chosen[:4]


def parse_channels(option):
    return [c.strip() for c in option.split(",") if c.strip()] if option else None


def time_panels(gears, ground, ground_label, states, channels, units, chosen):
    """The panels of a time history: the ground, the strut strokes (absolute gear states when
    present, else the channels), the tyre forces, then the chosen channels (default: up to four
    accelerations), one panel per quantity."""
    panels = []
    if ground:
        panels.append((ground_label, {g: v * 1e3 for g, v in ground.items()}))
    strokes = {g: states[f"{g}.stroke"] * 1e3 for g in gears if f"{g}.stroke" in states}
    stroke_label = "strut stroke [mm]"
    if not strokes:
        strokes = {g: channels[f"{g}.strut_stroke"] * 1e3 for g in gears if f"{g}.strut_stroke" in channels}
        stroke_label = "strut stroke from static [mm]"
    if strokes:
        panels.append((stroke_label, strokes))
    forces = {g: channels[f"{g}.tyre_force"] * 1e-3 for g in gears if f"{g}.tyre_force" in channels}
    if forces:
        panels.append(("tyre force from static [kN]", forces))
    grouped = {}  # label -> {channel: values}, in the order of the chosen channels
    for c in (default_accelerations(channels) if chosen is None else [c for c in chosen if c in channels]):
        quantity = c.rpartition(".")[2]
        unit = pretty_unit(units.get(c, ""))
        label, scale = TIME_QUANTITY_PANEL.get(quantity, (f"{quantity} [{unit}]" if unit else quantity, 1.0))
        grouped.setdefault(label, {})[c] = channels[c] * scale
    panels.extend(grouped.items())
    return panels


def check_channels(chosen, available, path):
    missing = [c for c in chosen or [] if c not in available]
    if missing:
        fail(f"{path}: no channel {', '.join(missing)} (channels: {', '.join(available)})")


def read_time_result(h5, path, chosen, title):
    """A taxi-result of kind time as TimeHistories."""
    try:
        t = np.asarray(h5["t_s"][()], dtype=float)
        channels = read_group_series(h5, "channels", path, t.size)
        units = {name: attr_text(dset, "unit", "") for name, dset in h5["channels"].items()}
        states = read_group_series(h5, "gear_states", path, t.size)
        ground = read_group_series(h5, "input/ground", path, t.size)
        inp = h5["input"]
        kind = attr_text(inp, "kind", "?")
        description = attr_text(inp, "description", "")
        speed = attr_number(inp, "speed_mps")
        accel = attr_number(inp, "acceleration_mps2")
    except KeyError as exc:
        fail(f"{path}: malformed taxi-result of kind time: {exc}")
    check_channels(chosen, channels, path)
    gears = list(ground)
    panels = time_panels(gears, ground, "ground under each tyre [mm]", states, channels, units, chosen)
    case = attr_text(h5, "case_name", "?")
    configuration = attr_text(h5, "configuration", "?")
    sub = description
    if kind == "runway" and speed is not None:
        sub += f"   ·   {speed:g} m/s" + (f", {accel:+g} m/s²" if accel else "")
    return TimeHistories(t, gears, panels, title or f"{case} — {configuration} gear, {kind} input", sub)


def read_measured_time_tests(h5, path):
    """The time tests of a taxi-measured file: list of (id, raw test) with t, channels and the
    ground (the shaker inputs, or the runway under the nose gear)."""
    tests = []
    for test_id, group in h5["tests"].items():
        if not isinstance(group, h5py.Group) or attr_text(group, "kind") != "time":
            continue
        try:
            t = np.asarray(group["t_s"][()], dtype=float)
            channels = read_group_series(group, "channels", path, t.size)
            kind = attr_text(group, "input", "?")
            speed = attr_number(group, "speed_mps")
            if kind == "runway":
                x0 = attr_number(group, "nose_gear_start_m", 0.0)
                x = np.asarray(group["profile/x_m"][()], dtype=float)
                z = np.asarray(group["profile/z_m"][()], dtype=float)
                # The nose gear is at x0 + V t (spec/measured-data.md); the other gears' offsets
                # are in the case, not in the file.
                ground = {"nose gear": np.interp(x0 + (speed or 0.0) * t, x, z)}
                ground_label = "runway under the nose gear [mm]"
            else:
                ground = read_group_series(group, "inputs", path, t.size)
                ground_label = "ground under each tyre [mm]"
        except KeyError as exc:
            fail(f"{path}: test '{test_id}': malformed: {exc}")
        sub = attr_text(group, "description", "")
        if kind == "runway" and speed is not None:
            sub += f"   ·   {speed:g} m/s"
        tests.append((test_id, {"t": t, "channels": channels, "ground": ground, "ground_label": ground_label,
                                "configuration": attr_text(group, "configuration", "?"), "input": kind,
                                "subtitle": sub}))
    return tests


def measured_time_histories(aircraft, test_id, test, chosen):
    channels = test["channels"]
    gears = [g for g in test["ground"] if g != "nose gear"]
    for c in channels:
        point, _, quantity = c.rpartition(".")
        if quantity in ("strut_stroke", "tyre_force", "strut_force", "axle_acc_z") and point not in gears:
            gears.append(point)
    panels = time_panels(gears, test["ground"], test["ground_label"], {}, channels, {}, chosen)
    title = f"{aircraft} — measured {test_id}: {test['configuration']} gear, {test['input']} input"
    return TimeHistories(test["t"], gears, panels, title, test["subtitle"])


def draw_time(fig, hist, width, standalone):
    """Stacked time histories, one panel per quantity, sharing the time axis. standalone: fig is
    the whole figure (tight layout); else a subfigure of width x hist.height() inches."""
    height = hist.height()
    n = len(hist.panels)
    if n == 0:
        fail(f"{hist.title}: nothing to plot")
    if standalone:
        axes = fig.subplots(n, 1, sharex=True, squeeze=False)
    else:
        axes = fig.subplots(n, 1, sharex=True, squeeze=False,
                            gridspec_kw=dict(left=0.8 / width, right=1.0 - 0.25 / width, bottom=0.55 / height,
                                             top=1.0 - 0.95 / height, hspace=0.15))
    t = hist.t
    palette = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    gear_color = {g: palette[i % len(palette)] for i, g in enumerate(hist.gears)}
    for ax, (label, curves) in zip(axes[:, 0], hist.panels):
        for i, (name, values) in enumerate(curves.items()):
            color = gear_color.get(name, palette[(i + len(hist.gears)) % len(palette)])
            # Styles alternate so that coincident curves (symmetric mains) stay visible.
            ax.plot(t, values, color=color, linewidth=1.3, label=name, linestyle=("-", "--", "-.", ":")[i % 4])
        ax.set_ylabel(label, fontsize=9)
        ax.grid(True, color="0.85", linewidth=0.7)
        ax.tick_params(labelsize=8)
        ax.legend(fontsize=8, loc="upper right", frameon=False, ncol=min(4, len(curves)))
    axes[-1, 0].set_xlabel("time [s]", fontsize=9)
    axes[-1, 0].set_xlim(t[0], t[-1])
    if standalone:
        fig.suptitle(hist.title, fontsize=12, fontweight="bold")
    else:
        fig.suptitle(hist.title, fontsize=12, fontweight="bold", y=1.0 - 0.3 / height)
    fig.text(0.5, 1.0 - 0.62 / height, hist.subtitle, ha="center", va="center", fontsize=8.5, color="0.3")
    if standalone:
        fig.tight_layout(rect=(0, 0, 1, 1.0 - 0.75 / height))


def time_figure(hist):
    fig = plt.figure(figsize=(9.0, hist.height()))
    draw_time(fig, hist, 9.0, standalone=True)
    return fig


def sections_figure(sections):
    """One figure of stacked sections, each ("frf", make_figure arguments) or ("time",
    TimeHistories): the FRF tests and the time tests of one taxi-measured file."""
    sizes = [frf_figure_size(len(a[0])) if kind == "frf" else (9.0, a.height()) for kind, a in sections]
    width = max(w for w, _ in sizes)
    fig = plt.figure(figsize=(width, sum(h for _, h in sizes)))
    subfigs = fig.subfigures(len(sections), 1, height_ratios=[h for _, h in sizes], squeeze=False)[:, 0]
    for sub, (kind, a) in zip(subfigs, sections):
        if kind == "frf":
            make_figure(*a, fig=sub)
        else:
            draw_time(sub, a, width, standalone=False)
    return fig


# ---- main ------------------------------------------------------------------------------------

# ---- sweep response maps (taxi-sweep, docs/sweep.md) ------------------------------------------

def is_sweep_file(path):
    try:
        with h5py.File(path, "r") as h5:
            return attr_text(h5, "format") == "taxi-sweep"
    except (OSError, ValueError):
        return False


def sweep_parameters(h5, rows, names):
    """The axis labels (name -> label per value), the parameters [rows x names] and the status
    per case of an open taxi-sweep file."""
    cases = h5["cases"]
    labels = {}
    for ds in h5["axes"].values():
        text = as_text(ds.attrs["labels"])
        if text:
            labels[as_text(ds.attrs["name"])] = text.split("\n")
    params = np.asarray(cases["parameters"][:rows], dtype=float).reshape(rows, len(names))
    status = np.asarray(cases["status"][:rows])
    return labels, params, status


def sweep_figure(path, channels_option, title):
    """Peak |channel| over speed; one panel per bump height, one line per combination of the
    other swept parameters (rows: channels)."""
    with open_h5(path) as h5:
        cases = h5["cases"]
        rows = int(cases.attrs["rows"])
        names = as_text(cases.attrs["parameters"]).split("\n")
        channels = as_text(cases.attrs["channels"]).split(",")
        units = as_text(cases.attrs["units"]).split(",")
        labels, params, status = sweep_parameters(h5, rows, names)
        peak = np.asarray(cases["peak"][:rows], dtype=float).reshape(rows, len(channels))
        complete = int(h5.attrs.get("complete", 0)) == 1
        case_count = int(h5.attrs.get("case_count", rows))
    if channels_option:
        chosen = [c.strip() for c in channels_option.split(",") if c.strip()]
        for c in chosen:
            if c not in channels:
                fail(f"{path}: no channel '{c}' (channels: {', '.join(channels)})")
    else:
        chosen = [c for c in channels if c.endswith(".tyre_force")] or channels[:1]
    if "speed_m_per_s" not in names:
        fail(f"{path}: no speed_m_per_s parameter")
    ok = status == 0
    if not ok.any():
        fail(f"{path}: no successful case to plot")
    i_speed = names.index("speed_m_per_s")
    i_height = names.index("profile.height_m") if "profile.height_m" in names else None
    heights = np.unique(params[ok, i_height]) if i_height is not None else [None]
    # The other parameters that vary: one line per combination.
    others = [i for i, n in enumerate(names)
              if i not in (i_speed, i_height) and len(np.unique(params[:, i])) > 1]

    def describe(values):
        parts = []
        for i, v in zip(others, values):
            n = names[i]
            text = labels[n][int(v)] if n in labels else f"{v:g}"
            parts.append(f"{n.replace('profile.', '')}={text}")
        return ", ".join(parts) or "all cases"

    ncol = len(heights)
    fig, axes = plt.subplots(len(chosen), ncol, figsize=(4.2 * ncol + 1.5, 3.2 * len(chosen) + 1.0),
                             squeeze=False, sharex=True)
    for r, ch in enumerate(chosen):
        c = channels.index(ch)
        for k, h in enumerate(heights):
            ax = axes[r][k]
            sel = ok if h is None else ok & (params[:, i_height] == h)
            combos = sorted({tuple(params[j, others]) for j in np.nonzero(sel)[0]})
            for combo in combos:
                m = sel.copy()
                for i, v in zip(others, combo):
                    m &= params[:, i] == v
                order = np.argsort(params[m, i_speed])
                ax.plot(params[m, i_speed][order], np.abs(peak[m, c])[order], marker="o", ms=3,
                        label=describe(combo))
            ax.set_title(ch + ("" if h is None else f" — height {h * 1000:g} mm"), fontsize=9)
            ax.set_xlabel("speed (m/s)")
            ax.set_ylabel(f"peak |{ch.split('.')[-1]}| ({pretty_unit(units[c])})")
            ax.grid(True, alpha=0.3)
            if r == 0 and k == ncol - 1 and len(combos) > 1:
                ax.legend(fontsize=7, loc="best")
    status_text = "" if complete else f" (incomplete: {rows} of {case_count} cases)"
    fig.suptitle((title or f"Sweep {os.path.basename(path)}") + status_text)
    fig.tight_layout()
    return fig


def read_sweep_columns(path):
    """The per-case columns --map can draw: the ride and loads columns (v3 files) and each
    channel's <channel>.peak (largest |value|) and <channel>.rms; with the parameters."""
    with open_h5(path) as h5:
        cases = h5["cases"]
        rows = int(cases.attrs["rows"])
        names = as_text(cases.attrs["parameters"]).split("\n")
        labels, params, status = sweep_parameters(h5, rows, names)
        columns = {}
        ride_names = [c for c in as_text(cases.attrs.get("ride_columns", "")).split(",") if c]
        if ride_names:
            ride = np.asarray(cases["ride"][:rows], dtype=float).reshape(rows, len(ride_names))
            for k, c in enumerate(ride_names):
                columns[c] = ride[:, k]
        channels = [c for c in as_text(cases.attrs["channels"]).split(",") if c]
        peak = np.asarray(cases["peak"][:rows], dtype=float).reshape(rows, len(channels))
        rms = np.asarray(cases["rms"][:rows], dtype=float).reshape(rows, len(channels))
        for k, c in enumerate(channels):
            columns[c + ".peak"] = np.abs(peak[:, k])
            columns[c + ".rms"] = rms[:, k]
        complete = int(h5.attrs.get("complete", 0)) == 1
        case_count = int(h5.attrs.get("case_count", rows))
    return names, labels, params, status, columns, complete, case_count


def cell_edges(values):
    """Edges of the cells centred on sorted values (midpoints; a lone value gets a width)."""
    v = np.asarray(values, dtype=float)
    if len(v) == 1:
        half = 0.05 * abs(v[0]) or 0.5
        return np.array([v[0] - half, v[0] + half])
    mid = 0.5 * (v[1:] + v[:-1])
    return np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])


MAX_MAP_PANELS = 12


def sweep_map_figure(path, column, title):
    """A colour map of one per-case column over speed (x) and profile height (y); one panel per
    combination of the other swept parameters (the first MAX_MAP_PANELS, with a note)."""
    names, labels, params, status, columns, complete, case_count = read_sweep_columns(path)
    if column not in columns:
        ride = [c for c in columns if not (c.endswith(".peak") or c.endswith(".rms"))]
        other = [c for c in columns if c not in ride]
        ride_text = ", ".join(ride) or "none (a file written before them)"
        fail(f"{path}: no column '{column}' to map; ride and loads columns: {ride_text}; "
             f"channel columns: {', '.join(other)}")
    for needed in ("speed_m_per_s", "profile.height_m"):
        if needed not in names:
            fail(f"{path}: no {needed} parameter: --map draws over speed and profile height")
    ok = status == 0
    if not ok.any():
        fail(f"{path}: no successful case to map")
    values = np.where(ok, columns[column], np.nan)
    i_speed, i_height = names.index("speed_m_per_s"), names.index("profile.height_m")
    speeds = np.unique(params[:, i_speed])
    heights = np.unique(params[:, i_height])
    others = [i for i, n in enumerate(names)
              if i not in (i_speed, i_height) and len(np.unique(params[:, i])) > 1]
    combos = sorted({tuple(params[j, others]) for j in range(len(params))})
    note = ""
    if len(combos) > MAX_MAP_PANELS:
        note = f" (first {MAX_MAP_PANELS} of {len(combos)} combinations of the other parameters)"
        combos = combos[:MAX_MAP_PANELS]

    def describe(combo):
        parts = []
        for i, v in zip(others, combo):
            n = names[i]
            text = labels[n][int(v)] if n in labels else f"{v:g}"
            parts.append(f"{n.replace('profile.', '')}={text}")
        return ", ".join(parts)

    # One colour scale for every panel, so that panels compare.
    finite = values[np.isfinite(values)]
    vmin, vmax = (float(finite.min()), float(finite.max())) if finite.size else (0.0, 1.0)
    if vmin == vmax:
        vmin, vmax = vmin - 0.5 * (abs(vmin) or 1.0), vmax + 0.5 * (abs(vmax) or 1.0)
    ncol = min(len(combos), 3)
    nrow = (len(combos) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(4.6 * ncol + 1.2, 3.6 * nrow + 1.0), squeeze=False)
    xe, ye = cell_edges(speeds), cell_edges(heights * 1000.0)
    mesh = None
    for k, combo in enumerate(combos):
        ax = axes[k // ncol][k % ncol]
        grid = np.full((len(heights), len(speeds)), np.nan)
        sel = np.ones(len(params), dtype=bool)
        for i, v in zip(others, combo):
            sel &= params[:, i] == v
        for j in np.nonzero(sel)[0]:
            grid[np.searchsorted(heights, params[j, i_height]), np.searchsorted(speeds, params[j, i_speed])] = values[j]
        mesh = ax.pcolormesh(xe, ye, np.ma.masked_invalid(grid), vmin=vmin, vmax=vmax, cmap="viridis")
        if grid.size <= 64:  # small grids: the value in each cell
            for a in range(len(heights)):
                for b in range(len(speeds)):
                    if np.isfinite(grid[a, b]):
                        shade = (grid[a, b] - vmin) / (vmax - vmin)
                        ax.text(speeds[b], heights[a] * 1000.0, f"{grid[a, b]:.4g}", ha="center", va="center",
                                fontsize=7, color="black" if shade > 0.6 else "white")
        if len(speeds) <= 12:  # ticks at the swept values
            ax.set_xticks(speeds)
        if len(heights) <= 12:
            ax.set_yticks(heights * 1000.0)
        ax.set_xlabel("speed (m/s)")
        ax.set_ylabel("profile height (mm)")
        if others:
            ax.set_title(describe(combo), fontsize=9)
    for k in range(len(combos), nrow * ncol):
        axes[k // ncol][k % ncol].set_visible(False)
    fig.colorbar(mesh, ax=axes.ravel().tolist(), label=column + " (blank: NaN or failed)")
    status_text = "" if complete else f" (incomplete: {len(params)} of {case_count} cases)"
    fig.suptitle((title or f"Sweep {os.path.basename(path)}: {column}") + status_text + note, fontsize=10)
    return fig


def main(argv):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("input", help="taxi-result (kind frf or time) or taxi-measured HDF5 file")
    parser.add_argument("--measured", help="taxi-measured file to draw over the simulation")
    parser.add_argument("--test", help="measured test id (default: with --measured, the FRF tests of "
                                       "the result's configuration; a taxi-measured input: every test)")
    parser.add_argument("--channels", help="comma-separated channel names (default: all)")
    parser.add_argument("-o", "--output", required=True, help="output image (PNG, PDF, SVG)")
    parser.add_argument("--title", help="figure title (default: case name and configuration)")
    parser.add_argument("--logx", action="store_true", help="logarithmic frequency axis")
    parser.add_argument("--dpi", type=float, default=110.0, help="resolution (default 110)")
    parser.add_argument("--map", metavar="COLUMN",
                        help="a sweep file: colour map of a per-case column over speed and profile height "
                             "(a ride and loads column such as pilot_peak_g, cg_aw_m_s2, "
                             "nose_gear_tyre_load_factor, or <channel>.peak, <channel>.rms)")
    args = parser.parse_args(argv)
    if is_sweep_file(args.input):
        if args.measured or args.test:
            fail("--measured and --test do not apply to a sweep")
        if args.map:
            if args.channels:
                fail("--map and --channels exclude each other (--map draws one column)")
            return save_figure(sweep_map_figure(args.input, args.map, args.title), args.output, args.dpi)
        return save_figure(sweep_figure(args.input, args.channels, args.title), args.output, args.dpi)
    if args.map:
        fail(f"{args.input}: --map applies to a sweep file (taxi sweep) only")

    chosen_channels = parse_channels(args.channels)
    with open_h5(args.input) as h5:
        if file_format(h5, args.input) == "taxi-result" and attr_text(h5, "kind") == "time":
            if args.measured or args.test:
                fail("--measured and --test apply to FRF results only")
            fig = time_figure(read_time_result(h5, args.input, chosen_channels, args.title))
            return save_figure(fig, args.output, args.dpi)

    series_list = []
    time_tests = []  # the time tests of a taxi-measured main input
    with open_h5(args.input) as h5:
        fmt = file_format(h5, args.input)
        if fmt == "taxi-result":
            sim, info = read_result(h5, args.input)
            series_list.append(sim)
            title = f"{info['case_name']} — {info['configuration']} configuration"
            subtitle = describe_excitation(info)
            configuration = info["configuration"]
        else:
            tests = read_measured_tests(h5, args.input)
            time_tests = read_measured_time_tests(h5, args.input)
            if args.test:
                available = ", ".join([f"{t[0]} (frf)" for t in tests] + [f"{t[0]} (time)" for t in time_tests])
                tests = [t for t in tests if t[0] == args.test]
                time_tests = [t for t in time_tests if t[0] == args.test]
                if not tests and not time_tests:
                    fail(f"{args.input}: no test '{args.test}' (tests: {available or 'none'})")
            if not tests and not time_tests:
                fail(f"{args.input}: no FRF or time test to plot")
            series_list.extend(t[2] for t in tests)
            aircraft = attr_text(h5, "aircraft", "?")
            configs = sorted({t[1] for t in tests})
            title = f"{aircraft} — measured, {' / '.join(configs)} configuration"
            subtitle = describe_excitation(tests[0][3]) if len(tests) == 1 else \
                f"{len(tests)} FRF tests from {os.path.basename(args.input)}"
            configuration = None

    if args.measured:
        if configuration is None:
            fail("--measured needs a taxi-result file as the main input")
        with open_h5(args.measured) as h5:
            if file_format(h5, args.measured) != "taxi-measured":
                fail(f"{args.measured}: is not a taxi-measured file")
            tests = read_measured_tests(h5, args.measured)
        available = ", ".join(f"{t[0]} ({t[1]})" for t in tests) or "none"
        if args.test:
            chosen = [t for t in tests if t[0] == args.test]
            if not chosen:
                fail(f"{args.measured}: no FRF test '{args.test}' (FRF tests: {available})")
        else:
            chosen = [t for t in tests if t[1] == configuration]
            if not chosen:
                fail(f"{args.measured}: no FRF test of configuration '{configuration}' "
                     f"(FRF tests: {available}); choose one with --test")
        series_list.extend(t[2] for t in chosen)
    elif args.test and configuration is not None:
        fail("--test needs --measured")

    # Channels: those of the main input (union over its tests), in file order.
    main_series = [s for s in series_list if not s.measured] or series_list
    all_channels = []
    for s in main_series:
        all_channels.extend(c for c in s.channels if c not in all_channels)
    frf_channels = list(all_channels)
    for _, test in time_tests:
        all_channels.extend(c for c in test["channels"] if c not in all_channels)
    if chosen_channels:
        check_channels(chosen_channels, all_channels, args.input)
        frf_channels = [c for c in chosen_channels if c in frf_channels]
    if not all_channels:
        fail(f"{args.input}: no channels to plot")

    # A taxi-measured file: its FRF tests in one Bode grid, each time test as time histories,
    # all in the one figure.
    sections = []
    if series_list and frf_channels:
        sections.append(("frf", (frf_channels, series_list, title, subtitle, args.logx)))
    for test_id, test in time_tests:
        sections.append(("time", measured_time_histories(aircraft, test_id, test, chosen_channels)))
    if not sections:
        fail(f"{args.input}: no channels to plot")
    if args.title:  # the title of the first section
        kind, a = sections[0]
        if kind == "frf":
            sections[0] = (kind, (a[0], a[1], args.title) + a[3:])
        else:
            a.title = args.title
    if len(sections) > 1:
        fig = sections_figure(sections)
    elif sections[0][0] == "frf":
        fig = make_figure(*sections[0][1])
    else:
        fig = time_figure(sections[0][1])
    return save_figure(fig, args.output, args.dpi)


def save_figure(fig, output, dpi):
    out_dir = os.path.dirname(os.path.abspath(output))
    if not os.path.isdir(out_dir):
        fail(f"{output}: directory {out_dir} does not exist")
    try:
        fig.savefig(output, dpi=dpi)
    except (OSError, ValueError) as exc:
        fail(f"{output}: cannot save the figure: {exc}")
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
