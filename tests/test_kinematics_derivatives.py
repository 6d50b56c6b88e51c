"""Link-velocity derivatives against Pinocchio's getFrameVelocityDerivatives and central
differences."""
import numpy as np
import pinocchio as pin
import pytest

import robodyn as rd
from robodyn.kinematics_derivatives import velocity_derivatives
from robodyn.link_kinematics import link_jacobian

RNG = np.random.default_rng(8)


def _velocity(r, q, qd, k, frame):
    J = link_jacobian(r, q, k)
    V = J @ qd
    T = r.fk_all(q)[k + 1]
    R, p = T[:3, :3], T[:3, 3]
    if frame == "local":
        return np.concatenate([R.T @ V[:3], R.T @ V[3:]])
    if frame == "world":
        return np.concatenate([V[:3] - np.cross(V[3:], p), V[3:]])
    return V


@pytest.fixture(scope="module")
def panda():
    r = rd.models.panda()
    model = pin.buildModelFromXML(r.to_urdf())
    return r, model, model.createData()


def _pin_links(panda, frames=(("local", pin.LOCAL), ("world", pin.WORLD))):
    """Three random states through computeForwardKinematicsDerivatives; for each, every link and
    frame: (q, qd, qdd, link, our frame name, Pinocchio's frame id, its reference frame)."""
    r, model, data = panda
    for _ in range(3):
        q, qd, qdd = r.random_q(), RNG.normal(size=7), RNG.normal(size=7)
        pin.computeForwardKinematicsDerivatives(model, data, q, qd, qdd)
        for k in range(r.n):
            for frame, pf in frames:
                yield q, qd, qdd, k, frame, model.getFrameId(f"link{k + 1}"), pf


def test_matches_pinocchio(panda):
    r, model, data = panda
    for q, qd, _, k, frame, fid, pf in _pin_links(panda):
        dq, dv = pin.getFrameVelocityDerivatives(model, data, fid, pf)
        ours = velocity_derivatives(r, q, qd, k, frame)
        np.testing.assert_allclose(ours[0], dq, atol=1e-13)
        np.testing.assert_allclose(ours[1], dv, atol=1e-13)
    # Pinocchio's LOCAL_WORLD_ALIGNED: ours less [w x v_m; 0]
    for q, qd, _, k, _, fid, pf in _pin_links(panda, (("world_aligned", pin.LOCAL_WORLD_ALIGNED),)):
        dq, _ = pin.getFrameVelocityDerivatives(model, data, fid, pf)
        J = link_jacobian(r, q, k)
        shift = np.vstack([np.cross(J[3:] @ qd, J[:3].T).T, np.zeros((3, 7))])
        np.testing.assert_allclose(velocity_derivatives(r, q, qd, k, "world_aligned")[0] - shift, dq, atol=1e-13)


@pytest.mark.parametrize("frame", ["local", "world_aligned", "world"])
def test_central_differences(panda, frame):
    r = panda[0]
    q, qd = r.random_q(), RNG.normal(size=7)
    h = 1e-6
    for k in (2, 6):
        dq, dqd = velocity_derivatives(r, q, qd, k, frame)
        fd_q = np.column_stack([(_velocity(r, q + h * e, qd, k, frame) - _velocity(r, q - h * e, qd, k, frame)) / (2 * h)
                                for e in np.eye(7)])
        fd_qd = np.column_stack([(_velocity(r, q, qd + h * e, k, frame) - _velocity(r, q, qd - h * e, k, frame)) / (2 * h)
                                 for e in np.eye(7)])
        np.testing.assert_allclose(dq, fd_q, atol=1e-8)
        np.testing.assert_allclose(dqd, fd_qd, atol=1e-8)


def test_batches_and_bad_input(panda):
    r = panda[0]
    Q, QD = np.array([r.random_q() for _ in range(3)]), RNG.normal(size=(3, 7))
    for N in (1, 3):
        dq, dqd = velocity_derivatives(r, Q[:N], QD[:N], 5)
        assert dq.shape == dqd.shape == (N, 6, 7)
        for k in range(N):
            np.testing.assert_array_equal(dq[k], velocity_derivatives(r, Q[k], QD[k], 5)[0])
    with pytest.raises(rd.RangeError, match="frame"):
        velocity_derivatives(r, Q[0], QD[0], 5, frame="tool")
    with pytest.raises(rd.RangeError, match="link"):
        velocity_derivatives(r, Q[0], QD[0], 7)
    with pytest.raises(rd.ShapeError, match="q, qd"):
        velocity_derivatives(r, Q, QD[:2], 1)


def test_acceleration_derivatives_match_pinocchio(panda):
    from robodyn.kinematics_derivatives import acceleration_derivatives

    r, model, data = panda
    for q, qd, qdd, k, frame, fid, pf in _pin_links(panda):
        theirs = pin.getFrameAccelerationDerivatives(model, data, fid, pf)
        for ours, ref in zip(acceleration_derivatives(r, q, qd, qdd, k, frame), theirs):
            np.testing.assert_allclose(ours, ref, atol=1e-12)


def test_acceleration_derivatives_on_a_tree_with_a_slide():
    # a tree with a prismatic joint: the complex-step moves and central differences agree
    from robodyn.kinematics_derivatives import _acceleration, acceleration_derivatives

    r = rd.Robot.from_joints([
        rd.JointSpec("turn", "R", axis=(0, 0, 1)),
        rd.JointSpec("slide", "P", axis=(1, 0, 0), origin=rd.trans(0, 0, 0.5), qlim=(-1, 1)),
        rd.JointSpec("wrist", "R", axis=(0, 1, 0), origin=rd.trans(0.2, 0, 0)),
        rd.JointSpec("side", "R", axis=(1, 0, 0), origin=rd.trans(0, 0.3, 0), parent="turn"),
    ])
    q, qd, qdd = np.array([0.3, 0.2, -0.4, 0.7]), RNG.normal(size=4), RNG.normal(size=4)

    def accel(qq):
        return _acceleration(r, r.joint_axes_world(qq), r.fk_all(qq)[3], 2, qd, qdd, "local")

    h = 1e-6
    fd = np.column_stack([(accel(q + h * e) - accel(q - h * e)) / (2 * h) for e in np.eye(4)])
    np.testing.assert_allclose(acceleration_derivatives(r, q, qd, qdd, 2)[1], fd, atol=1e-8)
    Q = np.array([q, q + 0.1])
    out = acceleration_derivatives(r, Q, np.array([qd, qd]), np.array([qdd, qdd]), 3, "world")
    assert all(o.shape == (2, 6, 4) for o in out)
    np.testing.assert_array_equal(out[1][0], acceleration_derivatives(r, q, qd, qdd, 3, "world")[1])
