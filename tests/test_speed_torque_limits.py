"""``Robot.vmax`` and ``Robot.taumax``: the joint speed and torque limits a model holds (a URDF's
``<limit velocity effort>``, a DH link's ``vmax`` / ``taumax``), ``inf`` where it holds none, kept
through edits, composition and files; the viewer's "fastest" profile and ``robodyn traj`` read
them."""
import pickle
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import robodyn as rd
from robodyn.cli.traj import _model_vmax
from robodyn.viewer import Program
from test_urdf_fast import UR5


def _urdf_limits(path, names):
    """(velocity, effort) of the named joints, read from the URDF file itself."""
    joints = {j.get("name"): j for j in ET.parse(path).getroot().findall("joint")}   # not <transmission>s
    lim = [joints[nm].find("limit") for nm in names]
    return np.array([float(l.get("velocity")) for l in lim]), np.array([float(l.get("effort")) for l in lim])


def _dh_arm():
    # a 3-joint DH arm with limits on two joints, the third without (revolute, prismatic, revolute)
    return rd.Robot.from_dh([rd.DHLink(a=0.5, mass=2.0, vmax=2.0, taumax=40.0),
                             rd.DHLink(joint="P", alpha=np.pi / 2, mass=1.0, qlim=(0.0, 0.5), vmax=0.3, taumax=200.0),
                             rd.DHLink(a=0.2, mass=0.5)], name="rpr")


def test_the_limits_are_the_models():
    if UR5 is None:
        pytest.fail("example-robot-data is not installed (it is in the test extra): no UR5 URDF")
    ur5 = rd.Robot.from_urdf(str(UR5))
    v, e = _urdf_limits(UR5, ur5.joint_names)
    assert np.array_equal(ur5.vmax, v) and np.array_equal(ur5.taumax, e)
    arm = _dh_arm()
    assert arm.vmax.tolist() == [2.0, 0.3, np.inf] and arm.taumax.tolist() == [40.0, 200.0, np.inf]
    puma = rd.models.puma560()
    assert puma.vmax.shape == puma.taumax.shape == (6,) and np.isinf(puma.vmax).all() and np.isinf(puma.taumax).all()
    assert rd.models.panda().vmax.tolist() == [2.175] * 4 + [2.61] * 3


def test_the_limits_are_read_only_copies():
    arm = _dh_arm()
    v = arm.vmax
    v[0] = 99.0
    assert arm.vmax[0] == 2.0
    with pytest.raises(AttributeError):
        arm.vmax = np.ones(3)
    with pytest.raises(AttributeError):
        arm.taumax = np.ones(3)


def test_edits_and_composition_keep_them(tmp_path):
    arm = _dh_arm()
    v, t = arm.vmax, arm.taumax
    for edited in (arm.with_payload(1.0, [0, 0, 0.1]), arm.with_tool(rd.trans(0, 0, 0.1)), arm.perturbed(0.1, seed=2),
                   arm.with_base(rd.trans(0, 0, 1.0)), arm.with_root_inertial(2.0)):
        assert np.array_equal(edited.vmax, v) and np.array_equal(edited.taumax, t)
    arm.payload(2.0, [0, 0, 0.05])                              # in place, the Toolbox's payload
    assert np.array_equal(arm.vmax, v) and np.array_equal(arm.taumax, t)
    both = arm.attach(rd.models.panda())
    assert np.array_equal(both.vmax, np.concatenate([v, rd.models.panda().vmax]))
    assert np.array_equal(both.taumax, np.concatenate([t, rd.models.panda().taumax]))
    linked = rd.models.planar2r() + rd.DHLink(a=0.5, vmax=1.5, taumax=9.0)
    assert linked.vmax.tolist() == [np.inf, np.inf, 1.5] and linked.taumax.tolist() == [np.inf, np.inf, 9.0]
    # files and pickles: the same limits to the bit
    for back in (rd.Robot.load(arm.save(tmp_path / "a.toml")), rd.Robot.load(arm.save(tmp_path / "a.urdf")),
                 rd.Robot.from_toml(arm.to_toml(angle_unit="rad")), pickle.loads(pickle.dumps(arm)),
                 rd.Robot.load(both.save(tmp_path / "b.urdf"))):
        ref = both if back.n == both.n else arm
        assert np.array_equal(back.vmax, ref.vmax) and np.array_equal(back.taumax, ref.taumax)


def test_the_viewer_and_the_cli_read_them():
    panda, puma = rd.models.panda(), rd.models.puma560()
    lim = Program("panda").fastest_limits(panda)
    assert np.array_equal(lim["vlim"], panda.vmax) and np.array_equal(lim["tau_limits"], panda.taumax)
    assert np.array_equal(_model_vmax(panda), panda.vmax)
    # where the model has none (inf): the program's vmax, no torque limits; the CLI gets None
    lim = Program("puma", vmax=0.7).fastest_limits(puma)
    assert lim["vlim"].tolist() == [0.7] * 6 and "tau_limits" not in lim
    assert _model_vmax(puma) is None and _model_vmax(_dh_arm()) is None   # one joint without a limit


def test_masses_are_the_bodies_and_a_copy():
    # a DH arm's link masses; a URDF's child-link masses (the UR5's, read from its file)
    arm = _dh_arm()
    assert arm.masses.tolist() == [2.0, 1.0, 0.5]
    m = arm.masses
    m[:] = 0.0                                   # a copy: the robot keeps its masses
    assert arm.masses.tolist() == [2.0, 1.0, 0.5]
    if UR5 is None:
        pytest.fail("example-robot-data is not installed (it is in the test extra): no UR5 URDF")
    ur5 = rd.Robot.from_urdf(str(UR5))
    root = ET.parse(UR5).getroot()
    child = {j.get("name"): j.find("child").get("link") for j in root.findall("joint")}
    mass = {l.get("name"): float(l.find("inertial/mass").get("value")) for l in root.findall("link") if l.find("inertial") is not None}
    want = [mass[child[nm]] for nm in ur5.joint_names]
    # the wrist-3 body also carries the links welded to it (ee_link, tool0: massless in this file)
    assert np.allclose(ur5.masses, want, rtol=0, atol=1e-12), (ur5.masses, want)
    assert ur5.masses.sum() + ur5.root_inertial[0] == pytest.approx(sum(mass.values()), abs=1e-12)
    # the viewer's fastest profile keeps torque limits only for a model with masses
    assert "tau_limits" in Program("ur5").fastest_limits(ur5)
    massless = rd.Robot.from_dh([rd.DHLink(a=0.5, vmax=2.0, taumax=40.0)])
    assert massless.masses.tolist() == [0.0] and "tau_limits" not in Program("x").fastest_limits(massless)
