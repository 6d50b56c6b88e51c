"""Khalil–Bennis symbolic regrouping (Khalil & Bennis 1995; Khalil & Dombre 2002, ch. 14) as a
cross-check of the numerical base parameters (QR on random samples, Gautier 1990) on modified-DH
revolute chains: planar 2R and 3R (gravity in the plane and normal to it) and the Puma 560.

The general rule for a revolute joint j >= 2 (Craig's a_{j-1}, alpha_{j-1}, d_j are Khalil's
d_j, alpha_j, r_j) removes YY_j, MZ_j and M_j:
  XXR_j = XX_j - YY_j,  MR_{j-1} = M_{j-1} + M_j,  MXR_{j-1} = MX_{j-1} + d M_j,
  MYR_{j-1} = MY_{j-1} - S (MZ_j + r M_j),  MZR_{j-1} = MZ_{j-1} + C (MZ_j + r M_j),
  XXR_{j-1} += YY_j + 2 r MZ_j + r^2 M_j,  XYR_{j-1} += d S (MZ_j + r M_j),
  XZR_{j-1} -= d C (MZ_j + r M_j),  YYR_{j-1} += C^2 YY_j + 2 r C^2 MZ_j + (d^2 + r^2 C^2) M_j,
  YZR_{j-1} += C S (YY_j + 2 r MZ_j + r^2 M_j),  ZZR_{j-1} += S^2 YY_j + 2 r S^2 MZ_j + (d^2 + r^2 S^2) M_j
(C, S = cos, sin alpha). The links near the base: link 1 turns about the fixed z0, so only ZZ1R
acts (and MX1R, MY1R when gravity is not along z0); a link whose axis stays parallel to z0
(alpha = 0 back to link 1) only through ZZR, MXR, MYR.
Checked here: the rules are identities of the regressor (W pi = W pi_R), their count is the
numerical rank, and every numerical base parameter beta = K pi equals the rules' regrouped one.
"""
from __future__ import annotations

import numpy as np
import pytest

import robodyn as rd
from robodyn.identification import base_parameters

XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M = range(10)


def _regroup(links, pi):
    """pi with the general rule applied from the last joint back to joint 2: the removed
    parameters (YY_j, MZ_j, M_j) set to 0, their effect moved to link j - 1"""
    pi = np.array(pi, dtype=float).reshape(-1, 10)
    for j in range(len(links) - 1, 0, -1):
        d, al, r = links[j].a, links[j].alpha, links[j].d
        c, s = np.cos(al), np.sin(al)
        yy, mz, m = pi[j, YY], pi[j, MZ], pi[j, M]
        p, h = pi[j - 1], mz + r * m
        pi[j, XX] -= yy
        p[XX] += yy + 2 * r * mz + r * r * m
        p[XY] += d * s * h
        p[XZ] -= d * c * h
        p[YY] += c * c * yy + 2 * r * c * c * mz + (d * d + r * r * c * c) * m
        p[YZ] += c * s * (yy + 2 * r * mz + r * r * m)
        p[ZZ] += s * s * yy + 2 * r * s * s * mz + (d * d + r * r * s * s) * m
        p[MX] += d * m
        p[MY] -= s * h
        p[MZ] += c * h
        p[M] += m
        pi[j, [YY, MZ, M]] = 0.0
    return pi.ravel()


def _rule_count(links, gravity):
    """the number of base parameters the rules leave"""
    count = 0
    parallel = True  # axis j parallel to z0 (alpha = 0 back to link 1)
    for j, link in enumerate(links):
        parallel = parallel and (j == 0 or abs(np.sin(link.alpha)) < 1e-12)
        if j == 0:
            count += 1 + (0 if np.allclose(np.cross(gravity, [0, 0, 1]), 0) else 2)  # ZZ1R (MX1R, MY1R)
        elif parallel:
            count += 3  # ZZR, MXR, MYR
        else:
            count += 7  # XXR, XY, XZ, YZ, ZZ, MXR, MYR (YY, MZ, M regrouped)
    return count


def _planar(k, gravity):
    links = [rd.DHLink(a=0.0 if i == 0 else 0.6 + 0.1 * i, mass=1.0 + i, com=(0.2, 0.05, 0.01), inertia=np.diag([0.01, 0.02, 0.03]))
             for i in range(k)]
    r = rd.Robot.from_dh(links, convention="modified", name=f"planar {k}R")
    return r, np.asarray(gravity, dtype=float)


CASES = [
    ("2R horizontal", *_planar(2, [0, 0, -9.81])),
    ("2R vertical", *_planar(2, [0, -9.81, 0])),
    ("3R horizontal", *_planar(3, [0, 0, -9.81])),
    ("3R vertical", *_planar(3, [-9.81, 0, 0])),
    ("Puma 560 (modified DH)", rd.models.puma560_modified(), np.array([0.0, 0.0, -9.81])),
]


@pytest.mark.parametrize("name,robot,gravity", CASES, ids=[c[0] for c in CASES])
def test_rules_regroup_exactly_and_count_the_base_parameters(name, robot, gravity):
    links = robot.links
    assert all(abs(getattr(l, "theta", 0.0)) == 0.0 for l in links)
    rng = np.random.default_rng(5)
    q, qd, qdd = robot.random_q(30, rng=rng), rng.uniform(-2, 2, (30, robot.dof)), rng.uniform(-3, 3, (30, robot.dof))
    W = robot.regressor(q, qd, qdd, friction=False, armature=False, gravity=gravity).reshape(-1, 10 * robot.dof)
    # the rules are identities of the regressor: W pi = W pi_R for any pi
    for _ in range(3):
        pi = rng.normal(size=10 * robot.dof)
        a, b = W @ pi, W @ _regroup(links, pi)
        assert np.max(np.abs(a - b)) < 1e-10 * max(1.0, np.max(np.abs(a)))
    # the regrouped columns (YY_j, MZ_j, M_j for j >= 2) are combinations of the others
    removed = [10 * j + c for j in range(1, robot.dof) for c in (YY, MZ, M)]
    keep = np.setdiff1d(np.arange(W.shape[1]), removed)
    assert np.linalg.matrix_rank(W[:, keep]) == np.linalg.matrix_rank(W)
    # the count the rules leave is the numerical one (the published 4 / 6 / 7 / 9 / 36)
    bp = base_parameters(robot, friction=False, gravity=gravity)
    assert _rule_count(links, gravity) == bp.count
    assert bp.count == {"2R horizontal": 4, "2R vertical": 6, "3R horizontal": 7, "3R vertical": 9, "Puma 560 (modified DH)": 36}[name]
    # and the numerical base set keeps none of the parameters the rules remove
    assert not set(bp.independent.tolist()) & set(removed)
    # the relations: each numerical base parameter beta = K pi is the rules' regrouped parameter
    pi = rng.normal(size=10 * robot.dof)
    np.testing.assert_allclose(bp.from_standard(pi), _regroup(links, pi)[bp.independent], rtol=1e-8, atol=1e-9)
