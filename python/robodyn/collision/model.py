"""The collision model of a robot: its objects (a shape on a link), the pairs checked and why the
others were dropped, and the queries with an optional :class:`Scene` of world obstacles.

A robot keeps one (``robot.collision``); :class:`RobotCollisionMixin` gives ``Robot`` the methods
``add_collision``, ``with_capsules``, ``collision_pairs``, ``distances``, ``min_distance``,
``in_collision`` and ``distance_jacobian``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core
from ..errors import RangeError, UnknownNameError
from .scene import Scene, _pose
from .shapes import HalfSpace, Shape

__all__ = ["CollisionModel", "DistanceResult", "DroppedPair", "carry_collision"]


@dataclass(frozen=True)
class DroppedPair:
    """A pair of objects not checked, and why ("same link", "adjacent", "srdf: Never", "never in collision over 1000 samples"...)."""
    a: str
    b: str
    reason: str


class DistanceResult:
    """Per pair (last axis P): signed ``distance`` [m] (negative: penetration depth), witness
    points ``point_a`` / ``point_b`` (world frame, (..., P, 3)), unit ``normal`` from A to B and
    the pairs' object names ``pairs`` [(a, b)]. A batch (N, n) gives (N, P) arrays.

    ``raw`` is the one (..., P, 10) array the core fills, [d, p_a, p_b, n] per pair; the four
    fields are views of it, made when read (nothing is copied or built per call but this)."""
    __slots__ = ("raw", "pairs")

    def __init__(self, raw: np.ndarray, pairs):
        self.raw = raw
        self.pairs = pairs

    @property
    def distance(self) -> np.ndarray:
        return self.raw[..., 0]

    @property
    def point_a(self) -> np.ndarray:
        return self.raw[..., 1:4]

    @property
    def point_b(self) -> np.ndarray:
        return self.raw[..., 4:7]

    @property
    def normal(self) -> np.ndarray:
        return self.raw[..., 7:10]

    def __getitem__(self, key):
        return getattr(self, key)

    def closest(self, row: int | None = None):
        """(distance, pair names) of the closest pair (of row ``row`` of a batch)"""
        d = self.distance if row is None else self.distance[row]
        if d.ndim != 1:
            raise RangeError("closest: a batch needs row=")
        k = int(np.argmin(d))
        return float(d[k]), self.pairs[k]

    def __repr__(self):
        if self.distance.ndim == 1 and len(self.pairs):
            d, p = self.closest()
            return f"DistanceResult({len(self.pairs)} pairs, closest {p[0]}-{p[1]} at {d:.4g} m)"
        return f"DistanceResult(shape {self.distance.shape}, {len(self.pairs)} pairs)"


class CollisionModel:
    """The collision objects of one robot and the pairs checked (a core ``_core.CollisionModel``)."""

    def __init__(self, robot):
        self._robot = robot
        self._core_obj = _core.CollisionModel()
        self._replay = None
        self.dropped: list[DroppedPair] = []
        self._disabled: list[tuple[str, str, str]] = []
        self._cache: tuple | None = None

    @property
    def _core(self):
        """the core model (rebuilt from its objects after unpickling)"""
        if self._replay is not None:
            objects, pairs = self._replay
            self._replay = None
            core = _core.CollisionModel()
            for name, link, body, placement, kind, params, points in objects:
                core.add(self._robot, name, link, body, placement, kind, params, points)
            core.set_pairs(pairs)
            self._core_obj = core
        return self._core_obj

    def __getstate__(self):
        c = self._core
        objects = [(n, l, b, np.array(P).reshape(4, 4), k, list(sz), np.array(v) if k == "convex" else None)
                   for n, l, b, P, (k, sz, v) in zip(c.names, c.links, c.bodies, c.placements, c.shapes)]
        # the robot is not kept (it holds this model): `robot.collision` links it back
        state = {k: v for k, v in self.__dict__.items() if k not in ("_core_obj", "_cache", "_robot")}
        state["_replay"] = (objects, list(c.pairs))
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._robot = None
        self._core_obj = None
        self._cache = None

    # ------------------------------------------------------------------ building
    def _body(self, link) -> int | None:
        """the body index of link ``link`` (a name, a 1-based joint number, or 0 / "base")"""
        r = self._robot
        if isinstance(link, (int, np.integer)):
            if not 0 <= int(link) <= r.dof:
                raise RangeError(f"add_collision: link {link} out of range (0 = base .. {r.dof})")
            return None if int(link) == 0 else int(link) - 1
        names = self.link_names()
        if link in ("base", "world", names[0]):
            return None
        if link not in names:
            raise UnknownNameError(f"unknown link {link!r}; the robot's links: {', '.join(names)}")
        return names.index(link) - 1

    def link_names(self) -> list[str]:
        """the base's name, then one link name per body"""
        r = self._robot
        names = getattr(self, "_link_names", None)
        return names if names is not None else ["base", *[f"link{i + 1}" for i in range(r.dof)]]

    def add(self, link, shape: Shape, pose=None, name: str | None = None, link_name: str | None = None, body="auto") -> str:
        """add ``shape`` at ``pose`` (4, 4) in the frame of ``link``; its name"""
        if not isinstance(shape, Shape):
            raise RangeError(f"add_collision: needs a robodyn.collision shape, got {type(shape).__name__}")
        if isinstance(shape, HalfSpace):
            raise RangeError("add_collision: a HalfSpace is a world obstacle (put it in a Scene)")
        b = self._body(link) if body == "auto" else body
        lname = link_name or (self.link_names()[0 if b is None else b + 1])
        if name is None:
            k = sum(1 for x in self._core.links if x == lname)
            name = f"{lname}_{k}"
        kind, params, points = shape._spec()
        self._core.add(self._robot, name, lname, b, _pose(pose, f"pose of {name!r}"), kind, params, points)
        self._cache = None
        return name

    def reset_pairs(self):
        """all pairs of different, non-adjacent links, less the SRDF's disabled pairs"""
        keep, drop = self._core.candidate_pairs(self._robot)
        names, links = self._core.names, self._core.links
        self.dropped = [DroppedPair(names[a], names[b], why) for a, b, why in drop]
        off = {frozenset((a, b)): why for a, b, why in self._disabled}
        kept = []
        for a, b in keep:
            why = off.get(frozenset((links[a], links[b])))
            if why is not None:
                self.dropped.append(DroppedPair(names[a], names[b], f"srdf: {why or 'disabled'}"))
            else:
                kept.append((a, b))
        self._core.set_pairs(kept)
        self._cache = None

    def disable(self, pairs) -> None:
        """drop the link pairs [(link1, link2, reason)] (an SRDF's ``<disable_collisions>``)"""
        self._disabled += [(a, b, why) for a, b, *rest in pairs for why in [rest[0] if rest else ""]]
        self.reset_pairs()

    def prune_sampled(self, samples: int = 2000, seed: int = 0, always: float = 1.0) -> list[DroppedPair]:
        """drop the pairs never in collision over ``samples`` random configurations inside the
        joint limits, and those in collision in at least ``always`` of them (the MoveIt setup
        assistant's method); the pairs dropped"""
        r = self._robot
        lo, hi = r.qlim if hasattr(r, "qlim") else (-np.pi * np.ones(r.dof), np.pi * np.ones(r.dof))
        lo = np.where(np.isfinite(lo), lo, -np.pi)
        hi = np.where(np.isfinite(hi), hi, np.pi)
        q = np.random.default_rng(seed).uniform(lo, hi, size=(samples, r.dof))
        d = self._core.distances(r, q)[..., 0]
        hit = (d < 0).mean(axis=0)
        names = self._core.names
        new, kept = [], []
        for k, (a, b) in enumerate(self._core.pairs):
            if hit[k] == 0:
                new.append(DroppedPair(names[a], names[b], f"never in collision over {samples} samples"))
            elif hit[k] >= always:
                new.append(DroppedPair(names[a], names[b], f"always in collision over {samples} samples"))
            else:
                kept.append((a, b))
        self._core.set_pairs(kept)
        self.dropped += new
        self._cache = None
        return new

    # ------------------------------------------------------------------ queries
    def _with(self, scene: Scene | None):
        """the core model with the scene's obstacles (cached per scene version) and the pair names"""
        if scene is None or len(scene) == 0:
            if self._cache is None or self._cache[0] is not None:
                names = self._core.names
                self._cache = (None, self._core, [(names[a], names[b]) for a, b in self._core.pairs])
            return self._cache[1], self._cache[2]
        if not isinstance(scene, Scene):
            raise RangeError(f"scene: expected a robodyn.collision.Scene, got {type(scene).__name__}")
        key = (id(scene), scene.version, id(self._core), len(self._core.names), tuple(self._core.pairs))
        if self._cache is not None and self._cache[0] == key:
            return self._cache[1], self._cache[2]
        world = _core.CollisionModel()
        for name, shape, T in scene.items():
            kind, params, points = shape._spec()
            world.add(self._robot, name, "world", None, T, kind, params, points)
        core = self._core.with_obstacles(self._robot, world)
        names = core.names
        pairs = [(names[a], names[b]) for a, b in core.pairs]
        self._cache = (key, core, pairs)
        return core, pairs

    @property
    def pairs(self) -> list[tuple[str, str]]:
        names = self._core.names
        return [(names[a], names[b]) for a, b in self._core.pairs]

    @property
    def names(self) -> list[str]:
        return list(self._core.names)

    def __len__(self):
        return len(self._core.names)

    def __repr__(self):
        return f"CollisionModel({len(self)} objects, {len(self._core.pairs)} pairs, {len(self.dropped)} dropped)"


def carry_collision(src, dst) -> None:
    """give ``dst`` (a robot rebuilt from ``src``: payload, tool, base, perturbed parameters...)
    the collision geometry of ``src``: its objects, pairs, dropped pairs and SRDF pairs, placed on
    the same links (an unread URDF's geometry stays unread); nothing when ``dst`` has fewer joints"""
    if dst.dof < src.dof:
        return
    pending = src.__dict__.get("_collision_pending")
    if pending is not None:
        dst.__dict__["_collision_pending"] = pending
        return
    c = src.__dict__.get("_collision_model")
    if c is None:
        return
    new = CollisionModel.__new__(CollisionModel)
    new.__setstate__(c.__getstate__())
    new._robot = dst
    dst.__dict__["_collision_model"] = new


class RobotCollisionMixin:
    """The collision methods of :class:`robodyn.Robot`."""

    @property
    def collision(self) -> CollisionModel:
        """this robot's collision model (empty until geometry is added)

        >>> import robodyn as rd
        >>> r = rd.models.planar2r(); _ = r.add_collision(2, rd.collision.Sphere(0.1))
        >>> scene = rd.collision.Scene(); scene.add("post", rd.collision.Sphere(0.1), [2.5, 0, 0])
        >>> r.collision
        CollisionModel(1 objects, 0 pairs, 0 dropped)
        """
        c = self.__dict__.get("_collision_model")
        if c is None:
            c = CollisionModel(self)
            self.__dict__["_collision_model"] = c
            # a URDF's <collision> elements are read on first use (Robot.from_urdf)
            pending = self.__dict__.pop("_collision_pending", None)
            if pending is not None:
                from .loading import build_pending
                try:
                    build_pending(self, *pending)
                except BaseException:
                    self.__dict__.pop("_collision_model", None)
                    self.__dict__["_collision_pending"] = pending
                    raise
        c._robot = self
        return c

    def add_collision(self, link, shape: Shape, pose=None, name: str | None = None) -> str:
        """Attach ``shape`` at ``pose`` (4, 4, in the link frame) to ``link`` (a name, or a joint
        number 1..n, 0 for the base); the pairs are rebuilt. Returns the object's name.

        >>> import robodyn as rd
        >>> r = rd.models.planar2r()
        >>> r.add_collision(2, rd.collision.Sphere(0.05))
        'link2_0'
        """
        c = self.collision
        n = c.add(link, shape, pose, name)
        c.reset_pairs()
        return n

    def with_capsules(self, radius=0.05) -> "RobotCollisionMixin":
        """This robot with a capsule along each link's ``a`` and ``d`` offsets (the segment from the
        link's joint frame origin to the next one), radius ``radius`` [m] (one value or one per
        link); adjacent links are not paired. Returns ``self``.

        >>> import robodyn as rd
        >>> r = rd.models.puma560().with_capsules(0.05)
        >>> len(r.collision_pairs) > 0
        True
        """
        from .capsules import add_link_capsules
        add_link_capsules(self, radius)
        self.collision.reset_pairs()
        return self

    @property
    def collision_pairs(self) -> list[tuple[str, str]]:
        """the object pairs checked, by name; ``robot.collision.dropped`` says why others are not

        >>> import robodyn as rd
        >>> r = rd.models.planar2r(); _ = r.add_collision(2, rd.collision.Sphere(0.1))
        >>> scene = rd.collision.Scene(); scene.add("post", rd.collision.Sphere(0.1), [2.5, 0, 0])
        >>> _ = r.add_collision(1, rd.collision.Capsule(0.05, 0.8), rd.trans(-0.5, 0, 0) @ rd.transform(rd.roty(1.5707963267948966)))
        >>> r.collision_pairs, r.collision.dropped[0].reason
        ([], 'adjacent')
        """
        return self.collision.pairs

    def distances(self, q, scene: Scene | None = None) -> DistanceResult:
        """Signed distance of every pair (robot pairs, then robot x obstacles of ``scene``) with
        witness points and normals; q (n,) -> (P,) arrays, a batch (N, n) -> (N, P) (in parallel).

        >>> import robodyn as rd
        >>> r = rd.models.planar2r(); _ = r.add_collision(2, rd.collision.Sphere(0.1))
        >>> scene = rd.collision.Scene(); scene.add("post", rd.collision.Sphere(0.1), [2.5, 0, 0])
        >>> d = r.distances([0.0, 0.0], scene)
        >>> d.pairs, round(float(d.distance[0]), 6), d.point_a[0].round(6).tolist(), d.normal[0].round(6).tolist()
        ([('link2_0', 'post')], 0.3, [2.1, 0.0, 0.0], [1.0, 0.0, 0.0])
        """
        core, pairs = self.collision._with(scene)
        return DistanceResult(core.distances(self, q), pairs)

    def min_distance(self, q, scene: Scene | None = None):
        """the smallest signed distance over all pairs [m] (a float; (N,) for a batch); inf without pairs

        >>> import robodyn as rd
        >>> r = rd.models.planar2r(); _ = r.add_collision(2, rd.collision.Sphere(0.1))
        >>> scene = rd.collision.Scene(); scene.add("post", rd.collision.Sphere(0.1), [2.5, 0, 0])
        >>> round(r.min_distance([0.0, 0.0], scene), 6), r.min_distance([[0.0, 0.0], [0.0, 0.1]], scene).shape
        (0.3, (2,))
        """
        core, _ = self.collision._with(scene)
        d = core.distances(self, q)[..., 0]
        return d.min(axis=-1, initial=np.inf) if d.ndim > 1 else float(d.min(initial=np.inf))

    def in_collision(self, q, scene: Scene | None = None, margin: float = 0.0):
        """True when some pair is closer than ``margin`` [m] (early exit); (N,) bools for a batch

        >>> import robodyn as rd
        >>> r = rd.models.planar2r(); _ = r.add_collision(2, rd.collision.Sphere(0.1))
        >>> scene = rd.collision.Scene(); scene.add("post", rd.collision.Sphere(0.1), [2.5, 0, 0])
        >>> r.in_collision([0.0, 0.0], scene), r.in_collision([0.0, 0.0], scene, margin=0.5)
        (False, True)
        """
        core, _ = self.collision._with(scene)
        hit = core.first_collision(self, q, float(margin))
        # one configuration answers a float (np.ndim of it costs 1.9 us, more than the check)
        return bool(hit >= 0) if isinstance(hit, float) else np.asarray(hit) >= 0

    def first_collision(self, q, scene: Scene | None = None, margin: float = 0.0):
        """the pair names (a, b) of the first pair closer than ``margin``, or None

        >>> import robodyn as rd
        >>> r = rd.models.planar2r(); _ = r.add_collision(2, rd.collision.Sphere(0.1))
        >>> scene = rd.collision.Scene(); scene.add("post", rd.collision.Sphere(0.1), [2.5, 0, 0])
        >>> r.first_collision([0.0, 0.0], scene), r.first_collision([0.0, 0.0], scene, margin=0.5)
        (None, ('link2_0', 'post'))
        """
        core, pairs = self.collision._with(scene)
        k = int(core.first_collision(self, q, float(margin)))
        return None if k < 0 else pairs[k]

    def distance_jacobian(self, q, scene: Scene | None = None) -> np.ndarray:
        """d(d_k)/dq = n_k^T (J_B(p_B) - J_A(p_A)) of every pair: (P, n), a batch (N, P, n)

        >>> import robodyn as rd
        >>> r = rd.models.planar2r(); _ = r.add_collision(2, rd.collision.Sphere(0.1))
        >>> scene = rd.collision.Scene(); scene.add("post", rd.collision.Sphere(0.1), [2.5, 0, 0])
        >>> r.distance_jacobian([0.0, 0.0], scene).round(6) + 0.0   # the arm swings in x-z: no x rate
        array([[0., 0.]])
        """
        core, _ = self.collision._with(scene)
        return core.distance_jacobian(self, q)
