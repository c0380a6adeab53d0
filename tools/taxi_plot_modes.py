#!/usr/bin/python3
"""Stabilization diagram and measured against synthesized FRFs of a modal fit.

    taxi_plot_modes.py FIT.fit.json -o FIG.png [--channels OUT/IN,...]

FIT.fit.json is what `taxi fit-modes` writes next to its UFF (format "taxi-modal-fit" v1).
Top: the stabilization diagram (model order against frequency; o new, f frequency stable,
d +damping, v +participation vector, s all stable; red lines the selected modes) over the mean
|H| of the measured (grey) and synthesized (black) FRFs. Below: magnitude and phase of the FRFs
kept in the file (driving points first), measured dashed, synthesized solid. Exit status 2 for a
missing file, an unknown format or a bad option.

Needs numpy and matplotlib (Debian: python3-numpy python3-matplotlib).
"""
import argparse
import functools
import json
import sys

import taxi_plot_common as common
from taxi_plot_common import np, plt

PROG = "taxi_plot_modes.py"
fail = functools.partial(common.fail, prog=PROG)

MARKERS = {"o": ("o", "#bbbbbb"), "f": ("x", "#6a9fd4"), "d": ("D", "#4caf50"), "v": ("^", "#ff9800"),
           "s": ("s", "#d62728")}


def main():
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    ap.add_argument("fit")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--channels", default="", help="FRFs to draw, 'output/input' comma-separated (default: all kept)")
    a = ap.parse_args()
    try:
        with open(a.fit, encoding="utf-8") as fh:
            fit = json.load(fh)
    except OSError as exc:
        fail(f"{a.fit}: {exc.strerror}")
    except json.JSONDecodeError as exc:
        fail(f"{a.fit}: not JSON ({exc})")
    if fit.get("format") != "taxi-modal-fit" or fit.get("version") != 1:
        fail(f"{a.fit}: format {fit.get('format')!r} version {fit.get('version')!r}, expected taxi-modal-fit 1")

    f = np.asarray(fit["freq_hz"], dtype=float)
    curves = fit.get("frfs", [])
    if a.channels:
        wanted = [c.strip() for c in a.channels.split(",") if c.strip()]
        names = {f"{c['output']}/{c['input']}": c for c in curves}
        for w in wanted:
            if w not in names:
                fail(f"--channels: no FRF {w!r} in {a.fit}; kept: {', '.join(names)}")
        curves = [names[w] for w in wanted]
    n = len(curves)
    fig = plt.figure(figsize=(11, 4.5 + 2.6 * n))
    gs = fig.add_gridspec(1 + n, 2, height_ratios=[2.2] + [1] * n, width_ratios=[3, 1])

    ax = fig.add_subplot(gs[0, :])
    for entry in fit["diagram"]:
        order = entry["order"]
        for fr, st in zip(entry["freq_hz"], entry["stability"]):
            m, c = MARKERS.get(st, ("o", "k"))
            ax.plot(fr, order, m, ms=3.5, mfc="none" if st == "o" else c, mec=c, ls="none")
    for mode in fit["modes"]:
        ax.axvline(mode["freq_hz"], color="#d62728", lw=0.6, alpha=0.6)
    ax.set_ylabel("model order")
    ax.set_xlim(*fit["band_hz"])
    ax.set_title(f"{fit['input']}: {len(fit['modes'])} modes "
                 "(o new, f freq., d +damping, v +vector, s stable)")
    ax2 = ax.twinx()
    ax2.semilogy(f, fit["mean_abs_measured"], color="#999999", lw=0.8, label="measured, mean |H|")
    ax2.semilogy(f, fit["mean_abs_synthesized"], color="k", lw=0.8, label="synthesized, mean |H|")
    ax2.set_ylabel(f"mean |H| [{fit.get('units', '')}]")
    ax2.legend(loc="upper right", fontsize=8)

    for k, c in enumerate(curves):
        hm = np.asarray(c["measured_re"]) + 1j * np.asarray(c["measured_im"])
        hs = np.asarray(c["synthesized_re"]) + 1j * np.asarray(c["synthesized_im"])
        axm = fig.add_subplot(gs[1 + k, 0])
        axm.semilogy(f, np.abs(hm), "--", color="#1f77b4", lw=0.8, label="measured")
        axm.semilogy(f, np.abs(hs), "-", color="k", lw=0.8, label="synthesized")
        axm.set_ylabel("|H|")
        axm.set_title(f"{c['output']} / {c['input']}", fontsize=9)
        axm.legend(fontsize=7, loc="upper right")
        axp = fig.add_subplot(gs[1 + k, 1])
        common.plot_phase(axp, f, hm, "--", color="#1f77b4", lw=0.6)
        common.plot_phase(axp, f, hs, "-", color="k", lw=0.6)
        axp.set_ylim(-180, 180)
        axp.set_ylabel("phase [deg]")
        if k == n - 1:
            axm.set_xlabel("frequency [Hz]")
            axp.set_xlabel("frequency [Hz]")
    fig.tight_layout()
    try:
        fig.savefig(a.output, dpi=110)
    except OSError as exc:
        fail(f"{a.output}: {exc.strerror}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
