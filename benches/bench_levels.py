"""Every row of the README's speed table at every SIMD level this CPU has, side by side with the peer.

For each level (``ROBODYN_SIMD=scalar``, ``avx2``, ``avx512``: those the CPU has) the benchmark
runs itself in a child process with that level, and the child times robodyn and its peer on the
same input, interleaved, in the same process (ratios hold up under load better than times). The
whole sweep repeats ``--repeats`` times (default 3); the table gives the range over the repeats.

Rows (robodyn vs peer):

- single calls from Python, Puma 560 / Panda (DH models, Pinocchio on ``robot.to_urdf()``):
  tool pose ``fk``, ``jacobian``, ``inverse_dynamics``, ``mass_matrix``, ``forward_dynamics``;
  beside each the Python call floor (``_core.Model._noop_q``: the same argument checks, Data
  lease and answer array (reused once dropped, as the single calls' are), no kernel; ``_noop_q3`` for the three-argument methods) plus the
  kernel alone (``_kernel_ns``: the core call in a Rust loop), and measured / (floor + kernel);
- URDF arms (example-robot-data UR5 and Panda, as ``benches/bench_urdf.py``): RNEA, CRBA, ABA and
  the tool Jacobian vs Pinocchio; RNEA derivatives vs ``computeRNEADerivatives``; the regressor
  of one state vs ``computeJointTorqueRegressor``;
- numerical IK (LM, random starts) vs the Robotics Toolbox's C++ ``ik_LM``; closed-form Puma IK;
- batched FK / RNEA of 200 000 states (wall, all threads; and process CPU time summed over the
  threads, which a loaded machine does not inflate) vs the memory-fill floor: the time numpy takes
  to allocate and fill an output of the same shape once (``np.empty(shape).fill(1.0)``);
- the computed-torque loop (UR5 URDF, 10 s at 1 kHz) vs Drake, when ``pydrake`` is installed.

Times are process CPU time per call (best of interleaved rounds) for single calls and best-of-5
wall time for batches (robodyn and the fill interleaved). Run: python benches/bench_levels.py
[--repeats 3] [--quick] [--levels scalar avx2] [--only batch ...]
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # see bench_urdf.py: idle BLAS threads spin

import numpy as np  # noqa: E402

import robodyn as rd  # noqa: E402
from robodyn import _core  # noqa: E402
from _common import cpu_model, cpu_once, cpu_per_call as _cpu_per_call, header, once, pinocchio_model  # noqa: E402
from bench_urdf import tool_frame  # noqa: E402  (Pinocchio's frame at robodyn's tool pose)

LEVELS = ("scalar", "avx2", "avx512")


def cpu_per_call(fn, repeat=3) -> float:
    """`_common.cpu_per_call` with 30 ms per repeat (many rows, every level)"""
    return _cpu_per_call(fn, repeat=repeat, budget=0.03)


def kernel_cpu(r, key, q, qd, third, reps=5000) -> float:
    """The kernel alone [s]: `_kernel_ns` runs 5 x `reps` core calls in Rust; timed here in process
    CPU time (its own wall-clock answer would count the time other jobs take the core away)."""
    t0 = time.process_time()
    r._kernel_ns(key, q, qd, third, reps=reps)
    return (time.process_time() - t0) / (5 * reps)


def pairs(rows, rounds):
    """Time every (key, ours, peer) of `rows` in `rounds` interleaved rounds, best of all [s]."""
    best = {key: [np.inf, np.inf] for key, _, _ in rows}
    for _ in range(rounds):
        for key, ours, peer in rows:
            best[key][0] = min(best[key][0], cpu_per_call(ours))
            if peer is not None:
                best[key][1] = min(best[key][1], cpu_per_call(peer))
    return best


def urdf_texts():
    """example-robot-data's UR5 and Panda (fingers fixed), as bench_urdf.py loads them"""
    from test_urdf_fast import ERD

    if ERD is None:
        return []
    return [("UR5", (ERD / "ur_description/urdf/ur5_robot.urdf").read_text()),
            ("Panda", (ERD / "panda_description/urdf/panda.urdf").read_text().replace('type="prismatic"', 'type="fixed"'))]


def single_dh(out, rounds):
    """Single calls on the DH models, with the call floor and the kernel alone."""
    import pinocchio as pin

    for name in ("puma560", "panda"):
        r = rd.models.get(name)
        n = r.dof
        rng = np.random.default_rng(0)
        q, qd, qdd = r.random_q(rng=rng) * 0.9, rng.uniform(-1, 1, n), rng.uniform(-1, 1, n)
        tau = r.inverse_dynamics(q, qd, qdd)
        pm = pinocchio_model(r)
        pd = pm.createData()
        fid = pm.getFrameId("tool")
        pin.framesForwardKinematics(pm, pd, q)
        assert np.abs(pd.oMf[fid].homogeneous - r.fk(q)).max() < 1e-9

        def pfk():
            pin.forwardKinematics(pm, pd, q)
            return pin.updateFramePlacement(pm, pd, fid).homogeneous

        rows = [
            ("fk", lambda: r.fk(q), pfk),
            ("jacobian", lambda: r.jacobian(q), lambda: pin.computeFrameJacobian(pm, pd, q, fid, pin.LOCAL_WORLD_ALIGNED)),
            ("inverse_dynamics", lambda: r.inverse_dynamics(q, qd, qdd), lambda: pin.rnea(pm, pd, q, qd, qdd)),
            ("mass_matrix", lambda: r.mass_matrix(q), lambda: pin.crba(pm, pd, q)),
            ("forward_dynamics", lambda: r.forward_dynamics(q, qd, tau), lambda: pin.aba(pm, pd, q, qd, tau)),
            ("floor1", lambda: r._noop_q(q), None),
            ("floor3", lambda: r._noop_q3(q, qd, qdd), None),
        ]
        best = pairs(rows, rounds)
        for key in ("fk", "jacobian", "inverse_dynamics", "mass_matrix", "forward_dynamics"):
            third = tau if key == "forward_dynamics" else qdd
            kern = min(kernel_cpu(r, key, q, qd, third) for _ in range(rounds))
            floor = best["floor3" if key in ("inverse_dynamics", "forward_dynamics") else "floor1"][0]
            out.append({"group": "single (DH)", "robot": name, "row": key, "ours": best[key][0], "peer": best[key][1],
                        "peer_name": "Pinocchio", "floor": floor, "kernel": kern})


def urdf_rows(out, rounds):
    """The URDF arms: RNEA, CRBA, ABA, tool Jacobian, RNEA derivatives, regressor vs Pinocchio."""
    import pinocchio as pin

    for name, text in urdf_texts():
        r = rd.Robot.from_urdf(text)
        pm = pin.buildModelFromXML(text)
        pd = pm.createData()
        n = r.dof
        rng = np.random.default_rng(0)
        q, qd, qdd = r.random_q(rng=rng) * 0.9, rng.uniform(-1, 1, n), rng.uniform(-1, 1, n)
        tau = r.inverse_dynamics(q, qd, qdd, friction=False, armature=False)
        fid = tool_frame(pm, pd, r, q)
        world = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        rows = [
            ("rnea", lambda: r.inverse_dynamics(q, qd, qdd), lambda: pin.rnea(pm, pd, q, qd, qdd)),
            ("crba", lambda: r.mass_matrix(q), lambda: pin.crba(pm, pd, q)),
            ("aba", lambda: r.forward_dynamics(q, qd, tau), lambda: pin.aba(pm, pd, q, qd, tau)),
            ("jacobian", lambda: r.jacobian(q), lambda: pin.computeFrameJacobian(pm, pd, q, fid, world)),
            ("rnea derivatives", lambda: r.inverse_dynamics_derivatives(q, qd, qdd, friction=False),
             lambda: pin.computeRNEADerivatives(pm, pd, q, qd, qdd)),
            ("regressor", lambda: r.regressor(q, qd, qdd, friction=False, armature=False),
             lambda: pin.computeJointTorqueRegressor(pm, pd, q, qd, qdd)),
        ]
        best = pairs(rows, rounds)
        for key, (ours, peer) in best.items():
            out.append({"group": "URDF", "robot": name, "row": key, "ours": ours, "peer": peer, "peer_name": "Pinocchio"})


def batch_rows(out, nbatch):
    """Batched FK / RNEA (wall, all threads) vs the fill floor of the output."""
    for name, text in urdf_texts():
        r = rd.Robot.from_urdf(text)
        n = r.dof
        rng = np.random.default_rng(1)
        Q = r.random_q(nbatch, rng=1) * 0.9
        QD, QDD = rng.uniform(-1, 1, (nbatch, n)), rng.uniform(-1, 1, (nbatch, n))
        for key, run, shape in (("batched fk", lambda: r.fk(Q), (nbatch, 4, 4)),
                                ("batched rnea", lambda: r.inverse_dynamics(Q, QD, QDD), (nbatch, n))):
            run()
            fill_run = lambda: np.empty(shape).fill(1.0)  # noqa: E731
            # best of 5 rounds, robodyn and the fill interleaved (a burst of other jobs hits both)
            t = fill = np.inf
            for _ in range(5):
                t, fill = min(t, once(run, repeat=1)), min(fill, once(fill_run, repeat=1))
            out.append({"group": "batch", "robot": name, "row": key + " (wall)", "ours": t / nbatch, "peer": fill / nbatch, "peer_name": "numpy fill"})
            # process CPU time over all threads: the work, whatever share of the cores this job gets
            t, fill = cpu_once(run, repeat=5) / nbatch, cpu_once(fill_run, repeat=5) / nbatch
            out.append({"group": "batch", "robot": name, "row": key + " (CPU, all threads)", "ours": t, "peer": fill, "peer_name": "numpy fill"})


def ik_rows(out, npose):
    """Numerical IK (LM, random starts) vs the Toolbox's C++ ik_LM; closed-form Puma IK."""
    for name in ("puma560", "panda"):
        r = rd.models.get(name)
        Q, Q0 = r.random_q(npose, rng=2), r.random_q(npose, rng=3)
        T = r.fk(Q)
        r.ik(T, q0=Q0)  # the warm pass
        t0 = time.process_time()
        for k in range(npose):
            r.ik(T[k], q0=Q0[k])
        ours = (time.process_time() - t0) / npose
        peer = np.nan
        try:
            import roboticstoolbox as rtb

            ets = {"puma560": rtb.models.DH.Puma560, "panda": rtb.models.DH.Panda}[name]().ets()
            Tp = [ets.eval(qk) for qk in Q]
            t0 = time.process_time()
            for k in range(npose):
                ets.ik_LM(Tp[k], q0=Q0[k])
            peer = (time.process_time() - t0) / npose
        except ImportError:
            pass
        out.append({"group": "IK", "robot": name, "row": f"numerical ik ({npose} poses)", "ours": ours, "peer": peer, "peer_name": "RTB ik_LM"})
    r = rd.models.puma560()
    T = r.fk(r.random_q(npose, rng=4))
    t0 = time.process_time()
    for k in range(npose):
        r.ik_analytic(T[k], within_limits=False)
    out.append({"group": "IK", "robot": "puma560", "row": "closed-form ik (8 solutions)", "ours": (time.process_time() - t0) / npose,
                "peer": np.nan, "peer_name": "-"})


def control_rows(out):
    """The computed-torque loop vs Drake (skipped without pydrake)."""
    try:
        import pydrake  # noqa: F401
    except ImportError:
        return
    import bench_control as bc

    path = bc.find_ur5()
    robot = rd.Robot.from_urdf(path)
    q0, qd0 = bc.reference(0.0)[0], bc.reference(0.0)[1]
    ct = rd.control.ComputedTorque(robot, kp=bc.KP, kd=bc.KD)
    run = bc.drake_setup(path)
    drake_t = min(run()[0] for _ in range(2))
    ours = min(once(lambda: rd.simulate(robot, ct, bc.reference, bc.T_FINAL, bc.DT, q0=q0, qd0=qd0), repeat=1) for _ in range(3))
    out.append({"group": "control", "robot": "UR5", "row": "computed torque 10 s at 1 kHz", "ours": ours, "peer": drake_t, "peer_name": "Drake"})


GROUPS = ("single", "urdf", "batch", "ik", "control")


def child(args):
    out = []
    only = set(args.only or GROUPS)
    if "single" in only:
        single_dh(out, args.rounds)
    if "urdf" in only:
        urdf_rows(out, args.rounds)
    if "batch" in only:
        batch_rows(out, 20_000 if args.quick else 200_000)
    if "ik" in only:
        ik_rows(out, 100 if args.quick else 500)
    if "control" in only and not args.no_control:
        control_rows(out)
    print(json.dumps({"level": rd.simd_level(), "rows": out}))


def available_levels():
    """The levels this CPU runs (a level above the CPU's reports the CPU's)."""
    got = []
    for lv in LEVELS:
        env = dict(os.environ, ROBODYN_SIMD=lv)
        ans = subprocess.run([sys.executable, "-c", "import robodyn; print(robodyn.simd_level())"], env=env,
                             capture_output=True, text=True, check=True).stdout.strip()
        if ans == lv:
            got.append(lv)
    return got


def fmt_t(s):
    return "-" if not np.isfinite(s) else (f"{s * 1e9:.1f} ns" if s < 1e-6 else f"{s * 1e6:.2f} us" if s < 1e-3 else f"{s * 1e3:.2f} ms")


def rng_of(xs, f="{:.2f}"):
    xs = [x for x in xs if np.isfinite(x)]
    if not xs:
        return "-"
    lo, hi = min(xs), max(xs)
    return f.format(lo) if f.format(lo) == f.format(hi) else f"{f.format(lo)}-{f.format(hi)}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=3, help="sweeps over the levels (the table gives the range)")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved timing rounds per single call (best of all)")
    ap.add_argument("--levels", nargs="+", choices=LEVELS, help="default: every level this CPU has")
    ap.add_argument("--quick", action="store_true", help="20 000-state batches, 100 IK poses")
    ap.add_argument("--no-control", action="store_true", help="skip the Drake control loop")
    ap.add_argument("--only", nargs="+", choices=GROUPS, help="these groups of rows only (default: all)")
    ap.add_argument("--json", help="also write every measurement to this file")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        return child(args)
    print(header())
    levels = args.levels or available_levels()
    print(f"levels: {', '.join(levels)}; {args.repeats} sweeps; ratio = robodyn / peer (below 1: robodyn faster)")
    runs = {lv: [] for lv in levels}
    loads = [os.getloadavg()[0]]
    for _ in range(args.repeats):
        for lv in levels:
            cmd = [sys.executable, __file__, "--child", "--rounds", str(args.rounds)] + ["--quick"] * args.quick + ["--no-control"] * args.no_control + (["--only", *args.only] if args.only else [])
            res = subprocess.run(cmd, env=dict(os.environ, ROBODYN_SIMD=lv), capture_output=True, text=True)
            if res.returncode != 0:
                sys.exit(f"the {lv} run failed:\n{res.stderr}")
            got = json.loads(res.stdout.strip().splitlines()[-1])
            assert got["level"] == lv, (got["level"], lv)
            runs[lv].append(got["rows"])
            loads.append(os.getloadavg()[0])
    if args.json:
        Path(args.json).write_text(json.dumps({"cpu": cpu_model(), "loads": loads, "runs": runs}, indent=1))
    keys = [(d["group"], d["robot"], d["row"]) for d in runs[levels[0]][0]]
    heads = ["group", "robot", "row", "peer"] + [f"{lv} robodyn" for lv in levels] + [f"{lv} ratio" for lv in levels]
    has_floor = any("floor" in d for d in runs[levels[0]][0])
    if has_floor:
        heads += [f"{lv} floor + kernel: measured / (floor + kernel)" for lv in levels]
    table = []
    for i, key in enumerate(keys):
        per = {lv: [rows[i] for rows in runs[lv]] for lv in levels}
        d0 = per[levels[0]][0]
        line = [*key, d0["peer_name"]]
        line += [fmt_t(min(d["ours"] for d in per[lv])) for lv in levels]
        line += [rng_of([d["ours"] / d["peer"] for d in per[lv]]) for lv in levels]
        if has_floor:
            line += [(f"{fmt_t(min(d['floor'] for d in per[lv]))} + {fmt_t(min(d['kernel'] for d in per[lv]))}: "
                      + rng_of([d["ours"] / (d["floor"] + d["kernel"]) for d in per[lv]]) + "x") if "floor" in d0 else "" for lv in levels]
        table.append(line)
    widths = [max(len(h), *(len(r[k]) for r in table)) for k, h in enumerate(heads)]
    print("  ".join(h.ljust(w) for h, w in zip(heads, widths)))
    print("-" * (sum(widths) + 2 * len(widths)))
    for r in table:
        print("  ".join(c.ljust(w) for c, w in zip(r, widths)))
    print(f"robodyn time: the best over the sweeps; ratios: the range over {args.repeats} sweeps; "
          f"load average (1 min) during the run: {min(loads):.1f}-{max(loads):.1f}")
    print("batched rows: per state, wall time on all cores and process CPU time summed over the threads; "
          "peer = numpy allocating and filling the output once (one thread)")


if __name__ == "__main__":
    main()
