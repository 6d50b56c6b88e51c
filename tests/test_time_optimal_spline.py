"""spline_path: the C2 spline through waypoints, built in Rust, equals scipy's CubicSpline with the
same arguments (every bc_type it accepts, 2 to 40 waypoints, uneven s) to rounding; scipy's own
CubicSpline/PPoly stay accepted as paths; bad end conditions are typed errors."""
import numpy as np
import pytest
from scipy.interpolate import CubicSpline

import robodyn as rd
import robodyn.trajectory as rt

BCS = ["not-a-knot", "clamped", "natural", "periodic", ("clamped", "natural"), ("natural", "not-a-knot"),
       ((1, [0.5, -1.0, 2.0]), (2, [1.0, 0.0, -3.0])), ((2, [0.3, 0.2, 0.1]), "not-a-knot"),
       ("not-a-knot", (1, [1.0, 2.0, 3.0]))]


@pytest.mark.parametrize("m", [2, 3, 4, 5, 7, 40])
@pytest.mark.parametrize("bc", BCS, ids=[str(b) for b in BCS])
def test_equals_scipy_cubic_spline(m, bc):
    rng = np.random.default_rng(m)
    s = np.cumsum(rng.uniform(0.2, 2.0, m))
    w = rng.normal(size=(m, 3))
    if bc == "periodic":
        w[-1] = w[0]
    p = rt.spline_path(w, s, bc)
    want = CubicSpline(s, w, bc_type=bc)
    # without the last point: scipy's periodic spline reads it on the first piece (q''' jumps there)
    ss = np.linspace(s[0], s[-1], 997)[:-1]
    for nu in (0, 1, 2, 3):
        scale = max(1.0, np.abs(want(ss, nu)).max())
        assert np.abs(p(ss, nu) - want(ss, nu)).max() < 1e-13 * scale, nu
    # the pieces themselves: the same breakpoints, q(s_k) = the waypoints
    assert np.array_equal(p.breaks, s)
    assert np.allclose(p(s), w, rtol=0, atol=1e-14)


def test_one_joint_and_default_parameters():
    w = [0.0, 1.0, 0.5, 2.0]
    p = rt.spline_path(w)
    assert p.n == 1
    want = CubicSpline(np.linspace(0, 1, 4), np.array(w)[:, None])
    ss = np.linspace(0, 1, 101)
    assert np.abs(p(ss) - want(ss)).max() < 1e-14
    # a scalar end value applies to every joint
    two = rt.spline_path([[0, 0], [1, 2], [0, 1]], bc_type=((1, 0.5), (2, 0.0)))
    ref = CubicSpline(np.linspace(0, 1, 3), [[0, 0], [1, 2], [0, 1]], bc_type=((1, [0.5, 0.5]), (2, [0.0, 0.0])))
    assert np.abs(two(ss, 1) - ref(ss, 1)).max() < 1e-13


def test_not_a_knot_reproduces_a_cubic():
    """not-a-knot through points of a cubic is that cubic (an identity, no scipy involved)"""
    s = np.array([0.0, 0.3, 1.1, 1.5, 2.4])
    q = lambda x: 1.0 - 2.0 * x + 0.5 * x ** 2 + 0.75 * x ** 3  # noqa: E731
    p = rt.spline_path(q(s), s)
    x = np.linspace(0, 2.4, 51)
    assert np.abs(p(x)[:, 0] - q(x)).max() < 1e-13
    assert np.abs(p(x, 2)[:, 0] - (1.0 + 4.5 * x)).max() < 1e-12


def test_scipy_splines_stay_accepted_and_time_the_same():
    w = np.array([[0.0, 0.2], [0.5, -0.3], [1.0, 0.4], [0.6, 0.9]])
    ours = rt.time_optimal(rt.spline_path(w), vlim=1.0, alim=2.0, gridpoints=300)
    for path in (CubicSpline(np.linspace(0, 1, 4), w), CubicSpline(np.linspace(0, 1, 4), w).derivative().antiderivative()):
        tr = rt.time_optimal(path, vlim=1.0, alim=2.0, gridpoints=300)
        assert tr.duration == pytest.approx(ours.duration, rel=1e-12)


@pytest.mark.parametrize("bc, error, text", [
    ("cubic", rd.RangeError, "'cubic' is not one of 'not-a-knot', 'clamped', 'natural'"),
    (("periodic", "natural"), rd.RangeError, "'periodic' goes alone"),
    (((3, [0, 0]), "natural"), rd.RangeError, "order of a bc_type end must be 1 or 2, got 3"),
    (((1, [0, 0, 0]), "natural"), rd.ShapeError, "one per joint (2,)"),
    ((1, 2, 3), rd.ShapeError, "bc_type must be a name or a pair (start, end)"),
    ("periodic", rd.RangeError, "first and last waypoints must be equal"),
])
def test_bad_end_conditions(bc, error, text):
    with pytest.raises(error) as e:
        rt.spline_path([[0.0, 0.0], [1.0, 0.5], [0.5, 1.0]], bc_type=bc)
    assert text in str(e.value)


def test_bad_waypoints_and_parameters():
    with pytest.raises(rd.NonFiniteError, match="waypoint 2, q1 is nan"):
        rt.spline_path([[0.0], [np.nan]])
    with pytest.raises(rd.RangeError, match="finite and increasing"):
        rt.spline_path([[0.0], [1.0], [2.0]], s=[0.0, 0.5, 0.5])
    with pytest.raises(rd.ShapeError, match="m >= 2"):
        rt.spline_path([[0.0, 1.0]])
