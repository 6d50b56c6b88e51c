"""Regressors of single bodies and of the centre of mass (Pinocchio's ``bodyRegressor``,
``frameBodyRegressor``, ``computeStaticRegressor``), in robodyn's conventions; the centroidal
momentum (``ccrba``) is in :mod:`robodyn.centroidal` (also importable from here).

A body's 10 dynamic parameters are robodyn's ``[XX, XY, XZ, YY, YZ, ZZ, mx, my, mz, m]``
(inertia about the link-frame origin, first moments m c, mass: ``robot.dynamic_parameters()``);
twists and wrenches are linear part first, ``[v; w]`` and ``[f; n]`` (as robodyn's Jacobians and
Pinocchio's ``Motion`` / ``Force``). Pinocchio orders the parameters
``[m, mx, my, mz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]``: :data:`PINOCCHIO_ORDER` maps one onto the other.

The body wrench f = I a + v x* I v (Featherstone 2008, eq. 2.67, written linear part first) with
h = m c, I_o the rotational inertia about the origin and a the spatial acceleration (the
classical acceleration of the origin is a + w x v)::

    f = m a + w_dot x h + w x (m v + w x h)
    n = h x a + I_o w_dot + v x (m v + w x h) + w x (h x v + I_o w)

is linear in the parameters: ``[f; n] = Y(v, a) pi`` with Y (6, 10).

>>> import numpy as np, robodyn as rd
>>> from robodyn import body_regressors as br
>>> Y = br.body_regressor([0, 0, 0, 0, 0, 0], [0, 0, 9.81, 0, 0, 0])   # at rest, in gravity
>>> (Y @ [0, 0, 0, 0, 0, 0, 0, 0, 0, 2.0]).round(2).tolist()           # a 2 kg point mass
[0.0, 0.0, 19.62, 0.0, 0.0, 0.0]
"""
from __future__ import annotations

import numpy as np

from .errors import ShapeError
from .centroidal import centroidal_momentum_matrix, centroidal_momentum_rate  # noqa: F401  (their home before)
from .link_kinematics import link_acceleration, link_twist

__all__ = ["body_regressor", "frame_body_regressor", "static_regressor", "centroidal_momentum_matrix",
           "centroidal_momentum_rate", "PINOCCHIO_ORDER"]

# robodyn parameter k = Pinocchio parameter PINOCCHIO_ORDER[k]
PINOCCHIO_ORDER = np.array([4, 5, 7, 6, 8, 9, 1, 2, 3, 0])


def _inertia(p):
    XX, XY, XZ, YY, YZ, ZZ = p[:6]
    return np.array([[XX, XY, XZ], [XY, YY, YZ], [XZ, YZ, ZZ]])


def _wrench(v, w, a, w_dot, p):
    """[f; n] of one body with parameters p (the formula above)."""
    I_o, h, m = _inertia(p), p[6:9], p[9]
    lin = m * v + np.cross(w, h)
    f = m * a + np.cross(w_dot, h) + np.cross(w, lin)
    n = np.cross(h, a) + I_o @ w_dot + np.cross(v, lin) + np.cross(w, np.cross(h, v) + I_o @ w)
    return np.concatenate([f, n])


def _six(x, what):
    a = np.asarray(x, dtype=float)
    if a.shape[-1:] != (6,) or a.ndim not in (1, 2) or not np.all(np.isfinite(a)):
        raise ShapeError(f"{what}: expected 6 finite values [linear; angular] or (N, 6), got shape {a.shape}")
    return a


def body_regressor(v, a):
    """Y (6, 10) with ``[f; n] = Y pi`` for a body of twist v = [v; w] and spatial acceleration
    a = [a; w_dot] (``bodyRegressor``; add -g to a's linear part for gravity). Both in the body's
    own frame; batches (N, 6) answer (N, 6, 10).

    >>> import numpy as np
    >>> from robodyn.body_regressors import body_regressor
    >>> body_regressor(np.zeros(6), np.ones(6)).shape
    (6, 10)
    """
    V, A = _six(v, "v"), _six(a, "a")
    if V.shape != A.shape:
        raise ShapeError(f"v, a: expected the same shape, got {V.shape} and {A.shape}")
    if V.ndim == 2:
        return np.stack([body_regressor(vk, ak) for vk, ak in zip(V, A)])
    return _regressor(V[:3], V[3:], A[:3], A[3:])


def _rows(robot, x, what):
    a = np.asarray(x, dtype=float)
    if a.ndim not in (1, 2) or a.shape[-1] != robot.n or not np.all(np.isfinite(a)):
        raise ShapeError(f"{what}: expected ({robot.n},) or (N, {robot.n}) finite values, got shape {a.shape}")
    return a


def _batch(fn, robot, *arrays, names):
    arrs = [_rows(robot, x, nm) for x, nm in zip(arrays, names)]
    if arrs[0].ndim == 1:
        return fn(*arrs)
    if any(x.shape != arrs[0].shape for x in arrs):
        raise ShapeError(f"{', '.join(names)}: expected one shape, got {', '.join(str(x.shape) for x in arrs)}")
    return np.stack([fn(*rows) for rows in zip(*arrs)])


def frame_body_regressor(robot, q, qd, qdd, link):
    """Y (6, 10) of the body of joint ``link`` (0-based) in motion (q, qd, qdd) under the robot's
    gravity, in that link's frame: ``[f; n] = Y pi_link`` is the wrench the body's joint and
    children must apply (``frameBodyRegressor`` after ``rnea``). Batches (N, n) answer (N, 6, 10).

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.body_regressors import frame_body_regressor
    >>> r = rd.models.panda()
    >>> frame_body_regressor(r, r.qz, np.zeros(7), np.zeros(7), 6).shape
    (6, 10)
    """
    k = int(link)
    if not 0 <= k < robot.n:
        raise ShapeError(f"link: expected a joint index 0..{robot.n - 1}, got {link!r}")

    def one(qk, qdk, qddk):
        R = robot.fk_all(qk)[k + 1][:3, :3]
        v, w = link_twist(robot, qk, qdk, k)
        a, w_dot = link_acceleration(robot, qk, qdk, qddk, k)
        # spatial acceleration from the classical one (a - w x v), gravity as an upward acceleration
        a_s = a - np.cross(w, v) - np.asarray(robot.gravity, float)
        return _regressor(R.T @ v, R.T @ w, R.T @ a_s, R.T @ w_dot)

    return _batch(one, robot, q, qd, qdd, names=("q", "qd", "qdd"))


def _regressor(v, w, a, w_dot):
    """The (6, 10) columns: the wrench of each unit parameter vector (the wrench is linear in pi)."""
    return np.column_stack([_wrench(v, w, a, w_dot, e) for e in np.eye(10)])


def static_regressor(robot, q):
    """Y (3, 4n) with ``com(q) = Y pi_s``, pi_s = [m_1, m_1 c_1, ..., m_n, m_n c_n] (the mass and
    first moment of each link in its link frame), divided by the robot's total mass as Pinocchio's
    ``computeStaticRegressor`` does. Batches (N, n) answer (N, 3, 4n).

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.body_regressors import static_regressor
    >>> r = rd.models.puma560()
    >>> p = r.dynamic_parameters().reshape(-1, 10)[:, 6:][:, [3, 0, 1, 2]].ravel()   # [m, mx, my, mz] per link
    >>> bool(np.allclose(static_regressor(r, r.qn) @ p, r.com(r.qn)))
    True
    """
    total = float(np.sum(robot.dynamic_parameters()[9::10]))
    if total <= 0:
        raise ShapeError("static_regressor: the robot has no mass (the centre of mass is undefined)")

    def one(qk):
        frames = robot.fk_all(qk)[1:]
        return np.hstack([np.column_stack([T[:3, 3], T[:3, :3]]) for T in frames]) / total

    return _batch(one, robot, q, names=("q",))
