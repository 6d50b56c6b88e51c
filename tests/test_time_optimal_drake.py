"""Drake's iiwa TOPP-RA test (multibody/optimization/test/toppra_test.cc): its path (the clamped
cubic between two iiwa configurations), its grid (CalcGridPoints, max_err 1e-3) and its limits,
run through Drake's own Toppra on robodyn's iiwa14 (exported as URDF, so both use the same
dynamics) and through robodyn: the same durations, and every limit kept at 1 kHz.

Drake's test runs the iiwa7 SDF (drake_models, not installed offline); robodyn's iiwa14 is
heavier, so Drake's torque limits [-30, 31] N m cannot hold it: both refuse that case (Drake at
its last knot, robodyn naming s = 1 and joint q2), and a feasible variant [-40, 41] is compared."""
import numpy as np
import pytest

import robodyn as rd
import robodyn.trajectory as rt

pytest.importorskip("pydrake")  # in the test extra; never absent on a fresh install
from pydrake.multibody.optimization import CalcGridPointsOptions, Toppra  # noqa: E402
from pydrake.multibody.parsing import Parser  # noqa: E402
from pydrake.multibody.plant import MultibodyPlant  # noqa: E402
from pydrake.trajectories import PiecewisePolynomial  # noqa: E402

KNOTS = np.array([[-1.57, 0.1, 0, -1.2, 0, 1.6, 0], [-0.8, -0.6, 0.5, 0.1, -0.5, -0.1, -1]])
LO = -np.array([1.1, 1.2, 1.3, 1.4, 1.5, 1.6, 1.7])
HI = np.array([2.1, 2.2, 2.3, 2.4, 2.5, 2.6, 2.7])
ONES = np.ones(7)

#: Drake's test cases: (its limit calls, robodyn's keywords, s_dot at the ends)
CASES = {
    "boundary conditions": ([("v", -ONES, ONES), ("a", -10 * ONES, 10 * ONES)], dict(vlim=1.0, alim=10.0), (0.7, 0.4)),
    "joint velocity": ([("v", LO, HI), ("a", -10 * ONES, 10 * ONES)], dict(vlim=[LO, HI], alim=10.0), (0, 0)),
    "joint acceleration": ([("a", LO, HI)], dict(alim=[LO, HI]), (0, 0)),
    "joint torque": ([("tau", -40 * ONES, 41 * ONES)], dict(tau_limits=[-40 * ONES, 41 * ONES]), (0, 0)),
    "tool speed": ([("tool", 1.1, None), ("a", -10 * ONES, 10 * ONES)], dict(tool_speed=1.1, alim=10.0), (0, 0)),
}


@pytest.fixture(scope="module")
def setup():
    robot = rd.models.iiwa14()
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModelsFromString(robot.to_urdf(), "urdf")
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base_link"))
    plant.Finalize()
    path = PiecewisePolynomial.CubicWithContinuousSecondDerivatives([0.0, 1.0], KNOTS.T, np.zeros(7), np.zeros(7))
    options = CalcGridPointsOptions()
    options.max_err = 1e-3
    grid = np.asarray(Toppra.CalcGridPoints(path, options))
    return robot, plant, path, grid


def drake_duration(plant, path, grid, limits, ends):
    tp = Toppra(path, plant, grid)
    for kind, lo, hi in limits:
        if kind == "v":
            tp.AddJointVelocityLimit(lo, hi)
        elif kind == "a":
            tp.AddJointAccelerationLimit(lo, hi)
        elif kind == "tau":
            tp.AddJointTorqueLimit(lo, hi)
        else:
            tp.AddFrameTranslationalSpeedLimit(plant.GetFrameByName("tool"), lo)
    result = tp.SolvePathParameterization(*ends)
    return None if result is None else result.end_time()


def test_drakes_path_is_robodyns_clamped_spline(setup):
    _, _, path, grid = setup
    p = rt.spline_path(KNOTS, bc_type="clamped")
    s = np.linspace(0, 1, 51)
    for nu in (0, 1, 2):
        want = np.array([path.EvalDerivative(v, nu).ravel() for v in s])
        np.testing.assert_allclose(p(s, nu), want, rtol=0, atol=1e-12)
    assert len(grid) >= 100


@pytest.mark.parametrize("case", list(CASES))
def test_drakes_iiwa_cases(setup, case):
    robot, plant, path, grid = setup
    limits, kw, ends = CASES[case]
    want = drake_duration(plant, path, grid, limits, ends)
    p = rt.spline_path(KNOTS, bc_type="clamped")
    tr = rt.time_optimal(p, robot, gridpoints=grid, sd_start=ends[0], sd_end=ends[1], friction=False, dt=0.001, **kw)
    # the LPs alone on Drake's grid give Drake's duration; the dense check may tighten a little
    sol = rd._core._time_optimal(p.breaks, p.coef, 7, grid, *(tr.limits), robot, "interpolation", float(ends[0]),
                                 float(ends[1]), False, 0, tool_speed=tr.extra["tool_speed"])
    assert sol["t"][-1] == pytest.approx(want, rel=1e-9), case  # the same LPs: equal to rounding
    assert want <= tr.duration <= want * (1 + 2e-3), case
    assert tr.check_limits() == []
    assert tr.sd[0] == pytest.approx(ends[0], abs=1e-12) and tr.sd[-1] == pytest.approx(ends[1], abs=1e-12)


def test_drakes_torque_limits_are_infeasible_for_the_heavier_iiwa14(setup):
    robot, plant, path, grid = setup
    assert drake_duration(plant, path, grid, [("tau", -30 * ONES, 31 * ONES)], (0, 0)) is None
    with pytest.raises(rt.InfeasiblePathError) as e:
        rt.time_optimal(rt.spline_path(KNOTS, bc_type="clamped"), robot, tau_limits=[-30 * ONES, 31 * ONES],
                        gridpoints=grid, friction=False)
    assert e.value.joint == 2 and e.value.s == 1.0 and e.value.needed > 31 and e.value.limit == (-30.0, 31.0)
