"""Collision benchmark: robodyn vs Pinocchio + coal, side by side in one run, same model and pairs.

The work (issue 20): example-robot-data's ``panda_collision.urdf`` (39 spheres and cylinders)
with ``panda.srdf``'s disabled pairs (robodyn's pair list, given to Pinocchio as well):

- all pair distances at one configuration: ``robot.distances(q)`` vs ``pin.computeDistances``
  (coal's GJK tolerance 1e-9, as in the tests); the call from Python on both sides;
- the boolean check: ``robot.in_collision(q)`` vs ``pin.computeCollisions(..., stop_at_first_collision=True)``
  on collision-free configurations (the whole pair list is walked);
- a batch of 100,000 configurations: ``robot.distances(Q)`` (rayon, GIL released) vs a Python
  loop of ``computeDistances`` (per configuration);
- the distance Jacobian of every pair vs one distance evaluation (robodyn);
- the same on ``panda.urdf``'s STL meshes as convex hulls (coal on the same hulls).

Times are medians of ``--repeat`` runs over a set of random configurations; ratios are the result.
State the CPU and the load beside them (printed). Run: python benches/bench_collision.py [--quick]
"""
from __future__ import annotations

import argparse
import os
import sys
import threading
import time
import warnings

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _common import coal_geometry, header  # noqa: E402  (header: CPU, SIMD level, load)
import robodyn as rd
from robodyn import _core as rd_core
from robodyn.collision.example_robot_data import load_panda


def per_call(f, qs, repeat):
    """median over `repeat` passes of the mean time per configuration [s]"""
    out = []
    for _ in range(repeat):
        t = time.perf_counter()
        for q in qs:
            f(q)
        out.append((time.perf_counter() - t) / len(qs))
    return float(np.median(out))


def gil_free_steps(robot, Q):
    """how many loop steps a Python thread makes while robot.distances(Q) runs (0 if it held the GIL)"""
    count, done = [0], threading.Event()

    def spin():
        while not done.is_set():
            count[0] += 1

    th = threading.Thread(target=spin)
    th.start()
    time.sleep(0.01)
    start = count[0]
    robot.distances(Q)
    steps = count[0] - start
    done.set()
    th.join()
    return steps


def bench(name, robot, setup, qs, free, repeat, batch):
    import pinocchio as pin
    model, data, geom, gdata = setup
    P = len(robot.collision_pairs)
    t_rd = per_call(lambda q: robot.distances(q), qs, repeat)
    t_pin = per_call(lambda q: pin.computeDistances(model, data, geom, gdata, q), qs, repeat)
    t_rdb = per_call(lambda q: robot.in_collision(q), free, repeat)
    t_pinb = per_call(lambda q: pin.computeCollisions(model, data, geom, gdata, q, True), free, repeat)
    t_jac = per_call(lambda q: robot.distance_jacobian(q), qs, repeat)
    # the same call with no pairs: what the binding, forward kinematics and the poses cost
    bare = robot.collision._core.with_obstacles(robot, rd_core.CollisionModel())
    bare.set_pairs([])
    t_bare = per_call(lambda q: rd.collision.DistanceResult(bare.distances(robot, q), []), qs, repeat)
    print(f"\n{name}: {len(geom.geometryObjects)} objects, {P} pairs")
    req = gdata.distanceRequests[0]
    print(f"  coal: GJK tolerance {req.gjk_tolerance:g}, {req.gjk_variant}, initial guess {req.gjk_initial_guess}"
          " (no warm start from the last query; robodyn has none either)")
    print(f"  all pair distances   robodyn {t_rd * 1e6:8.1f} us   pin+coal {t_pin * 1e6:8.1f} us   ratio {t_rd / t_pin:.3f}x")
    print(f"  boolean check (free) robodyn {t_rdb * 1e6:8.1f} us   pin+coal {t_pinb * 1e6:8.1f} us   ratio {t_rdb / t_pinb:.3f}x")
    print(f"  distance Jacobian    robodyn {t_jac * 1e6:8.1f} us   = {t_jac / t_rd:.2f}x one distance evaluation")
    print(f"  of robodyn's {t_rd * 1e6:.1f} us, {t_bare * 1e6:.1f} us ({100 * t_bare / t_rd:.0f} %) are the Python call,"
          f" forward kinematics and object poses (the same call with no pairs)")
    if batch:
        Q = np.random.default_rng(7).uniform(-1, 1, (batch, 9)) * 0.8
        Q[:, 7:] = 0.02
        t = time.perf_counter()
        robot.distances(Q)
        tb = (time.perf_counter() - t) / batch
        print(f"  batch of {batch}: robodyn {tb * 1e6:8.2f} us per configuration, {1 / tb:,.0f} configurations/s"
              f" (rayon, {os.cpu_count()} threads, GIL released) = {tb / t_pin:.3f}x pin+coal's per-configuration loop")
        print(f"  GIL released during a batch: a Python thread ran {gil_free_steps(robot, Q[:10_000]):,} loop steps meanwhile")


def dump_hulls(robot, qs, path):
    """write robot's collision model (URDF path, objects, pairs) and qs with robodyn's distances
    as text, for `cargo run --release -p robodyn --example hull_timing -- FILE` (where the time
    goes, in Rust alone)"""
    core = robot.collision._core
    num = lambda v: " ".join(repr(float(x)) for x in np.ravel(v))  # noqa: E731
    from robodyn.collision.example_robot_data import panda_description
    with open(path, "w") as f:
        f.write(f"{panda_description() / 'urdf' / 'panda.urdf'}\n{len(core.shapes)}\n")
        for (kind, sizes, pts), body, pose in zip(core.shapes, core.bodies, core.placements):
            f.write(f"{kind} {-1 if body is None else body} {len(pts)} {num(pose)} {num(sizes)}\n")
            f.writelines(num(p) + "\n" for p in pts)
        f.write(f"{len(core.pairs)}\n" + "".join(f"{a} {b}\n" for a, b in core.pairs) + f"{len(qs)}\n")
        for q in qs:
            f.write(num(q) + "\n" + num(robot.distances(q).distance) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dump-hulls", metavar="FILE", help="write the hull model and 200 configurations for the hull_timing example, then stop")
    ap.add_argument("--quick", action="store_true", help="fewer configurations and repeats, batch of 10,000")
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    print(header())
    n_q, repeat, batch = (50, 3, 10_000) if a.quick else (200, a.repeat, 100_000)
    print(f"CPU: {os.cpu_count()} cores; load (uptime): {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f}")
    rng = np.random.default_rng(0)
    if a.dump_hulls:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            hull = load_panda(meshes=True)
            hull.collision
        qs = rng.uniform(-1, 1, (200, 9)) * 0.8
        qs[:, 7:] = 0.02
        return dump_hulls(hull, qs, a.dump_hulls)
    robot = load_panda()
    qs = rng.uniform(-1, 1, (n_q, 9)) * 0.8
    qs[:, 7:] = 0.02
    free = [q for q in rng.uniform(-1, 1, (20 * n_q, 9)) * 0.8 if not robot.in_collision(np.r_[q[:7], 0.02, 0.02])][:n_q]
    free = [np.r_[q[:7], 0.02, 0.02] for q in free]
    bench("panda_collision.urdf (spheres, cylinders)", robot, coal_geometry(robot), qs, free, repeat, batch)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        hull = load_panda(meshes=True)
        hull.collision
    free_h = [q for q in free if not hull.in_collision(q)] or free
    bench("panda.urdf STL meshes as convex hulls", hull, coal_geometry(hull, meshes=True), qs, free_h, repeat, 0)


if __name__ == "__main__":
    main()
