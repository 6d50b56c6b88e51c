"""The single-call fast paths reuse an output array once its caller has dropped it
(``convert::reused_raw``): nothing a caller can still reach is ever written over."""
import gc
import weakref

import numpy as np
import pytest

import robodyn as rd


@pytest.fixture(scope="module")
def arm():
    r = rd.models.get("puma560")
    rng = np.random.default_rng(7)
    Q = r.random_q(12, rng=rng) * 0.9
    QD, QDD = rng.uniform(-1, 1, (12, r.dof)), rng.uniform(-1, 1, (12, r.dof))
    return r, Q, QD, QDD


CALLS = {
    "fk": lambda r, q, qd, qdd: r.fk(q),
    "jacobian": lambda r, q, qd, qdd: r.jacobian(q),
    "inverse_dynamics": lambda r, q, qd, qdd: r.inverse_dynamics(q, qd, qdd),
    "mass_matrix": lambda r, q, qd, qdd: r.mass_matrix(q),
    "forward_dynamics": lambda r, q, qd, qdd: r.forward_dynamics(q, qd, qdd),
    "gravity_torques": lambda r, q, qd, qdd: r.gravity_torques(q),
    "regressor": lambda r, q, qd, qdd: r.regressor(q, qd, qdd),
    "inverse_dynamics_derivatives": lambda r, q, qd, qdd: r.inverse_dynamics_derivatives(q, qd, qdd)[0],
}


@pytest.mark.parametrize("name", sorted(CALLS))
def test_kept_answers_are_never_overwritten(arm, name):
    """more answers kept than the cache has slots: every one still holds its own state's values"""
    r, Q, QD, QDD = arm
    f = CALLS[name]
    kept = [f(r, q, qd, qdd) for q, qd, qdd in zip(Q, QD, QDD)]
    assert len({id(a) for a in kept}) == len(kept)
    for _ in range(3):  # calls whose answers are dropped at once, between the checks
        f(r, Q[0], QD[0], QDD[0])
    for k, a in enumerate(kept):
        np.testing.assert_array_equal(a, f(r, Q[k], QD[k], QDD[k]))


@pytest.mark.parametrize("name", sorted(CALLS))
def test_the_loop_pattern_gives_every_state_its_answer(arm, name):
    """`x = f(q)` in a loop (the previous answer alive during the call) and the answers of
    dropped calls: each value is that of a fresh call"""
    r, Q, QD, QDD = arm
    f = CALLS[name]
    want = [np.array(f(r, q, qd, qdd), copy=True) for q, qd, qdd in zip(Q, QD, QDD)]
    x = None
    for k in range(len(Q)):
        prev = x
        x = f(r, Q[k], QD[k], QDD[k])
        assert x is not prev
        np.testing.assert_array_equal(x, want[k])
        if prev is not None:
            np.testing.assert_array_equal(prev, want[k - 1])


def test_views_weak_references_and_edits_keep_an_answer_out_of_reuse(arm):
    r, Q, QD, QDD = arm
    T0 = r.fk(Q[0]).copy()
    row = r.fk(Q[0])[0]  # a view: the array is its base
    wr = weakref.ref(r.fk(Q[1]))  # only a weak reference left
    ro = r.fk(Q[2])
    ro.flags.writeable = False
    flat = r.fk(Q[3])
    flat.shape = (16,)  # reshaped in place
    del ro, flat
    gc.collect()
    outs = [r.fk(q) for q in Q[4:]]  # fresh answers, some in reused arrays
    np.testing.assert_array_equal(row, T0[0])
    if wr() is not None:  # still alive: never reused, still the answer it was
        np.testing.assert_array_equal(wr(), r.fk(Q[1]))
    for o in outs:  # the dropped read-only and reshaped arrays were not handed back
        assert o.shape == (4, 4) and o.flags.writeable and o.flags.c_contiguous
    for o, q in zip(outs, Q[4:]):
        np.testing.assert_array_equal(o, r.fk(q))


def test_an_answer_passed_back_as_an_argument_is_read_not_overwritten(arm):
    """f(g(x)): the inner answer is referenced by the caller during the outer call"""
    r, Q, QD, QDD = arm
    tau = r.inverse_dynamics(Q[0], QD[0], QDD[0])
    qdd = r.forward_dynamics(Q[0], QD[0], r.inverse_dynamics(Q[0], QD[0], QDD[0]))
    np.testing.assert_allclose(qdd, QDD[0], atol=1e-9)
    np.testing.assert_array_equal(tau, r.inverse_dynamics(Q[0], QD[0], QDD[0]))
