"""Cartesian (CP) paths: straight lines with SLERP orientation, circular arcs, chains, and their
conversion to joint space through inverse kinematics.

A path segment is a geometric curve p(sigma), R(sigma), sigma in [0, 1], timed by a unit motion
law sigma(t) (trapezoidal or quintic, [SSVO] Sec. 4.3-4.4).  Orientation follows the SLERP
geodesic between the end rotations (unit quaternions, Shoemake 1985): R(sigma) =
R0 exp(sigma theta [u]x), so the angular velocity is omega = theta sigma' R0 u (base frame).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import IKError, NonFiniteError, RangeError, ShapeError, SingularError, UnknownNameError
from . import _checks
from . import _laws as L
from . import profiles as P
from ..spatial import slerp
from .core import Trajectory, check_limits, time_vector


# ----------------------------------------------------------------------------- rotations
def rpy2r(roll, pitch, yaw):
    """Rotation Rz(yaw) Ry(pitch) Rx(roll) (roll-pitch-yaw about fixed x, y, z; RTB 'zyx' order).

    >>> import numpy as np
    >>> np.allclose(rpy2r(0, 0, np.pi / 2) @ [1, 0, 0], [0, 1, 0])
    True
    """
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def r2rpy(R):
    """Inverse of :func:`rpy2r`: (roll, pitch, yaw) [rad] of a rotation matrix (3, 3).

    >>> import robodyn.trajectory as rt
    >>> [round(a, 12) for a in rt.r2rpy(rt.rpy2r(0.1, -0.2, 0.3))]
    [0.1, -0.2, 0.3]
    """
    R = np.asarray(R, dtype=float)
    return (math.atan2(R[2, 1], R[2, 2]), math.atan2(-R[2, 0], math.hypot(R[2, 1], R[2, 2])),
            math.atan2(R[1, 0], R[0, 0]))


def pose_xyzrpy(x, y, z, roll, pitch, yaw):
    """4x4 pose from a position x, y, z [m] and roll-pitch-yaw angles [rad] (see :func:`rpy2r`).

    >>> import robodyn.trajectory as rt
    >>> T = rt.pose_xyzrpy(0.5, 0.0, 0.2, 0.0, 0.0, 0.0)
    >>> T.shape, T[:3, 3].tolist()
    ((4, 4), [0.5, 0.0, 0.2])
    """
    T = np.eye(4)
    T[:3, :3] = rpy2r(roll, pitch, yaw)
    T[:3, 3] = (x, y, z)
    return T


def r2q(R):
    """Unit quaternion (w, x, y, z), w >= 0, of a rotation matrix (3, 3) (Shepperd's method).

    >>> import numpy as np, robodyn.trajectory as rt
    >>> rt.r2q(rt.rpy2r(0.0, 0.0, np.pi / 2)).round(6).tolist()      # 90 deg about z
    [0.707107, 0.0, 0.0, 0.707107]
    """
    R = np.asarray(R, dtype=float)
    tr = np.trace(R)
    d = np.array([tr, R[0, 0], R[1, 1], R[2, 2]])
    k = int(np.argmax(d))
    if k == 0:
        w = math.sqrt(max(1 + tr, 0.0)) / 2
        q = [w, (R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w)]
    else:
        i, j, l = [(0, 1, 2), (1, 2, 0), (2, 0, 1)][k - 1]
        s = math.sqrt(max(1 + R[i, i] - R[j, j] - R[l, l], 0.0)) * 2
        v = [0.0, 0.0, 0.0]
        v[i] = s / 4
        v[j] = (R[j, i] + R[i, j]) / s
        v[l] = (R[l, i] + R[i, l]) / s
        q = [(R[l, j] - R[j, l]) / s] + v
    q = np.array(q)
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def q2r(q):
    """Rotation matrices of unit quaternions (w, x, y, z); q shape (4,) -> (3, 3), (N, 4) -> (N, 3, 3).

    >>> import numpy as np, robodyn.trajectory as rt
    >>> R = rt.rpy2r(0.3, 0.2, 0.1)
    >>> bool(np.allclose(rt.q2r(rt.r2q(R)), R)), rt.q2r(np.tile([1.0, 0, 0, 0], (5, 1))).shape
    (True, (5, 3, 3))
    """
    q = np.asarray(q, dtype=float)
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)


def rot_log(R):
    """Rotation vector theta*u (axis-angle) of a rotation matrix, via its quaternion (robust near pi)."""
    q = r2q(R)
    v = q[1:]
    sv = np.linalg.norm(v)
    if sv < 1e-15:
        return np.zeros(3)
    theta = 2 * math.atan2(sv, q[0])
    return v / sv * theta


# ----------------------------------------------------------------------------- segments
class _Segment:
    """Geometry p(sigma), R(sigma) of one path segment plus its unit timing law."""

    kind = "segment"

    def __init__(self, T0, T1):
        self.T0, self.T1 = T0, T1
        self.q0, self.q1 = r2q(T0[:3, :3]), r2q(T1[:3, :3])
        if np.dot(self.q0, self.q1) < 0:
            self.q1 = -self.q1
        # rotation vector of R0^T R1 (body frame of R0) and its base-frame axis
        rv = rot_log(T0[:3, :3].T @ T1[:3, :3])
        self.theta = float(np.linalg.norm(rv))
        self.w_axis = T0[:3, :3] @ (rv / self.theta) if self.theta > 0 else np.zeros(3)
        self.law = None
        self.t0 = 0.0

    def rotation(self, s):
        return q2r(slerp(self.q0, self.q1, s))

    def curve(self, s):  # pragma: no cover - abstract
        raise NotImplementedError

    def evaluate(self, t):
        """Pose (N,4,4), twist (N,6) [v; omega] and its derivative (N,6) at segment-local times."""
        s, sd, sdd, _ = self.law.eval(t)
        p, dp, ddp = self.curve(s)
        T = np.zeros(s.shape + (4, 4))
        T[..., :3, :3] = self.rotation(s)
        T[..., :3, 3] = p
        T[..., 3, 3] = 1.0
        # chain rule: v = p' sigma', a = p'' sigma'^2 + p' sigma''; omega = theta sigma' u
        v = dp * sd[..., None]
        a = ddp * sd[..., None] ** 2 + dp * sdd[..., None]
        w = self.theta * sd[..., None] * self.w_axis
        dw = self.theta * sdd[..., None] * self.w_axis
        return T, np.concatenate([v, w], -1), np.concatenate([a, dw], -1)


class _Line(_Segment):
    kind = "line"

    def __init__(self, T0, T1):
        super().__init__(T0, T1)
        self.p0, self.d = T0[:3, 3], T1[:3, 3] - T0[:3, 3]
        self.length = float(np.linalg.norm(self.d))
        self.radius = math.inf

    def curve(self, s):
        s = np.asarray(s)[..., None]
        p = self.p0 + s * self.d
        return p, np.broadcast_to(self.d, p.shape), np.zeros_like(p)


class _Arc(_Segment):
    kind = "arc"

    def __init__(self, T0, p_mid, T1):
        super().__init__(T0, T1)
        p0, pm, p1 = T0[:3, 3], np.asarray(p_mid, float), T1[:3, 3]
        u, v = pm - p0, p1 - p0
        w = np.cross(u, v)
        ww = float(w @ w)
        scale = max(u @ u, v @ v, 1e-300)
        if ww <= 1e-18 * scale**2:
            raise SingularError(f"arc: the three points are collinear or coincide, no circle passes through "
                             f"p0={p0.tolist()}, p_mid={pm.tolist()}, p1={p1.tolist()}")
        # circumcentre of the triangle p0, pm, p1
        self.center = p0 + ((u @ u) * np.cross(v, w) + (v @ v) * np.cross(w, u)) / (2 * ww)
        self.radius = float(np.linalg.norm(p0 - self.center))
        self.e1 = (p0 - self.center) / self.radius
        self.normal = w / math.sqrt(ww)
        self.e2 = np.cross(self.normal, self.e1)
        # angle swept from p0 to p1 counter-clockwise about the normal (passes p_mid first)
        d1 = p1 - self.center
        self.phi = math.atan2(d1 @ self.e2, d1 @ self.e1) % (2 * math.pi)
        self.length = self.radius * self.phi

    def curve(self, s):
        a = self.phi * np.asarray(s)[..., None]
        c, sn = np.cos(a), np.sin(a)
        r, f = self.radius, self.phi
        p = self.center + r * (c * self.e1 + sn * self.e2)
        dp = r * f * (-sn * self.e1 + c * self.e2)
        ddp = -r * f**2 * (c * self.e1 + sn * self.e2)
        return p, dp, ddp


def _time_segment(seg, vmax, amax, wmax, dwmax, duration, law, name):
    """Attach the unit timing law sigma(t) to a segment, respecting the Cartesian limits."""
    prof = P._profile_name(law)
    if prof not in ("trapezoidal", "quintic", "cubic", "cycloidal", "quartic"):
        raise UnknownNameError(f"{name}: law must be 'trapezoidal' or 'quintic' (or cubic, cycloidal, quartic), got {law!r}")
    if seg.length == 0 and seg.theta == 0:
        raise RangeError(f"{name}: start and end poses coincide (no motion to time)")
    lims = {"vmax": vmax, "amax": amax, "wmax": wmax, "dwmax": dwmax}
    for k, v in lims.items():
        if v is not None:
            lims[k] = float(_checks.positive(k, v)[0])
    T = _checks.duration_value(duration)
    # unit-parameter limits: L sigma' <= vmax, theta sigma' <= wmax, and the same for accelerations
    V, A = [], []
    if seg.length > 0:
        if lims["vmax"] is not None:
            V.append(lims["vmax"] / seg.length)
        if lims["amax"] is not None:
            A.append(lims["amax"] / seg.length)
            if math.isfinite(seg.radius):
                # centripetal acceleration v^2 / r <= amax
                V.append(math.sqrt(lims["amax"] / seg.radius) / seg.length)
    if seg.theta > 0:
        if lims["wmax"] is not None:
            V.append(lims["wmax"] / seg.theta)
        if lims["dwmax"] is not None:
            A.append(lims["dwmax"] / seg.theta)
    V = min(V) if V else None
    A = min(A) if A else None
    if T is None:
        if V is None or (A is None and prof in ("trapezoidal", "quartic")):
            raise RangeError(f"{name}: give a duration or speed and acceleration limits "
                             "(vmax/amax for translation, wmax/dwmax for rotation)")
        T = P._min_time(prof, 1.0, V, A, None)
    elif V is not None or A is not None:
        T_min = P._min_time(prof, 1.0, V, A, None) if (V is not None and A is not None) or \
            prof not in ("trapezoidal", "quartic") else 0.0
        if T < T_min * (1 - 1e-12):
            raise RangeError(f"{name}: duration {T:.6g} s is shorter than the minimum {T_min:.6g} s "
                             "allowed by the Cartesian limits")
    if prof in ("trapezoidal", "quartic") and not (V is not None and A is not None):
        V = A = None
    seg.law = P._law(prof, 0.0, 1.0, T, V, A, None, name)
    return seg


class CartesianPath:
    """A timed Cartesian path: a chain of line/arc segments, each with its own timing law.

    ``evaluate(t)`` -> (poses (N,4,4), twist (N,6) = [v; omega] in the base frame, its time
    derivative (N,6)); ``t``, ``poses``, ``positions`` are the samples; ``+`` chains paths.

    >>> import numpy as np, robodyn.trajectory as rt
    >>> T0 = np.eye(4); T1 = rt.pose_xyzrpy(0.3, 0, 0, 0, 0, np.pi / 2)
    >>> path = rt.line(T0, T1, vmax=0.5, amax=1.0, wmax=2.0, dwmax=4.0)
    >>> round(path.duration, 6)
    1.285398
    >>> np.allclose(path.evaluate(path.duration)[0], T1)
    True
    """

    def __init__(self, segments, t=None, name="path"):
        self.segments = list(segments)
        start = 0.0
        for seg in self.segments:
            seg.t0 = start
            start += seg.law.duration
        self.duration = start
        self.name = name
        self.t = time_vector(self.duration, t)

    def __repr__(self):
        kinds = "+".join(s.kind for s in self.segments)
        return f"CartesianPath({kinds}, duration={self.duration:.6g} s, samples={len(self.t)})"

    def __add__(self, other):
        return chain([self, other])

    @property
    def start(self):
        return self.segments[0].T0

    @property
    def end(self):
        return self.segments[-1].T1

    def evaluate(self, t):
        """Pose, twist [v; omega] and twist derivative at time(s) t [s] (scalar -> (4,4), (6,), (6,)).

        Before 0 the path holds its start pose, after the end its end pose, at rest.

        >>> import numpy as np, robodyn.trajectory as rt
        >>> path = rt.line(np.eye(4), rt.pose_xyzrpy(0.3, 0, 0, 0, 0, 0), duration=1.0)
        >>> T, tw, dtw = path.evaluate(2.0)
        >>> T[:3, 3].round(12).tolist(), tw.tolist()
        ([0.3, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        """
        tv = np.asarray(t, dtype=float)
        if not np.all(np.isfinite(tv)):
            raise NonFiniteError("evaluate: t must be finite, got NaN/inf")
        raw = np.atleast_1d(tv).ravel()
        flat = np.clip(raw, 0.0, self.duration)
        starts = np.array([s.t0 for s in self.segments])
        k = np.clip(np.searchsorted(starts, flat, side="right") - 1, 0, len(self.segments) - 1)
        T = np.zeros((flat.size, 4, 4))
        tw = np.zeros((flat.size, 6))
        dtw = np.zeros((flat.size, 6))
        for i, seg in enumerate(self.segments):
            sel = k == i
            if np.any(sel):
                T[sel], tw[sel], dtw[sel] = seg.evaluate(flat[sel] - seg.t0)
        # at rest outside [0, duration]
        out = (raw < 0.0) | (raw > self.duration)
        tw[out], dtw[out] = 0.0, 0.0
        shape = np.shape(tv)
        return T.reshape(shape + (4, 4)), tw.reshape(shape + (6,)), dtw.reshape(shape + (6,))

    @property
    def poses(self):
        return self.evaluate(self.t)[0]

    @property
    def positions(self):
        return self.poses[:, :3, 3]

    def sample(self, rate):
        """Copy with samples at ``rate`` Hz (plus the end time)."""
        return self.resample(_checks.sample_times(self.duration, rate))

    def resample(self, t):
        return CartesianPath(self.segments, t, self.name)

    def plot(self, path=None, *, title=None, frames=5):
        """3D tool path (with ``frames`` orientation triads) and speed plots; returns the Figure.

        The figure is a pyplot figure (``plt.show()`` shows it; the backend is left as it is);
        ``path`` saves it as well.
        """
        import matplotlib.pyplot as plt

        T, tw, _ = self.evaluate(self.t)
        # the 3D panel and the speed panels in their own sub-figures: the 3D axis labels (z [m])
        # stick out of their axes, where a shared layout would put the speed panels' labels
        fig = plt.figure(figsize=(11.5, 4.8), layout="constrained")
        left, right = fig.subfigures(1, 2, width_ratios=[1.1, 1.0], wspace=0.06)
        ax = left.add_subplot(projection="3d")
        p = T[:, :3, 3]
        ax.plot(p[:, 0], p[:, 1], p[:, 2], "k-", lw=1.5, label="tool path")
        span = max(float(np.ptp(p, axis=0).max()), 1e-3)
        for i in np.linspace(0, len(self.t) - 1, max(frames, 2)).astype(int):
            for c, col in enumerate("rgb"):
                d = T[i, :3, c] * 0.15 * span
                ax.plot([p[i, 0], p[i, 0] + d[0]], [p[i, 1], p[i, 1] + d[1]], [p[i, 2], p[i, 2] + d[2]], col, lw=1)
        # equal scale on the three axes so the path and triads are not distorted
        mid = 0.5 * (p.max(axis=0) + p.min(axis=0))
        half = 0.6 * span
        ax.set_xlim(mid[0] - half, mid[0] + half), ax.set_ylim(mid[1] - half, mid[1] + half)
        ax.set_zlim(mid[2] - half, mid[2] + half)
        ax.set_xlabel("x [m]", labelpad=8), ax.set_ylabel("y [m]", labelpad=8), ax.set_zlabel("z [m]", labelpad=8)
        ax.set_box_aspect(None, zoom=0.85)  # room inside the sub-figure for the axis labels
        from matplotlib.ticker import MaxNLocator

        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):  # few ticks: the labels of a short axis stay apart
            axis.set_major_locator(MaxNLocator(5))
        ax.set_title("tool path (x red, y green, z blue)")
        ax2, ax3 = right.subplots(2, 1, sharex=True)
        ax2.plot(self.t, np.linalg.norm(tw[:, :3], axis=1))
        ax2.set_ylabel("speed [m/s]"), ax2.grid(True, alpha=0.3)
        ax3.plot(self.t, np.linalg.norm(tw[:, 3:], axis=1), color="C1")
        ax3.set_ylabel("angular speed [rad/s]"), ax3.set_xlabel("time [s]"), ax3.grid(True, alpha=0.3)
        fig.suptitle(title or f"{self!r}")
        if path is not None:
            fig.savefig(path, dpi=110)
        return fig


def line(T0, T1, *, vmax=None, amax=None, wmax=None, dwmax=None, duration=None, law="trapezoidal", t=None):
    """Straight-line path between two poses, orientation by SLERP, timed by ``law``.

    ``vmax``/``amax`` bound the linear speed/acceleration (m/s, m/s^2), ``wmax``/``dwmax`` the
    angular ones (rad/s, rad/s^2); the slower of translation and rotation sets the time
    ([SSVO] Sec. 4.4).  ``law`` is 'trapezoidal' (needs both speed and acceleration limits, or
    a duration) or 'quintic'.  See :class:`CartesianPath` for more.

    >>> import numpy as np, robodyn.trajectory as rt
    >>> path = rt.line(np.eye(4), rt.pose_xyzrpy(0.4, 0, 0, 0, 0, 0), vmax=0.2, amax=0.4)
    >>> round(path.duration, 6), path.positions.shape          # 0.5 s accelerating, 1.5 s cruise, ...
    (2.5, (201, 3))
    """
    T0, T1 = _checks.pose("T0", T0), _checks.pose("T1", T1)
    seg = _time_segment(_Line(T0, T1), vmax, amax, wmax, dwmax, duration, law, "line")
    return CartesianPath([seg], t, "line")


def arc(T0, p_mid, T1, *, vmax=None, amax=None, wmax=None, dwmax=None, duration=None, law="trapezoidal", t=None):
    """Circular arc from the position of ``T0`` through ``p_mid`` (3-vector or pose) to ``T1``.

    Orientation by SLERP from T0 to T1 along the arc parameter; ``amax`` also caps the speed so
    that the centripetal acceleration v^2/r stays below it (the tangential part is bounded
    separately, so their vector sum may reach sqrt(2) amax).

    >>> import numpy as np, robodyn.trajectory as rt
    >>> path = rt.arc(rt.pose_xyzrpy(1, 0, 0, 0, 0, 0), [0, 1, 0], rt.pose_xyzrpy(-1, 0, 0, 0, 0, 0), duration=2.0)
    >>> np.round(path.evaluate(1.0)[0][:3, 3], 12).tolist()
    [0.0, 1.0, 0.0]
    """
    T0, T1 = _checks.pose("T0", T0), _checks.pose("T1", T1)
    pm = np.asarray(p_mid, dtype=float)
    pm = _checks.pose("p_mid", pm)[:3, 3] if pm.shape == (4, 4) else _checks.matrix("p_mid", pm, (3,))
    seg = _time_segment(_Arc(T0, pm, T1), vmax, amax, wmax, dwmax, duration, law, "arc")
    return CartesianPath([seg], t, "arc")


def chain(paths, *, t=None, tol=1e-9):
    """Concatenate paths (each starting where the previous one ends, within ``tol``) into one.

    Each segment keeps its own timing law and stops at the junction (rest-to-rest), so the
    Cartesian velocity is continuous (zero) there.

    >>> import numpy as np, robodyn.trajectory as rt
    >>> A, B, C = (rt.pose_xyzrpy(x, 0, 0, 0, 0, 0) for x in (0, 0.1, 0.3))
    >>> p = rt.chain([rt.line(A, B, duration=1), rt.line(B, C, duration=2)])
    >>> p.duration, len(p.segments)
    (3.0, 2)
    """
    paths = list(paths)
    if not paths or not all(isinstance(p, CartesianPath) for p in paths):
        raise RangeError("chain: give a non-empty list of CartesianPath objects (from line/arc)")
    segs = []
    for i, p in enumerate(paths):
        if segs:
            gap = np.abs(segs[-1].T1 - p.start).max()
            if gap > tol:
                raise RangeError(f"chain: path {i} starts {gap:.3g} away from where path {i - 1} ends; "
                                 "consecutive paths must share their junction pose")
        segs.extend(p.segments)
    # copy segments so their start times belong to this chain only
    import copy
    return CartesianPath([copy.copy(s) for s in segs], t, "chain")


# ----------------------------------------------------------------------------- joint space
def pose_error(T, Td):
    """6-vector [pd - p [m]; rotation vector of Rd R^T [rad]] (base frame) from pose T to pose Td.

    >>> import numpy as np, robodyn.trajectory as rt
    >>> rt.pose_error(np.eye(4), rt.pose_xyzrpy(0.1, 0, 0, 0, 0, 0.2)).round(12).tolist()
    [0.1, 0.0, 0.0, 0.0, 0.0, 0.2]
    """
    return np.concatenate([Td[:3, 3] - T[:3, 3], rot_log(Td[:3, :3] @ T[:3, :3].T)])


def dls_ik(robot, Td, q0, *, mask=None, tol=1e-11, max_iter=200, damping=1e-4, max_dq=0.5):
    """Damped-least-squares IK using only ``robot.fk(q)`` and ``robot.jacobian(q)``.

    dq = J^T (J J^T + lambda^2 I)^-1 e ([SSVO] Sec. 3.7, eq. (3.59) with the damped inverse),
    seeded at ``q0`` (stays on the seed's solution branch).  Returns (q, success, error norm).

    >>> import numpy as np, robodyn as rd, robodyn.trajectory as rt
    >>> robot = rd.models.planar2r()
    >>> q, ok, err = rt.dls_ik(robot, robot.fk([0.3, 0.8]), [0.2, 0.7], mask=[1, 1, 1, 0, 0, 0])
    >>> ok, np.round(q, 9).tolist()
    (True, [0.3, 0.8])
    """
    q = np.array(q0, dtype=float)
    rows = _mask_rows(mask)
    err = math.inf
    for _ in range(max_iter):
        e = pose_error(np.asarray(robot.fk(q), dtype=float), Td)[rows]
        err = float(np.linalg.norm(e))
        if err < tol:
            return q, True, err
        J = np.asarray(robot.jacobian(q), dtype=float)[rows]
        dq = J.T @ np.linalg.solve(J @ J.T + damping**2 * np.eye(len(rows)), e)
        step = np.abs(dq).max()
        if step > max_dq:
            dq *= max_dq / step
        q = q + dq
    return q, False, err


def _mask_rows(mask):
    if mask is None:
        return np.arange(6)
    m = np.asarray(mask, dtype=float)
    if m.shape != (6,):
        raise ShapeError(f"mask must have 6 entries (x y z rx ry rz), got shape {m.shape}")
    return np.flatnonzero(m)


def _describe(T):
    r, p, y = r2rpy(T[:3, :3])
    return f"p=({T[0, 3]:.4g}, {T[1, 3]:.4g}, {T[2, 3]:.4g}) m, rpy=({r:.4g}, {p:.4g}, {y:.4g}) rad"


def cartesian_to_joint(robot, path, q0, *, t=None, rate=None, mask=None, ik=None, tol=1e-11,
                       max_step=0.2, min_sigma=1e-3, qlim=None, vmax=None, amax=None, check=None,
                       obstacles=None, safety=0.02, influence=0.1, q_near=None, path_tol=1e-4):
    """Convert a Cartesian path to a joint trajectory by IK, sample by sample.

    Each sample is solved seeded with the previous solution (the first with ``q0``), so the
    motion stays on one solution branch.  A ``ValueError`` naming the time and the pose is
    raised when the IK fails (pose outside the workspace), the Jacobian becomes near-singular
    (smallest singular value of the used rows < ``min_sigma``), or a joint would move more than
    ``max_step`` rad between samples (a jump) - the trajectory never jumps silently.

    ``ik``: None (``robot.ik(T, q0=...)`` if the robot has it, else the built-in damped least
    squares ``dls_ik``), ``"robot"`` or ``"dls"``.  ``mask`` (6 weights, x y z rx ry rz) selects
    the task rows for robots with fewer than 6 joints.  Samples: ``path.t``, or ``t`` / ``rate``.
    The joint trajectory interpolates the samples with a C2 cubic spline.

    Obstacles (``obstacles=scene``, a :class:`robodyn.collision.Scene`; the robot needs collision
    geometry): for a redundant arm every sample is solved from the previous one by the velocity
    damper QP of :func:`robodyn.collision.avoidance.ik_step` — the pose as an equality, every
    collision pair kept ``safety`` [m] apart (pairs within ``influence`` [m] are constrained) by
    the spare joints, which are otherwise drawn to ``q_near`` (default q0). An ``IKError`` naming
    the time and the pair is raised when the clearance cannot be kept, or when the tool leaves
    the path by more than ``path_tol`` (m, and rad for the orientation); ``traj.info`` holds
    ``clearance``, ``path_error`` and ``orientation_error`` per sample.

    Limits: with ``check=True`` (default when ``vmax``/``amax``/``qlim`` are given) the result is
    checked against ``qlim`` (default ``robot.qlim``), ``vmax`` and ``amax``; the violations are
    in ``traj.info['violations']`` (a list of :class:`LimitViolation`, empty when all hold).

    >>> import numpy as np, robodyn as rd, robodyn.trajectory as rt
    >>> robot = rd.models.puma560()
    >>> qa = np.array([0.0, 0.6, -0.4, 0.0, 0.7, 0.0])
    >>> T0 = robot.fk(qa)
    >>> T1 = T0.copy(); T1[:3, 3] += [0.05, 0.1, -0.1]
    >>> traj = rt.cartesian_to_joint(robot, rt.line(T0, T1, duration=2.0), qa)
    >>> traj.q.shape, bool(np.allclose(robot.fk(traj.q[-1]), T1, atol=1e-9))
    ((201, 6), True)
    """
    if not isinstance(path, CartesianPath):
        raise ShapeError(f"cartesian_to_joint: path must be a CartesianPath (from line/arc/chain), got {type(path).__name__}")
    q_prev = _checks.as_vector("q0", q0)
    n = q_prev.size
    rows = _mask_rows(mask)
    if mask is None and n < 6:
        raise RangeError(f"cartesian_to_joint: the robot has {n} < 6 joints; pass mask (6 weights x y z rx ry rz) "
                         "choosing at most n task coordinates")
    if len(rows) > n:
        raise RangeError(f"cartesian_to_joint: mask selects {len(rows)} task rows but the robot has only {n} joints")
    if ik is None:
        ik = "robot" if (hasattr(robot, "ik") and mask is None) else "dls"
    if ik not in ("robot", "dls"):
        raise UnknownNameError(f"cartesian_to_joint: ik must be None, 'robot' or 'dls', got {ik!r}")
    if rate is not None:
        ts = path.sample(rate).t
    elif t is not None:
        ts = time_vector(path.duration, t)
    else:
        ts = path.t
    poses = path.evaluate(ts)[0]
    if obstacles is not None:
        return _finish(robot, _avoiding(robot, ts, poses, q_prev, obstacles, safety, influence, q_near, path_tol, max_step),
                       path, qlim, vmax, amax, check)
    Q = np.zeros((len(ts), n))
    worst = 0.0
    for k, (tk, Td) in enumerate(zip(ts, poses)):
        q, ok, err = None, False, math.inf
        if ik == "robot":
            try:
                sol = robot.ik(Td, q0=q_prev)
                if getattr(sol, "success", False):
                    cand = np.asarray(sol.q, dtype=float)
                    # polish to tol and keep only if on the same branch as the previous sample
                    cand, ok, err = dls_ik(robot, Td, cand, mask=mask, tol=tol, max_iter=20)
                    if ok and np.abs(cand - q_prev).max() <= max_step:
                        q = cand
            except Exception:  # noqa: BLE001 - fall back to the seeded DLS below
                q = None
        if q is None:
            q, ok, err = dls_ik(robot, Td, q_prev, mask=mask, tol=tol)
        # failure: pose unreachable (or IK stuck next to a singularity)
        if not ok:
            raise IKError(f"cartesian_to_joint: IK failed at t={tk:.6g} s for pose {_describe(Td)} "
                             f"(residual {err:.3g}); the path leaves the workspace or crosses a singularity")
        J = np.asarray(robot.jacobian(q), dtype=float)[rows]
        sigma = np.linalg.svd(J, compute_uv=False)[-1]
        # near-singular Jacobian: joint rates would blow up
        if sigma < min_sigma:
            raise SingularError(f"cartesian_to_joint: near-singular Jacobian (smallest singular value {sigma:.3g} "
                             f"< min_sigma={min_sigma:g}) at t={tk:.6g} s, pose {_describe(Td)}")
        step = np.abs(q - q_prev).max() if k > 0 else 0.0
        if step > max_step:
            j = int(np.argmax(np.abs(q - q_prev)))
            raise SingularError(f"cartesian_to_joint: q{j + 1} jumps {step:.3g} rad or m (> max_step={max_step:g}) "
                             f"at t={tk:.6g} s, pose {_describe(Td)}; a singularity or branch change - "
                             "sample more densely (rate) or change the path")
        Q[k] = q
        q_prev = q
        worst = max(worst, err)
    traj = _from_samples(ts, Q, "cartesian")
    traj.info.update(ik_residual=worst, ik=ik)
    return _finish(robot, traj, path, qlim, vmax, amax, check)


def _avoiding(robot, ts, poses, q0, scene, safety, influence, q_near, path_tol, max_step):
    """the joint trajectory of the poses with obstacles avoided by the spare joints (the velocity
    damper QP, :func:`robodyn.collision.avoidance.track_poses`), checked: the tool on the path to
    ``path_tol``, every pair ``safety`` apart, no joint jumping more than ``max_step``"""
    from ..collision.avoidance import track_poses

    q_near = q0 if q_near is None else _checks.as_vector("q_near", q_near)
    Q, err, rot, clear = track_poses(robot, q0, poses, scene, safety=safety, influence=influence, q_near=q_near)
    Q, err, rot, clear = Q[1:], err[1:], rot[1:], clear[1:]
    k = int(np.argmax(np.maximum(err, rot)))
    if max(err[k], rot[k]) > path_tol:
        raise IKError(f"cartesian_to_joint: the tool leaves the path by {err[k]:.3g} m, {rot[k]:.3g} rad (> path_tol={path_tol:g}) "
                      f"at t={ts[k]:.6g} s, pose {_describe(poses[k])}: the pose and the clearance cannot both be kept")
    k = int(np.argmin(clear))
    if clear[k] < safety - 1e-9:
        d, (a, b) = robot.distances(Q[k], scene).closest()
        raise IKError(f"cartesian_to_joint: cannot keep the clearance: {a} - {b} at {d * 1e3:.2f} mm < safety "
                      f"{safety * 1e3:.2f} mm at t={ts[k]:.6g} s, pose {_describe(poses[k])}")
    steps = np.abs(np.diff(np.vstack([q0, Q]), axis=0)).max(axis=1)
    k = int(np.argmax(steps))
    if steps[k] > max_step:
        raise SingularError(f"cartesian_to_joint: a joint jumps {steps[k]:.3g} rad or m (> max_step={max_step:g}) at t={ts[k]:.6g} s "
                            "while avoiding the obstacles - sample more densely (rate) or change the path")
    traj = _from_samples(ts, Q, "cartesian")
    traj.info.update(ik="avoidance (velocity damper QP)", ik_residual=float(err.max()), clearance=clear, path_error=err,
                     orientation_error=rot, safety=safety)
    return traj


def _finish(robot, traj, path, qlim, vmax, amax, check):
    """the path and, when asked, the limit check in ``traj.info``"""
    traj.info["path"] = path
    if check is None:
        check = vmax is not None or amax is not None or qlim is not None
    if check:
        if qlim is None:
            qlim = getattr(robot, "qlim", None)
        traj.info["violations"] = check_limits(traj, qlim=qlim, vmax=vmax, amax=amax, robot=robot)
    return traj


def _from_samples(ts, Q, name):
    """Joint trajectory through samples (C2 cubic spline per joint, not-a-knot ends)."""
    from scipy.interpolate import CubicSpline

    ts = np.asarray(ts, dtype=float)
    n = Q.shape[1]
    if len(ts) < 2:
        laws = [L.constant(Q[0, j]) for j in range(n)]
    else:
        bc = "not-a-knot" if len(ts) > 3 else "natural"
        sp = CubicSpline(ts, Q, axis=0, bc_type=bc)
        laws = [L.Piecewise(sp.x, sp.c[::-1, :, j].T) for j in range(n)]
    return Trajectory(laws, float(ts[-1] - ts[0]) if len(ts) > 1 else 0.0, ts - ts[0], name=name, jerk=False)
