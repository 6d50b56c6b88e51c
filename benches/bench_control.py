"""Closed-loop control benchmark: robodyn vs Drake, side by side in one run.

The work (the issue's measurement): 10 s of computed-torque (inverse-dynamics) control of
example-robot-data's ``ur5_robot.urdf`` at 1 kHz along a smooth reference
q_d = 0.3 sin(2 t) (every joint), Kp = 100, Kd = 20, exact model, from the reference's state.

- Drake: continuous ``MultibodyPlant`` + ``InverseDynamicsController`` + ``Simulator`` with a
  fixed-step RK3 integrator at 1 ms (the controller is evaluated at every integrator stage).
- robodyn, Rust loop: ``robodyn.simulate`` with ``ComputedTorque``, RK4 at 1 ms, the controller
  at every stage (continuous control, 4 evaluations a step). The whole call is timed; the row
  below it takes off the time of the Python reference function sampled at the stage times
  (``sample_reference``, timed on its own), since Drake samples the same function into its
  spline before its timer starts.
- robodyn, Python callback: the same law as a Python function calling ``inverse_dynamics``, in
  the same Rust loop, at every stage and with a 1 kHz zero-order hold.
- ``simulate_batch``: 1000 runs (1 s each by default) with 1 and 2 threads (per-run time).

Both simulators end at the same state (printed): a cross-check that they solve the same problem.
Timings are best-of-``--repeat`` wall times; ratios, not absolute times, are the result (the
machine may be shared). Run: python benches/bench_control.py [--quick] [--batch-runs N]
"""
from __future__ import annotations

import argparse
import os
import re
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # see bench_urdf.py: idle BLAS threads spin

import numpy as np  # noqa: E402

import robodyn as rd  # noqa: E402
from _common import header  # noqa: E402  (CPU, SIMD level, load: every benchmark's first line)

T_FINAL, DT, KP, KD, AMP, W = 10.0, 1e-3, 100.0, 20.0, 0.3, 2.0


def find_ur5() -> str:
    import sysconfig
    from pathlib import Path

    base = Path(sysconfig.get_paths()["purelib"])
    hits = list(base.glob("cmeel.prefix/share/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf"))
    if not hits:
        raise SystemExit("example-robot-data's ur5_robot.urdf not found: pip install example-robot-data")
    return str(hits[0])


def reference(t):
    t = np.asarray(t, float)
    one = np.ones(6)
    return (AMP * np.multiply.outer(np.sin(W * t), one), AMP * W * np.multiply.outer(np.cos(W * t), one),
            -AMP * W * W * np.multiply.outer(np.sin(W * t), one))


def best(fn, repeat):
    out, tbest = None, np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        tbest = min(tbest, time.perf_counter() - t0)
    return tbest, out


def drake_setup(path):
    from pydrake.all import DiagramBuilder, MultibodyPlant, Parser, PiecewisePolynomial, Simulator, TrajectorySource
    from pydrake.systems.analysis import ResetIntegratorFromFlags
    from pydrake.systems.controllers import InverseDynamicsController

    txt = open(path).read()
    # the dynamics only: drop the meshes (package:// paths Drake would have to resolve)
    txt = re.sub(r"<visual>.*?</visual>|<collision>.*?</collision>", "", txt, flags=re.S)
    b = DiagramBuilder()
    plant = b.AddSystem(MultibodyPlant(0.0))
    Parser(plant).AddModelsFromString(txt, "urdf")
    plant.Finalize()
    n = plant.num_velocities()
    ctrl = b.AddSystem(InverseDynamicsController(plant, np.full(n, KP), np.zeros(n), np.full(n, KD), True))
    b.Connect(plant.get_state_output_port(), ctrl.get_input_port_estimated_state())
    b.Connect(ctrl.get_output_port_control(), plant.get_actuation_input_port())
    # the reference as a C2 cubic spline through 20 samples a second of the sinusoid
    T = np.linspace(0, T_FINAL, int(200 * T_FINAL) + 1)
    Q = reference(T)[0].T
    qd0, qd1 = reference(0.0)[1].reshape(n, 1), reference(T_FINAL)[1].reshape(n, 1)
    traj = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(T, Q, qd0, qd1)
    src = b.AddSystem(TrajectorySource(traj, 1))
    b.Connect(src.get_output_port(), ctrl.get_input_port_desired_state())
    acc = b.AddSystem(TrajectorySource(traj.derivative(2)))
    b.Connect(acc.get_output_port(), ctrl.get_input_port_desired_acceleration())
    diagram = b.Build()

    def run():
        sim = Simulator(diagram)
        ResetIntegratorFromFlags(sim, "runge_kutta3", DT)
        sim.get_mutable_integrator().set_fixed_step_mode(True)
        ctx = sim.get_mutable_context()
        pc = plant.GetMyMutableContextFromRoot(ctx)
        plant.SetPositions(pc, reference(0.0)[0])
        plant.SetVelocities(pc, reference(0.0)[1])
        sim.Initialize()
        t0 = time.perf_counter()
        sim.AdvanceTo(T_FINAL)
        return time.perf_counter() - t0, plant.GetPositions(pc).copy()

    return run


def main():
    print(header())
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="1 repetition, a 200-run batch of 1 s runs")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--batch-runs", type=int, default=1000)
    # 1 s runs: a thousand 10 s records would hold 4.3 GB
    ap.add_argument("--batch-t", type=float, default=1.0, help="simulated seconds per batch run")
    args = ap.parse_args()
    rep = 1 if args.quick else args.repeat
    if args.quick:
        args.batch_runs, args.batch_t = 200, 1.0
    path = find_ur5()
    robot = rd.Robot.from_urdf(path)
    q0, qd0 = reference(0.0)[0], reference(0.0)[1]
    ct = rd.control.ComputedTorque(robot, kp=KP, kd=KD)
    print(f"{robot.name}: {robot.dof} joints; {T_FINAL:g} s of computed-torque control at {1 / DT:g} Hz")

    # --- Drake ---------------------------------------------------------------------------
    drake_t, drake_q = np.inf, None
    try:
        run = drake_setup(path)
        for _ in range(rep):
            t, drake_q = run()
            drake_t = min(drake_t, t)
    except ImportError as e:
        print(f"Drake not available ({e}); robodyn figures only")

    # --- robodyn, Rust loop ----------------------------------------------------------------
    rust_t, res = best(lambda: rd.simulate(robot, ct, reference, T_FINAL, DT, q0=q0, qd0=qd0), rep)
    # the part of that call spent in the reference function (Drake samples it before its timer)
    steps = int(round(T_FINAL / DT))
    ref_t, _ = best(lambda: rd.control.sample_reference(reference, robot.dof, DT, steps, q0), max(rep, 5))

    # --- robodyn, Python callback (the same law) -------------------------------------------
    def law(t, q, qd, r):
        q_d, qd_d, qdd_d = r
        return robot.inverse_dynamics(q, qd, qdd_d + KD * (qd_d - qd) + KP * (q_d - q), friction=False)

    cb_t, cb = best(lambda: rd.simulate(robot, law, reference, T_FINAL, DT, q0=q0, qd0=qd0), rep)
    zoh_t, _ = best(lambda: rd.simulate(robot, law, reference, T_FINAL, DT, q0=q0, qd0=qd0, control_dt=DT), rep)

    print()
    print(f"{'run':44s} {'wall time':>10s} {'x real time':>12s} {'Drake / this':>13s}")
    rows = [("Drake RK3, InverseDynamicsController", drake_t), ("robodyn Rust loop, RK4, ComputedTorque", rust_t),
            ("  the same less the reference function", rust_t - ref_t),
            ("robodyn Python callback, every stage", cb_t), ("robodyn Python callback, 1 kHz ZOH", zoh_t)]
    for name, t in rows:
        if np.isfinite(t):
            ratio = f"{drake_t / t:.1f}" if np.isfinite(drake_t) else "-"
            print(f"{name:44s} {t * 1e3:8.1f} ms {T_FINAL / t:12.0f} {ratio:>13s}")
    if drake_q is not None:
        print(f"\nfinal q, robodyn - Drake: {np.abs(res.q[-1] - drake_q).max():.2e} rad;"
              f" robodyn tracking error max {np.abs(res.error).max():.2e} rad")
    print(f"Rust loop vs Python callback on the same law: max |q difference| {np.abs(res.q - cb.q).max():.2e} rad")

    # --- simulate_batch ------------------------------------------------------------------
    N, tb = args.batch_runs, args.batch_t
    rng = np.random.default_rng(0)
    q0s = q0 + rng.normal(scale=0.05, size=(N, 6))
    print(f"\nsimulate_batch: {N} runs of {tb:g} s (random initial states)")
    per = {}
    for th in (1, 2):
        t, out = best(lambda: rd.simulate_batch(robot, ct, reference, tb, DT, q0=q0s, qd0=qd0, threads=th), 1)
        per[th] = t / N
        print(f"  {th} thread{'s' if th > 1 else ' '}: {t:7.2f} s, {per[th] * 1e3:.2f} ms per run, {tb / per[th]:.0f}x real time per run")
    import os

    print(f"  speed-up 2 threads / 1 thread: {per[1] / per[2]:.2f} (load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)")
    if np.isfinite(drake_t):
        print(f"\nsummary: Rust loop {drake_t / rust_t:.1f}x faster than Drake, {T_FINAL / rust_t:.0f}x real time "
              f"({T_FINAL / (rust_t - ref_t):.0f}x less the reference function); "
              f"Python callback {T_FINAL / cb_t:.0f}x (every stage) / {T_FINAL / zoh_t:.0f}x (1 kHz ZOH) real time")


if __name__ == "__main__":
    main()
