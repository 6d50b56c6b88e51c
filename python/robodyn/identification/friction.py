"""Joint friction laws that are nonlinear in some of their parameters, identified with the
rigid-body base parameters by separable nonlinear least squares (variable projection).

Per joint j, the friction torque is ``G_j(qd_j; theta_j) c_j``: columns ``G_j`` (N, m) linear
in ``c_j`` and nonlinear in ``theta_j`` (k values):

- ``"sigmoid"`` (Gaz, Cognetti, Oliva, Robuffo Giordano & De Luca 2019, eq. of the supplementary
  material's Table I, plus viscous and offset terms):
  ``Fv qd + Fo + phi1 / (1 + exp(-phi2 (qd + phi3))) - phi1 / (1 + exp(-phi2 phi3))``;
  c = (Fv [N m s/rad], Fo [N m], phi1 [N m]), theta = (phi2 [s/rad], phi3 [rad/s]). With Fv = Fo = 0
  it is the paper's law; as phi2 grows and phi3 -> 0 it tends to Coulomb friction phi1 / 2 sign(qd)
  about an offset.
- ``"stribeck"``: ``Fv qd + Fo + (Fc + Fs exp(-(qd / vs)^2)) sign(qd)``; c = (Fv, Fo, Fc, Fs [N m]),
  theta = (vs [rad/s]) (Fs the static excess over Coulomb friction).
- ``"sigmoid_lag"``: the sigmoid with frictional memory (Hess & Soom 1990; Armstrong-Helouvry,
  Dupont & Canudas de Wit 1994, sec. 2.2): the friction follows the velocity with a time lag tl,
  ``phi1 s(qd(t - tl))`` with ``qd(t - tl) ~ qd - tl qdd`` (first order), so
  ``Fv qd + Fo + phi1 / (1 + exp(-phi2 (qd - tl qdd + phi3))) - phi1 / (1 + exp(-phi2 phi3))``;
  theta = (phi2, phi3, tl [s] in [0, 0.2]). It needs qdd.

``friction_law(name, position=True)`` appends a position-dependent torque per joint,
``Pc cos(q) + Ps sin(q)`` [N m] (the first harmonic of the joint angle: position-dependent
friction, gear or cable torques; linear, two parameters a joint; ``position=2`` adds
``Pc2_ cos(2 q) + Ps2_ sin(2 q)``); it needs q.

The torque model ``tau = Y_base beta + F(qd; theta) c`` is linear in (beta, c): for a given theta
they are the least-squares solution, so only theta is searched (Golub & Pereyra 1973; Kaufman's
Jacobian, O'Leary & Rust 2013), with scipy.optimize.least_squares under bounds on theta.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize

from ._errors import IdentificationError

FRICTION_MODELS = ("linear", "sigmoid", "stribeck", "sigmoid_lag")


def _sigma(x):
    return 0.5 * (1.0 + np.tanh(0.5 * x))  # 1 / (1 + exp(-x)), without overflow


@dataclass(frozen=True)
class FrictionLaw:
    """One per-joint friction law: its linear parameter names (``linear``), nonlinear ones
    (``nonlinear``), units, the bounds and start of theta, and which linear ones must be >= 0
    for a physical law (``nonnegative``).

    >>> from robodyn.identification.friction import friction_law
    >>> law = friction_law("sigmoid")
    >>> law.linear, law.nonlinear, law.names(2)[-2:]
    (('Fv', 'Fo', 'phi1_'), ('phi2_', 'phi3_'), ['phi3_1', 'phi3_2'])
    """

    name: str
    linear: tuple
    nonlinear: tuple
    linear_units: tuple
    nonlinear_units: tuple
    lower: tuple
    upper: tuple
    start: tuple
    nonnegative: tuple
    position: int = 0  # harmonics of the joint angle in the position terms (0: none)

    def names(self, n: int) -> list:
        """The linear parameter names joint by joint within each kind (Fv1..Fvn, Fo1.., ...),
        then the nonlinear ones."""
        return [f"{p}{j + 1}" for p in self.linear for j in range(n)] + [f"{p}{j + 1}" for p in self.nonlinear for j in range(n)]

    def columns(self, qd: np.ndarray, theta: np.ndarray, q: np.ndarray | None = None, qdd: np.ndarray | None = None):
        """G (N, m) and dG/dtheta (N, m, k) of one joint at velocities qd (N,) [rad/s] (and
        positions q [rad], accelerations qdd [rad/s^2] (N,) where the law needs them)."""
        G, dG = self._law_columns(qd, theta, qdd)
        if self.position:
            if q is None:
                raise IdentificationError("friction law with position terms: the joint positions q are needed")
            h = int(self.position)
            G = np.column_stack([G] + [f(k * q) for k in range(1, h + 1) for f in (np.cos, np.sin)])
            dG = np.concatenate([dG, np.zeros((qd.size, 2 * h, dG.shape[2]))], axis=1)
        return G, dG

    def _law_columns(self, qd, theta, qdd):
        N = qd.size
        if self.name in ("sigmoid", "sigmoid_lag"):
            p2, p3 = theta[:2]
            v = qd
            if self.name == "sigmoid_lag":
                if qdd is None:
                    raise IdentificationError("friction_model='sigmoid_lag': the joint accelerations qdd are needed")
                v = qd - theta[2] * qdd
            su, sv = _sigma(p2 * (v + p3)), _sigma(p2 * p3)
            du, dv = su * (1 - su), sv * (1 - sv)
            G = np.column_stack([qd, np.ones(N), su - sv])
            dG = np.zeros((N, 3, len(theta)))
            dG[:, 2, 0] = du * (v + p3) - dv * p3
            dG[:, 2, 1] = (du - dv) * p2
            if self.name == "sigmoid_lag":
                dG[:, 2, 2] = -du * p2 * qdd
            return G, dG
        (vs,) = theta
        sg = np.sign(qd)
        ex = np.exp(-(qd / vs) ** 2)
        G = np.column_stack([qd, np.ones(N), sg, sg * ex])
        dG = np.zeros((N, 4, 1))
        dG[:, 3, 0] = sg * ex * 2 * qd ** 2 / vs ** 3
        return G, dG

    def torque(self, qd: np.ndarray, c: np.ndarray, theta: np.ndarray, q=None, qdd=None) -> np.ndarray:
        """Friction torques (N, n) [N m] at qd (N, n) (and q, qdd (N, n) where needed) for c (n, m)
        and theta (n, k)."""
        qd = np.atleast_2d(np.asarray(qd, float))
        col = lambda x, j: None if x is None else np.atleast_2d(np.asarray(x, float))[:, j]
        return np.column_stack([self.columns(qd[:, j], theta[j], col(q, j), col(qdd, j))[0] @ c[j] for j in range(qd.shape[1])])


_LAWS = {
    "sigmoid": FrictionLaw("sigmoid", ("Fv", "Fo", "phi1_"), ("phi2_", "phi3_"), ("N m s/rad", "N m", "N m"), ("s/rad", "rad/s"),
                           lower=(0.5, -0.5), upper=(500.0, 0.5), start=(10.0, 0.0), nonnegative=(0, 2)),
    "stribeck": FrictionLaw("stribeck", ("Fv", "Fo", "Fc", "Fs"), ("vs",), ("N m s/rad", "N m", "N m", "N m"), ("rad/s",),
                            lower=(1e-3,), upper=(2.0,), start=(0.1,), nonnegative=(0, 2)),
    "sigmoid_lag": FrictionLaw("sigmoid_lag", ("Fv", "Fo", "phi1_"), ("phi2_", "phi3_", "tl"), ("N m s/rad", "N m", "N m"),
                               ("s/rad", "rad/s", "s"), lower=(0.5, -0.5, 0.0), upper=(500.0, 0.5, 0.2), start=(10.0, 0.0, 0.02),
                               nonnegative=(0, 2)),
}


def friction_law(name: str, position: int = 0) -> FrictionLaw:
    """The :class:`FrictionLaw` called ``name`` (``"sigmoid"``, ``"stribeck"`` or
    ``"sigmoid_lag"``), with the position terms ``Pc cos(q) + Ps sin(q)`` appended for
    ``position=True`` (or 1), and ``Pc2_ cos(2 q) + Ps2_ sin(2 q)`` ... up to ``position=h`` harmonics.

    >>> from robodyn.identification import friction_law
    >>> friction_law("stribeck").linear, friction_law("stribeck").nonlinear_units
    (('Fv', 'Fo', 'Fc', 'Fs'), ('rad/s',))
    >>> friction_law("sigmoid_lag", position=True).names(1)
    ['Fv1', 'Fo1', 'phi1_1', 'Pc1', 'Ps1', 'phi2_1', 'phi3_1', 'tl1']
    >>> friction_law("sigmoid", position=2).linear[3:]
    ('Pc', 'Ps', 'Pc2_', 'Ps2_')
    """
    if name not in _LAWS:
        raise IdentificationError(f"friction_model must be one of {', '.join(repr(m) for m in FRICTION_MODELS)}, got {name!r}")
    law = _LAWS[name]
    h = int(position)
    if h:
        kinds = tuple(p for k in range(1, h + 1) for p in ((f"Pc{k}_", f"Ps{k}_") if k > 1 else ("Pc", "Ps")))
        law = dataclasses.replace(law, linear=law.linear + kinds, linear_units=law.linear_units + ("N m",) * len(kinds), position=h)
    return law


@dataclass
class FrictionFit:
    """Identified friction of every joint: ``law``, ``c`` (n, m) and ``theta`` (n, k) with their
    standard errors ``c_std``, ``theta_std`` (same shapes; NaN where not estimated).

    ``torque(qd, q=None, qdd=None)`` gives the friction torques (n,) or (N, n) [N m] (q for
    position terms, qdd for ``"sigmoid_lag"``); ``table()`` prints the
    parameters with sigma per joint.

    >>> import numpy as np
    >>> from robodyn.identification import FrictionFit, friction_law
    >>> c = np.array([[0.0, 0.1, 0.5]]); th = np.array([[10.0, 0.0]])  # Fv, Fo, phi1; phi2, phi3
    >>> f = FrictionFit(friction_law("sigmoid"), c, th, np.zeros((1, 3)), np.zeros((1, 2)))
    >>> f.torque(np.array([0.0])).round(4), f.torque(np.array([[1.0], [-1.0]])).round(4).ravel()  # N m
    (array([0.1]), array([ 0.35, -0.15]))
    """

    law: FrictionLaw
    c: np.ndarray
    theta: np.ndarray
    c_std: np.ndarray
    theta_std: np.ndarray

    def torque(self, qd, q=None, qdd=None) -> np.ndarray:
        qd = np.asarray(qd, float)
        flat = lambda x: None if x is None else np.asarray(x, float).reshape(-1, qd.shape[-1])
        out = self.law.torque(qd.reshape(-1, qd.shape[-1]), self.c, self.theta, flat(q), flat(qdd))
        return out.reshape(qd.shape)

    def values(self) -> dict:
        """{name: (value, std)} for every friction parameter (e.g. ``"phi2_7"``)."""
        n = self.c.shape[0]
        out = {}
        for block, std, names in ((self.c, self.c_std, self.law.linear), (self.theta, self.theta_std, self.law.nonlinear)):
            for k, p in enumerate(names):
                for j in range(n):
                    out[f"{p}{j + 1}"] = (float(block[j, k]), float(std[j, k]))
        return out

    def table(self) -> str:
        units = dict(zip(self.law.linear + self.law.nonlinear, self.law.linear_units + self.law.nonlinear_units))
        lines = [f"{'friction':<9} {'estimate':>12} {'sigma':>10}  unit"]
        for nm, (v, s) in self.values().items():
            lines.append(f"{nm:<9} {v:12.6g} {s:10.3g}  {units[nm.rstrip('0123456789')]}")
        return "\n".join(lines)


def _blocks(law, qd, theta, w, q=None, qdd=None):
    # the friction columns of every joint, weighted: G (N, n, m) and dG (N, n, m, k)
    N, n = qd.shape
    m, k = len(law.linear), len(law.nonlinear)
    G, dG = np.empty((N, n, m)), np.empty((N, n, m, k))
    for j in range(n):
        G[:, j], dG[:, j] = law.columns(qd[:, j], theta[j], None if q is None else q[:, j], None if qdd is None else qdd[:, j])
    return G * w[None, :, None], dG * w[None, :, None, None]


def _spread(G):
    # (N, n, m) per-joint columns -> (N n, n m) block matrix, column (p, j) = p * n + j
    N, n, m = G.shape
    F = np.zeros((N, n, m, n))
    F[:, np.arange(n), :, np.arange(n)] = G.transpose(1, 0, 2)
    return F.reshape(N * n, m * n)


def _theta_columns(dG, cj):
    # d(F c)/dtheta (N n, n k): joint j's rows only, column j k + i for theta[j, i]
    N, n, m, k = dG.shape
    V = np.zeros((N, n, n, k))
    V[:, np.arange(n), np.arange(n), :] = np.einsum("sjpk,jp->sjk", dG, cj)
    return V.reshape(N * n, n * k)


class _Projection:
    """Variable projection for tau = Y beta + F(theta) c: the rigid part Y (M, b) factored once."""

    def __init__(self, Y, y, qd, law, w, q=None, qdd=None):
        self.Y, self.y, self.qd, self.law, self.w, self.q, self.qdd = Y, y, qd, law, w, q, qdd
        self.Q, self.R = np.linalg.qr(Y)
        self.yp = y - self.Q @ (self.Q.T @ y)
        self.keep = None

    def solve(self, theta):
        # (residual (M,), c (n m,), Qf, F (kept columns), dG) at theta (n, k)
        G, dG = _blocks(self.law, self.qd, theta, self.w, self.q, self.qdd)
        F = _spread(G)
        if self.keep is None:
            self.keep = position_kept(self.law, F, self.Q)
        F = F[:, self.keep]
        Fp = F - self.Q @ (self.Q.T @ F)
        Qf, Rf = np.linalg.qr(Fp)
        d = np.abs(np.diag(Rf))
        weak = d <= 1e-10 * np.maximum(np.linalg.norm(F, axis=0), 1e-300)
        if np.any(weak):
            n = self.qd.shape[1]
            names = np.array(self.law.names(n))[: self.keep.size][self.keep]
            raise IdentificationError(f"least_squares: rank-deficient excitation: the data does not excite the friction parameters "
                                      f"{', '.join(names[i] for i in np.flatnonzero(weak))} (does every joint move both ways?)")
        c = np.zeros(self.keep.size)
        c[self.keep] = scipy.linalg.solve_triangular(Rf, Qf.T @ self.yp, check_finite=False)
        r = self.yp - Qf @ (Qf.T @ self.yp)
        return r, c, Qf, F, dG

    def jacobian(self, c, Qf, dG):
        # Kaufman's Jacobian -P_A (dF/dtheta) c, columns ordered as theta.reshape(-1) (joint-major)
        N, n, m, k = dG.shape
        cj = c.reshape(m, n).T  # (n, m)
        V = _theta_columns(dG, cj)
        V = V - self.Q @ (self.Q.T @ V)
        return -(V - Qf @ (Qf.T @ V))


def position_kept(law, F, Q) -> np.ndarray:
    """(n m,) mask of the friction columns F (column p n + j) to identify: all but the position
    terms that lie in the span of the rigid-body columns (orthonormal basis Q), e.g. cos(q2),
    sin(q2) of a joint whose own link's gravity torque already has them (their c stays 0)."""
    keep = np.ones(F.shape[1], bool)
    if law.position:
        m, n = len(law.linear), F.shape[1] // len(law.linear)
        cols = np.arange((m - 2 * int(law.position)) * n, m * n)
        Fp = F[:, cols] - Q @ (Q.T @ F[:, cols])
        keep[cols] = np.linalg.norm(Fp, axis=0) > 1e-8 * np.maximum(np.linalg.norm(F[:, cols], axis=0), 1e-300)
    return keep


def varpro(Y, tau, qd, law: FrictionLaw, weights=None, theta0=None, max_nfev: int = 100, q=None, qdd=None):
    """Separable least squares ``min ||W (Y beta + F(qd; theta) c - tau)||`` over beta, c (linear)
    and theta (bounded, by scipy.optimize.least_squares on the projected residual).

    Y (N, n, b) the rigid-body base regressor, tau and qd (N, n) (q, qdd (N, n) where the law
    needs them), ``weights`` (n,) per-joint row
    weights (1 / sigma_j for WLS). Returns (beta (b,), c (n, m), theta (n, k), the full Jacobian
    (M, b + n m' + n k) of the weighted model in (beta, the n m' identified c, theta) at the
    solution, the scipy result, and the mask (n m,) of the identified c (kind-major: column
    p n + j; see :func:`position_kept`).
    """
    N, n, b = Y.shape
    w = np.ones(n) if weights is None else np.asarray(weights, float)
    k = len(law.nonlinear)
    Yw = (Y * w[None, :, None]).reshape(N * n, b)
    yw = (tau * w).reshape(-1)
    proj = _Projection(Yw, yw, qd, law, w, q, qdd)
    th0 = np.tile(law.start, (n, 1)) if theta0 is None else np.asarray(theta0, float).reshape(n, k)
    lo, hi = np.tile(law.lower, n), np.tile(law.upper, n)
    cache = {}

    def fun(x):
        cache["x"], cache["s"] = x.copy(), proj.solve(x.reshape(n, k))
        return cache["s"][0]

    def jac(x):
        if "x" not in cache or not np.array_equal(cache["x"], x):
            fun(x)
        _, c, Qf, _, dG = cache["s"]
        return proj.jacobian(c, Qf, dG)

    sol = scipy.optimize.least_squares(fun, np.clip(th0.reshape(-1), lo, hi), jac=jac, bounds=(lo, hi), x_scale="jac", method="trf",
                                       max_nfev=max_nfev, xtol=1e-10, ftol=1e-12, gtol=1e-10)
    theta = sol.x.reshape(n, k)
    r, c, Qf, F, dG = proj.solve(theta)
    beta = scipy.linalg.solve_triangular(proj.R, proj.Q.T @ (yw - F @ c[proj.keep]), check_finite=False)
    m = len(law.linear)
    cj = c.reshape(m, n).T
    J = np.hstack([Yw, F, _theta_columns(dG, cj)])
    return beta, cj, theta, J, sol, proj.keep


def covariance_diag(J: np.ndarray, residual: np.ndarray, names: list) -> tuple:
    """sigma of every parameter, sqrt(diag(s^2 (J^T J)^-1)), s^2 = ||r||^2 / (M - p), through the
    R factor of J (Gauss-Newton covariance at the solution)."""
    M, p = J.shape
    R = np.linalg.qr(J, mode="r")
    d = np.abs(np.diag(R))
    if np.any(d <= max(M, p) * np.finfo(float).eps * d.max()):
        bad = [names[i] for i in np.flatnonzero(d <= max(M, p) * np.finfo(float).eps * d.max())]
        raise IdentificationError(f"least_squares: the friction parameters are not identifiable from this data ({', '.join(bad)} not excited)")
    Rinv = scipy.linalg.solve_triangular(R, np.eye(p), check_finite=False)
    s2 = float(residual @ residual) / max(M - p, 1)
    return np.sqrt(s2 * np.sum(Rinv ** 2, axis=1)), Rinv
