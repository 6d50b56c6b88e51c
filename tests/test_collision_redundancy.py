"""Avoidance through redundancy beyond IK (issue 20): resolved-acceleration control with an
obstacle task in the Rust loop, Cartesian lines and arcs converted to joints with obstacles, and
robots rebuilt from others keeping their collision geometry."""
from __future__ import annotations

import pickle
import warnings

import numpy as np
import pytest

import robodyn as rd
import robodyn.trajectory as rt

from robodyn.collision.example_robot_data import load_panda

Q_READY = np.array([0, -0.785, 0, -2.356, 0, 1.571, 0.785])
BALL = [0.1, 0.0, 0.85]   # where the Panda's forearm passes when the tool moves 0.2 m along x


@pytest.fixture(scope="module")
def panda():
    return load_panda(tip_link="panda_hand")


@pytest.fixture()
def scene():
    s = rd.collision.Scene()
    s.add("ball", rd.collision.Sphere(0.05), BALL)
    return s


def _tool_line(robot, duration=2.0):
    T0 = robot.fk(Q_READY)
    T1 = T0.copy()
    T1[:3, 3] += [0.2, 0.0, 0.0]
    return rt.line(T0, T1, duration=duration, law="quintic")


def _ra(robot, path, **kw):
    return rd.control.ResolvedAcceleration(robot, kp=400, kd=40, null_kp=25, null_kd=10, posture=Q_READY,
                                           cartesian=path, **kw)


# ----------------------------------------------------------------------------- control
def test_resolved_acceleration_keeps_the_clearance(panda, scene):
    path = _tool_line(panda)
    plain = rd.simulate(panda, _ra(panda, path), Q_READY, t_final=2.5, q0=Q_READY)
    assert plain.clearance is None and plain.clearance_kept is None
    hit = panda.min_distance(plain.q, scene).min()
    assert hit < -0.01                       # the forearm goes 22.7 mm into the ball
    with warnings.catch_warnings():
        warnings.simplefilter("error")       # no ClearanceWarning
        res = rd.simulate(panda, _ra(panda, path, obstacles=scene, safety=0.02, influence=0.1), Q_READY,
                          t_final=2.5, q0=Q_READY)
    # the record is the distance the collision queries give at the recorded states
    assert np.allclose(res.clearance, panda.min_distance(res.q, scene), atol=1e-12)
    assert res.clearance.min() >= 0.02 - 1e-3 and res.clearance_kept
    k = int(np.argmin(res.clearance))
    assert res.closest_pair[k][1] == "ball"
    # the tool stays on the line: the obstacle task lives in the tool task's null space
    assert np.abs(res.x_error).max() < 1e-6
    assert np.allclose(res.x[-1, :3], path.end[:3, 3], atol=1e-6)


def test_resolved_acceleration_says_when_it_cannot_keep_the_clearance(panda, scene):
    # a ball on the tool's line: no null-space motion can clear it
    path = _tool_line(panda)
    scene.move("ball", path.end[:3, 3] - [0.0, 0.0, 0.07])
    with pytest.warns(rd.control.ClearanceWarning, match=r"clearance fell to .* at t = .* s \(panda_.* - ball\)"):
        res = rd.simulate(panda, _ra(panda, path, obstacles=scene), Q_READY, t_final=2.5, q0=Q_READY)
    assert res.clearance_kept is False and res.clearance.min() < 0.02


def test_resolved_acceleration_obstacles_batch_of_1_and_3(panda, scene):
    path = _tool_line(panda)
    ctrl = _ra(panda, path, obstacles=scene)
    one = rd.simulate(panda, ctrl, Q_READY, t_final=0.5, q0=Q_READY)
    for N in (1, 3):
        q0 = np.tile(Q_READY, (N, 1))
        q0[1:, 6] += np.linspace(0.01, 0.02, N - 1)
        runs = rd.simulate_batch(panda, ctrl, Q_READY, t_final=0.5, q0=q0)
        assert len(runs) == N
        assert np.array_equal(runs[0].q, one.q) and np.array_equal(runs[0].clearance, one.clearance)
        for r in runs:
            assert np.allclose(r.clearance, panda.min_distance(r.q, scene), atol=1e-12)


def test_resolved_acceleration_obstacle_settings_are_checked(panda, scene):
    with pytest.raises(rd.control.ControlError, match="influence must be > safety"):
        rd.control.ResolvedAcceleration(panda, obstacles=scene, safety=0.1, influence=0.05)
    with pytest.raises(rd.control.ControlError, match="Scene"):
        rd.control.ResolvedAcceleration(panda, obstacles=[0.1, 0.0, 0.8])
    with pytest.raises(rd.control.ControlError, match="safety"):
        rd.control.ResolvedAcceleration(panda, obstacles=scene, safety=-0.01)
    bare = rd.models.puma560()
    with pytest.raises(rd.control.ControlError, match="no collision pairs"):
        rd.simulate(bare, rd.control.ResolvedAcceleration(bare, obstacles=scene), bare.configs["qn"], t_final=0.01)


# ----------------------------------------------------------------------------- Cartesian paths
def _check_on_path(robot, traj, path, tol=1e-4):
    T = robot.fk(traj.q)
    Td = path.evaluate(traj.t)[0]
    assert np.abs(T[:, :3, 3] - Td[:, :3, 3]).max() < tol


def test_line_to_joints_with_obstacles(panda, scene):
    path = _tool_line(panda)
    path = path.resample(np.linspace(0, path.duration, 41))
    plain = rt.cartesian_to_joint(panda, path, Q_READY)
    assert panda.min_distance(plain.q, scene).min() < -0.01
    traj = rt.cartesian_to_joint(panda, path, Q_READY, obstacles=scene, safety=0.02, influence=0.15)
    _check_on_path(panda, traj, path)
    assert panda.min_distance(traj.q, scene).min() >= 0.02 - 1e-9
    assert traj.info["clearance"].min() >= 0.02 - 1e-9 and traj.info["path_error"].max() < 1e-4


def test_arc_to_joints_with_obstacles(panda, scene):
    T0 = panda.fk(Q_READY)
    T1 = T0.copy()
    T1[:3, 3] += [0.2, 0.0, 0.0]
    path = rt.arc(T0, T0[:3, 3] + [0.1, 0.04, 0.0], T1, duration=2.0, law="quintic", t=np.linspace(0, 2, 41))
    plain = rt.cartesian_to_joint(panda, path, Q_READY)
    assert panda.min_distance(plain.q, scene).min() < 0.0
    traj = rt.cartesian_to_joint(panda, path, Q_READY, obstacles=scene, safety=0.02, influence=0.15)
    _check_on_path(panda, traj, path)
    assert panda.min_distance(traj.q, scene).min() >= 0.02 - 1e-9
    # the arc's own tool positions are on its circle
    p = panda.fk(traj.q)[:, :3, 3]
    assert np.abs(np.linalg.norm(p - path.segments[0].center, axis=1) - path.segments[0].radius).max() < 1e-4


def test_path_with_obstacles_says_when_the_clearance_cannot_be_kept(panda, scene):
    path = _tool_line(panda).resample(np.linspace(0, 2.0, 21))
    scene.move("ball", path.end[:3, 3] - [0.0, 0.0, 0.07])
    with pytest.raises(rd.IKError, match="clearance|leaves the path"):
        rt.cartesian_to_joint(panda, path, Q_READY, obstacles=scene, safety=0.02)


# ----------------------------------------------------------------------------- rebuilt robots
def _geometry(robot):
    c = robot.collision
    return c.names, c.pairs, [d.reason for d in c.dropped]


@pytest.mark.parametrize("edit", ["with_payload", "perturbed", "with_tool", "with_base", "with_dynamic_parameters"])
def test_rebuilt_robots_keep_their_collision_geometry(edit):
    r = rd.models.puma560().with_capsules(0.05)
    r.add_collision(6, rd.collision.Sphere(0.04), rd.trans(0, 0, 0.1), name="gripper")
    new = {
        "with_payload": lambda: r.with_payload(1.0, [0, 0, 0.05]),
        "perturbed": lambda: r.perturbed(0.1, seed=0),
        "with_tool": lambda: r.with_tool(rd.trans(0, 0, 0.1)),
        "with_base": lambda: r.with_base(rd.trans(0, 0, 0.5)),
        "with_dynamic_parameters": lambda: r.with_dynamic_parameters(r.dynamic_parameters(friction=False, armature=False)),
    }[edit]()
    assert len(new.collision) == len(r.collision) > 0
    assert _geometry(new) == _geometry(r)
    scene, moved = rd.collision.Scene(), rd.collision.Scene()
    scene.add("post", rd.collision.Sphere(0.1), [0.5, 0.2, 0.3])
    # the same shapes on the same links: distances agree (a new base: the post moved with the arm)
    moved.add("post", rd.collision.Sphere(0.1), (new.base @ np.linalg.inv(r.base) @ [0.5, 0.2, 0.3, 1.0])[:3])
    q = r.configs["qn"]
    assert np.allclose(new.distances(q, moved).distance, r.distances(q, scene).distance, atol=1e-12)
    # the copy's geometry is its own
    new.add_collision(3, rd.collision.Sphere(0.02), name="extra")
    assert "extra" not in r.collision.names


def test_rebuilt_urdf_robot_keeps_its_unread_geometry(panda):
    fresh = load_panda(tip_link="panda_hand")
    heavy = fresh.with_payload(0.5)
    assert heavy.collision_pairs == panda.collision_pairs and len(heavy.collision) == len(panda.collision) > 30
    assert np.allclose(heavy.distances(Q_READY).distance, panda.distances(Q_READY).distance, atol=1e-12)
    # pickling a rebuilt robot keeps it too
    back = pickle.loads(pickle.dumps(heavy))
    assert back.collision_pairs == panda.collision_pairs
