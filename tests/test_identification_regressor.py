"""The regressors: Y(q, qd, qdd) @ pi = inverse_dynamics on every built-in model, random DH
robots (standard and modified, prismatic joints), a tree and URDF chains; Slotine–Li
Y(q, qd, qd_r, qdd_r) @ pi = M qdd_r + C qd_r + g; batches; bad input."""
from __future__ import annotations

import numpy as np
import pytest

import robodyn as rd
from conftest import all_models, random_state


def _relerr(a, b):
    return np.max(np.abs(a - b)) / max(1.0, np.max(np.abs(b)))


def _cases():
    out = all_models()
    out += [(f"builtin-{name}", rd.models.get(name)) for name in rd.models.names()]
    return out


CASES = _cases()


@pytest.mark.parametrize("name,robot", CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("friction,armature", [(False, False), (True, False), (False, True), (True, True)])
def test_regressor_times_parameters_is_inverse_dynamics(name, robot, friction, armature):
    rng = np.random.default_rng(3)
    q, qd, qdd = random_state(robot, rng, 8)
    g = np.array([0.5, -1.0, -9.81])
    Y = robot.regressor(q, qd, qdd, friction=friction, armature=armature, gravity=g)
    pi = robot.dynamic_parameters(friction=friction, armature=armature)
    assert Y.shape == (8, robot.dof, pi.size)
    tau = robot.inverse_dynamics(q, qd, qdd, gravity=g, friction=friction, armature=armature)
    assert _relerr(Y @ pi, tau) < 1e-10
    # one state answers (n, p), the same block as in the batch
    Y0 = robot.regressor(q[0], qd[0], qdd[0], friction=friction, armature=armature, gravity=g)
    assert Y0.shape == (robot.dof, pi.size)
    np.testing.assert_array_equal(Y0, Y[0])


@pytest.mark.parametrize("name,robot", CASES, ids=[c[0] for c in CASES])
def test_slotine_li_regressor(name, robot):
    rng = np.random.default_rng(4)
    q, qd, qdd_r = random_state(robot, rng, 5)
    qd_r = rng.uniform(-2, 2, qd.shape)
    Y = robot.regressor_slotine_li(q, qd, qd_r, qdd_r)
    pi = robot.dynamic_parameters(armature=True)
    want = (np.einsum("kij,kj->ki", robot.mass_matrix(q), qdd_r) + np.einsum("kij,kj->ki", robot.coriolis_matrix(q, qd), qd_r)
            + robot.gravity_torques(q))
    assert _relerr(Y @ pi, want) < 1e-10
    # qd_r = qd, qdd_r = qdd: the Newton–Euler regressor
    np.testing.assert_allclose(robot.regressor_slotine_li(q, qd, qd, qdd_r, friction=True), robot.regressor(q, qd, qdd_r), atol=1e-11)


def test_columns_names_and_a_hand_derived_value():
    r = rd.models.planar2r()
    names = r.regressor_names()
    assert names[:10] == ["XX1", "XY1", "XZ1", "YY1", "YZ1", "ZZ1", "MX1", "MY1", "MZ1", "M1"]
    assert names[20:] == ["Fv1", "Fv2", "Fc1", "Fc2", "Fo1", "Fo2", "Ia1", "Ia2"]
    # at rest, stretched out horizontally in its vertical plane: link i's frame sits at its tip, so
    # tau1 = g (mx1 + m1 a1 + mx2 + 2 m2 a1) with a1 = 1: the columns are g, g, g and 2 g
    Y = r.regressor([0.0, 0.0], [0.0, 0.0], [0.0, 0.0], friction=False, armature=False)
    got = {k: v for k, v in zip(names, Y[0]) if abs(v) > 1e-12}
    assert got == pytest.approx({"MX1": 9.81, "M1": 9.81, "MX2": 9.81, "M2": 19.62})
    # the joint-1 acceleration column of ZZ1 is qdd1
    Y = r.regressor([0.3, 0.2], [0.0, 0.0], [1.7, 0.0], friction=False, armature=False, gravity=[0, 0, 0])
    assert Y[0, names.index("ZZ1")] == pytest.approx(1.7)
    assert Y[1, names.index("ZZ1")] == 0.0


def test_coulomb_laws():
    r = rd.models.planar2r()
    qd = np.array([0.02, -0.01])
    Y = r.regressor([0, 0], qd, [0, 0], coulomb=0.01, armature=False)
    np.testing.assert_allclose(Y[[0, 1], [22, 23]], np.tanh(qd / 0.01))
    Ya = r.regressor([0, 0], qd, [0, 0], coulomb="asymmetric", armature=False)
    assert Ya.shape == (2, 28)
    assert r.regressor_names(coulomb="asymmetric", armature=False)[22:26] == ["Fc+1", "Fc+2", "Fc-1", "Fc-2"]
    np.testing.assert_array_equal(Ya[[0, 1], [22, 23]], [1.0, 0.0])
    np.testing.assert_array_equal(Ya[[0, 1], [24, 25]], [0.0, 1.0])
    with pytest.raises(ValueError, match="coulomb"):
        r.regressor([0, 0], qd, [0, 0], coulomb="bad")
    with pytest.raises(ValueError, match="coulomb"):
        r.regressor([0, 0], qd, [0, 0], coulomb=-1.0)


def test_bad_input():
    r = rd.models.puma560()
    z = np.zeros(6)
    with pytest.raises(ValueError, match=r"qd: expected shape \(6,\)"):
        r.regressor(z, np.zeros(5), z)
    with pytest.raises(ValueError, match=r"qdd: expected shape \(3, 6\) to match q"):
        r.regressor(np.zeros((3, 6)), np.zeros((3, 6)), z)
    with pytest.raises(ValueError, match=r"(?i)q\W*[23]\W* is nan"):
        r.regressor([0, 0, np.nan, 0, 0, 0], z, z)
    with pytest.raises(ValueError, match="gravity"):
        r.regressor(z, z, z, gravity=[0, 0])
    with pytest.raises(ValueError, match=r"qd_r: expected shape"):
        r.regressor_slotine_li(z, z, np.zeros(7), z)


def test_batch_is_large_and_parallel_safe():
    r = rd.models.panda()
    rng = np.random.default_rng(0)
    q, qd, qdd = random_state(r, rng, 2000)
    Y = r.regressor(q, qd, qdd)
    tau = r.inverse_dynamics(q, qd, qdd)
    assert _relerr(Y @ r.dynamic_parameters(friction=True, armature=True), tau) < 1e-10


def test_columns_selection_and_alternating_models():
    a, b = rd.models.puma560(), rd.models.planar2r()
    rng = np.random.default_rng(1)
    q, qd, qdd = random_state(a, rng, 4)
    Y = a.regressor(q, qd, qdd)
    cols = [3, 0, 65, 70]
    np.testing.assert_array_equal(a.regressor(q, qd, qdd, columns=cols), Y[..., cols])
    with pytest.raises(ValueError, match="columns"):
        a.regressor(q, qd, qdd, columns=[10_000])
    # no column selected: an empty (n, 0) / (N, n, 0) answer, for one state and a batch
    assert a.regressor(q[0], qd[0], qdd[0], columns=[]).shape == (6, 0)
    assert a.regressor(q, qd, qdd, columns=[]).shape == (4, 6, 0)
    # the one-state fast path keeps per-thread buffers: switching between robots of other sizes is safe
    for _ in range(3):
        for r in (a, b):
            x = np.full(r.dof, 0.3)
            np.testing.assert_allclose(r.regressor(x, x, x) @ r.dynamic_parameters(True, True), r.inverse_dynamics(x, x, x), atol=1e-10)


@pytest.mark.parametrize("name", ["puma560", "panda", "ur5", "puma560_modified"])
def test_batched_lanes_equal_single_states_and_out(name):
    # 133 states: two full chunks of 64 and 5 rows, so lane groups and the one-state instance of
    # the chain kernel both run; each state of the batch is the single call to the last bit
    r = rd.models.get(name)
    rng = np.random.default_rng(11)
    q, qd, qdd = random_state(r, rng, 133)
    qd_r = rng.uniform(-1, 1, qd.shape)
    Y = r.regressor(q, qd, qdd)
    np.testing.assert_array_equal(Y, np.stack([r.regressor(a, b, c) for a, b, c in zip(q, qd, qdd)]))
    S = r.regressor_slotine_li(q, qd, qd_r, qdd, friction=True)
    np.testing.assert_array_equal(S[-1], r.regressor_slotine_li(q[-1], qd[-1], qd_r[-1], qdd[-1], friction=True))
    pi = r.dynamic_parameters(friction=True, armature=True)
    assert _relerr(Y @ pi, r.inverse_dynamics(q, qd, qdd)) < 1e-10
    # out=: written in place and returned, whatever it held before
    out = np.full_like(Y, np.nan)
    assert r.regressor(q, qd, qdd, out=out) is out
    np.testing.assert_array_equal(out, Y)
    out1 = np.full(Y.shape[1:], np.nan)
    assert r.regressor(q[3], qd[3], qdd[3], out=out1) is out1
    np.testing.assert_array_equal(out1, Y[3])
    cols = [5, 0, Y.shape[2] - 1]
    outc = np.empty((133, r.dof, 3))
    np.testing.assert_array_equal(r.regressor(q, qd, qdd, columns=cols, out=outc), Y[:, :, cols])
    outs = np.empty_like(S)
    np.testing.assert_array_equal(r.regressor_slotine_li(q, qd, qd_r, qdd, friction=True, out=outs), S)
    # a wrong out is a typed error naming it, never a silent copy
    bad = {"shape": np.empty((133, r.dof, Y.shape[2] + 1)), "dtype": np.empty(Y.shape, dtype=np.float32),
           "order": np.empty((133, r.dof, 2 * Y.shape[2]))[:, :, ::2], "read-only": np.empty(Y.shape)}
    bad["read-only"].flags.writeable = False
    for why, o in bad.items():
        with pytest.raises(rd.ShapeError, match="out") as e:
            r.regressor(q, qd, qdd, out=o)
        assert e.value.what == "out", why
