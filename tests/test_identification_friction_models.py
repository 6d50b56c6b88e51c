"""Nonlinear friction laws (sigmoid of Gaz et al. 2019, Stribeck) identified with the rigid-body base
parameters by variable projection; the physically consistent fit with them; a simulated Panda with
known parameters, the paper's sigmoid friction and noise of the real log's level."""
from __future__ import annotations

import numpy as np
import pytest

import robodyn as rd
from robodyn import identification as ident
from robodyn.identification import IdentificationError
from robodyn.identification.friction import FrictionFit, friction_law

# Gaz et al. 2019, supplementary material, Table I: phi1 [N m], phi2 [s/rad], phi3 [rad/s] of joints 1..7
GAZ_PHI = np.array([[0.54615, 0.87224, 0.64068, 1.2794, 0.83904, 0.30301, 0.56489],
                    [5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336],
                    [0.039533, 0.025882, -0.04607, 0.036194, 0.026226, -0.021047, 0.0035526]])
# std of (measured torque - its 10 Hz zero-phase low-pass) on the real Panda log, joints 1..7 [N m]
PANDA_NOISE = np.array([0.2837, 0.3923, 0.246, 0.3753, 0.0904, 0.1074, 0.0265])
FV = np.array([0.02, 0.04, 0.03, 0.05, 0.08, 0.02, 0.02])       # N m s/rad
FO = np.array([-0.3, -0.17, 0.05, -0.2, 0.09, 0.01, -0.01])      # N m


def _panda_run(rate=500.0, seconds=2 * np.pi / (0.15 * np.pi), seed=0):
    # a random 5-harmonic Fourier excitation (wf = 0.15 pi, one period, as the paper's), exact states
    r = rd.models.panda()
    g = np.random.default_rng(seed)
    lo, hi = r.qlim
    t = np.arange(0.0, seconds, 1.0 / rate)
    coef = 0.18 * g.normal(size=(7, 2, 5))  # |qd| up to about 1.5 rad/s, as the real log
    q, qd, qdd = ident.fourier_states(coef, 0.15 * np.pi, (lo + hi) / 2, t)
    return r, t, q, qd, qdd


def _sigmoid_truth():
    c = np.column_stack([FV, FO, GAZ_PHI[0]])
    return FrictionFit(friction_law("sigmoid"), c, GAZ_PHI[1:].T.copy(), np.zeros_like(c), np.zeros((7, 2)))


@pytest.fixture(scope="module")
def simulated_panda():
    r, t, q, qd, qdd = _panda_run()
    truth = _sigmoid_truth()
    tau = r.inverse_dynamics(q, qd, qdd, friction=False, armature=False) + truth.torque(qd)
    noisy = tau + PANDA_NOISE * np.random.default_rng(5).standard_normal(tau.shape)
    res = ident.least_squares(r, q, qd, qdd, noisy, friction_model="sigmoid")
    return r, (q, qd, qdd, tau, noisy), truth, res


def test_sigmoid_law_is_the_papers_formula():
    law = friction_law("sigmoid")
    qd = np.linspace(-2, 2, 41)
    p1, p2, p3 = 0.8, 9.0, 0.03
    G, dG = law.columns(qd, np.array([p2, p3]))
    want = p1 / (1 + np.exp(-p2 * (qd + p3))) - p1 / (1 + np.exp(-p2 * p3))
    np.testing.assert_allclose(G @ [0.0, 0.0, p1], want, rtol=1e-13, atol=1e-15)
    assert G[20] @ [0.0, 0.0, p1] == pytest.approx(0.0, abs=1e-15)  # no friction at rest
    # derivatives against central differences
    for k, h in ((0, 1e-5), (1, 1e-7)):
        th = np.array([p2, p3]); tp, tm = th.copy(), th.copy()
        tp[k] += h; tm[k] -= h
        fd = (law.columns(qd, tp)[0] - law.columns(qd, tm)[0]) / (2 * h)
        np.testing.assert_allclose(dG[:, :, k], fd, rtol=1e-6, atol=1e-8)


def test_stribeck_derivative_and_shape():
    law = friction_law("stribeck")
    qd = np.linspace(-1, 1, 21)
    G, dG = law.columns(qd, np.array([0.1]))
    h = 1e-7
    fd = (law.columns(qd, np.array([0.1 + h]))[0] - law.columns(qd, np.array([0.1 - h]))[0]) / (2 * h)
    np.testing.assert_allclose(dG[:, :, 0], fd, rtol=1e-6, atol=1e-7)
    assert G.shape == (21, 4) and dG.shape == (21, 4, 1)


def test_friction_torque_one_state_and_batches():
    fit = _sigmoid_truth()
    qd = np.random.default_rng(0).uniform(-1, 1, (3, 7))
    batch = fit.torque(qd)
    assert batch.shape == (3, 7) and fit.torque(qd[:1]).shape == (1, 7)
    np.testing.assert_allclose(fit.torque(qd[1]), batch[1])
    np.testing.assert_allclose(fit.torque(np.zeros(7)), FO)  # only the offset at rest


def test_sigmoid_noiseless_recovers_everything():
    r, t, q, qd, qdd = _panda_run(rate=100.0)
    truth = _sigmoid_truth()
    tau = r.inverse_dynamics(q, qd, qdd, friction=False, armature=False) + truth.torque(qd)
    res = ident.least_squares(r, q, qd, qdd, tau, friction_model="sigmoid")
    f = res.friction_fit
    np.testing.assert_allclose(f.theta, truth.theta, rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(f.c, truth.c, rtol=1e-6, atol=1e-8)
    beta_true = res.base.from_standard(r.dynamic_parameters(friction=False, armature=False))
    np.testing.assert_allclose(res.beta[: res.base.count], beta_true, atol=1e-7 * np.abs(beta_true).max())
    assert res.rel_error < 1e-9
    assert res.names[-1] == "phi1_7" and len(res.names) == 43 + 21 and res.beta.size == 64


def test_sigmoid_recovers_the_friction_within_its_standard_errors(simulated_panda):
    # the real log's noise level; every friction parameter within its standard errors of the truth:
    # |z| < 3.6 for all 35 (a 1 % family-wise level, Bonferroni: 2 Phi(-3.6) 35 = 0.011), and the
    # sigmas neither inflated nor too small (RMS of the 35 normalised errors 0.5-1.6)
    r, (q, qd, qdd, tau, noisy), truth, res = simulated_panda
    f = res.friction_fit
    z = np.concatenate([((f.c - truth.c) / f.c_std).ravel(), ((f.theta - truth.theta) / f.theta_std).ravel()])
    assert np.all(np.abs(z) < 3.6), z.round(2)
    assert 0.5 < np.sqrt(np.mean(z ** 2)) < 1.6, np.sqrt(np.mean(z ** 2))
    # phi1 (the sigmoid's height) to 20 % on the joints with a sharp sigmoid (phi2 >= 8 s/rad); on
    # joints 1 and 4 (phi2 = 5.1, 5.6 s/rad) the sigmoid is nearly linear over the velocities run and
    # trades with the viscous term: its sigma says so
    sharp = truth.theta[:, 0] >= 8
    assert np.all(f.c_std[sharp, 2] / truth.c[sharp, 2] < 0.2), f.c_std[:, 2] / truth.c[:, 2]
    assert np.all(f.c_std[~sharp, 2] / truth.c[~sharp, 2] > 1.0)  # the soft ones: not determined, and said so
    # the estimated noise per joint is the simulated one
    np.testing.assert_allclose(res.sigma_joint, PANDA_NOISE, rtol=0.1)
    # the model's prediction is closer to the noiseless torques than the noise
    e = tau - res.predict(q, qd, qdd)
    assert np.all(np.sqrt(np.mean(e ** 2, axis=0)) < 0.2 * PANDA_NOISE)


def test_linear_friction_cannot_fit_the_sigmoid(simulated_panda):
    # the noise-free residual of the linear law (viscous + Coulomb + offset) is larger: what the sigmoid removes
    r, (q, qd, qdd, tau, noisy), truth, res = simulated_panda
    lin = ident.least_squares(r, q, qd, qdd, noisy)
    e_lin = np.linalg.norm(tau - lin.predict(q, qd, qdd))
    e_sig = np.linalg.norm(tau - res.predict(q, qd, qdd))
    assert e_sig < 0.5 * e_lin


def test_weighted_sigmoid(simulated_panda):
    r, (q, qd, qdd, tau, noisy), truth, res = simulated_panda
    w = ident.least_squares(r, q, qd, qdd, noisy, friction_model="sigmoid", weighted=True)
    assert w.weighted and w.friction_fit.theta.shape == (7, 2)
    # WLS weights the quiet wrist joints up: their friction is at least as well determined
    assert np.all(w.friction_fit.c_std[4:, 2] <= res.friction_fit.c_std[4:, 2] * 1.05)


def test_stribeck_noiseless_on_a_planar_arm():
    r, q, qd, qdd, c, th, tau = _planar_stribeck_run()
    res = ident.least_squares(r, q, qd, qdd, tau, friction_model="stribeck")
    np.testing.assert_allclose(res.friction_fit.theta, th, rtol=1e-5)
    np.testing.assert_allclose(res.friction_fit.c, c, rtol=1e-5, atol=1e-8)
    assert "vs2" in res.friction_fit.table() and "Fs1" in res.names


def test_physically_consistent_with_the_sigmoid(simulated_panda):
    r, (q, qd, qdd, tau, noisy), truth, res = simulated_panda
    s = slice(None, None, 2)
    pc = ident.physically_consistent(r, q[s], qd[s], qdd[s], noisy[s], friction_model="sigmoid", iterations=3)
    assert pc.is_feasible() and pc.friction_model == "sigmoid"
    assert pc.parameters.shape == (70,) and len(pc.history) >= 1
    f = pc.friction_fit
    assert np.all(f.c[:, 0] >= 0) and np.all(f.c[:, 2] >= 0)   # Fv, phi1 >= 0
    lo, hi = np.array(f.law.lower), np.array(f.law.upper)
    assert np.all((f.theta >= lo) & (f.theta <= hi))
    # the consistent model predicts the noiseless torques about as well as the unconstrained one
    e_pc = np.linalg.norm(tau - pc.predict(q, qd, qdd)) / np.linalg.norm(tau)
    e_ls = np.linalg.norm(tau - res.predict(q, qd, qdd)) / np.linalg.norm(tau)
    assert e_pc < e_ls + 0.002, (e_pc, e_ls)
    # the friction curves themselves (not each parameter: phi1 trades with Fv on the soft sigmoids)
    v = np.linspace(-1.5, 1.5, 301)[:, None] * np.ones(7)
    err = np.sqrt(np.mean((pc.friction_fit.torque(v) - truth.torque(v)) ** 2, axis=0))
    print("friction curve RMS error per joint [N m]", err.round(4))
    assert np.all(err < 0.1), err


@pytest.mark.parametrize("call", [
    lambda r, x: ident.least_squares(r, x, x, x, x, friction_model="lugre"),
    lambda r, x: ident.physically_consistent(r, x, x, x, x, friction_model="Sigmoid"),
])
def test_unknown_friction_model_is_a_typed_error(call):
    r = rd.models.planar2r()
    x = np.zeros((40, 2))
    with pytest.raises(IdentificationError, match="friction_model must be one of 'linear', 'sigmoid', 'stribeck'"):
        call(r, x)


def test_sigmoid_needs_the_rigid_body_base():
    r = rd.models.planar2r()
    x = np.random.default_rng(0).uniform(-1, 1, (60, 2))
    with pytest.raises(IdentificationError, match="friction=False"):
        ident.least_squares(r, x, x, x, x, friction_model="sigmoid", base=ident.base_parameters(r, friction=True))


def test_unexcited_friction_is_named():
    # the second joint never moves: its friction cannot be identified
    r = rd.models.planar2r()
    t = np.linspace(0, 6, 600)
    q = np.c_[np.sin(t), np.full_like(t, 0.3)]
    qd = np.c_[np.cos(t), np.zeros_like(t)]
    qdd = np.c_[-np.sin(t), np.zeros_like(t)]
    tau = r.inverse_dynamics(q, qd, qdd, friction=False, armature=False)
    with pytest.raises(IdentificationError, match="not"):
        ident.least_squares(r, q, qd, qdd, tau, friction_model="sigmoid")


def test_sigmoid_lag_and_position_columns_derivatives():
    # the lagged sigmoid at qd - tl qdd, its derivatives against central differences; position terms cos q, sin q
    law = friction_law("sigmoid_lag", position=True)
    g = np.random.default_rng(1)
    qd, qdd, q = g.uniform(-1, 1, 50), g.uniform(-5, 5, 50), g.uniform(-3, 3, 50)
    th = np.array([12.0, 0.02, 0.03])
    G, dG = law.columns(qd, th, q, qdd)
    p1, p2, p3, tl = 0.7, *th
    want = p1 / (1 + np.exp(-p2 * (qd - tl * qdd + p3))) - p1 / (1 + np.exp(-p2 * p3))
    np.testing.assert_allclose(G[:, 2] * p1, want, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(G[:, 3:], np.c_[np.cos(q), np.sin(q)])
    assert G.shape == (50, 5) and dG.shape == (50, 5, 3) and law.names(1)[3:5] == ["Pc1", "Ps1"]
    for k, h in ((0, 1e-5), (1, 1e-7), (2, 1e-7)):
        tp, tm = th.copy(), th.copy()
        tp[k] += h; tm[k] -= h
        fd = (law.columns(qd, tp, q, qdd)[0] - law.columns(qd, tm, q, qdd)[0]) / (2 * h)
        np.testing.assert_allclose(dG[:, :, k], fd, rtol=1e-6, atol=1e-8)
    with pytest.raises(IdentificationError, match="qdd"):
        friction_law("sigmoid_lag").columns(qd, th)
    with pytest.raises(IdentificationError, match="positions"):
        law.columns(qd, th, None, qdd)


def _planar_stribeck_run():
    """the planar arm's run with known Stribeck friction: (robot, q, qd, qdd, c, theta, tau)"""
    r, q, qd, qdd = _planar_run()
    c = np.array([[0.1, 0.05, 0.3, 0.2], [0.05, -0.02, 0.2, 0.1]])
    th = np.array([[0.08], [0.15]])
    tau = r.inverse_dynamics(q, qd, qdd, friction=False, armature=False) + friction_law("stribeck").torque(qd, c, th)
    return r, q, qd, qdd, c, th, tau


def _planar_run():
    r = rd.models.planar2r()
    t = np.linspace(0, 10, 3000)
    q = np.c_[np.sin(0.9 * t), 0.8 * np.cos(1.4 * t)]
    qd = np.c_[0.9 * np.cos(0.9 * t), -1.12 * np.sin(1.4 * t)]
    qdd = np.c_[-0.81 * np.sin(0.9 * t), -1.568 * np.cos(1.4 * t)]
    return r, q, qd, qdd


def test_sigmoid_lag_with_position_terms_noiseless():
    # the simulated Panda with lagged sigmoid friction and position terms: cos(q2), sin(q2) lie in the span of
    # link 2's gravity columns, so they are left out (c = 0, sigma NaN); everything else, the lags too, is
    # recovered exactly
    r = rd.models.panda()
    _, t, q, qd, qdd = _panda_run(rate=100.0)
    law = friction_law("sigmoid_lag", position=True)
    c = np.column_stack([FV, FO, GAZ_PHI[0], 0.05 * np.ones(7), -0.03 * np.ones(7)])
    c[1, 3:] = 0.0  # cos(q2), sin(q2) are in the span of link 2's gravity columns: not identifiable
    th = np.column_stack([GAZ_PHI[1], GAZ_PHI[2], np.linspace(0.01, 0.04, 7)])
    tau = r.inverse_dynamics(q, qd, qdd, friction=False, armature=False) + law.torque(qd, c, th, q, qdd)
    res = ident.least_squares(r, q, qd, qdd, tau, friction_model="sigmoid_lag", position_terms=True)
    f = res.friction_fit
    assert np.isnan(f.c_std[1, 3:]).all() and np.isfinite(np.delete(f.c_std, 1, axis=0)).all()
    np.testing.assert_allclose(f.theta, th, rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(f.c, c, rtol=1e-6, atol=1e-8)
    assert res.rel_error < 1e-9
    np.testing.assert_allclose(res.predict(q[:3], qd[:3], qdd[:3]), tau[:3], rtol=1e-8, atol=1e-9)
    with pytest.raises(IdentificationError, match="position_terms needs a nonlinear"):
        ident.least_squares(r, q, qd, qdd, tau, position_terms=True)


def test_physically_consistent_with_stribeck():
    # the Stribeck path of physically_consistent: feasible links, Fv, Fc >= 0, vs within its bounds, the
    # friction curves and the torques of a noiseless planar arm recovered
    r, q, qd, qdd, c, th, tau = _planar_stribeck_run()
    pc = ident.physically_consistent(r, q, qd, qdd, tau, friction_model="stribeck", iterations=2)
    f = pc.friction_fit
    assert pc.is_feasible() and pc.friction_model == "stribeck" and pc.parameters.shape == (20,)
    assert np.all(f.c[:, 0] >= 0) and np.all(f.c[:, 2] >= 0)
    assert np.all((f.theta >= 1e-3) & (f.theta <= 2.0))
    v = np.linspace(-1.2, 1.2, 241)[:, None] * np.ones(2)
    np.testing.assert_allclose(f.torque(v), friction_law("stribeck").torque(v, c, th), atol=2e-3)
    assert pc.rel_error < 1e-3 and np.linalg.norm(tau - pc.predict(q, qd, qdd)) / np.linalg.norm(tau) < 1e-3
