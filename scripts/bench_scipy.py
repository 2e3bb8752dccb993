#!/usr/bin/env python3
"""The paper's 10 s transient integrated by SciPy's solve_ivp, for comparison
with stickslip's CVODE run with exact stick/slip events.

The model is the one a careful user of a generic integrator would write: the
consistent equations of motion (doc/model.md section 3) in absolute coordinates
and the friction law extended as an odd function, sign(s) tau(|s|), with
tau = tau0 below b.  There is no stuck mode: at zero slip the law jumps from
-0.1 to +0.1, which is what generic integrators struggle with.

Usage: bench_scipy.py REF_JSON [TIME_LIMIT_S]
REF_JSON is one line of `bench_sim --json` output (the reference values).
Prints one JSON object per line: method, rtol, status, seconds, errors."""
import json
import math
import multiprocessing as mp
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

Q, r, v, u = 82e3, 0.625, 2.0, 3.65
k1, kr, I1, I2, Ir = 763e4, 34e4, 185.0, 210.0, 55.0
M0, Km = 15300.0, -10000.0
tau0, a, b, c, alpha, beta = 0.1, 1.14, 1e-5, 5.69, 0.212, 0.811


def tau_pos(s):
    if s <= b:
        return tau0
    return tau0 + a * (s - b) ** alpha * math.exp(-c * s ** beta)


def tau_odd(s):
    if s > 0:
        return tau_pos(s)
    if s < 0:
        return -tau_pos(-s)
    return 0.0


def rhs(t, y):
    p1, p2, pr, w1, w2, wr = y
    Mt1 = r * Q * tau_odd(r * w1 - v)
    Mt2 = r * Q * tau_odd(r * w2 - v)
    Mm = M0 + Km * (wr - u * v / r)
    d = p1 - p2
    e = u * p2 - pr
    return [w1, w2, wr,
            (-k1 * d - Mt1) / I1,
            (k1 * d - kr * u * e - Mt2) / I2,
            (kr * e + Mm) / Ir]


def worker(method, rtol, atol, queue):
    y0 = [0, 0, 0, v / r, v / r, u * v / r]
    t_eval = np.linspace(0, 10, 10001)
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0, 10), y0, method=method, rtol=rtol, atol=atol, t_eval=t_eval)
    dt = time.perf_counter() - t0
    out = {"status": "finished" if sol.success else "failed: " + str(sol.message),
           "seconds": dt, "nfev": int(sol.nfev)}
    if sol.t.size and sol.t[-1] >= 10 - 1e-9:
        mask = sol.t >= 5
        w1 = sol.y[3][mask]
        tt = sol.t[mask]
        out["wmax"] = float(w1.max())
        out["wmin"] = float(w1.min())
        lvl = 0.5 * (w1.max() + w1.min())
        ups = [tt[i] for i in range(1, len(w1)) if w1[i - 1] < lvl <= w1[i]]
        out["period"] = float((ups[-1] - ups[0]) / (len(ups) - 1)) if len(ups) > 1 else float("nan")
    queue.put(out)


def main():
    ref = json.loads(open(sys.argv[1]).readline())
    limit = float(sys.argv[2]) if len(sys.argv) > 2 else 60.0
    # The tolerances (as stickslip's: atol 1e-10), then SciPy's
    # defaults (rtol 1e-3, atol 1e-6), which is what a casual run uses.
    cases = [(m, rt, 1e-10) for rt in (1e-6, 1e-8) for m in ("RK45", "LSODA", "Radau")]
    cases += [(m, 1e-3, 1e-6) for m in ("RK45", "LSODA", "Radau")]
    for method, rtol, atol in cases:
        if True:
            q = mp.Queue()
            p = mp.Process(target=worker, args=(method, rtol, atol, q))
            t0 = time.perf_counter()
            p.start()
            p.join(limit)
            row = {"tool": "scipy " + __import__("scipy").__version__, "method": method,
                   "rtol": rtol, "atol": atol}
            if p.is_alive():
                p.terminate()
                p.join()
                row.update(status="timed out after %g s" % limit, seconds=limit)
            else:
                try:
                    row.update(q.get(timeout=5))
                except Exception:
                    row.update(status="crashed", seconds=time.perf_counter() - t0)
            if "wmax" in row:
                row["err_wmax"] = row["wmax"] - ref["ref_wmax"]
                row["err_wmin"] = row["wmin"] - ref["ref_wmin"]
                row["err_period"] = row["period"] - ref["ref_period"]
                row["right_cycle"] = bool(abs(row["err_wmax"]) < 1e-2 * ref["ref_wmax"] and
                                          abs(row["err_period"]) < 1e-2 * ref["ref_period"])
            print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
