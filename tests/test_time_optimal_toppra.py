"""TOPP-RA against the `toppra` package on the Panda (example-robot-data's URDF, fingers fixed):
the same spline, the same grid, the same limits (toppra's seidel solver, Pinocchio's RNEA as its
inverse dynamics) give the same duration to 0.1 %, on one path and on 100 random ones."""
import numpy as np
import pytest

import robodyn as rd
import robodyn.trajectory as rt
from test_urdf_fast import PANDA

toppra = pytest.importorskip("toppra")  # in the test extra; never absent on a fresh install
pin = pytest.importorskip("pinocchio")

#: Franka Emika Panda datasheet limits per joint
VMAX = np.array([2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61])
AMAX = np.array([15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0])
TMAX = np.array([87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0])


def panda_text():
    return PANDA.read_text().replace('type="prismatic"', 'type="fixed"')


def panda_pair():
    """(robodyn Robot, pinocchio model, its data) of the same URDF"""
    text = panda_text()
    robot = rd.Robot.from_urdf(text)
    model = pin.buildModelFromXML(text)
    return robot, model, model.createData()


def random_waypoints(robot, rng, m=5, frac=0.6):
    lo, hi = robot.qlim
    mid, half = (lo + hi) / 2, (hi - lo) / 2 * frac
    return mid + half * rng.uniform(-1, 1, (m, robot.n))


def binding_tau(robot, waypoints):
    """torque limits that bind along the path but hold it against gravity: 1.25 x the largest
    gravity torque on the path, at least 30 % of the datasheet limit"""
    q = rt.spline_path(waypoints)(np.linspace(0, 1, 101))
    g = np.abs(robot.gravity_torques(q)).max(axis=0)
    return np.maximum(1.25 * g, 0.3 * TMAX)


def toppra_duration(waypoints, grid, vlim, alim, tau=None, pin_model=None, pin_data=None, scheme="interpolation"):
    """toppra's duration on the same spline and grid (seidel solver)"""
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    ss = np.linspace(0, 1, len(waypoints))
    path = toppra.SplineInterpolator(ss, waypoints, bc_type="not-a-knot")
    disc = (constraint.DiscretizationType.Interpolation if scheme == "interpolation"
            else constraint.DiscretizationType.Collocation)
    cons = []
    if vlim is not None:
        cons.append(constraint.JointVelocityConstraint(np.column_stack([-vlim, vlim])))
    if alim is not None:
        cons.append(constraint.JointAccelerationConstraint(np.column_stack([-alim, alim]), discretization_scheme=disc))
    if tau is not None:
        def inv_dyn(q, v, a):
            return pin.rnea(pin_model, pin_data, q, v, a)
        cons.append(constraint.JointTorqueConstraint(inv_dyn, np.column_stack([-tau, tau]), np.zeros(len(tau)),
                                                     discretization_scheme=disc))
    inst = algo.TOPPRA(cons, path, gridpoints=grid, solver_wrapper="seidel", parametrizer="ParametrizeConstAccel")
    sdd, sd, _ = inst.compute_parameterization(0, 0)
    if sd is None:
        return None
    x = sd ** 2
    return float(np.sum(2 * np.diff(grid) / (np.sqrt(x[:-1]) + np.sqrt(x[1:]))))


def robodyn_duration(robot, waypoints, grid, vlim, alim, tau=None, scheme="interpolation", check=False):
    p = rt.spline_path(waypoints)
    sol = rd._core._time_optimal(p.breaks, p.coef, p.n, grid, np.stack([-vlim, vlim]) if vlim is not None else None,
                                 np.stack([-alim, alim]) if alim is not None else None,
                                 np.stack([-tau, tau]) if tau is not None else None, robot if tau is not None else None,
                                 scheme, 0.0, 0.0, False, 4 if check else 0, mvc=False)
    return float(sol["t"][-1]), sol


@pytest.fixture(scope="module")
def pair():
    return panda_pair()


def test_same_path_same_grid_same_duration(pair):
    robot, model, data = pair
    rng = np.random.default_rng(3)
    w = random_waypoints(robot, rng)
    grid = np.linspace(0, 1, 401)
    tau = binding_tau(robot, w)
    for tl in (None, tau):
        want = toppra_duration(w, grid, VMAX, AMAX, tl, model, data)
        got, _ = robodyn_duration(robot, w, grid, VMAX, AMAX, tl)
        assert abs(got - want) < 1e-3 * want, (tl is not None, got, want)
    # the torque limit binds: the motion is slower with it
    assert robodyn_duration(robot, w, grid, VMAX, AMAX, tau)[0] > 1.01 * robodyn_duration(robot, w, grid, VMAX, AMAX)[0]


def test_hundred_random_panda_paths(pair):
    robot, model, data = pair
    rng = np.random.default_rng(2024)
    grid = np.linspace(0, 1, 201)
    diffs = []
    for _ in range(100):
        w = random_waypoints(robot, rng)
        tau = binding_tau(robot, w)
        want = toppra_duration(w, grid, VMAX, AMAX, tau, model, data)
        got, _ = robodyn_duration(robot, w, grid, VMAX, AMAX, tau)
        assert want is not None
        diffs.append((got - want) / want)
    diffs = np.array(diffs)
    # never slower than toppra by more than the grid error; the median is at rounding level
    assert diffs.max() < 1e-3, diffs.max()
    assert abs(np.median(diffs)) < 1e-6, np.median(diffs)


def test_kunz_stilman_example_path():
    """The example path of Kunz & Stilman (RSS 2012, their Example.cpp: 7 waypoints in 3 joints,
    v = a = 1 per joint), here through the not-a-knot spline (their circular blends are a
    different path): robodyn and toppra agree on the same grid, and the result keeps its limits
    at 1 kHz."""
    w = np.array([[0, 0, 0], [0, 0.2, 1.0], [0, 3, 0.5], [1.1, 2, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
    ones = np.ones(3)
    grid = np.linspace(0, 1, 1001)
    want = toppra_duration(w, grid, ones, ones)
    tr = rt.time_optimal(w, vlim=1.0, alim=1.0, gridpoints=grid, dt=0.001)
    got, _ = robodyn_duration(None, w, grid, ones, ones)
    assert abs(got - want) < 1e-4 * want, (got, want)
    assert tr.duration == pytest.approx(got, rel=2e-3)  # the dense check may tighten a little
    assert tr.check_limits() == []
