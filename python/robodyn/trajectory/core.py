"""The joint-space ``Trajectory`` object: analytic per-joint laws, sampled views, plots, CSV, limit checks."""

from __future__ import annotations

import pathlib
from typing import NamedTuple

import numpy as np

from ..errors import NonFiniteError, RangeError, RobodynError, ShapeError, UnknownNameError
from . import _checks
from ._laws import Law

#: number of samples used for ``.t`` when the caller does not choose
DEFAULT_SAMPLES = 201
#: most points a trajectory message or bag gets (``dt`` finer than duration / MAX_POINTS is refused)
MAX_POINTS = 1_000_000


def time_vector(duration, t=None):
    """Sample times on [0, duration]: ``t`` may be None (default count), an int count or an array."""
    if t is None:
        return np.linspace(0.0, duration, DEFAULT_SAMPLES) if duration > 0 else np.zeros(1)
    if np.ndim(t) == 0 and float(t) == int(t) and not isinstance(t, float):
        m = int(t)
        if m < 1:
            raise RangeError(f"t as a number of samples must be >= 1, got {m}")
        return np.linspace(0.0, duration, m) if m > 1 else np.zeros(1)
    tv = _checks.as_vector("t", t)
    if np.any(np.diff(tv) < 0):
        raise RangeError("t must be non-decreasing times in seconds")
    if tv[0] < -1e-12 or tv[-1] > duration * (1 + 1e-12) + 1e-12:
        raise RangeError(f"t must lie in [0, duration={duration:.6g}] s, got [{tv[0]:.6g}, {tv[-1]:.6g}]")
    return np.clip(tv, 0.0, duration)


class LimitViolation(NamedTuple):
    """Worst excess of one quantity on one joint: ``quantity`` is 'q', 'qd' or 'qdd'.

    ``joint`` is the 0-based index (``traj.q[:, joint]``); the text names the joint q1...qn.

    >>> str(LimitViolation("q", 2, 1.0, 3.1416, 0.7854))
    'q3 = 3.1416 exceeds its upper limit 0.7854 at t = 1 s'
    >>> str(LimitViolation("qd", 0, 0.5, 1.875, 1.5))
    'qd1: |qd1| = 1.875 exceeds the limit 1.5 at t = 0.5 s'
    """

    quantity: str
    joint: int
    time: float
    value: float
    limit: float

    def sided(self):
        """the text of a signed value beyond one side's limit (positions; every quantity of a
        time-optimal motion, see PathLimitViolation)"""
        side = "upper" if self.value > self.limit else "lower"
        return f"{self.name()} = {self.value:.6g} exceeds its {side} limit {self.limit:.6g} at t = {self.time:.6g} s"

    def name(self):
        """the quantity as a person reads it: q3, qd1, tau2, v_tool, constraint 1"""
        if self.quantity == "v_tool":
            return "v_tool"
        if self.quantity == "constraint":
            return f"constraint {self.joint + 1}"
        return f"{self.quantity}{self.joint + 1}"

    def __str__(self):
        if self.quantity == "q":
            return self.sided()
        name = self.name()
        return f"{name}: |{name}| = {self.value:.6g} exceeds the limit {self.limit:.6g} at t = {self.time:.6g} s"


class JointLimitError(RangeError):
    """A planned trajectory leaves the joint limits it was given (``qlim=``).

    >>> import robodyn.trajectory as rt
    >>> rt.quintic(0.0, 2.0, 1.0, qlim=[[-1.0], [1.0]])  # 0 -> 2 rad in 1 s, limits +-1 rad
    Traceback (most recent call last):
        ...
    robodyn.trajectory.core.JointLimitError: quintic leaves the joint limits: q1 = 2 exceeds its upper limit 1 at t = 1 s (pass on_limit='warn' or 'ignore' to keep it)
    >>> try:
    ...     rt.quintic(0.0, 2.0, 1.0, qlim=[[-1.0], [1.0]])
    ... except rt.JointLimitError as e:
    ...     print(str(e).split(":")[1].strip())
    q1 = 2 exceeds its upper limit 1 at t = 1 s (pass on_limit='warn' or 'ignore' to keep it)
    """


class JointLimitWarning(UserWarning):
    """Issued instead of :class:`JointLimitError` when a builder is called with ``on_limit="warn"``.

    >>> import warnings, robodyn.trajectory as rt
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     tr = rt.quintic(0.0, 2.0, 1.0, qlim=[[-1.0], [1.0]], on_limit="warn")
    >>> w[0].category.__name__, len(tr.info["violations"])
    ('JointLimitWarning', 1)
    """


def enforce_limits(traj, qlim, on_limit="raise", what=None):
    """Check ``traj`` against position limits ``qlim`` ((2, n) array, or a robot with ``qlim``).

    ``on_limit``: 'raise' (:class:`JointLimitError`, the default), 'warn'
    (:class:`JointLimitWarning`) or 'ignore'.  The violations are stored in
    ``traj.info['violations']`` either way; returns ``traj``.

    >>> import robodyn.trajectory as rt
    >>> tr = rt.quintic(0.0, 2.0, 1.0)
    >>> rt.enforce_limits(tr, [[-1.0], [1.0]])
    Traceback (most recent call last):
    ...
    robodyn.trajectory.core.JointLimitError: quintic leaves the joint limits: q1 = 2 exceeds its upper limit 1 at t = 1 s (pass on_limit='warn' or 'ignore' to keep it)
    """
    if qlim is None:
        return traj
    if on_limit not in ("raise", "warn", "ignore"):
        raise UnknownNameError(f"on_limit must be 'raise', 'warn' or 'ignore', got {on_limit!r}")
    ql = getattr(qlim, "qlim", qlim)
    found = check_limits(traj, qlim=ql)
    traj.info["violations"] = found
    if found and on_limit != "ignore":
        text = (f"{what or traj.name} leaves the joint limits: " + "; ".join(str(v) for v in found))
        if on_limit == "raise":
            raise JointLimitError(text + " (pass on_limit='warn' or 'ignore' to keep it)")
        import warnings

        warnings.warn(text, JointLimitWarning, stacklevel=3)
    return traj


def limit_checked(fn):
    """Decorator: add the keywords ``qlim=None`` and ``on_limit='raise'`` to a trajectory builder.

    With ``qlim`` (shape (2, n), or a robot) the built trajectory is checked densely against
    the position limits, see :func:`enforce_limits`.
    """
    import functools

    @functools.wraps(fn)
    def wrapper(*args, qlim=None, on_limit="raise", **kw):
        try:
            with np.errstate(over="raise", divide="raise", invalid="raise"):
                tr = fn(*args, **kw)
        except RobodynError:
            raise
        except (OverflowError, ZeroDivisionError, FloatingPointError, ValueError, RuntimeError) as e:
            # values so large (or limits so small) that the timing overflows, or a timing equation
            # without a root in floating point
            raise RangeError(f"{fn.__name__}: the positions, limits or duration are out of range ({e})") from None
        return enforce_limits(tr, qlim, on_limit, what=fn.__name__)

    wrapper.__doc__ = (fn.__doc__ or "") + _LIMIT_DOC
    return wrapper


_LIMIT_DOC = """
    Joint limits: pass ``qlim=`` (shape (2, n): lower and upper row, rad or m; or a robot) to
    have the result checked; a violation raises :class:`~robodyn.trajectory.JointLimitError`
    (``on_limit='warn'`` warns instead, ``'ignore'`` only records it in ``info['violations']``).
"""


class Trajectory:
    """A joint-space trajectory q(t) on [0, duration], one 1-D law per joint.

    Attributes ``t`` (N,), ``q``, ``qd``, ``qdd``, ``qddd`` (N, n) are the trajectory sampled at
    ``t`` (shape (N,) when built from scalars); ``evaluate(t)`` gives the exact values anywhere.

    >>> import robodyn.trajectory as rt
    >>> tr = rt.quintic([0.0, 1.0], [1.0, 0.0], duration=2.0, t=5)
    >>> tr.t
    array([0. , 0.5, 1. , 1.5, 2. ])
    >>> q, qd, qdd = tr.evaluate(1.0)
    >>> q.round(6).tolist(), qd.round(6).tolist()
    ([0.5, 0.5], [0.9375, -0.9375])
    """

    def __init__(self, laws, duration=None, t=None, *, scalar=False, name="trajectory", jerk=True):
        self._laws = list(laws)
        if not self._laws:
            raise RangeError("a trajectory needs at least one joint law")
        self.duration = float(duration if duration is not None else max(l.duration for l in self._laws))
        self.n = len(self._laws)
        self.scalar = bool(scalar) and self.n == 1
        self.name = name
        self.has_jerk = jerk
        self.t = time_vector(self.duration, t)
        self.info = {}
        self._cache = None

    # sampled views (computed once, lazily)
    def _samples(self):
        if self._cache is None:
            self._cache = self._eval_all(self.t)
        return self._cache

    @property
    def q(self):
        return self._samples()[0]

    @property
    def qd(self):
        return self._samples()[1]

    @property
    def qdd(self):
        return self._samples()[2]

    @property
    def qddd(self):
        """Jerk (third derivative); None for laws without a defined jerk (e.g. IK samples)."""
        return self._samples()[3] if self.has_jerk else None

    def __len__(self):
        return len(self.t)

    def __repr__(self):
        return (f"Trajectory({self.name}, n={self.n}, duration={self.duration:.6g} s, "
                f"samples={len(self.t)})")

    def _eval_all(self, t):
        t = np.asarray(t, dtype=float)
        cols = [law.eval(t) for law in self._laws]
        # stack joints on the last axis: (…, n) per derivative order
        out = [np.stack([c[r] for c in cols], axis=-1) for r in range(4)]
        if self.scalar:
            out = [o[..., 0] for o in out]
        return out

    def evaluate(self, t, *, jerk=False):
        """Return (q, qd, qdd) at time(s) ``t`` [s] (scalar -> (n,), array (N,) -> (N, n)).

        Outside [0, duration] the trajectory holds: before 0 the start position, after the
        end the end position, with zero velocity and acceleration (as a controller sampling a
        reference past its end expects).  With ``jerk=True`` a fourth array qddd is returned.

        >>> import robodyn.trajectory as rt
        >>> q, qd, qdd = rt.quintic(0.0, 1.0, 2.0).evaluate([-1.0, 5.0])
        >>> q.tolist(), qd.tolist(), qdd.tolist()
        ([0.0, 1.0], [0.0, 0.0], [0.0, 0.0])

        >>> import robodyn.trajectory as rt
        >>> q, qd, qdd = rt.trapezoidal(0.0, 1.0, vmax=1.0, amax=2.0).evaluate([0.0, 0.5])
        >>> q.tolist(), qd.tolist(), qdd.tolist()
        ([0.0, 0.25], [0.0, 1.0], [2.0, 0.0])
        """
        tv = np.asarray(t, dtype=float)
        if not np.all(np.isfinite(tv)):
            raise NonFiniteError("evaluate: t must be finite, got NaN/inf")
        # hold the start state before 0 and the end state after the duration
        out = [o[()] for o in self._eval_all(np.clip(tv, 0.0, self.duration))]
        outside = (tv < 0.0) | (tv > self.duration)
        if np.any(outside):
            out = [out[0]] + [np.where(outside[..., None] if not self.scalar else outside, 0.0, o)[()]
                              for o in out[1:]]
        return tuple(out) if jerk else tuple(out[:3])

    def sample(self, rate):
        """Return a copy sampled at ``rate`` Hz (samples at k/rate, plus the end time).

        >>> import robodyn.trajectory as rt
        >>> len(rt.quintic(0.0, 1.0, 1.0).sample(100))
        101
        """
        return self.resample(_checks.sample_times(self.duration, rate))

    def resample(self, t):
        """Return a copy whose sample times are ``t`` (int count or array in [0, duration])."""
        new = Trajectory(self._laws, self.duration, t, scalar=self.scalar, name=self.name, jerk=self.has_jerk)
        new.info = dict(self.info)
        return new

    def check_limits(self, *, qlim=None, vmax=None, amax=None, robot=None, t=None, tol=1e-9):
        """List the worst limit violations per joint (see :func:`check_limits`)."""
        return check_limits(self, qlim=qlim, vmax=vmax, amax=amax, robot=robot, t=t, tol=tol)

    def to_csv(self, path):
        """Write columns t, q1..qn, qd1..qdn, qdd1..qddn (header line, SI units) and return the path.

        >>> import robodyn.trajectory as rt, tempfile, os
        >>> p = rt.cubic(0.0, 1.0, 1.0, t=3).to_csv(os.path.join(tempfile.mkdtemp(), "c.csv"))
        >>> open(p).readline().strip()
        't,q1,qd1,qdd1'
        """
        path = pathlib.Path(path)
        q, qd, qdd = (np.reshape(a, (len(self.t), self.n)) for a in (self.q, self.qd, self.qdd))
        header = ["t"] + [f"q{j + 1}" for j in range(self.n)] + [f"qd{j + 1}" for j in range(self.n)] \
            + [f"qdd{j + 1}" for j in range(self.n)]
        data = np.column_stack([self.t, q, qd, qdd])
        np.savetxt(path, data, delimiter=",", header=",".join(header), comments="", fmt="%.17g")
        return path

    def point_times(self, dt=None, knots=False):
        """Times [s] of the points a controller gets: ``self.t`` (default), every ``dt`` s plus the
        end, or the knots (the breaks of the piecewise laws: where a segment starts or ends)."""
        if knots:
            breaks = [np.asarray(getattr(law, "breaks", [0.0, law.duration]), float) for law in self._laws]
            return np.unique(np.clip(np.concatenate([[0.0, self.duration], *breaks]), 0.0, self.duration))
        if dt is not None:
            dt = float(_checks.positive("dt", dt, 1)[0])
            if self.duration / dt > MAX_POINTS:
                raise RangeError(f"dt = {dt:g} s gives more than {MAX_POINTS} points over {self.duration:.6g} s; choose a larger dt")
            return _checks.sample_times(self.duration, 1.0 / dt)
        return np.asarray(self.t, dtype=float)

    def to_joint_trajectory(self, joint_names=None, *, dt=None, knots=False, yaml=False, goal=False):
        """The trajectory as a ROS 2 ``trajectory_msgs/msg/JointTrajectory`` message: a plain dict
        with ``header``, ``joint_names`` (default q1..qn; pass ``robot.joint_names``) and
        ``points`` (``positions``, ``velocities``, ``accelerations``, ``time_from_start`` {sec,
        nanosec}) at :meth:`point_times` (``dt`` or ``knots``), times rounded to the nanosecond
        and the states evaluated at the rounded times. ``yaml=True`` gives the YAML text for
        ``ros2 topic pub`` (``goal=True``: a ``FollowJointTrajectory`` goal for
        ``ros2 action send_goal``). See docs/ros.md.

        >>> import robodyn.trajectory as rt
        >>> m = rt.quintic([0.0, 0.0], [1.0, -1.0], 2.0).to_joint_trajectory(["j1", "j2"], dt=0.5)
        >>> len(m["points"]), m["points"][2]["positions"], m["points"][4]["time_from_start"]
        (5, [0.5, -0.5], {'sec': 2, 'nanosec': 0})
        """
        from ..io import ros

        names = list(joint_names) if joint_names is not None else [f"q{j + 1}" for j in range(self.n)]
        if len(names) != self.n:
            raise ShapeError(f"joint_names: expected {self.n} names, got {len(names)}")
        t = ros.to_ns(self.point_times(dt, knots)) * 1e-9
        at = np.where(np.abs(t - self.duration) <= 0.5e-9, self.duration, t)  # the end point exactly at the end
        q, qd, qdd = (np.reshape(a, (len(t), self.n)) for a in self.evaluate(at))
        msg = ros.joint_trajectory(names, t, q, qd, qdd)
        return ros.to_yaml(msg, goal=goal) if yaml else msg

    def to_ros(self, path, topic="/arm_controller/joint_trajectory", joint_names=None, *, dt=None, knots=False,
               state_topic=None, state_rate=100.0, start_ns=0):
        """Write the trajectory into a ROS 2 bag (``.mcap`` file, ``.db3`` file, or a bag directory
        for any other name) as one ``trajectory_msgs/msg/JointTrajectory`` message on ``topic``
        (see :meth:`to_joint_trajectory` for ``joint_names``, ``dt``, ``knots``), stamped
        ``start_ns``; with ``state_topic`` also the reference as ``sensor_msgs/msg/JointState``
        at ``state_rate`` Hz. Returns the path.

        >>> import pathlib, tempfile, robodyn.trajectory as rt
        >>> from robodyn.io.ros import bag_topics
        >>> tr = rt.quintic([0.0, 0.0], [1.0, -1.0], 2.0)
        >>> with tempfile.TemporaryDirectory() as tmp:
        ...     p = tr.to_ros(pathlib.Path(tmp) / "traj.mcap", state_topic="/reference")
        ...     [(s.topic, s.count) for s in bag_topics(p)]
        [('/arm_controller/joint_trajectory', 1), ('/reference', 201)]
        """
        from ..io import ros

        msg = self.to_joint_trajectory(joint_names, dt=dt, knots=knots)
        topics = {topic: (ros.JOINT_TRAJECTORY, [(int(start_ns), msg)])}
        if state_topic is not None:
            t = ros.to_ns(self.point_times(1.0 / _checks.positive("state_rate", state_rate, 1)[0])) * 1e-9
            q, qd, _ = (np.reshape(a, (len(t), self.n)) for a in self.evaluate(t))
            topics.update(ros.joint_state_topic(state_topic, msg["joint_names"], t, q, qd, start_ns=start_ns))
        return ros.write_bag(path, topics)

    def plot(self, limits=None, path=None, *, jerk=False, title=None, labels=None, joint_types=None):
        """Plot position, velocity and acceleration (and jerk) of every joint against time.

        ``limits`` is a dict with optional keys 'q' (qlim, shape (2, n)), 'qd' (vmax, (n,)),
        'qdd' (amax, (n,)), 'qddd' (jmax), drawn as dashed lines in each joint's colour; a robot
        (with ``qlim``) may be passed instead.  ``joint_types`` ('R'/'P' per joint, taken from
        a robot passed as ``limits``) sets the units: rad for revolute, m for prismatic joints.
        Returns a pyplot Figure (``plt.show()`` displays it; the user's backend is never
        changed) and saves it to ``path`` when given.

        >>> import matplotlib.pyplot as plt, robodyn.trajectory as rt
        >>> fig = rt.trapezoidal([0, 0], [1, -2], vmax=1, amax=2).plot(limits={"qd": 1, "qdd": 2})
        >>> len(fig.axes), plt.fignum_exists(fig.number)
        (3, True)
        >>> fig.axes[1].get_ylabel()
        'velocity [rad/s]'
        >>> plt.close(fig)
        """
        import matplotlib.pyplot as plt
        from matplotlib.lines import Line2D

        if joint_types is None and hasattr(limits, "joint_types"):
            joint_types = list(limits.joint_types)
        types = list(joint_types) if joint_types is not None else ["R"] * self.n
        if len(types) != self.n:
            raise ShapeError(f"joint_types needs {self.n} entries, got {len(types)}")
        lim = _limits_dict(limits, self.n)
        rows = [("q", self.q, "position"), ("qd", self.qd, "velocity"), ("qdd", self.qdd, "acceleration")]
        if jerk and self.has_jerk:
            rows.append(("qddd", self.qddd, "jerk"))
        fig = plt.figure(figsize=(8, 2.4 * len(rows) + 0.6), layout="constrained")
        axes = fig.subplots(len(rows), 1, sharex=True)
        mixed = len(set(types)) > 1
        labels = labels or [f"q{j + 1}" + (f" [{'m' if types[j] == 'P' else 'rad'}]" if mixed else "")
                            for j in range(self.n)]
        colors = [f"C{j % 10}" for j in range(self.n)]
        any_limit = False
        for order, (ax, (key, data, what)) in enumerate(zip(axes, rows)):
            data = np.reshape(data, (len(self.t), self.n))
            for j in range(self.n):
                ax.plot(self.t, data[:, j], color=colors[j], label=labels[j])
            # limits as dashed lines of the joint's colour, each labelled with its joints at the
            # right end; joints that share a limit share one line, dashed in their colours in turn
            if key in lim:
                any_limit = _draw_limits(ax, lim[key], colors) or any_limit
            units = sorted({("m" if t == "P" else "rad") + ["", "/s", "/s²", "/s³"][order] for t in types})
            ax.set_ylabel(f"{what} [{' or '.join(units)}]")
            ax.grid(True, alpha=0.3)
        # joint legend outside the data, above the first panel
        handles = [Line2D([], [], color=colors[j], label=labels[j]) for j in range(self.n)]
        if any_limit:
            handles.append(Line2D([], [], color="0.4", ls="--", lw=0.8, label="limit (its joints named at the right)"))
        axes[0].legend(handles=handles, loc="lower left", bbox_to_anchor=(0, 1.02), fontsize="small",
                       ncol=min(len(handles), 7), frameon=False)
        axes[-1].set_xlabel("time [s]")
        fig.suptitle(title or f"{self.name}: {self.duration:.3g} s")
        if path is not None:
            fig.savefig(path, dpi=110)
        return fig


def _limit_groups(lo, hi):
    """[(value, "max" | "min", [joints])]: the finite limits, joints with the same value together.

    >>> _limit_groups([-1.0, -1.0, -2.0], [1.0, 1.0, np.inf])
    [(-1.0, 'min', [0, 1]), (-2.0, 'min', [2]), (1.0, 'max', [0, 1])]
    """
    out: list = []
    for side, vals in (("min", lo), ("max", hi)):
        seen: dict = {}
        for j, v in enumerate(vals):
            if np.isfinite(v):
                seen.setdefault(float(v), []).append(j)
        out += [(v, side, js) for v, js in seen.items()]
    return out


def _draw_limits(ax, limits, colors) -> bool:
    """Draw the limits ``(lo, hi)`` on ``ax``, one line per value, named by its joints; True when
    any was drawn."""
    from matplotlib.transforms import blended_transform_factory

    groups = _limit_groups(*limits)
    if groups:  # room above the highest and below the lowest line for its label
        vals = [v for v, _, _ in groups] + [ax.dataLim.y0, ax.dataLim.y1]
        pad = 0.12 * (max(vals) - min(vals)) or 0.1
        ax.set_ylim(min(vals) - pad, max(vals) + pad)
    edge = blended_transform_factory(ax.transAxes, ax.transData)
    lo, hi = ax.get_ylim()
    last, level = None, 0
    for v, side, js in sorted(groups, key=lambda g: g[0]):
        m = len(js)
        for k, j in enumerate(js):
            # m joints on one line: dashes of 4 points in each joint's colour in turn
            ax.axhline(v, color=colors[j], lw=0.9, alpha=0.8, linestyle=(4 * k, (4, 4 * m - 4 if m > 1 else 4)))
        # labels of lines closer than a label's height step to the left, so none covers another
        level = level + 1 if last is not None and v - last < 0.05 * (hi - lo) else 0
        last = v
        names = ",".join(f"q{j + 1}" for j in js)
        ax.text(0.995 - 0.1 * (level % 4), v, f"{names} {side}", transform=edge, ha="right",
                va="bottom" if side == "max" else "top", fontsize=7, color=colors[js[0]] if m == 1 else "0.3",
                clip_on=True)
    return bool(groups)


def _limits_dict(limits, n):
    """Normalise plot/check limits into {key: (lower (n,), upper (n,))}."""
    if limits is None:
        return {}
    if hasattr(limits, "qlim"):
        limits = {"q": getattr(limits, "qlim")}
    out = {}
    for key, val in dict(limits).items():
        if val is None:
            continue
        if key not in ("q", "qd", "qdd", "qddd"):
            raise UnknownNameError(f"limits keys must be among 'q', 'qd', 'qdd', 'qddd', got {key!r}")
        a = np.asarray(val, dtype=float)
        if key == "q":
            if a.shape != (2, n):
                raise ShapeError(f"limits['q'] (qlim) must have shape (2, {n}), got {a.shape}")
            out[key] = (a[0], a[1])
        else:
            a = np.broadcast_to(a, (n,)) if a.ndim == 0 or a.shape == (n,) else None
            if a is None:
                raise ShapeError(f"limits[{key!r}] must be a scalar or shape ({n},), got {np.shape(val)}")
            out[key] = (-np.abs(a), np.abs(a))
    return out


def check_limits(traj, *, qlim=None, vmax=None, amax=None, robot=None, t=None, tol=1e-9):
    """Return the worst violation per joint and quantity of joint limits, as ``LimitViolation``s.

    ``qlim`` (2, n) position limits (default ``robot.qlim`` when a robot is given), ``vmax`` and
    ``amax`` (scalar or (n,)) velocity/acceleration limits (default ``robot.qdlim`` /
    ``robot.qddlim`` if the robot has them).  The trajectory is checked at ``t`` (default: 10x
    denser than ``traj.t``, at least 2001 samples).  An empty list means all limits hold.

    >>> import robodyn.trajectory as rt
    >>> tr = rt.quintic(0.0, 1.0, 1.0)
    >>> [(v.quantity, v.joint, round(v.value, 4), v.limit) for v in rt.check_limits(tr, vmax=1.5)]
    [('qd', 0, 1.875, 1.5)]
    """
    n = traj.n
    if robot is not None:
        if qlim is None and getattr(robot, "qlim", None) is not None:
            qlim = robot.qlim
        if vmax is None:
            vmax = getattr(robot, "qdlim", None)
        if amax is None:
            amax = getattr(robot, "qddlim", None)
    if t is None:
        t = np.linspace(0.0, traj.duration, max(2001, 10 * len(traj.t))) if traj.duration > 0 else np.zeros(1)
    q, qd, qdd = (np.reshape(a, (len(np.atleast_1d(t)), n)) for a in traj.evaluate(np.atleast_1d(t)))
    t = np.atleast_1d(t)
    found = []
    if qlim is not None:
        ql = np.asarray(qlim, dtype=float)
        if ql.shape != (2, n):
            raise ShapeError(f"qlim must have shape (2, {n}), got {ql.shape}")
        for j in range(n):
            over = np.maximum(ql[0, j] - q[:, j], q[:, j] - ql[1, j])
            k = int(np.argmax(over))
            if over[k] > tol:
                lim = ql[0, j] if q[k, j] < ql[0, j] else ql[1, j]
                found.append(LimitViolation("q", j, float(t[k]), float(q[k, j]), float(lim)))
    for key, data, lim in (("qd", qd, vmax), ("qdd", qdd, amax)):
        if lim is None:
            continue
        lim = _checks.positive("vmax" if key == "qd" else "amax", lim, n)
        for j in range(n):
            k = int(np.argmax(np.abs(data[:, j])))
            if abs(data[k, j]) > lim[j] * (1 + tol) + tol:
                found.append(LimitViolation(key, j, float(t[k]), float(abs(data[k, j])), float(lim[j])))
    return found
