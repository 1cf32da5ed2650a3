#!/usr/bin/python3
"""SciPy reference: the paper's case 2 closed loop (paper_case2_damped: straight leader, inertial
ring frame, tanh switching, no filter limits, no cap, no wind) integrated by SciPy's
solve_ivp RK45 in process, over the same 60 s horizon, one scenario at a time.

    /usr/bin/python3 bench/scipy_floor.py                       # SciPy alone
    /usr/bin/python3 bench/scipy_floor.py --bench build/bin/ringtune_bench

With --bench, it also runs ringtune_bench's BM_Lanes cases (ns per scenario-step of the batched
simulator on paper_tune's mixed batch, metrics included) and prints ringtune's time per
scenario (x 6000 steps) against SciPy's per-scenario time, the ratio the README reports.

SciPy's tolerances are its defaults (rtol 1e-3, atol 1e-6) unless --rtol/--atol are given; the
script prints f1, f2 at t = 5 s and 10 s against the spec's check values (153.13, 17.983;
6.5433, 1.0348) so that the model is seen to be the same one. Only the RHS in NumPy, no
metrics: a lower bound on what a SciPy implementation of ringtune's evaluation would cost.
"""
import argparse
import json
import math
import subprocess
import tempfile
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

# paper_case2_damped (configs/paper_case2_damped.json).
LP0 = np.array([-300.0, -500.0, 1000.0])
V = 30.0
P0 = np.array([-350.0, -520.0, 1010.0])
V0 = np.array([25.0, 0.0, 0.0])
C = np.array([-10.0, 0.0, 0.0])
RR = 10.0
UBAR = np.array([10.0, 5.0, 5.0])
BETA = 5.0
WN, ZETA = 20.0, 0.9
MU1, MU2, K, K2, K3 = 10.0, 2.0, 0.5, 2.0, 1.0
T_END = 60.0


def vref(q):
    f1 = q[0] * q[0]
    f2 = q[1] * q[1] + q[2] * q[2] - RR * RR
    ax = f1 / (MU1 + MU2 * q[0] * q[0])
    ayz = f2 / (MU1 + MU2 * (q[1] * q[1] + q[2] * q[2]))
    return np.array([-q[0] * ax, -q[1] * ayz, -q[2] * ayz]), f1, f2


def rhs(t, y):
    p, v, xi, x1, x2 = y[0:3], y[3:6], y[6:9], y[9:12], y[12:15]
    lp = LP0 + np.array([V * t, 0.0, 0.0])
    lv = np.array([V, 0.0, 0.0])
    vr, _, _ = vref(p - lp - C)
    s = (v - lv) - vr + xi
    ud = x2 + K * xi - K2 * s - K3 * np.tanh(BETA * s)
    u = np.clip(ud, -UBAR, UBAR)
    return np.concatenate([v, u, -K * xi + (ud - u), x2,
                           WN * WN * (vr - x1) - 2.0 * ZETA * WN * x2])


def initial():
    vr, _, _ = vref(P0 - LP0 - C)
    return np.concatenate([P0, V0, np.zeros(3), vr, np.zeros(3)])


def run(rtol, atol, dense=False):
    return solve_ivp(rhs, (0.0, T_END), initial(), method="RK45", rtol=rtol, atol=atol,
                     dense_output=dense)


def bench_lanes(binary):
    # The harness's console output is its own; the JSON goes to a file of ours.
    with tempfile.NamedTemporaryFile(suffix=".json") as f:
        subprocess.run([binary, "--benchmark_filter=BM_Floor|BM_Lanes", "--benchmark_repetitions=3",
                        "--benchmark_out=" + f.name, "--benchmark_out_format=json"],
                       check=True, capture_output=True, text=True)
        doc = json.load(open(f.name))
    best = {}
    for b in doc["benchmarks"]:
        if b.get("run_type") != "iteration" or "time_per_step" not in b:
            continue
        name = b["run_name"]
        ns = 1e9 * b["time_per_step"]
        best[name] = min(best.get(name, math.inf), ns)
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--rtol", type=float, default=1e-3)
    ap.add_argument("--atol", type=float, default=1e-6)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--bench", help="ringtune_bench binary: also measure ringtune and print ratios")
    a = ap.parse_args()

    sol = run(a.rtol, a.atol, dense=True)
    if not sol.success:
        sys.exit("solve_ivp failed: " + sol.message)
    for t, spec in ((5.0, "153.13, 17.983"), (10.0, "6.5433, 1.0348")):
        y = sol.sol(t)
        _, f1, f2 = vref(y[0:3] - (LP0 + np.array([V * t, 0.0, 0.0])) - C)
        print(f"scipy f1, f2 at t = {t:g} s: {f1:.5g}, {f2:.5g} (spec: {spec})")
    times = []
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        s = run(a.rtol, a.atol)
        times.append(time.perf_counter() - t0)
    best = min(times)
    print(f"scipy solve_ivp RK45 (rtol {a.rtol:g}, atol {a.atol:g}): {len(s.t) - 1} steps, "
          f"{s.nfev} RHS evaluations, best of {a.repeats}: {1e3 * best:.1f} ms per scenario")
    if a.bench:
        lanes = bench_lanes(a.bench)
        steps = int(round(T_END / 0.01))
        for name in sorted(lanes):
            if not name.startswith("BM_Lanes"):
                continue
            per = lanes[name] * steps * 1e-9
            print(f"{name:36s} {lanes[name]:7.1f} ns/scenario-step = {1e3 * per:.3f} ms/scenario: "
                  f"{best / per:6.0f}x faster than SciPy")


if __name__ == "__main__":
    main()
