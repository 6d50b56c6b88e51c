"""Base parameters of a modified-DH chain by Khalil & Bennis's regrouping rules (symbolic, closed form).

The numerical route (:func:`~robodyn.identification.base_parameters`, QR on random states) works
for any robot; this one applies the grouping rules of Gautier & Khalil ("Direct calculation of
minimum set of inertial parameters of serial robots", IEEE Trans. Robotics and Automation 6(3),
1990) and Khalil & Bennis (IJRR 14(2), 1995), as in Khalil & Dombre, *Modeling, Identification and
Control of Robots* (2002), on the base inertial parameters, to a serial chain in the Khalil–Kleinfinger (modified DH) convention, ``T_j = Rx(alpha_j) Tx(a_j)
Rz(theta_j) Tz(d_j)`` (the book's d_j, r_j are our a_j, d_j). They serve as a cross-check of the
numerical regrouping and of the regressor itself.

General rules, from the last link to the first:

* revolute joint j: the part of link j that a rotation about z_j leaves unchanged, the body
  ``B_j = (YY_j diag(1, 1, 0), [0, 0, MZ_j], M_j)``, moves as if it were fixed to link j-1; so
  ``XXR_j = XX_j - YY_j`` and link j-1 takes B_j, carried to its frame by the parallel-axis rule
  (e.g. ``XXR_{j-1} = XX_{j-1} + YY_j + 2 d_j MZ_j + d_j^2 M_j``,
  ``MXR_{j-1} = MX_{j-1} + a_j M_j``, ``MR_{j-1} = M_{j-1} + M_j``);
* prismatic joint j: link j does not rotate relative to link j-1, so its whole inertia tensor
  ``J_j`` is taken by link j-1 as ``R J_j R^T`` with ``R = Rx(alpha_j) Rz(theta_j)``;
* link 1 grouped into the fixed base is dropped;
* the first links, up to the first revolute joint not parallel to the first one, turn about one
  direction u fixed in the base: links before the first revolute joint only translate, so their
  first moments never act; of a turning link's inertia only ZZR acts; of a sliding link's first
  moment the component along u never acts (one of MX, MY, MZ regroups into the others); and when
  joint 1 is revolute along gravity, MX1 and MY1 do not act either.

The further rules for particular geometries (e.g. a second axis parallel to the first, or to
gravity) are not applied, so on such arms ``count`` can exceed the numerical one; on the Panda
(43) and the modified-DH Puma 560 (36) the two agree parameter for parameter.
"""
from __future__ import annotations

import numpy as np

from ._errors import IdentificationError
from ..spatial import rotx as _rot_x, rotz as _rot_z, skew as _skew
from .base import BaseParameters, named_relations

# offsets of the 10 standard parameters of one link: XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M
_XX, _XY, _XZ, _YY, _YZ, _ZZ, _MX, _MY, _MZ, _M = range(10)
_INERTIA = (_XX, _XY, _XZ, _YY, _YZ, _ZZ)
_SYM = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))


def transfer_matrix(R, p) -> np.ndarray:
    """The (10, 10) map of a body's standard parameters from frame j to frame j-1.

    ``R``, ``p``: the rotation and the origin of frame j in frame j-1 [m]. With h the first
    moment and I_O the inertia about the origin (the parallel-axis rule of the grouping relations):
    ``I' = R I R^T + S(p)^T S(R h) + S(R h)^T S(p) + m S(p)^T S(p)``, ``h' = R h + m p``, ``m' = m``.

    >>> import numpy as np
    >>> from robodyn.identification.khalil_bennis import transfer_matrix
    >>> T = transfer_matrix(np.eye(3), [0.0, 0.0, 0.5])   # a point mass 0.5 m up the z axis
    >>> (T @ np.eye(10)[9]).round(3)                      # M = 1 kg: XX = YY = 0.25, MZ = 0.5
    array([0.25, 0.  , 0.  , 0.25, 0.  , 0.  , 0.  , 0.  , 0.5 , 1.  ])
    """
    R, p = np.asarray(R, float), np.asarray(p, float)
    Sp = _skew(p)
    T = np.zeros((10, 10))
    for k in range(10):
        # the image of the k-th unit body, column by column (the map is linear)
        e = np.eye(10)[k]
        I = np.array([[e[_XX], e[_XY], e[_XZ]], [e[_XY], e[_YY], e[_YZ]], [e[_XZ], e[_YZ], e[_ZZ]]])
        h, m = R @ e[_MX:_M], e[_M]
        Sh = _skew(h)
        I2 = R @ I @ R.T + Sp.T @ Sh + Sh.T @ Sp + m * Sp.T @ Sp
        T[:, k] = [*(I2[a, b] for a, b in _SYM), *(h + m * p), m]
    return T


def _chain(robot):
    # the modified-DH links of a serial chain of R / P joints, or a typed error saying why not
    if getattr(robot, "convention", None) != "modified":
        raise IdentificationError(f"khalil_bennis needs a modified-DH (Khalil-Kleinfinger) chain; "
                                  f"{getattr(robot, 'name', 'this robot')} is {getattr(robot, 'convention', 'not a DH chain')} "
                                  "(base_parameters works for any robot)")
    return list(robot.links)


def _axis_directions(links) -> list:
    # u_j (frame j): the one direction of link j's angular velocity while every revolute joint up
    # to j is parallel to the first one; "t" before that first joint (the link only translates);
    # None from the first revolute joint that is not parallel on
    out, u, parallel = [], None, True
    for L in links:
        if u is None and not L.is_revolute:
            out.append("t")
            continue
        if u is None:
            u = np.array([0.0, 0.0, 1.0])
        elif parallel:
            # from frame j-1 to frame j: Rx(alpha), then Rz(theta) (a revolute joint must be along u)
            u = _rot_x(L.alpha).T @ u
            parallel = not (L.is_revolute and np.linalg.norm(u[:2]) > 1e-9)
            u = np.array([0.0, 0.0, np.sign(u[2])]) if L.is_revolute else _rot_z(L.theta).T @ u
        out.append(u if parallel else None)
    return out


def _move(n: int, j: int, B10: np.ndarray, R, p) -> np.ndarray:
    # G (p, p): the body B10 @ pi_j leaves link j; link j-1 takes it, carried into its frame
    c = 10 * j
    G = np.eye(10 * n)
    G[c:c + 10, c:c + 10] -= B10
    if j:
        G[c - 10:c, c:c + 10] += transfer_matrix(R, p) @ B10
    return G


def _select(pairs) -> np.ndarray:
    # the (10, 10) selection of a body's parameters: rows get the columns' values
    B = np.zeros((10, 10))
    for row, col in pairs:
        B[row, col] = 1.0
    return B


# B_j of a revolute link: YY_j diag(1, 1, 0), the first moment MZ_j z and the mass
_TURNING_BODY = _select([(_XX, _YY), (_YY, _YY), (_MZ, _MZ), (_M, _M)])
_INERTIA_BODY = _select([(k, k) for k in _INERTIA])
_FIRST_MOMENT_XY = _select([(_MX, _MX), (_MY, _MY)])


def _rules(links) -> tuple[np.ndarray, set]:
    # K_full (p, p) mapping pi to the regrouped vector, and the parameters that leave or never act
    n = len(links)
    K, gone, axes = np.eye(10 * n), set(), _axis_directions(links)
    for j in range(n - 1, -1, -1):
        L, c, u = links[j], 10 * j, axes[j]
        if L.is_revolute:
            # the part of link j a rotation about z_j leaves unchanged moves to link j-1
            p = np.array([L.a, -L.d * np.sin(L.alpha), L.d * np.cos(L.alpha)])
            K = _move(n, j, _TURNING_BODY, _rot_x(L.alpha), p) @ K
            gone |= {c + _YY, c + _MZ, c + _M}
            if u is not None:
                # omega = w z_j: of the inertia only ZZ acts
                gone |= {c + _XX, c + _XY, c + _XZ, c + _YZ}
            continue
        # prismatic: link j does not turn relative to link j-1, its inertia tensor moves
        R = _rot_x(L.alpha) @ _rot_z(L.theta)
        K = _move(n, j, _INERTIA_BODY, R, np.zeros(3)) @ K
        gone |= {c + k for k in _INERTIA}
        if isinstance(u, str):
            # a link that only translates: no first moment acts
            gone |= {c + _MX, c + _MY, c + _MZ}
        elif u is not None and np.linalg.norm(u[:2]) <= 1e-9:
            # sliding along u: MZ never acts, MX and MY act as if on link j-1 (on the line of z_j)
            K = _move(n, j, _FIRST_MOMENT_XY, R, np.array([L.a, 0.0, 0.0])) @ K
            gone |= {c + _MX, c + _MY, c + _MZ}
        elif u is not None:
            # turning about u: the first moment along u never acts; its last coordinate with
            # u_e != 0 regroups into the others (the columns u . h sum to zero)
            e = max(k for k in range(3) if abs(u[k]) > 1e-9)
            G = np.eye(10 * n)
            for k in range(3):
                if k != e:
                    G[c + _MX + k, c + _MX + e] = -u[k] / u[e]
            K = G @ K
            gone.add(c + _MX + e)
    return K, gone


def _joint1_along_gravity(links, robot, gravity) -> bool:
    # a revolute joint 1 along gravity: its first moments act only through gravity, so not at all
    if not links[0].is_revolute:
        return False
    g = np.asarray(robot.gravity if gravity is None else gravity, float)
    z1 = np.asarray(robot.base, float)[:3, :3] @ _rot_x(links[0].alpha) @ np.array([0.0, 0.0, 1.0])
    return bool(np.linalg.norm(np.cross(z1, g)) <= 1e-12 * max(np.linalg.norm(g), 1e-300))


def khalil_bennis(robot, gravity=None) -> BaseParameters:
    """The base parameters of a modified-DH chain of revolute and prismatic joints by Khalil &
    Bennis's rules (rigid-body columns only: ``friction=False, armature=False``).

    Returns a :class:`BaseParameters` like :func:`base_parameters` does (``count``, ``K``,
    ``independent``, ``names``, ``relations``, ``from_standard``), so the two compare directly.
    ``gravity`` (m/s^2, base frame) as in :meth:`Robot.regressor` decides whether MX1, MY1 act.
    Raises IdentificationError for standard-DH, URDF and branched robots.

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.identification import base_parameters, khalil_bennis
    >>> r = rd.models.panda()
    >>> kb = khalil_bennis(r)
    >>> kb.count, base_parameters(r, friction=False).count
    (43, 43)
    >>> kb.relations[0]
    'ZZ1R = ZZ1 + YY2'
    >>> bool(np.allclose(kb.K, base_parameters(r, friction=False).K, atol=1e-9))
    True
    """
    links = _chain(robot)
    n = len(links)
    names = robot.regressor_names(friction=False, armature=False)
    K_full, gone = _rules(links)
    if _joint1_along_gravity(links, robot, gravity):
        gone |= {_MX, _MY}
    ind = np.array([k for k in range(10 * n) if k not in gone], dtype=int)
    K = K_full[ind]
    K[np.abs(K) < 1e-12] = 0.0
    bnames, relations = named_relations(K, ind, names)
    g = None if gravity is None else np.asarray(gravity, dtype=float)
    return BaseParameters(robot=robot, friction=False, armature=False, coulomb=None, independent=ind, K=K,
                          names=bnames, standard_names=list(names), relations=relations, tol=0.0, rank_check=ind.size,
                          gravity=g)
