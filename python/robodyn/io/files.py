"""File methods of `Robot`: URDF export, human-editable robot files.

- :meth:`RobotIOMixin.to_urdf` writes any robot (DH or not) as URDF. The URDF links are the
  robodyn *body* frames (joint frame after the joint motion), so the joint origins are the
  placements and the inertials are written as they are stored. For a standard-DH robot the DH link
  frame i differs from body frame i; it is added as a massless link ``link{i}_dh`` on a fixed
  joint, and the tool hangs from the DH frame of the tool body on a fixed joint ``tool_joint``
  (child link ``tool``), so the tool pose of the URDF is the robot's ``fk``.
- :meth:`RobotIOMixin.save` / :meth:`RobotIOMixin.load`: a TOML file for DH robots, with units in
  the comments and angles in degrees (``angle_unit = "deg"``); ``.urdf`` paths go through URDF.
  The format is described in ``docs/robot_files.md``.

>>> import numpy as np, robodyn as rd
>>> robot = rd.models.puma560()
>>> again = rd.Robot.from_urdf(robot.to_urdf())
>>> q = robot.random_q(rng=1)
>>> bool(np.allclose(again.fk(q), robot.fk(q), atol=1e-12))
True
"""
from __future__ import annotations

import math
import pathlib
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np

from ..errors import ModelError, NonFiniteError, RangeError, UnknownNameError
from ..robot.links import DHLink, _inertia_matrix
from ..robot.editing import _has_root_link, _root_of
from ..spatial import check_transform

__all__ = ["RobotIOMixin", "rpy_of", "FILE_FORMAT"]

# the format name written into robot files
FILE_FORMAT = "robodyn-robot"
_BIG = repr(float(np.finfo(float).max))  # "no limit" in URDF (read back as inf)


def _f(x) -> str:
    # a number with repr precision (round-trips exactly)
    x = float(x)
    if math.isinf(x):
        return _BIG if x > 0 else "-" + _BIG
    return repr(x + 0.0)  # + 0.0 turns -0.0 into 0.0


def rpy_of(R) -> tuple[float, float, float]:
    """Roll, pitch, yaw with ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (URDF convention), accurate near
    pitch = +-pi/2: roll is taken from ``Ry(pitch)^T Rz(yaw)^T R`` so the angles rebuild R to
    rounding error even where yaw and roll are not separately defined.

    >>> import numpy as np, robodyn as rd
    >>> R = rd.rpy(0.1, np.pi / 2 - 1e-9, -0.4)
    >>> bool(np.abs(rd.rpy(*rpy_of(R)) - R).max() < 1e-15)
    True
    """
    R = np.asarray(R, float)
    # pitch from the first column, yaw from its projection on the x-y plane
    pitch = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    yaw = math.atan2(R[1, 0], R[0, 0]) if math.hypot(R[0, 0], R[1, 0]) > 1e-12 else 0.0
    # what is left is Rx(roll)
    cy, sy, cp, sp = math.cos(yaw), math.sin(yaw), math.cos(pitch), math.sin(pitch)
    Rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    Ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    Rx = Ry.T @ Rz.T @ R
    roll = math.atan2(Rx[2, 1], Rx[1, 1])
    return roll, pitch, yaw


def _rpy_matrix(roll, pitch, yaw) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw), math.sin(yaw)
    return (np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1.0]]) @ np.array([[cp, 0, sp], [0, 1.0, 0], [-sp, 0, cp]])
            @ np.array([[1.0, 0, 0], [0, cr, -sr], [0, sr, cr]]))


def _origin(T) -> str:
    # <origin> of a 4x4 transform (omitted values are zero)
    T = np.asarray(T, float)
    r, p, y = rpy_of(T[:3, :3])
    return f'<origin xyz="{_f(T[0, 3])} {_f(T[1, 3])} {_f(T[2, 3])}" rpy="{_f(r)} {_f(p)} {_f(y)}"/>'


def _unique(names):
    # URDF joint and link names must be unique
    seen, out = set(), []
    for nm in names:
        base, k = str(nm), 1
        cand = base
        while cand in seen:
            k += 1
            cand = f"{base}_{k}"
        seen.add(cand)
        out.append(cand)
    return out


def _link_lines(name, m, c, I) -> list:
    """A URDF ``<link>`` with its ``<inertial>`` (COM and inertia about it in the link frame),
    or an empty link when it has no mass, COM or inertia."""
    if m == 0.0 and not np.any(c) and not np.any(I):
        return [f'  <link name="{name}"/>']
    return [f'  <link name="{name}">', "    <inertial>",
            f'      <origin xyz="{_f(c[0])} {_f(c[1])} {_f(c[2])}" rpy="0 0 0"/>',
            f'      <mass value="{_f(m)}"/>',
            f'      <inertia ixx="{_f(I[0, 0])}" ixy="{_f(I[0, 1])}" ixz="{_f(I[0, 2])}" '
            f'iyy="{_f(I[1, 1])}" iyz="{_f(I[1, 2])}" izz="{_f(I[2, 2])}"/>',
            "    </inertial>", "  </link>"]


# --- the TOML robot file ---------------------------------------------------------------------

_LINK_KEYS = {
    "name": "joint name",
    "joint": "R revolute (theta = q + offset) or P prismatic (d = q + offset)",
    "a": "m",
    "alpha": "{ang}",
    "d": "m",
    "theta": "{ang}",
    "offset": "{ang} (m for a prismatic joint)",
    "qlim": "[lower, upper] in {ang} (m for a prismatic joint); omitted: no limits",
    "mass": "kg",
    "com": "m, centre of mass in link frame i",
    "inertia": "kg m^2 about the COM, link frame i axes: [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]",
    "viscous": "N m s/rad (N s/m prismatic), joint side",
    "coulomb": "N m (N prismatic), joint side: Fc (Fc sign(qd)) or [Tc+, Tc-] (qd > 0, qd < 0)",
    "friction_offset": "N m (N prismatic)",
    "motor_inertia": "kg m^2, motor side (armature = motor_inertia * gear_ratio^2)",
    "gear_ratio": "motor turns per joint turn",
    "vmax": "{ang}/s (m/s prismatic)",
    "taumax": "N m (N prismatic)",
    "flip": "true: the joint turns the other way (theta = -q + offset; d = -q + offset prismatic)",
}
_TOP_KEYS = ("format", "version", "name", "convention", "angle_unit", "length_unit", "mass_unit", "description",
             "source", "gravity", "base", "tool", "root_link", "configurations", "link")
_DEFAULTS = {"offset": 0.0, "mass": 0.0, "viscous": 0.0, "coulomb": 0.0, "friction_offset": 0.0, "motor_inertia": 0.0,
             "gear_ratio": 1.0, "vmax": math.inf, "taumax": math.inf}


def _deg_text(x: float) -> float:
    # the shortest decimal in degrees that converts back to exactly x radians
    d = math.degrees(x)
    for k in range(0, 16):
        r = round(d, k)
        if math.radians(r) == x:
            return r + 0.0
    return d



def _path_arg(path, what: str):
    """A file path (str or os.PathLike), or a RangeError naming ``what``."""
    import os

    if not isinstance(path, (str, os.PathLike)):
        raise RangeError(f"{what}: expected a file path (str or os.PathLike), got {type(path).__name__}")
    return pathlib.Path(path)

def _toml_value(v) -> str:
    # one TOML value on one line (lists inline); strings through tomli-w for the escapes
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            raise NonFiniteError("NaN cannot be written to a robot file")
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v + 0.0)
    import tomli_w

    return tomli_w.dumps({"v": str(v)}).split("=", 1)[1].strip()


class _Reader:
    """Typed access to a parsed TOML table, with messages naming the file and the key."""

    def __init__(self, where: str, table: dict, known):
        self.where = where
        self.t = table
        for k in table:
            if k not in known:
                raise ModelError(f"{where}: unknown key {k!r} (known keys: {', '.join(known)})")

    def has(self, key):
        return key in self.t

    def get(self, key, default=None, required=False):
        if key not in self.t:
            if required:
                raise ModelError(f"{self.where}: missing key {key!r}")
            return default
        return self.t[key]

    def num(self, key, default=None, required=False, finite=True):
        v = self.get(key, default, required)
        if v is default and key not in self.t:
            return v
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ModelError(f"{self.where}.{key}: expected a number, got {v!r}")
        v = float(v)
        if finite and not math.isfinite(v):
            raise ModelError(f"{self.where}.{key}: must be finite, got {v}")
        if math.isnan(v):
            raise ModelError(f"{self.where}.{key}: NaN is not allowed")
        return v

    def nums(self, key, n=None, default=None, required=False, finite=True):
        v = self.get(key, default, required)
        if v is default and key not in self.t:
            return v
        if not isinstance(v, list) or any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in v):
            raise ModelError(f"{self.where}.{key}: expected a list of numbers, got {v!r}")
        if n is not None and len(v) not in ((n,) if isinstance(n, int) else n):
            raise ModelError(f"{self.where}.{key}: expected {n} numbers, got {len(v)}")
        out = [float(x) for x in v]
        if any(math.isnan(x) for x in out) or (finite and not all(math.isfinite(x) for x in out)):
            raise ModelError(f"{self.where}.{key}: values must be finite, got {v}")
        return out

    def text(self, key, default=None, required=False, choices=None):
        v = self.get(key, default, required)
        if v is default and key not in self.t:
            return v
        if not isinstance(v, str):
            raise ModelError(f"{self.where}.{key}: expected a string, got {v!r}")
        if choices and v not in choices:
            raise ModelError(f"{self.where}.{key}: expected one of {', '.join(map(repr, choices))}, got {v!r}")
        return v


def _pose_from(rd_where: str, tbl, to_rad) -> np.ndarray | None:
    # base / tool: xyz [m] + rpy [angle unit], or a 4x4 matrix
    if tbl is None:
        return None
    if not isinstance(tbl, dict):
        raise ModelError(f"{rd_where}: expected a table with xyz and rpy, got {tbl!r}")
    r = _Reader(rd_where, tbl, ("xyz", "rpy", "matrix"))
    if r.has("matrix"):
        if r.has("xyz") or r.has("rpy"):
            raise ModelError(f"{rd_where}: give either matrix or xyz/rpy, not both")
        M = r.get("matrix")
        try:
            M = np.array(M, dtype=float)
        except (TypeError, ValueError):
            raise ModelError(f"{rd_where}.matrix: expected 4 rows of 4 numbers") from None
        if M.shape != (4, 4):
            raise ModelError(f"{rd_where}.matrix: expected 4 rows of 4 numbers, got shape {M.shape}")

        try:
            return check_transform(M, rd_where)
        except ValueError as e:
            raise ModelError(f"{rd_where}.matrix: {e}") from None
    xyz = r.nums("xyz", 3, default=[0.0, 0.0, 0.0])
    ang = r.nums("rpy", 3, default=[0.0, 0.0, 0.0])
    T = np.eye(4)
    T[:3, :3] = _rpy_matrix(*(to_rad(a) for a in ang))
    T[:3, 3] = xyz
    return T


def _root_link_from(where: str, tbl):
    """The ``[root_link]`` table: (mass [kg], COM (3,) [m], inertia (3, 3) [kg m^2]) in frame 0."""
    if tbl is None:
        return None
    if not isinstance(tbl, dict):
        raise ModelError(f"{where}: expected a table with mass, com and inertia, got {tbl!r}")
    r = _Reader(where, tbl, ("mass", "com", "inertia"))
    m = r.num("mass", 0.0)
    if m < 0:
        raise ModelError(f"{where}.mass: must be >= 0, got {m}")
    c = r.nums("com", 3, default=[0.0, 0.0, 0.0])
    return m, np.array(c), _inertia_matrix(r.nums("inertia", 6, default=[0.0] * 6))


class RobotIOMixin:
    """Mixed into `robodyn.Robot`: ``to_urdf``, ``save``, ``load``, ``to_toml``, ``from_toml``.

    >>> import pathlib, tempfile, numpy as np, robodyn as rd
    >>> from robodyn.io import RobotIOMixin
    >>> r = rd.models.puma560()
    >>> isinstance(r, RobotIOMixin)
    True
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     a = rd.Robot.load(r.save(pathlib.Path(tmp) / "puma.toml"))  # the robot file
    ...     b = rd.Robot.load(r.save(pathlib.Path(tmp) / "puma.urdf"))  # URDF
    >>> q = [0.3, 0.4, -0.5, 0.6, 0.7, 0.8]  # rad
    >>> bool(np.allclose(a.fk(q), r.fk(q))), bool(np.allclose(b.fk(q), r.fk(q)))
    (True, True)
    """

    # --- URDF ------------------------------------------------------------------------------
    def to_urdf(self, path: str | pathlib.Path | None = None) -> str:
        """The robot as URDF text (also written to ``path`` when given).

        Links are the body frames (``link1 .. linkn``, root ``base_link``; a ``world`` link and a
        fixed ``base_joint`` when the base is not the identity); joints keep their names, origins
        (xyz, rpy), axes, limits (``continuous`` for an unlimited revolute joint; an infinite limit
        is written as the largest double and read back as infinity), ``<dynamics damping
        friction>``. Inertials are the body inertias (COM, inertia about the COM, body axes), and
        the root link's (:attr:`~robodyn.Robot.root_inertial`) on ``base_link``.
        Standard-DH link frames are fixed links ``link{i}_dh``; the tool is the fixed joint
        ``tool_joint`` to the link ``tool``. Not in URDF: motor inertia, gear ratio, friction
        offset, gravity, named configurations (use :meth:`save` for DH robots).

        >>> import robodyn as rd
        >>> text = rd.models.puma560().to_urdf()
        >>> text.count("<joint "), "tool_joint" in text
        (12, True)
        """
        d = self._desc
        n = self.dof
        jnames = _unique(d["names"])
        lines = ['<?xml version="1.0"?>',
                 f"<!-- {self.name}: written by robodyn Robot.to_urdf. Links are the body frames (joint frame after",
                 "     the motion); *_dh links are the DH link frames; 'tool' is the tool frame. Lengths in m, angles",
                 f"     in rad, masses in kg, inertia in kg m^2 about the COM. {_BIG} means no limit. -->",
                 f"<robot name={quoteattr(str(self.name))}>"]
        reserved = {"world", "base_link", "tool"}
        links = [f"link{i + 1}" for i in range(n)]
        lines += _link_lines("base_link", *_root_of(d))
        base = np.asarray(d["base"], float)
        if not np.array_equal(base, np.eye(4)):
            lines.append('  <link name="world"/>')
            lines.append('  <joint name="base_joint" type="fixed">')
            lines.append(f"    {_origin(base)}")
            lines.append('    <parent link="world"/>\n    <child link="base_link"/>\n  </joint>')
        lo, hi = d["qlim"]
        for i in range(n):
            # the body: its inertial in the body frame
            lines += _link_lines(links[i], float(d["mass"][i]), d["com"][i], d["inertia"][i])
            # the joint that moves it
            p = int(d["parents"][i])
            parent = "base_link" if p < 0 else links[p]
            rev = d["joint_types"][i] == "R"
            unlimited = not np.isfinite(lo[i]) and not np.isfinite(hi[i])
            jtype = ("continuous" if unlimited else "revolute") if rev else "prismatic"
            ax = d["axes"][i]
            lines += [f"  <joint name={quoteattr(jnames[i])} type=\"{jtype}\">",
                      f"    {_origin(d['placements'][i])}",
                      f'    <parent link="{parent}"/>', f'    <child link="{links[i]}"/>',
                      f'    <axis xyz="{_f(ax[0])} {_f(ax[1])} {_f(ax[2])}"/>']
            v, e = float(d["vmax"][i]), float(d["taumax"][i])
            if jtype == "continuous":
                if math.isfinite(v) or math.isfinite(e):
                    lines.append(f'    <limit effort="{_f(e)}" velocity="{_f(v)}"/>')
            else:
                lines.append(f'    <limit lower="{_f(lo[i])}" upper="{_f(hi[i])}" effort="{_f(e)}" velocity="{_f(v)}"/>')
            if d["viscous"][i] or d["coulomb"][i]:
                lines.append(f'    <dynamics damping="{_f(d["viscous"][i])}" friction="{_f(d["coulomb"][i])}"/>')
            lines.append("  </joint>")
        # DH link frames where they differ from the body frames
        frame_link = list(links)
        for i in range(n):
            fp = np.asarray(d["frame_post"][i], float)
            if not np.array_equal(fp, np.eye(4)):
                name = f"{links[i]}_dh"
                lines += [f'  <link name="{name}"/>', f"  <joint name={quoteattr(jnames[i] + '_dh')} type=\"fixed\">",
                          f"    {_origin(fp)}", f'    <parent link="{links[i]}"/>', f'    <child link="{name}"/>', "  </joint>"]
                frame_link[i] = name
        # the tool frame in the link frame of the tool body
        tb = int(d["tool_body"])
        lines += ['  <link name="tool"/>', '  <joint name="tool_joint" type="fixed">', f"    {_origin(d['tool'])}",
                  f'    <parent link="{frame_link[tb]}"/>', '    <child link="tool"/>', "  </joint>", "</robot>", ""]
        assert not reserved & set(links)
        text = "\n".join(lines)
        if path is not None:
            _path_arg(path, "to_urdf: path").write_text(text)
        return text

    # --- robot files ---------------------------------------------------------------------------
    def save(self, path: str | pathlib.Path, angle_unit: str = "deg") -> pathlib.Path:
        """Write the robot to a file: ``.toml`` (DH robots: the human-editable robot file, see
        ``docs/robot_files.md``) or ``.urdf`` (any robot, :meth:`to_urdf`). Returns the path.

        >>> import os, tempfile, numpy as np, robodyn as rd
        >>> path = rd.models.puma560().save(os.path.join(tempfile.mkdtemp(), "puma.toml"))
        >>> rd.Robot.load(path).dof
        6
        """
        path = _path_arg(path, "save: path")
        if path.suffix.lower() in (".urdf", ".xml"):
            self.to_urdf(path)
            return path
        if path.suffix.lower() != ".toml":
            raise UnknownNameError(f"save: unknown file type {path.suffix!r} (use .toml for the robot file or .urdf)")
        path.write_text(self.to_toml(angle_unit=angle_unit))
        return path

    def to_toml(self, angle_unit: str = "deg") -> str:
        """The robot file text (TOML) of a DH robot; ``angle_unit`` is "deg" (default) or "rad"
        (lengths in m, masses in kg, inertias in kg m^2).

        >>> import robodyn as rd
        >>> text = rd.models.planar2r().to_toml()
        >>> [line for line in text.splitlines() if line.startswith(("format", "angle_unit"))]
        ['format = "robodyn-robot"', 'angle_unit = "deg"                       # "deg" or "rad"']
        """
        if getattr(self, "links", None) is None:
            raise ModelError(f"robot {self.name!r} is not a DH robot: the robot file holds DH tables; use to_urdf() or save('x.urdf')")
        if angle_unit not in ("deg", "rad"):
            raise UnknownNameError(f"angle_unit: expected 'deg' or 'rad', got {angle_unit!r}")
        ang = (lambda x: _deg_text(float(x))) if angle_unit == "deg" else (lambda x: float(x))
        d = self._desc
        types = [l.joint for l in self.links]

        def line(key, value, comment=None):
            s = f"{key} = {_toml_value(value)}"
            return s if not comment else f"{s:<40} # {comment.format(ang=angle_unit)}"

        out = ["# robodyn robot file: a serial arm by its Denavit-Hartenberg table (docs/robot_files.md).",
               f"# Units: lengths in m, angles in {angle_unit} (angle_unit: DH angles, offsets, limits, configurations,",
               "# rpy), masses in kg, inertias in kg m^2 about the COM in link frame i; prismatic joints in m.",
               line("format", FILE_FORMAT), line("version", 1),
               line("name", str(self.name)),
               line("convention", self.convention or "standard",
                    "standard: T_i = Rz(theta) Tz(d) Tx(a) Rx(alpha); modified: T_i = Tx(a) Rx(alpha) Tz(d) Rz(theta)"),
               line("angle_unit", angle_unit, '"deg" or "rad"'), line("length_unit", "m"), line("mass_unit", "kg")]
        if self.description:
            out.append(line("description", str(self.description)))
        if self.source:
            out.append(line("source", str(self.source)))
        out.append(line("gravity", [float(x) for x in d["gravity"]], "m/s^2 in the base frame"))
        # base and tool as translation + rpy
        for key, T, what in (("base", d["base"], "world -> frame 0"), ("tool", d["tool"], "link frame n -> tool")):
            T = np.asarray(T, float)
            if np.array_equal(T, np.eye(4)):
                continue
            out += ["", f"[{key}]{'':<34} # {what}: translate xyz [m], then rotate rpy = Rz(yaw) Ry(pitch) Rx(roll) [{angle_unit}]",
                    line("xyz", [float(x) + 0.0 for x in T[:3, 3]]), line("rpy", [ang(a) for a in rpy_of(T[:3, :3])])]
        # the root link (fixed to frame 0), when it has mass
        m, c, I = _root_of(d)
        if _has_root_link(m, c, I):
            out += ["", f"[root_link]{'':<29} # fixed to frame 0: moves only with a robot that carries this one",
                    line("mass", m, "kg"), line("com", [float(x) + 0.0 for x in c], "m, centre of mass in frame 0"),
                    line("inertia", [float(x) + 0.0 for x in (I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[1, 2], I[0, 2])],
                         "kg m^2 about the COM, frame 0 axes: [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]")]
        # named configurations
        out += ["", f"[configurations]{'':<24} # revolute joints in {angle_unit}, prismatic joints in m"]
        for k, q in self.configs.items():
            out.append(line(k, [ang(v) if t == "R" else float(v) for v, t in zip(q, types)]))
        # which optional keys any link needs
        opt = [k for k in ("viscous", "coulomb", "friction_offset", "motor_inertia", "gear_ratio", "vmax", "taumax")
               if any(np.any(np.asarray(getattr(l, k), float) != _DEFAULTS[k]) for l in self.links)]
        for i, l in enumerate(self.links):
            lin = (lambda x: float(x)) if l.joint == "P" else ang
            out += ["", f"[[link]]{'':<32} # link {i + 1}"]
            out.append(line("name", str(d["names"][i])))
            out.append(line("joint", l.joint, _LINK_KEYS["joint"]))
            out.append(line("a", float(l.a), "m"))
            out.append(line("alpha", ang(l.alpha), "{ang}"))
            out.append(line("d", float(l.d), "m" + (" (fixed part; d = q + offset + d)" if l.joint == "P" else "")))
            out.append(line("theta", ang(l.theta), "{ang}" + (" (fixed part; theta = q + offset + theta)" if l.joint == "R" else "")))
            out.append(line("offset", lin(l.offset), "m" if l.joint == "P" else "{ang}"))
            if l.flip:
                out.append(line("flip", True, _LINK_KEYS["flip"]))
            if l.qlim is not None:
                out.append(line("qlim", [lin(l.qlim[0]), lin(l.qlim[1])], "m" if l.joint == "P" else "{ang}"))
            out.append(line("mass", float(l.mass), "kg"))
            out.append(line("com", [float(x) + 0.0 for x in l.com], _LINK_KEYS["com"]))
            I = np.asarray(l.inertia, float)
            out.append(line("inertia", [float(x) + 0.0 for x in (I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[1, 2], I[0, 2])],
                            "kg m^2 about the COM: [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]"))
            for k in opt:
                if k == "coulomb" and isinstance(l.coulomb, tuple):  # sign-dependent: [Tc+, Tc-]
                    out.append(line(k, [float(x) for x in l.coulomb], _LINK_KEYS[k]))
                    continue
                v = float(getattr(l, k))
                unit = _LINK_KEYS[k]
                if k == "vmax" and l.joint == "R":
                    v = ang(v) if math.isfinite(v) else v
                out.append(line(k, v, unit))
        return "\n".join(out) + "\n"

    @classmethod
    def load(cls, path: str | pathlib.Path, name: str | None = None):
        """A robot from a file: ``.toml`` (the robot file written by :meth:`save`) or ``.urdf``.

        A bad file raises ``ValueError`` naming the file and the key or link (missing key, wrong
        type, unknown joint letter, unknown key).

        >>> import robodyn as rd, pathlib
        >>> root = pathlib.Path(rd.__file__).resolve().parents[2]
        >>> rd.Robot.load(root / "examples" / "puma560.toml").structure   # doctest: +SKIP
        'RRRRRR'
        """
        path = _path_arg(path, "load: path")
        if not path.exists():
            raise ModelError(f"load: no such file {str(path)!r}")
        if path.suffix.lower() in (".urdf", ".xml"):
            return cls.from_urdf(path, name=name)
        if path.suffix.lower() != ".toml":
            raise UnknownNameError(f"load: unknown file type {path.suffix!r} (expected .toml or .urdf)")
        return cls.from_toml(path.read_text(), where=str(path), name=name)

    @classmethod
    def from_toml(cls, text: str, where: str = "robot file", name: str | None = None):
        """A robot from the text of a robot file (see :meth:`load`); ``where`` names it in errors.

        >>> import numpy as np, robodyn as rd
        >>> r = rd.models.planar2r()
        >>> again = rd.Robot.from_toml(r.to_toml())
        >>> again.name, bool(np.allclose(again.fk([0.3, 0.5]), r.fk([0.3, 0.5])))
        ('planar 2R', True)
        """
        if not isinstance(text, str):
            raise RangeError(f"from_toml: expected the text of a robot file (str), got {type(text).__name__}; "
                             "Robot.load(path) reads a file")
        try:
            import tomllib
        except ModuleNotFoundError:  # pragma: no cover - Python < 3.11
            import tomli as tomllib

        try:
            doc = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise ModelError(f"{where}: not valid TOML: {e}") from None
        top = _Reader(where, doc, _TOP_KEYS)
        fmt = top.text("format", FILE_FORMAT)
        if fmt != FILE_FORMAT:
            raise ModelError(f"{where}.format: expected {FILE_FORMAT!r}, got {fmt!r}")
        version = top.num("version", 1)
        if version != 1:
            raise ModelError(f"{where}.version: this robodyn reads version 1, got {version}")
        unit = top.text("angle_unit", required=True, choices=("deg", "rad"))
        top.text("length_unit", "m", choices=("m",))
        top.text("mass_unit", "kg", choices=("kg",))
        to_rad = math.radians if unit == "deg" else float
        conv = top.text("convention", required=True, choices=("standard", "modified"))
        rname = top.text("name", required=True)
        rows = top.get("link", required=True)
        if not isinstance(rows, list) or not rows or not all(isinstance(r, dict) for r in rows):
            raise ModelError(f"{where}: 'link' must be one or more [[link]] tables")
        links = []
        types = []
        for i, row in enumerate(rows):
            w = f"{where}: link {i + 1}" + (f" ({row['name']!r})" if isinstance(row.get("name"), str) else "")
            r = _Reader(w, row, tuple(_LINK_KEYS))
            j = r.text("joint", required=True)
            if j.upper() not in ("R", "P"):
                raise ModelError(f"{w}.joint: unknown joint type {j!r} (expected 'R' revolute or 'P' prismatic)")
            j = j.upper()
            lin = float if j == "P" else to_rad
            kw: dict[str, Any] = dict(joint=j, name=r.text("name"))
            kw["a"] = r.num("a", required=True)
            kw["alpha"] = to_rad(r.num("alpha", required=True))
            kw["d"] = r.num("d", required=(j == "R"), default=0.0)
            kw["theta"] = to_rad(r.num("theta", required=(j == "P"), default=0.0))
            kw["offset"] = lin(r.num("offset", 0.0))
            flip = r.get("flip", False)
            if not isinstance(flip, bool):
                raise ModelError(f"{w}.flip: expected true or false, got {flip!r}")
            kw["flip"] = flip
            ql = r.nums("qlim", 2, finite=False)
            if ql is not None:
                if not ql[0] <= ql[1]:
                    raise ModelError(f"{w}.qlim: lower {ql[0]} is above upper {ql[1]}")
                kw["qlim"] = (lin(ql[0]) if math.isfinite(ql[0]) else ql[0], lin(ql[1]) if math.isfinite(ql[1]) else ql[1])
            kw["mass"] = r.num("mass", 0.0)
            if kw["mass"] < 0:
                raise ModelError(f"{w}.mass: must be >= 0, got {kw['mass']}")
            kw["com"] = r.nums("com", 3, default=[0.0, 0.0, 0.0])
            I = r.nums("inertia", (3, 6), default=[0.0] * 6)
            kw["inertia"] = I
            for k in ("viscous", "coulomb", "friction_offset", "motor_inertia", "gear_ratio"):
                if k == "coulomb" and isinstance(r.get(k, None), list):  # sign-dependent [Tc+, Tc-]
                    tc = r.nums(k, 2)
                    if tc[0] < tc[1]:
                        raise ValueError(f"{w}.coulomb: [Tc+, Tc-] needs Tc+ >= Tc- (friction opposes the motion), got {tc}")
                    kw[k] = (tc[0], tc[1])
                    continue
                kw[k] = r.num(k, _DEFAULTS[k])
                if k in ("viscous", "coulomb", "motor_inertia") and kw[k] < 0:
                    raise ModelError(f"{w}.{k}: must be >= 0, got {kw[k]}")
            for k in ("vmax", "taumax"):
                v = r.num(k, math.inf, finite=False)
                if v < 0:
                    raise ModelError(f"{w}.{k}: must be >= 0, got {v}")
                kw[k] = lin(v) if (k == "vmax" and math.isfinite(v)) else v
            try:
                links.append(DHLink(**kw))
            except ValueError as e:
                raise ModelError(f"{w}: {e}") from None
            types.append(j)
        base = _pose_from(f"{where}: base", top.get("base"), to_rad)
        tool = _pose_from(f"{where}: tool", top.get("tool"), to_rad)
        configs = {}
        ctab = top.get("configurations", {})
        if not isinstance(ctab, dict):
            raise ModelError(f"{where}: 'configurations' must be a table of name = [values]")
        cr = _Reader(f"{where}: configurations", ctab, tuple(ctab))
        for k in ctab:
            q = cr.nums(k, len(links))
            configs[k] = [to_rad(v) if t == "R" else v for v, t in zip(q, types)]
        robot = cls.from_dh(links, convention=conv, base=base, tool=tool, name=name or rname, configs=configs,
                            source=top.text("source"), description=top.text("description"))
        g = top.nums("gravity", 3)
        if g is not None:
            if not np.linalg.norm(g) <= 1e3:
                raise ValueError(f"{where}: gravity must be a vector of at most 1000 m/s^2, got {list(g)}")
            robot.gravity = np.array(g)
            robot._desc = robot._describe()
        root = _root_link_from(f"{where}: root_link", top.get("root_link"))
        if root is not None:
            try:
                robot._set_root_inertia(*root)
            except ValueError as e:
                raise ModelError(f"{where}: root_link: {e}") from None
            robot._desc = robot._describe()
        return robot
