"""The viewer's collision display: each link's collision shapes (semi-transparent, moving with
the links, red while in collision), obstacles of a :class:`robodyn.collision.Scene` with a drag
gizmo each, and the closest pair as a line between its witness points labelled in mm.

The numbers come from ``robot.distances`` (the Rust core); this module only places meshes.
The pure pieces (:func:`object_poses`, :func:`shape_mesh`, :func:`collision_state`,
:func:`obstacle_shape`, :func:`distance_label`) are tested without a browser.

>>> import numpy as np, robodyn as rd
>>> from robodyn.viewer.collision_display import collision_state, object_poses
>>> r = rd.models.planar2r(); _ = r.add_collision(2, rd.collision.Sphere(0.1))
>>> scene = rd.collision.Scene(); scene.add("post", rd.collision.Sphere(0.1), [2.5, 0, 0])
>>> s = collision_state(r, [0.0, 0.0], scene)
>>> s.pair, round(s.distance, 6), s.label, s.colliding
(('link2_0', 'post'), 0.3, 'link2_0 - post: 300.0 mm', set())
>>> object_poses(r, [0.0, 0.0])[0][:3, 3].round(6).tolist()   # the sphere sits on the tool
[2.0, 0.0, 0.0]
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._geometry import quat_from_matrix
from ._scene import HIT_COLOR

#: colour of the collision shapes (red, HIT_COLOR, in collision), of obstacles and of the closest-pair line
SHAPE_COLOR = (120, 200, 140)
OBSTACLE_COLOR = (200, 160, 60)
LINE_COLOR = (20, 20, 20)
#: opacity of the collision shapes (the links stay visible through them)
SHAPE_OPACITY = 0.45
#: the obstacle kinds the panel offers
OBSTACLE_KINDS = ("sphere", "box")


def object_poses(robot, q) -> np.ndarray:
    """(K, 4, 4) world pose of each of ``robot``'s collision objects at ``q`` (the link frame from
    ``fk_all`` times the object's placement; the base's objects on ``robot.base``)."""
    core = robot.collision._core
    frames = robot.fk_all(np.asarray(q, dtype=float))
    base = robot.base
    out = np.empty((len(core.names), 4, 4))
    for k, (b, P) in enumerate(zip(core.bodies, core.placements)):
        out[k] = (base if b is None else frames[b + 1]) @ np.asarray(P, dtype=float).reshape(4, 4)
    return out


def shape_mesh(kind: str, sizes, points=None):
    """A trimesh.Trimesh of a collision shape in its own frame (``kind``, ``sizes`` as the core
    lists them: sphere (r,), capsule / cylinder (r, length) along z, centred, box (x, y, z) edge
    lengths, convex: the hull of ``points``); None for a half-space (it has no extent).

    >>> from robodyn.viewer.collision_display import shape_mesh
    >>> shape_mesh("capsule", [0.05, 0.3]).bounds.round(6).tolist()  # the hemispheres beyond the segment
    [[-0.05, -0.05, -0.2], [0.05, 0.05, 0.2]]
    """
    import trimesh

    if kind == "sphere":
        return trimesh.creation.icosphere(subdivisions=2, radius=float(sizes[0]))
    if kind == "capsule":
        return trimesh.creation.capsule(height=float(sizes[1]), radius=float(sizes[0]), count=[16, 16])
    if kind == "cylinder":
        return trimesh.creation.cylinder(radius=float(sizes[0]), height=float(sizes[1]), sections=24)
    if kind == "box":
        return trimesh.creation.box(extents=[float(x) for x in sizes])
    if kind == "convex":
        return trimesh.Trimesh(np.asarray(points, dtype=float)).convex_hull
    return None


def obstacle_shape(kind: str, size_mm: float):
    """The panel's obstacle: a sphere of diameter ``size_mm`` or a cube of edge ``size_mm`` [mm].

    >>> from robodyn.viewer.collision_display import obstacle_shape
    >>> obstacle_shape("sphere", 200), obstacle_shape("box", 100)
    (Sphere(radius=0.1), Box(size=(0.1, 0.1, 0.1)))
    """
    from .. import collision

    if kind not in OBSTACLE_KINDS:
        raise ValueError(f"obstacle: kind must be one of {OBSTACLE_KINDS}, got {kind!r}")
    size = float(size_mm) / 1000.0
    return collision.Sphere(size / 2) if kind == "sphere" else collision.Box((size, size, size))


def distance_label(pair, distance: float) -> str:
    """'a - b: 12.3 mm' (negative: penetration depth).

    >>> from robodyn.viewer.collision_display import distance_label
    >>> distance_label(("link3_0", "ball"), -0.00412)
    'link3_0 - ball: -4.1 mm'
    """
    return f"{pair[0]} - {pair[1]}: {round(distance * 1000, 1) + 0.0:.1f} mm"


@dataclass
class CollisionState:
    """What the display shows at one configuration: the closest ``pair`` (names), its signed
    ``distance`` [m] and witness points ``point_a``/``point_b`` (world), the ``label``, and the
    names of the objects in collision (``colliding``: in a pair with distance < 0), those
    ``hits`` (pairs) and the robot's ``bodies`` in collision (0-based joint indices, the base
    -1). ``pair`` is None when nothing is checked (no pairs)."""

    pair: tuple | None = None
    distance: float = float("inf")
    point_a: np.ndarray | None = None
    point_b: np.ndarray | None = None
    label: str = "no pairs to check"
    colliding: set = field(default_factory=set)
    hits: list = field(default_factory=list)
    bodies: set = field(default_factory=set)


def collision_state(robot, q, scene=None) -> CollisionState:
    """The :class:`CollisionState` of ``robot`` at ``q`` among itself and ``scene``'s obstacles."""
    res = robot.distances(np.asarray(q, dtype=float), scene)
    if len(res.pairs) == 0:
        return CollisionState()
    d = np.asarray(res.distance)
    k = int(np.argmin(d))
    hits = [res.pairs[j] for j in np.flatnonzero(d < 0)]
    core = robot.collision._core
    body = dict(zip(core.names, core.bodies))
    names = {n for p in hits for n in p}
    bodies = {-1 if body[n] is None else body[n] for n in names if n in body}
    return CollisionState(res.pairs[k], float(d[k]), np.asarray(res.point_a[k]), np.asarray(res.point_b[k]),
                          distance_label(res.pairs[k], float(d[k])), names, hits, bodies)


def _pose(T):
    return quat_from_matrix(np.asarray(T)[:3, :3]), np.asarray(T)[:3, 3]


def _paint(handle, color) -> None:
    """set a node's colour only when it changes (each change is a message to every client)"""
    if tuple(handle.color) != tuple(color):
        handle.color = color


class CollisionDisplay:
    """Scene nodes of a robot's collision objects and of the obstacles in ``scene`` (a
    :class:`robodyn.collision.Scene` it keeps in step with the gizmos), under ``/collision``."""

    def __init__(self, server, robot, scene=None, on_move=None):
        from ..collision import Scene

        self.server, self.robot = server, robot
        self.scene = scene if scene is not None else Scene()
        self.on_move = on_move
        self.visible = False
        self.shapes: dict = {}      # object name -> mesh handle
        self.obstacles: dict = {}   # obstacle name -> (mesh handle, gizmo)
        self.state = CollisionState()
        sc = server.scene
        self.line = sc.add_line_segments("/collision/closest", np.zeros((1, 2, 3)), colors=LINE_COLOR,
                                         thickness=0.004, visible=False)
        self.label = sc.add_label("/collision/closest_label", "", visible=False, anchor="bottom-left")
        for name, shape, T in self.scene.items():
            self._draw_obstacle(name, shape, T)

    # ------------------------------------------------------------------ robot shapes
    def _build_shapes(self):
        core = self.robot.collision._core
        sc = self.server.scene
        for name, (kind, sizes, pts) in zip(core.names, core.shapes):
            m = shape_mesh(kind, sizes, pts)
            if m is None or name in self.shapes:
                continue
            self.shapes[name] = sc.add_mesh_simple(f"/collision/robot/{name}", np.asarray(m.vertices, np.float32),
                                                   np.asarray(m.faces, np.uint32), color=SHAPE_COLOR,
                                                   opacity=SHAPE_OPACITY, visible=False)

    def set_visible(self, visible: bool) -> None:
        """Show or hide the robot's collision shapes (those in collision always show, red; the
        obstacles and the closest pair stay)."""
        self.visible = bool(visible)
        if self.visible:
            self._build_shapes()
        for name, h in self.shapes.items():
            h.visible = self.visible or name in self.state.colliding

    @property
    def active(self) -> bool:
        """Whether there is anything to compute: shapes shown or obstacles placed."""
        return self.visible or len(self.scene) > 0

    # ------------------------------------------------------------------ obstacles
    def add_obstacle(self, kind: str, size_mm: float, position, name: str | None = None) -> str:
        """Put a sphere (diameter) or cube (edge) of ``size_mm`` at ``position`` (3,) [m]; its name."""
        shape = obstacle_shape(kind, size_mm)
        if name is None:
            k = 1
            while f"{kind}{k}" in self.scene.names:
                k += 1
            name = f"{kind}{k}"
        T = np.eye(4)
        T[:3, 3] = np.asarray(position, dtype=float)
        self.scene.add(name, shape, T)
        self._draw_obstacle(name, shape, T)
        return name

    def _draw_obstacle(self, name, shape, T):
        kind, sizes, pts = shape._spec()
        m = shape_mesh(kind, sizes, pts)
        if m is None:
            return
        sc = self.server.scene
        wxyz, pos = _pose(T)
        extent = float(np.ptp(m.vertices, axis=0).max())
        gizmo = sc.add_transform_controls(f"/collision/gizmo/{name}", scale=max(1.5 * extent, 0.1),
                                          disable_rotations=True, depth_test=False, wxyz=wxyz, position=pos)
        mesh = sc.add_mesh_simple(f"/collision/gizmo/{name}/shape", np.asarray(m.vertices, np.float32),
                                  np.asarray(m.faces, np.uint32), color=OBSTACLE_COLOR, opacity=0.8)
        gizmo.on_update(lambda _, name=name: self._on_drag(name))
        self.obstacles[name] = (mesh, gizmo)

    def _on_drag(self, name):
        _, gizmo = self.obstacles[name]
        self.move_obstacle(name, gizmo.position)

    def move_obstacle(self, name: str, position) -> None:
        """Move obstacle ``name`` to ``position`` (3,) [m] (what dragging its gizmo does)."""
        T = self.scene.pose(name)
        T[:3, 3] = np.asarray(position, dtype=float)
        self.scene.move(name, T)
        _, gizmo = self.obstacles[name]
        if not np.allclose(gizmo.position, T[:3, 3]):
            gizmo.position = tuple(T[:3, 3])
        if self.on_move is not None:
            self.on_move(name)

    def remove_obstacle(self, name: str) -> None:
        self.scene.remove(name)
        mesh, gizmo = self.obstacles.pop(name)
        mesh.remove()
        gizmo.remove()

    # ------------------------------------------------------------------ per configuration
    def update(self, q) -> CollisionState:
        """Move the shapes to ``q``, colour those in collision, draw the closest pair."""
        if not self.active or len(self.robot.collision) == 0:
            self.state = CollisionState()
            self.line.visible = self.label.visible = False
            for h in self.shapes.values():
                h.visible = False
            return self.state
        st = collision_state(self.robot, q, self.scene)
        self.state = st
        self._build_shapes()
        with self.server.atomic():
            for (name, h), T in zip(self.shapes.items(), self._poses_by_name(q)):
                hit = name in st.colliding
                h.visible = self.visible or hit
                if h.visible:
                    h.wxyz, h.position = _pose(T)
                    _paint(h, HIT_COLOR if hit else SHAPE_COLOR)
            for name, (mesh, _) in self.obstacles.items():
                _paint(mesh, HIT_COLOR if name in st.colliding else OBSTACLE_COLOR)
            if st.pair is not None:
                self.line.points = np.stack([st.point_a, st.point_b])[None].astype(np.float32)
                self.line.colors = np.array([[HIT_COLOR if st.distance < 0 else LINE_COLOR] * 2], np.uint8)
                self.label.text = st.label
                self.label.position = tuple((st.point_a + st.point_b) / 2)
            self.line.visible = self.label.visible = st.pair is not None
        return st

    def _poses_by_name(self, q):
        names = self.robot.collision._core.names
        poses = dict(zip(names, object_poses(self.robot, q)))
        return [poses[n] for n in self.shapes]

    def remove(self) -> None:
        for name in list(self.obstacles):
            mesh, gizmo = self.obstacles.pop(name)
            mesh.remove()
            gizmo.remove()
        for h in self.shapes.values():
            h.remove()
        self.shapes.clear()
        self.line.remove()
        self.label.remove()
