"""The fastest motion along a joint path within velocity, acceleration and torque limits:
time-optimal path parameterisation by reachability analysis (TOPP-RA), in Rust.

``time_optimal(path, robot=None, vlim=None, alim=None, tau_limits=None, gridpoints=None,
scheme="interpolation", sd_start=0, sd_end=0, *, tool_speed=None, tool=None, constraints=None,
blend=None)`` returns a :class:`TimeOptimalTrajectory`; :class:`PathConstraint` is a user limit
a(s) s_ddot + b(s) s_dot^2 + c(s) in [lo, hi].

Pham & Pham, "A new approach to time-optimal path parameterization based on reachability
analysis", IEEE T-RO 34(3), 2018 (the ``toppra`` package); the torque limits use the robot's own
RNEA (three calls per gridpoint), friction included.

>>> import numpy as np, robodyn.trajectory as rt
>>> tr = rt.time_optimal(rt.spline_path([[0.0], [1.0]]), vlim=1.0, alim=2.0, gridpoints=2000)
>>> round(tr.duration, 2)                    # the trapezoid: 1 / 1 + 1 / 2
1.5
>>> tr.check_limits()
[]
"""
from __future__ import annotations

import re
import numpy as np

from .. import _core
from ..errors import NonFiniteError, RangeError, ShapeError
from . import _checks
from ._laws import Law
from .core import LimitViolation, Trajectory
from .spline_path import SplinePath, as_path, blended_path, spline_path

#: the default smallest number of gridpoints
MIN_GRIDPOINTS = 100
#: the largest number of gridpoints a count may ask for
MAX_GRIDPOINTS = 10_000_000


class InfeasiblePathError(RangeError):
    """No motion along the path satisfies the limits: ``s`` where it fails and, when gravity
    needs more torque than allowed there, ``joint`` (1-based), ``needed`` and ``limit`` (lo, hi).

    >>> import robodyn as rd, robodyn.trajectory as rt
    >>> rt.time_optimal([[0, 0.5, 0, 0, 0, 0], [0.3, 0.6, 0, 0, 0, 0]], rd.models.puma560(), tau_limits=5.0)
    Traceback (most recent call last):
    ...
    robodyn.trajectory.time_optimal.InfeasiblePathError: time_optimal: the path is infeasible at s = 1.000000: joint q2 needs ... N m to hold the path against gravity (and friction), outside its torque limits [-5, 5] N m
    >>> try:
    ...     rt.time_optimal([[0, 0.5, 0, 0, 0, 0], [0.3, 0.6, 0, 0, 0, 0]], rd.models.puma560(), tau_limits=5.0)
    ... except rt.InfeasiblePathError as e:
    ...     print(e.joint, round(e.s, 3), e.limit)
    2 1.0 (-5.0, 5.0)
    """

    def __init__(self, msg, s=None, joint=None, needed=None, limit=None):
        super().__init__(msg)
        self.s, self.joint, self.needed, self.limit = s, joint, needed, limit


class PathConstraint:
    """A user limit of the second-order form a(s) s_ddot + b(s) s_dot^2 + c(s) in [lo, hi]
    (Pham & Pham 2018, eq. 3), m rows at once, solved in the same Rust LPs as the joint limits.

    ``a``, ``b``, ``c``: each a callable of s giving m values (called once per gridpoint), an
    array (N+1, m) of values at the gridpoints, or a constant (scalar or (m,)). ``lo``/``hi``:
    the same kinds; an infinite bound drops that side (default: -inf, +inf). Between gridpoints
    the dense check interpolates the values linearly.

    The joint acceleration of q1 + q2 kept within 1 rad/s^2, on the path p:

    >>> import numpy as np, robodyn.trajectory as rt
    >>> p = rt.spline_path([[0.0, 0.0], [1.0, 0.5]])
    >>> both = rt.PathConstraint(lambda s: p(s, 1).sum(), lambda s: p(s, 2).sum(), 0.0, -1.0, 1.0)
    >>> tr = rt.time_optimal(p, constraints=[both], gridpoints=1000)
    >>> round(tr.duration, 3)                     # 1.5 rad at 1 rad/s^2 from rest to rest: 2 sqrt(1.5)
    2.449
    """

    def __init__(self, a, b, c, lo=-np.inf, hi=np.inf):
        self.parts = {"a": a, "b": b, "c": c, "lo": lo, "hi": hi}

    def at(self, grid):
        """the five (len(grid), m) arrays a, b, c, lo, hi at the path parameters ``grid``"""
        out = {}
        for name, v in self.parts.items():
            if callable(v):
                rows = [np.atleast_1d(np.asarray(v(float(s)), dtype=float)) for s in grid]
                if len({r.shape for r in rows}) != 1 or rows[0].ndim != 1:
                    raise ShapeError(f"PathConstraint {name}: the callable must give the same number of values at every s")
                out[name] = np.stack(rows)
            else:
                out[name] = np.atleast_1d(np.asarray(v, dtype=float))
        m = max(a.shape[-1] for a in out.values())
        for name, a in out.items():
            if a.ndim == 1 and a.shape in ((1,), (m,)):
                a = np.broadcast_to(a, (len(grid), m))
            elif a.shape == (len(grid), 1):
                a = np.broadcast_to(a, (len(grid), m))
            if a.shape != (len(grid), m):
                raise ShapeError(f"PathConstraint {name}: expected a callable, a scalar, ({m},) or one row per "
                                 f"gridpoint ({len(grid)}, {m}), got shape {a.shape}")
            finite = np.isfinite(a) if name in "abc" else ~np.isnan(a)
            if not np.all(finite):
                k = int(np.flatnonzero(~finite.ravel())[0])
                raise NonFiniteError(f"PathConstraint {name}: row {k % m + 1} at gridpoint {k // m + 1} is "
                                     f"{a.ravel()[k]} (values must be finite; lo/hi may be infinite)")
            out[name] = np.ascontiguousarray(a)
        bad = np.argwhere(out["lo"] > out["hi"])
        if len(bad):
            i, k = bad[0]
            raise RangeError(f"PathConstraint: expected lo <= hi, got [{out['lo'][i, k]:g}, {out['hi'][i, k]:g}] "
                             f"for row {k + 1} at gridpoint {i + 1}")
        return tuple(out[k] for k in ("a", "b", "c", "lo", "hi"))

    def __repr__(self):
        return "PathConstraint(a, b, c, lo, hi)"


def _constraint_rows(constraints, grid):
    """every PathConstraint at the grid, stacked along the rows: (a, b, c, lo, hi) or None"""
    if constraints is None:
        return None
    items = [constraints] if isinstance(constraints, PathConstraint) else list(constraints)
    if not items:
        return None
    for c in items:
        if not isinstance(c, PathConstraint):
            raise ShapeError(f"constraints: expected PathConstraint objects, got {type(c).__name__}")
    parts = [c.at(grid) for c in items]
    return tuple(np.ascontiguousarray(np.hstack([p[k] for p in parts])) for k in range(5))


def _tool_point(tool):
    """the tool point (3,) in the robot's tool frame: None (its origin), a 3-vector or a 4x4 pose"""
    if tool is None:
        return np.zeros(3)
    a = np.asarray(getattr(tool, "A", tool), dtype=float)
    if a.shape == (4, 4):
        a = a[:3, 3]
    if a.shape != (3,):
        raise ShapeError(f"tool: expected a point (3,) [m] in the robot's tool frame or a pose (4, 4), got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise NonFiniteError(f"tool: the point must be finite, got {a.tolist()}")
    return np.ascontiguousarray(a)


def _bounds(name, value, n, straddle):
    """a limit as a (2, n) array [lower; upper]: a scalar or (n,) gives [-|v|, |v|]"""
    if value is None:
        return None
    a = np.asarray(value, dtype=float)
    if a.ndim == 0 or a.shape == (n,):
        a = np.broadcast_to(a, (n,))
        if np.any(a <= 0) and np.all(np.isfinite(a)):
            j = int(np.flatnonzero(a <= 0)[0])
            raise RangeError(f"{name}: expected positive limits, got {a[j]:g} for q{j + 1}")
        a = np.stack([-a, a])
    elif a.shape != (2, n):
        raise ShapeError(f"{name}: expected a scalar, ({n},) or (2, {n}) [lower; upper], got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        k = int(np.flatnonzero(~np.isfinite(a.ravel()))[0])
        raise NonFiniteError(f"{name}: q{k % n + 1} is {a.ravel()[k]} (limits must be finite)")
    return np.ascontiguousarray(a)


def _grid(path, gridpoints):
    if gridpoints is None or np.ndim(gridpoints) == 0:
        try:
            m = MIN_GRIDPOINTS if gridpoints is None else float(gridpoints)
        except (TypeError, ValueError):
            raise ShapeError(f"gridpoints: expected a count or an array (N,) of path parameters, got {gridpoints!r}") from None
        if not (np.isfinite(m) and m == int(m)) or not 2 <= m <= MAX_GRIDPOINTS:
            raise RangeError(f"gridpoints: expected a whole number from 2 to {MAX_GRIDPOINTS}, got {gridpoints}")
        return _core._toppra_grid(path.breaks, int(m))
    g = np.asarray(gridpoints, dtype=float)
    if g.ndim != 1:
        raise ShapeError(f"gridpoints: expected a count or an array (N,) of path parameters, got shape {g.shape}")
    return g


_INFEASIBLE = re.compile(r"infeasible at s = ([-\d.e+]+): joint q(\d+) needs ([-\d.e+]+) .*\[([-\d.e+inf]+), ([-\d.e+inf]+)\]")


def _solve(path, robot, lims, grid, scheme, sd_start, sd_end, friction, extra, mvc=False):
    """the Rust parameterisation (its maximum velocity curve only with ``mvc``: plot_phase asks)"""
    try:
        return _core._time_optimal(path.breaks, path.coef, path.n, grid, lims[0], lims[1], lims[2], robot, scheme,
                                   float(sd_start), float(sd_end), friction, tool_speed=extra["tool_speed"],
                                   tool_point=extra["tool"], constraints=extra["rows"], mvc=mvc)
    except RangeError as e:
        msg = str(e)
        if "infeasible at s" not in msg and "cannot be followed" not in msg:
            raise
        m = _INFEASIBLE.search(msg)
        if m:
            raise InfeasiblePathError(msg, s=float(m[1]), joint=int(m[2]), needed=float(m[3]),
                                      limit=(float(m[4]), float(m[5]))) from None
        s = re.search(r"s = ([-\d.e+]+)", msg)
        raise InfeasiblePathError(msg, s=float(s[1]) if s else None) from None


class _Stub(Law):
    def __init__(self, duration):
        self.duration = duration


class TimeOptimalTrajectory(Trajectory):
    """The time-optimal motion along a path: a :class:`Trajectory` (``t``, ``q``, ``qd``,
    ``qdd``, ``evaluate``, ``sample``, ``plot``) plus ``tau`` (with a robot), the path speed
    ``s``/``sd`` on the grid, ``plot_phase()`` and ``check_limits()``.

    >>> import robodyn.trajectory as rt
    >>> tr = rt.time_optimal([[0.0], [1.0]], vlim=1.0, alim=2.0, dt=0.01)
    >>> tr.sd[0], len(tr.s) >= 100, tr.qddd is None
    (np.float64(0.0), True, True)
    """

    def __init__(self, path, sol, robot, limits, t=None, friction=True, extra=None):
        self.path, self.solution, self.robot, self.limits, self.friction = path, sol, robot, limits, friction
        #: the tool-speed limit, the tool point and the user constraint rows at the grid
        self.extra = extra or {"tool_speed": None, "tool": None, "rows": None}
        super().__init__([_Stub(float(sol["t"][-1]))] * path.n, float(sol["t"][-1]), t, name="time_optimal", jerk=False)
        self.info = {"gridpoints": len(sol["grid"]), "rounds": sol["rounds"], "worst_excess": sol["worst"],
                     "seconds": dict(zip(("dynamics", "lps", "check"), sol["seconds"]))}
        #: reruns the parameterisation with its maximum velocity curve (for plot_phase)
        self._resolve = None

    @property
    def s(self):
        """the grid s_0..s_N"""
        return self.solution["grid"]

    @property
    def mvc(self):
        """the maximum velocity curve on the grid ``s``: the largest s_dot^2 [1/s^2] the limits at each
        s allow on their own (1e10 where none bounds it); computed when first asked for, by running
        the parameterisation once more with it (the first run leaves it out)"""
        sol = self.solution
        if not len(sol["mvc"]) and self._resolve is not None:
            sol["mvc"] = self._resolve()["mvc"]
        return sol["mvc"]

    @property
    def sd(self):
        """the path speed s_dot at the gridpoints ``s`` [1/s]"""
        return np.sqrt(self.solution["x"])

    def timing(self, t):
        """(s, s_dot, s_ddot) at times ``t``"""
        return self._sample(t)[:3]

    def _sample(self, t):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        sol = self.solution
        return _core._time_optimal_sample(self.path.breaks, self.path.coef, self.path.n, sol["grid"], sol["x"],
                                          sol["u"], sol["t"], np.ravel(t))

    def _eval_all(self, t):
        t = np.asarray(t, dtype=float)
        _, _, _, q, qd, qdd = self._sample(t)
        shape = t.shape + (self.n,)
        out = [a.reshape(shape) for a in (q, qd, qdd)]
        return out + [np.zeros(shape)]

    @property
    def tau(self):
        """joint torques at ``t`` from the robot's inverse dynamics (None without a robot)"""
        if self.robot is None:
            return None
        s, sd, _ = self.timing(self.t)
        shape = self.q.shape
        return self._torques(s, sd, self.q.reshape(-1, self.n), self.qd.reshape(-1, self.n),
                             self.qdd.reshape(-1, self.n)).reshape(shape)

    def _torques(self, s, sd, q, qd, qdd):
        """inverse dynamics along the path; at rest (s_dot = 0) Coulomb friction is that of the
        motion about to start or just ended (signed by q'(s)), as in the parameterisation"""
        if not self.friction:
            return self.robot.inverse_dynamics(q, qd, qdd, friction=False)
        rest = np.asarray(sd) == 0
        if np.any(rest):
            qd = qd.copy()
            qd[rest] = self.path(np.asarray(s)[rest], 1) * 1e-200
        return self.robot.inverse_dynamics(q, qd, qdd, friction=True)

    def resample(self, t):
        new = TimeOptimalTrajectory(self.path, self.solution, self.robot, self.limits, t, self.friction, self.extra)
        new.info, new._resolve = dict(self.info), self._resolve
        return new

    def tool_speed(self, t=None):
        """the linear speed [m/s] of the tool point (``tool=``, default the robot's tool) at ``t``
        (default ``self.t``)"""
        if self.robot is None:
            raise RangeError("tool_speed: the trajectory has no robot")
        t = self.t if t is None else np.atleast_1d(np.asarray(t, dtype=float))
        _, _, _, q, qd, _ = self._sample(t)
        return _tool_speeds(self.robot, q, qd, self.extra["tool"])

    def check_limits(self, *, rate=1000.0, tol=1e-6):
        """The limits exceeded by more than ``tol`` (relative to the limit) when the trajectory is
        sampled at ``rate`` Hz: a list of :class:`PathLimitViolation` (empty when all hold): joint
        velocity, acceleration and torque (friction included), the tool speed and the user
        constraints (their values interpolated linearly between gridpoints)."""
        t = _checks.sample_times(self.duration, rate) if self.duration > 0 else np.zeros(1)
        s, sd, sdd, q, qd, qdd = self._sample(t)
        checks = []  # (quantity, values (T, k), lower (T, k), upper (T, k))
        for key, lim, v in zip(("qd", "qdd", "tau"), self.limits, (qd, qdd, None)):
            if lim is not None:
                v = self._torques(s, sd, q, qd, qdd) if v is None else v
                checks.append((key, v, np.broadcast_to(lim[0], v.shape), np.broadcast_to(lim[1], v.shape)))
        if self.extra["tool_speed"] is not None:
            v = _tool_speeds(self.robot, q, qd, self.extra["tool"])[:, None]
            checks.append(("v_tool", v, np.full_like(v, -np.inf), np.full_like(v, self.extra["tool_speed"])))
        if self.extra["rows"] is not None:
            a, b, c, lo, hi = (np.column_stack([np.interp(s, self.s, col) for col in r.T]) for r in self.extra["rows"])
            checks.append(("constraint", a * sdd[:, None] + b * (sd ** 2)[:, None] + c, lo, hi))
        found = []
        for key, v, lo, hi in checks:
            with np.errstate(invalid="ignore"):
                scale = np.where(np.isfinite(lo), np.abs(lo), 0.0)
                scale = np.maximum(scale, np.where(np.isfinite(hi), np.abs(hi), 0.0))
                over = np.maximum(v - hi, lo - v) / np.where(scale > 0, scale, 1.0)
            for j in range(v.shape[1]):
                k = int(np.argmax(over[:, j]))
                if over[k, j] > tol:
                    lim = hi[k, j] if v[k, j] > hi[k, j] else lo[k, j]
                    found.append(PathLimitViolation(key, j, float(t[k]), float(v[k, j]), float(lim)))
        return found

    def plot_phase(self, path=None, ax=None):
        """The phase plane: s_dot^2 over s with the maximum velocity curve (the largest path speed
        each s allows alone), the controllable sets (shaded) and the time-optimal profile."""
        import matplotlib.pyplot as plt

        sol = self.solution
        s = sol["grid"]
        fig = None
        if ax is None:
            fig, ax = plt.subplots(figsize=(8, 4.2), layout="constrained")
        mvc = np.where(self.mvc >= 1e9, np.nan, self.mvc)
        ax.fill_between(s, sol["k_lo"], sol["k_hi"], color="C0", alpha=0.18, label="controllable set $K_i$")
        ax.plot(s, mvc, "k--", lw=1.0, label="maximum velocity curve")
        ax.plot(s, sol["x"], "C3", lw=1.8, label=r"time-optimal $\dot s^2$")
        ax.set_xlabel("path parameter s")
        ax.set_ylabel(r"$\dot s^2$ [1/s$^2$]")
        top = np.nanmax(np.concatenate([sol["k_hi"], sol["x"]]))
        ax.set_ylim(0, 1.15 * top if top > 0 else 1)
        ax.set_xlim(s[0], s[-1])
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize="small")
        ax.set_title(f"TOPP-RA phase plane: {self.duration:.4g} s over {len(s)} gridpoints")
        fig = fig or ax.figure
        if path is not None:
            fig.savefig(path, dpi=110)
        return fig

    def __repr__(self):
        return f"TimeOptimalTrajectory(n={self.n}, duration={self.duration:.6g} s, gridpoints={len(self.s)}, samples={len(self.t)})"


class PathLimitViolation(LimitViolation):
    """One exceeded limit of a time-optimal motion: a :class:`~robodyn.trajectory.LimitViolation`
    with a signed ``value`` and the side's ``limit``; ``quantity`` 'qd', 'qdd', 'tau', 'v_tool'
    (``joint`` 0) or 'constraint' (``joint``: the constraint's 0-based index).

    >>> str(PathLimitViolation("tau", 1, 0.25, -31.0, -30.0))
    'tau2 = -31 exceeds its lower limit -30 at t = 0.25 s'
    """

    __slots__ = ()

    def __str__(self):
        return self.sided()


def _tool_speeds(robot, q, qd, point):
    """|v| of the tool point at each row of q, qd (T, n): J_v qd + (J_w qd) x (R p)"""
    jac = robot.jacobian(q)
    v = np.einsum("tij,tj->ti", jac[:, :3], qd)
    if point is not None and np.any(point):
        w = np.einsum("tij,tj->ti", jac[:, 3:], qd)
        v = v + np.cross(w, robot.fk(q)[:, :3, :3] @ point)
    return np.linalg.norm(v, axis=1)


def time_optimal(path, robot=None, vlim=None, alim=None, tau_limits=None, gridpoints=None, scheme="interpolation",
                 sd_start=0.0, sd_end=0.0, *, tool_speed=None, tool=None, constraints=None, blend=None, friction=True,
                 dt=None):
    """The time-optimal motion along ``path`` (TOPP-RA).

    ``path``: a :func:`spline_path`, a scipy ``CubicSpline``/``PPoly``, a ``Trajectory`` or
    waypoints (m, n) (then ``spline_path(waypoints)``). Limits per joint: a scalar or (n,)
    (symmetric) or (2, n) [lower; upper]: ``vlim`` [rad/s], ``alim`` [rad/s^2], ``tau_limits``
    [N m] (needs ``robot``; its RNEA with friction when ``friction``). ``gridpoints``: a count
    (default 100; the path's breakpoints are always included) or the grid itself. ``scheme``:
    'interpolation' (first-order, tighter) or 'collocation'. ``sd_start``/``sd_end``: path speeds
    at the ends. ``dt``: the sample period of ``.t`` (default 201 samples).

    ``tool_speed``: the largest linear speed [m/s] of the tool point ``tool`` (a point (3,) in the
    robot's tool frame or a pose (4, 4); default the tool's origin), |J_v(q) q'(s)| s_dot <= v_max
    (needs ``robot``). ``constraints``: :class:`PathConstraint` objects (a list or one), user
    limits a(s) s_ddot + b(s) s_dot^2 + c(s) in [lo, hi]. ``blend``: with waypoints (or a
    piecewise-linear path), straight lines with a parabolic blend within this joint-space distance
    of each corner (:func:`blended_path`, Kunz & Stilman 2012) instead of the spline through them.
    Friction (``friction=True``, the robot's viscous and Coulomb terms) is exact: Coulomb signed by
    the direction of motion, viscous F_v q' s_dot through tangents at the solution.

    Between gridpoints every limit is checked densely and, where one is exceeded by more than
    1e-6 relative, tightened locally and solved again.

    >>> import robodyn as rd, robodyn.trajectory as rt
    >>> r = rd.models.puma560()
    >>> p = rt.spline_path([[0, 0, 0, 0, 0, 0], [0.5, -0.3, 0.4, 0.2, 0.1, 0.3]])
    >>> tr = rt.time_optimal(p, r, vlim=2.0, alim=5.0, tau_limits=[97, 186, 89, 24, 20, 21], dt=0.001)
    >>> tr.check_limits(), tr.tau.shape == tr.q.shape
    ([], True)
    """
    if isinstance(path, (list, tuple, np.ndarray)):
        path = spline_path(path) if blend is None else blended_path(path, blend)
    p = as_path(path, blend=blend)
    n = p.n
    if robot is not None and robot.n != n:
        raise ShapeError(f"time_optimal: the path has {n} joints, the robot {robot.n}")
    lims = (_bounds("vlim", vlim, n, True), _bounds("alim", alim, n, True), _bounds("tau_limits", tau_limits, n, False))
    if tool_speed is not None:
        tool_speed = float(_checks.positive("tool_speed", tool_speed)[0])
    if all(x is None for x in lims) and tool_speed is None and constraints is None:
        raise RangeError("time_optimal: give at least one of vlim, alim, tau_limits, tool_speed, constraints")
    if lims[2] is not None and robot is None:
        raise RangeError("time_optimal: tau_limits need the robot (robot=...)")
    if tool_speed is not None and robot is None:
        raise RangeError("time_optimal: tool_speed needs the robot (robot=...)")
    for name, v in (("sd_start", sd_start), ("sd_end", sd_end)):
        if not np.isfinite(v) or v < 0:
            raise RangeError(f"time_optimal: {name} must be a finite path speed >= 0, got {v}")
    grid = _grid(p, gridpoints)
    extra = {"tool_speed": tool_speed, "tool": _tool_point(tool), "rows": _constraint_rows(constraints, grid)}
    sol = _solve(p, robot, lims, grid, scheme, sd_start, sd_end, friction, extra)
    tr = TimeOptimalTrajectory(p, sol, robot, lims, None, friction, extra)
    tr._resolve = lambda: _solve(p, robot, lims, grid, scheme, sd_start, sd_end, friction, extra, mvc=True)
    if dt is not None:
        tr = tr.resample(_checks.sample_times(tr.duration, 1.0 / float(_checks.positive("dt", dt)[0])))
    return tr


__all__ = ["time_optimal", "TimeOptimalTrajectory", "InfeasiblePathError", "PathLimitViolation", "PathConstraint",
           "spline_path", "blended_path", "SplinePath", "as_path"]
