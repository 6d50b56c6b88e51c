"""The interactive 3D viewer: a viser server on 127.0.0.1 with the robot, its controls and overlays.

>>> import robodyn as rd
>>> from robodyn.viewer import Viewer
>>> v = Viewer(rd.models.planar2r(), port=8791, open_browser=False)   # doctest: +SKIP
>>> v.q = [0.3, 0.5]; v.url                                           # doctest: +SKIP
'http://127.0.0.1:8791'
"""

from __future__ import annotations

import threading
import time
from pathlib import Path

import numpy as np

from ..mechanism.classification import task_space_mask
from .export import _Samples
from ._geometry import (SLIDER_STEP, config_name, ends_label, joint_units, matrix_from_quat, quat_from_matrix,
                        slider_limits, slider_range, to_step)
from ._scene import RobotScene
from .collision_display import OBSTACLE_KINDS, CollisionDisplay
from .program import MOTIONS, PROFILES, Program

HOST = "127.0.0.1"
#: the Configuration drop-down's entry when the arm is at none of the named configurations
CUSTOM = "-"
#: sigma_min(J) [m/rad or 1] below which the readouts flag the pose "singular" (the Puma at qz: 1e-17)
SINGULAR_SIGMA = 1e-3
#: the margin [m] the taught program is checked with before it plays (trajectory.check_collisions)
PROGRAM_MARGIN = 1e-4
# viser draws a slider's number box 3rem wide: "-166.0" needs more
_NUMBER_BOX_CSS = ".mantine-NumberInput-root { width: 4.25rem !important; }"


def _one(x: float) -> str:
    """One decimal, as the sliders show it, never '-0.0'.

    >>> _one(-0.04), _one(11.459)
    ('0.0', '11.5')
    """
    return f"{round(float(x), 1) + 0.0:.1f}"


def _num(x: float) -> str:
    """A readout number as a person writes it: 4 significant digits, no 'e-19' for what is 0 to
    the precision shown.

    >>> _num(0.12345), _num(7.3e-19), _num(0.0)
    ('0.1235', '0', '0')
    """
    return "0" if abs(x) < 5e-9 else f"{x:.4g}"


def _branch_label(b: dict) -> str:
    return ", ".join(f"{k} {v}" for k, v in b.items()) or "unique"


class _Player:
    """Plays (t, q[, q_ref]) samples on a viewer in a background thread; speed, pause, seek."""

    def __init__(self, viewer, t, q, q_ref=None, speed=1.0, loop=False, on_end=None, note=""):
        self.viewer, self.t, self.q, self.q_ref = viewer, np.asarray(t, float), np.asarray(q, float), q_ref
        self.note = note  # said beside the playback's state (e.g. where the program collides)
        self.speed, self.loop, self.on_end = float(speed), loop, on_end
        self.time, self.paused, self.done = 0.0, False, False
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0])

    def sample(self, time_s: float):
        """Configuration(s) at time_s (linear between samples)."""
        tt = self.t[0] + np.clip(time_s, 0.0, self.duration)
        q = np.array([np.interp(tt, self.t, self.q[:, j]) for j in range(self.q.shape[1])])
        qr = None if self.q_ref is None else np.array(
            [np.interp(tt, self.t, self.q_ref[:, j]) for j in range(self.q_ref.shape[1])])
        return q, qr

    def show(self, time_s: float) -> None:
        self.time = float(np.clip(time_s, 0.0, self.duration))
        q, qr = self.sample(self.time)
        self.viewer._set_q(q, source="player")
        if qr is not None and self.viewer._ghost is not None:
            self.viewer._ghost.update(qr)
        self.viewer._gui_time(self.time, self.duration)

    def start(self):
        self._thread.start()
        return self

    def stop(self):
        self._stop.set()
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(timeout=2.0)

    def _run(self):
        last = time.perf_counter()
        self.show(0.0)
        while not self._stop.is_set():
            time.sleep(1.0 / 30.0)
            now = time.perf_counter()
            dt, last = now - last, now
            if self.paused:
                continue
            t_next = self.time + dt * self.speed
            if t_next >= self.duration:
                if self.loop:
                    t_next = 0.0
                else:
                    self.show(self.duration)
                    break
            self.show(t_next)
        self.done = not self._stop.is_set() or self.time >= self.duration
        if self.on_end is not None:
            self.on_end(self)


class Viewer:
    """Interactive 3D view of ``robot`` in the browser (viser), served on 127.0.0.1:``port``.

    - ``q``: start configuration (default ``robot.qz``); set ``viewer.q`` to move the robot.
    - ``frames``: show every link frame (a checkbox toggles them); the tool frame is always drawn.
    - ``open_browser``: open the page in the default browser.
    - ``obstacles``: a :class:`robodyn.collision.Scene` of world obstacles to show (the panel's
      obstacles are added to it; dragging one moves it in the scene).

    The page has joint sliders (degrees for revolute, millimetres for prismatic joints, within
    the limits), a target gizmo that moves the tool through the IK (closed form with its branch
    where the arm has one, else numerical), live readouts (q, tool pose, manipulability,
    smallest singular value), a teach pendant (record / go to / update / delete waypoints, play
    them back as PTP (quintic, trapezoidal or fastest) or CP motion, save/load a
    :class:`~robodyn.viewer.Program`), a player for anything :meth:`animate` is given and a
    Collision panel (the robot's collision shapes on/off, obstacles added and dragged, the
    closest pair drawn with its distance, links in collision red, a taught program checked for
    collisions before it plays).

    Making a viewer starts its server, so the lines that make one are skipped here; what they
    are given runs:

    >>> import robodyn as rd
    >>> r = rd.models.planar2r()
    >>> tr = rd.trajectory.quintic(r.qz, r.qr, duration=2.0)  # what the player will play, rad over 2 s
    >>> tr.q.shape[1] == r.n
    True
    >>> from robodyn.viewer import Viewer
    >>> v = Viewer(r, [0.3, 0.5], port=8794)  # doctest: +SKIP
    >>> v.q  # doctest: +SKIP
    array([0.3, 0.5])
    >>> v.animate(tr, wait=True)  # doctest: +SKIP
    >>> v.close()  # doctest: +SKIP
    """

    def __init__(self, robot, q=None, *, port: int = 8080, frames: bool = False, grid: bool = True,
                 meshes: bool = True, open_browser: bool = False, verbose: bool = False, obstacles=None):
        from ._requires import require

        viser = require("viser")

        self.robot = robot
        # the rows of the pose the arm can follow in IK and CP moves (None: all six)
        self._task_mask = task_space_mask(robot)
        n = robot.n
        q = np.array(robot.configs["qz"] if q is None else q, dtype=float)
        if q.shape != (n,):
            raise ValueError(f"Viewer: expected q of shape ({n},), got {q.shape}")
        self._q = q
        self._lock = threading.RLock()
        self._syncing = False
        with _quiet(not verbose):
            self.server = viser.ViserServer(host=HOST, port=int(port), label=f"robodyn: {robot.name}",
                                            verbose=verbose)
        self._verbose = verbose
        # offline: no share button (it would reach an outside relay)
        # the GUI as a fixed sidebar beside the canvas, so it never hides the robot
        self.server.gui.configure_theme(show_share_button=False, control_width="medium")
        self.server.gui.main_panel.dock_right()
        self.program = Program(robot.name)
        self.player: _Player | None = None
        self._ghost: RobotScene | None = None
        self._overlays: dict = {}
        self._tool_path: list = []
        self._last_motion = None
        self.ik_info = ""
        self.program_collision = None
        self._setup_scene(grid, frames, meshes)
        self.collision = CollisionDisplay(self.server, robot, obstacles, on_move=lambda _: self._refresh_collision())
        self._setup_gui(frames)
        self._refresh()
        if open_browser:
            import webbrowser

            webbrowser.open(self.url)

    # --- properties ---------------------------------------------------------------------
    @property
    def url(self) -> str:
        """The page's address."""
        return f"http://{HOST}:{self.server.get_port()}"

    @property
    def q(self) -> np.ndarray:
        """Current configuration (n,) [rad or m]; assigning moves the robot and the sliders."""
        return self._q.copy()

    @q.setter
    def q(self, value) -> None:
        self._set_q(value, source="api")

    # --- scene ------------------------------------------------------------------------------
    def _setup_scene(self, grid, frames, meshes):
        sc = self.server.scene
        reach = float(self.robot.reach())
        sc.set_up_direction("+z")
        cell = float(10.0 ** np.floor(np.log10(max(reach, 1e-3) / 2)))
        self.grid = sc.add_grid("/grid", width=4 * reach, height=4 * reach, cell_size=cell,
                                section_size=10 * cell, position=tuple(self.robot.base[:3, 3]), visible=grid)
        self.grid_label = sc.add_label("/grid/label", f"grid: {cell:g} m cells", visible=grid,
                                       position=(2 * reach, -2 * reach, 0.0))
        self.scene = RobotScene(self.server, self.robot, self._q, frames=frames, meshes=meshes)
        self.target = sc.add_transform_controls("/target", scale=0.25 * reach, visible=False,
                                                depth_test=False)
        self.target.on_update(lambda _: self._on_target())
        # the camera (also in static exports): from the front right, above, at the base
        c = self.robot.base[:3, 3]
        d = 0.9 * reach
        cam = self.server.initial_camera
        cam.position = tuple(c + [d, -d, 0.8 * d])
        cam.look_at = tuple(c + [0.0, 0.0, 0.25 * reach])
        cam.up = (0.0, 0.0, 1.0)

    # --- GUI ----------------------------------------------------------------------------------
    def _setup_gui(self, frames):
        gui = self.server.gui
        lim = slider_limits(self.robot)
        self.sliders = []
        # the number box beside each slider wide enough for "-166.0" (viser draws it 3rem wide)
        gui.add_html(f"<style>{_NUMBER_BOX_CSS}</style>")
        with gui.add_folder("Joints"):
            for i, (unit, f) in enumerate(joint_units(self.robot)):
                # ends, steps and values on a 0.1 deg / 0.1 mm grid: what a person reads
                lo, hi = slider_range(lim[0, i] * f, lim[1, i] * f)
                s = gui.add_slider(f"q{i + 1} [{unit}]", min=lo, max=hi, step=SLIDER_STEP,
                                   initial_value=to_step(self._q[i] * f, lo, hi),
                                   marks=((lo, ends_label(lo)), (hi, ends_label(hi))),
                                   hint=f"q{i + 1}: {ends_label(lo)} to {ends_label(hi)} {unit}")
                s.on_update(lambda _, i=i: self._on_slider(i))
                self.sliders.append((s, f))
            names = list(self.robot.configs)
            # the drop-down says which named configuration the arm is at, "-" between them
            self.gui_config = gui.add_dropdown("Configuration", [*names, CUSTOM],
                                               initial_value=config_name(self.robot, self._q) or CUSTOM)
            gui.add_button("Go to configuration").on_click(lambda _: self._goto_config())
        with gui.add_folder("Target (IK)"):
            self.gui_target = gui.add_checkbox("Drag the tool (gizmo)", False)
            self.gui_target.on_update(lambda _: self._on_target_toggle())
            self.gui_branch = gui.add_dropdown("Branch", ["nearest"], initial_value="nearest")
            self.gui_ik = gui.add_markdown("IK: -")
        with gui.add_folder("Readouts"):
            self.gui_readout = gui.add_markdown("")
        self._setup_teach_gui()
        with gui.add_folder("Playback"):
            self.gui_play = gui.add_button("Play / pause")
            self.gui_play.on_click(lambda _: self.toggle_pause())
            self.gui_speed = gui.add_slider("Speed [x]", min=0.1, max=4.0, step=0.1, initial_value=1.0)
            self.gui_speed.on_update(lambda _: self._on_speed())
            self.gui_time = gui.add_slider("Time [s]", min=0.0, max=1.0, step=0.01, initial_value=0.0)
            self.gui_time.on_update(lambda _: self._on_seek())
            self.gui_status = gui.add_markdown("playback: idle")
        self._setup_collision_gui()
        with gui.add_folder("Display", expand_by_default=False):
            cb = gui.add_checkbox("Link frames", frames)
            cb.on_update(lambda _: self.scene.set_frames_visible(cb.value))
            ca = gui.add_checkbox("Joint axes", True)
            ca.on_update(lambda _: self.scene.set_axes_visible(ca.value))
            cg = gui.add_checkbox("Ground grid", self.grid.visible)
            cg.on_update(lambda _: self._show_grid(cg.value))
            gui.add_button("Workspace samples").on_click(lambda _: self.show_workspace())
            gui.add_button("Manipulability ellipsoid").on_click(lambda _: self.show_ellipsoid())
            gui.add_button("Clear overlays").on_click(lambda _: self.clear_overlays())

    def _setup_teach_gui(self):
        gui = self.server.gui
        with gui.add_folder("Teach"):
            self.gui_motion = gui.add_dropdown("Move to it by", list(MOTIONS), initial_value="ptp")
            self.gui_profile = gui.add_dropdown("PTP profile", list(PROFILES), initial_value="quintic")
            gui.add_button("Record waypoint").on_click(lambda _: self.record())
            self.gui_wp = gui.add_dropdown("Waypoint", ["-"], initial_value="-")
            gui.add_button("Go to waypoint").on_click(lambda _: self._wp_action("goto"))
            gui.add_button("Update waypoint to current pose").on_click(lambda _: self._wp_action("update"))
            gui.add_button("Delete waypoint").on_click(lambda _: self._wp_action("delete"))
            gui.add_button("Play program").on_click(lambda _: self._play_program_gui())
            self.gui_file = gui.add_text("Program file", "program.json")
            gui.add_button("Save program").on_click(lambda _: self._save_gui())
            gui.add_button("Load program").on_click(lambda _: self._load_gui())
            self.gui_program = gui.add_markdown("no waypoints")
            self.gui_durations = gui.add_markdown("duration: -")

    def _setup_collision_gui(self):
        gui = self.server.gui
        reach = float(self.robot.reach())
        with gui.add_folder("Collision"):
            self.gui_collision = gui.add_checkbox("Collision geometry", False,
                                                  hint="each link's collision shapes (robot.collision)")
            self.gui_collision.on_update(lambda _: self.show_collision(self.gui_collision.value))
            self.gui_obstacle_kind = gui.add_dropdown("Obstacle", list(OBSTACLE_KINDS), initial_value="sphere")
            self.gui_obstacle_size = gui.add_number("Size [mm]", initial_value=round(200 * reach, -1), min=1.0,
                                                    max=round(4000 * reach), step=1.0,
                                                    hint="sphere: diameter, box: edge length")
            gui.add_button("Add obstacle").on_click(
                lambda _: self.add_obstacle(self.gui_obstacle_kind.value, self.gui_obstacle_size.value))
            self.gui_obstacles = gui.add_dropdown("Obstacles", ["-"], initial_value="-")
            gui.add_button("Remove obstacle").on_click(lambda _: self._remove_obstacle_gui())
            self.gui_distance = gui.add_markdown(self._collision_text())

    def show_collision(self, visible: bool = True) -> None:
        """Show (or hide) each link's collision shapes, semi-transparent, moving with the links."""
        self.collision.set_visible(visible)
        if self.gui_collision.value != bool(visible):
            self.gui_collision.value = bool(visible)
        self._refresh_collision()

    def add_obstacle(self, kind: str = "sphere", size_mm: float | None = None, position=None,
                     name: str | None = None) -> str:
        """Add an obstacle: a sphere (``size_mm`` its diameter) or a cube (its edge) at ``position``
        (3,) [m] (default: beside the tool); it gets a drag gizmo and joins :attr:`obstacles`.
        Returns its name (sphere1, box1, ...)."""
        size_mm = self.gui_obstacle_size.value if size_mm is None else size_mm
        if position is None:
            position = self.robot.fk(self._q)[:3, 3] + [0.0, 0.3 * float(self.robot.reach()), 0.0]
        name = self.collision.add_obstacle(kind, size_mm, position, name)
        self._refresh_obstacles(select=name)
        self._refresh_collision()
        return name

    def move_obstacle(self, name: str, position) -> None:
        """Move obstacle ``name`` to ``position`` (3,) [m] (as dragging its gizmo does)."""
        self.collision.move_obstacle(name, position)

    def remove_obstacle(self, name: str) -> None:
        self.collision.remove_obstacle(name)
        self._refresh_obstacles()
        self._refresh_collision()

    def _remove_obstacle_gui(self):
        if self.gui_obstacles.value in self.collision.scene.names:
            self.remove_obstacle(self.gui_obstacles.value)

    def _refresh_obstacles(self, select=None):
        names = self.collision.scene.names or ["-"]
        self.gui_obstacles.options = names
        self.gui_obstacles.value = select if select in names else names[-1]

    @property
    def obstacles(self):
        """The :class:`robodyn.collision.Scene` of the obstacles shown."""
        return self.collision.scene

    @property
    def collision_state(self):
        """What the Collision panel shows now (:class:`~robodyn.viewer.collision_display.CollisionState`):
        the closest pair, its distance [m] and witness points, the objects and links in collision."""
        return self.collision.state

    def _refresh_collision(self):
        with self._lock:
            st = self.collision.update(self._q)
            self.scene.set_hit(st.bodies)
            self.gui_distance.content = self._collision_text()

    def _collision_text(self) -> str:
        # a URDF's <collision> elements are read on first use: not just to write this line
        pending = "_collision_pending" in getattr(self.robot, "__dict__", {})
        if not pending and len(self.robot.collision) == 0:
            return ("no collision geometry: load a URDF with `<collision>` elements or call "
                    "`robot.with_capsules(radius)`")
        st = self.collision.state
        if st.pair is None:
            return "closest pair: - (tick *Collision geometry* or add an obstacle)"
        text = f"**closest pair** {st.label}"
        if st.hits:
            text += "  \n**in collision**: " + ", ".join(f"{a} - {b}" for a, b in st.hits)
        if self.program_collision is not None:
            h = self.program_collision
            text += f"  \n**program** {_collision_note(h)}"
        return text

    def _show_grid(self, visible):
        self.grid.visible = visible
        self.grid_label.visible = visible

    # --- setting q ------------------------------------------------------------------------------
    def _set_q(self, q, source="api") -> None:
        q = np.asarray(q, dtype=float)
        if q.shape != (self.robot.n,) or not np.all(np.isfinite(q)):
            raise ValueError(f"Viewer.q: expected {self.robot.n} finite values, got {q!r}")
        with self._lock:
            self._q = q.copy()
            self.scene.update(q)
            if self.collision.active or self.collision.state.bodies:
                self._refresh_collision()
            if source != "slider":
                self._syncing = True
                try:
                    for (s, f), qi in zip(self.sliders, q):
                        s.value = to_step(qi * f, s.min, s.max)
                finally:
                    self._syncing = False
            if source != "target" and self.target.visible:
                self.target.wxyz, self.target.position = _pose(self.robot.fk(q))
            if source == "player" and self._tool_path is not None:
                self._tool_path.append(self.robot.fk(q)[:3, 3])
            self._refresh()

    def _goto_config(self):
        name = self.gui_config.value
        if name in self.robot.configs:
            self._set_q(self.robot.configs[name], source="gui")

    def _sync_config(self):
        """The Configuration drop-down shows the named configuration the arm is at, else "-"."""
        name = config_name(self.robot, self._q, tol=1e-6) or CUSTOM
        if self.gui_config.value != name:
            self._syncing, was = True, self._syncing
            try:
                self.gui_config.value = name
            finally:
                self._syncing = was

    def _on_slider(self, i):
        if self._syncing:
            return
        q = self._q.copy()
        s, f = self.sliders[i]
        q[i] = s.value / f
        self._set_q(q, source="slider")

    # --- IK target ------------------------------------------------------------------------------
    def _on_target_toggle(self):
        self.target.visible = self.gui_target.value
        if self.target.visible:
            self.target.wxyz, self.target.position = _pose(self.robot.fk(self._q))

    def _on_target(self):
        if self._syncing:
            return
        T = np.eye(4)
        T[:3, :3] = matrix_from_quat(self.target.wxyz)
        T[:3, 3] = self.target.position
        self.move_tool(T, source="target")

    def solve_ik(self, T, branch: str | None = None):
        """(q, description) of the IK for tool pose T: the closed form (the solution on ``branch``,
        else the nearest to the current q) where the robot has one, else Levenberg–Marquardt from
        the current q. q is None (description says why) when the pose cannot be reached."""
        try:
            sols = self.robot.ik_analytic(T)
        except ValueError:
            sols = None
        if sols is not None:
            if len(sols) == 0:
                return None, f"closed form: unreachable ({sols.reason})"
            labels = [_branch_label(b) for b in sols.branches]
            self._set_branch_options(labels)
            if branch in labels:
                k = labels.index(branch)
            else:
                k = int(np.argmin([np.linalg.norm(np.asarray(s) - self._q) for s in sols]))
            return np.asarray(sols[k], float), f"closed form, {len(sols)} solutions, branch: {labels[k]}"
        res = self.robot.ik(T, q0=self._q, mask=self._task_mask)
        if not res.success:
            return None, f"numerical: not reached ({res.reason})"
        return np.asarray(res.q, float), f"numerical (LM), {res.iterations} iterations"

    def _set_branch_options(self, labels):
        opts = ["nearest", *labels]
        if tuple(self.gui_branch.options) != tuple(opts):
            keep = self.gui_branch.value if self.gui_branch.value in opts else "nearest"
            self.gui_branch.options = opts
            self.gui_branch.value = keep

    def move_tool(self, T, branch: str | None = None, source="api") -> bool:
        """Move the tool to pose T (4, 4) through the IK; returns whether it was reached."""
        T = np.asarray(T, dtype=float)
        if T.shape != (4, 4) or not np.all(np.isfinite(T)):
            raise ValueError(f"move_tool: expected a finite (4, 4) pose, got shape {T.shape}")
        branch = branch or (self.gui_branch.value if self.gui_branch.value != "nearest" else None)
        q, info = self.solve_ik(T, branch)
        self.ik_info = info
        self.gui_ik.content = f"IK: {info}"
        if q is None:
            return False
        self._set_q(q, source=source)
        return True

    # --- readouts -----------------------------------------------------------------------------
    def readouts(self) -> dict:
        """Current q (people's units), tool position [m] and roll-pitch-yaw [rad], Yoshikawa
        manipulability and the smallest singular value of J (distance to singularity)."""
        from ..trajectory import r2rpy

        q = self._q
        T = self.robot.fk(q)
        sigma = float(self.robot.min_singular_value(q))
        return {"q": q, "position": T[:3, 3], "rpy": np.asarray(r2rpy(T[:3, :3])),
                "manipulability": float(self.robot.manipulability(q)),
                "sigma_min": sigma, "singular": sigma < SINGULAR_SIGMA}

    def _refresh(self):
        self._sync_config()
        r = self.readouts()
        units = joint_units(self.robot)
        qs = ", ".join(f"q{i + 1} = {_one(v * f)} {u}" for i, (v, (u, f)) in enumerate(zip(r["q"], units)))
        p, rpy = [_one(x) for x in r["position"] * 1000], [_one(x) for x in np.rad2deg(r["rpy"])]
        self.gui_readout.content = (
            f"**q**: {qs}  \n**tool** x y z = {p[0]}, {p[1]}, {p[2]} mm  \n"
            f"roll pitch yaw = {rpy[0]}, {rpy[1]}, {rpy[2]} deg  \n"
            f"**manipulability** w = {_num(r['manipulability'])}  \n"
            f"**distance to singularity** sigma_min(J) = {_num(r['sigma_min'])}"
            + (f"  \n**singular** (sigma_min below {SINGULAR_SIGMA:g}): the arm has lost a direction of motion"
               if r["singular"] else ""))

    # --- teach ----------------------------------------------------------------------------------
    def record(self, q=None, motion: str | None = None, duration=None, name: str = ""):
        """Record ``q`` (default: the current pose) as the next waypoint of :attr:`program`."""
        self.program.record(self._q if q is None else q, motion or self.gui_motion.value, duration, name)
        self._refresh_program(select=self.program.waypoints[-1].name)
        return self.program.waypoints[-1]

    def _refresh_program(self, select: str | None = None):
        wps = self.program.waypoints
        names = [w.name for w in wps] or ["-"]
        keep = select or self.gui_wp.value
        self.gui_wp.options = names
        self.gui_wp.value = keep if keep in names else names[-1]
        if not wps:
            self.gui_program.content = "no waypoints"
            return
        units = joint_units(self.robot)
        rows = ["| # | name | by | q |", "|---|---|---|---|"]
        for k, w in enumerate(wps):
            qs = " ".join(f"{v * f:.0f}" for v, (_, f) in zip(w.q, units))
            rows.append(f"| {k + 1} | {w.name} | {w.motion if k else 'start'} | {qs} |")
        self.gui_program.content = "\n".join(rows)

    def _wp_action(self, what):
        names = [w.name for w in self.program.waypoints]
        if self.gui_wp.value not in names:
            return
        k = names.index(self.gui_wp.value)
        if what == "goto":
            self._set_q(self.program.waypoints[k].q, source="gui")
        elif what == "update":
            self.program.edit(k, q=self._q.tolist(), motion=self.gui_motion.value)
        elif what == "delete":
            self.program.delete(k)
        self._refresh_program()

    def _save_gui(self):
        try:
            self.program.save(self.gui_file.value)
            self.gui_status.content = f"saved {self.gui_file.value}"
        except (OSError, ValueError) as e:
            self.gui_status.content = f"save failed: {e}"

    def _load_gui(self):
        try:
            self.load_program(self.gui_file.value)
            self.gui_status.content = f"loaded {self.gui_file.value}"
        except (OSError, ValueError) as e:
            self.gui_status.content = f"load failed: {e}"

    def load_program(self, path_or_program) -> Program:
        """Load a :class:`Program` (object or file written by ``Program.save``) into the pendant."""
        prog = path_or_program if isinstance(path_or_program, Program) else Program.load(path_or_program)
        self.program = prog
        self._refresh_program()
        return prog

    def _play_program_gui(self):
        try:
            self.play_program(profile=self.gui_profile.value)
        except ValueError as e:
            self.gui_status.content = f"cannot play: {e}"

    def play_program(self, program: Program | None = None, *, profile: str | None = None, speed=None,
                     wait: bool = False):
        """Play the taught program (default :attr:`program`) as planned by ``Program.motion``;
        returns the sampled :class:`~robodyn.viewer.program.Motion`."""
        prog = program or self.program
        if profile is not None:
            prog.profile = profile
        m = prog.motion(self.robot)
        m.collision = self.check_program(m)
        self._program_summary(prog, m)
        note = "" if m.collision is None else f"; the program {_collision_note(m.collision)}"
        self.animate(m, speed=speed, wait=wait, tool_path=True, _note=note)
        return m

    def check_program(self, motion):
        """The first time ``motion`` (a teach Motion or Trajectory) brings a pair of the robot's
        collision objects into collision, or the robot and an obstacle
        (:func:`robodyn.trajectory.check_collisions` with a 0.1 mm margin, resumed after each
        sample that is only that close): a CollisionHit (time [s], pair, distance, collided) or
        None; shown in the Collision panel. None without collision geometry."""
        from ..trajectory import check_collisions

        hit = None
        if len(self.robot.collision) and (self.robot.collision.pairs or len(self.collision.scene)):
            part = motion
            for _ in range(_RESUMES):
                hit = check_collisions(part, self.robot, self.collision.scene, margin=PROGRAM_MARGIN)
                if hit is None or hit.collided:
                    break
                # only within the margin: look again from just after that sample
                t0 = (0.0 if part is motion else part.t0) + hit.time
                hit = hit._replace(time=t0)
                part = _Rest(motion, t0 + 1e-4)
            if hit is not None and part is not motion and hit.collided:
                hit = hit._replace(time=part.t0 + hit.time)
        self.program_collision = hit
        self.gui_distance.content = self._collision_text()
        return hit

    def _program_summary(self, prog, m):
        """the program's duration with each PTP profile beside the one played"""
        try:
            d = prog.durations(self.robot)
        except ValueError:
            d = {prog.profile: m.duration}
        self.gui_durations.content = "duration: " + " · ".join(
            f"{'**' if p == prog.profile else ''}{p} {v:.2f} s{'**' if p == prog.profile else ''}" for p, v in d.items())

    # --- animation ------------------------------------------------------------------------------
    def _samples_of(self, obj):
        """(t, q, q_ref) of a Trajectory, Motion, SimResult (duck-typed: t, q, optional q_ref) or a
        CartesianPath (converted by IK from the current q)."""
        from ..trajectory import CartesianPath, cartesian_to_joint

        if isinstance(obj, CartesianPath):
            tr = cartesian_to_joint(self.robot, obj, self._q, mask=self._task_mask)
            self.show_path(obj.positions if hasattr(obj, "positions") else obj.evaluate(obj.t)[0][:, :3, 3])
            return tr.t, np.asarray(tr.q), None
        t, q = getattr(obj, "t", None), getattr(obj, "q", None)
        if t is None or q is None:
            raise ValueError(f"animate: expected an object with t and q (Trajectory, SimResult, Motion) "
                             f"or a CartesianPath, got {type(obj).__name__}")
        t, q = np.asarray(t, float), np.asarray(q, float)
        q = q.reshape(len(t), -1) if q.ndim == 1 else q
        if q.shape != (len(t), self.robot.n):
            raise ValueError(f"animate: q must be ({len(t)}, {self.robot.n}), got {q.shape}")
        q_ref = getattr(obj, "q_ref", None)
        q_ref = None if q_ref is None else np.asarray(q_ref, float).reshape(q.shape)
        return t, q, q_ref

    def animate(self, obj, *, speed=None, loop: bool = False, wait: bool = False, tool_path: bool = True,
                _note: str = ""):
        """Play anything with a time axis: a Trajectory, a CartesianPath, a control SimResult (its
        ``q_ref``, when present, is drawn as a ghost) or a teach Motion. ``speed`` multiplies time;
        ``wait=True`` blocks until the end. Controls: Play/pause, Speed, Time in the Playback panel."""
        t, q, q_ref = self._samples_of(obj)
        self.stop()
        if self._ghost is not None:
            self._ghost.remove()
            self._ghost = None
        if q_ref is not None:
            self._ghost = RobotScene(self.server, self.robot, q_ref[0], prefix="/ghost", opacity=0.3,
                                     color=(150, 150, 150))
        self._tool_path = [] if tool_path else None
        self._last_motion = (t, q, q_ref)
        speed = self.gui_speed.value if speed is None else float(speed)
        self.gui_time.max = round(max(float(t[-1] - t[0]), 0.01), 2)
        self.gui_status.content = "playback: playing" + _note
        self.player = _Player(self, t, q, q_ref, speed=speed, loop=loop, on_end=self._on_player_end, note=_note).start()
        if wait:
            self.wait()
        return self.player

    def _on_player_end(self, player):
        if self._tool_path:
            self.show_path(np.array(self._tool_path), name="tool_path_played")
        self.gui_status.content = ("playback: finished" if player.done else "playback: stopped") + player.note

    def wait(self, timeout: float | None = None) -> bool:
        """Block until the current animation ends; returns whether it finished."""
        if self.player is None:
            return True
        self.player._thread.join(timeout)
        return self.player.done

    def stop(self) -> None:
        """Stop the current animation."""
        if self.player is not None:
            self.player.stop()

    def toggle_pause(self) -> None:
        if self.player is not None and not self.player.done:
            self.player.paused = not self.player.paused
            self.gui_status.content = "playback: paused" if self.player.paused else "playback: playing"
        elif self._last_motion is not None:
            t, q, q_ref = self._last_motion
            self.animate(_Samples(t, q, q_ref))

    def _on_speed(self):
        if self.player is not None:
            self.player.speed = self.gui_speed.value

    def _on_seek(self):
        if self._syncing or self.player is None:
            return
        self.player.paused = True
        self.gui_status.content = "playback: paused"
        self.player.show(self.gui_time.value)

    def _gui_time(self, time_s, duration):
        self._syncing = True
        try:
            self.gui_time.value = round(float(min(time_s, self.gui_time.max)), 2) + 0.0
        finally:
            self._syncing = False

    # --- overlays -------------------------------------------------------------------------------
    def show_path(self, points, name: str = "path", color=(220, 40, 160)):
        """Draw a polyline through ``points`` (N, 3) [m] (a tool path)."""
        P = np.asarray(points, float).reshape(-1, 3)
        if len(P) < 2:
            return None
        seg = np.stack([P[:-1], P[1:]], axis=1)
        h = self.server.scene.add_line_segments(f"/overlay/{name}", seg, colors=color,
                                                thickness=0.25 * self.scene.scale)
        self._overlays[name] = h
        return h

    def show_workspace(self, n: int = 3000, color=(120, 120, 220)):
        """Sampled reachable tool positions as a point cloud."""
        P = np.asarray(self.robot.workspace(n=n), float)
        h = self.server.scene.add_point_cloud("/overlay/workspace", P.astype(np.float32), colors=color,
                                              point_size=0.25 * self.scene.scale)
        self._overlays["workspace"] = h
        return h

    def show_ellipsoid(self, q=None, kind: str = "velocity", color=(40, 180, 120)):
        """The translational manipulability ellipsoid at q (default: current) at the tool."""
        q = self._q if q is None else np.asarray(q, float)
        U, radii = self.robot.manipulability_ellipsoid(q, kind=kind)
        radii = np.minimum(np.asarray(radii, float), 10 * self.robot.reach())
        U = np.asarray(U, float)
        if np.linalg.det(U) < 0:
            U[:, 2] *= -1
        k = 0.3 * self.robot.reach() / max(radii.max(), 1e-9)
        h = self.server.scene.add_icosphere(f"/overlay/ellipsoid", radius=1.0, color=color, opacity=0.4,
                                            scale=tuple(np.maximum(k * radii, 1e-4)), wxyz=quat_from_matrix(U),
                                            position=self.robot.fk(q)[:3, 3])
        self._overlays["ellipsoid"] = h
        return h

    def show_mechanism(self, mech, config=None, *, offset=(0.0, 0.0, 0.0), name: str = "mechanism"):
        """Draw a parallel mechanism from :mod:`robodyn.mechanism`: a DeltaRobot (config theta),
        a StewartPlatform (config pose T) or a FiveBar (config theta, in the xy plane)."""
        from .mechanisms import mechanism_segments

        seg = mechanism_segments(mech, config) + np.asarray(offset, float)
        h = self.server.scene.add_line_segments(f"/overlay/{name}", seg, colors=(60, 60, 60),
                                                thickness=0.01 * float(np.ptp(seg.reshape(-1, 3), axis=0).max() or 1))
        self._overlays[name] = h
        return h

    def clear_overlays(self) -> None:
        for h in self._overlays.values():
            h.remove()
        self._overlays.clear()

    # --- export, notebooks, closing -------------------------------------------------------------
    def to_html(self, path, animation=None, fps: float = 25.0) -> Path:
        """Write a single HTML file with the scene (and, if given or last played, the animation)
        that opens in a browser without Python or network."""
        from .export import to_html

        return to_html(self, path, animation=animation, fps=fps)

    def _repr_html_(self) -> str:
        return (f'<iframe src="{self.url}" width="100%" height="520" '
                f'style="border:1px solid #ccc" title="robodyn viewer"></iframe>')

    def close(self) -> None:
        """Stop any animation and the server."""
        self.stop()
        self.collision.on_move = None
        with _quiet(not self._verbose):
            self.server.stop()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        return f"Viewer({self.robot.name}, {self.url})"


#: how often check_program resumes after a sample that is only within the margin
_RESUMES = 20


class _Rest:
    """``motion`` from time ``t0`` on, duck-typed for check_collisions (t, duration, evaluate)"""

    def __init__(self, motion, t0):
        self.motion, self.t0 = motion, float(t0)
        self.duration = max(float(motion.duration) - self.t0, 0.0)
        t = np.asarray(motion.t, dtype=float)
        self.t = np.concatenate([[self.t0], t[t > self.t0]]) - self.t0

    def evaluate(self, t):
        return self.motion.evaluate(self.t0 + np.asarray(t, dtype=float))


def _collision_note(hit) -> str:
    """'collides at t = 1.23 s: a - b (-4.1 mm)' or 'comes within ... mm' of a CollisionHit"""
    how = "collides" if hit.collided else f"comes within {PROGRAM_MARGIN * 1000:g} mm"
    return f"{how} at t = {hit.time:.2f} s: {hit.pair[0]} - {hit.pair[1]} ({hit.distance * 1000:.1f} mm)"


def _quiet(on: bool):
    import contextlib
    import io

    return contextlib.redirect_stdout(io.StringIO()) if on else contextlib.nullcontext()


def _pose(T):
    return quat_from_matrix(np.asarray(T)[:3, :3]), np.asarray(T)[:3, 3]
