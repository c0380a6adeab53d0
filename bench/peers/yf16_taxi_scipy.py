#!/usr/bin/python3
"""Independent SciPy peer of the C++ time integrator (solvers::simulate) for the issue-4 benchmark.

The YF-16 case (cases/yf16/case.toml and its CSV tables), unlocked, with the full nonlinear gear
(polytropic gas spring, orifice, smoothed strut friction, stops, polynomial tyre with lift-off),
taxiing at 25 m/s over an AM-2-like repair mat (0.0381 m high, 1.2192 m ramps, 21.336 m flat,
starting MAT_START_M ahead of the nose gear), 10 s simulated, output at 1 kHz.

Nothing here calls or reads the C++ code: the case is parsed with tomllib/csv, the equations are
implemented from the physics (cases/README.md gives the meaning of every key; Freymann's
formulation, ../shared/notes/seed_003_freymann_olsen.md):

  modal model   M = diag(m_r), D = diag(2 zeta_r w_r m_r),
                K = diag(w_r^2 m_r) - Phi_S^T diag(c_S) Phi_S      (GVT suspension removed)
  gravity       Q_g = -g M a, a = the rigid-body (null space of K) combination closest to a
                uniform unit heave of all points (least squares)
  state         x = [q; u] (q modal coordinates, u wheel travel, + compression), y = [x; xdot]
  mass          M_c = [[M, Phi_L^T m_u], [m_u Phi_L, m_u]]             (Freymann, unlocked)
  forces        f_q = -K q - D qdot + Q_g + Phi_L^T F_t
                f_u = F_t - F_w(u, udot) - m_u g
  tyre          d = xi(t) - Phi_L q - u,  F_t = max(0, P(d) + c_t ddot) for d > 0, else 0
  strut         s = u / r, sdot = udot / r, F_w = F_s / r with
                F_s = A p0 (V0 / (V0 - A s))^n                     (gas, n in compression; the
                                                                    case has one exponent)
                    + k_o sdot |sdot|, k_o = rho A_h^3 / (2 Cd^2 A_o^2)  (orifice, A_o by sign)
                    + min(0, k s + c sdot) (s < 0), max(0, k (s - s_max) + c sdot) (s > s_max)
                    + F_slide tanh(sdot / v_band)                   (friction, smoothed; v_band
                                                                    the smoothing velocity, or
                                                                    the stick velocity for a
                                                                    sign law, as the C++ runs)
  static state  K q - Phi_L^T F_t(d) - Q_g = 0, F_t - F_w(u, 0) - m_u g = 0 (scipy.optimize.root)

The integration is split at every kink of the ground input (the times a gear meets a ramp
corner) and at every tyre touch-down / lift-off (terminal events of solve_ivp on d = 0), so no
step straddles a discontinuity, and restarted there.

Usage:
  yf16_taxi_scipy.py --method Radau --rtol 1e-8 --atol 1e-11 --out run.npz [--repeat N]
  yf16_taxi_scipy.py --static        print the static state (q, u) as JSON
Prints one JSON line (wall time of the best repeat, nfev, njev, nlu, events, segments).
The .npz holds t_s, channels (names) and values [channel, sample] (minus static, like the C++).
"""
import argparse
import csv
import json
import math
import os
import re
import sys
import time
import tomllib

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import root

HERE = os.path.dirname(os.path.abspath(__file__))
CASE = os.path.normpath(os.path.join(HERE, "..", "..", "cases", "yf16", "case.toml"))

# Scenario (the same numbers as bench/bench_time_response.cpp).
MAT_START_M = 5.01     # mat start ahead of the nose gear at t = 0; no corner time on the 1 ms grid
MAT_RAMP_M = 1.2192    # 4 ft
MAT_FLAT_M = 21.336    # 70 ft
MAT_HEIGHT_M = 0.0381  # 1.5 in
SPEED_M_PER_S = 25.0
T_END_S = 10.0
OUTPUT_RATE_HZ = 1000.0

CHANNELS = ["nose_gear.strut_stroke", "left_main.strut_stroke", "right_main.strut_stroke",
            "nose_gear.tyre_force", "left_main.tyre_force", "right_main.tyre_force",
            "left_wingtip.acc_z", "cg.acc_z"]


class CaseError(ValueError):
    pass


def read_csv(path):
    with open(path, newline="", encoding="utf-8-sig") as f:
        rows = [[c.strip() for c in r] for r in csv.reader(f) if any(c.strip() for c in r)]
    if len(rows) < 2:
        raise CaseError(f"{path}: expected a header and at least one data row")
    header = rows[0]
    out = []
    for i, r in enumerate(rows[1:], start=2):
        if len(r) != len(header):
            raise CaseError(f"{path}: row {i} has {len(r)} cells, the header {len(header)}")
        out.append(dict(zip(header, r)))
    return header, out


def parse_polynomial(text, where):
    """'5.0e5*d + 3.0e6*d^2' -> coefficients [a0, a1, a2, ...] of P(d) = sum a_k d^k."""
    s = text.replace(" ", "")
    if not s:
        raise CaseError(f"{where}: empty polynomial")
    if s[0] not in "+-":
        s = "+" + s
    terms = re.findall(r"([+-][^+-]+(?:[eE][+-]?\d+[^+-]*)*)", s)
    if "".join(terms) != s:
        raise CaseError(f"{where}: cannot read polynomial '{text}'")
    coeffs = {}
    for t in terms:
        m = re.fullmatch(r"([+-])([0-9.]+(?:[eE][+-]?\d+)?)(?:\*d(?:\^(\d))?)?", t)
        if not m:
            raise CaseError(f"{where}: term '{t}' of '{text}' is not c, c*d or c*d^k")
        c = float(m.group(2)) * (-1.0 if m.group(1) == "-" else 1.0)
        k = 0 if "*d" not in t else (int(m.group(3)) if m.group(3) else 1)
        coeffs[k] = coeffs.get(k, 0.0) + c
    a = np.zeros(max(coeffs) + 1)
    for k, c in coeffs.items():
        a[k] = c
    if a[0] < 0.0 or len(a) < 2 or a[1] <= 0.0:
        raise CaseError(f"{where}: expected a non-negative constant and a positive linear term in '{text}'")
    return a


SUPPORTED_STRUT = {"stroke_max_m", "gas", "orifice", "friction", "stops"}
SUPPORTED_GEAR = {"point", "unsprung_mass_kg", "strut_to_wheel_ratio", "strut", "tyre", "same_as",
                  "reference_stroke_rate_m_per_s"}


def load_case(path=CASE):
    """The YF-16 case as arrays. Implements the keys this case uses; any other is rejected."""
    with open(path, "rb") as f:
        doc = tomllib.load(f)
    folder = os.path.dirname(path)

    def table_file(section):
        if "file" not in doc.get(section, {}):
            raise CaseError(f"{path}: [{section}] this peer reads the CSV form ('file') only")
        return read_csv(os.path.join(folder, doc[section]["file"]))

    _, modes = table_file("modes")
    if "use" in doc["modes"] or "symmetry" in doc["modes"]:
        raise CaseError(f"{path}: [modes] use/symmetry not supported by this peer")
    names = [m["mode"] for m in modes]
    freq = np.array([float(m["freq_hz"]) for m in modes])
    gen_mass = np.array([float(m["gen_mass_kg"]) for m in modes])
    zeta = np.array([float(m["damping_pct_crit"]) / 100.0 for m in modes])
    _, points = table_file("points")
    point_names = [p["point"] for p in points]
    xyz = {p["point"]: (float(p["x_m"]), float(p["y_m"]), float(p["z_m"])) for p in points}
    header, shape_rows = table_file("mode_shapes")
    if sorted(header[1:]) != sorted(names):
        raise CaseError(f"{path}: mode_shapes columns {header[1:]} do not match the modes {names}")
    shape_of = {r["point"]: np.array([float(r[nm]) for nm in names]) for r in shape_rows}
    phi = np.array([shape_of[p] for p in point_names])  # [points x modes]
    suspension = np.zeros(len(point_names))
    if "suspension" in doc:
        _, susp = table_file("suspension")
        for r in susp:
            suspension[point_names.index(r["point"])] = float(r["stiffness_n_per_m"])
    g = float(doc["mass"].get("g_m_per_s2", 9.81))

    gears = []
    by_point = {}
    for i, gd in enumerate(doc["gear"], start=1):
        where = f"{path}: gear[{i}]"
        unknown = set(gd) - SUPPORTED_GEAR
        if unknown:
            raise CaseError(f"{where}: keys {sorted(unknown)} not supported by this peer")
        if "same_as" in gd:
            gear = dict(by_point[gd["same_as"]])
            gear["point"] = gd["point"]
        else:
            st, ty = gd["strut"], gd["tyre"]
            unknown = set(st) - SUPPORTED_STRUT
            if unknown:
                raise CaseError(f"{where}.strut: keys {sorted(unknown)} not supported by this peer")
            gas, ori, fr, stops = st["gas"], st["orifice"], st.get("friction"), st.get("stops")
            if "stage2" in gas or gas.get("polytropic_n_extension", gas["polytropic_n"]) != gas["polytropic_n"]:
                raise CaseError(f"{where}.strut.gas: stage2 / two exponents not supported by this peer")
            if fr and fr.get("bearing_mu", 0.0) != 0.0:
                raise CaseError(f"{where}.strut.friction: bearing friction not supported by this peer")
            rho, ah, cd = ori["oil_density_kg_m3"], ori["hydraulic_area_m2"], ori["discharge_coefficient"]
            gear = dict(
                point=gd["point"],
                unsprung_mass_kg=float(gd["unsprung_mass_kg"]),
                ratio=float(gd.get("strut_to_wheel_ratio", 1.0)),
                stroke_max_m=float(st["stroke_max_m"]),
                area_m2=float(gas["piston_area_m2"]), p0_pa=float(gas["p0_pa"]), v0_m3=float(gas["v0_m3"]),
                n=float(gas["polytropic_n"]),
                k_orifice_c=rho * ah ** 3 / (2 * cd ** 2 * ori["orifice_area_compression_m2"] ** 2),
                k_orifice_e=rho * ah ** 3 / (2 * cd ** 2 * ori["orifice_area_extension_m2"] ** 2),
                friction_sliding_n=float(fr["sliding_n"]) if fr else 0.0,
                friction_band_m_per_s=(float(fr.get("smoothing_velocity_m_per_s", 0.0)) or
                                       float(fr.get("stick_velocity_m_per_s", 1e-3))) if fr else 1.0,
                stop_k=float(stops["stiffness_n_per_m"]) if stops else 0.0,
                stop_c=float(stops.get("damping_n_s_per_m", 0.0)) if stops else 0.0,
                tyre_poly=parse_polynomial(ty["force_n_of_deflection_m"], f"{where}.tyre.force_n_of_deflection_m"),
                tyre_c=float(ty.get("damping_n_s_per_m", 0.0)),
            )
            unknown = set(ty) - {"force_n_of_deflection_m", "damping_n_s_per_m"}
            if unknown:
                raise CaseError(f"{where}.tyre: keys {sorted(unknown)} not supported by this peer")
        by_point[gear["point"]] = gear
        gears.append(gear)
    return dict(mode_names=names, freq_hz=freq, gen_mass_kg=gen_mass, zeta=zeta, point_names=point_names,
                xyz=xyz, phi=phi, suspension=suspension, g=g, gears=gears)


class Model:
    """Matrices and gear parameters as arrays (gears along axis 0)."""

    def __init__(self, case):
        self.case = case
        mm = case["gen_mass_kg"]
        w = 2 * np.pi * case["freq_hz"]
        self.n = len(mm)
        gears = case["gears"]
        self.m = len(gears)
        self.dof = self.n + self.m
        phi_all = case["phi"]
        self.M = np.diag(mm)
        self.D = np.diag(2 * case["zeta"] * w * mm)
        K = np.diag(w ** 2 * mm) - phi_all.T @ np.diag(case["suspension"]) @ phi_all
        self.K = 0.5 * (K + K.T)
        self.g = case["g"]
        gear_rows = [case["point_names"].index(gr["point"]) for gr in gears]
        self.phi_l = phi_all[gear_rows]  # [gears x modes]
        self.heave = self._unit_heave(mm, phi_all, case["freq_hz"])
        self.Qg = -self.g * (self.M @ self.heave)
        mu = np.array([gr["unsprung_mass_kg"] for gr in gears])
        Mc = np.zeros((self.dof, self.dof))
        Mc[:self.n, :self.n] = self.M
        Mc[:self.n, self.n:] = self.phi_l.T * mu
        Mc[self.n:, :self.n] = mu[:, None] * self.phi_l
        Mc[self.n:, self.n:] = np.diag(mu)
        self.Mc = Mc
        self.Mc_inv = np.linalg.inv(Mc)
        self.mu = mu
        col = lambda k: np.array([gr[k] for gr in gears])[:, None]  # noqa: E731  (gears x 1, broadcasts)
        self.r = col("ratio")
        self.A, self.p0, self.V0, self.npoly = col("area_m2"), col("p0_pa"), col("v0_m3"), col("n")
        self.koc, self.koe = col("k_orifice_c"), col("k_orifice_e")
        self.ffs, self.fband = col("friction_sliding_n"), col("friction_band_m_per_s")
        self.smax, self.stop_k, self.stop_c = col("stroke_max_m"), col("stop_k"), col("stop_c")
        deg = max(len(gr["tyre_poly"]) for gr in gears)
        self.tyre_poly = np.zeros((self.m, deg))
        for i, gr in enumerate(gears):
            self.tyre_poly[i, :len(gr["tyre_poly"])] = gr["tyre_poly"]
        self.tyre_c = col("tyre_c")
        self.x_gear = np.array([case["xyz"][gr["point"]][0] for gr in gears])
        self.offset_m = self.x_gear - self.x_gear.min()  # behind the lead (nose) gear

    def _unit_heave(self, mm, phi_all, freq):
        # Rigid-body subspace: eigenvectors of M^-1/2 K M^-1/2 with w below 1e-3 of the lowest GVT
        # frequency (the shapes carry ~7 digits, so K's rigid eigenvalues are round-off, not 0).
        ism = 1 / np.sqrt(mm)
        lam, vec = np.linalg.eigh(ism[:, None] * self.K * ism[None, :])
        w_tol = 2 * np.pi * 1e-3 * freq[freq > 0].min()
        null = ism[:, None] * vec[:, lam < w_tol ** 2]
        coeff = np.linalg.lstsq(phi_all @ null, np.ones(phi_all.shape[0]), rcond=None)[0]
        return null @ coeff

    # --- gear laws, every argument [gears x k] ---
    def tyre_spring(self, d):
        # Horner on P(d) = sum a_k d^k
        p = np.zeros_like(d)
        for k in range(self.tyre_poly.shape[1] - 1, -1, -1):
            p = p * d + self.tyre_poly[:, k:k + 1]
        return p

    def tyre_force(self, d, dd):
        return np.where(d > 0.0, np.maximum(0.0, self.tyre_spring(d) + self.tyre_c * dd), 0.0)

    def strut_force(self, s, v, friction=True):
        vol = self.V0 - self.A * s
        gas = self.A * self.p0 * (self.V0 / np.where(vol > 0, vol, np.nan)) ** self.npoly
        orifice = np.where(v >= 0.0, self.koc, self.koe) * v * np.abs(v)
        stops = np.where(s < 0.0, np.minimum(0.0, self.stop_k * s + self.stop_c * v),
                         np.where(s > self.smax, np.maximum(0.0, self.stop_k * (s - self.smax) + self.stop_c * v), 0.0))
        f = gas + orifice + stops
        if friction:
            f = f + self.ffs * np.tanh(v / self.fband)
        return f

    def wheel_force(self, u, ud, friction=True):
        return self.strut_force(u / self.r, ud / self.r, friction) / self.r


class MatGround:
    """The repair mat met by every gear: runway x_g(t) = V t - offset_g, piecewise linear profile."""

    def __init__(self, model):
        h, a, b = MAT_HEIGHT_M, MAT_RAMP_M, MAT_FLAT_M
        self.knots = np.array([0.0, a, a + b, 2 * a + b]) + MAT_START_M
        self.heights = np.array([0.0, h, h, 0.0])
        self.offset = model.offset_m
        # corner times of every gear, sorted, inside (0, T)
        t = sorted({(k + o) / SPEED_M_PER_S for k in self.knots for o in self.offset})
        self.breakpoints = [x for x in t if 0.0 < x < T_END_S]

    def segment(self, t_mid):
        """Per gear, the linear piece z = z0 + slope (x - x0) in force over a whole segment (chosen
        at its midpoint, so the end points of a segment use that piece, not the next one)."""
        x = SPEED_M_PER_S * t_mid - self.offset
        idx = np.searchsorted(self.knots, x, side="right") - 1  # -1 before, 3 after the mat
        slope = np.zeros(len(x))
        x0 = np.zeros(len(x))
        z0 = np.zeros(len(x))
        for g, i in enumerate(idx):
            if 0 <= i < 3:
                x0[g], z0[g] = self.knots[i], self.heights[i]
                slope[g] = (self.heights[i + 1] - self.heights[i]) / (self.knots[i + 1] - self.knots[i])
        return x0, z0, slope

    @staticmethod
    def at(piece, offset, t):
        x0, z0, slope = piece
        x = SPEED_M_PER_S * t - offset
        return z0 + slope * (x - x0), slope * SPEED_M_PER_S


def static_state(model):
    n, m = model.n, model.m

    def residual(x):
        q, u = x[:n], x[n:]
        d = (-(model.phi_l @ q) - u)[:, None]
        ft = model.tyre_force(d, np.zeros_like(d))[:, 0]
        fw = model.wheel_force(u[:, None], np.zeros((m, 1)), friction=False)[:, 0]
        rq = model.K @ q - model.phi_l.T @ ft - model.Qg
        ru = ft - fw - model.mu * model.g
        return np.concatenate([rq, ru]) / (model.g * model.M.sum())  # scaled by ~ the weight

    # Start: weight shared by the three-point balance, travel and deflection from the laws
    # (bisection), the aircraft sunk rigidly by the mean of the implied structure positions.
    weight = model.g * (model.heave @ model.M @ model.heave)
    x = model.x_gear
    y = np.array([model.case["xyz"][gr["point"]][1] for gr in model.case["gears"]])
    xcg = float(tomllib.load(open(CASE, "rb"))["mass"]["x_cg_m"])
    loads = np.linalg.lstsq(np.vstack([np.ones(m), x, y]), weight * np.array([1.0, xcg, 0.0]), rcond=None)[0]
    u0, z0 = np.zeros(m), np.zeros(m)
    for i in range(m):
        def bisect(f, lo, hi):
            for _ in range(200):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if f(mid) < 0 else (lo, mid)
            return 0.5 * (lo + hi)
        fw = lambda uu: model.wheel_force(np.full((m, 1), uu), np.zeros((m, 1)), False)[i, 0]  # noqa: E731
        u0[i] = bisect(lambda uu: fw(uu) - (loads[i] - model.mu[i] * model.g), 0.0, model.r[i, 0] * model.smax[i, 0])
        dd = bisect(lambda dv: model.tyre_spring(np.full((m, 1), dv))[i, 0] - loads[i], 0.0, 1.0)
        z0[i] = -dd - u0[i]
    q0 = model.heave * (z0.mean() / (model.phi_l @ model.heave).mean())
    sol = root(residual, np.concatenate([q0, u0]), method="hybr", options=dict(xtol=1e-15))
    if np.max(np.abs(residual(sol.x))) > 1e-12:
        raise RuntimeError(f"static equilibrium did not converge: {sol.message}")
    q, u = sol.x[:n], sol.x[n:]
    d = -(model.phi_l @ q) - u
    ft = model.tyre_force(d[:, None], np.zeros((m, 1)))[:, 0]
    return dict(q=q, u=u, stroke=u / model.r[:, 0], tyre_force=ft, deflection=d)


def make_rhs(model, piece_holder):
    n, m, dof = model.n, model.m, model.dof
    phi, K, D, Qg, Minv, mug = model.phi_l, model.K, model.D, model.Qg, model.Mc_inv, (model.mu * model.g)[:, None]
    offset = model.offset_m

    def forces(t, y):
        """Accelerations and tyre forces for y [2 dof x k] (vectorized: SciPy's finite-difference
        Jacobians of BDF and Radau then cost one call, not 2 dof)."""
        q, u, qd, ud = y[:n], y[n:dof], y[dof:dof + n], y[dof + n:]
        xi, xid = MatGround.at(piece_holder[0], offset, t)
        d = xi[:, None] - phi @ q - u
        dd = xid[:, None] - phi @ qd - ud
        ft = model.tyre_force(d, dd)
        fw = model.wheel_force(u, ud)
        fq = -(K @ q) - D @ qd + Qg[:, None] + phi.T @ ft
        fu = ft - fw - mug
        return Minv @ np.vstack([fq, fu]), ft

    def rhs(t, y):
        vec = y.ndim == 1
        yy = y[:, None] if vec else y
        acc, _ = forces(t, yy)
        out = np.vstack([yy[dof:], acc])
        return out[:, 0] if vec else out

    return rhs, forces


class Budget(Exception):
    pass


class SolverFailure(RuntimeError):
    pass


def simulate(model, st, method, rtol, atol, max_wall_s=float("inf")):
    n, m, dof = model.n, model.m, model.dof
    ground = MatGround(model)
    piece = [ground.segment(0.0)]
    rhs_raw, forces = make_rhs(model, piece)
    t_start = time.perf_counter()
    cpu_start = time.process_time()
    counter = {"nfev": 0}

    def rhs(t, y):
        counter["nfev"] += 1
        if counter["nfev"] % 2000 == 0 and time.perf_counter() - t_start > max_wall_s:
            raise Budget()
        return rhs_raw(t, y)

    def jac(t, y):
        # LSODA does not use `vectorized`: give it the same one-call forward-difference Jacobian
        # that BDF and Radau build from the vectorized right-hand side (else 2 dof calls each).
        f0 = rhs(t, y)
        h = 1.49e-8 * np.maximum(1e-6, np.abs(y))  # sqrt(eps) scaled by the state
        yy = y[:, None] + np.diag(h)
        return (rhs(t, yy) - f0[:, None]) / h[None, :]

    y = np.concatenate([st["q"], st["u"], np.zeros(dof)])
    n_out = int(math.floor(T_END_S * OUTPUT_RATE_HZ + 1e-9))
    t_out = np.arange(n_out + 1) / OUTPUT_RATE_HZ
    samples = np.empty((2 * dof, n_out + 1))
    samples[:, 0] = y
    k = 1  # next sample
    offset = model.offset_m
    in_contact = np.ones(m, dtype=bool)  # static: every tyre loaded
    stops = ground.breakpoints + [T_END_S]
    t = 0.0
    stats = dict(nfev=0, njev=0, nlu=0, events=0, segments=0)

    def contact_event(i):
        def ev(tt, yy):
            x0, z0, slope = piece[0]
            xi = z0[i] + slope[i] * (SPEED_M_PER_S * tt - offset[i] - x0[i])
            return xi - model.phi_l[i] @ yy[:n] - yy[n + i]
        ev.terminal = True
        # a loaded tyre can only lift off (d falls through 0), an unloaded one only touch down
        ev.direction = -1.0 if in_contact[i] else 1.0
        return ev

    for t_stop in stops:
        while t < t_stop:
            piece[0] = ground.segment(0.5 * (t + t_stop))
            k_end = k
            while k_end <= n_out and t_out[k_end] <= t_stop + 1e-12:
                k_end += 1
            events = [contact_event(i) for i in range(m)]
            # the samples in (t, t_stop], plus t_stop itself (the restart state) when no sample is there
            t_eval = t_out[k:k_end]
            extra = t_eval.size == 0 or t_eval[-1] < t_stop - 1e-12
            if extra:
                t_eval = np.append(t_eval, t_stop)
            sol = solve_ivp(rhs, (t, t_stop), y, method=method, rtol=rtol, atol=atol, t_eval=t_eval,
                            events=events, vectorized=method in ("BDF", "Radau"),
                            **({"jac": jac} if method == "LSODA" else {}))
            stats["segments"] += 1
            stats["njev"] += int(sol.njev)
            stats["nlu"] += int(sol.nlu)
            if sol.status < 0:
                raise SolverFailure(f"solve_ivp {method} failed at t = {t}: {sol.message}")
            got = min(sol.t.size, k_end - k)
            samples[:, k:k + got] = sol.y[:, :got]
            k += got
            if sol.status == 1:  # an event: restart from it with the contact flipped
                hit = [i for i in range(m) if sol.t_events[i].size]
                i = min(hit, key=lambda j: sol.t_events[j][0])
                t, y = float(sol.t_events[i][0]), sol.y_events[i][0].copy()
                in_contact[i] = not in_contact[i]
                stats["events"] += 1
            else:
                t, y = t_stop, sol.y[:, -1].copy()
    if k != n_out + 1:
        raise RuntimeError(f"{k} of {n_out + 1} output samples produced")
    stats["nfev"] = counter["nfev"]

    # Channels at the samples (each sample on its own ground piece).
    acc = np.empty((dof, n_out + 1))
    ft = np.empty((m, n_out + 1))
    edges = [0.0] + ground.breakpoints + [T_END_S]
    for a, b in zip(edges[:-1], edges[1:]):
        sel = (t_out >= a) & (t_out <= b) if a == 0.0 else (t_out > a) & (t_out <= b)
        piece[0] = ground.segment(0.5 * (a + b))
        for tt in np.flatnonzero(sel):  # t enters the ground as a scalar
            acc_k, ft_k = forces(t_out[tt], samples[:, tt:tt + 1])
            acc[:, tt], ft[:, tt] = acc_k[:, 0], ft_k[:, 0]
    wall = time.perf_counter() - t_start
    stats["cpu_s"] = time.process_time() - cpu_start
    point_names = model.case["point_names"]
    gear_names = [gr["point"] for gr in model.case["gears"]]
    values = []
    for c in CHANNELS:
        point, qty = c.rsplit(".", 1)
        if qty == "strut_stroke":
            g = gear_names.index(point)
            values.append(samples[n + g] / model.r[g, 0] - st["stroke"][g])
        elif qty == "tyre_force":
            g = gear_names.index(point)
            values.append(ft[g] - st["tyre_force"][g])
        elif qty == "acc_z":
            values.append(model.case["phi"][point_names.index(point)] @ acc[:n])
        else:
            raise ValueError(c)
    return t_out, np.array(values), wall, stats


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--method", default="Radau", choices=["RK45", "DOP853", "LSODA", "BDF", "Radau", "RK23"])
    ap.add_argument("--rtol", type=float, default=1e-8)
    ap.add_argument("--atol", type=float, default=1e-11)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--max-wall", type=float, default=float("inf"), help="give up after this many seconds")
    ap.add_argument("--out", help=".npz for t_s, channels, values")
    ap.add_argument("--static", action="store_true", help="print the static state and exit")
    a = ap.parse_args()
    model = Model(load_case())
    st = static_state(model)
    if a.static:
        print(json.dumps({k: v.tolist() for k, v in st.items()}))
        return 0
    best, best_cpu = float("inf"), float("inf")
    try:
        for _ in range(a.repeat):
            t, values, wall, stats = simulate(model, st, a.method, a.rtol, a.atol, a.max_wall)
            best = min(best, wall)
            best_cpu = min(best_cpu, stats["cpu_s"])
        stats["cpu_s"] = best_cpu
    except Budget:
        print(json.dumps(dict(method=a.method, rtol=a.rtol, atol=a.atol, wall_s=None,
                              gave_up_after_s=a.max_wall)))
        return 3
    except SolverFailure as e:  # the SciPy method itself gave up: a result, not a crash
        print(json.dumps(dict(method=a.method, rtol=a.rtol, atol=a.atol, wall_s=None, failed=str(e))))
        return 4
    if a.out:
        tmp = a.out + f".tmp-{os.getpid()}.npz"
        np.savez(tmp, t_s=t, channels=np.array(CHANNELS), values=values)
        os.replace(tmp, a.out)
    print(json.dumps(dict(method=a.method, rtol=a.rtol, atol=a.atol, wall_s=best, repeat=a.repeat, **stats)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
