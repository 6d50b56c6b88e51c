"""Validation on the real Panda log of Gaz et al. 2019 (../shared/data/panda-gaz2019): identify on
the first 70 % with friction (viscous, Coulomb, offset), validate on the last 30 %. The paper's
least-squares fit: relative error 1.41 %, condition number 121.88."""
from __future__ import annotations

import numpy as np
import pytest

import robodyn as rd
from robodyn import identification as ident

LOG = ident.panda_log_dir()
pytestmark = pytest.mark.skipif(LOG is None, reason="the real Panda log ../shared/data/panda-gaz2019 is absent")


@pytest.fixture(scope="module")
def split():
    log = ident.load_panda_log(LOG)
    assert log["q"].shape == (20544, 7) and log["t"].size == 20544
    d = ident.prepare(log["t"], log["q"], log["tau"], qd=log["qd"], cutoff_hz=5.0)
    return d.split(0.7)


@pytest.mark.parametrize("weighted", [False, True])
def test_panda_identification_validates_within_the_paper_figures(split, weighted):
    a, b = split
    r = rd.models.panda()
    res = ident.least_squares(r, a.q, a.qd, a.qdd, a.tau, weighted=weighted, friction=True)
    assert res.base.count == 64
    v = res.errors(b.q, b.qd, b.qdd, b.tau)
    assert v["rel_error"] <= 0.0141, v           # Gaz et al.: 1.41 %
    if not weighted:
        assert res.cond <= 121.88, res.cond      # Gaz et al.: 121.88
    # every joint's validation RMS stays small against its torque range
    assert np.all(v["rms"] < 0.05 * np.abs(b.tau).max(axis=0) + 0.05)


def test_panda_physically_consistent_fit(split):
    a, b = split
    r = rd.models.panda()
    s = slice(None, None, 10)
    res = ident.physically_consistent(r, a.q[s], a.qd[s], a.qdd[s], a.tau[s])
    assert res.is_feasible()
    e = b.tau - res.predict(b.q, b.qd, b.qdd)
    assert np.linalg.norm(e) / np.linalg.norm(b.tau) < 0.03


def test_panda_physically_consistent_reaches_the_target():
    # issue 24: <= 1.2 % on the last 30 % against the fixed 10 Hz reference, physically consistent: the
    # lagged sigmoid friction and position terms up to cos(3 q), sin(3 q), fitted on the first 70 % (every
    # 5th prepared sample, to keep the test short: 1.195 % as with every sample)
    log = ident.load_panda_log(LOG)
    d = ident.prepare(log["t"], log["q"], log["tau"], qd=log["qd"], cutoff_hz=5.0, decimate=5)
    a, b = d.split(0.7)
    r = rd.models.panda()
    pc = ident.physically_consistent(r, a.q, a.qd, a.qdd, a.tau, friction_model="sigmoid_lag", position_terms=3, iterations=2)
    assert pc.is_feasible()
    v = pc.errors(b)
    assert v["rel_error"] <= 0.012, v
    assert v.reference["rel_rms"][6] < 0.09, v   # q7: 19.3 % with the linear law
    assert np.all(pc.friction_fit.theta[:, 2] > 0.005)  # a friction lag of 14-40 ms on every joint
