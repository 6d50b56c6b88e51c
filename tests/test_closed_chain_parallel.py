"""Closed-chain dynamics of the Delta and the Stewart-Gough platform (trees of legs + loop closures):
the kinematics against robodyn.mechanism, the actuated torques against Pinocchio's constraintDynamics
on the same mechanisms built with its own API (translation / free-flyer platform joints), the
virtual-work (Jacobian-transpose) answer with massless legs, and the energy balance in simulation."""
import numpy as np
import pinocchio as pin
import pytest

import robodyn as rd
from robodyn import closed_chain as cc
from robodyn.link_kinematics import link_acceleration, link_twist
from robodyn.mechanism import DeltaRobot, StewartPlatform
from robodyn.spatial import rotx, roty, rotz
from test_closed_chain import pin_constraints

G = np.array([0.0, 0.0, -9.81])
DELTA = DeltaRobot.flexpicker_like()
STEWART = StewartPlatform.symmetric()
DELTA_MASS = (1.0, 0.3, 1.0)
STEWART_MASS = (1.5, 1.0, 10.0)
PROX = pin.ProximalSettings(1e-14, 1e-12, 500)


def _sines(t, amp, freq, phase):
    """x(t), x_dot, x_dd of amp sin(2 pi freq t + phase), per column."""
    w = 2 * np.pi * np.asarray(freq)
    arg = w * np.asarray(t)[:, None] + phase
    return amp * np.sin(arg), amp * w * np.cos(arg), -amp * w**2 * np.sin(arg)


def _delta_motion(robot, loops, t):
    """A platform trajectory of the Delta around its home point and the whole tree's motion."""
    x, xd, xdd = _sines(t, np.array([0.08, 0.06, 0.05]), [1.0, 1.0, 2.0], np.array([0.0, 0.5, 1.0]))
    return cc.prescribed_motion(robot, loops, [0, 1, 2], robot.home[:3] + x, xd, xdd, robot.home)


def _stewart_motion(robot, loops, t):
    x, xd, xdd = _sines(t, np.array([0.04, 0.03, 0.05, 0.10, 0.08, 0.12]), [1.0, 1.0, 1.5, 1.0, 0.5, 1.0],
                        np.linspace(0, 2, 6))
    return cc.prescribed_motion(robot, loops, range(6), robot.home[:6] + x, xd, xdd, robot.home)


def _rod(m, com, length):
    """Pinocchio's inertia of the uniform slender rod robodyn's builders use."""
    along = int(np.argmax(np.abs(com)))
    inertia = np.full(3, m * length**2 / 12)
    inertia[along] = 1e-6 * m
    return pin.Inertia(m, np.asarray(com, float), np.diag(inertia))


def _disc(m, radius):
    return pin.Inertia(m, np.zeros(3), np.diag(m * radius**2 * np.array([0.25, 0.25, 0.5])))


def _pin_delta(theta):
    """The Delta in Pinocchio's API: a translation joint for the platform, per arm RY at B_i, then
    a universal joint (RY, RX) whose frame points along the forearm at ``theta``."""
    d, (m_arm, m_fore, m_plat) = DELTA, DELTA_MASS
    model = pin.Model()
    model.gravity.linear = G
    jp = model.addJoint(0, pin.JointModelTranslation(), pin.SE3.Identity(), "platform")
    model.appendBodyToJoint(jp, _disc(m_plat, d.r), pin.SE3.Identity())
    p = d.fk(theta)
    pairs = []
    for i in range(3):
        j1 = model.addJoint(0, pin.JointModelRY(), pin.SE3(rotz(d.phi[i]), d.B[i]), f"theta{i + 1}")
        model.appendBodyToJoint(j1, _rod(m_arm, [d.L / 2, 0, 0], d.L), pin.SE3.Identity())
        rod = roty(theta[i]).T @ rotz(d.phi[i]).T @ (p + d.r * d.u[i] - d.elbows(theta)[i])
        j2 = model.addJoint(j1, pin.JointModelRY(), pin.SE3(roty(np.arctan2(rod[0], rod[2])), np.array([d.L, 0, 0])),
                            f"swing{i + 1}")
        j3 = model.addJoint(j2, pin.JointModelRX(), pin.SE3.Identity(), f"tilt{i + 1}")
        model.appendBodyToJoint(j3, _rod(m_fore, [0, 0, d.l / 2], d.l), pin.SE3.Identity())
        pairs.append((j3, [0, 0, d.l], jp, d.r * d.u[i]))
    return (model, *pin_constraints(model, pairs))


def _pin_stewart():
    """The Stewart-Gough platform in Pinocchio's API: a free-flyer platform, per leg RX, RY at b_i
    (axes across the leg at home) and PZ along it."""
    sp, (m_cyl, m_pis, m_plat) = STEWART, STEWART_MASS
    stroke = sp.leg_range[0]
    model = pin.Model()
    model.gravity.linear = G
    jp = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "platform")
    model.appendBodyToJoint(jp, _disc(m_plat, np.mean(np.linalg.norm(sp.p, axis=1))), pin.SE3.Identity())
    pairs = []
    for i, leg in enumerate(sp.legs(sp.home)):
        z = leg / np.linalg.norm(leg)
        x = np.cross([0.0, 1.0, 0.0], z)
        x /= np.linalg.norm(x)
        j1 = model.addJoint(0, pin.JointModelRX(), pin.SE3(np.column_stack([x, np.cross(z, x), z]), sp.b[i]), f"u{i}")
        j2 = model.addJoint(j1, pin.JointModelRY(), pin.SE3.Identity(), f"v{i}")
        model.appendBodyToJoint(j2, _rod(m_cyl, [0, 0, stroke / 2], stroke), pin.SE3.Identity())
        j3 = model.addJoint(j2, pin.JointModelPZ(), pin.SE3.Identity(), f"leg{i}")
        model.appendBodyToJoint(j3, _rod(m_pis, [0, 0, -stroke / 2], stroke), pin.SE3.Identity())
        pairs.append((j3, np.zeros(3), jp, sp.p[i]))
    return (model, *pin_constraints(model, pairs))


def _free_flyer_state(robot, q, qd):
    """Pinocchio's free-flyer (q, v) of the platform body (joint 6): pose, local twist."""
    T = robot.fk_all(q)[6]
    v, w = link_twist(robot, q, qd, 5)
    R = T[:3, :3]
    return (np.concatenate([T[:3, 3], pin.Quaternion(R).coeffs()]),
            np.concatenate([R.T @ v, R.T @ w]))


@pytest.fixture(scope="module")
def delta():
    robot, loops = cc.delta(DELTA, mass=DELTA_MASS)
    t = np.linspace(0.0, 1.0, 9)
    return robot, loops, t, _delta_motion(robot, loops, t)


@pytest.fixture(scope="module")
def stewart():
    robot, loops = cc.stewart_gough(STEWART, mass=STEWART_MASS)
    t = np.linspace(0.0, 1.0, 7)
    return robot, loops, t, _stewart_motion(robot, loops, t)


def test_delta_tree_kinematics_are_the_mechanisms(delta):
    robot, loops, t, (q, qd, qdd) = delta
    assert robot.structure == "PPP" + "RRR" * 3 and list(np.flatnonzero(robot.active)) == [3, 6, 9]
    for k in range(len(t)):
        theta = q[k, 3::3]
        np.testing.assert_allclose(theta, DELTA.ik(q[k, :3]), atol=1e-10)
        np.testing.assert_allclose(DELTA.jacobian(theta) @ qd[k, 3::3], qd[k, :3], atol=1e-10)
    # home at uneven actuated angles (the platform off the axis) is assembled too
    off, off_loops = cc.delta(DELTA, theta=(0.1, 0.5, 0.2))
    assert max(np.abs(c.residual(off, off.home)).max() for c in off_loops) < 1e-14
    np.testing.assert_allclose(off.home[:3], DELTA.fk([0.1, 0.5, 0.2]), atol=1e-15)
    # the accelerations are the velocities' rate (central differences along the trajectory)
    h = 1e-5
    qd_p, qd_m = (_delta_motion(robot, loops, t + s)[1] for s in (h, -h))
    np.testing.assert_allclose((qd_p - qd_m) / (2 * h), qdd, atol=2e-5 * np.abs(qdd).max())


def test_delta_inverse_dynamics_against_pinocchio(delta):
    robot, loops, t, (q, qd, qdd) = delta
    tau, lam = cc.inverse_dynamics(robot, q, qd, qdd, loops)
    assert tau.shape == (len(t), 12) and lam.shape == (len(t), 9)
    assert np.all(tau[:, [0, 1, 2, 4, 5, 7, 8, 10, 11]] == 0.0)
    model, data, cms, cds = _pin_delta(robot.home[3::3])
    for k in range(len(t)):
        a = pin.constraintDynamics(model, data, q[k], qd[k], tau[k], cms, cds, PROX)
        np.testing.assert_allclose(a, qdd[k], rtol=0, atol=1e-12 * np.abs(qdd[k]).max())
        np.testing.assert_allclose(data.lambda_c, lam[k], rtol=0, atol=1e-12 * np.abs(lam[k]).max())
    assert np.abs(tau).max() > 5.0                      # real torques [N m], gravity and motion


def test_delta_massless_legs_follow_virtual_work(delta):
    # legs without mass: tau = J^T m_p (p_dd - g), J the Delta's dp/dtheta
    _, loops0, t, _ = delta
    m_p = 2.5
    robot, loops = cc.delta(DELTA, mass=(0.0, 0.0, m_p))
    q, qd, qdd = _delta_motion(robot, loops, t)
    tau, _ = cc.inverse_dynamics(robot, q, qd, qdd, loops)
    for k in range(len(t)):
        J = DELTA.jacobian(q[k, 3::3])
        np.testing.assert_allclose(tau[k, 3::3], J.T @ (m_p * (qdd[k, :3] - G)), rtol=1e-10, atol=1e-10)


def test_delta_batches_answer_in_kind(delta):
    robot, loops, _, (q, qd, qdd) = delta
    for N in (1, 3):
        tau, lam = cc.inverse_dynamics(robot, q[:N], qd[:N], qdd[:N], loops)
        assert tau.shape == (N, 12) and lam.shape == (N, 9)
        np.testing.assert_array_equal(tau[N - 1], cc.inverse_dynamics(robot, q[N - 1], qd[N - 1], qdd[N - 1], loops)[0])
    rows = cc.prescribed_motion(robot, loops, [0, 1, 2], q[:1, :3], qd[:1, :3], qdd[:1, :3], robot.home)
    assert all(r.shape == (1, 12) for r in rows)


def test_delta_simulation_balances_energy_and_keeps_the_loops(delta):
    robot, loops, _, _ = delta
    # the holding torques at home plus a push on arm 1: the platform moves, the actuators do work
    hold, _ = cc.inverse_dynamics(robot, robot.home, np.zeros(12), np.zeros(12), loops)
    tau = hold + np.eye(12)[3] * 3.0
    run = cc.simulate(robot, robot.home, np.zeros(12), 0.3, loops, dt=2e-3, tau=tau)
    assert np.abs(run.phi).max() < 1e-6                                   # [m]
    power = np.einsum("ij,j->i", run.qd, tau)
    work = np.sum((power[1:] + power[:-1]) / 2) * 2e-3                    # actuator work [J]
    gain = run.energy[-1] - run.energy[0]
    assert abs(work) > 0.05
    assert abs(gain - work) < 1e-4 * abs(work)
    lam_power = [lam @ (np.vstack([c.jacobian(robot, qk) for c in loops]) @ qdk)
                 for qk, qdk, lam in zip(run.q, run.qd, run.lam)]
    assert np.abs(lam_power).max() < 1e-6 * np.abs(power).max()          # constraint forces do no work
    assert np.ptp(run.q[:, 3]) > 0.02                                     # arm 1 really turned [rad]


def test_stewart_tree_kinematics_are_the_mechanisms(stewart):
    robot, loops, t, (q, qd, _) = stewart
    assert robot.structure == "PPPRRR" + "RRP" * 6 and list(np.flatnonzero(robot.active)) == list(range(8, 24, 3))
    for k in range(len(t)):
        T = robot.fk_all(q[k])[6]
        np.testing.assert_allclose(T[:3, :3], rotx(q[k, 3]) @ roty(q[k, 4]) @ rotz(q[k, 5]), atol=1e-14)
        np.testing.assert_allclose(q[k, 8::3], STEWART.ik(T), atol=1e-10)
        v, w = link_twist(robot, q[k], qd[k], 5)
        np.testing.assert_allclose(qd[k, 8::3], STEWART.jacobian(T) @ np.concatenate([v, w]), atol=1e-10)


def test_stewart_inverse_dynamics_against_pinocchio(stewart):
    robot, loops, t, (q, qd, qdd) = stewart
    tau, lam = cc.inverse_dynamics(robot, q, qd, qdd, loops)
    assert np.all(np.delete(tau, np.arange(8, 24, 3), axis=1) == 0.0)
    model, data, cms, cds = _pin_stewart()
    for k in range(len(t)):
        qp, vp = _free_flyer_state(robot, q[k], qd[k])
        a = pin.constraintDynamics(model, data, np.concatenate([qp, q[k, 6:]]), np.concatenate([vp, qd[k, 6:]]),
                                   np.concatenate([np.zeros(6), tau[k, 6:]]), cms, cds, PROX)
        np.testing.assert_allclose(a[6:], qdd[k, 6:], rtol=0, atol=1e-12 * np.abs(qdd[k]).max())
        np.testing.assert_allclose(data.lambda_c, lam[k], rtol=0, atol=1e-12 * np.abs(lam[k]).max())
        # the platform's acceleration: Pinocchio's local spatial one against ours
        R = robot.fk_all(q[k])[6][:3, :3]
        acc, w_dot = link_acceleration(robot, q[k], qd[k], qdd[k], 5)
        np.testing.assert_allclose(a[3:6], R.T @ w_dot, atol=1e-12 * np.abs(qdd[k]).max())
        np.testing.assert_allclose(a[:3] + np.cross(vp[3:], vp[:3]), R.T @ acc, atol=1e-12 * np.abs(qdd[k]).max())
    assert np.abs(tau[:, 8::3]).max() > 10.0            # leg forces [N]


def test_stewart_massless_legs_follow_virtual_work(stewart):
    # legs without mass: J^T f = W, the platform's wrench [m (a - g); I w_dot + w x I w] at its COM
    _, _, t, _ = stewart
    m_p = 10.0
    robot, loops = cc.stewart_gough(STEWART, mass=(0.0, 0.0, m_p))
    q, qd, qdd = _stewart_motion(robot, loops, t)
    tau, _ = cc.inverse_dynamics(robot, q, qd, qdd, loops)
    radius = np.mean(np.linalg.norm(STEWART.p, axis=1))
    I_body = np.diag(m_p * radius**2 * np.array([0.25, 0.25, 0.5]))
    for k in range(len(t)):
        T = robot.fk_all(q[k])[6]
        R = T[:3, :3]
        I_w = R @ I_body @ R.T
        _, w = link_twist(robot, q[k], qd[k], 5)
        acc, w_dot = link_acceleration(robot, q[k], qd[k], qdd[k], 5)
        wrench = np.concatenate([m_p * (acc - G), I_w @ w_dot + np.cross(w, I_w @ w)])
        np.testing.assert_allclose(STEWART.jacobian(T).T @ tau[k, 8::3], wrench, rtol=1e-10, atol=1e-9)


def test_stewart_simulation_balances_energy_and_keeps_the_loops(stewart):
    robot, loops, _, _ = stewart
    hold, _ = cc.inverse_dynamics(robot, robot.home, np.zeros(24), np.zeros(24), loops)
    tau = hold + np.eye(24)[8] * 20.0                                     # leg 1 pushes 20 N more
    run = cc.simulate(robot, robot.home, np.zeros(24), 0.2, loops, dt=2e-3, tau=tau)
    assert np.abs(run.phi).max() < 1e-6
    power = np.einsum("ij,j->i", run.qd, tau)
    work = np.sum((power[1:] + power[:-1]) / 2) * 2e-3
    assert abs(work) > 1e-3
    assert abs(run.energy[-1] - run.energy[0] - work) < 1e-4 * abs(work)
    assert np.ptp(run.q[:, 8]) > 1e-3                                     # leg 1 moved [m]


def test_singular_and_bad_input(delta):
    robot, loops, _, _ = delta
    with pytest.raises(rd.RangeError, match="distinct joint indices"):
        cc.prescribed_motion(robot, loops, [0, 0, 1], np.zeros(3), np.zeros(3), np.zeros(3), robot.home)
    with pytest.raises(rd.ShapeError, match="q, qd, qdd"):
        cc.prescribed_motion(robot, loops, [0, 1, 2], np.zeros(3), np.zeros(2), np.zeros(3), robot.home)
    with pytest.raises(rd.SingularError, match="admit no assembly"):     # the platform out of reach
        cc.prescribed_motion(robot, loops, [0, 1, 2], [0.0, 0.0, -3.0], np.zeros(3), np.zeros(3), robot.home)
    with pytest.raises(rd.RangeError, match="mass"):
        cc.delta(mass=(-1, 0, 0))
    with pytest.raises(rd.RangeError, match="mass"):
        cc.stewart_gough(mass=(1, np.nan, 1))


def test_massless_legs_forward_dynamics_inverts_the_inverse(delta):
    # M is singular (legs without mass) but definite on the loops' motions: the whole KKT system
    _, _, t, _ = delta
    robot, loops = cc.delta(DELTA, mass=(0.0, 0.0, 2.5))
    q, qd, qdd = _delta_motion(robot, loops, t[:3])
    tau, lam = cc.inverse_dynamics(robot, q, qd, qdd, loops)
    qdd_back, lam_back = cc.forward_dynamics(robot, q, qd, tau, loops)
    np.testing.assert_allclose(qdd_back, qdd, atol=1e-9 * np.abs(qdd).max())
    np.testing.assert_allclose(lam_back, lam, atol=1e-9 * np.abs(lam).max())
    with pytest.raises(rd.SingularError, match="massless body"):     # nothing has mass: no motion is defined
        cc.forward_dynamics(cc.delta(DELTA, mass=(0.0, 0.0, 0.0))[0], q[0], qd[0], tau[0], loops)


def test_the_example_draws_the_efforts(tmp_path, monkeypatch, capsys):
    import runpy
    import sys
    from pathlib import Path

    out = tmp_path / "efforts.png"
    monkeypatch.setattr(sys, "argv", ["parallel_robot_dynamics.py", str(out)])
    runpy.run_path(str(Path(__file__).resolve().parents[1] / "examples" / "parallel_robot_dynamics.py"),
                   run_name="__main__")
    assert out.stat().st_size > 20_000
    assert "Delta torques" in capsys.readouterr().out
