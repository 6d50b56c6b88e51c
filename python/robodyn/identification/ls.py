"""Simultaneous least squares on the base regressor: ordinary (OLS) and Gautier's weighted
(WLS) estimates, solved through a QR factorisation (never the normal equations): CholeskyQR2
where its error bound holds (Yamamoto et al. 2015: orthogonality and residual to rounding, as
Householder; all BLAS-3), else Householder QR."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from ._errors import IdentificationError
from .base import BaseParameters, base_parameters
from .friction import FRICTION_MODELS, FrictionFit, covariance_diag, friction_law, varpro
from .validation import REFERENCE_HZ, joint_errors, plot_residuals, validation_errors


#: the largest |q|, |qd|, |qdd|, |tau| a sample may have (SI units)
MAX_SAMPLE = 1e12


def check_samples(robot, q, qd, qdd, tau):
    """(N, n) float arrays of q, qd, qdd, tau with matching lengths and finite values."""
    n = robot.dof
    out = []
    for what, x in (("q", q), ("qd", qd), ("qdd", qdd), ("tau", tau)):
        a = np.asarray(x, dtype=float)
        if a.ndim == 1 and a.size == n:
            a = a[None, :]
        if a.ndim != 2 or a.shape[1] != n:
            raise IdentificationError(f"{what}: expected shape (N, {n}) for this {n}-DOF robot, got {a.shape}")
        if out and a.shape[0] != out[0].shape[0]:
            raise IdentificationError(f"{what} has {a.shape[0]} samples but q has {out[0].shape[0]} (lengths must match)")
        bad = np.argwhere(~np.isfinite(a))
        if bad.size:
            k, j = bad[0]
            raise IdentificationError(f"{what}[{k}, q{j + 1}] is {a[k, j]} (sample {k}; values must be finite)")
        big = np.argwhere(np.abs(a) > MAX_SAMPLE)
        if big.size:  # the regressor multiplies samples: beyond this its products overflow
            k, j = big[0]
            raise IdentificationError(f"{what}[{k}, q{j + 1}] is {a[k, j]:g} (sample {k}; values must lie within "
                                      f"+-{MAX_SAMPLE:g} in SI units)")
        out.append(a)
    return out


def _unexcited(Rs: np.ndarray, names: list, rank: int) -> list:
    # the parameters that carry the (near) null space of the column-scaled R: not excited
    _, _, vt = np.linalg.svd(Rs)
    null = np.abs(vt[rank:])
    return [names[k] for k in sorted(set(int(np.argmax(v)) for v in null))]


@dataclass
class LSResult:
    """A least-squares identification: ``beta`` (base estimate), ``std`` and ``rel_std`` (sigma
    and sigma % per parameter), ``cond`` (condition number of the base regressor, of the weighted
    one for WLS), ``rms`` (residual RMS per joint), ``rel_rms`` (residual / measured RMS per
    joint, a fraction), ``rel_error`` (overall ||tau - tau_hat|| / ||tau||, a fraction: 0.05 is
    5 %, the percent ``robodyn identify`` prints), ``sigma_joint`` (per-joint noise
    estimates), ``base`` (the :class:`BaseParameters`). With a nonlinear friction model
    (``friction_model="sigmoid"`` or ``"stribeck"``) ``base`` holds the rigid-body base parameters
    only, ``beta`` / ``std`` continue with the friction parameters linear in the torque
    (``names``), and ``friction_fit`` (a :class:`FrictionFit`) holds all friction parameters,
    the nonlinear ones too, with their sigma.

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.identification import least_squares
    >>> r = rd.models.planar2r(); rng = np.random.default_rng(0)
    >>> q, qd, qdd = rng.uniform(-2, 2, (200, 2)), rng.uniform(-2, 2, (200, 2)), rng.uniform(-4, 4, (200, 2))
    >>> tau = r.inverse_dynamics(q, qd, qdd)  # N m
    >>> res = least_squares(r, q, qd, qdd, tau, friction=False)
    >>> res.names[:3], res.beta[:3].round(4) + 0.0  # ZZ1R [kg m^2], MX1R [kg m], MY1 [kg m] (+ 0.0: no -0.)
    (['ZZ1R', 'MX1R', 'MY1'], array([-1.6667,  1.5   ,  0.    ]))
    >>> res.predict(q, qd, qdd).shape, bool(res.errors(q, qd, qdd, tau)["rel_error"] < 1e-12)
    ((200, 2), True)
    """

    base: BaseParameters
    beta: np.ndarray
    std: np.ndarray
    rel_std: np.ndarray
    cond: float
    rms: np.ndarray
    rel_rms: np.ndarray
    rel_error: float
    sigma_joint: np.ndarray
    weighted: bool
    samples: int
    _data: tuple = field(default=None, repr=False)
    friction_fit: FrictionFit | None = None
    friction_model: str = "linear"

    @property
    def names(self) -> list:
        if self.friction_fit is None:
            return self.base.names
        n = self.base.robot.dof
        return self.base.names + self.friction_fit.law.names(n)[: len(self.friction_fit.law.linear) * n]

    def predict(self, q, qd, qdd) -> np.ndarray:
        """Predicted torques Y_base(q, qd, qdd) beta (+ the nonlinear friction): (n,) or (N, n)."""
        if self.friction_fit is None:
            return self.base.regressor(q, qd, qdd) @ self.beta
        return self.base.regressor(q, qd, qdd) @ self.beta[: self.base.count] + self.friction_fit.torque(qd, q, qdd)

    def errors(self, q, qd=None, qdd=None, tau=None, reference_hz: float | None = REFERENCE_HZ):
        """Validation figures on other data.

        ``errors(val)`` with ``val`` from :func:`prepare` (e.g. ``prepare(...).split(0.7)[1]``):
        a :class:`ValidationErrors` against three references, each labelled: the samples prepared
        again at ``reference_hz`` (10 Hz; independent of the fit's filter, and what
        ``v["rel_error"]`` reads), as prepared for the fit (its own filter), and the measured
        torques unfiltered. ``errors(q, qd, qdd, tau)`` with arrays: a dict of per-joint ``rms``,
        ``rel_rms`` and the overall ``rel_error`` against the torques given."""
        from .data import Prepared

        if isinstance(q, Prepared):
            return validation_errors(self.predict, q, reference_hz)
        q, qd, qdd, tau = check_samples(self.base.robot, q, qd, qdd, tau)
        return joint_errors(tau, self.predict(q, qd, qdd))

    def table(self) -> str:
        """The base parameters with sigma % (one line each); the friction parameters with sigma
        after them for a nonlinear friction model."""
        w = max(len(s) for s in self.names)
        lines = [f"{'parameter':<{w}}  {'estimate':>13}  {'sigma %':>8}"]
        lines += [f"{nm:<{w}}  {b:13.6g}  {r:8.2f}" for nm, b, r in zip(self.names, self.beta, self.rel_std)]
        if self.friction_fit is not None:
            lines += ["", f"{self.friction_model} friction:", self.friction_fit.table()]
        return "\n".join(lines)

    def plot(self, q=None, qd=None, qdd=None, tau=None, t=None, title: str | None = None, kind: str = "torques",
             reference_hz: float | None = REFERENCE_HZ):
        """``kind="torques"``: measured and predicted torques per joint (the identification data by
        default, or the data given: arrays, or prepared data as ``plot(val)``);
        ``kind="residuals"``: for prepared data, per joint the power spectral density of the
        measured torque and of the residual (unfiltered and against the ``reference_hz``
        reference) and the residual's autocorrelation, to see what the model misses. Returns the
        matplotlib figure (pyplot knows it)."""
        import matplotlib.pyplot as plt

        from .data import Prepared

        if kind not in ("torques", "residuals"):
            raise IdentificationError(f"plot: kind must be 'torques' or 'residuals', got {kind!r}")
        if kind == "residuals":
            if not isinstance(q, Prepared):
                raise IdentificationError("plot(kind='residuals') needs prepared data (identification.prepare), e.g. res.plot(val, kind='residuals')")
            return plot_residuals(self.base.robot, self.predict, q, reference_hz, title)
        if isinstance(q, Prepared):
            q, qd, qdd, tau, t = q.q, q.qd, q.qdd, q.tau, (q.t if t is None else t)
        if q is None:
            q, qd, qdd, tau = self._data
        q, qd, qdd, tau = check_samples(self.base.robot, q, qd, qdd, tau)
        pred = self.predict(q, qd, qdd)
        n = q.shape[1]
        x = np.arange(q.shape[0]) if t is None else np.asarray(t)
        fig, axes = plt.subplots(n, 1, figsize=(9, 1.6 * n + 1.0), sharex=True, squeeze=False, layout="constrained")
        unit = lambda j: "N" if self.base.robot.joint_types[j] == "P" else "N m"
        for j, ax in enumerate(axes[:, 0]):
            ax.plot(x, tau[:, j], lw=0.8, label="measured")
            ax.plot(x, pred[:, j], lw=0.8, ls="--", label="predicted")
            ax.set_ylabel(f"tau{j + 1} [{unit(j)}]")
            ax.grid(alpha=0.3)
        axes[-1, 0].set_xlabel("time [s]" if t is not None else "sample")
        e = np.linalg.norm(tau - pred) / np.linalg.norm(tau)
        fig.suptitle(title or f"{'WLS' if self.weighted else 'OLS'}: {len(self.names)} base parameters, relative error {100 * e:.2f} %")
        # the legend below the panels: never on the data
        fig.legend(*axes[0, 0].get_legend_handles_labels(), loc="outside lower center", ncol=2, fontsize=9, frameon=False)
        return fig


def _qr_r(A: np.ndarray, y: np.ndarray) -> np.ndarray:
    # R of the QR factorisation of [A | y] ((b + 1) x (b + 1)): R11 beta = R12 solves the least-squares
    # problem and |R22| is the residual norm (Golub & Van Loan 5.3.3), without forming Q
    b = A.shape[1]
    return scipy.linalg.qr(np.column_stack([A, y]), mode="r", check_finite=False)[0][: b + 1]


def _cholqr2_bound(m: int, b: int) -> float:
    # CholeskyQR2 gives an orthogonal Q and A = Q R to rounding, as Householder does, for
    # 8 kappa(A) sqrt(m b u + b (b + 1) u) <= 1 (Yamamoto, Nakatsukasa, Yanagisawa & Fukaya 2015,
    # eq. 3.2; u the unit round-off): about 4000 for the Panda log's 135,590 x 64
    u = np.finfo(float).eps / 2
    return 1.0 / (8.0 * np.sqrt(u * (m * b + b * (b + 1))))


def _cholqr2_r(A: np.ndarray, y: np.ndarray):
    # the R of [A | y] ((b + 1) x (b + 1), as _qr_r) by CholeskyQR2 (Fukaya, Nakatsukasa,
    # Yanagisawa & Yamamoto 2014): R1 from the Cholesky factor of the column-scaled Gram matrix
    # A^T A (BLAS-3), Q1 = A R1^-1, R2 from Q1^T Q1, R11 = R2 R1, R12 = R2^-T Q1^T y,
    # |R22| = ||y - A beta||; None where the bound above does not hold (rank-deficient or badly
    # conditioned data: the Householder QR then decides, and names what is not excited)
    m, b = A.shape
    G = A.T @ A
    d = np.sqrt(np.diag(G))
    if b == 0 or not np.all(d > 0):
        return None
    try:
        rs = np.linalg.cholesky(G / np.outer(d, d)).T
    except np.linalg.LinAlgError:
        return None
    s = np.linalg.svd(rs, compute_uv=False)
    # the condition number of the scaled A is that of its R factor
    if not s[-1] > 0 or s[0] / s[-1] > _cholqr2_bound(m, b):
        return None
    r1 = rs * d
    q1 = scipy.linalg.solve_triangular(r1, A.T, trans="T", check_finite=False).T
    try:
        r2 = np.linalg.cholesky(q1.T @ q1).T
    except np.linalg.LinAlgError:
        return None
    R = np.zeros((b + 1, b + 1))
    R[:b, :b] = r2 @ r1
    R[:b, b] = scipy.linalg.solve_triangular(r2, q1.T @ y, trans="T", check_finite=False)
    beta = scipy.linalg.solve_triangular(R[:b, :b], R[:b, b], check_finite=False)
    R[b, b] = np.linalg.norm(y - A @ beta)
    return R


def _solve(A: np.ndarray, y: np.ndarray, names: list):
    # CholeskyQR2 where it is as accurate as Householder QR (3-4x faster on the Panda log), else QR
    R = _cholqr2_r(A, y)
    return _solve_r(_qr_r(A, y) if R is None else R, A.shape[0], names)


def _solve_r(R: np.ndarray, rows: int, names: list):
    # beta, R11^-1 and the condition number from the R factor of [A | y] ((b + 1) x (b + 1)) of a
    # problem with `rows` equations (the R of a tall-skinny QR over blocks serves as well)
    b = R.shape[1] - 1
    R11, z = R[:b, :b], R[:b, b]
    # rank of the column-scaled regressor: every base parameter must be excited by the data
    norms = np.linalg.norm(R11, axis=0)
    zero = [names[k] for k in np.flatnonzero(norms == 0)]
    if zero:
        raise IdentificationError(f"least_squares: rank-deficient excitation: the data does not excite {', '.join(zero)}")
    Rs = R11 / norms
    s = np.linalg.svd(Rs, compute_uv=False)
    rank = int(np.sum(s > max(rows, b) * np.finfo(float).eps * s[0]))
    if rank < b:
        raise IdentificationError(f"least_squares: rank-deficient excitation (rank {rank} < {b} base parameters): "
                                  f"not excited: {', '.join(_unexcited(Rs, names, rank))}")
    beta = scipy.linalg.solve_triangular(R11, z, check_finite=False)
    Rinv = scipy.linalg.solve_triangular(R11, np.eye(b), check_finite=False)
    sv = np.linalg.svd(R11, compute_uv=False)
    return beta, Rinv, float(sv[0] / sv[-1])


def least_squares(robot, q, qd, qdd, tau, weighted: bool = False, friction: bool = True, armature: bool = False,
                  coulomb=None, base: BaseParameters | None = None, gravity=None, friction_model: str = "linear",
                  position_terms: int = 0) -> LSResult:
    """Identify the base parameters from samples (N, n) of q, qd, qdd, tau.

    Stacks A = [Y_base(k)] (N n, b) and y = [tau(k)] and solves min ||A beta - y|| through a QR
    factorisation. ``weighted=True``: Gautier's weighted least squares, each joint's rows divided
    by its noise sigma_j estimated from the OLS residuals (sigma_j^2 = ||r_j||^2 / (N - b / n)).
    sigma of the estimates: sqrt(diag(sigma^2 (A^T A)^-1)); sigma % = 100 sigma / |beta|.

    ``friction_model``: ``"linear"`` (viscous Fv, Coulomb Fc, offset Fo: columns of the
    regressor), or ``"sigmoid"`` (Gaz et al. 2019) / ``"stribeck"`` (see
    :mod:`robodyn.identification.friction`), identified with the rigid-body base parameters by
    separable nonlinear least squares (variable projection: the rigid-body and linear friction
    parameters solved inside, the nonlinear friction ones by scipy.optimize.least_squares);
    their sigma from the Gauss–Newton covariance s^2 (J^T J)^-1 of the whole model.
    ``"sigmoid_lag"``: the sigmoid with frictional memory (a time lag tl per joint, evaluated at
    qd - tl qdd). ``position_terms=True`` (nonlinear models only): a position-dependent torque
    ``Pc cos(q) + Ps sin(q)`` per joint, linear, identified with the friction (``position_terms=h``:
    up to ``cos(h q), sin(h q)``); terms that lie in the span of the rigid-body columns (cos(q2),
    sin(q2) on the Panda) are left out: 0, sigma NaN.

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.identification import least_squares
    >>> r = rd.models.planar2r(); rng = np.random.default_rng(0)
    >>> q, qd, qdd = rng.uniform(-2, 2, (200, 2)), rng.uniform(-2, 2, (200, 2)), rng.uniform(-4, 4, (200, 2))
    >>> res = least_squares(r, q, qd, qdd, r.inverse_dynamics(q, qd, qdd), friction=False)
    >>> res.base.count, bool(res.rel_error < 1e-12)
    (6, True)
    """
    q, qd, qdd, tau = check_samples(robot, q, qd, qdd, tau)
    if friction_model not in FRICTION_MODELS:
        raise IdentificationError(f"least_squares: friction_model must be one of {', '.join(repr(m) for m in FRICTION_MODELS)}, got {friction_model!r}")
    if int(position_terms) and friction_model == "linear":
        raise IdentificationError("least_squares: position_terms needs a nonlinear friction_model ('sigmoid', 'stribeck' or 'sigmoid_lag')")
    if friction_model != "linear":
        return _least_squares_nonlinear(robot, q, qd, qdd, tau, weighted, armature, base, gravity, friction_model, position_terms)
    bp = base or base_parameters(robot, friction=friction, armature=armature, coulomb=coulomb, gravity=gravity)
    N, n = q.shape
    b = bp.count
    if N * n < 2 * b or N < 2:
        raise IdentificationError(f"least_squares: {N} samples x {n} joints = {N * n} equations are too few for {b} base parameters "
                                  f"(need at least {2 * b}, better 10x more)")
    A = bp.regressor(q, qd, qdd).reshape(N * n, b)
    y = tau.reshape(-1)
    beta, Rinv, cond = _solve(A, y, bp.names)
    res = (y - A @ beta).reshape(N, n)
    dof = max(N - b / n, 1.0)
    sigma_j = np.sqrt(np.sum(res ** 2, axis=0) / dof)
    if weighted:
        w = 1.0 / np.maximum(sigma_j, 1e-12 * max(1.0, sigma_j.max()))
        Aw = (A.reshape(N, n, b) * w[None, :, None]).reshape(N * n, b)
        beta, Rinv, cond = _solve(Aw, (tau * w).reshape(-1), bp.names)
        res = (y - A @ beta).reshape(N, n)
        # unit-variance weighted residuals: cov = s^2 (Aw^T Aw)^-1
        s2 = np.sum((res * w) ** 2) / max(N * n - b, 1)
    else:
        s2 = np.sum(res ** 2) / max(N * n - b, 1)
    cov_diag = s2 * np.sum(Rinv ** 2, axis=1)
    std = np.sqrt(cov_diag)
    rel_std = 100 * std / np.maximum(np.abs(beta), 1e-300)
    rms = np.sqrt(np.mean(res ** 2, axis=0))
    rel_rms = rms / np.maximum(np.sqrt(np.mean(tau ** 2, axis=0)), 1e-300)
    return LSResult(base=bp, beta=beta, std=std, rel_std=rel_std, cond=float(cond), rms=rms, rel_rms=rel_rms,
                    rel_error=float(np.linalg.norm(res) / np.linalg.norm(tau)), sigma_joint=sigma_j, weighted=weighted,
                    samples=N, _data=(q, qd, qdd, tau))


def _least_squares_nonlinear(robot, q, qd, qdd, tau, weighted, armature, base, gravity, model, position=False) -> LSResult:
    # rigid-body base parameters (and armature) linear, friction by a nonlinear law: variable projection
    law = friction_law(model, position)
    bp = base or base_parameters(robot, friction=False, armature=armature, gravity=gravity)
    if bp.friction:
        raise IdentificationError(f"least_squares: with friction_model={model!r} the base parameters must be those without friction (base_parameters(robot, friction=False))")
    N, n = q.shape
    p = bp.count + n * (len(law.linear) + len(law.nonlinear))
    if N * n < 2 * p or N < 2:
        raise IdentificationError(f"least_squares: {N} samples x {n} joints = {N * n} equations are too few for {p} parameters (need at least {2 * p})")
    Y = bp.regressor(q, qd, qdd)
    beta, c, theta, J, sol, keep = varpro(Y, tau, qd, law, q=q, qdd=qdd)
    w = np.ones(n)
    fit = FrictionFit(law, c, theta, np.zeros_like(c), np.zeros_like(theta))
    res = tau - (Y @ beta + fit.torque(qd, q, qdd))
    dof = max(N - p / n, 1.0)
    sigma_j = np.sqrt(np.sum(res ** 2, axis=0) / dof)
    if weighted:
        w = 1.0 / np.maximum(sigma_j, 1e-12 * max(1.0, sigma_j.max()))
        beta, c, theta, J, sol, keep = varpro(Y, tau, qd, law, weights=w, theta0=theta, q=q, qdd=qdd)
        fit = FrictionFit(law, c, theta, np.zeros_like(c), np.zeros_like(theta))
        res = tau - (Y @ beta + fit.torque(qd, q, qdd))
    m, k, b = len(law.linear), len(law.nonlinear), bp.count
    names = bp.names + list(np.array(law.names(n)[: m * n])[keep]) + law.names(n)[m * n:]
    std, _ = covariance_diag(J, (res * w).reshape(-1), names)
    c_std = np.full(m * n, np.nan)  # NaN: a position term in the rigid body's span, not identified (c = 0)
    c_std[keep] = std[b:b + keep.sum()]
    fit.c_std = c_std.reshape(m, n).T
    fit.theta_std = std[b + keep.sum():].reshape(n, k)
    lin = np.concatenate([beta, c.T.reshape(-1)])
    lin_std = np.concatenate([std[:b], c_std])
    # of the part linear in the torque (rigid body and linear friction), as the linear model's cond
    cond = float(np.linalg.cond(J[:, : b + keep.sum()]))
    rms = np.sqrt(np.mean(res ** 2, axis=0))
    return LSResult(base=bp, beta=lin, std=lin_std, rel_std=100 * lin_std / np.maximum(np.abs(lin), 1e-300), cond=cond, rms=rms,
                    rel_rms=rms / np.maximum(np.sqrt(np.mean(tau ** 2, axis=0)), 1e-300),
                    rel_error=float(np.linalg.norm(res) / np.linalg.norm(tau)), sigma_joint=sigma_j, weighted=weighted, samples=N,
                    _data=(q, qd, qdd, tau), friction_fit=fit, friction_model=model)
