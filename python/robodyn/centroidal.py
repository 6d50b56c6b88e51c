"""The centroidal momentum and its map: A_G(q) and its time derivative (Orin & Goswami 2008;
Orin, Goswami & Lee 2013, "Centroidal dynamics of a humanoid robot", eqs. 9-12; Pinocchio's
``ccrba``, ``dccrba`` and ``computeCentroidalMomentumTimeVariation``).

The centroidal momentum h_G = [l; k_G] stacks the linear momentum and the angular momentum about
the centre of mass G, in world-aligned axes (Pinocchio's ``data.hg``). Summed over the bodies b
(mass m_b, COM c_b, rotational inertia I_b about c_b in world axes, point Jacobian J_v,b of c_b
and angular Jacobian J_w,b)::

    A_G = sum_b [ m_b J_v,b ;  m_b (c_b - G) x J_v,b + I_b J_w,b ]      h_G = A_G q_dot

and its time derivative along (q, q_dot), with v_b = J_v,b q_dot, w_b = J_w,b q_dot,
v_G = l / m and I_b_dot = [w_b]x I_b - I_b [w_b]x::

    A_G_dot = sum_b [ m_b J_v,b_dot ;  m_b (v_b - v_G) x J_v,b + m_b (c_b - G) x J_v,b_dot
                      + I_b_dot J_w,b + I_b J_w,b_dot ]

so that h_G_dot = A_G q_dd + A_G_dot q_dot (the rate of change of momentum: the external forces
on the robot, gravity and the base's reaction, about G). This A_G_dot is the exact derivative
d A_G / dt, as Pinocchio's ``dccrba`` (its v_G term vanishes in A_G_dot q_dot only).

Any robodyn robot: a fixed base, or a mobile base modelled by joints at the root (a planar
base x, y, yaw carrying an arm: ``Robot.from_joints([...]).attach(arm)``). robodyn has no
free-flyer (quaternion) joint, so a floating base with its six freedoms is out of reach except as
six joints (three prismatic, three revolute, with their Euler-angle singularity).

>>> import numpy as np, robodyn as rd
>>> from robodyn import centroidal
>>> r = rd.models.panda()
>>> A = centroidal.centroidal_momentum_matrix(r, r.qz)
>>> mass = r.dynamic_parameters()[9::10].sum()
>>> bool(np.allclose(A[:3], mass * r.jacobian_com(r.qz)))      # linear rows: m J_com
True
"""
from __future__ import annotations

import numpy as np

from .errors import ShapeError
from .link_kinematics import angular_jacobian, angular_jacobian_dot, point_jacobian, point_jacobian_dot
from .robot.batching import per_row

__all__ = ["centroidal_momentum_matrix", "centroidal_momentum_matrix_dot", "centroidal_momentum",
           "centroidal_momentum_rate"]


def _skew(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _cross_columns(a, J):
    """a x J[:, j] for every column j."""
    return np.cross(a, J.T).T


def _bodies(robot, q):
    """Per body with mass or inertia: (joint index, mass, COM (world), inertia about the COM (world axes))."""
    P = robot.dynamic_parameters().reshape(-1, 10)
    out = []
    for k, T in enumerate(robot.fk_all(q)[1:]):
        XX, XY, XZ, YY, YZ, ZZ = P[k, :6]
        I_o = np.array([[XX, XY, XZ], [XY, YY, YZ], [XZ, YZ, ZZ]])
        m, h = P[k, 9], P[k, 6:9]
        if m <= 0 and not np.any(I_o):
            continue
        c = h / m if m > 0 else np.zeros(3)
        I_c = I_o - m * (c @ c * np.eye(3) - np.outer(c, c))
        R = T[:3, :3]
        out.append((k, m, R @ c + T[:3, 3], R @ I_c @ R.T))
    return out


def _matrix(robot, q, qd=None):
    """A_G (6, n), and A_G_dot (6, n) when qd is given."""
    axes = robot.joint_axes_world(q)
    bodies = _bodies(robot, q)
    total = sum(m for _, m, _, _ in bodies)
    if not total > 0:
        raise ShapeError("centroidal momentum: the robot has no mass (its centre of mass is undefined)")
    G = sum(m * c for _, m, c, _ in bodies) / total
    jac = [(point_jacobian(robot, q, k, c, axes), angular_jacobian(robot, q, k, axes)) for k, _, c, _ in bodies]
    A = np.zeros((6, robot.n))
    for (_, m, c, I_c), (Jv, Jw) in zip(bodies, jac):
        A[:3] += m * Jv
        A[3:] += m * _cross_columns(c - G, Jv) + I_c @ Jw
    if qd is None:
        return A, None
    v_G = A[:3] @ qd / total
    A_dot = np.zeros((6, robot.n))
    for (k, m, c, I_c), (Jv, Jw) in zip(bodies, jac):
        Jv_dot, Jw_dot = point_jacobian_dot(robot, q, qd, k, c, axes), angular_jacobian_dot(robot, q, qd, k, axes)
        W = _skew(Jw @ qd)
        A_dot[:3] += m * Jv_dot
        A_dot[3:] += (m * _cross_columns(Jv @ qd - v_G, Jv) + m * _cross_columns(c - G, Jv_dot)
                      + (W @ I_c - I_c @ W) @ Jw + I_c @ Jw_dot)
    return A, A_dot


def centroidal_momentum_matrix(robot, q):
    """A_G (6, n) with the centroidal momentum h_G = [linear; angular about the COM] = A_G q_dot,
    world-aligned axes (Pinocchio's ``ccrba``, ``data.Ag``). Batches (N, n) answer (N, 6, n).

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.centroidal import centroidal_momentum_matrix
    >>> centroidal_momentum_matrix(rd.models.ur5(), np.zeros((3, 6))).shape
    (3, 6, 6)
    """
    return per_row(robot.n, lambda qk: _matrix(robot, qk)[0], q, names=("q",))


def centroidal_momentum_matrix_dot(robot, q, qd):
    """A_G_dot (6, n) = d A_G / dt along q_dot (Pinocchio's ``dccrba``, ``data.dAg``), so that
    h_G_dot = A_G q_dd + A_G_dot q_dot. Batches (N, n) answer (N, 6, n).

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.centroidal import centroidal_momentum_matrix_dot
    >>> r = rd.models.panda()
    >>> float(np.abs(centroidal_momentum_matrix_dot(r, r.qz, np.zeros(7))).max())   # at rest
    0.0
    """
    return per_row(robot.n, lambda qk, qdk: _matrix(robot, qk, qdk)[1], q, qd, names=("q", "qd"))


def centroidal_momentum(robot, q, qd):
    """h_G (6,) = A_G q_dot: [linear momentum [kg m/s]; angular momentum about the COM
    [kg m^2/s]], world-aligned axes (Pinocchio's ``computeCentroidalMomentum``, ``data.hg``).
    Batches (N, n) answer (N, 6).

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.centroidal import centroidal_momentum
    >>> r = rd.models.panda()
    >>> h = centroidal_momentum(r, r.qz, [1.0, 0, 0, 0, 0, 0, 0])      # the arm turning about z
    >>> bool(h[5] > 0)            # k_G = I_G w for a rigid turn: positive about z
    True
    """
    return per_row(robot.n, lambda qk, qdk: _matrix(robot, qk)[0] @ qdk, q, qd, names=("q", "qd"))


def centroidal_momentum_rate(robot, q, qd, qdd):
    """(h_G (6,), h_G_dot (6,)): the centroidal momentum and its time derivative
    h_G_dot = A_G q_dd + A_G_dot q_dot (Pinocchio's ``computeCentroidalMomentumTimeVariation``,
    ``data.hg`` and ``data.dhg``). Batches answer (N, 6) each.

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.centroidal import centroidal_momentum_rate
    >>> r = rd.models.panda()
    >>> h, h_dot = centroidal_momentum_rate(r, r.qz, np.zeros(7), np.zeros(7))
    >>> float(np.abs(h).max()), float(np.abs(h_dot).max())
    (0.0, 0.0)
    """
    def one(qk, qdk, qddk):
        A, A_dot = _matrix(robot, qk, qdk)
        return np.concatenate([A @ qdk, A @ qddk + A_dot @ qdk])

    out = per_row(robot.n, one, q, qd, qdd, names=("q", "qd", "qdd"))
    return out[..., :6], out[..., 6:]
