"""rd.trajectory.time_optimal (TOPP-RA in Rust): closed forms, limits densely, path inputs, bad input."""
import matplotlib

matplotlib.use("Agg")
import numpy as np
import pytest
from scipy.interpolate import CubicSpline, make_interp_spline

import robodyn as rd
import robodyn.trajectory as rt
from test_time_optimal_toppra import AMAX, VMAX, binding_tau, panda_pair, random_waypoints


def trapezoid_time(l, v, a):
    return l / v + v / a if l * a > v * v else 2 * np.sqrt(l / a)


@pytest.mark.parametrize("l,v,a", [(2.0, 1.0, 2.0), (0.3, 1.0, 2.0), (4.0, 2.5, 0.7)])
def test_single_joint_trapezoid(l, v, a):
    tr = rt.time_optimal(rt.spline_path([[0.0], [l]]), vlim=v, alim=a, gridpoints=2000, dt=0.001)
    want = trapezoid_time(l, v, a)
    assert abs(tr.duration - want) < 1e-3 * want
    # the closed-form velocity profile, to grid accuracy
    t = tr.t
    ta = min(v / a, np.sqrt(l / a))
    vp = np.minimum.reduce([a * t, np.full_like(t, a * ta), a * (tr.duration - t)])
    assert np.abs(tr.qd[:, 0] - vp).max() < 0.02 * v
    assert tr.check_limits() == []


@pytest.mark.parametrize("bc", ["not-a-knot", "natural", "clamped", ((1, [0.0, 0.0]), (1, [0.0, 0.0]))])
def test_spline_path_equals_scipy(bc):
    w = np.array([[0.0, 1.0], [0.4, 0.2], [1.0, -0.5], [0.2, 0.1], [0.5, 0.5]])
    s = np.array([0.0, 0.1, 0.5, 0.7, 1.0])
    p = rt.spline_path(w, s, bc_type=bc)
    cs = CubicSpline(s, w, bc_type=bc)
    ss = np.linspace(0, 1, 333)
    for nu in (0, 1, 2):
        np.testing.assert_allclose(p(ss, nu), cs(ss, nu), rtol=0, atol=1e-13)


def test_scipy_and_trajectory_paths_are_accepted():
    w = np.array([[0.0, 0.0], [0.5, -0.4], [1.0, 0.3]])
    cs = CubicSpline(np.linspace(0, 1, 3), w)
    a = rt.time_optimal(cs, vlim=1.0, alim=3.0)
    b = rt.time_optimal(rt.spline_path(w), vlim=1.0, alim=3.0)
    assert a.duration == pytest.approx(b.duration, rel=1e-12)
    # a PPoly of lower degree (quadratic pieces joined C1) and a PTP trajectory
    q = rt.quintic([0.0, 0.0], [1.0, -0.5], duration=1.0)
    tr = rt.time_optimal(q, vlim=1.0, alim=3.0, dt=0.001)
    np.testing.assert_allclose(tr.q[-1], [1.0, -0.5], atol=1e-9)
    assert tr.check_limits() == []


def test_panda_torque_limits_hold_densely():
    robot, _, _ = panda_pair()
    rng = np.random.default_rng(11)
    peaks = []
    for _ in range(3):
        w = random_waypoints(robot, rng)
        tau = binding_tau(robot, w)
        tr = rt.time_optimal(w, robot, vlim=VMAX, alim=AMAX, tau_limits=tau, dt=0.001)
        assert tr.check_limits(rate=1000, tol=1e-6) == []
        # torques reach their limits somewhere (they bind) and never pass them
        ratio = np.abs(tr.tau) / tau
        assert ratio.max() < 1 + 1e-6
        peaks.append(ratio.max())
        np.testing.assert_allclose(tr.q[0], w[0], atol=1e-12)
        np.testing.assert_allclose(tr.q[-1], w[-1], atol=1e-9)
        assert tr.sd[0] == 0 and tr.sd[-1] == 0
    assert max(peaks) > 0.999, peaks


def test_start_and_end_speeds():
    w = [[0.0], [1.0], [0.4]]
    tr = rt.time_optimal(w, vlim=2.0, alim=4.0, sd_start=0.4, sd_end=0.3)
    assert tr.sd[0] == pytest.approx(0.4, abs=1e-12) and tr.sd[-1] == pytest.approx(0.3, abs=1e-12)
    with pytest.raises(rd.RangeError, match="sd_start"):
        rt.time_optimal(w, vlim=2.0, alim=4.0, sd_start=5.0)


def test_phase_plot_and_controllable_set(tmp_path):
    robot, _, _ = panda_pair()
    w = random_waypoints(robot, np.random.default_rng(5))
    tr = rt.time_optimal(w, robot, vlim=VMAX, alim=AMAX, tau_limits=binding_tau(robot, w))
    sol = tr.solution
    x = sol["x"]
    assert np.all(sol["k_lo"] <= x + 1e-12) and np.all(x <= sol["k_hi"] + 1e-12)
    assert len(sol["mvc"]) == 0  # computed when asked for
    assert np.all(sol["k_hi"] <= tr.mvc * (1 + 1e-9) + 1e-12) and len(sol["mvc"]) == len(x)
    fig = tr.plot_phase(tmp_path / "phase.png")
    assert (tmp_path / "phase.png").stat().st_size > 10000 and len(fig.axes[0].lines) == 2


def test_infeasible_path_names_s_joint_and_torque():
    robot, _, _ = panda_pair()
    w = random_waypoints(robot, np.random.default_rng(3))
    with pytest.raises(rt.InfeasiblePathError) as e:
        rt.time_optimal(w, robot, tau_limits=np.full(7, 5.0))
    err = e.value
    assert isinstance(err, rd.RangeError) and isinstance(err, ValueError)
    assert 0 <= err.s <= 1 and 1 <= err.joint <= 7 and abs(err.needed) > 5.0 and err.limit == (-5.0, 5.0)
    g = robot.gravity_torques(rt.spline_path(w)(err.s))
    assert g[err.joint - 1] == pytest.approx(err.needed, rel=1e-4, abs=1e-5)
    assert f"joint q{err.joint}" in str(err) and "N m" in str(err)


def test_corner_is_refused_with_its_waypoint():
    lin = make_interp_spline([0.0, 0.3, 1.0], [[0.0, 0.0], [1.0, 0.5], [0.0, 1.0]], k=1)
    with pytest.raises(rt.CornerError, match="waypoint 2 .s = 0.3."):
        rt.time_optimal(lin, vlim=1.0)


@pytest.mark.parametrize("kw,exc,text", [
    (dict(vlim=[1.0, 2.0, 3.0]), rd.ShapeError, "vlim"),
    (dict(vlim=-1.0), rd.RangeError, "positive"),
    (dict(alim=[[1.0, -1.0], [2.0, 2.0]]), rd.RangeError, "lower < 0 < upper"),
    (dict(vlim=np.nan), rd.NonFiniteError, "vlim"),
    (dict(), rd.RangeError, "at least one"),
    (dict(tau_limits=5.0), rd.RangeError, "need the robot"),
    (dict(vlim=1.0, scheme="magic"), rd.UnknownNameError, "scheme"),
    (dict(vlim=1.0, gridpoints=1), rd.RangeError, "from 2 to"),
    (dict(vlim=1.0, gridpoints=[0.0, 0.7, 0.5, 1.0]), rd.RangeError, "increasing"),
    (dict(vlim=1.0, sd_end=-1.0), rd.RangeError, "sd_end"),
    (dict(vlim=1.0, sd_start=np.nan), rd.RangeError, "sd_start"),
    (dict(vlim=1.0, gridpoints=np.inf), rd.RangeError, "whole number"),
    (dict(vlim=1.0, gridpoints=2.5), rd.RangeError, "whole number"),
    (dict(vlim=1.0, gridpoints="many"), rd.ShapeError, "gridpoints"),
    (dict(vlim=1.0, gridpoints=[0.0, np.nan, 1.0]), rd.NonFiniteError, "gridpoints"),
    (dict(vlim=1.0, gridpoints=[0.0, 0.5, 0.9]), rd.RangeError, "from s = 0 to s = 1"),
    (dict(alim=[np.nan, 1.0]), rd.NonFiniteError, "alim"),
])
def test_bad_limits(kw, exc, text):
    with pytest.raises(exc, match=text):
        rt.time_optimal([[0.0, 0.0], [1.0, 0.5]], **kw)


def test_bad_paths():
    with pytest.raises(rd.RangeError, match="zero length"):
        rt.time_optimal([[0.2, 0.1], [0.2, 0.1]], vlim=1.0)
    with pytest.raises(rd.NonFiniteError, match="waypoint 2"):
        rt.spline_path([[0.0], [np.nan]])
    with pytest.raises(rd.ShapeError, match="waypoints"):
        rt.spline_path([[0.0]])
    with pytest.raises(rd.ShapeError, match="path"):
        rt.time_optimal("not a path", vlim=1.0)


def test_demo_tracks_the_time_optimal_motion_at_its_torque_limits(tmp_path):
    """the control demo's time-optimal run: computed torque follows the feedforward, which reaches
    the torque limit of q1 and stays within all of them"""
    from robodyn.demo import control

    robot = rd.models.puma560()
    start = robot.configs["qn"]
    lines = []
    control._time_optimal_run(rd, robot, start, start + np.array([0.6, -0.4, 0.5, 0.4, 0.5, 0.6]), 1.5, lines.append,
                              tmp_path / "t.png")
    assert (tmp_path / "t.png").stat().st_size > 20000
    peaks = [float(v) for v in lines[0].split("per joint [")[1].rstrip("]").split(",")]
    assert max(peaks) == pytest.approx(1.0, abs=1e-3) and max(peaks) < 1 + 1e-6
    assert float(lines[0].split("max |e| ")[1].split(" rad")[0]) < 1e-3
