"""What the taxi_plot*.py scripts share: the error exit, the plotting imports, text attributes of
HDF5 files, and the Bode panel (magnitude over phase of one channel).

Imported by the scripts next to it (the script's folder is first on sys.path), not run itself.
Importing it selects matplotlib's file-only Agg backend and exits with status 2 when numpy or
matplotlib is missing; h5py is imported by import_h5py(), so taxi_plot_modes.py (JSON input) runs
without it.
"""
import os
import sys


def fail(message, prog=None):
    """'<prog>: error: <message>' on stderr, exit status 2 (a missing file, a bad layout or option).
    prog defaults to the running script's file name."""
    print(f"{prog or os.path.basename(sys.argv[0])}: error: {message}", file=sys.stderr)
    sys.exit(2)


try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as exc:  # pragma: no cover - depends on the installation
    fail(f"{exc}; install numpy and matplotlib (Debian: python3-numpy python3-matplotlib)")


def import_h5py():
    """The h5py module, or exit status 2 with what to install."""
    try:
        import h5py
    except ImportError as exc:  # pragma: no cover - depends on the installation
        fail(f"{exc}; install h5py (Debian: python3-h5py)")
    return h5py


# ---- HDF5 attributes -------------------------------------------------------------------------

def as_text(value):
    """An HDF5 string attribute as str (variable-length UTF-8 or fixed-length ASCII)."""
    if isinstance(value, np.ndarray):
        if value.size != 1:
            raise ValueError("expected a single string")
        value = value.reshape(-1)[0]
    if isinstance(value, (bytes, np.bytes_)):
        return bytes(value).decode("utf-8", "replace")
    return str(value)


def attr_text(obj, name, default=None):
    """The string attribute `name` of an HDF5 object, or default when it has none."""
    if name not in obj.attrs:
        return default
    return as_text(obj.attrs[name])


def attr_number(obj, name, default=None):
    """The single-number attribute `name` as float, or default when missing or not one number."""
    if name not in obj.attrs:
        return default
    value = np.asarray(obj.attrs[name]).reshape(-1)
    return float(value[0]) if value.size == 1 else default


# ---- Bode panels -----------------------------------------------------------------------------

def pretty_unit(unit):
    """'m/s^2/m' -> '(m/s²)/m' for axis labels."""
    if not unit:
        return ""
    unit = unit.replace("^2", "²").replace("^-1", "⁻¹")
    head, sep, tail = unit.rpartition("/")
    if sep and "/" in head:
        unit = f"({head})/{tail}"
    return unit


def wrapped_phase_deg(h):
    """Phase in (-180, 180] with NaN breaks at the wraps, so no vertical lines are drawn.
    Returns the phase and the indices after which a NaN was inserted (for the abscissa)."""
    phase = np.angle(h, deg=True)
    jumps = np.flatnonzero(np.abs(np.diff(phase)) > 180.0)
    return np.insert(phase, jumps + 1, np.nan), jumps


def plot_phase(ax, freq, h, *args, **kwargs):
    """The phase of h over freq, broken at the ±180° wraps (args as for Axes.plot)."""
    phase, jumps = wrapped_phase_deg(h)
    return ax.plot(np.insert(np.asarray(freq, dtype=float), jumps + 1, np.nan), phase, *args, **kwargs)


def positive_or_nan(magnitude):
    """|H| for a log axis: zeros and non-finite values as NaN (gaps instead of errors)."""
    return np.where((magnitude > 0) & np.isfinite(magnitude), magnitude, np.nan)


def bode_axes(fig, cell, height_ratios=(2.3, 1.0), hspace=0.07):
    """Magnitude axes over phase axes (shared frequency axis) in one gridspec cell."""
    sub = cell.subgridspec(2, 1, height_ratios=list(height_ratios), hspace=hspace)
    ax_mag = fig.add_subplot(sub[0])
    ax_phase = fig.add_subplot(sub[1], sharex=ax_mag)
    return ax_mag, ax_phase


def style_bode(ax_mag, ax_phase, title, unit, fontsize=9, phase_xlabel=True):
    """The look every Bode panel shares: log magnitude titled by the channel, |H| [unit] and
    phase [°] labels, grids, phase ticks every 90°; no frequency tick labels between the two."""
    ax_mag.set_yscale("log")
    ax_mag.set_title(title, loc="left", fontsize=fontsize + 1, fontweight="bold")
    ax_mag.set_ylabel(f"|H|  [{pretty_unit(unit)}]" if unit else "|H|", fontsize=fontsize)
    ax_mag.grid(True, which="major", color="0.82", linewidth=0.7)
    ax_mag.grid(True, which="minor", color="0.92", linewidth=0.5)
    ax_mag.tick_params(labelbottom=False, labelsize=fontsize - 1)
    ax_phase.set_ylim(-195, 195)
    ax_phase.set_yticks([-180, -90, 0, 90, 180])
    ax_phase.set_ylabel("phase [°]", fontsize=fontsize)
    if phase_xlabel:
        ax_phase.set_xlabel("frequency [Hz]", fontsize=fontsize)
    ax_phase.grid(True, color="0.85", linewidth=0.7)
    ax_phase.tick_params(labelsize=fontsize - 1)

