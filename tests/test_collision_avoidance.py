"""The worked example of issue 20: a Panda's tool on a straight line, a ball by its elbow."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import robodyn as rd
from robodyn.collision.example_robot_data import load_panda

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
from obstacle_avoidance import run  # noqa: E402


def test_elbow_hits_without_and_clears_with_avoidance():
    t, c0, c1, e0, e1 = run(steps=40, safety=0.02)
    assert c0.min() < -0.01           # without: the elbow goes 22.7 mm into the ball
    assert c1.min() >= 0.02 - 1e-9    # with: every pair keeps the safety distance
    assert e1.max() < 1e-4            # and the tool stays on the line
    assert e0.max() < 1e-4


def test_avoidance_rejects_bad_parameters():
    from robodyn.collision.avoidance import ik_step
    r = rd.models.panda()
    with pytest.raises(rd.RangeError, match="influence"):
        ik_step(r, r.qz if hasattr(r, "qz") else np.zeros(7), np.eye(4), safety=0.2, influence=0.1)


def test_ik_with_obstacles_keeps_the_safety_distance():
    robot = load_panda(tip_link="panda_hand")
    q0 = np.array([0, -0.785, 0, -2.356, 0, 1.571, 0.785])
    T = robot.fk(q0)
    T[:3, 3] += [0.2, 0, 0]
    scene = rd.collision.Scene()
    scene.add("ball", rd.collision.Sphere(0.05), [0.1, 0.0, 0.85])
    plain = robot.ik(T, q0=q0, q_near=q0)
    assert plain.success and robot.min_distance(plain.q, scene) < 0.0   # the plain solution hits
    r = robot.ik(T, q0=q0, q_near=q0, obstacles=scene, safety=0.02)
    assert r.success, r.reason
    assert robot.min_distance(r.q, scene) >= 0.02 - 1e-9
    assert np.allclose(robot.fk(r.q), T, atol=1e-7)
    # a ball on the target itself: the clearance cannot be kept, and it says so
    scene.move("ball", T[:3, 3])
    bad = robot.ik(T, q0=q0, q_near=q0, obstacles=scene, safety=0.02, max_iter=50)
    assert not bad.success and "clearance" in bad.reason


def test_check_collisions_on_a_trajectory():
    import robodyn.trajectory as rt
    robot = load_panda(tip_link="panda_hand")
    q0 = np.array([0, -0.785, 0, -2.356, 0, 1.571, 0.785])
    q1 = q0 + [0.0, 0.6, 0.0, 0.6, 0.0, 0.0, 0.0]
    traj = rt.jtraj(q0, q1, 2.0)
    scene = rd.collision.Scene()
    assert rt.check_collisions(traj, robot, scene, margin=0.01) is None
    # a ball on the path of the tool: found, and no sample before it was within the margin
    mid = robot.fk(traj.evaluate(1.0)[0])[:3, 3]
    scene.add("ball", rd.collision.Sphere(0.05), mid)
    hit = rt.check_collisions(traj, robot, scene, margin=0.01)
    assert hit is not None and hit.pair[1] == "ball" and 0 < hit.time < 1.0
    ts = np.linspace(0, hit.time, 50)[:-1]
    assert robot.min_distance(traj.evaluate(ts)[0], scene).min() >= 0.0
