"""Closed-chain (constrained) dynamics against Pinocchio's constraintDynamics / impulseDynamics,
and the identities: J_c q_dd = -gamma, J_c q_dot+ = 0, finite-difference bias, energy balance."""
import numpy as np
import pinocchio as pin
import pytest

import robodyn as rd
from robodyn import closed_chain as cc
from robodyn.mechanism import FiveBar

FB = FiveBar.symmetric()
G = (0.0, -9.81, 0.0)


@pytest.fixture(scope="module")
def fivebar():
    robot, loop = cc.five_bar(FB, gravity=G)
    return robot, loop


def _states(robot, loop, count, seed=0):
    """Closed configurations and loop-consistent velocities near the usual working mode."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        theta = np.array([2.0, 1.1]) + rng.uniform(-0.3, 0.3, 2)
        q = loop.close(robot, FB.tree_configuration(theta))
        Jc = loop.jacobian(robot, q)
        qd = rng.normal(size=4)
        qd -= np.linalg.pinv(Jc) @ (Jc @ qd)
        out.append((q, qd, rng.normal(size=4) * [1, 0, 1, 0]))
    return out


def pin_constraints(model, pairs):
    """Pinocchio CONTACT_3D constraints (LOCAL_WORLD_ALIGNED) between (joint a, point a, joint b,
    point b) tuples, initialised: (data, constraint models, constraint datas)."""
    cms, cds = pin.StdVec_RigidConstraintModel(), pin.StdVec_RigidConstraintData()
    for ja, pa, jb, pb in pairs:
        cm = pin.RigidConstraintModel(pin.ContactType.CONTACT_3D, model, ja, pin.SE3(np.eye(3), np.asarray(pa, float)),
                                      jb, pin.SE3(np.eye(3), np.asarray(pb, float)), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        cms.append(cm)
        cds.append(cm.createData())
    data = model.createData()
    pin.initConstraintDynamics(model, data, cms, cds)
    return data, cms, cds


def _pin(robot, loop):
    model = pin.buildModelFromXML(robot.to_urdf())
    model.gravity.linear = np.array(G)
    ids = [model.getJointId(n) for n in robot.joint_names]
    return (model, *pin_constraints(model, [(ids[loop.link_a], loop.point_a, ids[loop.link_b], loop.point_b)]))


def _pin_q(model, q):
    # continuous joints: (cos, sin) per joint
    assert model.nq == 2 * len(q)
    return np.ravel(np.column_stack([np.cos(q), np.sin(q)]))


def test_forward_dynamics_matches_pinocchio(fivebar):
    robot, loop = fivebar
    model, data, cms, cds = _pin(robot, loop)
    prox = pin.ProximalSettings(1e-14, 1e-10, 200)
    for q, qd, tau in _states(robot, loop, 8):
        a = pin.constraintDynamics(model, data, _pin_q(model, q), qd, tau, cms, cds, prox)
        qdd, lam = cc.forward_dynamics(robot, q, qd, tau, [loop])
        np.testing.assert_allclose(qdd, a, rtol=0, atol=1e-9 * max(1, np.abs(a).max()))
        np.testing.assert_allclose(lam, data.lambda_c[:2], rtol=0, atol=1e-10)
        assert abs(data.lambda_c[2]) < 1e-12     # the planar loop's z row carries nothing


def _panda_contact():
    """A Panda whose flange point touches a point fixed in the world (a contact)."""
    robot = rd.models.panda()
    q = np.array([0.1, -0.4, 0.2, -2.0, 0.3, 1.6, 0.5])
    p_local = np.array([0.0, 0.0, 0.1])
    p_world = (robot.fk_all(q)[7] @ np.append(p_local, 1.0))[:3]
    loop = cc.LoopClosure(6, p_local, "base", p_world)
    model = pin.buildModelFromXML(robot.to_urdf())
    data, cms, cds = pin_constraints(model, [(model.getJointId(robot.joint_names[6]), p_local, 0, p_world)])
    return robot, q, loop, model, data, cms, cds


def test_contact_dynamics_and_impulse_match_pinocchio():
    robot, q, loop, model, data, cms, cds = _panda_contact()
    prox = pin.ProximalSettings(1e-14, 1e-12, 500)
    rng = np.random.default_rng(11)
    for _ in range(3):
        qd, tau = rng.normal(size=7), rng.normal(size=7) * 5
        a = pin.constraintDynamics(model, data, q, qd, tau, cms, cds, prox)
        qdd, lam = cc.forward_dynamics(robot, q, qd, tau, [loop])
        np.testing.assert_allclose(qdd, a, atol=1e-9)
        np.testing.assert_allclose(lam, data.lambda_c, atol=1e-9)
        for e in (0.0, 0.5):
            v = pin.impulseDynamics(model, data, q, qd, cms, cds, e, prox)
            qd_plus, impulse = cc.impulse_dynamics(robot, q, qd, [loop], restitution=e)
            np.testing.assert_allclose(qd_plus, v, atol=1e-8)
            np.testing.assert_allclose(impulse, data.impulse_c, atol=1e-8)


def test_impulse_on_the_loop_identities(fivebar):
    # (Pinocchio 4.1's impulseDynamics on a two-joint loop closure returns velocities that break its
    # own constraint Jacobian, J_c v+ != 0; the identities are the check here)
    robot, loop = fivebar
    rng = np.random.default_rng(3)
    for q, _, _ in _states(robot, loop, 5, seed=1):
        qd_minus = rng.normal(size=4)
        Jc, M = loop.jacobian(robot, q), robot.mass_matrix(q)
        for e in (0.0, 0.5, 1.0):
            qd_plus, impulse = cc.impulse_dynamics(robot, q, qd_minus, [loop], restitution=e)
            np.testing.assert_allclose(Jc @ qd_plus, -e * (Jc @ qd_minus), atol=1e-12)
            np.testing.assert_allclose(M @ (qd_plus - qd_minus), Jc.T @ impulse, atol=1e-12)


def test_jacobian_and_bias_by_finite_differences(fivebar):
    robot, loop = fivebar
    (q, qd, _), = _states(robot, loop, 1, seed=5)
    qd = qd + 0.3            # any velocity, not only a consistent one
    h = 1e-6
    J = loop.jacobian(robot, q)
    fd = np.column_stack([(loop.residual(robot, q + h * e) - loop.residual(robot, q - h * e)) / (2 * h) for e in np.eye(4)])
    np.testing.assert_allclose(J, fd, atol=1e-8)
    jdot_qd = (loop.jacobian(robot, q + h * qd) - loop.jacobian(robot, q - h * qd)) @ qd / (2 * h)
    np.testing.assert_allclose(loop.bias(robot, q, qd), jdot_qd, atol=1e-7)


def test_accelerations_keep_the_loop_closed(fivebar):
    robot, loop = fivebar
    for q, qd, tau in _states(robot, loop, 4, seed=2):
        qdd, _ = cc.forward_dynamics(robot, q, qd, tau, [loop])
        np.testing.assert_allclose(loop.jacobian(robot, q) @ qdd, -loop.bias(robot, q, qd), atol=1e-9)


def test_inverse_dynamics_inverts_forward_dynamics(fivebar):
    robot, loop = fivebar
    for q, qd, tau in _states(robot, loop, 4, seed=4):
        qdd, lam = cc.forward_dynamics(robot, q, qd, tau, [loop])
        tau_back, lam_back = cc.inverse_dynamics(robot, q, qd, qdd, [loop])
        np.testing.assert_allclose(tau_back, tau, atol=1e-9)
        np.testing.assert_allclose(lam_back, lam, atol=1e-9)
        assert tau_back[1] == 0.0 and tau_back[3] == 0.0


def test_simulation_keeps_loop_closed_and_energy(fivebar):
    robot, loop = fivebar
    q0 = loop.close(robot, FB.tree_configuration([2.0, 1.1]))
    run = cc.simulate(robot, q0, np.zeros(4), 1.0, [loop], dt=1e-3)
    assert np.abs(run.phi).max() < 1e-6                      # the loop stays closed [m]
    assert np.ptp(run.energy) < 1e-4 * abs(run.energy[0])    # passive: energy kept
    # the constraint forces do no work: the work of lambda^T J_c q_dot over the run is nil
    power = np.array([lam @ (loop.jacobian(robot, q) @ qd) for q, qd, lam in zip(run.q, run.qd, run.lam)])
    assert abs(np.sum(power) * 1e-3) < 1e-4 * abs(run.energy[0])   # 5e-5 J of 1.9 J here
    assert np.ptp(run.q[:, 0]) > 0.1                          # it really moved under gravity


def test_batches_answer_in_kind(fivebar):
    robot, loop = fivebar
    states = _states(robot, loop, 3, seed=7)
    Q, QD, TAU = (np.array(x) for x in zip(*states))
    for N in (1, 3):
        qdd, lam = cc.forward_dynamics(robot, Q[:N], QD[:N], TAU[:N], [loop])
        assert qdd.shape == (N, 4) and lam.shape == (N, 2)
        for k in range(N):
            a, l = cc.forward_dynamics(robot, Q[k], QD[k], TAU[k], [loop])
            np.testing.assert_array_equal(qdd[k], a)
            np.testing.assert_array_equal(lam[k], l)
        tau, _ = cc.inverse_dynamics(robot, Q[:N], QD[:N], qdd, [loop])
        assert tau.shape == (N, 4)
        qdp, imp = cc.impulse_dynamics(robot, Q[:N], QD[:N], [loop])
        assert qdp.shape == (N, 4) and imp.shape == (N, 2)


def test_bad_input(fivebar):
    robot, loop = fivebar
    q = loop.close(robot, FB.tree_configuration([2.0, 1.1]))
    with pytest.raises(rd.RangeError, match="axes"):
        cc.LoopClosure(1, (0, 0, 0), 3, (0, 0, 0), axes="xw")
    with pytest.raises(rd.ShapeError, match="point_a"):
        cc.LoopClosure(1, (0, 0), 3, (0, 0, 0))
    with pytest.raises(rd.RangeError, match="no joint named 'elbow'"):
        cc.LoopClosure("elbow", (0, 0, 0), 3, (0, 0, 0)).residual(robot, q)
    with pytest.raises(rd.RangeError, match="at least one"):
        cc.forward_dynamics(robot, q, np.zeros(4), np.zeros(4), [])
    with pytest.raises(rd.ShapeError, match=r"q: expected \(4,\)"):
        cc.forward_dynamics(robot, q[:3], np.zeros(4), np.zeros(4), [loop])
    with pytest.raises(rd.RangeError, match="baumgarte"):
        cc.forward_dynamics(robot, q, np.zeros(4), np.zeros(4), [loop], baumgarte=(-1, 0))
    with pytest.raises(rd.RangeError, match="restitution"):
        cc.impulse_dynamics(robot, q, np.zeros(4), [loop], restitution=2)
    # two copies of the same closure: redundant rows
    with pytest.raises(rd.SingularError, match="rank-deficient"):
        cc.forward_dynamics(robot, q, np.zeros(4), np.zeros(4), [loop, loop])
    # cranks that cannot assemble
    with pytest.raises(rd.SingularError, match="admit no assembly"):
        loop.close(robot, np.array([np.pi, 0.0, 0.0, 0.0]))
