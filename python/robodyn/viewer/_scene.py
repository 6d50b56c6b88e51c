"""The robot as viser scene nodes: built once from the model, moved by :meth:`RobotScene.update`.

Links are cylinders between the skeleton's points, revolute joints short fat cylinders on their
axis, prismatic joints a box sliding on a rail, joint axes arrows, link frames and the tool frame
viser frames; a URDF robot with visual meshes draws those meshes instead of the links.
"""

from __future__ import annotations

import numpy as np

from ._geometry import quat_from_matrix, segment_pose, skeleton

LINK_COLOR = (90, 140, 200)
JOINT_COLOR = (235, 140, 40)
PRISMATIC_COLOR = (120, 190, 90)
AXIS_COLOR = (200, 60, 60)
BASE_COLOR = (70, 70, 80)
#: a link in collision
HIT_COLOR = (230, 30, 30)


def _pose(T):
    return quat_from_matrix(T[:3, :3]), T[:3, 3]


class RobotScene:
    """Scene nodes of one robot under ``prefix``; ``opacity`` < 1 draws a ghost (no frames)."""

    def __init__(self, server, robot, q, prefix="/robot", *, opacity=None, color=LINK_COLOR,
                 frames=False, axes=True, meshes=True):
        self.server, self.robot, self.prefix, self.color = server, robot, prefix, color
        sk = skeleton(robot, q)
        s = sk.scale
        self.scale = s
        sc = server.scene
        ghost = opacity is not None and opacity < 1
        self.visuals, self.urdf_root = self._load_meshes() if (meshes and not ghost) else ([], None)
        links_visible = not self.visuals
        # links: unit cylinders stretched along each segment
        self.links = [sc.add_cylinder(f"{prefix}/link/{k}", radius=0.45 * s, height=1.0, color=color,
                                      opacity=opacity, visible=links_visible)
                      for k in range(len(sk.segments))]
        # joints: revolute drums on the axis; prismatic slide box + rail
        self.joints, self.rails = [], []
        for i, j in enumerate(sk.joints):
            if j.kind == "R":
                h = sc.add_cylinder(f"{prefix}/joint/{i}", radius=0.8 * s, height=2.0 * s, color=JOINT_COLOR,
                                    opacity=opacity, visible=links_visible)
            else:
                h = sc.add_box(f"{prefix}/joint/{i}", color=PRISMATIC_COLOR, dimensions=(1.6 * s, 1.6 * s, 2.4 * s),
                               opacity=opacity, visible=links_visible)
                self.rails.append((i, sc.add_box(f"{prefix}/rail/{i}", color=(160, 160, 160),
                                                 dimensions=(0.5 * s, 0.5 * s, 1.0), opacity=opacity)))
            self.joints.append(h)
        self.kinds = [j.kind for j in sk.joints]
        self.base = sc.add_cylinder(f"{prefix}/base", radius=2.0 * s, height=0.6 * s, color=BASE_COLOR,
                                    opacity=opacity, visible=links_visible)
        self.axes = None
        if axes and not ghost:
            self.axes = sc.add_arrows(f"{prefix}/axes", points=self._axis_points(sk), colors=AXIS_COLOR,
                                      shaft_radius=0.12 * s, head_radius=0.3 * s, head_length=0.8 * s)
        self.frames = []
        if not ghost:
            self.frames = [sc.add_frame(f"{prefix}/frame/{k}", axes_length=3.0 * s, axes_radius=0.12 * s,
                                        origin_radius=0.2 * s, visible=frames)
                           for k in range(len(sk.frames) - 1)]
            self.tool = sc.add_frame(f"{prefix}/tool", axes_length=4.0 * s, axes_radius=0.18 * s,
                                     origin_radius=0.3 * s)
        self.meshes = [sc.add_mesh_trimesh(f"{prefix}/mesh/{k}", v.mesh) for k, v in enumerate(self.visuals)]
        self.update(q)

    def _load_meshes(self):
        src = getattr(self.robot, "source", None)
        if not src or not str(src).lower().endswith(".urdf"):
            return [], None
        try:
            from ._urdf_visuals import load_visuals

            return load_visuals(src)
        except Exception as e:  # a missing mesh loader must not stop the viewer: draw links instead
            import warnings

            warnings.warn(f"viewer: URDF visual meshes not drawn ({e}); drawing links instead", stacklevel=3)
            return [], None

    def _axis_points(self, sk):
        L = 3.5 * sk.scale
        return np.array([[j.origin - 0.5 * L * j.axis, j.origin + L * j.axis] for j in sk.joints])

    def set_frames_visible(self, visible: bool) -> None:
        for f in self.frames:
            f.visible = visible

    def set_axes_visible(self, visible: bool) -> None:
        if self.axes is not None:
            self.axes.visible = visible

    def set_hit(self, bodies) -> None:
        """Draw the links of ``bodies`` (0-based joint indices; -1 the base) red, the others in
        their own colours (the links in collision)."""
        bodies = set(bodies)
        if bodies == getattr(self, "_hit", set()):
            return
        self._hit = bodies
        with self.server.atomic():
            for k, h in enumerate(self.links):
                h.color = HIT_COLOR if k // 3 in bodies else self.color
            for i, h in enumerate(self.joints):
                h.color = HIT_COLOR if i in bodies else (JOINT_COLOR if self.kinds[i] == "R" else PRISMATIC_COLOR)
            self.base.color = HIT_COLOR if -1 in bodies else BASE_COLOR

    def update(self, q) -> None:
        """Move every node to configuration q."""
        sk = skeleton(self.robot, q)
        with self.server.atomic():
            for h, (p0, p1) in zip(self.links, sk.segments):
                pos, wxyz, length = segment_pose(p0, p1)
                h.position, h.wxyz = pos, wxyz
                h.scale = (1.0, 1.0, max(length, 1e-6))
                if not self.visuals:
                    h.visible = length > 1e-6
            for h, j in zip(self.joints, sk.joints):
                _, wxyz, _ = segment_pose(j.origin, j.origin + j.axis)
                h.position, h.wxyz = j.origin, wxyz
            for i, rail in self.rails:
                pos, wxyz, length = segment_pose(*sk.joints[i].rail)
                rail.position, rail.wxyz, rail.scale = pos, wxyz, (1.0, 1.0, max(length, 1e-6))
            B = sk.frames[0]
            self.base.wxyz, self.base.position = _pose(B @ _tz(-0.3 * self.scale))
            if self.axes is not None:
                self.axes.points = self._axis_points(sk)
            for f, T in zip(self.frames, sk.frames[:-1]):
                f.wxyz, f.position = _pose(T)
            if self.frames:
                self.tool.wxyz, self.tool.position = _pose(sk.tool)
            if self.meshes:
                self._update_meshes(q)

    def _update_meshes(self, q):
        from ._urdf_visuals import link_poses

        poses = link_poses(self.urdf_root, dict(zip(self.robot.joint_names, np.asarray(q, float))),
                           self.robot.base)
        for h, v in zip(self.meshes, self.visuals):
            T = poses.get(v.link)
            if T is not None:
                h.wxyz, h.position = _pose(T @ v.origin)

    def remove(self) -> None:
        for h in [*self.links, *self.joints, *(r for _, r in self.rails), self.base, *self.frames, *self.meshes]:
            h.remove()
        if self.axes is not None:
            self.axes.remove()
        if self.frames:
            self.tool.remove()


def _tz(d):
    T = np.eye(4)
    T[2, 3] = d
    return T
