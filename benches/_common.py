"""Shared pieces of the benchmarks: timing, and the same robot in Pinocchio and the Robotics Toolbox."""
from __future__ import annotations

import time
import timeit

import numpy as np


def per_call(fn, number=None, repeat=5) -> float:
    """Best-of-`repeat` time of one call of fn() [s]."""
    if number is None:
        t = timeit.timeit(fn, number=10)
        number = max(10, int(0.05 / max(t / 10, 1e-9)))
    return min(timeit.repeat(fn, number=number, repeat=repeat)) / number


def once(fn, repeat=3, timer=time.perf_counter) -> float:
    """Best-of-`repeat` time of one run of fn() [s] (wall clock unless `timer` says otherwise)."""
    best = np.inf
    for _ in range(repeat):
        t0 = timer()
        fn()
        best = min(best, timer() - t0)
    return best


def cpu_once(fn, repeat=3) -> float:
    """Best-of-`repeat` process CPU time of one run of fn(), summed over all threads [s]: the work
    per core, whatever share of the cores other jobs on a shared machine take."""
    return once(fn, repeat=repeat, timer=time.process_time)


def cpu_per_call(fn, repeat=3, budget=0.05) -> float:
    """Best-of-`repeat` process CPU time of one call of fn() [s], each repeat about `budget`
    seconds of calls: what the call costs on a core, not counting the time other jobs on a shared
    machine take the core away."""
    t = timeit.Timer(fn, timer=time.process_time)
    number = max(10, int(budget / max(t.timeit(10) / 10, 1e-9)))
    return min(t.repeat(number=number, repeat=repeat)) / number


def pinocchio_model(robot):
    """The robot in Pinocchio, loaded from robot.to_urdf() (frame 'tool' at the tool), or None."""
    try:
        import pinocchio as pin
    except ImportError:
        return None
    if hasattr(robot, "to_urdf"):
        try:
            model = pin.buildModelFromXML(robot.to_urdf())
            return model
        except Exception:  # fall back to building it joint by joint below
            pass
    d = robot._desc
    model = pin.Model()
    parents_pin = []
    for i in range(robot.dof):
        parent = 0 if d["parents"][i] < 0 else parents_pin[d["parents"][i]]
        X = d["placements"][i]
        if d["parents"][i] < 0:
            X = d["base"] @ X
        axis = d["axes"][i]
        if d["joint_types"][i] == "R":
            jm = pin.JointModelRZ() if np.allclose(axis, [0, 0, 1]) else pin.JointModelRevoluteUnaligned(*axis)
        else:
            jm = pin.JointModelPZ() if np.allclose(axis, [0, 0, 1]) else pin.JointModelPrismaticUnaligned(*axis)
        jid = model.addJoint(parent, jm, pin.SE3(X[:3, :3], X[:3, 3]), d["names"][i])
        inertia = pin.Inertia(float(d["mass"][i]), d["com"][i], d["inertia"][i])
        model.appendBodyToJoint(jid, inertia, pin.SE3.Identity())
        model.addFrame(pin.Frame(f"body{i}", jid, 0, pin.SE3.Identity(), pin.FrameType.BODY))
        parents_pin.append(jid)
    b = int(d["tool_body"])
    Xt = d["frame_post"][b] @ d["tool"]
    model.addFrame(pin.Frame("tool", parents_pin[b], 0, pin.SE3(Xt[:3, :3], Xt[:3, 3]), pin.FrameType.OP_FRAME))
    return model


def coal_geometry(robot, meshes=False):
    """Pinocchio + coal on the same example-robot-data Panda file as ``robot`` (from
    ``robodyn.collision.example_robot_data.load_panda(meshes)``), with robot's pairs and coal's GJK
    tolerance at 1e-9 (at its default 1e-6 its cylinder distances are off by up to 2e-6 m);
    meshes become their convex hulls, as ours. (model, data, geometry model, geometry data)"""
    import pinocchio as pin
    from robodyn.collision.example_robot_data import panda_description
    d = panda_description()
    urdf = str(d / "urdf" / ("panda.urdf" if meshes else "panda_collision.urdf"))
    model = pin.buildModelFromUrdf(urdf)
    geom = pin.buildGeomFromUrdf(model, urdf, pin.COLLISION, package_dirs=[str(d.parents[2])])
    if meshes:
        for go in [g for g in geom.geometryObjects if hasattr(g.geometry, "buildConvexRepresentation")]:
            go.geometry.buildConvexRepresentation(False)
            go.geometry = go.geometry.convex
    idx = {o.name: i for i, o in enumerate(geom.geometryObjects)}
    for a, b in robot.collision_pairs:
        geom.addCollisionPair(pin.CollisionPair(idx[a], idx[b]))
    gdata = pin.GeometryData(geom)
    for k in range(len(gdata.distanceRequests)):
        gdata.distanceRequests[k].gjk_tolerance = 1e-9
    return model, pin.Data(model), geom, gdata


def rtb_model(name):
    """The Robotics Toolbox DH model of the same arm, or None."""
    try:
        import roboticstoolbox as rtb
    except ImportError:
        return None
    return {"puma560": rtb.models.DH.Puma560, "panda": rtb.models.DH.Panda, "ur5": rtb.models.DH.UR5}.get(name, lambda: None)()


def table(rows, headers):
    widths = [max(len(str(h)), *(len(str(r[i])) for r in rows)) for i, h in enumerate(headers)]
    line = "  ".join(f"{h:<{w}}" for h, w in zip(headers, widths))
    out = [line, "-" * len(line)]
    out += ["  ".join(f"{str(c):<{w}}" for c, w in zip(r, widths)) for r in rows]
    return "\n".join(out)


def cpu_model() -> str:
    """The CPU's model name (from /proc/cpuinfo; the platform's processor string elsewhere)."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    import platform

    return platform.processor() or platform.machine()


def header() -> str:
    """One line for the top of every benchmark: CPU, cores, the SIMD level the kernels run at
    (``robodyn.simd_level()``, capped by ``ROBODYN_SIMD``) and the load average."""
    import os

    import robodyn as rd

    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
    cap = os.environ.get("ROBODYN_SIMD", "")
    return (f"CPU: {cpu_model()}, {cores} cores; robodyn SIMD level: {rd.simd_level()}"
            f"{f' (ROBODYN_SIMD={cap})' if cap else ''}; load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
