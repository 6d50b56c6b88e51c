"""Teach and playback: a :class:`Program` is a list of taught :class:`Waypoint` s and how to move
between them, as on a playback robot's teach pendant.

Each waypoint says how the tool reaches it from the previous one:

- ``"ptp"``: point to point in joint space (every joint starts and stops together), with the
  program's ``profile`` — ``"quintic"`` or ``"trapezoidal"`` (LSPB) — under ``vmax``/``amax``,
  or ``"fastest"``: each run of consecutive PTP waypoints becomes one C2 spline through them
  (:func:`robodyn.trajectory.spline_path`), timed by TOPP-RA
  (:func:`robodyn.trajectory.time_optimal`) under the robot's joint speed limits (else
  ``vmax``), ``amax`` and, when the robot has dynamics and torque limits, its torque limits: the
  arm passes through the waypoints without stopping, as fast as those limits allow (where
  straight moves that stop at each waypoint, timed the same way, are faster — a spline
  overshoots where a joint turns back — those are played; the segment's name says which);
- ``"line"``: continuous path (CP), the tool on a straight line, orientation by SLERP;
- ``"arc"``: CP on the circle through the previous waypoint, this one and the next (this one is
  the via point; the next waypoint ends the arc).

:meth:`Program.motion` plans the whole program through :mod:`robodyn.trajectory` and samples it
(``t``, ``q``); ``save``/``load`` write and read a JSON file.

>>> import numpy as np, robodyn as rd
>>> from robodyn.viewer import Program
>>> robot = rd.models.puma560()
>>> prog = Program(robot.name)
>>> prog.record(robot.qz); prog.record(robot.qn, motion="ptp")
>>> m = prog.motion(robot)
>>> bool(np.allclose(m.q[-1], robot.qn)), float(m.t[0]), [kind for _, kind in m.segments]
(True, 0.0, ['ptp-quintic'])
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

MOTIONS = ("ptp", "line", "arc")
PROFILES = ("quintic", "trapezoidal", "fastest")
FORMAT = "robodyn-program/1"


@dataclass
class Waypoint:
    """A taught pose: joint values ``q`` [rad or m], how to reach it (``motion``), optional
    ``duration`` [s] of that move (None: as fast as the program's limits allow) and a ``name``.

    >>> from robodyn.viewer import Waypoint
    >>> Waypoint([0.1, 0.2], motion="line", duration=1.5, name="A")
    Waypoint(q=[0.1, 0.2], motion='line', duration=1.5, name='A')
    >>> Waypoint([0.1, 0.2], motion="jump")
    Traceback (most recent call last):
        ...
    ValueError: Waypoint: motion must be one of ('ptp', 'line', 'arc'), got 'jump'
    """

    q: list
    motion: str = "ptp"
    duration: float | None = None
    name: str = ""

    def __post_init__(self):
        q = np.asarray(self.q, dtype=float)
        if q.ndim != 1 or not np.all(np.isfinite(q)):
            raise ValueError(f"Waypoint: q must be a finite vector, got {self.q!r}")
        self.q = q.tolist()
        if self.motion not in MOTIONS:
            raise ValueError(f"Waypoint: motion must be one of {MOTIONS}, got {self.motion!r}")
        if self.duration is not None and not float(self.duration) > 0:
            raise ValueError(f"Waypoint: duration must be > 0 s, got {self.duration!r}")


@dataclass
class Motion:
    """A sampled motion: times ``t`` (N,) [s], joints ``q`` (N, n), and ``segments``: the
    (start time, motion name) of each move. Duck-typed like a Trajectory for the viewer (and
    for :func:`robodyn.trajectory.check_collisions`: ``duration``, ``evaluate``).

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.viewer import Program
    >>> r = rd.models.planar2r()
    >>> prog = Program(r.name); prog.record(r.qz); prog.record(r.qr, duration=2.0)
    >>> m = prog.motion(r)  # sampled at the program's 50 Hz
    >>> m.q.shape, m.duration, m.segments
    ((101, 2), 2.0, [(0.0, 'ptp-quintic')])
    """

    t: np.ndarray
    q: np.ndarray
    segments: list = field(default_factory=list)
    #: set by the viewer: the first collision on the way (robodyn.trajectory.CollisionHit) or None
    collision: object = None

    @property
    def duration(self) -> float:
        return float(self.t[-1]) if len(self.t) else 0.0

    def evaluate(self, t):
        """(q,) at times ``t`` (m,), linear between the samples, as the viewer plays it (so
        :func:`robodyn.trajectory.check_collisions` checks what is shown)."""
        t = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), self.t[0], self.t[-1])
        return (np.column_stack([np.interp(t, self.t, self.q[:, j]) for j in range(self.q.shape[1])]),)


@dataclass
class Program:
    """A taught program for the robot named ``robot``.

    ``profile`` ("quintic", "trapezoidal" or "fastest") shapes the PTP moves; ``vmax`` [rad/s or
    m/s per joint] and ``amax`` limit them ("fastest" takes the robot's own speed limits where
    its model has them, and its torque limits; it ignores waypoint durations); ``cp_speed`` [m/s], ``cp_accel`` [m/s^2], ``cp_wmax``
    [rad/s] limit the CP moves; ``rate`` [Hz] is the sampling of :meth:`motion`.

    >>> import numpy as np, pathlib, tempfile, robodyn as rd
    >>> from robodyn.viewer import Program
    >>> r = rd.models.puma560()
    >>> q1, q2 = np.array([0.0, 0.8, -0.8, 0.0, 0.5, 0.0]), np.array([0.3, 0.8, -0.8, 0.0, 0.5, 0.0])  # rad
    >>> prog = Program(r.name); prog.record(q1); prog.record(q2, motion="line")
    >>> m = prog.motion(r)  # the tool on a straight line at <= 0.25 m/s
    >>> p = r.fk(m.q)[:, :3, 3]
    >>> off_line = np.linalg.norm(np.cross(p - p[0], p[-1] - p[0]), axis=1) / np.linalg.norm(p[-1] - p[0])
    >>> m.segments, bool(off_line.max() < 1e-9), bool(np.allclose(m.q[-1], q2))  # m from the line
    ([(0.0, 'line')], True, True)
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     back = Program.load(prog.save(pathlib.Path(tmp) / "prog.json"))
    >>> [w.name for w in back.waypoints], back.waypoints[1].motion
    (['P1', 'P2'], 'line')
    """

    robot: str = "robot"
    waypoints: list = field(default_factory=list)
    profile: str = "quintic"
    vmax: float = 1.0
    amax: float = 2.0
    cp_speed: float = 0.25
    cp_accel: float = 0.5
    cp_wmax: float = 1.0
    rate: float = 50.0

    def __post_init__(self):
        if self.profile not in PROFILES:
            raise ValueError(f"Program: profile must be one of {PROFILES}, got {self.profile!r}")
        self.waypoints = [w if isinstance(w, Waypoint) else Waypoint(**w) for w in self.waypoints]

    def __len__(self) -> int:
        return len(self.waypoints)

    # --- editing -----------------------------------------------------------------------
    def record(self, q, motion: str = "ptp", duration=None, name: str = "") -> None:
        """Append the pose ``q`` as a waypoint (named P1, P2, ... unless ``name`` is given)."""
        self.waypoints.append(Waypoint(q, motion, duration, name or f"P{len(self.waypoints) + 1}"))

    def edit(self, index: int, **changes) -> None:
        """Change waypoint ``index`` (``q=``, ``motion=``, ``duration=``, ``name=``)."""
        w = self.waypoints[self._index(index)]
        self.waypoints[self._index(index)] = Waypoint(**{**asdict(w), **changes})

    def delete(self, index: int) -> None:
        """Remove waypoint ``index``."""
        del self.waypoints[self._index(index)]

    def _index(self, index: int) -> int:
        if not -len(self) <= index < len(self):
            raise IndexError(f"Program: no waypoint {index} (the program has {len(self)})")
        return index % len(self)

    # --- files -------------------------------------------------------------------------
    def to_dict(self) -> dict:
        return {"format": FORMAT, **asdict(self)}

    def save(self, path) -> Path:
        """Write the program as JSON; returns the path."""
        path = Path(path)
        path.write_text(json.dumps(self.to_dict(), indent=1))
        return path

    @classmethod
    def load(cls, path) -> "Program":
        """Read a program written by :meth:`save` (ValueError on a malformed file)."""
        try:
            data = json.loads(Path(path).read_text())
        except (OSError, json.JSONDecodeError) as e:
            raise ValueError(f"Program.load: cannot read {path}: {e}") from None
        if not isinstance(data, dict) or data.pop("format", None) != FORMAT:
            raise ValueError(f"Program.load: {path} is not a {FORMAT} file")
        try:
            return cls(**data)
        except TypeError as e:
            raise ValueError(f"Program.load: {path}: {e}") from None

    # --- playback ----------------------------------------------------------------------
    def motion(self, robot) -> Motion:
        """Plan and sample the whole program on ``robot`` (needs at least two waypoints)."""
        if len(self) < 2:
            raise ValueError(f"Program.motion: need at least 2 waypoints, the program has {len(self)}")
        for k, w in enumerate(self.waypoints):
            if len(w.q) != robot.n:
                raise ValueError(f"Program.motion: waypoint {k + 1} has {len(w.q)} joints, the robot {robot.n}")
        ts, qs, segs, t0 = [np.zeros(1)], [np.asarray(self.waypoints[0].q)[None]], [], 0.0
        k = 1
        while k < len(self):
            w = self.waypoints[k]
            q_start = qs[-1][-1]
            if w.motion == "arc":
                if k + 1 >= len(self):
                    raise ValueError(f"Program.motion: waypoint {k + 1} is an arc's via point but no waypoint ends the arc")
                t, q = self._arc(robot, q_start, w, self.waypoints[k + 1])
                k += 2
            elif w.motion == "line":
                t, q = self._line(robot, q_start, w)
                k += 1
            elif self.profile == "fastest":
                run = self._ptp_run(k)
                t, q, how = self._fastest(robot, [q_start, *(self.waypoints[j].q for j in run)])
                segs.append((t0, f"ptp-fastest ({how})"))
                ts.append(t0 + t[1:])
                qs.append(q[1:])
                t0 += float(t[-1])
                k = run[-1] + 1
                continue
            else:
                t, q = self._ptp(q_start, w)
                k += 1
            segs.append((t0, w.motion if w.motion != "ptp" else f"ptp-{self.profile}"))
            ts.append(t0 + t[1:])
            qs.append(q[1:])
            t0 += float(t[-1])
        return Motion(np.concatenate(ts), np.vstack(qs), segs)

    def _samples(self, duration):
        return max(2, int(np.ceil(duration * self.rate)) + 1)

    def _ptp(self, q0, w):
        from .. import trajectory as rt

        kw = {"vmax": self.vmax, "amax": self.amax} if w.duration is None else {"duration": w.duration}
        if np.allclose(w.q, q0):
            return np.array([0.0, 1e-3]), np.vstack([q0, q0])
        # a joint that moves by round-off only (a taught pose copied through arithmetic) stays
        w = Waypoint(np.where(np.abs(np.subtract(w.q, q0)) < 1e-9, q0, w.q), w.motion, w.duration, w.name)
        dur = rt.ptp(q0, w.q, profile=self.profile, **kw).duration
        # the same plan, sampled at the program's rate
        tr = rt.ptp(q0, w.q, profile=self.profile, t=self._samples(dur), **kw)
        return tr.t, np.asarray(tr.q).reshape(len(tr.t), -1)

    def _ptp_run(self, k):
        """the indices of the consecutive PTP waypoints from ``k`` on (one fastest spline)"""
        run = [k]
        while run[-1] + 1 < len(self) and self.waypoints[run[-1] + 1].motion == "ptp":
            run.append(run[-1] + 1)
        return run

    def fastest_limits(self, robot) -> dict:
        """The limits the "fastest" profile times a run with: ``vlim`` (the robot's joint speed
        limits where its model has them, else ``vmax``), ``alim`` (``amax``) and ``tau_limits``
        (the robot's torque limits when it has dynamics and finite limits, else absent).

        >>> import robodyn as rd
        >>> from robodyn.viewer import Program
        >>> lim = Program("panda").fastest_limits(rd.models.panda())
        >>> lim["vlim"].tolist()[:5], lim["tau_limits"].tolist()[4]   # Franka's data sheet
        ([2.175, 2.175, 2.175, 2.175, 2.61], 12.0)
        >>> sorted(Program("puma").fastest_limits(rd.models.puma560()))  # no speed or torque limits in the model
        ['alim', 'vlim']
        """
        n = robot.n
        v = robot.vmax
        lim = {"vlim": np.where(np.isfinite(v) & (v > 0), v, self.vmax),
               "alim": np.broadcast_to(np.asarray(self.amax, dtype=float), (n,)).copy()}
        tau = robot.taumax
        has_dynamics = bool(np.any(robot.masses > 0))
        if has_dynamics and np.all(np.isfinite(tau)) and np.all(tau > 0):
            lim["tau_limits"] = tau
        return lim

    def _fastest(self, robot, qs):
        """TOPP-RA through ``qs`` (consecutive repeats dropped), sampled at the rate: the faster of
        one spline through them all and straight moves that stop at each (a spline overshoots
        where a joint turns back, so through is not always faster); (t, q, how)"""
        w = [np.asarray(qs[0], dtype=float)]
        for q in qs[1:]:
            if not np.allclose(q, w[-1]):
                w.append(np.asarray(q, dtype=float))
        if len(w) < 2:
            return np.array([0.0, 1e-3]), np.vstack([w[0], w[0]]), "through"
        lim = self.fastest_limits(robot)
        through = [self._time_optimal(robot, np.array(w), lim)]
        stops = [self._time_optimal(robot, np.array(pair), lim) for pair in zip(w[:-1], w[1:])]
        if len(w) > 2 and sum(tr.duration for tr in stops) < through[0].duration:
            parts, how = stops, "stop at each"
        else:
            parts, how = through, "through"
        ts, qs_out, t0 = [np.zeros(1)], [w[0][None]], 0.0
        for tr in parts:
            tr = tr.resample(np.linspace(0.0, tr.duration, self._samples(tr.duration)))
            ts.append(t0 + tr.t[1:])
            qs_out.append(np.asarray(tr.q).reshape(len(tr.t), -1)[1:])
            t0 += tr.duration
        return np.concatenate(ts), np.vstack(qs_out), how

    @staticmethod
    def _time_optimal(robot, w, lim):
        """TOPP-RA along the C2 spline through waypoints ``w`` (m, n), knots spaced by the
        joint-space distance between them (chord length: less overshoot than equal spacing)"""
        from .. import trajectory as rt

        chord = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(w, axis=0), axis=1))])
        return rt.time_optimal(rt.spline_path(w, s=chord / chord[-1]), robot, **lim)

    def durations(self, robot) -> dict:
        """The program's duration [s] with each PTP profile, e.g. ``{"quintic": 4.2,
        "trapezoidal": 3.1, "fastest": 1.7}`` (the profile in use is unchanged)."""
        out = {}
        keep = self.profile
        try:
            for p in PROFILES:
                self.profile = p
                out[p] = self.motion(robot).duration
        finally:
            self.profile = keep
        return out

    def _cp_limits(self, w):
        if w.duration is not None:
            return {"duration": w.duration}
        return {"vmax": self.cp_speed, "amax": self.cp_accel, "wmax": self.cp_wmax, "dwmax": 2 * self.cp_wmax}

    def _to_joints(self, robot, path, q0):
        from .. import trajectory as rt
        from ..mechanism.classification import task_space_mask

        # the rows of the pose the arm can follow (all six for a spatial arm)
        tr = rt.cartesian_to_joint(robot, path, q0, rate=self.rate, mask=task_space_mask(robot))
        return tr.t, np.asarray(tr.q)

    def _line(self, robot, q0, w):
        from .. import trajectory as rt

        path = rt.line(robot.fk(q0), robot.fk(w.q), **self._cp_limits(w))
        return self._to_joints(robot, path, q0)

    def _arc(self, robot, q0, via, end):
        from .. import trajectory as rt

        path = rt.arc(robot.fk(q0), robot.fk(via.q)[:3, 3], robot.fk(end.q), **self._cp_limits(end))
        return self._to_joints(robot, path, q0)
