"""A Panda moves its tool 0.2 m along a straight line while a ball sits where its elbow would pass.

Without avoidance (damped least squares toward the start posture) the elbow hits the ball; with
avoidance (the velocity-damper QP, safety 0.02 m, plus the Liegeois repulsion in the null space)
the seventh joint's spare motion keeps every pair at least 0.02 m apart and the tool stays on the
line. The same in closed loop: resolved-acceleration control of the tool line, without and with
its obstacle task (below the tool task, inside the Rust loop). Writes obstacle_avoidance.png
(clearance against time, with and without, for both).

    python examples/obstacle_avoidance.py
"""
from __future__ import annotations

import numpy as np

import robodyn as rd
from robodyn.collision.avoidance import track_line
from robodyn.collision.example_robot_data import load_panda


Q0 = np.array([0, -0.785, 0, -2.356, 0, 1.571, 0.785])   # the ready pose


def setup():
    """the Panda with its collision model, and the scene with the ball by the elbow"""
    try:
        robot = load_panda(tip_link="panda_hand")          # example-robot-data's collision model
    except rd.ModelError as e:
        raise SystemExit(str(e)) from None
    scene = rd.collision.Scene()
    scene.add("ball", rd.collision.Sphere(0.05), [0.1, 0.0, 0.85])
    return robot, scene


def run(steps: int = 40, safety: float = 0.02):
    """(times, clearance without, clearance with, path error without, path error with)"""
    robot, scene = setup()
    q0 = Q0
    p1 = robot.fk(q0)[:3, 3] + [0.2, 0, 0]
    _, err0, clear0 = track_line(robot, q0, p1, steps, scene=scene, avoid=False, q_near=q0)
    _, err1, clear1 = track_line(robot, q0, p1, steps, scene=scene, safety=safety, influence=0.15, q_near=q0)
    t = np.linspace(0.0, 2.0, steps + 1)  # a 2 s move
    return t, clear0, clear1, err0, err1


def run_control(safety: float = 0.02, influence: float = 0.1):
    """resolved-acceleration control of the same line (2 s, then 0.5 s at rest): (times, clearance
    without the obstacle task, clearance with it, tool error with it [m], the runs)"""
    import robodyn.trajectory as rt
    robot, scene = setup()
    T0 = robot.fk(Q0)
    T1 = T0.copy()
    T1[:3, 3] += [0.2, 0, 0]
    gains = dict(kp=400, kd=40, null_kp=25, null_kd=10, posture=Q0, cartesian=rt.line(T0, T1, duration=2.0, law="quintic"))
    plain = rd.simulate(robot, rd.control.ResolvedAcceleration(robot, **gains), Q0, t_final=2.5, q0=Q0)
    avoid = rd.simulate(robot, rd.control.ResolvedAcceleration(robot, **gains, obstacles=scene, safety=safety, influence=influence),
                        Q0, t_final=2.5, q0=Q0)
    tool = float(np.linalg.norm(avoid.x_error[:, :3], axis=1).max())
    return plain.t, robot.min_distance(plain.q, scene), avoid.clearance, tool, (plain, avoid)


def main():
    t, c0, c1, e0, e1 = run()
    print(f"without avoidance: smallest clearance {c0.min() * 1e3:.1f} mm (negative: the elbow hits the ball), path error {e0.max():.1e} m")
    print(f"with avoidance:    smallest clearance {c1.min() * 1e3:.1f} mm (safety 20 mm), path error {e1.max():.1e} m")
    tc, k0, k1, tool, _ = run_control()
    print(f"control without the obstacle task: smallest clearance {k0.min() * 1e3:.1f} mm")
    print(f"control with the obstacle task:    smallest clearance {k1.min() * 1e3:.1f} mm (safety 20 mm), tool error {tool:.1e} m")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    ax[0].plot(t, c0 * 1e3, label="without avoidance")
    ax[0].plot(t, c1 * 1e3, label="with avoidance (velocity damper QP)")
    ax[0].set_title("the line converted to joints")
    ax[1].plot(tc, k0 * 1e3, label="without the obstacle task")
    ax[1].plot(tc, k1 * 1e3, label="with the obstacle task")
    ax[1].set_title("resolved-acceleration control")
    for a in ax:
        a.axhline(20, color="gray", ls="--", label="safety distance 20 mm")
        a.axhline(0, color="k", lw=0.8)
        a.set_xlabel("time [s]")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    ax[0].set_ylabel("smallest clearance [mm]")
    fig.suptitle("Panda, tool on a straight line, a ball by the elbow")
    fig.tight_layout()
    fig.savefig("obstacle_avoidance.png", dpi=120)
    print("wrote obstacle_avoidance.png")


if __name__ == "__main__":
    main()
