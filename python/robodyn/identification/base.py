"""Base (identifiable) parameters: beta = K pi, found numerically (Gautier 1990).

The regressor W (stacked over random states) has rank r < p: some columns are zero (parameters
that never act) and some are linear combinations of others (parameters that act only in groups).
The columns are scanned in the standard order (link 1 to n, ``XX, XY, ... , M``, then friction
and armature); a column is kept when it is independent of the columns kept before it:
``|R_kk| > tol * ||W_k||``, R_kk the norm of the component of column k outside the span of the
columns kept before it (``tol = 1e-8`` by default; Gram–Schmidt against the kept columns) and
``|R_kk| > max(m, p) eps max_k ||W_k||`` (not round-off). The count is
checked against the rank from a QR factorisation with column pivoting (numpy's rank rule
``|R_ii| > max(m, p) eps |R_11|``). Keeping proximal, earlier columns reproduces Khalil &
Bennis's regrouping for DH chains: e.g. YY2 is not kept and regroups into XX2R = XX2 - YY2 and
ZZ1R = ZZ1 + YY2 + ... . The regrouping ``W_dep = W_ind K_d`` gives
``beta = pi_ind + K_d pi_dep``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from ._errors import IdentificationError

#: relative tolerance of the column-independence test (see the module docstring)
DEFAULT_TOL = 1e-8


def _fmt_coef(c: float) -> str:
    # "" for a unit coefficient, else the value and a space
    return "" if abs(c - 1.0) < 1e-9 else f"{c:.6g} "


@dataclass
class BaseParameters:
    """The base parameters of a robot for one set of regressor switches.

    ``count`` base parameters ``beta = K @ pi`` (``K``: (count, p)), ``independent`` the column
    indices of the standard vector kept, ``names`` their names (``R`` appended when regrouped),
    ``relations`` the human-readable regrouping rules, ``standard_names`` all p column names.
    Units as the regressor's columns: kg m^2, kg m, kg; friction N m s/rad, N m.

    >>> import numpy as np, robodyn as rd
    >>> from robodyn.identification import base_parameters
    >>> r = rd.models.planar2r()
    >>> bp = base_parameters(r, friction=False)
    >>> bp, bp.names
    (BaseParameters(6 of 20 for planar 2R), ['ZZ1R', 'MX1R', 'MY1', 'ZZ2R', 'MX2R', 'MY2'])
    >>> print(bp.table().splitlines()[0])
    ZZ1R = ZZ1 - M1 - M2
    >>> beta = bp.from_standard(r.dynamic_parameters(friction=False, armature=False))
    >>> beta.round(4)
    array([-1.6667,  1.5   ,  0.    , -0.6667,  0.5   ,  0.    ])
    >>> q, qd, qdd = [0.3, 0.5], [1.0, -0.5], [0.2, 0.1]
    >>> bp.regressor(q, qd, qdd).shape, bool(np.allclose(bp.regressor(q, qd, qdd) @ beta, r.inverse_dynamics(q, qd, qdd)))
    ((2, 6), True)
    """

    robot: object
    friction: bool
    armature: bool
    coulomb: object
    independent: np.ndarray
    K: np.ndarray
    names: list
    standard_names: list
    relations: list
    tol: float
    rank_check: int = 0
    gravity: np.ndarray | None = None
    _extra: dict = field(default_factory=dict, repr=False)

    @property
    def count(self) -> int:
        return int(self.independent.size)

    def from_standard(self, pi) -> np.ndarray:
        """beta = K pi for a standard vector (p,) (layout of ``robot.dynamic_parameters``)."""
        pi = np.asarray(pi, dtype=float)
        if pi.shape[-1] != self.K.shape[1]:
            raise IdentificationError(f"from_standard: expected {self.K.shape[1]} standard parameters, got {pi.shape[-1]}")
        return pi @ self.K.T

    def regressor(self, q, qd, qdd) -> np.ndarray:
        """The base regressor Y_base = Y[..., independent]: (n, count) or (N, n, count)."""
        return self.robot.regressor(q, qd, qdd, friction=self.friction, armature=self.armature, gravity=self.gravity,
                                    coulomb=self.coulomb, columns=self.independent.tolist())

    def table(self) -> str:
        """The base parameters and their regrouping, one line each."""
        return "\n".join(self.relations)

    def __repr__(self) -> str:
        return f"BaseParameters({self.count} of {len(self.standard_names)} for {getattr(self.robot, 'name', 'robot')})"


def _random_states(robot, samples: int, rng):
    q = robot.random_q(samples, rng=rng)
    qd = rng.uniform(-2.0, 2.0, (samples, robot.dof))
    qdd = rng.uniform(-5.0, 5.0, (samples, robot.dof))
    return q, qd, qdd


def independent_columns(W: np.ndarray, tol: float = DEFAULT_TOL) -> np.ndarray:
    """Indices of the columns of W kept by the sequential test ``|R_kk| > tol ||W_k||``.

    ``R_kk`` is the norm of the part of column k outside the span of the columns kept before it,
    by Gram–Schmidt against those kept columns only, orthogonalised twice (CGS2, accurate to
    round-off). A dependent column never enters the basis: in an unpivoted QR its round-off
    remainder would define a reflector that then hides part of the later, independent columns.

    >>> import numpy as np
    >>> from robodyn.identification.base import independent_columns
    >>> W = np.array([[1.0, 2.0, 0.0], [0.0, 0.0, 1.0], [1.0, 2.0, 1.0]])   # column 1 = 2 x column 0
    >>> independent_columns(W)
    array([0, 2])
    """
    norms = np.linalg.norm(W, axis=0)
    # and above round-off of the whole matrix (columns that are zero up to round-off)
    floor = max(W.shape) * np.finfo(float).eps * (norms.max() if norms.size else 0.0)
    Q = np.zeros((W.shape[0], 0))
    kept = []
    for k in range(W.shape[1]):
        r = W[:, k]
        for _ in range(2):
            r = r - Q @ (Q.T @ r)
        d = np.linalg.norm(r)
        if d > tol * norms[k] and d > floor:
            kept.append(k)
            Q = np.column_stack([Q, r / d])
    return np.array(kept, dtype=int)


def pivoted_rank(W: np.ndarray) -> int:
    """The rank of W by QR with column pivoting (numpy's tolerance max(m, p) eps |R_11|)."""
    R = scipy.linalg.qr(W, mode="r", pivoting=True, check_finite=False)[0]
    d = np.abs(np.diag(R))
    if d.size == 0 or d[0] == 0:
        return 0
    return int(np.sum(d > max(W.shape) * np.finfo(float).eps * d[0]))


def named_relations(K: np.ndarray, ind, names) -> tuple[list, list]:
    """The base parameters' names (``R`` appended when regrouped) and their relations, the
    regrouped ones first: row r of ``K`` is base parameter ``names[ind[r]]``.

    >>> import numpy as np
    >>> from robodyn.identification.base import named_relations
    >>> named_relations(np.array([[1.0, 0.5, 0.0], [0.0, 0.0, 1.0]]), [0, 2], ["ZZ1", "M1", "MX2"])
    (['ZZ1R', 'MX2'], ['ZZ1R = ZZ1 + 0.5 M1', 'MX2 = MX2'])
    """
    bnames, relations = [], []
    for r, k in enumerate(ind):
        terms = [(names[j], c) for j, c in enumerate(K[r]) if j != k and c != 0.0]
        nm = names[k] + ("R" if terms else "")
        bnames.append(nm)
        rhs = names[k] + "".join(f" {'+' if c > 0 else '-'} {_fmt_coef(abs(c))}{t}" for t, c in terms)
        relations.append(f"{nm} = {rhs}")
    grouped = [s for s in relations if " + " in s or " - " in s]
    return bnames, grouped + [s for s in relations if s not in grouped]


def base_parameters(robot, friction: bool = True, armature: bool = False, coulomb=None, gravity=None,
                    samples: int | None = None, tol: float = DEFAULT_TOL, rng=0) -> BaseParameters:
    """The base parameters of ``robot`` for the regressor switches (``friction``, ``armature``,
    ``coulomb``, ``gravity`` as in :meth:`Robot.regressor`), from ``samples`` random states.

    >>> import robodyn as rd
    >>> from robodyn.identification import base_parameters
    >>> bp = base_parameters(rd.models.planar2r(), friction=False)
    >>> bp.count                      # gravity in the plane of the arm
    6
    >>> bp.relations[0]               # link frames at the link tips (standard DH, a = 1 m)
    'ZZ1R = ZZ1 - M1 - M2'
    """
    n = robot.dof
    names = robot.regressor_names(friction=friction, armature=armature, coulomb=coulomb)
    p = len(names)
    samples = samples or max(40, 3 * p // max(n, 1) + 10)
    rng = np.random.default_rng(rng)
    q, qd, qdd = _random_states(robot, samples, rng)
    W = robot.regressor(q, qd, qdd, friction=friction, armature=armature, gravity=gravity, coulomb=coulomb).reshape(-1, p)
    ind = independent_columns(W, tol)
    rank = pivoted_rank(W)
    if rank != ind.size:
        raise IdentificationError(f"base_parameters: the sequential test keeps {ind.size} columns but the pivoted QR rank is {rank}; "
                                  f"pass another tol (now {tol:g}) or more samples (now {samples})")
    dep = np.setdiff1d(np.arange(p), ind)
    K = np.zeros((ind.size, p))
    K[np.arange(ind.size), ind] = 1.0
    if dep.size:
        Kd = np.linalg.lstsq(W[:, ind], W[:, dep], rcond=None)[0]
        Kd[np.abs(Kd) < 1e-9 * max(1.0, np.abs(Kd).max())] = 0.0
        K[:, dep] = Kd
    bnames, relations = named_relations(K, ind, names)
    g = None if gravity is None else np.asarray(gravity, dtype=float)
    return BaseParameters(robot=robot, friction=friction, armature=armature, coulomb=coulomb, independent=ind, K=K,
                          names=bnames, standard_names=names, relations=relations, tol=tol, rank_check=rank, gravity=g)
