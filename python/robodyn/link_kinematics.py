"""Point and link kinematics of any body of a robot (trees included), from the joint axes in the
world frame (``robot.joint_axes_world``) and the frames (``robot.fk_all``): the velocity Jacobian
of a point fixed on a body, its J_dot q_dot, and a body's twist and acceleration. The closed-chain
dynamics, the body regressors and the centroidal quantities build on these.

Joint j's axis a_j and its point o_j are fixed in the parent body, so with w_par the parent's
angular velocity: ``d a_j/dt = w_par x a_j``, ``d o_j/dt = v(o_j on the parent)``. Column j of a
point's Jacobian is ``a_j x (p - o_j)`` (revolute) or ``a_j`` (prismatic).

>>> import numpy as np, robodyn as rd
>>> from robodyn import link_kinematics as lk
>>> r = rd.models.planar2r()
>>> lk.point_jacobian(r, [0.0, 0.0], 1, [2.0, 0.0, 0.0]).round(12)[[0, 2]] + 0.0  # the tip: x, z rows
array([[0., 0.],
       [2., 1.]])
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

__all__ = ["support", "point_jacobian", "angular_jacobian", "point_jacobian_dot", "angular_jacobian_dot", "point_bias",
           "angular_bias", "angular_velocity",
           "link_twist", "link_acceleration", "link_jacobian", "link_hessian"]


def support(parents: Sequence[int], k: int) -> list[int]:
    """The joints from the root to joint k (k included), in that order; [] for k = -1 (the base)."""
    chain = []
    while k >= 0:
        chain.append(k)
        k = parents[k]
    return chain[::-1]


def _axes(robot, q, axes):
    return robot.joint_axes_world(q) if axes is None else axes


def point_jacobian(robot, q, link: int, point_world, axes=None) -> np.ndarray:
    """Linear-velocity Jacobian (3, n) of a point (world coordinates [m]) fixed on the body of
    joint ``link`` (0-based; -1: the base, a zero Jacobian)."""
    axes, types = _axes(robot, q, axes), robot.joint_types
    p = np.asarray(point_world) + 0.0
    J = np.zeros((3, robot.n), dtype=np.result_type(p, axes))
    for j in support(robot.parents, link):
        o, a = axes[j]
        J[:, j] = _cross(a, p - o) if types[j] == "R" else a
    return J


def angular_jacobian(robot, q, link: int, axes=None) -> np.ndarray:
    """Angular-velocity Jacobian (3, n) of the body of joint ``link``."""
    axes, types = _axes(robot, q, axes), robot.joint_types
    J = np.zeros((3, robot.n), dtype=np.asarray(axes).dtype)
    for j in support(robot.parents, link):
        if types[j] == "R":
            J[:, j] = axes[j][1]
    return J


def angular_velocity(robot, q, qd, link: int, axes=None) -> np.ndarray:
    """Angular velocity (3,) [rad/s] of the body of joint ``link`` (-1: the base, zero)."""
    return angular_jacobian(robot, q, link, axes) @ (np.asarray(qd) + 0.0)


def _cross(a, b):
    """a x b for two 3-vectors (np.cross is slow on one pair)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def point_jacobian_dot(robot, q, qd, link: int, point_world, axes=None) -> np.ndarray:
    """J_dot (3, n) of :func:`point_jacobian` for a point fixed on the body of joint ``link``:
    column j is ``a_j_dot x (p - o_j) + a_j x (v_p - v_o_j)`` (revolute) or ``a_j_dot`` (prismatic),
    with ``a_j_dot = w_par x a_j``; w_par and v_o_j (o_j moving with the parent) are summed along
    the support, root first."""
    axes, types = _axes(robot, q, axes), robot.joint_types
    qd = np.asarray(qd) + 0.0
    p = np.asarray(point_world) + 0.0
    v_p = point_jacobian(robot, q, link, p, axes) @ qd
    J_dot = np.zeros((3, robot.n), dtype=np.result_type(v_p, axes))
    w_par = np.zeros(3, dtype=J_dot.dtype)
    chain = support(robot.parents, link)
    for idx, j in enumerate(chain):
        o, a = axes[j]
        a_dot = _cross(w_par, a)
        if types[j] == "R":
            v_o = sum(((_cross(axes[i][1], o - axes[i][0]) if types[i] == "R" else axes[i][1]) * qd[i]
                       for i in chain[:idx]), np.zeros(3))
            J_dot[:, j] = _cross(a_dot, p - o) + _cross(a, v_p - v_o)
            w_par = w_par + a * qd[j]
        else:
            J_dot[:, j] = a_dot
    return J_dot


def point_bias(robot, q, qd, link: int, point_world, axes=None) -> np.ndarray:
    """J_dot q_dot (3,) [m/s^2] of a point fixed on the body of joint ``link``: its acceleration
    when q_dd = 0."""
    return point_jacobian_dot(robot, q, qd, link, point_world, axes) @ (np.asarray(qd) + 0.0)


def angular_jacobian_dot(robot, q, qd, link: int, axes=None) -> np.ndarray:
    """J_w_dot (3, n) of :func:`angular_jacobian`: column j is ``w_par x a_j`` (revolute)."""
    axes, types = _axes(robot, q, axes), robot.joint_types
    qd = np.asarray(qd) + 0.0
    J_dot = np.zeros((3, robot.n), dtype=np.result_type(qd, axes))
    w_par = np.zeros(3, dtype=J_dot.dtype)
    for j in support(robot.parents, link):
        if types[j] == "R":
            J_dot[:, j] = _cross(w_par, axes[j][1])
            w_par = w_par + axes[j][1] * qd[j]
    return J_dot


def angular_bias(robot, q, qd, link: int, axes=None) -> np.ndarray:
    """J_w_dot q_dot (3,): the body's angular acceleration when q_dd = 0."""
    return angular_jacobian_dot(robot, q, qd, link, axes) @ (np.asarray(qd) + 0.0)


def link_twist(robot, q, qd, link: int):
    """(v, w): the velocity of the link frame's origin and the body's angular velocity, world axes."""
    axes = robot.joint_axes_world(q)
    o = robot.fk_all(q)[link + 1][:3, 3]
    qd = np.asarray(qd, dtype=float)
    return point_jacobian(robot, q, link, o, axes) @ qd, angular_jacobian(robot, q, link, axes) @ qd


def link_acceleration(robot, q, qd, qdd, link: int):
    """(a, w_dot): the classical acceleration of the link frame's origin and the body's angular
    acceleration, world axes."""
    axes = robot.joint_axes_world(q)
    o = robot.fk_all(q)[link + 1][:3, 3]
    qdd = np.asarray(qdd, dtype=float)
    a = point_jacobian(robot, q, link, o, axes) @ qdd + point_bias(robot, q, qd, link, o, axes)
    w_dot = angular_jacobian(robot, q, link, axes) @ qdd + angular_bias(robot, q, qd, link, axes)
    return a, w_dot


def link_jacobian(robot, q, link: int, axes=None) -> np.ndarray:
    """J (6, n), rows [v; w], of the link frame's origin of joint ``link``, world axes
    (Pinocchio's LOCAL_WORLD_ALIGNED joint Jacobian)."""
    axes = _axes(robot, q, axes)
    o = robot.fk_all(q)[link + 1][:3, 3]
    return np.vstack([point_jacobian(robot, q, link, o, axes), angular_jacobian(robot, q, link, axes)])


def link_hessian(robot, q, link: int, axes=None) -> np.ndarray:
    """H (n, 6, n) with H[m][:, j] = d J[:, j] / d q_m for :func:`link_jacobian` (the kinematic
    Hessian of any body). For columns j and m of the body's support, with p the frame origin:

    - m at or above j (revolute m): every piece from joint m on turns about a_m, so
      d a_j = a_m x a_j and d (p - o_j) = a_m x (p - o_j); a prismatic m moves them without turning;
    - m below j: only p moves, by the point Jacobian's column m.
    """
    axes = _axes(robot, q, axes)
    types = robot.joint_types
    p = robot.fk_all(q)[link + 1][:3, 3]
    chain = support(robot.parents, link)
    Jv = point_jacobian(robot, q, link, p, axes)
    H = np.zeros((robot.n, 6, robot.n))
    for pos_j, j in enumerate(chain):
        o_j, a_j = axes[j]
        for pos_m, m in enumerate(chain):
            a_m = axes[m][1]
            if pos_m <= pos_j:
                if types[m] != "R":
                    continue
                da = np.cross(a_m, a_j)
                if types[j] == "R":
                    r = p - o_j
                    H[m, :3, j] = np.cross(da, r) + np.cross(a_j, np.cross(a_m, r))
                    H[m, 3:, j] = da
                else:
                    H[m, :3, j] = da
            elif types[j] == "R":
                H[m, :3, j] = np.cross(a_j, Jv[:, m])
    return H
