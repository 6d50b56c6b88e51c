"""time_optimal's tool-speed limit, user second-order constraints (PathConstraint), exact viscous
and Coulomb friction, blended corners and the shared LimitViolation: closed forms, toppra on the
same constraint, finite differences and finer grids."""
import numpy as np
import pytest
from scipy.interpolate import make_interp_spline
from scipy.optimize import brentq

import robodyn as rd
import robodyn.trajectory as rt
from test_time_optimal import trapezoid_time
from test_time_optimal_toppra import AMAX, VMAX, binding_tau, panda_pair, random_waypoints


def raw(path, grid, scheme="interpolation", friction=False, **kw):
    """robodyn's LPs alone (no dense check): the duration on the grid"""
    sol = rd._core._time_optimal(path.breaks, path.coef, path.n, grid, kw.pop("vlim", None), kw.pop("alim", None),
                                 kw.pop("tau", None), kw.pop("robot", None), scheme, 0.0, 0.0, friction, 0, **kw)
    return float(sol["t"][-1])


# ---- tool linear speed -------------------------------------------------------------------------

def test_tool_speed_is_the_trapezoid_of_the_radius():
    """planar 2R with q2 fixed: the tool moves on a circle of radius a1 + a2, so a tool-speed limit
    v is the joint-speed limit v / (a1 + a2) and the answer is the trapezoid"""
    robot = rd.models.planar2r()
    radius = float(np.linalg.norm(robot.fk([0.0, 0.0])[:3, 3] - robot.fk_all([0.0, 0.0])[0][:3, 3]))
    theta, v, a = 1.2, 0.5, 3.0
    tr = rt.time_optimal([[0.0, 0.0], [theta, 0.0]], robot, alim=a, tool_speed=v, gridpoints=2000, dt=0.001)
    assert tr.duration == pytest.approx(trapezoid_time(theta, v / radius, a), rel=1e-3)
    speed = tr.tool_speed()
    assert speed.max() == pytest.approx(v, rel=1e-6) and speed.max() <= v * (1 + 1e-6)
    assert tr.check_limits() == []


def test_tool_speed_of_an_offset_point_equals_finite_differences():
    robot, _, _ = panda_pair()
    w = random_waypoints(robot, np.random.default_rng(7))
    point = np.array([0.0, 0.05, 0.1])
    tr = rt.time_optimal(w, robot, vlim=VMAX, alim=AMAX, tool_speed=0.5, tool=point, dt=0.0005)
    # the point's position from forward kinematics, differentiated numerically
    p = robot.fk(tr.q)[:, :3, :3] @ point + robot.fk(tr.q)[:, :3, 3]
    fd = np.linalg.norm(np.gradient(p, tr.t, axis=0), axis=1)
    np.testing.assert_allclose(tr.tool_speed()[5:-5], fd[5:-5], rtol=0, atol=2e-3)
    assert tr.tool_speed().max() == pytest.approx(0.5, rel=1e-4) and tr.tool_speed().max() <= 0.5 * (1 + 1e-6)
    assert tr.check_limits() == []
    # the origin of the tool is slower than the offset point somewhere, so the limit differs
    assert rt.time_optimal(w, robot, vlim=VMAX, alim=AMAX, tool_speed=0.5).duration != pytest.approx(tr.duration, rel=1e-6)


def test_tool_speed_against_toppra_as_a_first_order_limit():
    """toppra has no tool-speed constraint of its own; the same bound as its JointVelocityConstraint
    on a 1-joint path (tool speed = radius x joint speed) gives the same duration"""
    import toppra
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    robot = rd.models.planar2r()
    radius = float(np.linalg.norm(robot.fk([0.3, 0.0])[:3, 3] - robot.fk_all([0.3, 0.0])[0][:3, 3]))
    w = np.array([[0.0, 0.0], [0.6, 0.0], [1.4, 0.0], [0.9, 0.0]])
    p = rt.spline_path(w)
    grid = np.linspace(0, 1, 301)
    got = raw(p, grid, alim=np.array([[-4.0, -4.0], [4.0, 4.0]]), robot=robot, tool_speed=0.7)
    path = toppra.SplineInterpolator(np.linspace(0, 1, 4), w)
    v = 0.7 / radius
    cons = [constraint.JointVelocityConstraint(np.array([[-v, v], [-1e3, 1e3]])),
            constraint.JointAccelerationConstraint(np.array([[-4.0, 4.0], [-4.0, 4.0]]))]
    sd = algo.TOPPRA(cons, path, gridpoints=grid, solver_wrapper="seidel").compute_parameterization(0, 0)[1]
    want = float(np.sum(2 * np.diff(grid) / (sd[:-1] + sd[1:])))
    assert got == pytest.approx(want, rel=1e-6)


# ---- user constraints --------------------------------------------------------------------------

def toppra_second_order(w, grid, weights, lo, hi, vlim):
    """toppra's generic SecondOrderConstraint: F inv_dyn(q, qd, qdd) <= g with inv_dyn = w . qdd"""
    import toppra
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    path = toppra.SplineInterpolator(np.linspace(0, 1, len(w)), w)
    user = constraint.SecondOrderConstraint(lambda q, qd, qdd: np.array([weights @ qdd]),
                                            lambda q: np.array([[1.0], [-1.0]]), lambda q: np.array([hi, -lo]),
                                            dof=len(weights))
    cons = [constraint.JointVelocityConstraint(np.column_stack([-vlim, vlim])), user]
    sd = algo.TOPPRA(cons, path, gridpoints=grid, solver_wrapper="seidel").compute_parameterization(0, 0)[1]
    return float(np.sum(2 * np.diff(grid) / (sd[:-1] + sd[1:])))


def test_user_constraint_equals_toppras_second_order_constraint():
    rng = np.random.default_rng(4)
    w = rng.uniform(-1, 1, (5, 3))
    weights, lo, hi = np.array([1.0, -2.0, 0.5]), -3.0, 2.0
    p = rt.spline_path(w)
    grid = np.linspace(0, 1, 401)
    c = rt.PathConstraint(lambda s: p(s, 1) @ weights, lambda s: p(s, 2) @ weights, 0.0, lo, hi)
    vlim = np.full(3, 1.5)
    rows = c.at(grid)
    got = raw(p, grid, vlim=np.stack([-vlim, vlim]), constraints=rows)
    want = toppra_second_order(w, grid, weights, lo, hi, vlim)
    assert got == pytest.approx(want, rel=1e-5)  # toppra's solver tolerances
    # the public call (with its dense check) keeps the constraint at 1 kHz
    tr = rt.time_optimal(p, vlim=vlim, constraints=[c], gridpoints=grid, dt=0.001)
    assert tr.duration == pytest.approx(want, rel=2e-3) and tr.check_limits() == []
    v = (p(tr.timing(tr.t)[0], 1) @ weights) * tr.timing(tr.t)[2] + (p(tr.timing(tr.t)[0], 2) @ weights) * tr.timing(tr.t)[1] ** 2
    assert v.max() <= hi * (1 + 1e-5) and v.min() >= lo * (1 + 1e-5) and v.max() > 0.99 * hi


def test_user_constraint_closed_forms_and_array_input():
    # a bound on s_dot^2 alone (a = 0, b = 1, c = 0): the speed limit sqrt(x_max), with alim the trapezoid
    p = rt.spline_path([[0.0], [2.0]])
    tr = rt.time_optimal(p, alim=2.0, constraints=rt.PathConstraint(0.0, 1.0, 0.0, hi=0.25), gridpoints=2000)
    assert tr.duration == pytest.approx(trapezoid_time(2.0, 2.0 * 0.5, 2.0), rel=1e-3)
    # the same rows given per gridpoint as arrays give the same answer as the callables
    grid = np.linspace(0, 1, 301)
    w = [[0.0, 0.0], [1.0, 0.5], [0.2, 1.0]]
    q = rt.spline_path(w)
    by_fn = rt.PathConstraint(lambda s: q(s, 1)[0], lambda s: q(s, 2)[0], 0.0, -1.0, 1.0)
    by_array = rt.PathConstraint(q(grid, 1)[:, :1], q(grid, 2)[:, :1], np.zeros((301, 1)), -1.0, 1.0)
    d1 = rt.time_optimal(q, vlim=2.0, constraints=[by_fn], gridpoints=grid).duration
    d2 = rt.time_optimal(q, vlim=2.0, constraints=[by_array], gridpoints=grid).duration
    d3 = rt.time_optimal(q, vlim=2.0, alim=[[-1.0, -1e6], [1.0, 1e6]], gridpoints=grid).duration
    assert d1 == d2 and d1 == pytest.approx(d3, rel=1e-9)


@pytest.mark.parametrize("c,exc,text", [
    (rt.PathConstraint(1.0, np.nan, 0.0, -1.0, 1.0), rd.NonFiniteError, "PathConstraint b"),
    (rt.PathConstraint(1.0, 0.0, 0.0, 1.0, -1.0), rd.RangeError, "lo <= hi"),
    (rt.PathConstraint(np.ones((7, 2)), 0.0, 0.0, -1.0, 1.0), rd.ShapeError, "one row per gridpoint"),
    ("not a constraint", rd.ShapeError, "PathConstraint objects"),
])
def test_bad_constraints(c, exc, text):
    with pytest.raises(exc, match=text):
        rt.time_optimal([[0.0], [1.0]], vlim=1.0, constraints=[c])


@pytest.mark.parametrize("kw,exc,text", [
    (dict(tool_speed=-1.0), rd.RangeError, "tool_speed"),
    (dict(tool_speed=np.nan), rd.NonFiniteError, "tool_speed"),
    (dict(tool_speed=1.0, tool=[0.1, 0.2]), rd.ShapeError, "tool"),
    (dict(tool_speed=1.0, tool=[0.1, np.inf, 0.0]), rd.NonFiniteError, "tool"),
])
def test_bad_tool_speed(kw, exc, text):
    with pytest.raises(exc, match=text):
        rt.time_optimal([[0.0, 0.0], [1.0, 0.5]], rd.models.planar2r(), **kw)
    with pytest.raises(rd.RangeError, match="needs the robot"):
        rt.time_optimal([[0.0, 0.0], [1.0, 0.5]], tool_speed=1.0)


# ---- friction ----------------------------------------------------------------------------------

def friction_joint(inertia=0.4, viscous=2.0, coulomb=1.5):
    """one revolute joint about the vertical axis (no gravity torque), link inertia about z"""
    link = rd.DHLink(a=0.0, mass=1.0, inertia=[0, 0, inertia, 0, 0, 0], viscous=viscous, coulomb=coulomb)
    return rd.Robot.from_dh([link])


def bang_bang_time(length, inertia, viscous, coulomb, tmax):
    """rest to rest under |tau| <= T with tau = I qdd + Fv qd + Fc: accelerate with T - Fc against
    friction, brake with T + Fc helped by it (phase-plane closed forms of the two exponentials)"""
    ta, td, k = tmax - coulomb, tmax + coulomb, inertia / viscous
    dist_a = lambda v: k * (-v - ta / viscous * np.log1p(-viscous * v / ta))  # noqa: E731
    dist_d = lambda v: k * (v - td / viscous * np.log1p(viscous * v / td))  # noqa: E731
    v = brentq(lambda v: dist_a(v) + dist_d(v) - length, 1e-12, ta / viscous * (1 - 1e-15))
    return -k * np.log1p(-viscous * v / ta) + k * np.log1p(viscous * v / td)


def test_viscous_and_coulomb_friction_are_exact():
    robot = friction_joint()
    length, tmax = 2.0, 6.0
    want = bang_bang_time(length, 0.4, 2.0, 1.5, tmax)
    tr = rt.time_optimal([[0.0], [length]], robot, tau_limits=tmax, gridpoints=4000, dt=0.001)
    assert tr.duration == pytest.approx(want, rel=1e-3)
    # the grid error is O(1/N) and of opposite signs: interpolation above, collocation below
    grid, lim = tr.s, np.array([[-tmax], [tmax]])
    low = raw(tr.path, grid, "collocation", True, tau=lim, robot=robot)
    high = raw(tr.path, grid, "interpolation", True, tau=lim, robot=robot)
    assert low < want < high and high == tr.duration
    assert high - want == pytest.approx(want - low, rel=0.05)
    # the torques with friction stay within the limits at 1 kHz and reach them on both sides
    assert tr.check_limits() == []
    assert tr.tau.max() == pytest.approx(tmax, rel=1e-4) and tr.tau.min() == pytest.approx(-tmax, rel=1e-4)
    # not conservative: leaving out the viscous help when braking (the old treatment) is slower by far more
    slow = _braking_without_viscous(length, tmax)
    assert slow - want > 5 * abs(tr.duration - want)


def _braking_without_viscous(length, tmax, inertia=0.4, viscous=2.0, coulomb=1.5):
    """the conservative answer: accelerate exactly, brake with T + Fc only (viscous help dropped)"""
    ta, td, k = tmax - coulomb, tmax + coulomb, inertia / viscous
    dist_a = lambda v: k * (-v - ta / viscous * np.log1p(-viscous * v / ta))  # noqa: E731
    dist_d = lambda v: inertia * v * v / (2 * td)  # noqa: E731
    v = brentq(lambda v: dist_a(v) + dist_d(v) - length, 1e-12, ta / viscous * (1 - 1e-15))
    return -k * np.log1p(-viscous * v / ta) + inertia * v / td


def test_friction_on_the_puma_holds_and_matches_a_finer_grid():
    robot = rd.models.puma560()
    q0 = robot.configs["qn"]
    w = np.array([q0, q0 + [0.8, -0.5, 0.6, 0.5, 0.4, 0.7], q0 + [0.2, -0.9, 1.1, -0.3, 0.2, 0.1]])
    g = np.abs(robot.gravity_torques(rt.spline_path(w)(np.linspace(0, 1, 101)))).max(axis=0)
    fr = np.abs(robot.friction_torques(np.full(6, 1e-200)))
    tau = 1.3 * g + 1.5 * fr + 2.0
    tr = rt.time_optimal(w, robot, vlim=3.0, tau_limits=tau, gridpoints=300, dt=0.001)
    assert tr.check_limits() == []
    ratio = np.abs(tr.tau) / tau
    assert ratio.max() > 0.999 and ratio.max() < 1 + 1e-6
    # a finer grid converges from above (interpolation) and below (collocation) to the same time
    fine = rt.time_optimal(w, robot, vlim=3.0, tau_limits=tau, gridpoints=1200)
    lim = dict(vlim=np.full((2, 6), 3.0) * [[-1], [1]], tau=np.stack([-tau, tau]), robot=robot)
    below = raw(fine.path, fine.s, "collocation", True, **lim)
    assert below < fine.duration < tr.duration
    assert fine.duration - below < 0.5 * (tr.duration - below)
    assert (fine.duration - below) / fine.duration < 0.01
    # friction costs time on this path: without it the motion is faster
    assert rt.time_optimal(w, robot, vlim=3.0, tau_limits=tau, gridpoints=300, friction=False).duration < tr.duration


# ---- corners -----------------------------------------------------------------------------------

def test_blended_path_stays_within_the_tolerance_of_each_corner():
    w = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.5], [0.0, 1.0, 1.0], [0.2, 0.1, 0.0]])
    delta = 0.05
    p = rt.blended_path(w, delta)
    rt.as_path(p)  # C1: no CornerError
    s = np.linspace(*p.domain, 20001)
    q = p(s)
    for corner in w[1:-1]:
        assert np.linalg.norm(q - corner, axis=1).min() == pytest.approx(delta, abs=1e-6)
    np.testing.assert_allclose(q[0], w[0], atol=1e-12)
    np.testing.assert_allclose(q[-1], w[-1], atol=1e-12)
    # the straight parts lie on the lines between the waypoints: q' is a unit vector there
    assert np.abs(np.linalg.norm(p(s, 1), axis=1)).max() == pytest.approx(1.0, abs=1e-12)
    # a tolerance larger than the segments allow: the blend is cut to half of the shorter one
    big = rt.blended_path([[0.0, 0.0], [0.1, 0.0], [0.1, 1.0]], 1.0)
    assert np.linalg.norm(big(np.linspace(*big.domain, 5001)) - [0.1, 0.0], axis=1).min() < 1.0


def test_time_optimal_blends_on_request():
    w = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]
    lin = make_interp_spline([0.0, 0.5, 1.0], w, k=1)
    with pytest.raises(rt.CornerError, match="waypoint 2"):
        rt.time_optimal(lin, vlim=1.0, alim=2.0)
    a = rt.time_optimal(lin, vlim=1.0, alim=2.0, blend=0.1, dt=0.001)
    b = rt.time_optimal(w, vlim=1.0, alim=2.0, blend=0.1)
    assert a.duration == pytest.approx(b.duration, rel=1e-12) and a.check_limits() == []
    assert np.linalg.norm(a.q - [1.0, 0.0], axis=1).min() == pytest.approx(0.1, abs=2e-3)
    # a tighter blend turns faster at the corner: a slower motion
    assert rt.time_optimal(w, vlim=1.0, alim=2.0, blend=0.01).duration > b.duration
    # a curved path with a corner cannot be blended; a bad tolerance is refused
    curved = rt.SplinePath([0.0, 0.5, 1.0], [[[0.0, 2.0, 1.0, 0.0]], [[1.25, -2.0, 0.0, 0.0]]])
    with pytest.raises(rt.CornerError, match="piecewise-linear"):
        rt.time_optimal(curved, vlim=1.0, blend=0.1)
    for bad in (0.0, -1.0, np.nan):
        with pytest.raises(rd.RangeError, match="max_deviation"):
            rt.time_optimal(w, vlim=1.0, blend=bad)


def toppra_on(path, grid, vlim, alim):
    """toppra on robodyn's own piecewise-cubic path (its AbstractGeometricPath interface)"""
    import toppra
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    class Wrapped(toppra.interpolator.AbstractGeometricPath):
        def __call__(self, s, order=0):
            return path(s, order)

        @property
        def dof(self):
            return path.n

        @property
        def path_interval(self):
            return np.array(path.domain)

    cons = [constraint.JointVelocityConstraint(np.column_stack([-vlim, vlim])),
            constraint.JointAccelerationConstraint(np.column_stack([-alim, alim]))]
    sd = algo.TOPPRA(cons, Wrapped(), gridpoints=grid, solver_wrapper="seidel").compute_parameterization(0, 0)[1]
    return float(np.sum(2 * np.diff(grid) / (sd[:-1] + sd[1:])))


def test_kunz_stilman_example_with_blends_against_toppra():
    """Kunz & Stilman's Example.cpp: 7 waypoints in 3 joints, v = a = 1, max deviation 0.1 (their
    blends are circular, ours parabolic): robodyn and toppra on the same blended path and grid"""
    w = np.array([[0, 0, 0], [0, 0.2, 1.0], [0, 3, 0.5], [1.1, 2, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    p = rt.blended_path(w, 0.1)
    grid = rd._core._toppra_grid(p.breaks, 1000)
    ones = np.ones(3)
    want = toppra_on(p, grid, ones, ones)
    got = raw(p, grid, vlim=np.stack([-ones, ones]), alim=np.stack([-ones, ones]))
    assert got == pytest.approx(want, rel=1e-6)
    tr = rt.time_optimal(w, vlim=1.0, alim=1.0, blend=0.1, gridpoints=grid, dt=0.001)
    assert tr.check_limits() == [] and tr.duration == pytest.approx(got, rel=5e-3)


# ---- one violation class -----------------------------------------------------------------------

def test_path_limit_violation_is_a_limit_violation():
    v = rt.PathLimitViolation("tau", 1, 0.25, -31.0, -30.0)
    assert isinstance(v, rt.LimitViolation) and v.quantity == "tau" and v.limit == -30.0
    assert str(v) == "tau2 = -31 exceeds its lower limit -30 at t = 0.25 s"
    assert str(rt.LimitViolation("q", 2, 1.0, 3.1416, 0.7854)) == "q3 = 3.1416 exceeds its upper limit 0.7854 at t = 1 s"
    assert str(rt.PathLimitViolation("v_tool", 0, 1.0, 0.6, 0.5)) == "v_tool = 0.6 exceeds its upper limit 0.5 at t = 1 s"
    assert rt.time_optimal.__module__ == rt.PathLimitViolation.__module__
