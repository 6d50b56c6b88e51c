"""The `Robot` class users meet (`DHLink`, one row of a Denavit–Hartenberg table, is in
`robodyn.robot.links`).

`Robot` subclasses the Rust `robodyn._core.Model`: the numeric methods (`fk`, `fk_all`,
`jacobian`, `jacobian_analytic`, `jacobian_dot_qd`, and the dynamics added later) are the Rust
methods themselves. Each accepts one configuration ``(n,)`` or a batch ``(N, n)`` and answers in
kind; a batch runs in parallel in Rust with the GIL released.
"""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from ..errors import ModelError, ShapeError, UnknownNameError, as_floats, check_number
from .. import _core
from ..io.files import RobotIOMixin
from ..spatial import check_transform
from .dynamics import RobotDynamicsMixin
from .ik import RobotIKMixin
from .analytic_jacobians import RobotAnalyticJacobiansMixin
from .editing import RobotEditingMixin, _core_from_desc, _install_root, _root_of
from .manipulability import RobotManipulabilityMixin
from .motors import RobotMotorsMixin
from .poe import RobotPoEMixin
from .taskspace import RobotTaskSpaceMixin
from .joints import JointSpec, build_from_joints
from . import links as _links_module
from .links import DHLink, _coulomb_column
from ..collision.model import RobotCollisionMixin, carry_collision
from ..collision.loading import attach_urdf_collision

__all__ = ["DHLink", "Robot"]

#: description keys that a DH table holds per joint (what `_rebuild` writes into `links`)
_TABLE_KEYS = frozenset(("mass", "com", "inertia", "viscous", "coulomb", "coulomb_asym", "friction_offset",
                         "motor_inertia", "gear_ratio", "vmax", "taumax", "qlim", "names"))


def _named(links, names):
    """The links with their joint names written in (as a loaded robot file has them)."""
    return [replace(l, name=str(nm)) for l, nm in zip(links, names)]


def _table_with(links, desc, overrides) -> list:
    """The DH table ``links`` with the per-joint values of ``overrides`` (description layout:
    inertials in body frames, converted to link frame i through ``frame_post``) written in."""
    d = dict(desc)
    d.update(overrides)
    out = []
    for i, l in enumerate(links):
        kw = {"name": str(d["names"][i])}
        Rf, pf = d["frame_post"][i][:3, :3], d["frame_post"][i][:3, 3]
        if "mass" in overrides:
            kw["mass"] = float(d["mass"][i])
        if "com" in overrides:
            kw["com"] = Rf.T @ (np.asarray(d["com"][i], float) - pf)
        if "inertia" in overrides:
            kw["inertia"] = Rf.T @ np.asarray(d["inertia"][i], float) @ Rf
        for k in ("viscous", "friction_offset", "motor_inertia", "gear_ratio", "vmax", "taumax"):
            if k in overrides:
                kw[k] = float(d[k][i])
        if "coulomb" in overrides or "coulomb_asym" in overrides:
            c, a = float(d["coulomb"][i]), float(d.get("coulomb_asym", np.zeros(len(links)))[i])
            kw["coulomb"] = c if a == 0 else (c + a, a - c)
        if "qlim" in overrides:
            lo, hi = (float(x) for x in np.asarray(d["qlim"], float)[:, i])
            kw["qlim"] = None if not (np.isfinite(lo) or np.isfinite(hi)) else (lo, hi)
        out.append(replace(l, **kw))
    return out


def _splice(items, conv, base, tool):
    """The DH table of ``items`` (DHLinks, dicts of DHLink fields, or DH robots whose tables are
    spliced in, as the Toolbox's ``DHRobot([r1, r2])``), and the base and tool: the first robot's
    base and the last robot's tool unless given. A robot in the middle may have neither."""
    links = []
    for k, it in enumerate(items):
        if isinstance(it, DHLink):
            links.append(it)
        elif isinstance(it, dict):
            links.append(DHLink(**it))
        elif isinstance(it, Robot):
            if it.links is None:
                raise ModelError(f"from_dh: item {k + 1} ({it.name}) is not a DH robot (it has no DH table); "
                                 "mount it with robot.attach(other) instead")
            if it.convention != conv:
                raise ModelError(f"from_dh: item {k + 1} ({it.name}) uses {it.convention} DH, the table {conv} DH")
            has_base, has_tool = not np.array_equal(it.base, np.eye(4)), not np.array_equal(it.tool, np.eye(4))
            if has_base and k > 0 or has_tool and k < len(items) - 1:
                raise ModelError(f"from_dh: item {k + 1} ({it.name}) has a {'base' if has_base and k > 0 else 'tool'} "
                                 "transform, which a DH table cannot hold between links")
            if k > 0 and it.root_inertial[0]:
                raise ModelError(f"from_dh: item {k + 1} ({it.name}) has a root link ({it.root_inertial[0]:g} kg), which a "
                                 "DH table cannot hold between links; mount it with robot.attach(other)")
            base = it.base if (has_base and base is None) else base
            tool = it.tool if (has_tool and tool is None) else tool
            # names the robot chose are kept; default ones (q1..qn) are numbered again in the whole
            links.extend(replace(l, name=None if nm == f"q{i + 1}" else str(nm))
                         for i, (l, nm) in enumerate(zip(it.links, it.joint_names)))
        else:
            raise ModelError(f"from_dh: item {k + 1} is a {type(it).__name__}; expected DHLinks or DH robots")
    return links, base, tool


def _check_T(T, what):

    return None if T is None else check_transform(T, what)


class Robot(_core.Model, RobotDynamicsMixin, RobotIKMixin, RobotManipulabilityMixin, RobotIOMixin, RobotEditingMixin,
            RobotPoEMixin, RobotMotorsMixin, RobotTaskSpaceMixin, RobotAnalyticJacobiansMixin,
            RobotCollisionMixin):
    """A robot manipulator: kinematics and dynamics on one model.

    Build one with :meth:`from_dh`, :meth:`from_urdf`, :meth:`load` or from ``robodyn.models``.

    >>> import numpy as np, robodyn as rd
    >>> robot = rd.Robot.from_dh([rd.DHLink(a=1.0), rd.DHLink(a=1.0)], name="2R")
    >>> np.round(robot.fk([0.0, np.pi / 2])[:3, 3], 12)
    array([1., 1., 0.])
    >>> robot.jacobian([0.0, 0.0]).shape
    (6, 2)
    """

    def __init__(self, core: _core.Model | None = None, *, name: str | None = None, links=None,
                 convention: str | None = None, configs: dict | None = None, source: str | None = None,
                 description: str | None = None):
        if core is None:
            raise ModelError("Robot needs a model: use Robot.from_dh, Robot.from_urdf, Robot.load or robodyn.models")
        self._set_core(core)
        self.name = name or self._core_name
        self.links = list(links) if links is not None else None
        self.convention = convention
        self.source = source
        self.description = description
        self._desc = self._describe()
        n = self.dof
        self.configs: dict[str, np.ndarray] = {"qz": np.zeros(n)}
        for k, v in (configs or {}).items():
            if not str(k).isidentifier() or hasattr(type(self), k):
                raise ValueError(f"configuration name {k!r}: expected a name like 'qr' that is not a Robot "
                                 "attribute or method")
            v = as_floats(v, "v")
            if v.shape != (n,):
                raise ShapeError(f"configuration {k!r}: expected {n} values, got shape {v.shape}")
            self.configs[k] = v
        # named configurations as attributes: robot.qz, robot.qr, ... (no __getattr__ hook: it
        # would slow every attribute access, including the Rust methods)
        for k, v in self.configs.items():
            setattr(self, k, v)

    # --- construction -------------------------------------------------------------------
    @classmethod
    def from_dh(cls, links: Iterable[DHLink], convention: str = "standard", base=None, tool=None,
                name: str = "robot", configs: dict | None = None, source: str | None = None,
                description: str | None = None) -> "Robot":
        """A serial robot from a DH table (a list of :class:`DHLink`).

        ``convention="standard"``: ``T_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)``;
        ``convention="modified"`` (Craig): ``T_i = Tx(a) Rx(alpha) Tz(d) Rz(theta)``.
        ``base`` and ``tool`` are optional 4x4 transforms (world -> frame 0, frame n -> tool).

        >>> import numpy as np, robodyn as rd
        >>> arm = rd.Robot.from_dh([rd.DHLink(a=1.0, mass=1.0, com=(-0.5, 0, 0)),
        ...                         rd.DHLink(a=1.0, mass=1.0, com=(-0.5, 0, 0))], name="2R")
        >>> arm.dof, arm.fk([0.0, np.pi / 2])[:3, 3].round(12).tolist()     # tool at (1, 1, 0) m
        (2, [1.0, 1.0, 0.0])
        """
        conv = str(convention).lower()
        if conv not in ("standard", "modified"):
            raise UnknownNameError(f"convention: expected 'standard' or 'modified', got {convention!r}")
        if isinstance(links, (str, bytes)) or not hasattr(links, "__iter__") or isinstance(links, np.ndarray) and links.ndim == 0:
            raise ModelError(f"from_dh: expected a list of DHLinks (or DH robots), got {type(links).__name__}")
        items = list(links)
        links, base, tool = _splice(items, conv, base, tool)
        if not links:
            raise ModelError("from_dh: the DH table is empty")
        n = len(links)
        qlim = np.array([[l.qlim[0] if l.qlim else -np.inf for l in links], [l.qlim[1] if l.qlim else np.inf for l in links]])
        core = _core.model_from_dh_table(
            name, conv,
            np.array([l.a for l in links]), np.array([l.alpha for l in links]),
            np.array([l.d for l in links]), np.array([l.theta for l in links]),
            "".join(l.joint for l in links),
            offset=np.array([l.offset for l in links]), qlim=qlim,
            mass=np.array([l.mass for l in links]), com=np.array([l.com for l in links]).reshape(n, 3),
            inertia=np.array([l.inertia for l in links]).reshape(n, 3, 3),
            viscous=np.array([l.viscous for l in links]), coulomb=_coulomb_column([l.coulomb for l in links]),
            motor_inertia=np.array([l.motor_inertia for l in links]), gear_ratio=np.array([l.gear_ratio for l in links]),
            base=_check_T(base, "base"), tool=_check_T(tool, "tool"),
            friction_offset=np.array([l.friction_offset for l in links]),
            vmax=np.array([l.vmax for l in links]), taumax=np.array([l.taumax for l in links]),
        )
        if isinstance(items[0], Robot):
            _install_root(core, items[0]._desc)  # the first robot's root link stays on the base
        robot = cls(core, name=name, links=links, convention=conv, configs=configs, source=source, description=description)
        changes = {}
        if any(l.name for l in links):
            changes["names"] = [l.name or f"q{i + 1}" for i, l in enumerate(links)]
        if any(l.flip for l in links):
            # a flipped joint moves about -z of its frame: Rz(-q) Rz(offset) = Rz(offset - q)
            changes["axes"] = np.asarray(robot._desc["axes"], float) * np.array([-1.0 if l.flip else 1.0 for l in links])[:, None]
        return robot._rebuild_desc(**changes) if changes else robot

    @classmethod
    def from_urdf(cls, urdf: str | Path, base_link: str | None = None, tip_link: str | None = None,
                  name: str | None = None, srdf=None, *, xacro_args: dict | None = None, package_dirs=None) -> "Robot":
        """A robot from a URDF file path or URDF text.

        A ``.xacro`` file is expanded first (``xacro_args``: its ``$(arg ...)`` values;
        ``$(find pkg)`` / ``package://`` through ``package_dirs`` and ROS_PACKAGE_PATH, see
        :func:`robodyn.io.xacro.expand`).

        Revolute, continuous, prismatic and fixed joints; origins (xyz, rpy), axes, limits and
        inertials. Fixed joints are merged into their parent. ``base_link`` / ``tip_link`` select a
        sub-chain; a malformed file or a missing link raises ``ValueError`` naming the element and line.
        ``srdf`` (a path or text) drops its ``<disable_collisions>`` pairs from the ``<collision>``
        geometry (``robot.collision``); mesh ``package://`` paths are looked up in ``package_dirs``
        then ``ROS_PACKAGE_PATH`` (docs/collision.md).

        >>> import robodyn as rd
        >>> text = rd.models.puma560().to_urdf()                 # any URDF text or file path
        >>> rd.Robot.from_urdf(text).dof, rd.Robot.from_urdf(text, tip_link="link3").dof
        (6, 3)
        >>> rd.Robot.from_urdf("<robot name='x'><link name='a'/></robot>")
        Traceback (most recent call last):
        ...
        robodyn.URDFError: URDF error at line 1: no revolute, continuous or prismatic joint below link 'a'
        """
        text = str(urdf)
        source = None
        if xacro_args and text.lstrip().startswith("<"):
            raise ModelError("from_urdf: xacro_args go with a .xacro file; URDF text takes no arguments "
                             "(expand the xacro first, or pass its path)")
        if not text.lstrip().startswith("<"):
            p = Path(text)
            try:
                is_file = len(text) < 4096 and p.is_file()
            except (OSError, ValueError):  # a name too long or with NUL bytes: not a file
                is_file = False
            if not is_file:
                shown = text if len(text) <= 80 else text[:77] + "..."
                raise ModelError(f"from_urdf: no such file {shown!r} (pass a path or the URDF text itself)")
            source = str(p)
            try:
                from ..io import xacro  # ROS xacro files (issue 23)
                text = xacro.expand(p, xacro_args, package_dirs) if xacro.is_xacro(p) or xacro_args else p.read_text()
            except UnicodeDecodeError as e:
                raise ValueError(f"from_urdf: {p} is not UTF-8 text ({e.reason} at byte {e.start})") from None
        core = _core.model_from_urdf(text, base_link, tip_link)
        robot = cls(core, name=name or core._core_name, source=source)
        # <collision> geometry (meshes through package_dirs / ROS_PACKAGE_PATH), SRDF pairs
        attach_urdf_collision(robot, text, source, srdf=srdf, package_dirs=package_dirs)
        return robot

    @classmethod
    def from_joints(cls, joints: Sequence["JointSpec"], base=None, tool=None, name: str = "robot",
                    configs: dict | None = None) -> "Robot":
        """A robot (serial or tree) from joint specifications; see :class:`robodyn.JointSpec`.

        Joint types 'R', 'P', 'fixed', and the compositions 'C' (cylindrical: R then P on one axis)
        and 'S' (spherical: three R about intersecting x, y, z axes). A fixed joint welds its body
        (mass, COM, inertia) to its parent's (to the root link, :attr:`root_inertial`, when that
        is the base) and moves the frames of the joints listed below it.

        >>> import robodyn as rd
        >>> arm = rd.Robot.from_joints([
        ...     rd.JointSpec("shoulder", "R", axis=(0, 0, 1)),
        ...     rd.JointSpec("bracket", "fixed", origin=rd.trans(0.3, 0, 0), mass=2.0),
        ...     rd.JointSpec("elbow", "R", origin=rd.trans(0.2, 0, 0), axis=(0, 0, 1), mass=1.0)])
        >>> arm.dof, arm.fk([0.0, 0.0])[:3, 3].tolist()          # elbow 0.5 m out
        (2, [0.5, 0.0, 0.0])
        """

        return build_from_joints(cls, joints, base=base, tool=tool, name=name, configs=configs)

    def _rebuild(self, **overrides) -> "Robot":
        """A new Robot with parts of the description replaced (names, base, tool, masses...; the
        keys and body-frame layout of ``_describe``).

        A DH robot keeps its DH table (``links``) as the one description: per-joint values are
        written into the table and the robot is built from it again, the path ``Robot.load`` takes,
        so ``table()``, ``to_toml()``, ``save()`` and pickling say what the dynamics use and a saved
        copy comes back bit for bit.
        """
        if self.links is not None and _TABLE_KEYS & overrides.keys():
            links = _table_with(self.links, self._desc, overrides)
            return self._from_table(links, **{k: v for k, v in overrides.items() if k not in _TABLE_KEYS})
        return self._rebuild_desc(**overrides)

    def _rebuild_desc(self, **overrides) -> "Robot":
        """`_rebuild` from the description alone (the DH table, if any, is carried unchanged)."""
        d = dict(self._desc)
        d.update(overrides)
        d["gravity"] = overrides.get("gravity", self.gravity)
        core = _core_from_desc(d)
        new = type(self)(core, name=self.name, links=self.links, convention=self.convention,
                         configs=self._user_configs(), source=self.source, description=self.description)
        carry_collision(self, new)
        return new

    def _user_configs(self) -> dict:
        return {k: v for k, v in self.configs.items() if k != "qz"}

    def _from_table(self, links, base=None, tool=None, gravity=None) -> "Robot":
        """This DH robot built again from the DH table ``links`` (as ``Robot.load`` builds it)."""
        new = type(self).from_dh(links, convention=self.convention, base=self.base if base is None else base,
                                 tool=self.tool if tool is None else tool, name=self.name,
                                 configs=self._user_configs(), source=self.source, description=self.description)
        new.gravity = self.gravity if gravity is None else gravity
        _install_root(new, self._desc)  # a DH table has no root link: it is carried beside it
        new._desc = new._describe()
        carry_collision(self, new)
        return new

    def _link_inertial(self, i: int):
        """(mass [kg], COM (3,) [m], inertia about the COM (3, 3) [kg m^2]) of body i in link frame i."""
        if self.links is not None:
            l = self.links[i]
            return float(l.mass), np.array(l.com, float), np.array(l.inertia, float)
        d = self._desc
        Rf, pf = d["frame_post"][i][:3, :3], d["frame_post"][i][:3, 3]
        return float(d["mass"][i]), Rf.T @ (d["com"][i] - pf), Rf.T @ d["inertia"][i] @ Rf

    def _with_link_inertials(self, values: dict) -> "Robot":
        """A copy with the inertials of some bodies replaced: ``{i: (mass, com, inertia)}`` in link
        frame i (COM [m], inertia about the COM [kg m^2]), the frame of the DH table."""
        if self.links is not None:
            links = list(self.links)
            for i, (m, c, I) in values.items():
                links[i] = replace(links[i], mass=float(m), com=np.array(c, float), inertia=np.array(I, float))
            return self._from_table(_named(links, self.joint_names))
        d = self._desc
        mass, com, inertia = np.array(d["mass"], float), np.array(d["com"], float), np.array(d["inertia"], float)
        for i, (m, c, I) in values.items():
            Rf, pf = d["frame_post"][i][:3, :3], d["frame_post"][i][:3, 3]
            mass[i], com[i], inertia[i] = m, Rf @ c + pf, Rf @ I @ Rf.T
        return self._rebuild_desc(mass=mass, com=com, inertia=inertia)

    # --- description --------------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of joints (alias of ``dof``, as in the Robotics Toolbox).

        >>> import robodyn as rd
        >>> rd.models.puma560().n
        6
        """
        return self.dof

    @property
    def joint_names(self) -> list[str]:
        """Joint names, q1...qn for DH robots, the URDF's names for URDF robots.

        >>> import robodyn as rd
        >>> rd.models.planar2r().joint_names
        ['q1', 'q2']
        """
        return list(self._desc["names"])

    @property
    def joint_types(self) -> list[str]:
        """'R' (revolute, q in rad) or 'P' (prismatic, q in m) per joint.

        >>> import robodyn as rd
        >>> rd.models.get("cylindrical").joint_types
        ['R', 'P', 'P']
        """
        return list(self._desc["joint_types"])

    @property
    def structure(self) -> str:
        """Joint letters, e.g. 'RRRRRR' (Robotics Toolbox name).

        >>> import robodyn as rd
        >>> rd.models.puma560().structure, rd.models.get("cartesian").structure
        ('RRRRRR', 'PPP')
        """
        return "".join(self.joint_types)

    @property
    def parents(self) -> list[int]:
        """Parent body index per joint (0-based; -1 for a root, i.e. the base).

        >>> import robodyn as rd
        >>> rd.models.planar3r().parents  # a serial chain
        [-1, 0, 1]
        """
        return list(self._desc["parents"])

    @property
    def qlim(self) -> np.ndarray:
        """Joint limits, shape (2, n): row 0 lower, row 1 upper [rad or m] (inf where unlimited).

        >>> import numpy as np, robodyn as rd
        >>> r = rd.models.puma560()
        >>> r.qlim.shape
        (2, 6)
        >>> np.degrees(r.qlim[:, 2]).round(1)  # q3 in deg
        array([-225.,   45.])
        """
        return self._desc["qlim"].copy()

    @property
    def vmax(self) -> np.ndarray:
        """Joint speed limits, shape (n,) [rad/s, or m/s for a prismatic joint]: a URDF's
        ``<limit velocity>``, a DH link's ``vmax``; ``inf`` for a joint the model gives none (as
        :attr:`qlim` has ``inf`` for no position limit; per joint, so one unlimited joint leaves
        the others' limits). A read-only copy: the limits are set in the DH links or the URDF.

        >>> import numpy as np, robodyn as rd
        >>> rd.models.panda().vmax.round(3)      # Franka's data sheet, rad/s
        array([2.175, 2.175, 2.175, 2.175, 2.61 , 2.61 , 2.61 ])
        >>> rd.models.puma560().vmax             # the Toolbox's Puma has none
        array([inf, inf, inf, inf, inf, inf])
        """
        return np.array(self._desc["vmax"], dtype=float)

    @property
    def taumax(self) -> np.ndarray:
        """Joint torque limits, shape (n,) [N m, or N for a prismatic joint]: a URDF's ``<limit
        effort>``, a DH link's ``taumax``; ``inf`` for a joint the model gives none. A read-only
        copy, as :attr:`vmax`.

        >>> import numpy as np, robodyn as rd
        >>> rd.models.panda().taumax             # N m
        array([87., 87., 87., 87., 12., 12., 12.])
        >>> bool(np.isinf(rd.models.puma560().taumax).all())
        True
        """
        return np.array(self._desc["taumax"], dtype=float)

    @property
    def masses(self) -> np.ndarray:
        """The moving bodies' masses, shape (n,) [kg]: body i is what joint q(i+1) moves before
        the next joint (a URDF's links welded together); zero for a DH link given no mass. The
        root link is apart (:attr:`root_inertial`). A read-only copy, as :attr:`vmax`.

        >>> import robodyn as rd
        >>> rd.models.puma560().masses             # the Toolbox's Puma 560, kg
        array([ 0.  , 17.4 ,  4.8 ,  0.82,  0.34,  0.09])
        """
        return np.array(self._desc["mass"], dtype=float)

    @property
    def root_inertial(self) -> tuple:
        """The root link, fixed to the base: (mass [kg], COM (3,) [m], inertia about the COM
        (3, 3) [kg m^2]) in the base frame. A URDF's root link (with the links welded to it); zero
        for a DH table. It never moves on this robot, so the dynamics do not use it; it moves with
        a body that carries this robot (:meth:`attach`, a mobile base). See
        :meth:`with_root_inertial`.

        >>> import robodyn as rd
        >>> urdf = ('<robot name="r"><link name="foot"><inertial><mass value="4"/>'
        ...         '<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>'
        ...         '<link name="arm"/><joint name="j" type="continuous"><parent link="foot"/>'
        ...         '<child link="arm"/></joint></robot>')
        >>> m, com, inertia = rd.Robot.from_urdf(urdf).root_inertial
        >>> m, com.tolist(), float(inertia[0, 0])     # kg, m, kg m^2
        (4.0, [0.0, 0.0, 0.0], 0.1)
        """
        m, c, I = _root_of(self._desc)
        return m, c.copy(), I.copy()

    @property
    def base(self) -> np.ndarray:
        """The base transform world -> base frame 0, (4, 4) [m] (a copy; see :meth:`with_base`).

        >>> import robodyn as rd
        >>> rd.models.planar2r().base.round(3)  # the vertical 2R: frame 0 turned so gravity is -y
        array([[ 1.,  0.,  0.,  0.],
               [ 0.,  0., -1.,  0.],
               [ 0.,  1.,  0.,  0.],
               [ 0.,  0.,  0.,  1.]])
        """
        return self._desc["base"].copy()

    @property
    def tool(self) -> np.ndarray:
        """The tool transform last link frame -> tool, (4, 4) [m] (a copy; see :meth:`with_tool`).

        >>> import robodyn as rd
        >>> r = rd.models.planar2r().with_tool(rd.trans(0.0, 0.0, 0.1))
        >>> r.tool[:3, 3]
        array([0. , 0. , 0.1])
        """
        return self._desc["tool"].copy()

    @property
    def active(self) -> list[bool]:
        """Active (actuated) or passive, per joint.

        >>> import robodyn as rd
        >>> rd.models.planar2r().active
        [True, True]
        """
        return list(self._desc["active"])

    def random_q(self, size: int | None = None, rng=None) -> np.ndarray:
        """Random configuration(s) inside the joint limits (+-pi where a revolute joint is unlimited, +-1 m prismatic):
        (n,), or (size, n); ``rng`` a seed or a numpy Generator.

        >>> import robodyn as rd
        >>> r = rd.models.puma560()
        >>> r.random_q(rng=0).shape, r.random_q(100, rng=0).shape
        ((6,), (100, 6))
        >>> bool(r.within_limits(r.random_q(100, rng=0)).all())
        True
        """
        rng = np.random.default_rng(rng)
        lo, hi = self.qlim
        default = np.where(np.array(self.joint_types) == "R", np.pi, 1.0)
        lo = np.where(np.isfinite(lo), lo, -default)
        hi = np.where(np.isfinite(hi), hi, default)
        if size is not None:
            size = check_number(size, "random_q: size", low=0, high=100_000_000, integer=True)
        shape = (self.dof,) if size is None else (size, self.dof)
        with np.errstate(over="ignore"):
            span = hi - lo
        if np.all(np.isfinite(span)):
            return rng.uniform(lo, hi, size=shape)
        u = rng.random(shape)  # limits near +-1e308: a span beyond the largest double
        return lo * (1 - u) + hi * u

    def within_limits(self, q) -> np.ndarray | bool:
        """True where every joint of q is inside qlim (q: (n,) gives a bool, (N, n) a bool array (N,)).

        >>> import numpy as np, robodyn as rd
        >>> r = rd.models.puma560()
        >>> q_far = np.radians([0, 45, 180, 0, 45, 0])  # q3 = 180 deg, past its +45 deg
        >>> r.within_limits(r.qn), r.within_limits(q_far)
        (True, False)
        >>> r.within_limits(np.stack([r.qn, q_far]))
        array([ True, False])
        """
        q = as_floats(q, "q")
        if q.ndim not in (1, 2) or q.shape[-1] != self.dof:
            raise ShapeError(f"q: expected {self.dof} values (n,) or a batch (N, {self.dof}), got shape {q.shape}")
        lo, hi = self.qlim
        ok = np.all((q >= lo - 1e-12) & (q <= hi + 1e-12), axis=-1)
        return bool(ok) if q.ndim == 1 else ok

    # --- conveniences with Robotics Toolbox names --------------------------------------
    def fkine(self, q):
        """Alias of :meth:`fk` (Robotics Toolbox name): the (4, 4) tool pose [m].

        >>> import numpy as np, robodyn as rd
        >>> r = rd.models.puma560()
        >>> r.fkine(r.qn).shape, bool(np.array_equal(r.fkine(r.qn), r.fk(r.qn)))
        ((4, 4), True)
        """
        return self.fk(q)

    def jacob0(self, q):
        """Alias of ``jacobian(q, frame="base")`` (Robotics Toolbox name): (6, n), rows v [m/s] then w [rad/s].

        >>> import numpy as np, robodyn as rd
        >>> r = rd.models.puma560()
        >>> r.jacob0(r.qn).shape, bool(np.array_equal(r.jacob0(r.qn), r.jacobian(r.qn, "base")))
        ((6, 6), True)
        """
        return self.jacobian(q, "base")

    def jacobe(self, q):
        """Alias of ``jacobian(q, frame="tool")`` (Robotics Toolbox name): (6, n) in the tool frame.

        >>> import numpy as np, robodyn as rd
        >>> r = rd.models.puma560()
        >>> r.jacobe(r.qn).shape, bool(np.array_equal(r.jacobe(r.qn), r.jacobian(r.qn, "tool")))
        ((6, 6), True)
        """
        return self.jacobian(q, "tool")

    def tool_position(self, q) -> np.ndarray:
        """Tool position [m]: (3,) for q (n,), (N, 3) for q (N, n).

        >>> import numpy as np, robodyn as rd
        >>> r = rd.models.planar2r()
        >>> r.tool_position([0.0, 0.0])  # two 1 m links stretched along x
        array([2., 0., 0.])
        >>> r.tool_position(np.zeros((5, 2))).shape
        (5, 3)
        """
        return self.fk(q)[..., :3, 3]

    def link_positions(self, q) -> np.ndarray:
        """Origins of every frame [m], base first: (n+1, 3), or (N, n+1, 3) for a batch.

        >>> import numpy as np, robodyn as rd
        >>> r = rd.models.planar2r()
        >>> r.link_positions([0.0, np.pi / 2]).round(12)  # elbow at 1 m, tip 1 m up
        array([[0., 0., 0.],
               [1., 0., 0.],
               [1., 0., 1.]])
        """
        return self.fk_all(q)[..., :3, 3]

    # --- structure -----------------------------------------------------------------------
    def classify(self, task_dim: int | None = None):
        """Arm class (cartesian, cylindrical, polar, articulated, scara, other), spherical wrist, redundancy
        (relative to the arm's task space unless ``task_dim`` is given; see :func:`robodyn.mechanism.classify`).

        >>> import robodyn as rd
        >>> c = rd.models.puma560().classify()
        >>> c.arm, c.spherical_wrist, c.redundancy
        ('articulated', True, 0)
        >>> rd.models.planar3r().classify().redundancy  # 3 joints for a planar (x, y, angle) task
        0
        """
        from ..mechanism import classify  # deferred: SciPy loads on first use (no cycle: mechanism needs no Robot)

        return classify(self, task_dim=task_dim)

    # --- printing ------------------------------------------------------------------------
    def table(self) -> str:
        """The DH table (DH robots) or joint table (others) as text, joints numbered 1..n.

        >>> import robodyn as rd
        >>> print(rd.models.planar2r().table().splitlines()[0])
        planar 2R: 2 DOF, joints RR, standard DH
        """
        lines = [f"{self.name}: {self.dof} DOF, joints {self.structure}" + (f", {self.convention} DH" if self.convention else "")]
        lo, hi = self.qlim

        def lim(i):
            if not np.isfinite(lo[i]) and not np.isfinite(hi[i]):
                return "-"
            if self.joint_types[i] == "R":
                return f"[{np.degrees(lo[i]):.0f}, {np.degrees(hi[i]):.0f}] deg"
            return f"[{lo[i]:.3f}, {hi[i]:.3f}] m"

        if self.links is not None:
            hdr = (f"{'j':>3} {'type':>4} {'a [m]':>9} {'alpha':>9} {'d [m]':>9} {'theta':>9} {'offset':>9} "
                   f"{'mass [kg]':>9}  limits")
            lines += [hdr, "-" * len(hdr)]
            z = lambda v: 0.0 if abs(v) < 5e-5 else v  # noqa: E731 - no '-0.0000'
            for i, l in enumerate(self.links):
                var = "-q" if l.flip else "q"   # a flipped joint turns the other way (the Toolbox's flip)
                d = var if l.joint == "P" else f"{z(l.d):9.4f}"
                th = var if l.joint == "R" else f"{z(l.theta):9.4f}"
                lines.append(f"{i + 1:>3} {l.joint:>4} {z(l.a):9.4f} {z(l.alpha):9.4f} {d:>9} {th:>9} {z(l.offset):9.4f} "
                             f"{l.mass:9.3f}  {lim(i)}")
            lines.append("alpha, theta in rad (offset: rad, or m for a prismatic joint); limits in deg (m for "
                         "prismatic joints); "
                         + ("T_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)" if self.convention == "standard" else "T_i = Tx(a) Rx(alpha) Tz(d) Rz(theta)"))
        else:
            names = self.joint_names
            w = max([4] + [len(x) for x in names])
            wp = max(w, 6)
            hdr = f"{'j':>3}  {'name':<{w}}  {'type':<4}  {'parent':<{wp}}  {'axis':<22}  {'mass [kg]':>9}  limits"
            lines += [hdr, "-" * len(hdr)]
            for i in range(self.dof):
                ax = np.array2string(self._desc["axes"][i] + 0.0, precision=3, suppress_small=True, separator=" ")
                par = "base" if self.parents[i] < 0 else names[self.parents[i]]
                lines.append(f"{i + 1:>3}  {names[i]:<{w}}  {self.joint_types[i]:<4}  {par:<{wp}}  {ax:<22}  "
                             f"{self._desc['mass'][i]:9.3f}  {lim(i)}")
            lines.append("parent: the joint whose body carries this joint (base: the robot's base); "
                         "limits in deg (m for prismatic joints)")
        root_mass = self.root_inertial[0]
        if root_mass:
            lines.append(f"root link: {root_mass:.3f} kg, fixed to the base (moves only when the robot is mounted on another)")
        if not np.allclose(self.tool, np.eye(4)):
            lines.append(f"tool: p = {np.round(self.tool[:3, 3], 4)}")
        if self.source:
            lines.append(f"source: {self.source}")
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.table()

    def __repr__(self) -> str:
        return f"Robot({self.name!r}, dof={self.dof}, structure={self.structure!r})"

    def reach(self) -> float:
        """An upper bound of the distance from the base origin to the tool [m] (sum of the link offsets,
        plus the prismatic strokes).

        >>> import robodyn as rd
        >>> rd.models.planar2r().reach()  # two 1 m links
        2.0
        >>> round(rd.models.puma560().reach(), 3)
        1.687
        """
        d = self._desc
        # body-to-body offsets, then the tool seen from its body
        r = sum(np.linalg.norm(X[:3, 3]) for X in d["placements"])
        b = int(d["tool_body"])
        r += np.linalg.norm((d["frame_post"][b] @ d["tool"])[:3, 3])
        for i, t in enumerate(d["joint_types"]):
            if t == "P":
                hi = np.nanmax(np.abs(np.where(np.isfinite(d["qlim"][:, i]), d["qlim"][:, i], 1.0)))
                r += hi
        return float(max(r, 0.1))

    # --- drawing -------------------------------------------------------------------------
    def plot(self, q=None, ax=None, color="C0", label=None, frames=False, **kwargs):
        """Draw the arm at q (default qz) in 3D with matplotlib; see :func:`robodyn.plotting.plot`.
        Returns the 3D axes (on a new pyplot figure unless ``ax`` is given).

        >>> import matplotlib.pyplot as plt, robodyn as rd
        >>> ax = rd.models.puma560().plot(rd.models.puma560().qr)
        >>> type(ax).__name__, ax.get_xlabel()
        ('Axes3D', 'x [m]')
        >>> plt.close(ax.figure)
        """
        from ..plotting import plot

        return plot(self, q, ax=ax, color=color, label=label, frames=frames, **kwargs)

    def show(self, q=None, **kwargs):
        """Open the interactive 3D viewer in the browser; see :class:`robodyn.viewer.Viewer`
        (keyword arguments: ``port``, ``frames``, ``open_browser``...). Returns the viewer.

        >>> import robodyn as rd
        >>> r = rd.models.planar2r()
        >>> q = [0.3, 0.5]  # rad, one value per joint: the viewer's start pose
        >>> r.fk(q).shape
        (4, 4)
        >>> v = r.show(q, port=8792)  # doctest: +SKIP
        >>> v.url  # doctest: +SKIP
        'http://127.0.0.1:8792'
        >>> v.close()  # doctest: +SKIP
        """
        from ..viewer import show

        return show(self, q, **kwargs)


def _robot_of_links(links):
    return Robot.from_dh(links)


_links_module._robot_from_links = _robot_of_links
