#!/usr/bin/python3
"""Issue-4 benchmark driver: the C++ integrator (bench_time_response --dump) against the SciPy
peer (yf16_taxi_scipy.py) on the YF-16 repair-mat taxi run, at equal accuracy.

  1. a tight C++ reference (rtol 1e-12), and the peer's tightest run to validate it (two
     independent implementations of the same equations must agree);
  2. the C++ and every SciPy method at several tolerances (atol = 1e-3 rtol, the same on both
     sides), each run's error against the reference: max over the channels of
     max_t |y - y_ref| / max_t |y_ref| (strokes, tyre forces, wing-tip and CG accelerations);
  3. at each accuracy level, the fastest C++ run and the fastest SciPy run reaching it, and
     the ratio of their times.

Usage: bench/peers/compare.py --cpp <build>/bench/bench_time_response [--work DIR] [--quick]
Prints markdown tables and writes DIR/compare.json. Every run is a fresh process; times are the
best of the repeats, process CPU time and wall clock. The fastest run at each level and the
ratios are taken on CPU time: on a shared machine the wall clock also counts the other jobs (and
the SciPy runs, cached with --reuse-peer, may have met a different load than the C++ runs).
"""
import argparse
import json
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PEER = os.path.join(HERE, "yf16_taxi_scipy.py")
SIM_S = 10.0

# 1-2-5 steps down to 1e-7 for the C++ and the two fastest SciPy methods (LSODA, BDF): the error
# at the 1 % level is set by one or two samples at a strut-velocity reversal and moves by tens of
# per cent with the tolerance, so a decade grid would decide the fastest run by chance.
CPP_RTOLS = [1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5, 5e-6, 2e-6, 1e-6, 5e-7, 2e-7, 1e-7, 1e-8, 1e-9, 1e-10]
CPP_DQ_RTOLS = [1e-4, 1e-6, 1e-8]  # CVODE's difference-quotient Jacobian, for what the analytic one saves
CPP_DENSE_RTOLS = [1e-4, 1e-6, 1e-8]  # analytic Jacobian with SUNDIALS' dense LU, for what the Schur solver saves
PEER_RUNS = {  # explicit methods are stability-bound (stiff smoothed friction): a few tolerances
    "RK45": [1e-3, 1e-5, 1e-7],
    "DOP853": [1e-3, 1e-5, 1e-7, 1e-9],
    "LSODA": [2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5, 5e-6, 2e-6, 1e-6, 5e-7, 2e-7, 1e-7, 1e-8],
    "BDF": [2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5, 5e-6, 2e-6, 1e-6, 1e-7, 1e-8],
    "Radau": [1e-3, 1e-4, 1e-5, 1e-6, 1e-8],
}
QUICK_PEER_RUNS = {"RK45": [1e-5], "DOP853": [1e-5], "LSODA": [1e-5], "BDF": [1e-5], "Radau": [1e-5]}
LEVELS = [1e-2, 1e-3, 1e-4, 1e-5]


def env1():
    e = dict(os.environ)
    for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        e[k] = "1"  # one thread: what the C++ uses
    return e


def run_cpp(exe, work, rtol, atol, repeat, jacobian="analytic", linear_solver="schur"):
    out = os.path.join(work, f"cpp_{jacobian}_{linear_solver}_{rtol:.0e}.csv")
    p = subprocess.run([exe, "--dump", out, "--rtol", repr(rtol), "--atol", repr(atol), "--repeat", str(repeat),
                        "--jacobian", jacobian, "--linear-solver", linear_solver], capture_output=True, text=True, env=env1())
    if p.returncode != 0:
        raise RuntimeError(f"{exe} failed: {p.stderr}")
    info = json.loads(p.stdout.strip().splitlines()[-1])
    with open(out) as f:
        names = f.readline().strip().split(",")[1:]
    data = np.loadtxt(out, delimiter=",", skiprows=1)
    label = "C++ CVODE BDF" + (" (DQ Jacobian, dense LU)" if jacobian != "analytic"
                               else (" (dense LU)" if linear_solver == "dense" else ""))
    info.update(side="C++", label=label, method="CVODE", t=data[:, 0], values=data[:, 1:].T, channels=names)
    return info


def run_peer(work, method, rtol, atol, repeat, max_wall, reuse=False):
    """One peer run; its JSON line is kept next to its .npz, so that --reuse-peer can take a run
    made earlier (the peer does not depend on the C++ build)."""
    out = os.path.join(work, f"peer_{method}_{rtol:.0e}.npz")
    cache = out[:-4] + ".json"
    if reuse and os.path.exists(cache):
        with open(cache) as f:
            info = json.load(f)
        if info.get("gave_up"):
            return info
        z = np.load(out)
        info.update(t=z["t_s"], values=z["values"], channels=[str(c) for c in z["channels"]])
        return info
    p = subprocess.run([sys.executable, PEER, "--method", method, "--rtol", repr(rtol), "--atol", repr(atol),
                        "--repeat", str(repeat), "--max-wall", str(max_wall), "--out", out],
                       capture_output=True, text=True, env=env1())
    info = json.loads(p.stdout.strip().splitlines()[-1]) if p.stdout.strip() else {}
    if p.returncode in (3, 4):  # over the time budget, or the method failed
        info.update(side="SciPy", method=method, rtol=rtol, atol=atol, gave_up=True)
        with open(cache, "w") as f:
            json.dump(info, f)
        return info
    if p.returncode != 0:
        raise RuntimeError(f"peer {method} {rtol} failed: {p.stderr[-2000:]}")
    info.update(side="SciPy")
    with open(cache, "w") as f:
        json.dump(info, f)
    z = np.load(out)
    info.update(side="SciPy", method=method, t=z["t_s"], values=z["values"], channels=[str(c) for c in z["channels"]])
    return info


def error(run, ref):
    """max over channels of max_t |y - y_ref| / max_t |y_ref|, and the worst channel."""
    if run["channels"] != ref["channels"] or run["t"].shape != ref["t"].shape or np.max(np.abs(run["t"] - ref["t"])) > 1e-9:
        raise RuntimeError("runs differ in channels or sample times")
    per = np.max(np.abs(run["values"] - ref["values"]), axis=1) / np.max(np.abs(ref["values"]), axis=1)
    i = int(np.argmax(per))
    return float(per[i]), ref["channels"][i], per


def fmt_t(s):
    return "-" if s is None else (f"{s * 1e3:.1f} ms" if s < 1 else f"{s:.2f} s")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--cpp", required=True, help="path of bench_time_response")
    ap.add_argument("--work", default="/tmp/taxi_bench_time_response")
    ap.add_argument("--quick", action="store_true", help="one tolerance per SciPy method")
    ap.add_argument("--max-wall", type=float, default=600.0, help="give up a SciPy run after this (s)")
    ap.add_argument("--cpp-repeat", type=int, default=5)
    ap.add_argument("--peer-repeat", type=int, default=1)
    ap.add_argument("--reuse-peer", action="store_true", help="take SciPy runs already in --work")
    ap.add_argument("--peer-only", action="store_true", help="only make the SciPy runs (for --reuse-peer)")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    peer_plan = QUICK_PEER_RUNS if a.quick else PEER_RUNS
    if a.peer_only:
        run_peer(a.work, "Radau", 1e-10, 1e-13, 1, 1e9, a.reuse_peer)
        for method, rtols in peer_plan.items():
            for rtol in rtols:
                print(f"SciPy {method} rtol {rtol:g}", file=sys.stderr)
                r = run_peer(a.work, method, rtol, rtol * 1e-3, a.peer_repeat, a.max_wall, a.reuse_peer)
                print(json.dumps({k: v for k, v in r.items() if k not in ("t", "values", "channels")}), file=sys.stderr)
        return 0

    print("reference: C++ rtol 1e-12, atol 1e-15", file=sys.stderr)
    ref = run_cpp(a.cpp, a.work, 1e-12, 1e-15, 1)
    print("validation: SciPy Radau rtol 1e-10, atol 1e-13", file=sys.stderr)
    peer_ref = run_peer(a.work, "Radau", 1e-10, 1e-13, 1, 1e9, a.reuse_peer)
    e_val, ch_val, per_val = error(peer_ref, ref)
    peaks = np.max(np.abs(ref["values"]), axis=1)

    runs = []
    for rtol in CPP_RTOLS:
        print(f"C++ rtol {rtol:g}", file=sys.stderr)
        runs.append(run_cpp(a.cpp, a.work, rtol, rtol * 1e-3, a.cpp_repeat))
    for rtol in CPP_DQ_RTOLS:
        print(f"C++ DQ Jacobian rtol {rtol:g}", file=sys.stderr)
        runs.append(run_cpp(a.cpp, a.work, rtol, rtol * 1e-3, a.cpp_repeat, "difference_quotient", "dense"))
    for rtol in CPP_DENSE_RTOLS:
        print(f"C++ dense LU rtol {rtol:g}", file=sys.stderr)
        runs.append(run_cpp(a.cpp, a.work, rtol, rtol * 1e-3, a.cpp_repeat, "analytic", "dense"))
    for method, rtols in peer_plan.items():
        for rtol in rtols:
            print(f"SciPy {method} rtol {rtol:g}", file=sys.stderr)
            runs.append(run_peer(a.work, method, rtol, rtol * 1e-3, a.peer_repeat, a.max_wall, a.reuse_peer))
    for r in runs:
        if not r.get("gave_up"):
            r["error"], r["worst"], _ = error(r, ref)

    print("\n### Validation: the two implementations against each other\n")
    print("| channel | peak of reference | SciPy Radau 1e-10 vs C++ 1e-12, relative to peak |")
    print("|---|---|---|")
    for c, pk, e in zip(ref["channels"], peaks, per_val):
        print(f"| {c} | {pk:.4g} | {e:.2e} |")
    print(f"\nC++ reference: {ref['steps']} steps, {ref['rhs_evals']} rhs evaluations, CPU {fmt_t(ref['cpu_s'])}; "
          f"SciPy Radau 1e-10: CPU {fmt_t(peer_ref['cpu_s'])}, nfev {peer_ref['nfev']}.")

    print("\n### Error against the reference vs time (10 s simulated, 1 kHz output)\n")
    print("| solver | rtol | error (max over channels, / peak) | worst channel | CPU | wall | rhs calls | x real time (CPU) |")
    print("|---|---|---|---|---|---|---|---|")
    for r in runs:
        if r.get("gave_up"):
            why = r.get("failed") or f"gave up after {a.max_wall:g} s"
            print(f"| SciPy {r['method']} | {r['rtol']:g} | {why} | | | | | |")
            continue
        nfev = r.get("rhs_evals", r.get("nfev"))
        name = r["label"] if r["side"] == "C++" else f"SciPy {r['method']}"
        print(f"| {name} | {r['rtol']:g} | {r['error']:.2e} | {r['worst']} | {fmt_t(r['cpu_s'])} | {fmt_t(r['wall_s'])} | "
              f"{nfev} | {SIM_S / r['cpu_s']:.3g} |")

    print("\n### Equal accuracy: fastest run of each side reaching the level\n")
    print("| error <= | C++ (rtol, CPU, wall) | best SciPy (method, rtol, CPU, wall) | ratio CPU | ratio wall | C++ x real time (CPU) |")
    print("|---|---|---|---|---|---|")
    summary = []
    for lev in LEVELS:
        ok = [r for r in runs if not r.get("gave_up") and r["error"] <= lev]
        # fastest by CPU time: on a shared machine the wall clock counts the other jobs too
        c = min((r for r in ok if r["side"] == "C++"), key=lambda r: r["cpu_s"], default=None)
        s = min((r for r in ok if r["side"] == "SciPy"), key=lambda r: r["cpu_s"], default=None)
        if c is None or s is None:
            print(f"| {lev:g} | {'-' if c is None else c['rtol']} | {'-' if s is None else s['method']} | | | |")
            continue
        rw, rc = s["wall_s"] / c["wall_s"], s["cpu_s"] / c["cpu_s"]
        summary.append(dict(level=lev, cpp=c["label"], cpp_rtol=c["rtol"], cpp_wall_s=c["wall_s"], cpp_cpu_s=c["cpu_s"],
                            scipy_method=s["method"], scipy_rtol=s["rtol"], scipy_wall_s=s["wall_s"],
                            scipy_cpu_s=s["cpu_s"], ratio_wall=rw, ratio_cpu=rc))
        print(f"| {lev:g} | {c['label'][4:]} {c['rtol']:g}, {fmt_t(c['cpu_s'])}, {fmt_t(c['wall_s'])} | {s['method']} {s['rtol']:g}, "
              f"{fmt_t(s['cpu_s'])}, {fmt_t(s['wall_s'])} | **{rc:.0f}x** | {rw:.0f}x | {SIM_S / c['cpu_s']:.0f} |")

    def strip(r):
        return {k: v for k, v in r.items() if k not in ("t", "values")}

    with open(os.path.join(a.work, "compare.json"), "w") as f:
        json.dump(dict(reference=strip(ref), validation=dict(run=strip(peer_ref), error=e_val, worst=ch_val,
                                                             per_channel=per_val.tolist()),
                       runs=[strip(r) for r in runs], equal_accuracy=summary), f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
