"""Excitation trajectories: finite Fourier series per joint (Swevers, Ganseman, Tukel, De Schutter
& Van Brussel 1997), optimised for a well-conditioned base regressor under joint limits.

    q_j(t) = q0_j + sum_l a_jl / (wf l) sin(wf l t) - b_jl / (wf l) cos(wf l t)

periodic with period 2 pi / wf; qd and qdd follow analytically. The coefficients minimise
cond(W) (or -log det(W^T W) / b, D-optimality) of the column-scaled base regressor W stacked
over one period, subject to position, velocity and acceleration limits on the samples
(scipy.optimize.minimize, SLSQP).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.optimize

from ..trajectory._laws import Law
from ..trajectory.core import Trajectory
from ._errors import IdentificationError
from .base import base_parameters


class FourierLaw(Law):
    """One joint's finite Fourier series (coefficients a, b of L harmonics, offset q0):
    q(t) = q0 + sum_l (a_l / (l wf)) sin(l wf t) - (b_l / (l wf)) cos(l wf t), wf in rad/s.
    ``eval(t)`` gives (q, qd, qdd, qddd); ``duration`` is one period 2 pi / wf [s].

    >>> import numpy as np
    >>> from robodyn.identification import FourierLaw
    >>> law = FourierLaw([1.0], [0.0], wf=2.0, q0=0.0)  # q = 0.5 sin(2 t) rad
    >>> law.duration == np.pi
    True
    >>> [round(float(v), 12) for v in law.eval(np.pi / 4)]  # q, qd, qdd, qddd at t = pi/4 s
    [0.5, 0.0, -2.0, -0.0]
    """

    def __init__(self, a, b, wf: float, q0: float):
        self.a, self.b, self.wf, self.q0 = np.asarray(a, float), np.asarray(b, float), float(wf), float(q0)
        self.duration = 2 * np.pi / self.wf

    def eval(self, t):
        t = np.asarray(t, dtype=float)
        w = self.wf * np.arange(1, self.a.size + 1)
        s, c = np.sin(t[..., None] * w), np.cos(t[..., None] * w)
        q = self.q0 + (s * self.a / w - c * self.b / w).sum(-1)
        qd = (c * self.a + s * self.b).sum(-1)
        qdd = (-s * self.a * w + c * self.b * w).sum(-1)
        qddd = (-c * self.a * w ** 2 - s * self.b * w ** 2).sum(-1)
        return q, qd, qdd, qddd


def fourier_states(coef: np.ndarray, wf: float, q0: np.ndarray, t: np.ndarray):
    """q, qd, qdd (N, n) of the series with coefficients coef (n, 2, L) ([a; b] per joint),
    fundamental ``wf`` [rad/s], offsets ``q0`` (n,) [rad], times ``t`` (N,) [s].

    >>> import numpy as np
    >>> from robodyn.identification import fourier_states
    >>> coef = np.zeros((2, 2, 1)); coef[0, 0, 0] = 1.0  # joint 1: q = 0.5 sin(2 t)
    >>> q, qd, qdd = fourier_states(coef, 2.0, np.zeros(2), np.array([0.0, np.pi / 4]))
    >>> q.shape, q[1], qdd[1]
    ((2, 2), array([0.5, 0. ]), array([-2.,  0.]))
    """
    L = coef.shape[2]
    w = wf * np.arange(1, L + 1)
    s, c = np.sin(np.outer(t, w)), np.cos(np.outer(t, w))  # (N, L)
    a, b = coef[:, 0, :], coef[:, 1, :]
    q = q0 + s @ (a / w).T - c @ (b / w).T
    qd = c @ a.T + s @ b.T
    qdd = -s @ (a * w).T + c @ (b * w).T
    return q, qd, qdd


@dataclass
class Excitation:
    """An optimised excitation: ``coefficients`` (n, 2, L), ``wf`` [rad/s], ``q0`` (n,),
    ``cond`` (condition number of the column-scaled base regressor on ``t``), ``trajectory``
    (a :class:`robodyn.trajectory.Trajectory` over one period), ``criterion``, ``iterations``.
    ``period`` is 2 pi / wf [s]; ``evaluate(t)`` gives (q, qd, qdd), each (N, n).

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.identification import excitation
    >>> ex = excitation(rd.models.planar2r(), harmonics=2, wf=2.0, friction=False, maxiter=15, progress=False)
    >>> ex.coefficients.shape, round(ex.period, 4)  # (n, 2, L); s
    ((2, 2, 2), 3.1416)
    >>> q, qd, qdd = ex.evaluate([0.0, ex.period])
    >>> q.shape, bool(np.allclose(q[0], q[1]))  # periodic
    ((2, 2), True)
    """

    coefficients: np.ndarray
    wf: float
    q0: np.ndarray
    cond: float
    trajectory: Trajectory
    criterion: str
    iterations: int
    t: np.ndarray

    @property
    def period(self) -> float:
        return 2 * np.pi / self.wf

    def evaluate(self, t):
        """(q, qd, qdd) at times t (s), periodic."""
        return fourier_states(self.coefficients, self.wf, self.q0, np.atleast_1d(np.asarray(t, float)))

    def to_csv(self, path, rate: float = 100.0):
        """Write t, q1..qn, qd1..qdn, qdd1..qddn over one period at ``rate`` Hz."""
        from .data import save_log

        t = np.arange(0.0, self.period, 1.0 / rate)
        q, qd, qdd = self.evaluate(t)
        return save_log(path, t, q, np.zeros_like(q), qd=qd, qdd=qdd)


def _limits(robot, limits):
    n = robot.dof
    lo, hi = np.array(robot.qlim, dtype=float)
    vmax = robot.vmax
    amax = np.full(n, np.inf)
    if limits:
        if "q" in limits:
            lo, hi = np.asarray(limits["q"], float)
        vmax = np.broadcast_to(np.asarray(limits.get("qd", vmax), float), (n,)).copy()
        amax = np.broadcast_to(np.asarray(limits.get("qdd", amax), float), (n,)).copy()
    unl = np.where(np.array(robot.joint_types) == "R", np.pi, 1.0)
    lo = np.where(np.isfinite(lo), lo, -unl)
    hi = np.where(np.isfinite(hi), hi, unl)
    vmax = np.where(np.isfinite(vmax), vmax, 3.0)
    amax = np.where(np.isfinite(amax), amax, 15.0)
    return lo, hi, vmax, amax


def excitation(robot, harmonics: int = 5, wf: float = 0.15 * np.pi, q0=None, limits: dict | None = None,
               friction: bool = True, armature: bool = False, criterion: str = "cond", samples: int = 120,
               maxiter: int = 60, margin: float = 0.05, rng=0, progress: bool = True, base=None,
               z_min: float | None = None) -> Excitation:
    """Optimise a finite-Fourier-series excitation (Swevers et al. 1997) for ``robot``.

    ``harmonics`` L per joint, fundamental ``wf`` [rad/s] (period 2 pi / wf), offsets ``q0``
    (default: the middle of the joint ranges), ``limits`` a dict with optional ``"q"`` (2, n),
    ``"qd"`` (n,), ``"qdd"`` (n,) (default: the robot's qlim and vmax; 3 rad/s and 15 rad/s^2
    where none is given), kept with a relative ``margin``. ``criterion``: ``"cond"`` (condition
    number of the column-scaled base regressor) or ``"d-optimal"`` (-log det). A tqdm progress
    bar shows the iterations (``progress=False`` hides it). ``z_min`` [m]: a Cartesian bound, every
    link frame origin and the tool stay above the plane z = z_min of the world frame (a table or
    the floor; frames 1.. and the tool, from ``fk_all``).

    >>> import robodyn as rd
    >>> from robodyn.identification import excitation
    >>> ex = excitation(rd.models.planar2r(), harmonics=2, wf=2.0, friction=False, maxiter=15, progress=False)
    >>> bool(ex.cond < 50), ex.trajectory.n
    (True, 2)
    """
    from tqdm.auto import tqdm

    if criterion not in ("cond", "d-optimal"):
        raise IdentificationError(f"excitation: criterion must be 'cond' or 'd-optimal', got {criterion!r}")
    if harmonics < 1 or not wf > 0:
        raise IdentificationError(f"excitation: need harmonics >= 1 and wf > 0, got {harmonics}, {wf}")
    n, L = robot.dof, int(harmonics)
    lo, hi, vmax, amax = _limits(robot, limits)
    span = (hi - lo) * (1 - margin)
    lo_m, hi_m = lo + (hi - lo) * margin / 2, hi - (hi - lo) * margin / 2
    vmax_m, amax_m = vmax * (1 - margin), amax * (1 - margin)
    q0 = (lo + hi) / 2 if q0 is None else np.asarray(q0, dtype=float)
    if q0.shape != (n,) or np.any(q0 < lo_m) or np.any(q0 > hi_m):
        raise IdentificationError(f"excitation: q0 must be (n,) inside the joint limits (with the margin), got {q0}")
    bp = base or base_parameters(robot, friction=friction, armature=armature)
    t = np.linspace(0, 2 * np.pi / wf, samples, endpoint=False)
    w = wf * np.arange(1, L + 1)

    def states(x):
        return fourier_states(x.reshape(n, 2, L), wf, q0, t)

    def crit(x):
        q, qd, qdd = states(x)
        W = bp.regressor(q, qd, qdd).reshape(-1, bp.count)
        W = W / np.maximum(np.linalg.norm(W, axis=0), 1e-12)
        s = np.linalg.svd(W, compute_uv=False)
        if criterion == "cond":
            return float(np.log(s[0] / max(s[-1], 1e-300)))
        return float(-2 * np.sum(np.log(np.maximum(s, 1e-300))) / s.size)

    def cons(x):
        q, qd, qdd = states(x)
        parts = [(q - lo_m).ravel(), (hi_m - q).ravel(), (vmax_m - np.abs(qd)).ravel(), (amax_m - np.abs(qdd)).ravel()]
        if z_min is not None:
            parts.append((robot.fk_all(q)[:, 1:, 2, 3] - z_min).ravel())
        return np.concatenate(parts)

    # a feasible random start: amplitudes scaled into the limits
    g = np.random.default_rng(rng)
    x0 = g.normal(size=(n, 2, L))
    for _ in range(60):
        q, qd, qdd = fourier_states(x0, wf, q0, t)
        ratio = max(np.max(np.abs(q - q0) / np.maximum(np.minimum(q0 - lo_m, hi_m - q0), 1e-9)),
                    np.max(np.abs(qd) / vmax_m), np.max(np.abs(qdd) / amax_m))
        if ratio <= 0.9 and (z_min is None or np.all(cons(x0.ravel())[-samples * robot.dof:] >= 0)):
            break
        x0 = x0 * 0.9 / max(ratio, 1.0 + 1e-9) if ratio > 0.9 else x0 * 0.7
    bar = tqdm(total=maxiter, desc="excitation", disable=not progress, leave=False)
    it = [0]

    def step(xk):
        it[0] += 1
        bar.update(1)
        bar.set_postfix(cond=f"{np.exp(crit(xk)):.4g}" if criterion == "cond" else f"{crit(xk):.4g}")

    try:
        sol = scipy.optimize.minimize(crit, x0.ravel(), method="SLSQP", constraints=[{"type": "ineq", "fun": cons}],
                                      options={"maxiter": maxiter, "ftol": 1e-6}, callback=step)
    finally:
        bar.close()
    x = sol.x if np.all(cons(sol.x) >= -1e-6) else x0.ravel()
    if np.any(cons(x) < -1e-6):
        raise IdentificationError("excitation: no trajectory found within the limits (and z_min); relax them or change q0")
    coef = x.reshape(n, 2, L)
    q, qd, qdd = states(x)
    W = bp.regressor(q, qd, qdd).reshape(-1, bp.count)
    W = W / np.maximum(np.linalg.norm(W, axis=0), 1e-12)
    s = np.linalg.svd(W, compute_uv=False)
    laws = [FourierLaw(coef[j, 0], coef[j, 1], wf, q0[j]) for j in range(n)]
    traj = Trajectory(laws, duration=2 * np.pi / wf, t=t, name="Fourier excitation")
    traj.info["cond"] = float(s[0] / s[-1])
    return Excitation(coefficients=coef, wf=float(wf), q0=q0, cond=float(s[0] / s[-1]), trajectory=traj,
                      criterion=criterion, iterations=it[0], t=t)
