"""Closed-chain (constrained) dynamics: loop closures on a tree, as Pinocchio's
``constraintDynamics`` / ``impulseDynamics`` do for loop closures.

A closed-link mechanism (a five-bar, a Delta, a Stewart-Gough platform) is modelled as a tree of
joints (``Robot.from_joints`` with ``parent=``) plus loop-closure constraints that tie a point
of one link to a point of another. With the constraint ``phi(q) = 0`` of m rows, its Jacobian
``J_c = d phi / dq`` (m, n) and its bias ``gamma = J_c_dot q_dot`` (m,), the equations of motion
are the KKT system (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, §8.1; Pinocchio's
``constraintDynamics``)::

    [ M    J_c^T ] [ q_dd    ]   [ tau - b(q, q_dot)                                  ]
    [ J_c  0     ] [ -lambda ] = [ -gamma - 2 alpha J_c q_dot - beta^2 phi (Baumgarte) ]

``lambda`` are the constraint forces (the force on link a at its point, in the world frame,
for the constrained rows). Baumgarte's stabilisation (alpha, beta) pulls a drifting loop back
closed; (0, 0) is the exact acceleration constraint ``J_c q_dd = -gamma``.

Impulse dynamics (a contact or a closure that acts at once): ``[M J_c^T; J_c 0] [q_dot+;
-Lambda] = [M q_dot-; -e J_c q_dot-]`` with the restitution coefficient ``e``
(Pinocchio's ``impulseDynamics``).

Inverse dynamics of a parallel robot (only some joints driven): the tree's torques
``tau_tree = RNEA(q, q_dot, q_dd)`` must equal ``S_a^T tau_a + J_c^T lambda``; solved for the
actuated torques ``tau_a`` and ``lambda`` together.

Parallel robots of :mod:`robodyn.mechanism` as trees of legs plus loops: :func:`five_bar`,
:func:`delta` (the platform on a passive translation chain, the parallelograms' effect, and three
R-U legs) and :func:`stewart_gough` (the platform's six freedoms as passive joints, six U-P legs
closed by spherical pairs). :func:`prescribed_motion` gives the whole tree's motion for a
platform trajectory, whose actuator torques :func:`inverse_dynamics` then gives.

>>> import numpy as np, robodyn as rd
>>> from robodyn.mechanism import FiveBar
>>> robot, loop = rd.closed_chain.five_bar()
>>> q = loop.close(robot, FiveBar.symmetric().tree_configuration([2.0, 1.1]))
>>> qdd, lam = rd.closed_chain.forward_dynamics(robot, q, np.zeros(4), np.zeros(4), [loop])
>>> bool(np.allclose(loop.jacobian(robot, q) @ qdd, 0, atol=1e-9))   # the loop stays closed
True
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Sequence
import numpy as np

from .errors import RangeError, ShapeError, SingularError
from .link_kinematics import point_bias, point_jacobian
from .mechanism import DeltaRobot, FiveBar, StewartPlatform
from .robot import JointSpec, Robot
from .spatial import roty, rotz, trans, transform

__all__ = ["LoopClosure", "close", "prescribed_motion", "forward_dynamics", "inverse_dynamics", "impulse_dynamics",
           "simulate", "ConstrainedRun", "five_bar", "delta", "stewart_gough"]

_AXES = {"x": 0, "y": 1, "z": 2}


@dataclass(frozen=True)
class LoopClosure:
    """A loop-closure constraint: a point on link ``link_a`` coincides with a point on ``link_b``.

    ``link_a`` / ``link_b`` are joint indices (0-based: the body that joint carries) or joint
    names, or -1 / "base" for the robot's base (a point fixed in the world: a contact, as
    Pinocchio's constraints with joint 0); ``point_a`` / ``point_b`` are in those bodies' link
    frames [m]. ``axes`` names the
    world directions that are constrained: "xyz" (a spherical pair, Pinocchio's CONTACT_3D) or
    "xy" for a planar mechanism in the xy plane (its z rows would be zero).
    """

    link_a: int | str
    point_a: Sequence[float]
    link_b: int | str
    point_b: Sequence[float]
    axes: str = "xyz"

    def __post_init__(self):
        if not self.axes or any(c not in _AXES for c in self.axes) or len(set(self.axes)) != len(self.axes):
            raise RangeError(f"LoopClosure axes: expected distinct letters of 'xyz', got {self.axes!r}")
        for what in ("point_a", "point_b"):
            p = np.asarray(getattr(self, what), dtype=float)
            if p.shape != (3,) or not np.all(np.isfinite(p)):
                raise ShapeError(f"LoopClosure {what}: expected 3 finite values [m], got {getattr(self, what)!r}")

    @property
    def rows(self) -> list[int]:
        """The constrained world rows (0 = x, 1 = y, 2 = z)."""
        return [_AXES[c] for c in self.axes]

    def _link(self, robot, link) -> int:
        if link in ("base", "world"):
            return -1
        if isinstance(link, str):
            names = list(robot.joint_names)
            if link not in names:
                raise RangeError(f"LoopClosure: no joint named {link!r} (joints: {', '.join(names)})")
            return names.index(link)
        k = int(link)
        if not -1 <= k < robot.n:
            raise RangeError(f"LoopClosure: link index expected -1 (the base) .. {robot.n - 1}, got {link}")
        return k

    def _points(self, robot, frames):
        ka, kb = self._link(robot, self.link_a), self._link(robot, self.link_b)
        pa = frames[ka + 1] @ np.append(np.asarray(self.point_a, float), 1.0)
        pb = frames[kb + 1] @ np.append(np.asarray(self.point_b, float), 1.0)
        return ka, pa[:3], kb, pb[:3]

    def _terms(self, robot, q, qd, frames, axes):
        """(phi, J_c, gamma) from the frames and world axes at q (gamma None without qd)."""
        ka, pa, kb, pb = self._points(robot, frames)
        J = point_jacobian(robot, q, ka, pa, axes) - point_jacobian(robot, q, kb, pb, axes)
        gamma = None if qd is None else (point_bias(robot, q, qd, ka, pa, axes)
                                         - point_bias(robot, q, qd, kb, pb, axes))[self.rows]
        return (pa - pb)[self.rows], J[self.rows], gamma

    def residual(self, robot, q) -> np.ndarray:
        """phi(q) (m,): point a minus point b in the world frame, the constrained rows [m]."""
        _, pa, _, pb = self._points(robot, robot.fk_all(q))
        return (pa - pb)[self.rows]

    def jacobian(self, robot, q) -> np.ndarray:
        """J_c = d phi / dq (m, n)."""
        return self._terms(robot, q, None, robot.fk_all(q), robot.joint_axes_world(q))[1]

    def bias(self, robot, q, qd) -> np.ndarray:
        """gamma = J_c_dot q_dot (m,): the loop's relative acceleration when q_dd = 0."""
        return self._terms(robot, q, qd, robot.fk_all(q), robot.joint_axes_world(q))[2]

    def close(self, robot, q, free=None, tol=1e-12, max_iter=50) -> np.ndarray:
        """q with the loop closed: Gauss-Newton on phi over the joints in ``free`` (default:
        the passive joints, ``~robot.active``), the others kept (:func:`close` for several
        loops). Raises SingularError when it does not converge (the actuated values admit no
        closed loop)."""
        return close(robot, q, [self], free, tol, max_iter)


def close(robot, q, constraints, free=None, tol=1e-12, max_iter=50) -> np.ndarray:
    """q (n,) with every loop of ``constraints`` closed: Gauss-Newton on the stacked phi over the
    joints in ``free`` (default: the passive joints, ``~robot.active``), the others kept as given.
    Raises SingularError when it does not converge (the given joint values admit no assembly).

    >>> import numpy as np, robodyn as rd
    >>> robot, loops = rd.closed_chain.delta()
    >>> q = robot.home.copy(); q[2] -= 0.05                 # the platform 5 cm lower
    >>> q = rd.closed_chain.close(robot, q, loops, free=range(3, 12))
    >>> bool(np.abs(np.concatenate([c.residual(robot, q) for c in loops])).max() < 1e-12)
    True
    """
    q = np.array(q, dtype=float)
    free = np.flatnonzero(~np.asarray(robot.active, bool)) if free is None else np.asarray(list(free), int)
    for _ in range(max_iter):
        phi, Jc, _ = _stack(robot, q, None, constraints)
        if np.linalg.norm(phi) < tol:
            return q
        q[free] += np.linalg.lstsq(Jc[:, free], -phi, rcond=None)[0]
    raise SingularError(f"closed_chain.close: the loops did not close (|phi| = {np.linalg.norm(phi):.3g} m "
                        f"after {max_iter} steps): the given joint values admit no assembly")


def _stack(robot, q, qd, constraints):
    """phi (m,), J_c (m, n), gamma (m,) of every constraint stacked."""
    if not constraints:
        raise RangeError("closed_chain: expected at least one LoopClosure, got none")
    frames, axes = robot.fk_all(q), robot.joint_axes_world(q)
    phi, Jc, gamma = zip(*(c._terms(robot, q, qd, frames, axes) for c in constraints))
    return np.concatenate(phi), np.vstack(Jc), None if qd is None else np.concatenate(gamma)


def _kkt_solve(M, Jc, top, bottom, what):
    """Solve [M Jc^T; Jc 0] [x; -lam] = [top; bottom]: by the Schur complement when M > 0, else
    (massless bodies) the whole KKT matrix, regular when M is definite on the loops' motions."""
    m = Jc.shape[0]
    if np.linalg.matrix_rank(Jc, tol=1e-10 * max(1.0, np.abs(Jc).max())) < m:
        raise SingularError(f"{what}: the constraint Jacobian J_c ({m} rows) is rank-deficient here "
                            "(a singular configuration of the mechanism, or redundant constraint rows)")
    try:
        L = np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        K = np.block([[M, Jc.T], [Jc, np.zeros((m, m))]])
        if np.linalg.matrix_rank(K, tol=1e-12 * np.abs(K).max()) < K.shape[0]:
            raise SingularError(f"{what}: the mass matrix is singular on the motions the loops allow "
                                "(a massless body that can move freely)") from None
        sol = np.linalg.solve(K, np.concatenate([top, bottom]))
        return sol[:M.shape[0]], -sol[M.shape[0]:]
    Minv_Jt = np.linalg.solve(L.T, np.linalg.solve(L, Jc.T))
    x_free = np.linalg.solve(L.T, np.linalg.solve(L, top))
    lam = np.linalg.solve(Jc @ Minv_Jt, bottom - Jc @ x_free)
    return x_free + Minv_Jt @ lam, lam


def _rows(x, n, what):
    a = np.asarray(x, dtype=float)
    if a.ndim not in (1, 2) or a.shape[-1] != n:
        raise ShapeError(f"{what}: expected ({n},) or (N, {n}), got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ShapeError(f"{what}: values must be finite")
    return a


def _batched(fn, robot, arrays, names):
    """Run ``fn`` on one row or on each row of a batch (answers in kind)."""
    arrs = [_rows(a, robot.n, nm) for a, nm in zip(arrays, names)]
    if arrs[0].ndim == 1:
        if any(a.ndim != 1 for a in arrs):
            raise ShapeError(f"{names[0]} is one configuration: {', '.join(names[1:])} must be ({robot.n},) too")
        return fn(*arrs)
    N = arrs[0].shape[0]
    if any(a.shape != (N, robot.n) for a in arrs):
        raise ShapeError(f"{', '.join(names)}: expected the same shape ({N}, {robot.n}), got "
                         f"{', '.join(str(a.shape) for a in arrs)}")
    outs = [fn(*(a[k] for a in arrs)) for k in range(N)]
    return tuple(np.stack(o) for o in zip(*outs))


def forward_dynamics(robot, q, qd, tau, constraints, baumgarte=(0.0, 0.0)):
    """Constrained forward dynamics: (q_dd (n,), lambda (m,)) of the KKT system above.

    ``baumgarte = (alpha, beta)`` [1/s]: the stabilisation gains (0, 0: the exact constraint).
    Batches (N, n) answer (N, n) and (N, m).

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.mechanism import FiveBar
    >>> fb = FiveBar.symmetric()
    >>> robot, loop = rd.closed_chain.five_bar(fb, gravity=(0, -9.81, 0))
    >>> q = loop.close(robot, fb.tree_configuration([2.0, 1.1]))
    >>> qdd, lam = rd.closed_chain.forward_dynamics(robot, q, np.zeros(4), np.zeros(4), [loop])
    >>> qdd.shape, lam.shape
    ((4,), (2,))
    """
    alpha, beta = (float(v) for v in baumgarte)
    if not (np.isfinite(alpha) and np.isfinite(beta) and alpha >= 0 and beta >= 0):
        raise RangeError(f"baumgarte: expected two finite gains >= 0 [1/s], got {baumgarte!r}")

    def one(qk, qdk, tauk):
        phi, Jc, gamma = _stack(robot, qk, qdk, constraints)
        M = robot.mass_matrix(qk)
        rhs = -gamma - 2.0 * alpha * (Jc @ qdk) - beta * beta * phi
        return _kkt_solve(M, Jc, tauk - robot.bias_torques(qk, qdk), rhs, "closed_chain.forward_dynamics")

    return _batched(one, robot, (q, qd, tau), ("q", "qd", "tau"))


def impulse_dynamics(robot, q, qd, constraints, restitution=0.0):
    """Velocities after an impulsive constraint: (q_dot+ (n,), impulse (m,) [N s]).

    ``restitution`` e in [0, 1]: J_c q_dot+ = -e J_c q_dot- (0: the points stick together).

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.mechanism import FiveBar
    >>> fb = FiveBar.symmetric()
    >>> robot, loop = rd.closed_chain.five_bar(fb)
    >>> q = loop.close(robot, fb.tree_configuration([2.0, 1.1]))
    >>> qd_plus, impulse = rd.closed_chain.impulse_dynamics(robot, q, np.ones(4), [loop])
    >>> bool(np.allclose(loop.jacobian(robot, q) @ qd_plus, 0, atol=1e-12))
    True
    """
    e = float(restitution)
    if not 0.0 <= e <= 1.0:
        raise RangeError(f"restitution: expected a coefficient in [0, 1], got {restitution!r}")

    def one(qk, qdk):
        _, Jc, _ = _stack(robot, qk, None, constraints)
        M = robot.mass_matrix(qk)
        return _kkt_solve(M, Jc, M @ qdk, -e * (Jc @ qdk), "closed_chain.impulse_dynamics")

    return _batched(one, robot, (q, qd), ("q", "qd"))


def inverse_dynamics(robot, q, qd, qdd, constraints, actuated=None):
    """Torques of the actuated joints of a closed chain: (tau (n,), lambda (m,)).

    ``tau`` is zero at the passive joints; ``actuated`` is a list of joint indices (default:
    ``robot.active``). The state must satisfy the loop (``J_c q_dot = 0``, ``J_c q_dd = -gamma``):
    the actuated and constraint forces together give the tree's torques,
    ``S_a^T tau_a + J_c^T lambda = RNEA(q, q_dot, q_dd)``. Raises SingularError where that system
    has no unique answer (a parallel singularity).

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.mechanism import FiveBar
    >>> fb = FiveBar.symmetric()
    >>> robot, loop = rd.closed_chain.five_bar(fb, gravity=(0, -9.81, 0))
    >>> q = loop.close(robot, fb.tree_configuration([2.0, 1.1]))
    >>> tau, lam = rd.closed_chain.inverse_dynamics(robot, q, np.zeros(4), np.zeros(4), [loop])
    >>> tau[[1, 3]].tolist()   # the passive (distal) joints carry no torque
    [0.0, 0.0]
    """
    act = np.flatnonzero(np.asarray(robot.active, bool)) if actuated is None else np.asarray(actuated, int)

    def one(qk, qdk, qddk):
        _, Jc, _ = _stack(robot, qk, None, constraints)
        tau_tree = robot.inverse_dynamics(qk, qdk, qddk)
        A = np.hstack([np.eye(robot.n)[:, act], Jc.T])
        if A.shape[1] != robot.n or np.linalg.matrix_rank(A) < robot.n:
            raise SingularError(f"closed_chain.inverse_dynamics: {len(act)} actuated joints and {Jc.shape[0]} "
                                f"constraint rows do not determine the {robot.n} joint torques here "
                                "(a parallel singularity, or the wrong number of actuators)")
        x = np.linalg.solve(A, tau_tree)
        tau = np.zeros(robot.n)
        tau[act] = x[:len(act)]
        return tau, x[len(act):]

    return _batched(one, robot, (q, qd, qdd), ("q", "qd", "qdd"))


@dataclass
class ConstrainedRun:
    """A simulated closed chain: t (T,), q, qd (T, n), lam (T, m), the constraint error
    ``phi`` (T, m) [m] and the total energy (T,) [J]."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    lam: np.ndarray
    phi: np.ndarray
    energy: np.ndarray


def simulate(robot, q0, qd0, t_final, constraints, dt=1e-3, tau=None, baumgarte=(20.0, 20.0)):
    """Simulate a closed chain (RK4, fixed step ``dt`` [s]) under gravity and ``tau(t, q, qd)``
    (a callable or a fixed (n,) torque; default zero), Baumgarte-stabilised.

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.mechanism import FiveBar
    >>> fb = FiveBar.symmetric()
    >>> robot, loop = rd.closed_chain.five_bar(fb, gravity=(0, -9.81, 0))
    >>> q0 = loop.close(robot, fb.tree_configuration([2.0, 1.1]))
    >>> run = rd.closed_chain.simulate(robot, q0, np.zeros(4), 0.2, [loop])
    >>> bool(np.abs(run.phi).max() < 1e-6)
    True
    """
    if not (np.isfinite(t_final) and t_final > 0):
        raise RangeError(f"t_final: expected a duration > 0 [s], got {t_final!r}")
    if not (np.isfinite(dt) and 1e-7 <= dt <= t_final):
        raise RangeError(f"dt: expected a step in [1e-7 s, t_final], got {dt!r}")
    steps = int(round(t_final / dt))
    if steps > 10_000_000:
        raise RangeError(f"t_final / dt: at most 10,000,000 steps, got {steps}")
    torque = (lambda t, q, qd: tau(t, q, qd)) if callable(tau) else (
        lambda t, q, qd, c=np.zeros(robot.n) if tau is None else _rows(tau, robot.n, "tau"): c)

    def f(t, x):
        q, qd = x[:robot.n], x[robot.n:]
        qdd, _ = forward_dynamics(robot, q, qd, torque(t, q, qd), constraints, baumgarte)
        return np.concatenate([qd, qdd])

    x = np.concatenate([_rows(q0, robot.n, "q0"), _rows(qd0, robot.n, "qd0")])
    t = np.arange(steps + 1) * dt
    X = np.empty((steps + 1, 2 * robot.n))
    X[0] = x
    for k in range(steps):
        k1 = f(t[k], x)
        k2 = f(t[k] + dt / 2, x + dt / 2 * k1)
        k3 = f(t[k] + dt / 2, x + dt / 2 * k2)
        k4 = f(t[k] + dt, x + dt * k3)
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        X[k + 1] = x
    Q, QD = X[:, :robot.n], X[:, robot.n:]
    lam = np.array([forward_dynamics(robot, Q[k], QD[k], torque(t[k], Q[k], QD[k]), constraints, baumgarte)[1]
                    for k in range(steps + 1)])
    phi = np.array([np.concatenate([c.residual(robot, qk) for c in constraints]) for qk in Q])
    energy = robot.kinetic_energy(Q, QD) + robot.potential_energy(Q)
    return ConstrainedRun(t, Q, QD, lam, phi, energy)


def five_bar(fivebar=None, mass=(0.3, 0.4), gravity=(0.0, 0.0, -9.81)):
    """A 5-bar (:class:`robodyn.mechanism.FiveBar`, default ``FiveBar.symmetric()``) as a tree
    of four revolute joints plus its loop closure: ``(robot, loop)``.

    Joints (z axes, in the xy plane): q1 crank 1 at A_1 (actuated), q2 distal 1 at B_1
    (passive, relative to the crank), q3 crank 2 at A_2 (actuated), q4 distal 2 at B_2
    (passive). Each link is a uniform slender rod along its x axis: ``mass = (crank, distal)``
    [kg], COM at mid-length, inertia m l^2 / 12 about the transverse axes. ``loop`` ties the
    end of distal 1 to the end of distal 2 in x and y.

    >>> import robodyn as rd
    >>> from robodyn.mechanism import FiveBar
    >>> robot, loop = rd.closed_chain.five_bar(FiveBar.symmetric())
    >>> robot.structure, loop.axes
    ('RRRR', 'xy')
    """
    fb = FiveBar.symmetric() if fivebar is None else fivebar
    m1, m2 = (float(v) for v in np.broadcast_to(np.asarray(mass, dtype=float), (2,)))
    if not (m1 > 0 and m2 > 0):
        raise RangeError(f"mass: expected two masses > 0 [kg], got {mass!r}")

    joints = []
    for i in (0, 1):
        crank, distal = f"crank{i + 1}", f"distal{i + 1}"
        joints.append(_rod(crank, "R", (0, 0, 1), trans(fb.A[i, 0], fb.A[i, 1], 0.0), "base", m1,
                           (fb.l1[i] / 2, 0, 0), fb.l1[i], active=True))
        joints.append(_rod(distal, "R", (0, 0, 1), trans(fb.l1[i], 0.0, 0.0), crank, m2, (fb.l2[i] / 2, 0, 0), fb.l2[i]))
    robot = Robot.from_joints(joints, name=fb.name)
    robot.gravity = gravity
    loop = LoopClosure(1, (fb.l2[0], 0.0, 0.0), 3, (fb.l2[1], 0.0, 0.0), axes="xy")
    return robot, loop


def prescribed_motion(robot, constraints, joints, q, qd, qdd, q_start):
    """The whole tree's motion (q, q_dot, q_dd) for a prescribed motion of the joints ``joints``
    (indices), e.g. a platform trajectory: each row closes the loops by Gauss-Newton on the other
    joints from the previous row (the first from ``q_start`` (n,)), then solves
    ``J_c q_dot = 0`` and ``J_c q_dd = -gamma`` for their rates. ``q``, ``qd``, ``qdd`` are (k,) or
    (T, k) for k prescribed joints; the answers are (n,) or (T, n). Raises SingularError where
    the other joints' rates are not determined (a serial singularity of the mechanism).

    >>> import numpy as np, robodyn as rd
    >>> robot, loops = rd.closed_chain.delta()
    >>> p = robot.home[:3] + [0.05, 0.0, 0.0]                   # the platform 5 cm aside, moving
    >>> q, qd, qdd = rd.closed_chain.prescribed_motion(robot, loops, [0, 1, 2], p, [0.1, 0.0, 0.0],
    ...                                                [0.0, 0.0, 0.0], robot.home)
    >>> bool(np.abs(np.vstack([c.jacobian(robot, q) for c in loops]) @ qd).max() < 1e-12)
    True
    """
    given = np.asarray(list(joints), int)
    if given.ndim != 1 or given.size == 0 or given.min() < 0 or given.max() >= robot.n or len(set(given)) != given.size:
        raise RangeError(f"joints: expected distinct joint indices 0..{robot.n - 1}, got {joints!r}")
    free = np.setdiff1d(np.arange(robot.n), given)
    arrs = [np.asarray(x, dtype=float) for x in (q, qd, qdd)]
    if any(a.shape != arrs[0].shape for a in arrs) or arrs[0].shape[-1:] != (given.size,) or arrs[0].ndim not in (1, 2):
        raise ShapeError(f"q, qd, qdd: expected the same shape ({given.size},) or (T, {given.size}), got "
                         f"{', '.join(str(a.shape) for a in arrs)}")
    if not all(np.all(np.isfinite(a)) for a in arrs):
        raise ShapeError("q, qd, qdd: values must be finite")
    rows = [np.atleast_2d(a) for a in arrs]
    out = np.empty((3, rows[0].shape[0], robot.n))
    qk = _rows(q_start, robot.n, "q_start").astype(float)
    for k, (qg, qdg, qddg) in enumerate(zip(*rows)):
        qk = qk.copy()
        qk[given] = qg
        qk = close(robot, qk, constraints, free)
        _, Jc, _ = _stack(robot, qk, None, constraints)
        Jf = Jc[:, free]
        if np.linalg.matrix_rank(Jf) < free.size:
            raise SingularError(f"prescribed_motion: row {k}: the {free.size} other joints' rates are not determined "
                                "by the loops here (a serial singularity, or not as many loop rows as other joints)")
        qdk = np.zeros(robot.n)
        qdk[given] = qdg
        qdk[free] = np.linalg.lstsq(Jf, -Jc[:, given] @ qdg, rcond=None)[0]
        gamma = _stack(robot, qk, qdk, constraints)[2]
        qddk = np.zeros(robot.n)
        qddk[given] = qddg
        qddk[free] = np.linalg.lstsq(Jf, -gamma - Jc[:, given] @ qddg, rcond=None)[0]
        out[:, k] = qk, qdk, qddk
    return tuple(o if arrs[0].ndim == 2 else o[0] for o in out)


def _rod(name, kind, axis, origin, parent, m, com, length, active=False, qlim=None):
    """A joint carrying a uniform slender rod of mass m [kg] and length [m] whose COM is ``com``
    (body frame) and whose long axis is the largest component of ``com`` (inertia m l^2 / 12
    across it)."""
    along = int(np.argmax(np.abs(com))) if np.any(com) else 2
    inertia = np.full(3, m * length**2 / 12)
    inertia[along] = 1e-6 * m
    return JointSpec(name, kind, origin=origin, axis=axis, parent=parent, mass=m, com=com,
                     inertia=np.diag(inertia), active=active, qlim=qlim)


def _platform_chain(names, mass, inertia):
    """The passive joints carrying a platform (robodyn has no free-flyer joint): prismatic x, y,
    z from the base, then revolutes about the successive x, y, z (``names`` of length 3 or 6);
    the last joint's body is the platform, its frame at the platform pose."""
    kinds = [("P", (1, 0, 0)), ("P", (0, 1, 0)), ("P", (0, 0, 1)), ("R", (1, 0, 0)), ("R", (0, 1, 0)), ("R", (0, 0, 1))]
    joints = []
    for k, name in enumerate(names):
        last = k == len(names) - 1
        joints.append(JointSpec(name, kinds[k][0], axis=kinds[k][1],
                                parent="base" if k == 0 else names[k - 1], mass=mass if last else 0.0,
                                inertia=np.diag(inertia) if last else None, active=False))
    return joints


def _three_masses(mass):
    m = np.asarray(mass, dtype=float)
    if m.shape != (3,) or not np.all(np.isfinite(m) & (m >= 0)):
        raise RangeError(f"mass: expected three finite masses >= 0 [kg], got {mass!r}")
    return tuple(float(v) for v in m)


def delta(delta_robot=None, mass=(1.0, 0.3, 1.0), theta=(0.3, 0.3, 0.3), gravity=(0.0, 0.0, -9.81)):
    """A Delta robot (:class:`robodyn.mechanism.DeltaRobot`, default ``flexpicker_like()``) as a
    tree of three serial legs and a platform, plus three loop closures: ``(robot, loops)``.

    Joints (12): ``platform_x, platform_y, platform_z`` (q1..q3, passive prismatic: the platform
    centre p [m], as ``DeltaRobot.fk``; the three parallelograms keep the platform's
    orientation fixed, which is exactly a translation joint), then per arm i = 1, 2, 3
    ``theta<i>`` (actuated, about t_i at B_i, the angle of ``DeltaRobot``), ``elbow<i>_swing``
    (about t_i at the elbow A_i) and ``elbow<i>_tilt`` (perpendicular: a universal joint). The
    forearm parallelogram is one slender rod of the pair's mass from A_i to P_i; loop i ties its
    end to the platform point r u_i (a spherical pair, "xyz"). ``mass = (upper arm, forearm,
    platform)`` [kg]; arms are uniform rods (COM at mid-length). ``robot.home`` is the assembled
    configuration at the actuated angles ``theta`` [rad].

    >>> import numpy as np, robodyn as rd
    >>> robot, loops = rd.closed_chain.delta()
    >>> robot.n, len(loops), robot.structure[:3]
    (12, 3, 'PPP')
    """
    d = DeltaRobot.flexpicker_like() if delta_robot is None else delta_robot
    m_arm, m_fore, m_plat = _three_masses(mass)
    th = d._theta(theta)
    home = d.fk(th)
    joints = _platform_chain(["platform_x", "platform_y", "platform_z"], m_plat,
                             m_plat * d.r**2 * np.array([0.25, 0.25, 0.5]))
    loops, tilt = [], np.zeros(3)
    for i in range(3):
        frame = transform(rotz(d.phi[i]), d.B[i])
        # the rod at theta seen from the upper arm: the elbow frame's z axis points along it
        rod = (roty(th[i]).T @ rotz(d.phi[i]).T) @ (home + d.r * d.u[i] - d.elbows(th)[i])
        swing = transform(roty(np.arctan2(rod[0], rod[2])), [d.L, 0.0, 0.0])
        tilt[i] = -np.arcsin(rod[1] / np.linalg.norm(rod))      # 0 unless the platform is off the axis
        joints += [_rod(f"theta{i + 1}", "R", (0, 1, 0), frame, "base", m_arm, (d.L / 2, 0, 0), d.L, active=True),
                   JointSpec(f"elbow{i + 1}_swing", "R", origin=swing, axis=(0, 1, 0), active=False),
                   _rod(f"elbow{i + 1}_tilt", "R", (1, 0, 0), None, None, m_fore, (0, 0, d.l / 2), d.l)]
        loops.append(LoopClosure(f"elbow{i + 1}_tilt", (0.0, 0.0, d.l), "platform_z", d.r * d.u[i]))
    q_home = np.zeros(12)
    q_home[:3], q_home[3::3], q_home[5::3] = home, th, tilt
    out = Robot.from_joints(joints, name=d.name, configs={"home": q_home})
    out.gravity = gravity
    return out, loops


def stewart_gough(platform=None, mass=(1.5, 1.0, 10.0), gravity=(0.0, 0.0, -9.81)):
    """A 6-UPS Stewart-Gough platform (:class:`robodyn.mechanism.StewartPlatform`, default
    ``symmetric()``) as a tree of six serial legs and the platform, plus six loop closures:
    ``(robot, loops)``.

    Joints (24): ``platform_x, _y, _z`` (prismatic) and ``platform_rx, _ry, _rz`` (revolutes
    about the successive axes: the platform pose T = trans(x, y, z) Rx Ry Rz): the
    platform's six freedoms as passive joints (robodyn has no free-flyer joint); then per leg
    i = 1..6 ``leg<i>_u1``, ``leg<i>_u2`` (a universal joint at the base point b_i, axes across
    the leg at home) carrying the cylinder, and ``leg<i>`` (actuated prismatic along the leg:
    q = the leg length rho_i [m] of ``StewartPlatform.ik``) carrying the piston, whose frame
    origin is the leg's upper end; loop i ties it to the platform point p_i (a spherical joint).
    ``mass = (cylinder, piston, platform)`` [kg]: cylinder and piston are uniform rods of length
    rho_min (cylinder up from b_i, piston down from the upper end), the platform a disc.
    ``robot.home`` is the platform's home pose, assembled.

    >>> import numpy as np, robodyn as rd
    >>> robot, loops = rd.closed_chain.stewart_gough()
    >>> robot.n, len(loops), robot.structure[:6]
    (24, 6, 'PPPRRR')
    """
    sp = StewartPlatform.symmetric() if platform is None else platform
    m_cyl, m_pis, m_plat = _three_masses(mass)
    legs = sp.legs(sp.home)
    rho = np.linalg.norm(legs, axis=1)
    stroke = float(sp.leg_range[0]) if sp.leg_range else 0.5 * float(rho.min())
    radius = float(np.mean(np.linalg.norm(sp.p, axis=1)))
    names = ["platform_x", "platform_y", "platform_z", "platform_rx", "platform_ry", "platform_rz"]
    joints = _platform_chain(names, m_plat, m_plat * radius**2 * np.array([0.25, 0.25, 0.5]))
    loops = []
    for i in range(6):
        z = legs[i] / rho[i]
        x = np.cross([0.0, 1.0, 0.0], z) if abs(z[1]) < 0.9 else np.cross(z, [1.0, 0.0, 0.0])
        x /= np.linalg.norm(x)
        frame = transform(np.column_stack([x, np.cross(z, x), z]), sp.b[i])
        joints += [JointSpec(f"leg{i + 1}_u1", "R", origin=frame, axis=(1, 0, 0), parent="base", active=False),
                   _rod(f"leg{i + 1}_u2", "R", (0, 1, 0), None, None, m_cyl, (0, 0, stroke / 2), stroke),
                   _rod(f"leg{i + 1}", "P", (0, 0, 1), None, None, m_pis, (0, 0, -stroke / 2), stroke, active=True,
                        qlim=sp.leg_range)]
        loops.append(LoopClosure(f"leg{i + 1}", (0.0, 0.0, 0.0), "platform_rz", sp.p[i]))
    q_home = np.zeros(24)
    q_home[:3], q_home[3:6], q_home[8::3] = sp.home[:3, 3], _xyz_angles(sp.home[:3, :3]), rho
    out = Robot.from_joints(joints, name=sp.name, configs={"home": q_home})
    out.gravity = gravity
    return out, loops


def _xyz_angles(R):
    """(a, b, c) with R = Rx(a) Ry(b) Rz(c)."""
    return np.array([np.arctan2(-R[1, 2], R[2, 2]), np.arcsin(np.clip(R[0, 2], -1, 1)), np.arctan2(-R[0, 1], R[0, 0])])
