"""The root link of a robot (fixed to its base: a URDF's root link, the UR5's 4 kg ``base_link``,
the Panda's ``panda_link0``): kept by the URDF loader, left out of a fixed-base arm's dynamics,
welded by ``Robot.attach`` to the body that carries the arm (a mobile base), checked against
Pinocchio (``appendModel`` carries the arm's ``inertias[0]`` onto the parent joint), and kept by
every file and pickle."""
import pickle
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import robodyn as rd
from robodyn import centroidal as cg
from test_centroidal import BASE_COM, BASE_INERTIA, BASE_MASS, MOUNT, _mobile_base, _pin_mobile_base
from test_urdf_fast import PANDA, UR5
from test_urdf_support import pin_order, pin_q

RNG = np.random.default_rng(25)
OLD_PICKLE = Path(__file__).parent / "data" / "robots_rdmodel1.pickle"
#: the URDF arm pickled in OLD_PICKLE by robodyn 0.1.0 at 5c1bb55 (before the root link was kept)
OLD_ARM_URDF = (
    '<robot name="old"><link name="foot"><inertial><mass value="4"/>'
    '<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>'
    '<link name="l1"><inertial><origin xyz="0.1 0 0"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>'
    '<link name="l2"><inertial><origin xyz="0 0.1 0"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>'
    '<joint name="j1" type="revolute"><parent link="foot"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>'
    '<joint name="j2" type="revolute"><origin xyz="0.3 0 0" rpy="0.2 0 0"/><parent link="l1"/><child link="l2"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="20" velocity="3"/></joint></robot>')


@pytest.fixture(scope="module")
def arms():
    if UR5 is None:
        pytest.fail("example-robot-data is not installed (it is in the test extra): no UR5/Panda URDF")
    return [(rd.Robot.from_urdf(str(p)), pin.buildModelFromUrdf(str(p))) for p in (UR5, PANDA)]


def _state(robot):
    q = robot.random_q(rng=RNG) if np.all(np.isfinite(robot.qlim)) else RNG.uniform(-1, 1, robot.n)
    return q, RNG.normal(size=robot.n), RNG.normal(size=robot.n)


def _pin_state(model, robot, q, qd, qdd):
    order = pin_order(model, robot.joint_names)
    v, a = np.zeros(model.nv), np.zeros(model.nv)
    v[order], a[order] = qd, qdd
    return pin_q(model, robot.joint_names, q), v, a, order


def _total_mass(robot):
    return robot.dynamic_parameters(friction=False, armature=False)[9::10].sum()


def _same(a, b):
    return all(np.array_equal(x, y) for x, y in zip(a, b))


def test_the_urdf_root_link_is_kept(arms):
    # Pinocchio puts the root link on the universe joint: inertias[0], in the root link frame
    for robot, model in arms:
        m, c, I = robot.root_inertial
        Y = model.inertias[0]
        assert m == Y.mass and m > 0
        np.testing.assert_allclose(c, Y.lever, rtol=0, atol=1e-15)
        np.testing.assert_allclose(I, Y.inertia, rtol=0, atol=1e-15)
    assert arms[0][0].root_inertial[0] == 4.0                      # the UR5's base_link
    assert "root link: 4.000 kg, fixed to the base" in arms[0][0].table()
    assert "root link" not in rd.models.puma560().table()
    # a link welded to the root link joins it (parallel-axis theorem about the common COM)
    two = OLD_ARM_URDF.replace('<link name="l1">', '<link name="plate"><inertial><origin xyz="0 0 0.5"/><mass value="1"/>'
                               '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link><link name="l1">')
    two = two.replace("</robot>", '<joint name="weld" type="fixed"><parent link="foot"/><child link="plate"/></joint></robot>')
    m, c, I = rd.Robot.from_urdf(two).root_inertial
    assert m == 5.0
    np.testing.assert_allclose(c, [0, 0, 0.1], atol=1e-15)
    np.testing.assert_allclose(I, np.diag([0.1 + 4 * 0.01 + 0.16, 0.1 + 0.2, 0.1]), atol=1e-15)


def test_from_joints_welds_a_fixed_joint_on_the_base_to_the_root_link():
    # the same arm as OLD_ARM_URDF's foot + a 1 kg point on a fixed joint 0.5 m up
    arm = rd.Robot.from_joints([
        rd.JointSpec("foot", "fixed", mass=4.0, inertia=np.eye(3) * 0.1),
        rd.JointSpec("plate", "fixed", parent="base", origin=rd.trans(0, 0, 0.5), mass=1.0),
        rd.JointSpec("j1", "R", parent="base", axis=(0, 0, 1), mass=2.0, com=(0.1, 0, 0))])
    m, c, I = arm.root_inertial
    assert m == 5.0 and arm.dof == 1 and arm._desc["mass"].tolist() == [2.0]
    np.testing.assert_allclose(c, [0, 0, 0.1], atol=1e-15)
    np.testing.assert_allclose(I, np.diag([0.3, 0.3, 0.1]), atol=1e-15)


def test_a_fixed_base_arm_does_not_feel_its_root_link(arms):
    # the root link does not move: the same arm without it has the same dynamics to the bit
    for robot, _ in arms:
        bare = robot.with_root_inertial(0.0)
        assert bare.root_inertial[0] == 0.0 and robot.root_inertial[0] > 0
        heavy = robot.with_root_inertial(50.0, [0.3, -0.2, 0.1], np.diag([1.0, 2.0, 3.0]))
        for _ in range(2):
            q, qd, qdd = _state(robot)
            for r in (bare, heavy):
                assert np.array_equal(r.inverse_dynamics(q, qd, qdd), robot.inverse_dynamics(q, qd, qdd))
                assert np.array_equal(r.mass_matrix(q), robot.mass_matrix(q))
                assert np.array_equal(r.forward_dynamics(q, qd, qdd), robot.forward_dynamics(q, qd, qdd))
                assert np.array_equal(r.com(q), robot.com(q))
                assert np.array_equal(cg.centroidal_momentum_matrix(r, q), cg.centroidal_momentum_matrix(robot, q))
                assert _total_mass(r) == _total_mass(robot)


def test_a_mobile_base_carries_the_root_link(arms):
    # total mass, joint torques, M(q) and the centroidal momentum against Pinocchio's appendModel
    for robot, model in arms:
        mobile, pm = _mobile_base(robot), _pin_mobile_base(model)
        data = pm.createData()
        body_mass = robot.dynamic_parameters(friction=False, armature=False)[9::10].sum()
        assert _total_mass(mobile) == pytest.approx(BASE_MASS + body_mass + robot.root_inertial[0], rel=1e-15)
        assert _total_mass(mobile) == pytest.approx(pin.computeTotalMass(pm), rel=1e-15)
        for _ in range(3):
            q, qd, qdd = _state(mobile)
            qp, vp, ap, order = _pin_state(pm, mobile, q, qd, qdd)
            tau = mobile.inverse_dynamics(q, qd, qdd, friction=False, armature=False)
            scale = np.abs(tau).max()
            np.testing.assert_allclose(tau, pin.rnea(pm, data, qp, vp, ap)[order], rtol=0, atol=1e-12 * scale)
            M = pin.crba(pm, data, qp)
            M = np.triu(M) + np.triu(M, 1).T
            np.testing.assert_allclose(mobile.mass_matrix(q), M[np.ix_(order, order)], rtol=0, atol=1e-12 * np.abs(M).max())
            pin.ccrba(pm, data, qp, vp)
            np.testing.assert_allclose(cg.centroidal_momentum_matrix(mobile, q), data.Ag[:, order], rtol=0,
                                       atol=1e-12 * np.abs(data.Ag).max())
            np.testing.assert_allclose(mobile.com(q), pin.centerOfMass(pm, data, qp), rtol=0, atol=1e-12)


def test_the_base_forces_are_the_momentum_rate_with_the_root_link(arms):
    # Newton-Euler of the whole robot: x and y forces are l_dot, the yaw torque the moment rate
    for robot, _ in arms:
        mobile = _mobile_base(robot)
        for _ in range(3):
            q, qd, qdd = _state(mobile)
            tau = mobile.inverse_dynamics(q, qd, qdd, friction=False, armature=False)
            _, h_dot = cg.centroidal_momentum_rate(mobile, q, qd, qdd)
            np.testing.assert_allclose(tau[:2], h_dot[:2], rtol=0, atol=1e-10 * np.abs(tau).max())
            r = mobile.com(q) - np.array([q[0], q[1], 0.0])
            np.testing.assert_allclose(tau[2], h_dot[5] + np.cross(r, h_dot[:3])[2], rtol=0, atol=1e-10 * np.abs(tau).max())
        # a pure translation of the base moves the whole mass, root link included
        qd_t = np.zeros(mobile.n)
        qd_t[:2] = [0.3, -0.2]
        A = cg.centroidal_momentum_matrix(mobile, _state(mobile)[0])
        np.testing.assert_allclose(A[:2, :2], _total_mass(mobile) * np.eye(2), rtol=1e-14)


def test_the_flange_places_the_root_link(arms):
    # on a DH carrier with a tool and a turned mount, the root link's COM sits at
    # fk(q1) @ at @ other.base @ c_root: the composite COM is the mass-weighted mean of the parts
    ur5 = arms[0][0]
    m0, c0, _ = ur5.root_inertial
    ur5 = ur5.with_root_inertial(m0, [0.02, -0.01, 0.05])       # an off-centre root COM
    carrier = rd.models.puma560().with_tool(rd.trans(0.0, 0.0, 0.1) @ _rot4(rd.rotx(0.4)))
    at = rd.trans(0.05, 0.0, 0.02) @ _rot4(rd.roty(0.7))
    both = carrier.attach(ur5, at=at)
    for _ in range(3):
        q1, q2 = _state(carrier)[0], _state(ur5)[0]
        q = np.concatenate([q1, q2])
        p_root = (carrier.fk(q1) @ at @ ur5.base @ np.append(ur5.root_inertial[1], 1.0))[:3]
        T = carrier.fk(q1) @ at
        parts = [(_total_mass(carrier), carrier.com(q1)), (_total_mass(ur5), (T @ np.append(ur5.com(q2), 1.0))[:3]),
                 (m0, p_root)]
        expected = sum(m * p for m, p in parts) / sum(m for m, _ in parts)
        np.testing.assert_allclose(both.com(q), expected, rtol=0, atol=1e-13)
        assert _total_mass(both) == pytest.approx(sum(m for m, _ in parts), rel=1e-15)
    # the new robot's own root link is the carrier's
    assert both.root_inertial[0] == 0.0
    heavy = carrier.with_root_inertial(7.0, [0.1, 0.0, 0.0]).attach(ur5)
    assert _same(heavy.root_inertial, (7.0, np.array([0.1, 0.0, 0.0]), np.zeros((3, 3))))


def _rot4(R):
    T = np.eye(4)
    T[:3, :3] = R
    return T


def test_files_and_pickles_keep_the_root_link_bit_for_bit(arms, tmp_path):
    ur5 = arms[0][0]
    I = np.diag([0.1, 0.2, 0.3]) + 0.01 * (np.ones((3, 3)) - np.eye(3))
    puma = rd.models.puma560().with_root_inertial(3.0, [0.01, 0.02, -0.1], I)
    assert puma.links is not None                                # still a DH robot
    for robot in (ur5, _mobile_base(ur5), puma):
        back = [rd.Robot.load(robot.save(tmp_path / "r.urdf")), pickle.loads(pickle.dumps(robot))]
        if robot.links is not None:
            back.append(rd.Robot.load(robot.save(tmp_path / "r.toml")))
            back.append(rd.Robot.from_toml(robot.to_toml(angle_unit="rad")))
        for b in back:
            assert _same(b.root_inertial, robot.root_inertial), robot.name
            for k in ("mass", "com", "inertia"):
                assert np.array_equal(b._desc[k], robot._desc[k])
    # the model's bytes (the binary format pickles carry, RDMODEL2) come back to the byte
    for robot in (ur5, puma):
        data = robot.__reduce__()[1][1]
        assert data.startswith(b"RDMODEL2") and pickle.loads(pickle.dumps(robot)).__reduce__()[1][1] == data
    # DH edits carry it (the table is rebuilt, the root link kept beside it)
    for edited in (puma.with_payload(1.0, [0, 0, 0.1]), puma.perturbed(0.1, seed=1), puma.with_tool(rd.trans(0, 0, 0.2))):
        assert _same(edited.root_inertial, puma.root_inertial)
    text = puma.to_toml()
    assert "[root_link]" in text and "[root_link]" not in rd.models.puma560().to_toml()


def test_dh_splicing_keeps_the_first_robots_root_link():
    # DHRobot([r1, r2]) as the Toolbox: the first robot's root link stays on the base; a later
    # one would sit between links, which a DH table cannot hold
    b = rd.Robot.from_dh([rd.DHLink(a=1.0, mass=1.0), rd.DHLink(a=1.0, mass=1.0)], name="2R")
    a = b.with_root_inertial(2.0, [0, 0, 0.1])
    ab = rd.Robot.from_dh([a, b])
    assert ab.dof == 4 and _same(ab.root_inertial, a.root_inertial)
    assert _same((a + rd.DHLink(a=0.5)).root_inertial, a.root_inertial)
    with pytest.raises(rd.ModelError, match="item 2 .* has a root link"):
        rd.Robot.from_dh([b, a])
    with pytest.raises(rd.ModelError, match="root link"):
        rd.DHLink(a=0.5) + a


def test_a_bad_root_link_is_refused():
    r = rd.models.planar2r()
    with pytest.raises(rd.RangeError, match="mass"):
        r.with_root_inertial(-1.0)
    with pytest.raises(rd.ShapeError, match="com"):
        r.with_root_inertial(1.0, [0, 0])
    with pytest.raises(ValueError, match="not positive semi-definite"):
        r.with_root_inertial(1.0, [0, 0, 0], -np.eye(3))
    text = r.with_root_inertial(1.0).to_toml()
    at = text.index("[root_link]")
    bad = text[:at] + text[at:].replace("mass = 1.0 ", "mass = -1.0", 1)
    with pytest.raises(rd.ModelError, match="root_link.mass"):
        rd.Robot.from_toml(bad)
    urdf = OLD_ARM_URDF.replace('<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1"', '<inertia ixx="-0.1" ixy="0" ixz="0" iyy="0.1"')
    with pytest.raises(ValueError, match="root link inertia tensor is not positive semi-definite"):
        rd.Robot.from_urdf(urdf)


def test_robots_pickled_before_the_root_link_still_load():
    # written by robodyn 0.1.0 (5c1bb55): RDMODEL1 model bytes, a description without root keys
    with open(OLD_PICKLE, "rb") as f:
        data = f.read()
    assert b"RDMODEL1" in data
    old = pickle.loads(data)
    fresh = {"puma560": rd.models.puma560(), "urdf_arm": rd.Robot.from_urdf(OLD_ARM_URDF)}
    for name, robot in old.items():
        new = fresh[name]
        assert robot.root_inertial[0] == 0.0                      # the old bytes had no root link
        for _ in range(2):
            q, qd, qdd = _state(robot)
            assert np.array_equal(robot.fk(q), new.fk(q))
            assert np.array_equal(robot.inverse_dynamics(q, qd, qdd), new.inverse_dynamics(q, qd, qdd))
            assert np.array_equal(robot.mass_matrix(q), new.mass_matrix(q))
        assert np.array_equal(robot.vmax, new.vmax) and np.array_equal(robot.taumax, new.taumax)
        again = pickle.loads(pickle.dumps(robot))                 # written again in the new format
        assert np.array_equal(again.mass_matrix(robot.qz), robot.mass_matrix(robot.qz))
        carrier = rd.Robot.from_joints([rd.JointSpec("x", "P", axis=(1, 0, 0), mass=10.0)])
        assert _total_mass(carrier.attach(robot)) == pytest.approx(10.0 + _total_mass(robot), rel=1e-15)
    assert fresh["urdf_arm"].root_inertial[0] == 4.0              # read from the URDF again: it is kept


def test_to_urdf_writes_the_root_link_on_base_link(arms):
    text = arms[0][0].to_urdf()
    base_link = next(l for l in ET.fromstring(text).iter("link") if l.get("name") == "base_link")
    assert float(base_link.find("inertial/mass").get("value")) == 4.0
    assert ET.fromstring(rd.models.puma560().to_urdf()).find("link[@name='base_link']/inertial") is None


def test_a_massless_root_link_adds_nothing_to_the_carrying_body():
    # a root link with a COM but no mass or inertia (a URDF placeholder) is kept by the robot
    # itself, and welding it leaves the carrying body's inertial exactly as it was
    arm = rd.models.planar2r().with_root_inertial(0.0, [0.1, 0.2, 0.3])
    assert arm.root_inertial[1].tolist() == [0.1, 0.2, 0.3]
    cart = rd.Robot.from_joints([rd.JointSpec("x", "P", axis=(1, 0, 0), mass=3.0, com=(0.1, 0.7, 0.03))])
    both = cart.attach(arm)
    assert np.array_equal(both.masses, np.concatenate([cart.masses, arm.masses]))
    assert np.array_equal(both._link_inertial(0)[1], cart._link_inertial(0)[1])
