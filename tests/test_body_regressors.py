"""Body, frame-body and static regressors against Pinocchio (bodyRegressor, frameBodyRegressor,
computeStaticRegressor), and their identities."""
import numpy as np
import pinocchio as pin
import pytest

import robodyn as rd
from robodyn import body_regressors as br

RNG = np.random.default_rng(12)


@pytest.fixture(scope="module")
def panda_pin():
    r = rd.models.panda()
    model = pin.buildModelFromXML(r.to_urdf())
    return r, model, model.createData()


def _state(r):
    return r.random_q(), RNG.normal(size=r.n), RNG.normal(size=r.n)


def test_body_regressor_matches_pinocchio():
    for _ in range(10):
        v, a = RNG.normal(size=6), RNG.normal(size=6)
        B = pin.bodyRegressor(pin.Motion(v), pin.Motion(a))
        np.testing.assert_allclose(br.body_regressor(v, a), B[:, br.PINOCCHIO_ORDER], atol=1e-14)
        # Y pi is the wrench I a + v x* I v of Pinocchio's inertia
        I = pin.Inertia.Random()
        pi = I.toDynamicParameters()[br.PINOCCHIO_ORDER]
        f = I * pin.Motion(a) + pin.Motion(v).cross(I * pin.Motion(v))
        np.testing.assert_allclose(br.body_regressor(v, a) @ pi, f.vector, atol=1e-13)


def test_frame_body_regressor_matches_pinocchio(panda_pin):
    r, model, data = panda_pin
    for _ in range(3):
        q, qd, qdd = _state(r)
        pin.rnea(model, data, q, qd, qdd)
        for k in range(r.n):
            F = pin.frameBodyRegressor(model, data, model.getFrameId(f"link{k + 1}"))
            np.testing.assert_allclose(br.frame_body_regressor(r, q, qd, qdd, k), F[:, br.PINOCCHIO_ORDER], atol=1e-12)
        # identity: the last joint's torque is the z moment of the last body's wrench
        P = r.dynamic_parameters().reshape(-1, 10)
        n_last = br.frame_body_regressor(r, q, qd, qdd, r.n - 1) @ P[-1]
        assert n_last[5] == pytest.approx(r.inverse_dynamics(q, qd, qdd)[-1], abs=1e-12)


def test_static_regressor_matches_pinocchio(panda_pin):
    r, model, data = panda_pin
    P = r.dynamic_parameters().reshape(-1, 10)
    pi_s = P[:, [9, 6, 7, 8]].ravel()
    for _ in range(5):
        q = r.random_q()
        Y = br.static_regressor(r, q)
        np.testing.assert_allclose(Y, pin.computeStaticRegressor(model, data, q), atol=1e-15)
        np.testing.assert_allclose(Y @ pi_s, r.com(q), atol=1e-14)


def test_centroidal_names_are_the_centroidal_modules():
    # their home is robodyn.centroidal (tests/test_centroidal.py checks them against Pinocchio)
    from robodyn import centroidal

    assert br.centroidal_momentum_matrix is centroidal.centroidal_momentum_matrix
    assert br.centroidal_momentum_rate is centroidal.centroidal_momentum_rate


def test_batches_answer_in_kind(panda_pin):
    r = panda_pin[0]
    Q, QD, QDD = (np.array(x) for x in zip(*[_state(r) for _ in range(3)]))
    for N in (1, 3):
        cases = [(br.static_regressor, (Q,), (3, 4 * r.n)), (br.centroidal_momentum_matrix, (Q,), (6, r.n)),
                 (lambda *a: br.frame_body_regressor(r, *a, 3), (Q, QD, QDD), (6, 10))]
        for fn, args, shape in cases:
            sub = [a[:N] for a in args]
            out = fn(r, *sub) if fn is not cases[2][0] else fn(*sub)
            assert out.shape == (N, *shape)
            for k in range(N):
                one = fn(r, *(a[k] for a in sub)) if fn is not cases[2][0] else fn(*(a[k] for a in sub))
                np.testing.assert_array_equal(out[k], one)
        h, hd = br.centroidal_momentum_rate(r, Q[:N], QD[:N], QDD[:N])
        assert h.shape == hd.shape == (N, 6)
        np.testing.assert_array_equal(br.body_regressor(QD[:N, :6], QDD[:N, :6])[0],
                                      br.body_regressor(QD[0, :6], QDD[0, :6]))


def test_bad_input(panda_pin):
    r = panda_pin[0]
    with pytest.raises(rd.ShapeError, match="v: expected 6"):
        br.body_regressor(np.zeros(5), np.zeros(6))
    with pytest.raises(rd.ShapeError, match=r"q: expected \(7,\)"):
        br.static_regressor(r, np.zeros(6))
    with pytest.raises(rd.ShapeError, match="link: expected a joint index 0..6"):
        br.frame_body_regressor(r, r.qz, r.qz, r.qz, 7)
    with pytest.raises(rd.NonFiniteError, match="finite"):
        br.centroidal_momentum_matrix(r, np.full(7, np.nan))
