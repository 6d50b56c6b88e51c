"""Robots that travel: pickle, deepcopy and process pools give the identical robot (issue 15)."""
from __future__ import annotations

import copy
import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import robodyn as rd


def _tree():
    """A branching robot from joint specs (two arms on one torso joint)."""
    J = rd.JointSpec
    return rd.Robot.from_joints([
        J("torso", "R", axis=(0, 0, 1), mass=3.0, com=(0, 0, 0.2), inertia=(0.1, 0.1, 0.05)),
        J("left", "R", parent="torso", origin=rd.transform(p=(0, 0.3, 0.4)), axis=(0, 1, 0), mass=1.0, com=(0.2, 0, 0)),
        J("right", "P", parent="torso", origin=rd.transform(p=(0, -0.3, 0.4)), axis=(1, 0, 0), mass=0.5, qlim=(-0.2, 0.3)),
    ], name="tree")


def _robots():
    out = {name: rd.models.get(name) for name in rd.models.names()}
    out["puma560 from its URDF"] = rd.Robot.from_urdf(rd.models.puma560().to_urdf())
    out["tree"] = _tree()
    heavy = rd.models.panda()
    p = heavy.dynamic_parameters()
    out["panda with changed parameters"] = heavy.with_dynamic_parameters(p * 1.1)
    moon = rd.models.ur5()
    moon.gravity = [0.0, 0.0, -1.62]
    out["ur5 on the moon"] = moon
    return out


ROBOTS = _robots()


def _outcome(f, *args):
    """the answer, or the error message where the call refuses (a massless link: M singular)"""
    try:
        return f(*args)
    except ValueError as e:
        return str(e)


def _answers(robot):
    """Every kind of answer: FK (every frame), Jacobian, dynamics and a seeded IK."""
    rng = np.random.default_rng(7)
    Q = robot.random_q(4, rng=rng)
    Qd = rng.normal(size=Q.shape)
    out = [robot.fk(Q), robot.fk_all(Q[0]), robot.jacobian(Q), robot.inverse_dynamics(Q, Qd, Qd),
           robot.mass_matrix(Q), _outcome(robot.forward_dynamics, Q, Qd, Qd), robot.gravity, robot.qlim,
           robot.dynamic_parameters()]
    if robot.n >= 6 and robot.parents == list(range(-1, robot.n - 1)):
        sol = robot.ik(robot.fk(Q[1]), seed=3)
        out.append(sol.q)
    return out, (robot.name, robot.n, robot.joint_names, robot.structure)


def _answers_remote(robot):
    return _answers(robot)


@pytest.mark.parametrize("name", list(ROBOTS))
def test_pickle_round_trip_is_exact(name):
    robot = ROBOTS[name]
    data = pickle.dumps(robot)
    back = pickle.loads(data)
    assert type(back) is type(robot)
    a, meta = _answers(robot)
    b, meta_b = _answers(back)
    assert meta == meta_b
    for x, y in zip(a, b):
        assert np.array_equal(np.asarray(x), np.asarray(y))   # to the last bit
    # the Python attributes travel too (named configurations, the DH table)
    assert set(vars(back)) == set(vars(robot))
    assert copy.deepcopy(robot).fk(robot.random_q()).shape == (4, 4)


def test_pickle_is_cheap_and_carries_no_work_buffers():
    robot = rd.models.panda()
    big = robot.fk(robot.random_q(10_000))       # fills work buffers; they must not travel
    assert big.shape == (10_000, 4, 4)
    assert len(pickle.dumps(robot)) < 20_000


def test_enforce_limits_survives_pickling():
    robot = rd.models.cartesian()
    robot.enforce_limits = True
    back = pickle.loads(pickle.dumps(robot))
    assert back.enforce_limits is True
    with pytest.raises(ValueError):
        back.fk(np.full(back.n, 1e3))


def test_robots_cross_a_process_pool():
    names = ["puma560", "panda", "tree"]
    with ProcessPoolExecutor(max_workers=2) as pool:
        remote = list(pool.map(_answers_remote, [ROBOTS[n] for n in names]))
    for n, (b, meta_b) in zip(names, remote):
        a, meta = _answers(ROBOTS[n])
        assert meta == meta_b
        for x, y in zip(a, b):
            assert np.array_equal(np.asarray(x), np.asarray(y))


def test_corrupt_pickle_is_a_clear_error():
    data = pickle.dumps(rd.models.puma560())
    bad = data.replace(b"RDMODEL2", b"RDMODELX")
    with pytest.raises(ValueError, match="cannot read a pickled robot"):
        pickle.loads(bad)


def _batch_in_child(k):
    r = ROBOTS["puma560"]
    Q = r.random_q(2000, rng=k)
    return float(np.sum(r.inverse_dynamics(Q, Q, Q))), float(np.sum(r.fk(Q)))


def test_a_forked_worker_runs_batches_after_the_parent_did():
    # the parent's worker threads do not cross a fork: the bindings build a pool per process
    r = ROBOTS["puma560"]
    Q = r.random_q(5000, rng=1)
    r.inverse_dynamics(Q, Q, Q)                          # the parent's pool is up
    import multiprocessing

    with ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("fork")) as pool:
        remote = list(pool.map(_batch_in_child, [0, 1]))
    assert remote == [_batch_in_child(0), _batch_in_child(1)]
