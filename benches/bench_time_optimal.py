"""TOPP-RA: robodyn (Rust, its own RNEA) against toppra (seidel solver, Pinocchio's rnea as
inv_dyn), side by side in one run, on the Panda (example-robot-data's URDF, fingers fixed).

Paths: cubic splines through 5 random waypoints within 60 % of the joint ranges; limits: the
Panda's datasheet velocities and accelerations, plus torque limits that bind (1.25 x the largest
gravity torque on the path, at least 30 % of the datasheet). Both run on the same grid
(N = 100, 500, 1000 gridpoints, interpolation scheme) without robodyn's dense check, so the two
do the same work; the durations are compared. "public ms" times robodyn's public call
`rt.time_optimal(rt.spline_path(w), ...)` (argument checks, the dense check between gridpoints,
the Trajectory); "check %" is the dense check's share of it (its torques batched through the
chain RNEA, 64 intervals at a time). Per gridpoint cost split of the timed call: dynamics (the
torque coefficients: three batched RNEA passes), LPs (backward and forward passes), the rest (the
spline, argument conversion, the output arrays, sampling 64 times).

The case "v+a+user" adds a user second-order constraint (the weighted joint acceleration
w . qdd in [-6, 6], w = (1, -1, 1, -1, 1, -1, 1)): robodyn's PathConstraint (rows built from the
spline at the grid) against toppra's generic SecondOrderConstraint (a Python inv_dyn).

Run: python benches/bench_time_optimal.py [--paths 5] [--quick]
"""
import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import header  # noqa: E402  (CPU, SIMD level, load: every benchmark's first line)
import robodyn as rd  # noqa: E402
import robodyn.trajectory as rt  # noqa: E402
from test_time_optimal_toppra import (AMAX, VMAX, binding_tau, panda_pair, random_waypoints,  # noqa: E402
                                      robodyn_duration, toppra_duration)

#: the user constraint of the "v+a+user" case: w . qdd in [-USER_BOUND, USER_BOUND]
WEIGHTS = np.array([1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0])
USER_BOUND = 6.0


def toppra_user(w, grid):
    """toppra with joint v and a limits and its SecondOrderConstraint for w . qdd"""
    import toppra
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    path = toppra.SplineInterpolator(np.linspace(0, 1, len(w)), w, bc_type="not-a-knot")
    cons = [constraint.JointVelocityConstraint(np.column_stack([-VMAX, VMAX])),
            constraint.JointAccelerationConstraint(np.column_stack([-AMAX, AMAX])),
            constraint.SecondOrderConstraint(lambda q, qd, qdd: np.array([WEIGHTS @ qdd]),
                                             lambda q: np.array([[1.0], [-1.0]]),
                                             lambda q: np.array([USER_BOUND, USER_BOUND]), dof=7)]
    sd = algo.TOPPRA(cons, path, gridpoints=grid, solver_wrapper="seidel").compute_parameterization(0, 0)[1]
    return float(np.sum(2 * np.diff(grid) / (sd[:-1] + sd[1:])))


def robodyn_user(w, grid, check=False):
    """robodyn on the same problem: the user rows from the spline at the grid, then the LPs"""
    p = rt.spline_path(w)
    m = len(grid)
    rows = (np.ascontiguousarray(p(grid, 1) @ WEIGHTS)[:, None], np.ascontiguousarray(p(grid, 2) @ WEIGHTS)[:, None],
            np.zeros((m, 1)), np.full((m, 1), -USER_BOUND), np.full((m, 1), USER_BOUND))
    sol = rd._core._time_optimal(p.breaks, p.coef, p.n, grid, np.stack([-VMAX, VMAX]), np.stack([-AMAX, AMAX]), None,
                                 None, "interpolation", 0.0, 0.0, False, 4 if check else 0, constraints=rows,
                                 mvc=False)
    return float(sol["t"][-1]), sol


def best(f, reps):
    """the fastest of reps runs and its output"""
    runs = []
    for _ in range(reps):
        t0 = time.perf_counter()
        out = f()
        runs.append((time.perf_counter() - t0, out))
    return min(runs, key=lambda r: r[0])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--paths", type=int, default=5)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    print(header())
    robot, model, data = panda_pair()
    rng = np.random.default_rng(7)
    paths = [random_waypoints(robot, rng) for _ in range(2 if args.quick else args.paths)]
    reps = 2 if args.quick else 3
    print(f"TOPP-RA on the Panda, {len(paths)} random 5-waypoint paths, best of {reps}; load: {os.getloadavg()[0]:.1f}")
    print(f"{'case':<10}{'N':>6}{'toppra ms':>11}{'robodyn ms':>12}{'ratio':>9}{'public ms':>11}{'check %':>9}"
          f"{'max |dT|/T':>12}{'ns/gp dyn':>11}{'ns/gp LP':>10}{'ns/gp rest':>11}")
    for case in ("v+a", "v+a+tau", "v+a+user"):
        for N in (100, 500, 1000):
            tp, tr_, tc, chk, dts, split = [], [], [], [], [], np.zeros(3)
            for w in paths:
                tau = binding_tau(robot, w) if case == "v+a+tau" else None
                grid = np.linspace(0, 1, N)
                user = case == "v+a+user"
                if user:
                    t_peer, d_peer = best(lambda: toppra_user(w, grid), reps)
                else:
                    t_peer, d_peer = best(lambda: toppra_duration(w, grid, VMAX, AMAX, tau, model, data), reps)
                # robodyn: the whole call from Python (spline coefficients in, timed trajectory out)
                p = rt.spline_path(w)

                def ours():
                    d, sol = robodyn_user(w, grid) if user else robodyn_duration(robot, w, grid, VMAX, AMAX, tau)
                    tt = np.linspace(0, d, 64)
                    rd._core._time_optimal_sample(p.breaks, p.coef, p.n, sol["grid"], sol["x"], sol["u"], sol["t"], tt)
                    return d, sol
                t_ours, (d_ours, sol) = best(ours, reps)
                # the public call: validation, the dense check (robodyn's default), the Trajectory
                cons = [rt.PathConstraint((p(grid, 1) @ WEIGHTS)[:, None], (p(grid, 2) @ WEIGHTS)[:, None], 0.0, -USER_BOUND,
                                         USER_BOUND)]
                t_chk, tr = best(lambda: rt.time_optimal(rt.spline_path(w), robot, VMAX, AMAX, tau, gridpoints=grid,
                                                        friction=False, constraints=cons if user else None), reps)
                tp.append(t_peer)
                tr_.append(t_ours)
                tc.append(t_chk)
                chk.append(tr.solution["seconds"][2])
                dts.append(abs(d_ours - d_peer) / d_peer)
                dyn, lp, _ = sol["seconds"]
                split += np.array([dyn, lp, max(t_ours - dyn - lp, 0.0)]) / N
            tp, tr_, tc, chk = np.sum(tp), np.sum(tr_), np.sum(tc), np.sum(chk)
            split = split / len(paths) * 1e9
            print(f"{case:<10}{N:>6}{tp / len(paths) * 1e3:>11.2f}{tr_ / len(paths) * 1e3:>12.3f}{tr_ / tp:>8.4f}x"
                  f"{tc / len(paths) * 1e3:>11.3f}{100 * chk / tc:>8.0f}%{max(dts):>12.1e}{split[0]:>11.0f}{split[1]:>10.0f}{split[2]:>11.0f}")
    print("CPU: 2-core AMD EPYC, AVX2 + FMA, no AVX-512 (shared with other jobs: ratios, not absolute times)")


if __name__ == "__main__":
    main()
