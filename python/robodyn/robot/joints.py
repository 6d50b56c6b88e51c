"""Robots from joint specifications: revolute, prismatic, fixed, and the named compositions
cylindrical (coaxial R + P) and spherical (three R about intersecting axes).

>>> import numpy as np, robodyn as rd
>>> arm = rd.Robot.from_joints([
...     rd.JointSpec("base", "C", axis=(0, 0, 1)),                  # cylindrical: 2 DOF
...     rd.JointSpec("wrist", "S", origin=rd.trans(0.5, 0, 0)),   # spherical: 3 DOF
... ])
>>> arm.dof, arm.structure
(5, 'RPRRR')
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from ..errors import ModelError, NonFiniteError, ShapeError, UnknownNameError
from .. import _core
from .links import _inertia_matrix

__all__ = ["JointSpec", "build_from_joints"]

_TYPES = {"R": 1, "P": 1, "FIXED": 0, "C": 2, "S": 3}


@dataclass
class JointSpec:
    """One joint and the body it carries.

    type: 'R' revolute, 'P' prismatic, 'fixed', 'C' cylindrical (R then P on `axis`), 'S'
    spherical (R about x, y, z of the joint frame, intersecting at its origin). `parent` is the
    name of the parent joint (None: the previous joint; '' or 'base': the base). `origin` is the
    joint frame in the parent's body frame (4x4). Mass, com, inertia (about the COM) are in the
    body frame after the joint. `qlim` is (lower, upper) or, for C/S, one pair per DOF.
    Units: m, kg, kg m^2; rad for revolute and m for prismatic limits; viscous [N m s/rad],
    coulomb [N m].

    >>> import numpy as np, robodyn as rd
    >>> arm = rd.Robot.from_joints([
    ...     rd.JointSpec("turn", "R", axis=(0, 0, 1)),
    ...     rd.JointSpec("slide", "P", axis=(1, 0, 0), origin=rd.trans(0, 0, 0.5), qlim=(0.0, 0.4), mass=1.0),
    ... ])
    >>> arm.structure, arm.fk([0.0, 0.2])[:3, 3]  # the slide 0.2 m out, 0.5 m up
    ('RP', array([0.2, 0. , 0.5]))
    """

    name: str
    type: str = "R"
    origin: np.ndarray | None = None
    axis: Sequence[float] = (0.0, 0.0, 1.0)
    parent: str | None = None
    mass: float = 0.0
    com: Sequence[float] = (0.0, 0.0, 0.0)
    inertia: np.ndarray | Sequence[float] | None = None
    qlim: Sequence | None = None
    active: bool = True
    viscous: float = 0.0
    coulomb: float = 0.0


def _has_root_link(m, c, I) -> bool:
    """Whether a root link (mass [kg], COM (3,) [m], inertia (3, 3) [kg m^2]) holds anything: the
    test for carrying it into a core model or a file (all of it, so that it comes back exactly)."""
    return bool(m) or bool(np.any(c)) or bool(np.any(I))


def _merge_inertia(m1, c1, I1, m2, c2, I2):
    """Mass, COM and inertia about the COM of two rigid bodies given in one frame (parallel axes)."""
    m = m1 + m2
    if m <= 0:
        return 0.0, np.zeros(3), I1 + I2
    c = (m1 * c1 + m2 * c2) / m

    def shift(mi, d):
        return mi * (float(d @ d) * np.eye(3) - np.outer(d, d))

    return m, c, I1 + shift(m1, c1 - c) + I2 + shift(m2, c2 - c)


def build_from_joints(cls, joints, base=None, tool=None, name="robot", configs=None):
    parents, types, axes, placements, masses, coms, inertias, qlo, qhi, active, names, visc, coul = ([] for _ in range(13))
    # joint name -> (body index it moves with, its frame in that body's frame); -1 is the base
    frame_of: dict[str, tuple[int, np.ndarray]] = {}
    root = (0.0, np.zeros(3), np.zeros((3, 3)))   # the root link: fixed joints on the base
    previous = None  # name of the joint listed before (parent=None means that one)
    if isinstance(joints, (str, bytes)) or not hasattr(joints, "__iter__") or isinstance(joints, np.ndarray) and joints.ndim == 0:
        raise ModelError(f"from_joints: expected a list of JointSpecs, got {type(joints).__name__}")
    for k, js in enumerate(joints):
        if not isinstance(js, JointSpec):
            raise ModelError(f"from_joints: item {k + 1} is a {type(js).__name__}; expected a JointSpec")
        t = str(js.type).upper()
        if t == "REVOLUTE":
            t = "R"
        if t == "PRISMATIC":
            t = "P"
        if t not in _TYPES:
            raise UnknownNameError(f"joint {js.name!r}: unknown type {js.type!r} (expected R, P, fixed, C or S)")
        if js.name in frame_of:
            raise ModelError(f"joint name {js.name!r} is used twice")
        origin = np.eye(4) if js.origin is None else np.asarray(js.origin, float)
        if origin.shape != (4, 4):
            raise ShapeError(f"joint {js.name!r}: origin must be 4x4, got {origin.shape}")
        if not np.all(np.isfinite(origin)):
            raise NonFiniteError(f"joint {js.name!r}: origin must be finite")
        if js.parent is None:
            p, offset = frame_of[previous] if previous is not None else (-1, np.eye(4))
        elif js.parent in ("", "base"):
            p, offset = -1, np.eye(4)
        elif js.parent in frame_of:
            p, offset = frame_of[js.parent]
        else:
            raise ModelError(f"joint {js.name!r}: parent {js.parent!r} is not a joint defined before it")
        # the joint frame in the frame of the moving body it hangs from (fixed joints folded in)
        origin = offset @ origin
        previous = js.name
        if t == "FIXED":
            # a fixed joint moves nothing: its body is welded to body p, at `origin` (to the root
            # link, base frame, when p is the base)
            frame_of[js.name] = (p, origin)
            if js.mass:
                R, x = origin[:3, :3], origin[:3, 3]
                part = (float(js.mass), R @ np.asarray(js.com, float) + x, R @ _inertia_matrix(js.inertia) @ R.T)
                if p >= 0:
                    masses[p], coms[p], inertias[p] = _merge_inertia(masses[p], coms[p], inertias[p], *part)
                else:
                    root = _merge_inertia(*root, *part)
            continue
        axis = np.asarray(js.axis, float)
        if axis.shape != (3,) or not np.linalg.norm(axis) > 0:
            raise ModelError(f"joint {js.name!r}: axis must be a non-zero 3-vector, got {js.axis}")
        nd = _TYPES[t]
        if t in ("R", "P"):
            parts = [(t, axis)]
        elif t == "C":
            parts = [("R", axis), ("P", axis)]
        else:
            parts = [("R", np.array([1.0, 0, 0])), ("R", np.array([0, 1.0, 0])), ("R", np.array([0, 0, 1.0]))]
        lims = js.qlim
        if lims is None:
            lims = [(-math.inf, math.inf)] * nd
        elif nd == 1:
            lims = [tuple(lims)]
        if len(lims) != nd:
            raise ModelError(f"joint {js.name!r}: qlim needs {nd} (lower, upper) pairs")
        for m, (jt, ax) in enumerate(parts):
            last_part = m == nd - 1
            parents.append(p)
            types.append(jt)
            axes.append(ax)
            placements.append(origin if m == 0 else np.eye(4))
            # the body carrying the mass is the last one of a composition
            masses.append(float(js.mass) if last_part else 0.0)
            coms.append(np.asarray(js.com, float) if last_part else np.zeros(3))
            inertias.append(_inertia_matrix(js.inertia) if last_part else np.zeros((3, 3)))
            qlo.append(lims[m][0])
            qhi.append(lims[m][1])
            active.append(bool(js.active))
            names.append(js.name if nd == 1 else f"{js.name}_{m + 1}")
            visc.append(js.viscous)
            coul.append(js.coulomb)
            p = len(parents) - 1
        frame_of[js.name] = (p, np.eye(4))
    if not parents:
        raise ModelError("a robot needs at least one moving joint")
    tool_T = np.eye(4) if tool is None else np.asarray(tool, float)
    tool_body = None
    if previous is not None:
        # the tool hangs from the last listed joint (trailing fixed joints become part of the tool)
        b, off = frame_of[previous]
        if b >= 0:
            tool_T, tool_body = off @ tool_T, b
    core = _core.model_from_joints(
        name, parents, "".join(types), np.array(axes), np.array(placements), mass=np.array(masses),
        com=np.array(coms), inertia=np.array(inertias), qlim=np.array([qlo, qhi]), viscous=np.array(visc),
        coulomb=np.array(coul), active=active, names=names, base=base, tool=tool_T, tool_body=tool_body,
    )
    if _has_root_link(*root):
        core._set_root_inertia(*root)
    return cls(core, name=name, configs=configs)
