"""Dynamics benchmark: robodyn vs Pinocchio (same robot, via robot.to_urdf) vs the Robotics
Toolbox (same DH model), per call from Python and batched, for the Puma 560 and the 7-DOF Panda.

Per call: each library's Python entry point, returning a numpy array as a user gets it
(robodyn ``inverse_dynamics`` / ``mass_matrix`` / ``forward_dynamics`` / ``coriolis_matrix`` /
``gravity_torques``; Pinocchio ``rnea`` / ``crba`` / ``aba`` / ``computeCoriolisMatrix`` /
``computeGeneralizedGravity``; RTB ``rne`` / ``inertia`` / ``accel`` / ``coriolis`` / ``gravload``).
Batched: robodyn on (N, n) arrays (Rust, all cores; also reported per core), Pinocchio in a Python
loop (it has no batched Python call), RTB ``rne`` on an (N, n) trajectory.
Ratios < 1 mean robodyn is faster. Also prints the largest difference between the libraries.

Run: python benches/bench_dynamics.py [--quick] [--models puma560 panda]
"""
from __future__ import annotations

import argparse
import os

import numpy as np

import robodyn as rd
from _common import cpu_once, once, per_call, pinocchio_model, rtb_model, table
from _common import header  # noqa: E402  (CPU, SIMD level, load: every benchmark's first line)

TARGETS_US = {"rnea": 0.30, "crba": 0.25, "aba": 0.60}


def _fmt(t):
    return "-" if t is None else (f"{t * 1e6:.3f} us" if t < 1e-3 else f"{t * 1e3:.2f} ms")


def _ratio(a, b):
    return "-" if (a is None or b is None) else f"{a / b:.2f}"


def main():
    print(header())
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer repetitions")
    ap.add_argument("--models", nargs="+", default=["puma560", "panda"])
    args = ap.parse_args()
    nbatch = 20_000 if args.quick else 200_000
    nloop = 2_000 if args.quick else 20_000
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    rows, brows, checks = [], [], []
    for name in args.models:
        try:
            robot = rd.models.get(name)
        except ValueError as e:
            print(f"skip {name}: {e}")
            continue
        n = robot.dof
        rng = np.random.default_rng(0)
        q, qd, qdd = robot.random_q(rng=rng) * 0.9, rng.uniform(-1, 1, n), rng.uniform(-1, 1, n)
        Q = robot.random_q(nbatch, rng=1) * 0.9
        QD = rng.uniform(-1, 1, (nbatch, n))
        QDD = rng.uniform(-1, 1, (nbatch, n))
        tau = robot.inverse_dynamics(q, qd, qdd)
        ours = {
            "rnea": per_call(lambda: robot.inverse_dynamics(q, qd, qdd)),
            "crba": per_call(lambda: robot.mass_matrix(q)),
            "aba": per_call(lambda: robot.forward_dynamics(q, qd, tau)),
            "coriolis": per_call(lambda: robot.coriolis_matrix(q, qd)),
            "gravity": per_call(lambda: robot.gravity_torques(q)),
        }
        # pinocchio on the same robot
        pin_t = dict.fromkeys(ours)
        pm = pinocchio_model(robot)
        if pm is not None and pm.nv == n:
            import pinocchio as pin

            pd = pm.createData()
            tau_r = robot.inverse_dynamics(q, qd, qdd, friction=False, armature=False)
            pin_t = {
                "rnea": per_call(lambda: pin.rnea(pm, pd, q, qd, qdd)),
                "crba": per_call(lambda: pin.crba(pm, pd, q)),
                "aba": per_call(lambda: pin.aba(pm, pd, q, qd, tau_r)),
                "coriolis": per_call(lambda: pin.computeCoriolisMatrix(pm, pd, q, qd)),
                "gravity": per_call(lambda: pin.computeGeneralizedGravity(pm, pd, q)),
            }
            M = pin.crba(pm, pd, q).copy()
            M = np.triu(M) + np.triu(M, 1).T
            checks.append((name, "Pinocchio", max(
                np.abs(pin.rnea(pm, pd, q, qd, qdd) - tau_r).max(),
                np.abs(M - robot.mass_matrix(q, armature=False)).max(),
                np.abs(pin.aba(pm, pd, q, qd, tau_r) - robot.forward_dynamics(q, qd, tau_r, friction=False, armature=False)).max(),
            )))
            # batched: a Python loop over pin.rnea
            Qs, QDs, QDDs = Q[:nloop], QD[:nloop], QDD[:nloop]
            pin_b = once(lambda: [pin.rnea(pm, pd, a, b, c) for a, b, c in zip(Qs, QDs, QDDs)]) / nloop
        else:
            pin_b = None
        # the Robotics Toolbox's DH model of the same arm
        rtb_t = dict.fromkeys(ours)
        rm = rtb_model(name)
        rtb_b = None
        if rm is not None:
            g = [0, 0, -9.81]
            rtb_t = {
                "rnea": per_call(lambda: rm.rne(q, qd, qdd, gravity=g), repeat=3),
                "crba": per_call(lambda: rm.inertia(q), repeat=3),
                "aba": per_call(lambda: rm.accel(q, qd, tau), repeat=3),
                "coriolis": per_call(lambda: rm.coriolis(q, qd), repeat=3),
                "gravity": per_call(lambda: rm.gravload(q, gravity=g), repeat=3),
            }
            if name == "puma560":
                p = rm.nofriction(coulomb=True, viscous=True)
                for link in p.links:
                    link.Jm = 0.0
                checks.append((name, "RTB", np.abs(p.rne(q, qd, qdd, gravity=g) - robot.inverse_dynamics(q, qd, qdd, friction=False, armature=False)).max()))
            m = min(nloop, 5000)
            rtb_b = once(lambda: rm.rne(Q[:m], QD[:m], QDD[:m], gravity=g)) / m
        for key in ours:
            target = TARGETS_US.get(key)
            rows.append((name, key, _fmt(ours[key]), _fmt(pin_t[key]), _fmt(rtb_t[key]), _ratio(ours[key], pin_t[key]),
                         _ratio(ours[key], rtb_t[key]), f"{target:.2f} us" if target else "-"))
        # batched robodyn: all cores, and per core
        b_id = once(lambda: robot.inverse_dynamics(Q, QD, QDD)) / nbatch
        b_id_cpu = cpu_once(lambda: robot.inverse_dynamics(Q, QD, QDD)) / nbatch
        b_m = once(lambda: robot.mass_matrix(Q)) / nbatch
        b_fd = once(lambda: robot.forward_dynamics(Q, QD, QDD)) / nbatch
        brows.append((name, "rnea", f"{b_id * 1e9:.0f} ns", f"{b_id * cores * 1e9:.0f} ns", f"{b_id_cpu * 1e9:.0f} ns", "-" if pin_b is None else f"{pin_b * 1e9:.0f} ns",
                       "-" if rtb_b is None else f"{rtb_b * 1e9:.0f} ns", _ratio(b_id, pin_b), _ratio(b_id, rtb_b)))
        brows.append((name, "crba", f"{b_m * 1e9:.0f} ns", f"{b_m * cores * 1e9:.0f} ns", "-", "-", "-", "-", "-"))
        brows.append((name, "aba", f"{b_fd * 1e9:.0f} ns", f"{b_fd * cores * 1e9:.0f} ns", "-", "-", "-", "-", "-"))
    print(f"per call from Python (best of 5); ratio = robodyn / other; {cores} cores")
    print(table(rows, ["model", "algorithm", "robodyn", "Pinocchio", "RTB", "vs Pin", "vs RTB", "target"]))
    print()
    print(f"batched, per configuration (robodyn: {nbatch} rows in Rust on all cores; Pinocchio: Python loop; RTB: rne on a trajectory)")
    print(table(brows, ["model", "algorithm", "robodyn", "robodyn x cores", "CPU time", "Pinocchio", "RTB", "vs Pin", "vs RTB"]))
    print("(robodyn x cores = wall time x cores, an upper bound on the work per core when other jobs share the")
    print(" machine; CPU time = process CPU time over all threads per configuration, target 70 ns for the RNEA)")
    print()
    for name, lib, err in checks:
        print(f"{name}: largest difference to {lib} (tau, M, qdd, rigid bodies): {err:.1e}")


if __name__ == "__main__":
    main()
