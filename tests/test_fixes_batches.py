"""Issue 19: every public per-configuration method of `Robot` takes one configuration (n,) or a
batch (N, n) and answers in kind: row k of a batch equals the single call on row k.

The methods are listed by name (no discovery), so a new method is added here on purpose;
`test_every_method_is_listed` fails when a public method of Robot is in neither list.
"""
import inspect

import numpy as np
import pytest

import robodyn as rd

# name -> the arguments after q, built from (robot, Q, rng); each a batch of the same N rows
Q = "q"          # the configurations (N, n)
QD = "qd"        # velocities (N, n)
QDD = "qdd"      # accelerations (N, n)
TAU = "tau"      # torques (N, n)
W = "wrench"     # wrenches (N, 6)

METHODS = {
    # kinematics
    "fk": (Q,), "fkine": (Q,), "fk_all": (Q,), "tool_position": (Q,), "link_positions": (Q,),
    "joint_axes_world": (Q,), "within_limits": (Q,),
    "jacobian": (Q,), "jacob0": (Q,), "jacobe": (Q,), "jacobian_space": (Q,), "jacobian_body": (Q,),
    "jacobian_analytic": (Q,), "jacob0_analytical": (Q,), "jacobian_dot_qd": (Q, QD), "jacobian_dot": (Q, QD),
    "jacobian_analytic_dot": (Q, QD), "jacob0_dot": (Q, QD),
    "com": (Q,), "com_subtrees": (Q,), "jacobian_com": (Q,), "hessian": (Q,), "hessian0": (Q,), "hessiane": (Q,),
    # singularities and manipulability
    "manipulability": (Q,), "condition_number": (Q,), "min_singular_value": (Q,), "is_singular": (Q,),
    "manipulability_dynamic": (Q,), "jacobm": (Q,), "manipulability_ellipsoid": (Q,),
    "singular_configuration": (Q,),
    # statics
    "joint_torques_from_wrench": (Q, W), "wrench_from_joint_torques": (Q, TAU),
    # dynamics
    "inverse_dynamics": (Q, QD, QDD), "rne": (Q, QD, QDD), "forward_dynamics": (Q, QD, TAU), "accel": (Q, QD, TAU),
    "mass_matrix": (Q,), "inertia": (Q,), "mass_matrix_inverse": (Q,), "mass_matrix_dot": (Q, QD),
    "gravity_torques": (Q,), "gravload": (Q,), "bias_torques": (Q, QD), "coriolis_matrix": (Q, QD),
    "coriolis": (Q, QD), "kinetic_energy": (Q, QD), "potential_energy": (Q,), "energy": (Q, QD),
    "friction_torques": (QD,), "regressor": (Q, QD, QDD), "regressor_slotine_li": (Q, QD, QD, QDD),
    "inverse_dynamics_derivatives": (Q, QD, QDD), "forward_dynamics_derivatives": (Q, QD, TAU),
    "jointdynamics": (Q, QD), "jointdynamics_table": (Q,),
    # task space
    "task_inertia": (Q,), "dynamically_consistent_pinv": (Q,), "task_bias": (Q, QD), "task_gravity": (Q,),
    "inertia_x": (Q,), "coriolis_x": (Q, QD), "gravload_x": (Q,),
}

# public methods that do not evaluate at a configuration (builders, files, printing, whole-robot
# queries, IK, which takes poses: tests/test_ik_*.py checks its batches)
NOT_PER_CONFIGURATION = {
    "from_dh", "from_joints", "from_screws", "from_toml", "from_urdf", "load", "save", "to_toml", "to_urdf",
    "attach", "payload", "perturb", "perturbed", "with_payload", "with_tool", "with_base", "with_dynamic_parameters",
    "with_root_inertial",
    "dynamic_parameters", "regressor_names", "measure_rows", "dh_table", "table", "classify", "reach", "random_q", "workspace",
    "plot", "show", "simulate", "ik", "ikine_LM", "ik_batch", "ik_analytic", "ik_analytic_batch",
    # collision geometry: builders, and the first colliding pair's names at one configuration
    "add_collision", "with_capsules", "first_collision",
    # the collision queries need collision geometry: tests/test_collision.py::test_batches_answer_in_kind
    # runs them on batches of 1 and 3 against single calls
    "distances", "min_distance", "in_collision", "distance_jacobian",
}


def test_every_method_is_listed():
    public = {k for k, v in vars(rd.Robot).items() if not k.startswith("_") and callable(v)}
    for base in rd.Robot.__mro__[1:]:
        public |= {k for k, v in vars(base).items() if not k.startswith("_") and callable(v)}
    public -= {k for k in dir(object)}
    missing = sorted(public - set(METHODS) - NOT_PER_CONFIGURATION)
    assert not missing, f"public Robot methods not covered by the batch test: {missing}"


def _args(robot, N, kinds, rng):
    n = robot.dof
    q = robot.random_q(N, rng=rng)
    out = []
    for k in kinds:
        if k == Q:
            out.append(q)
        elif k == W:
            out.append(rng.normal(size=(N, 6)))
        else:
            out.append(rng.uniform(-1, 1, size=(N, n)))
    return out


def _same(batch, singles):
    """Row k of the batch answer equals the k-th single answer (tuples and lists component-wise)."""
    first = singles[0]
    if isinstance(first, str):
        assert isinstance(batch, list) and batch == singles
    elif isinstance(first, list):  # jointdynamics: one list of JointDynamics per row
        assert isinstance(batch, list) and len(batch) == len(singles)
        for b, s in zip(batch, singles):
            np.testing.assert_allclose([(j.J, j.B, j.coulomb) for j in b], [(j.J, j.B, j.coulomb) for j in s], rtol=1e-12)
    elif isinstance(first, tuple):
        assert isinstance(batch, tuple) and len(batch) == len(first)
        for i in range(len(first)):
            _same(batch[i], [s[i] for s in singles])
    else:
        b = np.asarray(batch)
        s = np.stack([np.asarray(x) for x in singles])
        assert b.shape == s.shape, f"batch answer has shape {b.shape}, the single answers stack to {s.shape}"
        if s.dtype == bool:
            np.testing.assert_array_equal(b, s)
        else:
            np.testing.assert_allclose(b, s, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("model", ["panda", "puma560", "planar3r"])
@pytest.mark.parametrize("N", [1, 3])
@pytest.mark.parametrize("name", sorted(METHODS))
def test_batch_equals_single_calls(model, N, name):
    robot = rd.models.get(model)
    rng = np.random.default_rng(N)
    args = _args(robot, N, METHODS[name], rng)
    fn = getattr(robot, name)
    singles = [fn(*[a[k] for a in args]) for k in range(N)]
    if name == "jacobm":  # the Toolbox's (n, 1) column for one q; (N, n) for a batch
        singles = [s[:, 0] for s in singles]
    _same(fn(*args), singles)


@pytest.mark.parametrize("shape", [(1, 7), (3, 7)])
def test_jacobm_batch_matches_the_toolbox(shape):
    # roboticstoolbox's own test passes a (1, 7) q to jacobm
    import roboticstoolbox as rtb

    panda = rd.models.panda()
    q = panda.random_q(shape[0], rng=5)
    ours = panda.jacobm(q)
    assert ours.shape == shape
    theirs = rtb.models.DH.Panda()
    for k in range(shape[0]):
        np.testing.assert_allclose(ours[k], theirs.jacobm(q[k])[:, 0], rtol=1e-8, atol=1e-10)
    np.testing.assert_allclose(panda.jacobm(q[:1][0])[:, 0], ours[0], rtol=1e-12, atol=1e-14)
