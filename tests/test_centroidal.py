"""The centroidal momentum matrix A_G and its rate against Pinocchio's ccrba / dccrba /
computeCentroidalMomentumTimeVariation, on fixed-base URDF arms (UR5, Panda) and on a mobile base
(x, y, yaw) carrying the UR5, built in both; and against central differences."""
import numpy as np
import pinocchio as pin
import pytest

import robodyn as rd
from robodyn import centroidal as cg
from test_urdf_fast import PANDA, UR5
from test_urdf_support import pin_order, pin_q

RNG = np.random.default_rng(21)
MOUNT = rd.trans(0.1, -0.05, 0.4) @ np.block([[rd.rotz(0.3), np.zeros((3, 1))], [np.zeros((1, 3)), 1.0]])
BASE_MASS, BASE_COM, BASE_INERTIA = 30.0, np.array([0.02, 0.01, 0.2]), np.diag([1.2, 1.5, 2.0])


def _mobile_base(arm):
    """A planar base (prismatic x, y, revolute yaw, 30 kg) with ``arm`` mounted at MOUNT."""
    base = rd.Robot.from_joints([
        rd.JointSpec("base_x", "P", axis=(1, 0, 0)),
        rd.JointSpec("base_y", "P", axis=(0, 1, 0)),
        rd.JointSpec("base_yaw", "R", axis=(0, 0, 1), mass=BASE_MASS, com=BASE_COM, inertia=BASE_INERTIA),
    ], name="mobile_base")
    return base.attach(arm, at=MOUNT)


def _pin_mobile_base(arm_model):
    """The same mobile base in Pinocchio's API (PX, PY, RZ), the arm appended at MOUNT. The arm's
    root link (fixed to the world in its URDF: Pinocchio's ``inertias[0]``) rides on the yaw body
    in both: ``appendModel`` adds it to the joint the arm hangs from, robodyn's ``attach`` to the
    body carrying the flange."""
    base = pin.Model()
    jx = base.addJoint(0, pin.JointModelPX(), pin.SE3.Identity(), "base_x")
    jy = base.addJoint(jx, pin.JointModelPY(), pin.SE3.Identity(), "base_y")
    jr = base.addJoint(jy, pin.JointModelRZ(), pin.SE3.Identity(), "base_yaw")
    base.appendBodyToJoint(jr, pin.Inertia(BASE_MASS, BASE_COM, BASE_INERTIA), pin.SE3.Identity())
    fid = base.addFrame(pin.Frame("mount", jr, 0, pin.SE3(MOUNT), pin.FrameType.OP_FRAME))
    return pin.appendModel(base, arm_model, fid, pin.SE3.Identity())


def _cases():
    """(robot, Pinocchio model) pairs: the fixed-base UR5 and Panda URDFs and the mobile UR5."""
    ur5, panda = rd.Robot.from_urdf(str(UR5)), rd.Robot.from_urdf(str(PANDA))
    ur5_pin, panda_pin = pin.buildModelFromUrdf(str(UR5)), pin.buildModelFromUrdf(str(PANDA))
    return [(ur5, ur5_pin), (panda, panda_pin), (_mobile_base(ur5), _pin_mobile_base(ur5_pin))]


@pytest.fixture(scope="module")
def cases():
    if UR5 is None:
        pytest.fail("example-robot-data is not installed (it is in the test extra): no UR5/Panda URDF")
    return _cases()


def _state(robot):
    q = robot.random_q() if np.all(np.isfinite(robot.qlim)) else RNG.uniform(-1, 1, robot.n)
    return q, RNG.normal(size=robot.n), RNG.normal(size=robot.n)


def _pin_state(model, robot, q, qd, qdd):
    """Pinocchio's (q, v, a) for ours, joints matched by name (Pinocchio may hold more, e.g. fingers)."""
    order = pin_order(model, robot.joint_names)
    v, a = np.zeros(model.nv), np.zeros(model.nv)
    v[order], a[order] = qd, qdd
    names = list(robot.joint_names) + [nm for nm in model.names[1:] if nm not in robot.joint_names]
    full = np.zeros(len(names))
    full[:robot.n] = q
    return pin_q(model, names, full), v, a, order


def test_matrix_and_rate_match_pinocchio(cases):
    for robot, model in cases:
        data = model.createData()
        for _ in range(3):
            q, qd, qdd = _state(robot)
            qp, vp, ap, order = _pin_state(model, robot, q, qd, qdd)
            pin.dccrba(model, data, qp, vp)
            A, A_dot = cg.centroidal_momentum_matrix(robot, q), cg.centroidal_momentum_matrix_dot(robot, q, qd)
            scale = np.abs(data.Ag).max()
            np.testing.assert_allclose(A, data.Ag[:, order], rtol=0, atol=1e-12 * scale)
            np.testing.assert_allclose(A_dot, data.dAg[:, order], rtol=0, atol=1e-11 * max(1, np.abs(data.dAg).max()))
            pin.computeCentroidalMomentumTimeVariation(model, data, qp, vp, ap)
            h, h_dot = cg.centroidal_momentum_rate(robot, q, qd, qdd)
            np.testing.assert_allclose(h, data.hg.vector, atol=1e-11 * scale)
            np.testing.assert_allclose(h_dot, data.dhg.vector, atol=1e-10 * scale)
            np.testing.assert_allclose(cg.centroidal_momentum(robot, q, qd), h, rtol=0, atol=1e-13 * scale)


def test_central_differences(cases):
    # A_G_dot = dA_G/dt along q_dot; h_G_dot = A_G q_dd + A_G_dot q_dot along a motion
    for robot, _ in cases:
        q, qd, qdd = _state(robot)
        dt = 1e-6
        A_p, A_m = (cg.centroidal_momentum_matrix(robot, q + s * dt * qd) for s in (1, -1))
        np.testing.assert_allclose(cg.centroidal_momentum_matrix_dot(robot, q, qd), (A_p - A_m) / (2 * dt), atol=1e-7)
        h_p = cg.centroidal_momentum(robot, q + dt * qd + dt**2 / 2 * qdd, qd + dt * qdd)
        h_m = cg.centroidal_momentum(robot, q - dt * qd + dt**2 / 2 * qdd, qd - dt * qdd)
        np.testing.assert_allclose(cg.centroidal_momentum_rate(robot, q, qd, qdd)[1], (h_p - h_m) / (2 * dt), atol=1e-6)


def test_mobile_base_identities():
    # linear rows: m J_com; on the mobile base, moving x and y alone carries the whole mass
    arm = rd.models.panda()
    robot = _mobile_base(arm)
    q, qd, _ = _state(robot)
    A = cg.centroidal_momentum_matrix(robot, q)
    mass = robot.dynamic_parameters()[9::10].sum()
    np.testing.assert_allclose(A[:3], mass * robot.jacobian_com(q), atol=1e-12)
    np.testing.assert_allclose(A[:3, :2], mass * np.eye(3)[:, :2], atol=1e-12)
    np.testing.assert_allclose(A[3:, :2], 0.0, atol=1e-12)      # a translation has no momentum about G
    # kinetic energy >= |l|^2 / 2m (Koenig), with equality for a pure translation of the base
    e = robot.kinetic_energy(q, qd)
    h = A @ qd
    assert e >= h[:3] @ h[:3] / (2 * mass) - 1e-12
    qd_t = np.zeros(robot.n)
    qd_t[:2] = [0.3, -0.2]
    np.testing.assert_allclose(robot.kinetic_energy(q, qd_t), mass * 0.13 / 2, rtol=1e-12)


def test_mobile_base_forces_are_the_momentum_rate():
    # Newton-Euler of the whole robot: the base's x and y joints carry the horizontal force
    # l_dot, its yaw joint the vertical moment about its axis through o = (x, y, 0):
    # tau_yaw = (k_G_dot + (G - o) x l_dot)_z (gravity, vertical, has no moment about z)
    robot = _mobile_base(rd.models.ur5())
    for _ in range(3):
        q, qd, qdd = _state(robot)
        tau = robot.inverse_dynamics(q, qd, qdd)
        _, h_dot = cg.centroidal_momentum_rate(robot, q, qd, qdd)
        np.testing.assert_allclose(tau[:2], h_dot[:2], atol=1e-10 * np.abs(tau).max())
        r = robot.com(q) - np.array([q[0], q[1], 0.0])
        np.testing.assert_allclose(tau[2], h_dot[5] + np.cross(r, h_dot[:3])[2], atol=1e-10 * np.abs(tau).max())


def test_batches_answer_in_kind():
    robot = rd.models.ur5()
    Q, QD, QDD = (RNG.normal(size=(3, 6)) for _ in range(3))
    for N in (1, 3):
        A = cg.centroidal_momentum_matrix(robot, Q[:N])
        A_dot = cg.centroidal_momentum_matrix_dot(robot, Q[:N], QD[:N])
        h, h_dot = cg.centroidal_momentum_rate(robot, Q[:N], QD[:N], QDD[:N])
        assert A.shape == A_dot.shape == (N, 6, 6) and h.shape == h_dot.shape == (N, 6)
        assert cg.centroidal_momentum(robot, Q[:N], QD[:N]).shape == (N, 6)
        for k in range(N):
            np.testing.assert_array_equal(A_dot[k], cg.centroidal_momentum_matrix_dot(robot, Q[k], QD[k]))
            np.testing.assert_array_equal(h_dot[k], cg.centroidal_momentum_rate(robot, Q[k], QD[k], QDD[k])[1])
    with pytest.raises(rd.ShapeError, match="qd"):
        cg.centroidal_momentum_matrix_dot(robot, Q, QD[:2])
    with pytest.raises(rd.NonFiniteError):
        cg.centroidal_momentum_matrix(robot, np.full(6, np.nan))
    massless = rd.Robot.from_joints([rd.JointSpec("a", "R")])
    with pytest.raises(rd.ShapeError, match="no mass"):
        cg.centroidal_momentum_matrix(massless, [0.0])
