"""The paper's plain method in Python and numpy: the reference `scripts/bench.sh` times
`roadid identify` against, end to end from a cold process on the same log.

Per wheel: slip (Eq. 1-2), the tyre force by scalar RLS with a forgetting factor on the
wheel's dynamics J*dw/dt = T - R*Fx (a Python loop, as a straightforward port writes it),
the normal load by static load and longitudinal load transfer, mu = Fx/Fz, then each road's
Burckhardt curve scored over the window [t-T, t] by running sums (numpy), the best road and
its mu_max; below the minimum slip the last result is held. Writes one CSV row per sample
and wheel (time, wheel, slip, mu, fx, fz, road, mu_max), numbers at six significant
digits. Not roadid's estimator (no gates, no confidence); the same work, for timing.

Usage: paper_numpy.py LOG.csv CONFIG.json OUT.csv
"""

import json
import sys

import numpy as np


def main(log_path, config_path, out_path):
    config = json.load(open(config_path))
    v, e, roads = config["vehicle"], config["estimator"], config["roads"]
    data = np.genfromtxt(log_path, delimiter=",", names=True, dtype=float)
    names = data.dtype.names
    col = lambda prefix: data[next(n for n in names if n.split("_")[0] == prefix.split("_")[0]
                                   and n.startswith(prefix))]
    t, vx, ax = col("time"), col("vx"), col("ax")
    dt = np.gradient(t)
    g, m, L = 9.80665, v["mass_kg"], v["wheelbase_m"]
    lf, lr, h, R, J = (v["cg_to_front_axle_m"], v["cg_to_rear_axle_m"], v["cg_height_m"],
                       v["wheel_radius_m"], v["wheel_inertia_kg_m2"])
    lam, window, min_slip = e["forgetting_factor"], e["window_s"], e["min_slip"]
    n_win = max(1, int(round(window / np.median(dt))))
    c = np.array([[r["c1"], r["c2"], r["c3"]] for r in roads])
    s_grid = np.linspace(0, 1, 10001)
    curves = c[:, :1] * (1 - np.exp(-c[:, 1:2] * s_grid)) - c[:, 2:3] * s_grid
    mu_max = curves.max(axis=1)
    rows = []
    for k, wheel in enumerate(["fl", "fr", "rl", "rr"]):
        w, T = col(f"omega_{wheel}"), col(f"torque_{wheel}")
        rim = w * R
        slip = np.where(rim > vx, (rim - vx) / np.maximum(rim, 1e-9), (vx - rim) / np.maximum(vx, 1e-9))
        slip = np.clip(np.where(vx > e["min_speed_m_s"], slip, 0.0), 0, 1)
        y = T - J * np.gradient(w, t)          # = R * Fx
        fx = np.empty_like(y)
        theta, p = 0.0, e["initial_gain"]
        for i in range(len(y)):               # scalar RLS, regressor R
            gain = p * R / (lam + R * p * R)
            theta += gain * (y[i] - R * theta)
            p = min((p - gain * R * p) / lam, e["max_gain"])
            fx[i] = theta
        front = k < 2
        static = m * g * (lr if front else lf) / L / 2
        fz = static + (-1 if front else 1) * m * ax * h / L / 2
        mu = np.abs(fx) / np.maximum(fz, 1.0)
        fit = c[:, :1] * (1 - np.exp(-c[:, 1:2] * slip)) - c[:, 2:3] * slip
        err = np.cumsum((fit - mu) ** 2, axis=1)
        err[:, n_win:] = err[:, n_win:] - err[:, :-n_win]
        best = err.argmin(axis=0)
        excited = slip >= min_slip
        index = np.where(excited, np.arange(len(t)), -1)
        held = np.maximum.accumulate(index)
        road = np.where(held >= 0, best[np.maximum(held, 0)], -1)
        rows.append((wheel, slip, mu, fx, fz, road))
    names_r = np.array([r["name"] for r in roads] + [""])
    with open(out_path, "w") as out:
        out.write("time,wheel,slip,mu,fx,fz,road,mu_max\n")
        for i in range(len(t)):
            for wheel, slip, mu, fx, fz, road in rows:
                r = road[i]
                mm = "%.6g" % mu_max[r] if r >= 0 else ""
                out.write("%.17g,%s,%.6g,%.6g,%.6g,%.6g,%s,%s\n"
                          % (t[i], wheel, slip[i], mu[i], fx[i], fz[i], names_r[r], mm))


if __name__ == "__main__":
    main(*sys.argv[1:4])
