"""Physically consistent parameters: least squares under the LMI that every link's 4x4
pseudo-inertia is positive semidefinite (Wensing, Kim & Slotine 2017), with cvxpy.

For link i with inertia I_o about its frame origin, first moment h = m c and mass m,
    J_i = [[ tr(I_o)/2 1 - I_o, h ], [ h^T, m ]] >= 0
is equivalent to m >= 0 and a density-realisable body (the triangle inequalities of the
principal moments about the COM follow). Viscous and Coulomb friction and armature are kept
>= 0. The problem min ||W pi - tau||^2 + lam ||pi - pi_prior||^2 is solved on the R factor of
the QR factorisation of [W | tau] (small), with Clarabel or SCS.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import scipy.optimize

from ._errors import IdentificationError, SolverNotInstalledError
from .friction import FRICTION_MODELS
from .ls import _qr_r, check_samples
from .validation import REFERENCE_HZ, validation_errors


def pseudo_inertia(p10) -> np.ndarray:
    """The 4x4 pseudo-inertia J = [[tr(I)/2 1 - I, h], [h^T, m]] of one link's
    [XX, XY, XZ, YY, YZ, ZZ, mx, my, mz, m] (kg m^2, kg m, kg; Wensing et al. 2017); the link is
    physically realisable when J is positive semi-definite.

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.identification import pseudo_inertia
    >>> p10 = rd.models.planar2r().dynamic_parameters(friction=False, armature=False)[:10]  # link 1
    >>> pseudo_inertia(p10).round(4)  # a 1 kg, 1 m rod along x, its frame at the tip
    array([[ 0.3333,  0.    ,  0.    , -0.5   ],
           [ 0.    ,  0.    ,  0.    ,  0.    ],
           [ 0.    ,  0.    ,  0.    ,  0.    ],
           [-0.5   ,  0.    ,  0.    ,  1.    ]])
    """
    XX, XY, XZ, YY, YZ, ZZ, mx, my, mz, m = np.asarray(p10, dtype=float)
    Io = np.array([[XX, XY, XZ], [XY, YY, YZ], [XZ, YZ, ZZ]])
    J = np.zeros((4, 4))
    J[:3, :3] = 0.5 * np.trace(Io) * np.eye(3) - Io
    J[:3, 3] = J[3, :3] = [mx, my, mz]
    J[3, 3] = m
    return J


def is_physically_consistent(pi, n: int, tol: float = 1e-9) -> bool:
    """True when every link's pseudo-inertia is PSD (eigenvalues >= -tol * scale); ``pi`` a
    standard vector (10 n values first, as ``robot.dynamic_parameters``).

    >>> import robodyn as rd
    >>> from robodyn.identification import is_physically_consistent
    >>> pi = rd.models.planar2r().dynamic_parameters(friction=False, armature=False)
    >>> is_physically_consistent(pi, 2)
    True
    >>> pi[9] = -1.0  # link 1 with a mass of -1 kg
    >>> is_physically_consistent(pi, 2)
    False
    """
    p = np.asarray(pi, float)[: 10 * n].reshape(n, 10)
    for row in p:
        ev = np.linalg.eigvalsh(pseudo_inertia(row))
        if ev.min() < -tol * max(1.0, np.abs(ev).max()):
            return False
    return True


def _solver():
    try:
        import cvxpy as cp
    except ImportError:  # pragma: no cover - depends on the environment
        raise SolverNotInstalledError("physically_consistent needs cvxpy (pip install cvxpy clarabel)") from None
    have = cp.installed_solvers()
    for s in ("CLARABEL", "SCS"):
        if s in have:
            return cp, s
    raise SolverNotInstalledError(f"physically_consistent needs the conic solver Clarabel or SCS (installed: {', '.join(have)}); pip install clarabel")


@dataclass
class ConsistentResult:
    """``parameters`` (standard vector, dynamic_parameters layout, friction/armature appended),
    ``robot`` (a copy carrying them), ``predict(q, qd, qdd)``, ``rel_error`` on the data,
    ``solver``, ``status``.

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.identification import physically_consistent
    >>> r = rd.models.planar2r(); rng = np.random.default_rng(0)
    >>> q, qd, qdd = rng.uniform(-2, 2, (100, 2)), rng.uniform(-2, 2, (100, 2)), rng.uniform(-4, 4, (100, 2))
    >>> res = physically_consistent(r, q, qd, qdd, r.inverse_dynamics(q, qd, qdd), friction=False)
    >>> res.parameters.shape, res.status, res.is_feasible()  # 10 parameters per link
    ((20,), 'optimal', True)
    >>> res.predict(q[:3], qd[:3], qdd[:3]).shape  # N m
    (3, 2)
    """

    parameters: np.ndarray
    robot: object
    rel_error: float
    solver: str
    status: str
    friction: bool
    armature: bool
    coulomb: object
    friction_fit: object = None
    friction_model: str = "linear"
    history: list = None

    def predict(self, q, qd, qdd) -> np.ndarray:
        """Predicted torques (n,) or (N, n) [N m]: the regressor times ``parameters`` (+ the
        nonlinear friction of ``friction_fit``)."""
        Y = self.robot.regressor(q, qd, qdd, friction=self.friction, armature=self.armature, coulomb=self.coulomb)
        if self.friction_fit is None:
            return Y @ self.parameters
        return Y @ self.parameters + self.friction_fit.torque(qd, q, qdd)

    def errors(self, data, reference_hz: float | None = REFERENCE_HZ):
        """Validation figures on prepared data against the fixed reference, the fit's filter and
        the unfiltered torques (a :class:`ValidationErrors`; see ``LSResult.errors``)."""
        return validation_errors(self.predict, data, reference_hz)

    def is_feasible(self, tol: float = 1e-7) -> bool:
        return is_physically_consistent(self.parameters, self.robot.dof, tol)


def _robot_with(robot, pi, n, friction, armature, coulomb_law):
    new = robot.with_dynamic_parameters(pi[: 10 * n])
    off = 10 * n
    over = {}
    if friction:
        over["viscous"] = pi[off:off + n]
        if coulomb_law == "asymmetric":
            tp, tm = pi[off + n:off + 2 * n], pi[off + 2 * n:off + 3 * n]
            over["coulomb"], over["coulomb_asym"] = (tp - tm) / 2, (tp + tm) / 2
            off += 3 * n
        else:
            over["coulomb"] = pi[off + n:off + 2 * n]
            off += 2 * n
        over["friction_offset"] = pi[off:off + n]
        off += n
    if armature:
        g = np.asarray(robot._desc["gear_ratio"], float)
        over["motor_inertia"] = pi[off:off + n] / g ** 2
    if over:
        new = new._rebuild(**over)  # a DH robot's table takes the friction and armature too
    return new


def physically_consistent(robot, q, qd, qdd, tau, prior=None, regularization: float = 1e-6, friction: bool = True,
                          armature: bool = False, coulomb=None, epsilon: float = 0.0, solver: str | None = None,
                          friction_model: str = "linear", iterations: int = 4, position_terms: int = 0) -> ConsistentResult:
    """Standard parameters of every link (mass > 0, a realisable inertia) that fit the data.

    ``prior``: a standard vector (default ``robot.dynamic_parameters(friction, armature)``, the
    CAD values) that the solution is pulled towards: the cost is ||R pi - z|| / ||z|| +
    sqrt(regularization / p) ||(pi - prior) / max(|prior|, 0.01)|| (R, z from the QR of
    [W | tau]); ``epsilon``: J_i >= epsilon 1 (strict feasibility margin).

    ``friction_model="sigmoid"`` or ``"stribeck"`` (see :mod:`robodyn.identification.friction`):
    starts from the variable-projection estimate of ``least_squares(..., friction_model=...)``
    and alternates (at most ``iterations`` rounds, until the relative error gains less than
    0.01 % of itself): with the nonlinear friction parameters fixed, the LMI problem above on
    the rigid body (and armature) with the friction columns evaluated (Fv, phi1 / Fc >= 0);
    then, the rigid body fixed, each joint's friction by bounded least squares (theta within
    the law's bounds); ``position_terms`` as in ``least_squares``. ``prior`` then holds the
    rigid-body (and armature) parameters only, and only they are pulled towards it;
    ``.friction_fit`` the friction, ``.history`` the relative error of each round.

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.identification import physically_consistent
    >>> r = rd.models.planar2r(); rng = np.random.default_rng(0)
    >>> q, qd, qdd = rng.uniform(-2, 2, (100, 2)), rng.uniform(-2, 2, (100, 2)), rng.uniform(-4, 4, (100, 2))
    >>> res = physically_consistent(r, q, qd, qdd, r.inverse_dynamics(q, qd, qdd, friction=False, armature=False), friction=False)
    >>> res.is_feasible(), bool(res.rel_error < 1e-3)
    (True, True)
    """
    cp, default_solver = _solver()
    solver = solver or default_solver
    q, qd, qdd, tau = check_samples(robot, q, qd, qdd, tau)
    if friction_model not in FRICTION_MODELS:
        raise IdentificationError(f"physically_consistent: friction_model must be one of {', '.join(repr(m) for m in FRICTION_MODELS)}, got {friction_model!r}")
    if int(position_terms) and friction_model == "linear":
        raise IdentificationError("physically_consistent: position_terms needs a nonlinear friction_model ('sigmoid', 'stribeck' or 'sigmoid_lag')")
    if friction_model != "linear":
        return _consistent_nonlinear(cp, solver, robot, q, qd, qdd, tau, prior, regularization, armature, epsilon, friction_model, iterations,
                                     position_terms)
    n = robot.dof
    law = coulomb if coulomb is not None else ("asymmetric" if "Fc+1" in robot.regressor_names() else "sign")
    W = robot.regressor(q, qd, qdd, friction=friction, armature=armature, coulomb=law)
    p = W.shape[-1]
    A = W.reshape(-1, p)
    y = tau.reshape(-1)
    prior = robot.dynamic_parameters(friction=friction, armature=armature, coulomb=law) if prior is None else np.asarray(prior, float)
    if prior.shape != (p,):
        raise IdentificationError(f"physically_consistent: prior must have {p} values (dynamic_parameters layout), got {prior.shape}")
    off = 10 * n
    nonneg, ordered = [], []
    if friction:
        nonneg += list(range(off, off + n))
        if law == "asymmetric":
            ordered = [(off + n + j, off + 2 * n + j) for j in range(n)]
            off += 3 * n
        else:
            nonneg += list(range(off + n, off + 2 * n))
            off += 2 * n
        off += n
    if armature:
        nonneg += list(range(off, off + n))
    sol, status = _lmi_fit(cp, solver, A, y, prior, n, nonneg, ordered, regularization, epsilon)
    new = _robot_with(robot, sol, n, friction, armature, law)
    e = A @ sol - y
    return ConsistentResult(parameters=sol, robot=new, rel_error=float(np.linalg.norm(e) / np.linalg.norm(y)), solver=solver,
                            status=status, friction=friction, armature=armature, coulomb=law)


def _lmi_fit(cp, solver, A, y, prior, n, nonneg, ordered, regularization, epsilon, pulled=None):
    # min ||A pi - y|| / ||y|| + sqrt(reg / p) ||(pi - prior) / max(|prior|, 0.01)|| under J_i >= epsilon 1 for
    # the 10 n rigid-body parameters first in pi, pi[nonneg] >= 0 and pi[a] >= pi[b] for (a, b) in ordered;
    # solved on the R factor of [A | y]; returns (pi, status)
    p = A.shape[1]
    R = _qr_r(A, y)
    R11, z = R[:p, :p], R[:p, p]
    # normalised data term, variables scaled by the column norms (floored: unexcited columns)
    zn = max(float(np.linalg.norm(z)), 1e-300)
    Rn, zs = R11 / zn, z / zn
    scale = np.linalg.norm(Rn, axis=0)
    scale = np.maximum(scale, 1e-6 * scale.max())
    x = cp.Variable(p)
    pi = cp.multiply(x, 1.0 / scale)
    w = 1.0 / np.maximum(np.abs(prior), 1e-2)
    if pulled is not None:  # only the first `pulled` parameters are pulled towards the prior
        w[pulled:] = 0.0
    # the data term sqrt(||R pi - z||^2 + 1e-7^2): an exact fit (noiseless data) leaves the second-order
    # cone's apex, where Clarabel fails, and 1e-7 of ||z|| changes no realistic fit
    cost = cp.norm(cp.hstack([Rn @ pi - zs, np.array([1e-7])])) + np.sqrt(regularization) * cp.norm(cp.multiply(pi - prior, w)) / np.sqrt(p)
    cons = []
    for i in range(n):
        XX, XY, XZ, YY, YZ, ZZ, mx, my, mz, m = [pi[10 * i + k] for k in range(10)]
        tr = (XX + YY + ZZ) / 2
        J = cp.bmat([[tr - XX, -XY, -XZ, mx], [-XY, tr - YY, -YZ, my], [-XZ, -YZ, tr - ZZ, mz], [mx, my, mz, m]])
        cons.append((J + J.T) / 2 >> epsilon * np.eye(4))
    if nonneg:
        cons.append(pi[np.asarray(nonneg)] >= 0)
    if ordered:
        a, b = np.array(ordered).T
        cons.append(pi[a] >= pi[b])
    prob = cp.Problem(cp.Minimize(cost), cons)
    try:
        prob.solve(solver=solver)
    except cp.error.SolverError as e:
        # Clarabel can stop short ("insufficient progress") at a near-exact fit of noiseless data: SCS then
        other = [o for o in ("SCS",) if o != solver and o in cp.installed_solvers()]
        if not other:
            raise IdentificationError(f"physically_consistent: the solver {solver} failed: {e}") from None
        try:
            prob.solve(solver=other[0], eps_abs=1e-9, eps_rel=1e-9, max_iters=20000)
        except cp.error.SolverError as e2:
            raise IdentificationError(f"physically_consistent: the solvers {solver} and {other[0]} failed: {e}; {e2}") from None
    if prob.status not in ("optimal", "optimal_inaccurate") or x.value is None:
        raise IdentificationError(f"physically_consistent: the solver {solver} ended with status {prob.status!r}")
    return x.value / scale, prob.status


def _fit_joint_friction(law, qd, e, c0, theta0, q=None, qdd=None, keep=None):
    # one joint's friction (c, theta) to the torque e (N,) left by the rigid body, within the law's
    # bounds (theta) and c[nonnegative] >= 0: scipy.optimize.least_squares, analytic Jacobian; only the
    # c with keep (m,) true are fitted, the others stay as given (c0)
    m = c0.size
    kc = np.ones(m, bool) if keep is None else np.asarray(keep, bool)
    mk = int(kc.sum())
    lo = np.r_[np.full(m, -np.inf), law.lower]
    hi = np.r_[np.full(m, np.inf), law.upper]
    lo[list(law.nonnegative)] = 0.0
    sel = np.r_[kc, np.ones(theta0.size, bool)]
    lo, hi = lo[sel], hi[sel]
    x0 = np.clip(np.r_[c0[kc], theta0], lo, hi)
    cols = lambda x: law.columns(qd, x[mk:], q, qdd)

    def fun(x):
        return cols(x)[0][:, kc] @ x[:mk] - e

    def jac(x):
        G, dG = cols(x)
        return np.hstack([G[:, kc], np.einsum("spk,p->sk", dG[:, kc], x[:mk])])

    sol = scipy.optimize.least_squares(fun, x0, jac=jac, bounds=(lo, hi), x_scale="jac", method="trf", max_nfev=200)
    c = c0.copy()
    c[kc] = sol.x[:mk]
    return c, sol.x[mk:]


def _consistent_nonlinear(cp, solver, robot, q, qd, qdd, tau, prior, regularization, armature, epsilon, model, iterations, position=False):
    # alternate: the nonlinear friction parameters fixed (from varpro, then from the last friction step),
    # the LMI problem on the rigid body with the friction columns evaluated; then the rigid body fixed,
    # each joint's friction by bounded least squares
    from .friction import FrictionFit, _blocks, _spread, friction_law
    from .ls import least_squares

    law = friction_law(model, position)
    N, n = q.shape
    start = least_squares(robot, q, qd, qdd, tau, armature=armature, friction_model=model, position_terms=position)
    c, theta = start.friction_fit.c.copy(), start.friction_fit.theta.copy()
    keep = (~np.isnan(start.friction_fit.c_std)).astype(float)  # (n, m): 0 for position terms in the rigid body's span
    for kk in law.nonnegative:
        c[:, kk] = np.maximum(c[:, kk], 0.0)
    Yr = robot.regressor(q, qd, qdd, friction=False, armature=armature)
    pr = Yr.shape[-1]
    prior = robot.dynamic_parameters(friction=False, armature=armature) if prior is None else np.asarray(prior, float)
    if prior.shape != (pr,):
        raise IdentificationError(f"physically_consistent: with friction_model={model!r} the prior holds the {pr} rigid-body"
                                  f"{' and armature' if armature else ''} parameters (dynamic_parameters(friction=False) layout), got {prior.shape}")
    m = len(law.linear)
    kf = keep.T.reshape(-1) > 0  # the friction columns identified (kind-major, as _spread)
    at = np.cumsum(kf) - 1  # their places among the kept columns
    nonneg = [pr + int(at[kk * n + j]) for kk in law.nonnegative for j in range(n) if kf[kk * n + j]]
    nonneg += list(range(10 * n, 11 * n)) if armature else []
    y = tau.reshape(-1)
    history, status = [], ""
    for _ in range(max(1, iterations)):
        G = _blocks(law, qd, theta, np.ones(n), q, qdd)[0]
        A = np.hstack([Yr.reshape(N * n, pr), _spread(G)[:, kf]])
        sol, status = _lmi_fit(cp, solver, A, y, np.concatenate([prior, c.T.reshape(-1)[kf]]), n, nonneg, [], regularization, epsilon,
                              pulled=pr)
        cf = np.zeros(m * n)
        cf[kf] = sol[pr:]
        pi_r, c = sol[:pr], cf.reshape(m, n).T
        e = tau - Yr @ pi_r
        for j in range(n):
            c[j], theta[j] = _fit_joint_friction(law, qd[:, j], e[:, j], c[j], theta[j], q[:, j], qdd[:, j], keep[j] > 0)
        fit = FrictionFit(law, c.copy(), theta.copy(), np.full_like(c, np.nan), np.full_like(theta, np.nan))
        history.append(float(np.linalg.norm(e - fit.torque(qd, q, qdd)) / np.linalg.norm(tau)))
        if len(history) > 1 and history[-2] - history[-1] < 1e-4 * history[-2]:
            break
    new = robot.with_dynamic_parameters(pi_r[: 10 * n])
    return ConsistentResult(parameters=pi_r, robot=new, rel_error=history[-1], solver=solver, status=status, friction=False,
                            armature=armature, coulomb=None, friction_fit=fit, friction_model=model, history=history)
