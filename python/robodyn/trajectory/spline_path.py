"""Joint-space paths q(s) as piecewise cubics: the input of :func:`time_optimal`.

``spline_path(waypoints, s=None, bc_type="not-a-knot")`` is scipy's ``CubicSpline`` through the
waypoints (the same arguments give the same spline); a scipy ``CubicSpline`` or ``PPoly`` of
degree <= 3 and an existing :class:`~robodyn.trajectory.Trajectory` are accepted as paths too
(:func:`as_path`). A path must be C1: a corner (a jump of q'(s)) is refused, naming the waypoint,
or blended on request: ``blended_path(waypoints, max_deviation)`` (straight lines in joint space
with a parabolic blend at each corner, Kunz & Stilman 2012) and ``as_path(path, blend=...)``.

>>> import numpy as np, robodyn.trajectory as rt
>>> p = rt.spline_path([[0.0, 0.0], [1.0, 0.5], [0.5, 1.0]])
>>> p.domain, p.n, p(0.5).tolist()
((0.0, 1.0), 2, [1.0, 0.5])
"""
from __future__ import annotations

import numpy as np

from .. import _core
from ..errors import NonFiniteError, RangeError, ShapeError


class CornerError(RangeError):
    """A path that is not C1: q'(s) jumps at a waypoint (named in the message, 1-based).

    >>> import robodyn.trajectory as rt
    >>> from scipy.interpolate import PPoly
    >>> rt.as_path(PPoly([[1.0, -1.0], [0.0, 1.0]], [0.0, 1.0, 2.0]))
    Traceback (most recent call last):
    ...
    robodyn.trajectory.spline_path.CornerError: path: a corner at waypoint 2 (s = 1): q1' jumps from 1 to -1 (a time-optimal path must be C1; pass a spline through the waypoints, or blend=max_deviation to blend the corners of a piecewise-linear path)
    """


class SplinePath:
    """A piecewise-cubic joint path on [s_0, s_K]: ``breaks`` (K+1,), ``coef`` (K, n, 4) in
    ascending powers of (s - s_k); ``path(s, nu)`` evaluates q (nu=0), q' (1) or q'' (2).

    >>> import robodyn.trajectory as rt
    >>> p = rt.spline_path([[0.0], [2.0]])          # a straight line, q = 2 s
    >>> p(0.25).tolist(), p(0.25, 1).tolist(), p(0.25, 2).tolist()
    ([0.5], [2.0], [0.0])
    """

    def __init__(self, breaks, coef, waypoints=None):
        self.breaks = np.ascontiguousarray(breaks, dtype=float)
        self.coef = np.ascontiguousarray(coef, dtype=float)
        self.n = self.coef.shape[1]
        self.waypoints = waypoints
        self._pp = None  # scipy's PPoly of the same pieces, made at the first evaluation
        self._c2 = False  # True for the splines of spline_path (no corner to look for)

    @property
    def ppoly(self):
        """the path as a scipy ``PPoly`` (coefficients c[3 - p, k, j])"""
        if self._pp is None:
            from scipy.interpolate import PPoly

            self._pp = PPoly(self.coef.transpose(2, 0, 1)[::-1].copy(), self.breaks)
        return self._pp

    @property
    def domain(self):
        return float(self.breaks[0]), float(self.breaks[-1])

    def __call__(self, s, nu=0):
        return self.ppoly(s, nu)

    def __repr__(self):
        return f"SplinePath(n={self.n}, segments={len(self.breaks) - 1}, s in [{self.breaks[0]:.6g}, {self.breaks[-1]:.6g}])"


def spline_path(waypoints, s=None, bc_type="not-a-knot"):
    """The C2 cubic spline through ``waypoints`` ((m, n), rad or m) at path parameters ``s``
    ((m,), increasing; default ``linspace(0, 1, m)``), equal to
    ``scipy.interpolate.CubicSpline(s, waypoints, bc_type=bc_type)`` to rounding (~1e-15) and built
    in Rust (one tridiagonal solve per joint). ``bc_type``: 'not-a-knot', 'clamped' (q' = 0),
    'natural' (q'' = 0), 'periodic', or a pair (start, end) of those names (not 'periodic') or of
    ``(order, values)`` with order 1 (q') or 2 (q'') and one value per joint (or one for all).

    >>> import numpy as np, robodyn.trajectory as rt
    >>> from scipy.interpolate import CubicSpline
    >>> w = [[0.0, 1.0], [0.3, 0.2], [1.0, -0.5], [0.2, 0.1]]
    >>> bool(np.allclose(rt.spline_path(w)(0.3), CubicSpline(np.linspace(0, 1, 4), w)(0.3), atol=1e-15))
    True
    """
    w = np.asarray(waypoints, dtype=float)
    if w.ndim == 1:
        w = w[:, None]
    if w.ndim != 2 or w.shape[0] < 2:
        raise ShapeError(f"spline_path: waypoints must have shape (m, n) with m >= 2, got {np.shape(waypoints)}")
    m = w.shape[0]
    if s is None:
        # np.linspace(0, 1, m) to the last bit, without its overhead
        sv = np.arange(m) * (1.0 / (m - 1))
        sv[-1] = 1.0
    else:
        sv = np.asarray(s, dtype=float)
    if sv.shape != (m,):
        raise ShapeError(f"spline_path: s must have one value per waypoint ({m},), got {sv.shape}")
    try:
        return _spline(sv, w, bc_type, waypoints=w)
    except (RangeError, NonFiniteError):
        # the Rust spline checks values too; name the bad one as a person would
        if not np.all(np.isfinite(w)):
            k = int(np.flatnonzero(~np.isfinite(w.ravel()))[0])
            raise NonFiniteError(f"spline_path: waypoint {k // w.shape[1] + 1}, q{k % w.shape[1] + 1} is "
                                 f"{w.ravel()[k]} (values must be finite)") from None
        if not np.all(np.isfinite(sv)) or np.any(np.diff(sv) <= 0):
            raise RangeError(f"spline_path: s must be finite and increasing, got {sv.tolist()}") from None
        raise


#: the named end conditions: (order, value) or None for not-a-knot
_NAMED_ENDS = {"not-a-knot": None, "clamped": (1, 0.0), "natural": (2, 0.0)}


def _end(bc, n):
    """one end condition for the Rust spline: None (not-a-knot) or (order, values (n,))"""
    if isinstance(bc, str):
        if bc not in _NAMED_ENDS:
            raise RangeError(f"spline_path: bc_type end {bc!r} is not one of 'not-a-knot', 'clamped', 'natural' "
                             f"or (order, values) ('periodic' goes alone, for both ends)")
        bc = _NAMED_ENDS[bc]
        return None if bc is None else (bc[0], np.full(n, bc[1]))
    try:
        order, value = bc
    except (TypeError, ValueError):
        raise ShapeError(f"spline_path: a bc_type end must be a name or (order, values), got {bc!r}") from None
    if order not in (1, 2):
        raise RangeError(f"spline_path: the derivative order of a bc_type end must be 1 or 2, got {order!r}")
    v = np.asarray(value, dtype=float)
    if v.ndim == 0:
        v = np.full(n, float(v))
    if v.shape != (n,):
        raise ShapeError(f"spline_path: the bc_type end values must be one per joint ({n},) or one for all, got shape {v.shape}")
    return int(order), np.ascontiguousarray(v)


def _spline(sv, w, bc_type, waypoints=None):
    """the Rust spline through w (m, n) at sv (m,) as a SplinePath"""
    n = w.shape[1]
    if isinstance(bc_type, str) and bc_type == "periodic":
        ends, periodic = (None, None), True
    elif isinstance(bc_type, str):
        ends, periodic = (_end(bc_type, n), _end(bc_type, n)), False
    else:
        try:
            start, end = bc_type
        except (TypeError, ValueError):
            raise ShapeError(f"spline_path: bc_type must be a name or a pair (start, end), got {bc_type!r}") from None
        ends, periodic = (_end(start, n), _end(end, n)), False
    breaks, coef = _core._cubic_spline(sv, np.ascontiguousarray(w), n, ends[0], ends[1], periodic)
    p = SplinePath(breaks, coef, waypoints=waypoints)
    p._c2 = True  # finite and C2 by construction: as_path checks only its length
    return p


def _ascending(c):
    """scipy PPoly coefficients (k+1, K, n), k <= 3, as (K, n, 4) ascending powers"""
    c = np.asarray(c, dtype=float)
    if c.ndim == 2:
        c = c[:, :, None]
    if c.shape[0] > 4:
        raise RangeError(f"path: a piecewise polynomial of degree <= 3 is needed, got degree {c.shape[0] - 1}")
    out = np.zeros((c.shape[1], c.shape[2], 4))
    for p in range(c.shape[0]):
        out[:, :, p] = c[c.shape[0] - 1 - p]
    return out


def _from_trajectory(tr, samples=None):
    """a Trajectory q(t) as a path: the cubic spline through its samples, s = t / duration,
    with its end velocities"""
    if tr.duration <= 0:
        raise RangeError("path: the trajectory has zero duration")
    m = samples or max(201, len(tr.t))
    t = np.linspace(0.0, tr.duration, m)
    q, qd, _ = (np.reshape(a, (m, tr.n)) for a in tr.evaluate(t))
    s = t / tr.duration
    return _spline(s, q, ((1, qd[0] * tr.duration), (1, qd[-1] * tr.duration)))


def as_path(path, blend=None):
    """A :class:`SplinePath` from a SplinePath, a scipy ``CubicSpline``/``PPoly`` (degree <= 3,
    coefficients read) or a :class:`~robodyn.trajectory.Trajectory`; checked: finite, C1 (a corner
    raises :class:`CornerError` naming the waypoint), not of zero length.

    >>> import numpy as np, robodyn.trajectory as rt
    >>> from scipy.interpolate import make_interp_spline
    >>> rt.as_path(make_interp_spline([0, 0.5, 1], [[0.0], [1.0], [0.0]], k=1))
    Traceback (most recent call last):
    ...
    robodyn.trajectory.spline_path.CornerError: path: a corner at waypoint 2 (s = 0.5): q1' jumps from 2 to -2 (a time-optimal path must be C1; pass a spline through the waypoints, or blend=max_deviation to blend the corners of a piecewise-linear path)

    ``blend``: blend the corners of a piecewise-linear path (polyline through waypoints) within
    this joint-space distance of each corner, see :func:`blended_path`.
    """
    from scipy.interpolate import BSpline, PPoly

    from .core import Trajectory

    if isinstance(path, SplinePath):
        p = path
        if p._c2 and blend is None:
            _check_length(p)
            return p
    elif isinstance(path, PPoly):
        p = SplinePath(path.x, _ascending(path.c))
    elif isinstance(path, BSpline):
        # one joint at a time (from_spline takes scalar splines), the same breaks
        c = np.asarray(path.c, dtype=float).reshape(len(path.c), -1)
        pps = [PPoly.from_spline(BSpline(path.t, c[:, j], path.k)) for j in range(c.shape[1])]
        x, cc = pps[0].x, np.stack([q.c for q in pps], axis=-1)
        keep = np.flatnonzero(np.diff(x) > 0)  # the knots of a B-spline repeat at its ends
        return as_path(PPoly(cc[:, keep], np.append(x[keep], x[keep[-1] + 1])), blend=blend)
    elif isinstance(path, Trajectory):
        p = _from_trajectory(path)
    else:
        raise ShapeError(f"path: expected a SplinePath (rd.trajectory.spline_path), a scipy CubicSpline/PPoly or a "
                         f"Trajectory, got {type(path).__name__}")
    if blend is not None:
        try:
            _check(p)
        except CornerError:
            if np.abs(p.coef[:, :, 2:]).max() > 0:
                raise CornerError("path: blend= blends the corners of a piecewise-linear path (straight segments "
                                  "between waypoints); this path is curved between its corners") from None
            return blended_path(np.vstack([p.coef[:, :, 0], p(p.breaks[-1])[None]]), blend)
    _check(p)
    return p


def _unit_segments(w):
    """the waypoints without repeats, each segment's unit direction (m-1, n) and length (m-1,)"""
    keep = np.concatenate([[True], np.linalg.norm(np.diff(w, axis=0), axis=1) > 1e-12])
    w = w[keep]
    if len(w) < 2:
        raise RangeError("path: it has zero length (every waypoint is the same); there is nothing to time")
    d = np.diff(w, axis=0)
    length = np.linalg.norm(d, axis=1)
    return w, d / length[:, None], length


def blended_path(waypoints, max_deviation):
    """Straight lines in joint space between ``waypoints`` ((m, n)) with a parabolic blend at
    each corner that stays within ``max_deviation`` (joint-space distance, rad or m) of it: the
    path of Kunz & Stilman, "Time-optimal trajectory generation for path following with bounded
    acceleration and velocity", RSS 2012, with parabolic instead of circular blends (a parabola is
    a piece of the cubic path, so the parameterisation stays in Rust).

    At the corner q_i between unit directions y_in and y_out the blend starts l before q_i along
    the incoming line and ends l after it along the outgoing one:
    q(σ) = q_i - l y_in + y_in σ + (y_out - y_in) σ² / (4 l), σ in [0, 2 l], tangent to both
    lines (C1; q'' jumps at its ends). Its point nearest the corner is at σ = l, at the distance
    l |y_out - y_in| / 4 from it, so l = min(4 δ / |y_out - y_in|, half of each neighbouring
    segment) (Kunz & Stilman's limit, so blends never overlap). The path parameter s is the
    length along the lines (2 l across a blend); s in [0, total].

    >>> import numpy as np, robodyn.trajectory as rt
    >>> p = rt.blended_path([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], 0.05)
    >>> q = p(np.linspace(*p.domain, 2001))
    >>> round(float(np.linalg.norm(q - [1.0, 0.0], axis=1).min()), 6)   # the corner is missed by δ
    0.05
    >>> p(p.domain[1]).round(12).tolist()
    [1.0, 1.0]
    """
    w = np.asarray(waypoints, dtype=float)
    if w.ndim != 2 or w.shape[0] < 2:
        raise ShapeError(f"blended_path: waypoints must have shape (m, n) with m >= 2, got {np.shape(waypoints)}")
    if not np.all(np.isfinite(w)):
        k = int(np.flatnonzero(~np.isfinite(w.ravel()))[0])
        raise NonFiniteError(f"blended_path: waypoint {k // w.shape[1] + 1}, q{k % w.shape[1] + 1} is {w.ravel()[k]} (values must be finite)")
    d = float(max_deviation) if np.ndim(max_deviation) == 0 else np.nan
    if not (np.isfinite(d) and d > 0):
        raise RangeError(f"blended_path: max_deviation must be a finite distance > 0, got {max_deviation!r}")
    w, y, length = _unit_segments(w)
    m, n = len(w), w.shape[1]
    # each corner's blend half-length l (0: collinear, no blend)
    half = np.zeros(m)
    for i in range(1, m - 1):
        turn = np.linalg.norm(y[i] - y[i - 1])
        if turn > 1e-12:
            half[i] = min(4.0 * d / turn, length[i - 1] / 2, length[i] / 2)
    pieces = []  # (length, q at start, q' at start, q''/2)
    for i in range(m - 1):
        if i > 0 and half[i] > 0:
            l = half[i]
            pieces.append((2 * l, w[i] - l * y[i - 1], y[i - 1], (y[i] - y[i - 1]) / (4 * l)))
        a, b = w[i] + half[i] * y[i], length[i] - half[i] - half[i + 1]
        if b > 1e-12 * length[i]:
            pieces.append((b, a, y[i], np.zeros(n)))
    breaks = np.concatenate([[0.0], np.cumsum([p[0] for p in pieces])])
    coef = np.zeros((len(pieces), n, 4))
    for k, (_, q0, d1, d2) in enumerate(pieces):
        coef[k, :, 0], coef[k, :, 1], coef[k, :, 2] = q0, d1, d2
    return SplinePath(breaks, coef, waypoints=w)


def _check(p):
    if not (np.all(np.isfinite(p.coef)) and np.all(np.isfinite(p.breaks))):
        raise NonFiniteError("path: its coefficients must be finite, got NaN/inf")
    if np.any(np.diff(p.breaks) <= 0):
        raise RangeError("path: its breakpoints must be increasing")
    # C0 and C1 at every interior breakpoint: value and slope from the left against the right
    h = np.diff(p.breaks)[:-1, None]
    c = p.coef
    left_q = c[:-1, :, 0] + h * (c[:-1, :, 1] + h * (c[:-1, :, 2] + h * c[:-1, :, 3]))
    left_d = c[:-1, :, 1] + h * (2 * c[:-1, :, 2] + 3 * h * c[:-1, :, 3])
    scale_q = max(1.0, float(np.abs(c[:, :, 0]).max()))
    scale_d = max(1e-300, float(np.abs(c[:, :, 1]).max()))
    for k in range(len(h)):
        jq = np.abs(left_q[k] - c[k + 1, :, 0])
        jd = np.abs(left_d[k] - c[k + 1, :, 1])
        if jq.max() > 1e-9 * scale_q or jd.max() > 1e-6 * scale_d:
            j = int(np.argmax(jd if jd.max() > 1e-6 * scale_d else jq))
            what = (f"q{j + 1}' jumps from {left_d[k, j]:.6g} to {c[k + 1, j, 1]:.6g}" if jd.max() > 1e-6 * scale_d
                    else f"q{j + 1} jumps from {left_q[k, j]:.6g} to {c[k + 1, j, 0]:.6g}")
            raise CornerError(f"path: a corner at waypoint {k + 2} (s = {p.breaks[k + 1]:.6g}): {what} "
                              f"(a time-optimal path must be C1; pass a spline through the waypoints, or "
                              f"blend=max_deviation to blend the corners of a piecewise-linear path)")
    _check_length(p)


def _check_length(p):
    """zero length: every joint constant (q' = 0 everywhere)"""
    if not p.coef[:, :, 1:].any():
        raise RangeError("path: it has zero length (every joint stays where it is); there is nothing to time")
