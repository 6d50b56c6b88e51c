"""Trajectory generation: joint-space profiles, multi-axis PTP, via points, Cartesian paths.

Joint space (each returns a :class:`Trajectory`; scalars or joint vectors):
``cubic``, ``quintic``, ``quartic``, ``cycloidal``, ``harmonic``, ``trapezoidal`` (``lspb``),
``double_s``, ``ptp`` (per-joint limits, synchronised or not), ``via_points`` (multi-segment),
and the Robotics-Toolbox-like ``jtraj`` and ``mtraj``.

Time-optimal motion along a path: ``spline_path`` (a C2 cubic through waypoints) and
``time_optimal`` (TOPP-RA under velocity, acceleration, torque, tool-speed and user
(``PathConstraint``) limits, in Rust), ``blended_path`` (lines with blended corners);
``jerk_limited`` (time-optimal jerk-limited synchronised PTP, Ruckig as its engine).

Cartesian space (each returns a :class:`CartesianPath`): ``line`` (straight line + SLERP),
``arc`` (circle through three points), ``chain``; converted to joints by
``cartesian_to_joint(robot, path, q0)``.

References: Siciliano, Sciavicco, Villani, Oriolo, *Robotics: Modelling, Planning and Control*,
Springer 2009, Ch. 4 ([SSVO]); Biagiotti & Melchiorri, *Trajectory Planning for Automatic
Machines and Robots*, Springer 2008 ([BM]).

>>> import robodyn.trajectory as rt
>>> tr = rt.ptp([0.0, 0.0], [1.0, -0.5], vmax=1.0, amax=2.0, profile="quintic")
>>> q, qd, qdd = tr.evaluate(tr.duration)
>>> q.round(12).tolist(), bool(abs(qd).max() < 1e-12)
([1.0, -0.5], True)
"""

from .core import (JointLimitError, JointLimitWarning, LimitViolation, Trajectory, check_limits,
                   enforce_limits)
from .profiles import (PROFILES, cubic, cycloidal, double_s, harmonic, jtraj, lspb, mtraj, ptp,
                       quartic, quintic, trapezoidal)
from .via import via_points
from .cartesian import (CartesianPath, arc, cartesian_to_joint, chain, dls_ik, line, pose_error,
                        pose_xyzrpy, q2r, r2q, r2rpy, rpy2r, slerp)
from .rtb import MstrajResult, ctraj, mstraj, trapezoidal_s
from ..collision.trajectory_check import check_collisions  # issue 20
from .spline_path import CornerError, SplinePath, as_path, blended_path, spline_path
from .time_optimal import (InfeasiblePathError, PathConstraint, PathLimitViolation, TimeOptimalTrajectory,
                           time_optimal)
from .jerk_limited import JerkLimitedTrajectory, jerk_limited

__all__ = [
    "Trajectory", "LimitViolation", "check_limits", "enforce_limits", "JointLimitError",
    "JointLimitWarning", "PROFILES",
    "cubic", "quintic", "quartic", "cycloidal", "harmonic", "trapezoidal", "lspb", "double_s",
    "ptp", "jtraj", "mtraj", "via_points",
    "CartesianPath", "line", "arc", "chain", "cartesian_to_joint", "dls_ik", "pose_error",
    "pose_xyzrpy", "rpy2r", "r2rpy", "r2q", "q2r", "slerp",
    "ctraj", "mstraj", "MstrajResult", "trapezoidal_s", "check_collisions",
    "spline_path", "SplinePath", "as_path", "CornerError", "time_optimal", "TimeOptimalTrajectory",
    "InfeasiblePathError", "PathConstraint", "PathLimitViolation", "blended_path", "jerk_limited",
    "JerkLimitedTrajectory",
]
