#!/usr/bin/env python3
"""Independent reference implementation of the 6-DOF REMUS 100 of auvpf (SPEC §17).

Written from SPEC.md §17 (normative) alone -- the coefficient list, the force listing,
the mass-matrix rows, the zyx Euler kinematics and the actuator rules of §10 -- NOT from
the Rust sources, so that it can check the Rust 6-DOF plant
(``crates/auvpf-sim/src/plant/six_dof.rs``) independently. Standard library only.

What it implements
------------------
* The plant: state (x, y, z, phi, theta, psi, u, v, w, p, q, r, n, delta_s, delta_r);
  M nu_dot = tau with the full 6x6 mass matrix of SPEC §17 inverted once by Gauss-Jordan
  elimination (no use of its block structure); tau exactly as SPEC §17 lists it;
  eta_dot = J(eta) nu with R = Rz(psi) Ry(theta) Rx(phi) built as a matrix product and
  T(Theta) as printed in Fossen 2021; actuators n_dot = (n_cmd - n)/T_n,
  delta_dot = clip((delta_cmd - delta)/T_delta, +-rate_max) for the stern plane and the
  rudder (rudder defaults = stern plane's, SPEC §17); commands clipped to +-n_max,
  +-delta_max; all 15 states in one classic RK4 step per sample (or ``rk4_substeps``),
  commands held over the sample. A state with |theta| > 80 deg is refused (exit 3).
* Open-loop drivers:
  - ``schedule``: rows [t, n, delta_s, delta_r]; a row holds from the first sample whose
    t_k = k*T satisfies t_k >= t;
  - ``zigzag``: a heading-triggered horizontal zig-zag: the rudder starts at
    ``rudder_trim + amplitude`` (delta_r > 0 turns the nose to port, so psi falls); when
    psi - psi(0) <= -switch the rudder goes to ``rudder_trim - amplitude``, when
    psi - psi(0) >= +switch back to ``+ amplitude``; decided at each sample from the state
    at t_k, before the step; n and delta_s held at given values.
* ``--trim U``: the straight, level trim at surge speed U (p = q = r = 0, nu_dot = 0,
  z_dot = 0) by Newton's method with a forward-difference Jacobian, printed as JSON.

Input (JSON; every key required unless marked):
    {"sample_time": 0.001, "duration": 60.0, "every": 100, "rk4_substeps": 1 (opt.),
     "K_Q": null (opt.; a number replaces SPEC's K_Q, e.g. 0 for the vertical-plane test),
     "actuators": {... opt., SI, keys T_n T_delta delta_max delta_rate_max n_max
                   rudder_T_delta rudder_delta_max rudder_delta_rate_max},
     "initial": {"x":..,"y":..,"z":..,"phi":..,"theta":..,"psi":..,"u":..,"v":..,"w":..,
                 "p":..,"q":..,"r":..,"n":..,"delta_s":..,"delta_r":..},
     "schedule": [[t, n, delta_s, delta_r], ...]            (one of the two)
     "zigzag": {"n": .., "delta_s": .., "rudder_trim": .., "amplitude": .., "switch": ..}}

Output (CSV, header first, every value repr(float)), every ``every``-th sample and the
last: t, x, y, z, phi, theta, psi, u, v, w, p, q, r, n, delta, delta_r, n_cmd, delta_cmd,
delta_r_cmd (``delta`` is the stern plane, as in the vertical plane; the commands are
those held from t_k to t_{k+1}).

Usage:
    python3 reference/remus6dof_reference.py RUN.json --out OUT.csv
    python3 reference/remus6dof_reference.py --trim 1.5
"""

import argparse
import csv
import json
import math
import sys

# --------------------------------------------------------------------------------------
# SPEC §17 coefficients (Prestero 2001), SI, SNAME axes, origin at the centre of buoyancy
# --------------------------------------------------------------------------------------

G = 9.81
RPM = 2.0 * math.pi / 60.0

C = {
    "W": 299.0, "B": 308.0, "zg": 0.0196,
    "Ixx": 0.177, "Iyy": 3.45, "Izz": 3.45,
    # added mass
    "Xud": -0.93, "Yvd": -35.5, "Yrd": 1.93, "Zwd": -35.5, "Zqd": -1.93,
    "Kpd": -0.0704, "Mwd": -1.93, "Mqd": -4.88, "Nvd": 1.93, "Nrd": -4.88,
    # drag
    "Xuu": -1.62, "Yvv": -1310.0, "Yrr": 0.632, "Zww": -131.0, "Zqq": -0.632,
    "Kpp": -0.130, "Mww": 3.18, "Mqq": -188.0, "Nvv": -3.18, "Nrr": -94.0,
    # lift (totals)
    "Yuv": -28.6, "Zuw": -28.6, "Muw": 24.0, "Nuv": -24.0,
    "Yur": 5.22, "Zuq": -5.22, "Muq": -2.00, "Nur": -2.00,
    # cross terms
    "Xwq": -35.5, "Xqq": -1.93, "Xvr": 35.5, "Xrr": -1.93, "Ywp": 35.5, "Ypq": 1.93,
    "Zvp": -35.5, "Zrp": 1.93, "Mvp": -1.93, "Mrp": 4.86, "Nwp": -1.93, "Npq": -4.86,
    # fins (per rad)
    "Yuudr": 9.64, "Zuuds": -9.64, "Muuds": -6.15, "Nuudr": -6.15,
    # propeller
    "KT": 1.5698e-4,
    "KQ": -0.543 / (1500.0 * RPM) ** 2,  # computed, not rounded
}
C["m"] = C["W"] / G

DEFAULT_ACTUATORS = {
    "T_n": 1.0, "T_delta": 0.1,
    "delta_max": math.radians(15.0), "delta_rate_max": math.radians(30.0),
    "n_max": 2500.0 * RPM,
}
PITCH_LIMIT = math.radians(80.0)

STATE = ["x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
         "n", "delta_s", "delta_r"]
COLUMNS = ["t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
           "n", "delta", "delta_r", "n_cmd", "delta_cmd", "delta_r_cmd"]


# --------------------------------------------------------------------------------------
# Mass matrix: the six rows of SPEC §17, inverted by Gauss-Jordan with partial pivoting
# --------------------------------------------------------------------------------------

def mass_matrix(c):
    m, zg = c["m"], c["zg"]
    return [
        [m - c["Xud"], 0.0, 0.0, 0.0, m * zg, 0.0],
        [0.0, m - c["Yvd"], 0.0, -m * zg, 0.0, -c["Yrd"]],
        [0.0, 0.0, m - c["Zwd"], 0.0, -c["Zqd"], 0.0],
        [0.0, -m * zg, 0.0, c["Ixx"] - c["Kpd"], 0.0, 0.0],
        [m * zg, 0.0, -c["Mwd"], 0.0, c["Iyy"] - c["Mqd"], 0.0],
        [0.0, -c["Nvd"], 0.0, 0.0, 0.0, c["Izz"] - c["Nrd"]],
    ]


def invert(a):
    n = len(a)
    aug = [list(row) + [1.0 if i == j else 0.0 for j in range(n)] for i, row in enumerate(a)]
    for col in range(n):
        piv = max(range(col, n), key=lambda i: abs(aug[i][col]))
        if aug[piv][col] == 0.0:
            raise ZeroDivisionError("singular mass matrix")
        aug[col], aug[piv] = aug[piv], aug[col]
        p = aug[col][col]
        aug[col] = [v / p for v in aug[col]]
        for i in range(n):
            if i != col and aug[i][col] != 0.0:
                f = aug[i][col]
                aug[i] = [vi - f * vc for vi, vc in zip(aug[i], aug[col])]
    return [row[n:] for row in aug]


# --------------------------------------------------------------------------------------
# Generalised forces (SPEC §17's listing)
# --------------------------------------------------------------------------------------

def tau(c, phi, theta, nu, n, ds, dr):
    u, v, w, p, q, r = nu
    m, zg, W, B = c["m"], c["zg"], c["W"], c["B"]
    sf, cf, st, ct = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    Xprop = c["KT"] * n * abs(n)
    Kprop = c["KQ"] * n * abs(n)
    X = (-(W - B) * st + c["Xuu"] * u * abs(u) + (c["Xwq"] - m) * w * q + c["Xqq"] * q * q
         + (c["Xvr"] + m) * v * r + c["Xrr"] * r * r - m * zg * p * r + Xprop)
    Y = ((W - B) * ct * sf + c["Yvv"] * v * abs(v) + c["Yrr"] * r * abs(r) + c["Yuv"] * u * v
         + (c["Ywp"] + m) * w * p + (c["Yur"] - m) * u * r - m * zg * q * r + c["Ypq"] * p * q
         + c["Yuudr"] * u * u * dr)
    Z = ((W - B) * ct * cf + c["Zww"] * w * abs(w) + c["Zqq"] * q * abs(q) + c["Zuw"] * u * w
         + (c["Zuq"] + m) * u * q + (c["Zvp"] - m) * v * p + m * zg * (p * p + q * q)
         + c["Zrp"] * r * p + c["Zuuds"] * u * u * ds)
    K = (-zg * W * ct * sf + c["Kpp"] * p * abs(p) - (c["Izz"] - c["Iyy"]) * q * r
         - m * zg * w * p + m * zg * u * r + Kprop)
    M = (-zg * W * st + c["Mww"] * w * abs(w) + c["Mqq"] * q * abs(q)
         + (c["Mrp"] - (c["Ixx"] - c["Izz"])) * r * p + m * zg * (v * r - w * q)
         + c["Muq"] * u * q + c["Muw"] * u * w + c["Mvp"] * v * p + c["Muuds"] * u * u * ds)
    N = (c["Nvv"] * v * abs(v) + c["Nrr"] * r * abs(r) + c["Nuv"] * u * v
         + (c["Npq"] - (c["Iyy"] - c["Ixx"])) * p * q + c["Nwp"] * w * p + c["Nur"] * u * r
         + c["Nuudr"] * u * u * dr)
    return [X, Y, Z, K, M, N]


# --------------------------------------------------------------------------------------
# Kinematics: eta_dot = J(eta) nu, zyx Euler angles
# --------------------------------------------------------------------------------------

def matmul(a, b):
    return [[a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j] for j in range(3)]
            for i in range(3)]


def rotation(phi, theta, psi):
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    rz = [[cp, -sp, 0.0], [sp, cp, 0.0], [0.0, 0.0, 1.0]]
    ry = [[ct, 0.0, st], [0.0, 1.0, 0.0], [-st, 0.0, ct]]
    rx = [[1.0, 0.0, 0.0], [0.0, cf, -sf], [0.0, sf, cf]]
    return matmul(rz, matmul(ry, rx))


def euler_rates(phi, theta):
    cf, sf = math.cos(phi), math.sin(phi)
    ct, tt = math.cos(theta), math.tan(theta)
    return [[1.0, sf * tt, cf * tt], [0.0, cf, -sf], [0.0, sf / ct, cf / ct]]


def clip(x, lim):
    return max(-lim, min(lim, x))


class Plant:
    def __init__(self, c, act):
        self.c = c
        self.minv = invert(mass_matrix(c))
        self.act = act
        self.rudder = {
            "T": act.get("rudder_T_delta", act["T_delta"]),
            "max": act.get("rudder_delta_max", act["delta_max"]),
            "rate": act.get("rudder_delta_rate_max", act["delta_rate_max"]),
        }

    def derivative(self, y, cmd):
        x, yy, z, phi, theta, psi, u, v, w, p, q, r, n, ds, dr = y
        R = rotation(phi, theta, psi)
        Tm = euler_rates(phi, theta)
        lin = [R[i][0] * u + R[i][1] * v + R[i][2] * w for i in range(3)]
        ang = [Tm[i][0] * p + Tm[i][1] * q + Tm[i][2] * r for i in range(3)]
        t = tau(self.c, phi, theta, (u, v, w, p, q, r), n, ds, dr)
        t0, t1, t2, t3, t4, t5 = t
        acc = [a0 * t0 + a1 * t1 + a2 * t2 + a3 * t3 + a4 * t4 + a5 * t5
               for a0, a1, a2, a3, a4, a5 in self.minv]
        a = self.act
        n_dot = (cmd[0] - n) / a["T_n"]
        ds_dot = clip((cmd[1] - ds) / a["T_delta"], a["delta_rate_max"])
        dr_dot = clip((cmd[2] - dr) / self.rudder["T"], self.rudder["rate"])
        return lin + ang + acc + [n_dot, ds_dot, dr_dot]

    def clip_command(self, n, ds, dr):
        return (clip(n, self.act["n_max"]), clip(ds, self.act["delta_max"]),
                clip(dr, self.rudder["max"]))

    def rk4(self, y, h, cmd):
        k1 = self.derivative(y, cmd)
        k2 = self.derivative([a + 0.5 * h * b for a, b in zip(y, k1)], cmd)
        k3 = self.derivative([a + 0.5 * h * b for a, b in zip(y, k2)], cmd)
        k4 = self.derivative([a + h * b for a, b in zip(y, k3)], cmd)
        return [a + h / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
                for a, b1, b2, b3, b4 in zip(y, k1, k2, k3, k4)]


# --------------------------------------------------------------------------------------
# Trim (straight, level): unknowns theta, phi, v, w, n, delta_s, delta_r
# --------------------------------------------------------------------------------------

def trim(plant, U):
    def residual(x):
        theta, phi, v, w, n, ds, dr = x
        y = [0.0, 0.0, 0.0, phi, theta, 0.0, U, v, w, 0.0, 0.0, 0.0, n, ds, dr]
        d = plant.derivative(y, (n, ds, dr))
        return d[6:12] + [d[2]]

    x = [0.0, 0.0, 0.0, 0.0, 150.0, 0.0, 0.0]
    for _ in range(100):
        f = residual(x)
        jac = [[0.0] * 7 for _ in range(7)]
        for j in range(7):
            h = 1e-7 * max(1.0, abs(x[j]))
            xp = list(x)
            xp[j] += h
            fp = residual(xp)
            for i in range(7):
                jac[i][j] = (fp[i] - f[i]) / h
        inv = invert(jac)
        step = [sum(inv[i][k] * f[k] for k in range(7)) for i in range(7)]
        x = [a - b for a, b in zip(x, step)]
        if max(abs(s) for s in step) < 1e-13:
            break
    theta, phi, v, w, n, ds, dr = x
    return {"u": U, "theta": theta, "phi": phi, "v": v, "w": w, "n": n,
            "delta_s": ds, "delta_r": dr}


# --------------------------------------------------------------------------------------
# Runs
# --------------------------------------------------------------------------------------

def run(spec, out):
    c = dict(C)
    if spec.get("K_Q") is not None:
        c["KQ"] = float(spec["K_Q"])
    act = dict(DEFAULT_ACTUATORS)
    act.update(spec.get("actuators") or {})
    plant = Plant(c, act)
    T = float(spec["sample_time"])
    sub = int(spec.get("rk4_substeps", 1))
    steps = int(round(float(spec["duration"]) / T))
    every = int(spec["every"])
    y = [float(spec["initial"][k]) for k in STATE]
    schedule = spec.get("schedule")
    zz = spec.get("zigzag")
    if (schedule is None) == (zz is None):
        sys.exit("give exactly one of 'schedule' and 'zigzag'")
    psi0 = y[5]
    zz_rudder = None if zz is None else zz["rudder_trim"] + zz["amplitude"]

    def command(k):
        nonlocal zz_rudder
        if schedule is not None:
            t_k = k * T
            row = schedule[0]
            for candidate in schedule:
                if t_k >= candidate[0]:
                    row = candidate
            return plant.clip_command(row[1], row[2], row[3])
        dpsi = y[5] - psi0
        if dpsi <= -zz["switch"]:
            zz_rudder = zz["rudder_trim"] - zz["amplitude"]
        elif dpsi >= zz["switch"]:
            zz_rudder = zz["rudder_trim"] + zz["amplitude"]
        return plant.clip_command(zz["n"], zz["delta_s"], zz_rudder)

    with open(out, "w", newline="") as f:
        wr = csv.writer(f)
        wr.writerow(COLUMNS)
        for k in range(steps + 1):
            if abs(y[4]) > PITCH_LIMIT:
                print(f"theta = {math.degrees(y[4]):.2f} deg at t = {k * T} s: beyond 80 deg",
                      file=sys.stderr)
                sys.exit(3)
            cmd = command(k)
            if k % every == 0 or k == steps:
                wr.writerow([repr(float(v)) for v in [k * T] + y + list(cmd)])
            if k == steps:
                break
            h = T / sub
            for _ in range(sub):
                y = plant.rk4(y, h, cmd)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run", nargs="?", help="run description (JSON)")
    ap.add_argument("--out", help="CSV output")
    ap.add_argument("--trim", type=float, help="print the level trim at this speed (m/s)")
    ap.add_argument("--K_Q", type=float, default=None, help="replace K_Q for --trim")
    a = ap.parse_args()
    if a.trim is not None:
        c = dict(C)
        if a.K_Q is not None:
            c["KQ"] = a.K_Q
        print(json.dumps(trim(Plant(c, DEFAULT_ACTUATORS), a.trim)))
        return
    if not a.run or not a.out:
        ap.error("give RUN.json and --out, or --trim U")
    with open(a.run) as f:
        run(json.load(f), a.out)


if __name__ == "__main__":
    main()
