#!/usr/bin/python3
"""Derives modes.csv and mode_shapes.csv of cases/yf16_symmetric from the yf16 GVT tables.

The yf16 modes are the SUSPENDED GVT modes (Freymann Table 1). Its suspension is asymmetric
(left main 1.56e5, right main 1.50e5 N/m, Table 2), so the suspended rigid heave and roll (and,
weakly, the elastic modes) mix symmetric and antisymmetric motion: keeping the modes marked "S"
leaves a model that cannot heave (one rigid-body mode instead of two, a heave fit off by 1.1 m)
and whose static state does not exist. The structure itself is symmetric, though: the free-free
modes of Freymann's reconstruction

    K = diag(w_r^2 M_r) - Phi_L^T c_S Phi_L   (the free-free generalized stiffness, eq. 8)

are exactly symmetric or antisymmetric at the points (to 1e-7). This script computes them:

  1. K and M = diag(M_r) from ../yf16/modes.csv, mode_shapes.csv, suspension.csv;
  2. the generalized eigenproblem K v = w^2 M v (free-free frequencies, M-orthogonal modes);
  3. the three-dimensional rigid-body null space split into rigid heave (unit z at every point),
     rigid pitch (z = -(x - x_cg), nose up) and rigid roll (z = y), each the least-squares
     combination of the null space, then M-orthogonalized in that order;
  4. every elastic mode scaled to the generalized mass of the suspended mode it matches
     (by frequency order within its symmetry: S1-S3, A1-A4), with the sign that makes its shape
     correlate positively with that mode's, and given that mode's damping;
  5. the rigid modes scaled to unit rigid motion (generalized mass = mass, pitch and roll
     inertia), zero damping.

It writes all ten free-free modes; case.toml keeps the five marked "S" ([modes] symmetry = "S").
Since the free-free modes are a change of coordinates of the same (K, M), the ten of them, with
no suspension, have exactly the natural frequencies of the yf16 model (undamped);
tests/test_case_document.cpp checks that.

Run: /usr/bin/python3 derive.py (from this folder). Needs numpy, scipy.
"""
import csv
import os

import numpy as np
from scipy.linalg import eigh, null_space

HERE = os.path.dirname(os.path.abspath(__file__))
SRC = os.path.join(HERE, "..", "yf16")
X_CG_M = 9.0  # ../yf16/case.toml [mass]


def read(name):
    with open(os.path.join(SRC, name)) as f:
        return list(csv.DictReader(f))


modes = read("modes.csv")
names = [m["mode"] for m in modes]
freq = np.array([float(m["freq_hz"]) for m in modes])
gen_mass = np.array([float(m["gen_mass_kg"]) for m in modes])
damping_pct = np.array([float(m["damping_pct_crit"]) for m in modes])
symmetry = [m["symmetry"] for m in modes]
shape_rows = read("mode_shapes.csv")
points = [r["point"] for r in shape_rows]
phi = np.array([[float(r[n]) for n in names] for r in shape_rows])  # points x modes
pts = {r["point"]: r for r in read("points.csv")}
x = np.array([float(pts[p]["x_m"]) for p in points])
y = np.array([float(pts[p]["y_m"]) for p in points])
susp = {r["point"]: float(r["stiffness_n_per_m"]) for r in read("suspension.csv")}
c = np.array([susp.get(p, 0.0) for p in points])

w = 2.0 * np.pi * freq
K = np.diag(w**2 * gen_mass) - phi.T @ np.diag(c) @ phi
M = np.diag(gen_mass)
K = 0.5 * (K + K.T)

lam, V = eigh(K, M)
scale = np.abs(lam).max()
rigid = np.abs(lam) < 1e-6 * scale
assert rigid.sum() == 3, lam
R = V[:, rigid]

# Rigid modes: least-squares combinations of the null space reproducing the target motions.
targets = {"heave": np.ones_like(x), "pitch": -(x - X_CG_M), "roll": y.copy()}
rigid_modes = []
for name, target in targets.items():
    a, res, *_ = np.linalg.lstsq(phi @ R, target, rcond=None)
    v = R @ a
    for _, u in rigid_modes:  # M-orthogonalize against the earlier ones
        v = v - (u @ M @ v) / (u @ M @ u) * u
    fit = np.linalg.norm(phi @ v - target) / np.linalg.norm(target)
    rigid_modes.append((name, v))
    print(f"rigid {name}: relative shape misfit {fit:.2e}, generalized mass {v @ M @ v:.6g}")

mirror = {"left_main": "right_main", "right_main": "left_main",
          "left_wingtip": "right_wingtip", "right_wingtip": "left_wingtip"}
P = np.zeros((len(points), len(points)))
for i, p in enumerate(points):
    P[i, points.index(mirror.get(p, p))] = 1.0


def sym_of(v):
    s = phi @ v
    sym = np.linalg.norm(P @ s - s) / np.linalg.norm(s)
    anti = np.linalg.norm(P @ s + s) / np.linalg.norm(s)
    return ("S", sym) if sym < anti else ("A", anti)


out = []  # (name, description, symmetry, freq, gen_mass, damping_pct, v)
descr = {"heave": "rigid heave (free-free)", "pitch": "rigid pitch about the CG, nose up (free-free)",
         "roll": "rigid roll, right wing up (free-free)"}
for name, v in rigid_modes:
    s, err = sym_of(v)
    print(f"  {name}: symmetry {s} (residual {err:.1e})")
    out.append((name, descr[name], s, 0.0, v @ M @ v, 0.0, v))

elastic = [k for k in range(len(lam)) if not rigid[k]]
suspended = {"S": [i for i, n in enumerate(names) if symmetry[i] == "S" and freq[i] > 3.0],
             "A": [i for i, n in enumerate(names) if symmetry[i] == "A" and freq[i] > 3.0]}
taken = {"S": 0, "A": 0}
for k in elastic:
    v = V[:, k]
    s, err = sym_of(v)
    j = suspended[s][taken[s]]
    taken[s] += 1
    v = v * np.sqrt(gen_mass[j] / (v @ M @ v))
    if (phi @ v) @ phi[:, j] < 0.0:
        v = -v
    f_free = np.sqrt(lam[k]) / (2.0 * np.pi)
    print(f"free-free {f_free:.6f} Hz: symmetry {s} (residual {err:.1e}) <- suspended {names[j]} "
          f"{freq[j]} Hz")
    out.append((names[j], modes[j]["description"] + " (free-free)", s, f_free, gen_mass[j],
                damping_pct[j], v))

with open(os.path.join(HERE, "modes.csv"), "w") as f:
    f.write("mode,description,symmetry,freq_hz,gen_mass_kg,damping_pct_crit\n")
    for name, d, s, fr, m, z, _ in out:
        f.write(f"{name},{d.replace(',', ';')},{s},{fr:.10g},{m:.10g},{z:.10g}\n")
with open(os.path.join(HERE, "mode_shapes.csv"), "w") as f:
    f.write("point," + ",".join(o[0] for o in out) + "\n")
    for i, p in enumerate(points):
        f.write(p + "," + ",".join(f"{(phi @ o[6])[i]:.10e}" for o in out) + "\n")
print("wrote modes.csv, mode_shapes.csv")
