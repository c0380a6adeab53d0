#!/usr/bin/python3
"""Locked against unlocked: overlaid Bode plots and the peaks table of a `taxi compare` file.

    taxi_plot_compare.py COMPARE.h5 [--channels a,b] [--max-panels N] -o FIG.png

COMPARE.h5 is a `taxi-result` file of kind "compare" (docs/studies.md). FRF domain: one magnitude
(log) / phase pair per channel, locked dashed, unlocked solid, the difference (unlocked - locked)
dotted on the magnitude axis; time domain: the three time histories per channel; below them the peaks table (peak, where, unlocked/locked). Exit status 2
for a missing file, another format or kind, or an unknown channel.

Needs numpy, h5py and matplotlib (Debian: python3-numpy python3-h5py python3-matplotlib).
"""
import argparse
import functools
import math
import os
import sys

import taxi_plot_common as common
from taxi_plot_common import as_text, attr_text, np, plt

PROG = "taxi_plot_compare.py"
fail = functools.partial(common.fail, prog=PROG)
h5py = common.import_h5py()


def read(path):
    if not os.path.exists(path):
        fail(f"no such file: {path}")
    try:
        h5 = h5py.File(path, "r")
    except OSError as exc:
        fail(f"{path}: not an HDF5 file ({exc})")
    with h5:
        if attr_text(h5, "format", "") != "taxi-result":
            fail(f"{path}: not a taxi-result file")
        if attr_text(h5, "kind", "") != "compare":
            fail(f"{path}: kind '{attr_text(h5, 'kind', '')}' is not 'compare'")
        domain = attr_text(h5, "domain", "")
        if domain not in ("frf", "time"):
            fail(f"{path}: domain '{domain}' is neither 'frf' nor 'time'")
        axis = h5["freq_hz" if domain == "frf" else "t_s"][()]
        data = {"case": attr_text(h5, "case_name", ""), "domain": domain, "freq": axis, "channels": []}
        for name, dset in h5["unlocked/channels"].items():
            entry = {"name": name, "unit": attr_text(dset, "unit", "")}
            for group in ("locked", "unlocked", "difference"):
                raw = np.asarray(h5[f"{group}/channels/{name}"][()], dtype=float)
                expected = (axis.size, 2) if domain == "frf" else (axis.size,)
                if raw.shape != expected:
                    fail(f"{path}: {group}/channels/{name}: shape {raw.shape}, expected {expected}")
                entry[group] = raw[:, 0] + 1j * raw[:, 1] if domain == "frf" else raw
            peak = h5[f"peaks/{name}"].attrs
            entry["peak"] = {k: float(np.asarray(peak[k]).reshape(-1)[0]) for k in
                             ("locked_peak", "locked_at", "unlocked_peak", "unlocked_at", "ratio")}
            data["channels"].append(entry)
        data["pairs"] = []
        for _, row in h5["modes/pairs"].items():
            data["pairs"].append(as_text(row.attrs["classification"]))
    return data


def main(argv):
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("input", help="taxi-result file of kind compare")
    parser.add_argument("--channels", help="comma-separated channel names (default: the first --max-panels)")
    parser.add_argument("--max-panels", type=int, default=6, help="channels drawn by default (default 6)")
    parser.add_argument("-o", "--output", required=True, help="output image (PNG, PDF, SVG)")
    parser.add_argument("--title", help="figure title")
    parser.add_argument("--dpi", type=float, default=110.0)
    args = parser.parse_args(argv)
    data = read(args.input)
    channels = data["channels"]
    if args.channels:
        wanted = [c.strip() for c in args.channels.split(",") if c.strip()]
        known = {c["name"]: c for c in channels}
        for w in wanted:
            if w not in known:
                fail(f"unknown channel '{w}' (the file holds: {', '.join(known)})")
        channels = [known[w] for w in wanted]
    elif len(channels) > args.max_panels:
        print(f"{PROG}: note: drawing the first {args.max_panels} of {len(channels)} channels "
              f"(--channels or --max-panels for others)", file=sys.stderr)
        channels = channels[: args.max_panels]
    if not channels:
        fail("no channel to draw")

    n = len(channels)
    cols = min(3, n)
    rows = math.ceil(n / cols)
    fig = plt.figure(figsize=(5.2 * cols, 4.6 * rows + 0.35 * (len(channels) + 2)))
    outer = fig.add_gridspec(2, 1, height_ratios=[4.6 * rows, 0.35 * (len(channels) + 2)], hspace=0.25)
    panels = outer[0].subgridspec(rows, cols, hspace=0.45, wspace=0.3)
    f = data["freq"]
    for i, ch in enumerate(channels):
        if data["domain"] == "time":
            ax = fig.add_subplot(panels[i // cols, i % cols])
            ax.plot(f, ch["locked"], "--", lw=1.0, label="locked")
            ax.plot(f, ch["unlocked"], "-", lw=1.0, label="unlocked")
            ax.plot(f, ch["difference"], ":", lw=1.0, label="unlocked - locked")
            ax.set_title(ch["name"], fontsize=10)
            ax.set_ylabel(f"[{ch['unit']}] minus static", fontsize=8)
            ax.set_xlabel("time [s]", fontsize=8)
            ax.grid(True, alpha=0.3)
            ax.tick_params(labelsize=8)
            if i == 0:
                ax.legend(fontsize=7, loc="best")
            continue
        ax_m, ax_p = common.bode_axes(fig, panels[i // cols, i % cols], height_ratios=(2, 1), hspace=0.05)
        for key, style, label in (("locked", "--", "locked"), ("unlocked", "-", "unlocked"),
                                  ("difference", ":", "unlocked - locked")):
            mag = np.abs(ch[key])
            if np.any(mag > 0):
                ax_m.plot(f, common.positive_or_nan(mag), style, lw=1.2, label=label)
            else:
                ax_m.plot([], [], style, label=f"{label} (zero)")
            if key != "difference":
                common.plot_phase(ax_p, f, ch[key], style, lw=1.0)
        common.style_bode(ax_m, ax_p, ch["name"], ch["unit"], fontsize=8)
        if i == 0:
            ax_m.legend(fontsize=7, loc="best")
    ax_t = fig.add_subplot(outer[1])
    ax_t.axis("off")
    cells = []
    for ch in channels:
        p = ch["peak"]
        ratio = "-" if not math.isfinite(p["ratio"]) else f"{p['ratio']:.3f}"
        cells.append([ch["name"], f"{p['locked_peak']:.4g}", f"{p['locked_at']:.3f}", f"{p['unlocked_peak']:.4g}",
                      f"{p['unlocked_at']:.3f}", ratio])
    at = "at [Hz]" if data["domain"] == "frf" else "at [s]"
    table = ax_t.table(cellText=cells, colLabels=["channel", "locked peak", at, "unlocked peak", at,
                                                  "unlocked/locked"], loc="center", cellLoc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    added = sum(1 for c in data["pairs"] if c == "added by the gear")
    damped = sum(1 for c in data["pairs"] if "damped" in c and "less damped" not in c)
    fig.suptitle(args.title or f"{data['case']}: struts locked against unlocked "
                               f"({added} modes added by the gear, {damped} damped)", fontsize=12)
    try:
        fig.savefig(args.output, dpi=args.dpi, bbox_inches="tight")
    except (OSError, ValueError) as exc:
        fail(f"cannot write {args.output}: {exc}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
