"""Khalil & Bennis's regrouping rules vs the numerical base parameters (QR on random states).

Two independent routes to the base parameters of a modified-DH chain: the closed-form grouping
rules (identification/khalil_bennis.py) and the numerical column selection
(identification/base.py). They must agree column for column and coefficient for coefficient, and
the rules must leave the regressor's torques unchanged, Y pi = Y_base (K pi), for any pi.
"""
from __future__ import annotations

import numpy as np
import pytest

import robodyn as rd
from conftest import rand_inertia, random_dh
from robodyn.identification import IdentificationError, base_parameters, khalil_bennis
from robodyn.identification.khalil_bennis import transfer_matrix

H = np.pi / 2


def mdh(spec, name, seed=0):
    """A modified-DH robot from (joint, a, alpha, d, theta) rows, random masses and inertias."""
    rng = np.random.default_rng(seed)
    links = []
    for joint, a, alpha, d, theta in spec:
        m = rng.uniform(0.5, 5.0)
        links.append(rd.DHLink(a=a, alpha=alpha, d=d, theta=theta, joint=joint, mass=m, com=rng.uniform(-0.2, 0.2, 3),
                               inertia=rand_inertia(rng, m), qlim=(-0.5, 0.5) if joint == "P" else (-2.5, 2.5)))
    return rd.Robot.from_dh(links, convention="modified", name=name)


# arms with the particular geometries the first-link rules are about (parallel, coaxial and
# perpendicular axes, sliding along and across the first axis)
SPECIAL = {
    "planar 2R": [("R", 0, 0, 0, 0), ("R", 1.0, 0, 0, 0)],
    "scara RRPR": [("R", 0, 0, 0.4, 0), ("R", 0.4, 0, 0, 0), ("P", 0.3, 0, 0, 0), ("R", 0, 0, 0.1, 0)],
    "planar 3R": [("R", 0, 0, 0, 0), ("R", 1.0, 0, 0, 0), ("R", 0.8, 0, 0, 0)],
    "vertical planar 3R": [("R", 0, H, 0, 0), ("R", 1.0, 0, 0, 0), ("R", 0.8, 0, 0, 0)],
    "cylindrical RPP": [("R", 0, 0, 0.5, 0), ("P", 0, 0, 0, 0), ("P", 0.1, -H, 0, 0)],
    "skew RPP": [("R", 0, 0, 0.5, 0.3), ("P", 0.2, 0.4, 0, 0.7), ("P", 0.1, -H, 0, 0.2)],
    "stanford RRPRRR": [("R", 0, 0, 0.4, 0), ("R", 0, -H, 0.15, 0), ("P", 0, H, 0, 0), ("R", 0, 0, 0, 0),
                        ("R", 0, -H, 0, 0), ("R", 0, H, 0, 0)],
    "skew RPR": [("R", 0, 0.3, 0.2, 0), ("P", 0.2, 0.7, 0, 0.4), ("R", 0.1, 0.5, 0.2, 0)],
    "PRP": [("P", 0, 0, 0, 0), ("R", 0.1, H, 0, 0.3), ("P", 0.2, 0.6, 0, 0.5)],
}


def stacked(robot, gravity=None, samples=60, seed=1):
    rng = np.random.default_rng(seed)
    q = robot.random_q(samples, rng=rng)
    qd, qdd = rng.uniform(-2, 2, (samples, robot.dof)), rng.uniform(-5, 5, (samples, robot.dof))
    return robot.regressor(q, qd, qdd, friction=False, armature=False, gravity=gravity).reshape(-1, 10 * robot.dof)


def assert_rules_agree(robot, gravity=None):
    kb = khalil_bennis(robot, gravity=gravity)
    bp = base_parameters(robot, friction=False, gravity=gravity)
    # the rules leave every torque unchanged: Y pi = Y_base (K pi)
    W = stacked(robot, gravity)
    pi = np.random.default_rng(2).normal(size=W.shape[1])
    tau = W @ pi
    assert np.abs(W[:, kb.independent] @ kb.from_standard(pi) - tau).max() <= 1e-12 * np.abs(tau).max()
    # and give the numerical base parameters: the same columns, the same regrouping
    assert kb.count == bp.count
    np.testing.assert_array_equal(kb.independent, bp.independent)
    np.testing.assert_allclose(kb.K, bp.K, rtol=0, atol=1e-9 * max(1.0, np.abs(bp.K).max()))
    assert kb.names == bp.names
    return kb


@pytest.mark.parametrize("name, count", [("panda", 43), ("puma560_modified", 36)])
def test_the_rules_give_the_published_counts_and_the_numerical_grouping(name, count):
    kb = assert_rules_agree(rd.models.get(name))
    assert kb.count == count


@pytest.mark.parametrize("name, gravity, count", [("planar 2R", None, 4), ("planar 2R", [0.0, -9.81, 0.0], 6),
                                                  ("planar 3R", None, 7), ("planar 3R", [0.0, -9.81, 0.0], 9)])
def test_planar_arms_have_the_textbook_counts(name, gravity, count):
    # gravity along the joint axes (z) or in the plane of the arm
    assert assert_rules_agree(mdh(SPECIAL[name], name), gravity).count == count


def test_panda_relations_read_as_the_rules():
    kb = khalil_bennis(rd.models.panda())
    # joint 2 is perpendicular to joint 1 through the same point: YY2 lands on ZZ1 alone
    assert "ZZ1R = ZZ1 + YY2" in kb.relations
    # link 3 carries d3 = 0.316 m along z3: XX2R = XX2 - YY2 + YY3 + 2 d3 MZ3 + d3^2 M3 + ...
    xx2 = next(s for s in kb.relations if s.startswith("XX2R = "))
    assert xx2.startswith("XX2R = XX2 - YY2 + YY3 + 0.632 MZ3 + 0.099856 M3")


@pytest.mark.parametrize("name", sorted(SPECIAL))
@pytest.mark.parametrize("gravity", [None, [0.0, -9.81, 0.0]])
def test_the_rules_agree_on_particular_geometries(name, gravity):
    assert_rules_agree(mdh(SPECIAL[name], name), gravity)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("pattern", ["RRRRRR", "RRRRRRR", "PPR", "RPR", "RRP", "PRRP", "PPP", "RPRPR"])
@pytest.mark.parametrize("base_tool", [True, False])
def test_the_rules_agree_on_random_modified_dh_chains(seed, pattern, base_tool):
    assert_rules_agree(random_dh(seed, pattern, "modified", base_tool=base_tool))


def test_transfer_matrix_is_the_books_grouping_of_a_revolute_link():
    # Khalil & Dombre's rules for YY_j, MZ_j, M_j of a revolute joint j, written out
    a, alpha, d = 0.37, 0.61, -0.23
    c, s = np.cos(alpha), np.sin(alpha)
    R = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    T = transfer_matrix(R, [a, -d * s, d * c])
    body = lambda yy, mz, m: np.array([yy, 0, 0, yy, 0, 0, 0, 0, mz, m])  # noqa: E731
    yy, mz, m = 0.7, 0.3, 2.1
    got = T @ body(yy, mz, m)
    want = [yy + 2 * d * mz + d * d * m,                                  # XX
            a * s * (mz + d * m),                                          # XY
            -a * c * (mz + d * m),                                         # XZ
            c * c * yy + 2 * d * c * c * mz + (a * a + d * d * c * c) * m,  # YY
            c * s * (yy + 2 * d * mz + d * d * m),                         # YZ
            s * s * yy + 2 * d * s * s * mz + (a * a + d * d * s * s) * m,  # ZZ
            a * m,                                                         # MX
            -s * (mz + d * m),                                             # MY
            c * (mz + d * m),                                              # MZ
            m]                                                             # M
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-14)


def test_independent_columns_no_longer_drops_a_column_after_a_dependent_one():
    # with alpha3 = -pi/2 the unpivoted QR's reflector from a round-off column hid MZ3 (4 of 5
    # columns kept, then a rank error); Gram-Schmidt against the kept columns keeps all five
    r = mdh(SPECIAL["cylindrical RPP"], "cylindrical RPP")
    bp = base_parameters(r, friction=False)
    assert bp.count == 5
    assert bp.names == ["ZZ1R", "M2", "MX3", "MZ3", "M3"]


@pytest.mark.parametrize("robot", [rd.models.puma560(), rd.models.planar2r()], ids=["puma560", "planar2r"])
def test_standard_dh_is_refused_with_a_reason(robot):
    with pytest.raises(IdentificationError, match="modified-DH") as e:
        khalil_bennis(robot)
    assert isinstance(e.value, ValueError) and "base_parameters works for any robot" in str(e.value)
