"""URDF robots on the chain kernels: robodyn vs Pinocchio on the same URDF files, side by side.

Robots: example-robot-data's UR5 (``robots/ur_description/urdf/ur5_robot.urdf``) and Panda
(``panda_description/urdf/panda.urdf``, fingers held fixed), and a random 6-joint serial chain
with arbitrary rpy origins and axes. Each is loaded three ways in one run:

- ``robodyn``: ``Robot.from_urdf`` (a serial chain is rebuilt on its modified-DH frames and runs on
  the chain kernels, ``model/canonical.rs``);
- ``URDF frames``: the same file on its own link frames (``_core.model_from_urdf(..., fast=False)``,
  the general algorithms: what ``from_urdf`` did before the canonical form);
- ``Pinocchio``: ``pinocchio.buildModelFromXML`` of the same text.

Per call from Python (process CPU time, so that other jobs on a shared machine do not count;
best of interleaved rounds): RNEA, CRBA, ABA and the tool Jacobian (Pinocchio ``rnea``, ``crba``,
``aba``, ``computeFrameJacobian(LOCAL_WORLD_ALIGNED)`` on the tool frame). Batched, per
configuration per core (process CPU time over all threads / N): FK of the tool and RNEA on (N, n)
arrays; Pinocchio in a Python loop for reference. Ratios < 1 mean robodyn is faster; targets:
RNEA, CRBA, ABA <= 0.35x Pinocchio, Jacobian <= 0.5x, batched FK <= 20 ns, RNEA <= 70 ns.

Run: python benches/bench_urdf.py [--quick]
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

# one BLAS thread: OpenBLAS's idle threads spin after each numpy call, and process CPU time (what
# this benchmark reads) would count their spinning against whichever call is being timed (a perf
# profile of robot.jacobian in a loop: 6 % of the samples in blas_thread_server)
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import robodyn as rd  # noqa: E402
from robodyn import _core  # noqa: E402
from _common import cpu_once, cpu_per_call, once, table  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from test_urdf_fast import ERD, rpy_chain_urdf  # noqa: E402
from _common import header  # noqa: E402  (CPU, SIMD level, load: every benchmark's first line)

TARGETS = {"rnea": 0.35, "crba": 0.35, "aba": 0.35, "jacobian": 0.5}
BATCH_TARGETS_NS = {"fk": 20.0, "rnea": 70.0}


def robots():
    out = []
    if ERD is not None:
        out.append(("UR5", (ERD / "ur_description/urdf/ur5_robot.urdf").read_text()))
        out.append(("Panda", (ERD / "panda_description/urdf/panda.urdf").read_text().replace('type="prismatic"', 'type="fixed"')))
    else:
        print("example-robot-data not installed: UR5 and Panda skipped")
    out.append(("rpy chain", rpy_chain_urdf(1, "gggggg")))
    return out


def tool_frame(pm, pd, robot, q):
    """Pinocchio's frame at robodyn's tool pose"""
    import pinocchio as pin

    pin.framesForwardKinematics(pm, pd, q)
    T = robot.fk(q)
    errs = [np.abs(pd.oMf[f].homogeneous - T).max() for f in range(pm.nframes)]
    f = int(np.argmin(errs))
    assert errs[f] < 1e-9, f"no Pinocchio frame at the tool (closest {errs[f]:.1e})"
    return f


def main():
    print(header())
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer configurations in the batches")
    ap.add_argument("--fresh-data", action="store_true", help="Pinocchio: a fresh Data for each algorithm")
    ap.add_argument("--rounds", type=int, default=5, help="interleaved timing rounds per call (best of all)")
    args = ap.parse_args()
    import pinocchio as pin

    nbatch = 20_000 if args.quick else 200_000
    nloop = 2_000 if args.quick else 10_000
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    rows, brows, checks = [], [], []
    for name, text in robots():
        fast = rd.Robot.from_urdf(text)
        frames = rd.Robot(_core.model_from_urdf(text, fast=False))
        pm = pin.buildModelFromXML(text)
        pd = pm.createData()
        assert pm.nq == pm.nv == fast.dof, name
        order = [pm.names.tolist().index(nm) - 1 for nm in fast.joint_names]
        assert order == sorted(order), "joint order differs from Pinocchio's"
        n = fast.dof
        rng = np.random.default_rng(0)
        q, qd, qdd = fast.random_q(rng=rng) * 0.9, rng.uniform(-1, 1, n), rng.uniform(-1, 1, n)
        tau = fast.inverse_dynamics(q, qd, qdd, friction=False, armature=False)
        fid = tool_frame(pm, pd, fast, q)
        world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

        def ours(r):
            return {
                "rnea": lambda: r.inverse_dynamics(q, qd, qdd),
                "crba": lambda: r.mass_matrix(q),
                "aba": lambda: r.forward_dynamics(q, qd, tau),
                "jacobian": lambda: r.jacobian(q),
            }

        # Pinocchio: one Data for all, as a user (and benches/bench_dynamics.py) has it; its CRBA and
        # Jacobian run faster on a fresh Data (UR5 Jacobian 0.6 us there, 1.8 us after an ABA):
        # --fresh-data gives every algorithm its own
        pds = {key: pm.createData() if args.fresh_data else pd for key in TARGETS}
        calls = {"robodyn": ours(fast), "frames": ours(frames), "pin": {
            "rnea": lambda: pin.rnea(pm, pds["rnea"], q, qd, qdd),
            "crba": lambda: pin.crba(pm, pds["crba"], q),
            "aba": lambda: pin.aba(pm, pds["aba"], q, qd, tau),
            "jacobian": lambda: pin.computeFrameJacobian(pm, pds["jacobian"], q, fid, world),
        }}
        # interleaved rounds, best of all: the three contenders see the same machine load
        best = {who: dict.fromkeys(TARGETS, np.inf) for who in calls}
        for _ in range(args.rounds):
            for key in TARGETS:
                for who in calls:
                    best[who][key] = min(best[who][key], cpu_per_call(calls[who][key]))
        t_fast, t_frames, t_pin = best["robodyn"], best["frames"], best["pin"]
        M = pin.crba(pm, pd, q).copy()
        M = np.triu(M) + np.triu(M, 1).T
        checks.append((name, max(
            np.abs(pin.rnea(pm, pd, q, qd, qdd) - tau).max(),
            np.abs(M - fast.mass_matrix(q, armature=False)).max(),
            np.abs(pin.aba(pm, pd, q, qd, tau) - fast.forward_dynamics(q, qd, tau, friction=False, armature=False)).max(),
            np.abs(pin.computeFrameJacobian(pm, pd, q, fid, world) - fast.jacobian(q)).max(),
        )))
        for key in t_fast:
            ok = t_fast[key] / t_pin[key] <= TARGETS[key]
            rows.append((name, key, f"{t_fast[key] * 1e6:.3f} us", f"{t_frames[key] * 1e6:.3f} us", f"{t_pin[key] * 1e6:.3f} us",
                         f"{t_frames[key] / t_pin[key]:.2f}", f"{t_fast[key] / t_pin[key]:.2f}", f"<= {TARGETS[key]:.2f}", "yes" if ok else "NO"))
        # batched, per configuration per core
        Q = fast.random_q(nbatch, rng=1) * 0.9
        QD, QDD = rng.uniform(-1, 1, (nbatch, n)), rng.uniform(-1, 1, (nbatch, n))
        for key, run, pin_one in (
            ("fk", lambda r: r.fk(Q), lambda a, b, c: pin.framesForwardKinematics(pm, pd, a)),
            ("rnea", lambda r: r.inverse_dynamics(Q, QD, QDD), lambda a, b, c: pin.rnea(pm, pd, a, b, c)),
        ):
            c_fast = cpu_once(lambda: run(fast), repeat=5) / nbatch
            c_frames = cpu_once(lambda: run(frames), repeat=5) / nbatch
            w_fast = once(lambda: run(fast)) / nbatch
            pin_b = once(lambda: [pin_one(a, b, c) for a, b, c in zip(Q[:nloop], QD[:nloop], QDD[:nloop])]) / nloop
            target = BATCH_TARGETS_NS[key]
            brows.append((name, key, f"{c_fast * 1e9:.1f} ns", f"{w_fast * 1e9:.1f} ns", f"{c_frames * 1e9:.1f} ns", f"{pin_b * 1e9:.0f} ns",
                          f"<= {target:.0f} ns", "yes" if c_fast * 1e9 <= target else "NO"))
    print(f"per call from Python (process CPU time, best of {args.rounds} interleaved rounds); ratio = robodyn / Pinocchio; {cores} cores")
    print(table(rows, ["robot", "algorithm", "robodyn", "URDF frames", "Pinocchio", "frames/Pin", "robodyn/Pin", "target", "met"]))
    print()
    print(f"batched, per configuration ({nbatch} rows in Rust; CPU time over all threads = per core; Pinocchio: Python loop of {nloop})")
    print(table(brows, ["robot", "algorithm", "robodyn/core", "robodyn wall", "URDF frames/core", "Pinocchio loop", "target", "met"]))
    print()
    for name, err in checks:
        print(f"{name}: largest difference to Pinocchio (tau, M, qdd, Jacobian): {err:.1e}")


if __name__ == "__main__":
    main()
