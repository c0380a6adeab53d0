#!/usr/bin/python3
"""Plots of a taxi diagnosis: measured against simulated, with the residual, per test.

    taxi_plot_diagnosis.py --measured MEASURED.h5 --replay REPLAY.h5 --diagnosis diagnosis.json
                           --out-dir DIR [--extended EXTENDED.h5]

MEASURED.h5 is the taxi-measured file that was diagnosed, REPLAY.h5 the replay of every test with
the case as given (written by `taxi diagnose` as DIR/replay.h5 in the same layout), EXTENDED.h5
the replay with the extended case when a cause was found. One PNG per test, DIR/<test id>.png:

  frf  per channel: magnitude (log) and phase of measured (markers) and simulated (line), then
       the residual |ln(H_sim/H_meas)| (the per-line error of diagnosis.json's error_metric) with
       the channel's noise floor as a dashed line; the band holding most of the error is shaded.
  time per channel: measured and simulated histories, then the residual sim - meas; the window
       holding most of the error is shaded.

Prints the path of every PNG written. Exit status 2 for a missing file or a bad layout.
Needs numpy, h5py and matplotlib (Debian: python3-numpy python3-h5py python3-matplotlib).
"""
import argparse
import functools
import json
import math
import os

import taxi_plot_common as common
from taxi_plot_common import as_text, np, plt

PROG = "taxi_plot_diagnosis.py"
COLS = 4  # channels per row of panels
fail = functools.partial(common.fail, prog=PROG)
h5py = common.import_h5py()


def read_tests(path):
    """{test id: {kind, x, channels: {name: complex or real array}}} of a taxi-measured file."""
    if not os.path.exists(path):
        fail(f"no such file: {path}")
    tests = {}
    with h5py.File(path, "r") as f:
        if as_text(f.attrs.get("format", "")) != "taxi-measured":
            fail(f"{path}: not a taxi-measured file")
        for tid, g in f["tests"].items():
            kind = as_text(g.attrs["kind"])
            if kind == "frf":
                x = np.asarray(g["freq_hz"], dtype=float)
                ch = {n: np.asarray(d[:, 0] + 1j * d[:, 1]) for n, d in g["channels"].items()}
            else:
                x = np.asarray(g["t_s"], dtype=float)
                ch = {n: np.asarray(d, dtype=float) for n, d in g["channels"].items()}
            tests[tid] = {"kind": kind, "x": x, "channels": ch}
    return tests


def grid(n_channels, rows_per_channel, width=4.0, height=2.1):
    ncols = min(COLS, n_channels)
    nblocks = math.ceil(n_channels / ncols)
    fig, axes = plt.subplots(rows_per_channel * nblocks, ncols, squeeze=False,
                             figsize=(width * ncols, height * rows_per_channel * nblocks))
    for a in axes.flat:
        a.set_visible(False)

    def panel(c, r):
        ax = axes[(c // ncols) * rows_per_channel + r][c % ncols]
        ax.set_visible(True)
        return ax
    return fig, panel


def shade(ax, span):
    if span:
        ax.axvspan(span[0], span[1], color="tab:orange", alpha=0.12, lw=0)


def plot_frf(tid, meas, sim, ext, disc, path):
    names = list(meas["channels"])
    fig, panel = grid(len(names), 3)
    f = meas["x"]
    for c, name in enumerate(names):
        h = meas["channels"][name]
        s = sim["channels"].get(name)
        d = disc.get(name, {})
        mag, ph, res = panel(c, 0), panel(c, 1), panel(c, 2)
        mag.plot(f, common.positive_or_nan(np.abs(h)), ".", ms=3, color="k", label="measured")
        ph.plot(f, np.angle(h, deg=True), ".", ms=3, color="k")
        if s is not None:
            mag.plot(f, common.positive_or_nan(np.abs(s)), "-", color="tab:blue", label="simulated")
            common.plot_phase(ph, f, s, "-", color="tab:blue")
            with np.errstate(divide="ignore", invalid="ignore"):
                e = np.abs(np.log(s / h))
            res.semilogy(f, np.where(np.isfinite(e) & (e > 0), e, np.nan), "-", color="tab:red", lw=0.8,
                         label="|ln(sim/meas)|")
        if ext is not None and name in ext["channels"]:
            x = ext["channels"][name]
            mag.plot(f, common.positive_or_nan(np.abs(x)), "--", color="tab:green", label="extended")
            common.plot_phase(ph, f, x, "--", color="tab:green")
            with np.errstate(divide="ignore", invalid="ignore"):
                e = np.abs(np.log(x / h))
            res.semilogy(f, np.where(np.isfinite(e) & (e > 0), e, np.nan), "--", color="tab:green", lw=0.8)
        floor = d.get("noise_floor")
        if floor:
            res.axhline(floor, ls=":", color="gray", label="noise floor")
        err = d.get("error")
        common.style_bode(mag, ph, f"{name}" + (f"  E = {err:.3g}" if err is not None else ""), "",
                          fontsize=8, phase_xlabel=False)
        res.grid(True, which="both", alpha=0.3)
        for ax in (mag, ph, res):
            shade(ax, d.get("band_hz"))
        res.set_xlabel("frequency (Hz)", fontsize=7)
        if c == 0:
            mag.legend(fontsize=6)
            res.legend(fontsize=6)
    fig.suptitle(f"test {tid}: measured vs simulated (FRF per m of shaker amplitude)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_time(tid, meas, sim, ext, disc, path):
    names = list(meas["channels"])
    fig, panel = grid(len(names), 2)
    t = meas["x"]
    for c, name in enumerate(names):
        y = meas["channels"][name]
        s = sim["channels"].get(name)
        d = disc.get(name, {})
        top, res = panel(c, 0), panel(c, 1)
        top.plot(t, y, "-", color="k", lw=0.8, label="measured")
        if s is not None:
            top.plot(t, s, "-", color="tab:blue", lw=0.8, label="simulated")
            res.plot(t, s - y, "-", color="tab:red", lw=0.8, label="sim - meas")
        if ext is not None and name in ext["channels"]:
            top.plot(t, ext["channels"][name], "--", color="tab:green", lw=0.8, label="extended")
            res.plot(t, ext["channels"][name] - y, "--", color="tab:green", lw=0.8)
        for ax in (top, res):
            shade(ax, d.get("window_s"))
            ax.grid(True, alpha=0.3)
        err = d.get("error")
        top.set_title(f"{name}" + (f"  E = {err:.3g}" if err is not None else ""), fontsize=8)
        res.set_xlabel("time (s)", fontsize=7)
        if c == 0:
            top.legend(fontsize=6)
    fig.suptitle(f"test {tid}: measured vs simulated (time history, minus static)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def main():
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    p.add_argument("--measured", required=True)
    p.add_argument("--replay", required=True)
    p.add_argument("--extended")
    p.add_argument("--diagnosis", required=True)
    p.add_argument("--out-dir", required=True)
    a = p.parse_args()
    meas = read_tests(a.measured)
    sim = read_tests(a.replay)
    ext = read_tests(a.extended) if a.extended else {}
    if not os.path.exists(a.diagnosis):
        fail(f"no such file: {a.diagnosis}")
    with open(a.diagnosis) as fh:
        diag = json.load(fh)
    if diag.get("format") != "taxi-diagnosis":
        fail(f"{a.diagnosis}: not a taxi-diagnosis file")
    disc = {}
    for d in diag.get("discrepancies", []):
        disc.setdefault(d["test"], {})[d["channel"]] = d
    os.makedirs(a.out_dir, exist_ok=True)
    for tid, m in meas.items():
        if tid not in sim:
            fail(f"{a.replay}: no replay of test '{tid}'")
        if m["kind"] == "frf" and len(m["x"]) != len(sim[tid]["x"]):
            # The diagnosis leaves out lines it cannot use (0 Hz): plot the lines it replayed.
            keep = np.isin(m["x"], sim[tid]["x"])
            m = {"kind": "frf", "x": m["x"][keep], "channels": {n: v[keep] for n, v in m["channels"].items()}}
        out = os.path.join(a.out_dir, f"{tid}.png")
        plot = plot_frf if m["kind"] == "frf" else plot_time
        plot(tid, m, sim[tid], ext.get(tid), disc.get(tid, {}), out)
        print(out)


if __name__ == "__main__":
    main()
