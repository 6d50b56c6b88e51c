"""Model editing, as methods of :class:`robodyn.Robot`: the tool and the base (``with_tool``,
``with_base``), a payload (``with_payload``, the Toolbox's in-place ``payload``), random
perturbations of the inertial parameters (``perturbed``, the Toolbox's ``perturb``) and composition
(``attach``, ``robot + tool``). Every edit builds a new model through ``Robot._rebuild`` /
``Robot._with_link_inertials``, so a DH robot's table (``links``), its files and its dynamics agree.
"""
from __future__ import annotations

import numpy as np

from ..errors import ModelError, RangeError, ShapeError, check_number, as_floats
from ..spatial import check_transform
from .joints import _has_root_link, _merge_inertia
from .links import _coulomb_of_desc

#: a payload's mass [kg]: 0, or between these (a lighter one makes the inertia denormal)
MIN_MASS, MAX_MASS = 1e-9, 1e9
#: a payload's COM offset from the link frame [m]
MAX_LENGTH = 1e3


def _root_of(d):
    """The root link of a description: (mass [kg], COM (3,) [m], inertia about the COM (3, 3)
    [kg m^2]) in the base frame; massless for a description pickled before robodyn kept it."""
    return (float(d.get("root_mass", 0.0)), np.asarray(d.get("root_com", np.zeros(3)), float),
            np.asarray(d.get("root_inertia", np.zeros((3, 3))), float))


def _install_root(core, d) -> None:
    """Give ``core`` (a new core model) the root link of the description ``d``."""
    root = _root_of(d)
    if _has_root_link(*root):
        core._set_root_inertia(*root)


def _core_from_desc(d):
    """A core model from a description dict (the keys of ``Robot._describe``)."""
    from .. import _core

    core = _core.model_from_joints(
        d["name"], list(d["parents"]), d["joint_types"], d["axes"], d["placements"], frame_post=d["frame_post"],
        mass=d["mass"], com=d["com"], inertia=d["inertia"], qlim=d["qlim"], viscous=d["viscous"],
        coulomb=_coulomb_of_desc(d), motor_inertia=d["motor_inertia"], gear_ratio=d["gear_ratio"],
        friction_offset=d["friction_offset"], vmax=d["vmax"], taumax=d["taumax"], active=list(d["active"]),
        names=list(d["names"]), base=d["base"], tool=d["tool"], tool_body=int(d["tool_body"]),
    )
    core.gravity = d["gravity"]
    _install_root(core, d)
    return core


def _inertial_args(mass, com, inertia, what):
    """``mass`` [kg], ``com`` (3,) [m] and ``inertia`` (3x3 about the COM, default a point mass)
    checked at the API boundary (``what`` names the body in the messages)."""
    m = check_number(mass, "mass", low=0.0, high=MAX_MASS, unit="kg")
    if 0 < m < MIN_MASS:
        raise RangeError(f"mass: expected {what} of 0 or {MIN_MASS:g} to {MAX_MASS:g} kg, got {mass!r}")
    c = as_floats(com, "com")
    if c.shape != (3,):
        raise ShapeError(f"com: expected 3 values ({what}'s COM, m), got shape {c.shape}")
    if not (np.all(np.isfinite(c)) and np.abs(c).max() <= MAX_LENGTH):
        raise RangeError(f"com: expected finite values within +-{MAX_LENGTH:g} m, got {c.tolist()}")
    Ip = np.zeros((3, 3)) if inertia is None else as_floats(inertia, "inertia")
    if Ip.shape != (3, 3):
        raise ShapeError(f"inertia: expected a 3x3 matrix (about {what}'s COM), got shape {Ip.shape}")
    if not np.all(np.isfinite(Ip)) or not np.allclose(Ip, Ip.T):
        raise RangeError(f"inertia: expected a finite symmetric 3x3 matrix (about {what}'s COM)")
    return m, c, Ip


class RobotEditingMixin:
    """Mixed into `robodyn.Robot`."""

    def with_tool(self, tool) -> "Robot":
        """A copy of the robot with another tool transform (link frame n -> tool, a (4, 4) in m).

        >>> import robodyn as rd
        >>> r = rd.models.planar2r()
        >>> r.with_tool(rd.trans(0.1, 0.0, 0.0)).fk(r.qz)[:3, 3]  # a 0.1 m tool on the 2 m arm
        array([2.1, 0. , 0. ])
        """
        return self._rebuild(tool=check_transform(tool, "tool"))

    def with_base(self, base) -> "Robot":
        """A copy of the robot with another base transform (world -> base, a (4, 4) in m).

        >>> import robodyn as rd
        >>> r = rd.models.planar2r()
        >>> r.with_base(rd.trans(0.0, 0.0, 0.5)).fk(r.qz)[:3, 3]  # the base raised by 0.5 m
        array([2. , 0. , 0.5])
        """
        return self._rebuild(base=check_transform(base, "base"))

    def with_payload(self, mass: float, com=(0.0, 0.0, 0.0), inertia=None) -> "Robot":
        """A copy of the robot carrying a payload rigidly fixed to the last link: ``mass`` [kg] at
        ``com`` (3,) in the last link frame (the Toolbox's end-effector link frame), with
        ``inertia`` (3x3 about its own COM, link-frame axes; default a point mass). The payload is
        added to the link's own inertial parameters by the parallel-axis theorem.

        >>> import numpy as np, robodyn as rd
        >>> r = rd.models.puma560()
        >>> r2 = r.with_payload(2.0, [0, 0, 0.1])
        >>> float(np.round(r2.gravity_torques(r.qn)[1] - r.gravity_torques(r.qn)[1], 6)) != 0.0
        True
        """
        m, c, Ip = _inertial_args(mass, com, inertia, "a payload")
        b = int(self._desc["tool_body"])
        m0, c0, I0 = self._link_inertial(b)  # link frame b: the frame com and inertia are given in
        if m0 + m <= 0:
            return self._rebuild()
        return self._with_link_inertials({b: _merge_inertia(m0, c0, I0, m, c, Ip)})

    def with_root_inertial(self, mass: float, com=(0.0, 0.0, 0.0), inertia=None) -> "Robot":
        """A copy of the robot whose root link (fixed to the base, see :attr:`root_inertial`) has
        ``mass`` [kg] at ``com`` (3,) [m, base frame] with ``inertia`` (3x3 about its COM, base-frame
        axes; default a point mass). Its own dynamics do not change (the root link does not move);
        a robot carrying it (:meth:`attach`) feels it: a mobile base's mass and momentum.

        >>> import numpy as np, robodyn as rd
        >>> arm = rd.models.planar2r().with_root_inertial(4.0, [0, 0, 0.05])
        >>> cart = rd.Robot.from_joints([rd.JointSpec("x", "P", axis=(1, 0, 0), mass=10.0)])
        >>> float(cart.attach(arm).inertia([0.0, 0.3, 0.4])[0, 0])   # kg: cart, links and root link
        16.0
        """
        m, c, I = _inertial_args(mass, com, inertia, "the root link")
        return self._rebuild_desc(root_mass=m, root_com=c, root_inertia=I)

    def payload(self, m: float, p=None) -> None:
        """The Toolbox's ``payload(m, p)``: IN PLACE, a point mass ``m`` at ``p`` in the last link
        frame; a later call replaces the previous payload and ``payload(0)`` removes it.

        >>> import numpy as np, robodyn as rd
        >>> r = rd.models.puma560(); g0 = r.gravity_torques(r.qn)
        >>> r.payload(1.5, [0, 0, 0.05]); r.payload(0)
        >>> bool(np.allclose(r.gravity_torques(r.qn), g0))
        True
        """
        own = getattr(self, "_payload_own", None)
        if own is None:
            own = self._rebuild()
            self._payload_own = own
        new = own if m == 0 else own.with_payload(m, np.zeros(3) if p is None else p)
        self._set_core(new)
        self._desc = self._describe()
        self.links = new.links  # the DH table says what the dynamics now use

    def perturbed(self, scale: float = 0.1, seed=None) -> "Robot":
        """A copy whose link masses and inertias are each multiplied by an independent random
        factor in [1 - scale, 1 + scale] (centres of mass kept), named 'P/<name>': the Toolbox's
        ``perturb``, reproducible with ``seed``. For model-mismatch studies of controllers.

        >>> import numpy as np, robodyn as rd
        >>> r = rd.models.puma560()
        >>> p = r.perturbed(0.2, seed=1)
        >>> m0, m1 = r._desc["mass"], p._desc["mass"]; k = m0 > 0
        >>> bool(np.all(np.abs(m1[k] / m0[k] - 1) <= 0.2)), p.name
        (True, 'P/Puma 560')
        """
        s = check_number(scale, "scale", low=0.0, high=1.0, high_open=True)
        rng = np.random.default_rng(seed)
        n = self.dof
        fm = 1 + s * (2 * rng.random(n) - 1)
        fi = 1 + s * (2 * rng.random(n) - 1)
        values = {}
        for i in range(n):
            m, c, I = self._link_inertial(i)
            values[i] = (m * fm[i], c, I * fi[i])
        new = self._with_link_inertials(values)
        new.name = "P/" + self.name
        return new

    def perturb(self, p: float = 0.1):
        """The Toolbox's name for :meth:`perturbed` (a fresh random draw each call): masses and
        inertias scaled by random factors in [1 - p, 1 + p].

        >>> import numpy as np, robodyn as rd
        >>> r = rd.models.puma560()
        >>> rp = r.perturb(0.1)
        >>> rp.name, rp.dof
        ('P/Puma 560', 6)
        >>> mass = lambda x: x.dynamic_parameters(friction=False, armature=False).reshape(6, 10)[:, 9]  # kg
        >>> bool(np.all(np.abs(mass(rp) - mass(r)) <= 0.1 * mass(r) + 1e-12))
        True
        """
        return self.perturbed(p)

    def attach(self, other, at=None) -> "Robot":
        """A new robot: ``other`` (a Robot) mounted on this robot's tool flange, its base placed at
        ``tool @ at @ other.base`` (``at`` 4x4, default identity); joints q = [q_self, q_other],
        tool = other's tool. ``other`` may also be a 4x4 transform: it is appended to the tool.
        As the Toolbox's ``robot1 + robot2``. The root link of ``other`` (fixed to its base: a
        URDF's root link, the UR5's 4 kg ``base_link``; see :attr:`root_inertial`) is welded to
        the body carrying the flange, so it moves with this robot (a mobile base carries it); the
        new robot's root link is this robot's.

        >>> import numpy as np, robodyn as rd
        >>> a = rd.models.planar2r(); b = rd.models.planar2r()
        >>> ab = a + b
        >>> ab.dof, bool(np.allclose(ab.fk([0.1, 0.2, 0.3, 0.4])[:3, 3], (a.fk([0.1, 0.2]) @ b.fk([0.3, 0.4]))[:3, 3]))
        (4, True)
        """
        from ..spatial import check_transform

        if isinstance(other, np.ndarray) or isinstance(other, (list, tuple)):
            T = check_transform(as_floats(other, "other"), "tool")
            return self.with_tool(np.asarray(self._desc["tool"]) @ T)
        if not hasattr(other, "_desc"):
            raise ModelError(f"attach: expected a Robot or a 4x4 transform, got {type(other).__name__}")
        A = np.eye(4) if at is None else check_transform(as_floats(at, "at"), "at")
        d1, d2 = self._desc, other._desc
        n1 = self.dof
        b1 = int(d1["tool_body"])
        # the tool of the first robot in its tool body's frame
        flange = np.asarray(d1["frame_post"][b1]) @ np.asarray(d1["tool"]) @ A @ np.asarray(d2["base"])
        parents = list(d1["parents"]) + [b1 if p < 0 else p + n1 for p in d2["parents"]]
        placements = np.concatenate([d1["placements"], d2["placements"]])
        for i, p in enumerate(d2["parents"]):
            if p < 0:
                placements[n1 + i] = flange @ placements[n1 + i]
        names = list(d1["names"]) + list(d2["names"])
        if len(set(names)) < len(names):
            names = [f"q{i + 1}" for i in range(len(names))]
        cat = {k: np.concatenate([np.asarray(d1[k]), np.asarray(d2[k])]) for k in
               ("axes", "frame_post", "mass", "com", "inertia", "viscous", "coulomb", "coulomb_asym", "motor_inertia",
                "gear_ratio", "friction_offset", "vmax", "taumax")}
        # other's root link (fixed to its base, base frame) now rides on body b1 (its body frame);
        # only its mass and inertia weigh (a massless COM would just round b1's COM)
        m2, c2, I2 = _root_of(d2)
        if m2 or np.any(I2):
            R, p = flange[:3, :3], flange[:3, 3]
            cat["mass"][b1], cat["com"][b1], cat["inertia"][b1] = _merge_inertia(
                float(cat["mass"][b1]), cat["com"][b1], cat["inertia"][b1], m2, R @ c2 + p, R @ I2 @ R.T)
        qlim = np.concatenate([d1["qlim"], d2["qlim"]], axis=1)
        d = dict(d1)
        d.update(name=f"{self.name}+{other.name}", parents=parents, joint_types=d1["joint_types"] + d2["joint_types"],
                 placements=placements, names=names, qlim=qlim, active=list(d1["active"]) + list(d2["active"]),
                 tool=d2["tool"], tool_body=int(d2["tool_body"]) + n1, **cat)
        return type(self)(_core_from_desc(d), name=d["name"], description=f"{other.name} attached to {self.name}")

    def __add__(self, other):
        """``robot + robot`` mounts the second on the first's flange (:meth:`attach`), ``robot +
        T`` appends a tool, ``robot + DHLink`` appends a link to the DH table (the Toolbox's
        ``DHRobot + Link``), with its inertials, limits and name.

        >>> import robodyn as rd
        >>> arm = rd.models.planar2r() + rd.DHLink(a=0.5, name="wrist")
        >>> arm.dof, arm.joint_names, arm.fk([0, 0, 0])[:3, 3].round(12).tolist()
        (3, ['q1', 'q2', 'wrist'], [2.5, 0.0, 0.0])
        """
        from .links import DHLink

        if isinstance(other, DHLink):
            return self._with_links(other, at_end=True)
        if hasattr(other, "_desc") or isinstance(other, (np.ndarray, list, tuple)):
            return self.attach(other)
        return NotImplemented   # robot + 3: Python's TypeError, as for any operand that does not add

    def __radd__(self, other):
        """``DHLink + robot``: the link put in front of the DH table.

        >>> import robodyn as rd
        >>> two = rd.DHLink(a=1.0) + rd.DHLink(a=1.0)               # a planar 2R
        >>> arm = rd.DHLink(a=0.5, name="hip") + two
        >>> arm.joint_names, arm.fk([0, 0, 0])[:3, 3].round(12).tolist()
        (['hip', 'q2', 'q3'], [2.5, 0.0, 0.0])
        """
        from .links import DHLink

        if isinstance(other, DHLink):
            return self._with_links(other, at_end=False)
        return NotImplemented

    def _with_links(self, link, at_end):
        if self.links is None:
            raise ModelError(f"{self.name} has no DH table: a DHLink can only join a DH robot "
                             "(mount robots with robot.attach(other))")
        if at_end and not np.array_equal(self.tool, np.eye(4)):
            raise ModelError(f"{self.name} + DHLink: the robot has a tool transform, which would sit between links; "
                             "remove it first (robot.with_tool(np.eye(4)))")
        if not at_end and not np.array_equal(self.base, np.eye(4)):
            raise ModelError(f"DHLink + {self.name}: the robot has a base transform, which would sit between links; "
                             "remove it first (robot.with_base(np.eye(4)))")
        items = [self, link] if at_end else [link, self]
        new = type(self).from_dh(items, convention=self.convention, name=self.name)
        new.gravity = self.gravity
        return new
