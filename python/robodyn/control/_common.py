"""Shared helpers of robodyn.control: the error type, gain and vector checks, units."""
from __future__ import annotations

import numpy as np

from ..errors import RobodynError, check_number, as_floats


class ControlError(RobodynError):
    """A control or closed-loop simulation error (bad gains, shapes, a diverging run, ...); a
    :class:`robodyn.RobodynError`.

    >>> import robodyn as rd
    >>> r = rd.models.planar2r()
    >>> rd.control.PID(kp=[100.0, 100.0, 100.0]).law(r)  # 3 gains [N m/rad] for 2 joints
    Traceback (most recent call last):
        ...
    robodyn.control.ControlError: kp: expected a scalar, (2,) or (2, 2) gain, got shape (3,)
    """


ControlError.__module__ = "robodyn.control"


class ClearanceWarning(UserWarning):
    """A controller with an obstacle task let a collision pair come closer than its safety
    distance (the tool task left too little null-space motion): the warning names the time,
    the pair and the distance; ``SimResult.clearance_kept`` is False. A UserWarning, so the
    usual filters turn it into an error where a collision must stop the run.

    >>> import warnings
    >>> from robodyn.control import ClearanceWarning
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("error", ClearanceWarning)      # a collision stops the script
    ...     try:
    ...         warnings.warn("t = 1.2 s: link4 - ball at 3.1 mm", ClearanceWarning)
    ...     except ClearanceWarning as w:
    ...         print(type(w).__name__, issubclass(ClearanceWarning, UserWarning))
    ClearanceWarning True
    """


ClearanceWarning.__module__ = "robodyn.control"


def number(value, what: str, **limits) -> float:
    """One number in its range (see :func:`robodyn.errors.check_number`), or a ControlError naming
    ``what`` and the range.

    >>> number(0.01, "tf", low=0.0, unit="s")
    0.01
    >>> number([1, 2], "tf", low=0.0, unit="s")
    Traceback (most recent call last):
    ...
    robodyn.control.ControlError: tf: expected one number, got shape (2,)
    """
    try:
        return check_number(value, what, **limits)
    except RobodynError as e:
        raise ControlError(str(e)) from None


def gain(value, n: int, name: str, *, allow_zero: bool = True) -> np.ndarray:
    """A gain as given (scalar, (n,) or (n, n)), checked: finite, >= 0 (diagonal), a full matrix
    symmetric positive semi-definite. Returned as a float array of the same shape.

    >>> gain(2.0, 3, "kp").tolist(), gain([1, 2], 2, "kd").tolist()
    (2.0, [1.0, 2.0])
    >>> gain([1, 2, 3], 2, "kp")
    Traceback (most recent call last):
    ...
    robodyn.control.ControlError: kp: expected a scalar, (2,) or (2, 2) gain, got shape (3,)
    """
    try:
        g = as_floats(value, "value")
    except (TypeError, ValueError):
        raise ControlError(f"{name}: expected a number or an array of numbers, got {value!r}") from None
    if g.shape not in ((), (n,), (n, n)):
        raise ControlError(f"{name}: expected a scalar, ({n},) or ({n}, {n}) gain, got shape {g.shape}")
    if not np.all(np.isfinite(g)):
        raise ControlError(f"{name}: gains must be finite, got {g.tolist()}")
    if g.ndim < 2:
        bad = np.flatnonzero(np.atleast_1d(g) < 0) if allow_zero else np.flatnonzero(np.atleast_1d(g) <= 0)
        if bad.size:
            j = int(bad[0])
            where = "" if g.ndim == 0 else f" for joint q{j + 1}"
            raise ControlError(f"{name}: gains must be {'>= 0' if allow_zero else '> 0'}, got {np.atleast_1d(g)[j]}{where}")
    else:
        if not np.allclose(g, g.T, atol=1e-12 * (1 + np.abs(g).max())):
            raise ControlError(f"{name}: a gain matrix must be symmetric")
        lmin = float(np.linalg.eigvalsh(g).min())
        if lmin < -1e-12 * (1 + np.abs(g).max()) or (not allow_zero and lmin <= 0):
            raise ControlError(f"{name}: a gain matrix must be positive {'semi-' if allow_zero else ''}definite, smallest eigenvalue {lmin:.6g}")
    return g


def as_matrix(g: np.ndarray, n: int) -> np.ndarray:
    """A checked gain as an (n, n) matrix."""
    g = np.asarray(g, float)
    if g.ndim == 0:
        return g * np.eye(n)
    if g.ndim == 1:
        return np.diag(g)
    return g


def vector(value, n: int, name: str, *, positive: bool = False, nonneg: bool = False) -> np.ndarray:
    """A scalar or (n,) value as a checked (n,) float array."""
    try:
        v = as_floats(value, "value")
    except (TypeError, ValueError):
        raise ControlError(f"{name}: expected a number or {n} numbers, got {value!r}") from None
    if v.shape == ():
        v = np.full(n, float(v))
    if v.shape != (n,):
        raise ControlError(f"{name}: expected a scalar or shape ({n},), got shape {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ControlError(f"{name}: values must be finite, got {v.tolist()}")
    if positive and np.any(v <= 0):
        j = int(np.flatnonzero(v <= 0)[0])
        raise ControlError(f"{name}: values must be > 0, got {v[j]} for joint q{j + 1}")
    if nonneg and np.any(v < 0):
        j = int(np.flatnonzero(v < 0)[0])
        raise ControlError(f"{name}: values must be >= 0, got {v[j]} for joint q{j + 1}")
    return v


def units(robot) -> tuple[list[str], list[str], list[str]]:
    """Per joint: position, velocity and torque units ('rad', 'rad/s', 'N m' or 'm', 'm/s', 'N')."""
    types = robot.joint_types
    pos = ["m" if t == "P" else "rad" for t in types]
    vel = ["m/s" if t == "P" else "rad/s" for t in types]
    eff = ["N" if t == "P" else "N m" for t in types]
    return pos, vel, eff
