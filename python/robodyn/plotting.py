"""Matplotlib drawings of a robot for papers and slides: :func:`plot` (3D, links, joints, frames,
the wrist, scaled to the robot) and :func:`animate` (GIF or MP4).

The pieces come from the same description as the 3D viewer (:mod:`robodyn.viewer._geometry`):
links are the DH-style segments, revolute joints drums on their axes, prismatic joints a rail
with a sliding block, frames as red/green/blue x/y/z arrows. Nothing here calls
``matplotlib.use``: figures are made with ``pyplot`` on the user's backend.

>>> import matplotlib.pyplot as plt, robodyn as rd
>>> from robodyn.plotting import plot
>>> ax = plot(rd.models.puma560(), rd.models.puma560().qn, frames=True)
>>> ax.figure in map(plt.figure, plt.get_fignums())
True
>>> plt.close("all")
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .errors import ShapeError, as_floats

from .viewer._geometry import skeleton

__all__ = ["plot", "animate", "extent"]

_JOINT = "#eb8c28"
_RAIL = "#a0a0a0"


def _drum(ax, origin, axis, radius, height, color):
    # a closed cylinder on the joint axis, as a surface
    a = axis / np.linalg.norm(axis)
    u = np.cross(a, [1.0, 0.0, 0.0])
    if np.linalg.norm(u) < 1e-6:
        u = np.cross(a, [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(a, u)
    th = np.linspace(0, 2 * np.pi, 18)
    h = np.array([-0.5, 0.5]) * height
    ring = radius * (np.outer(np.cos(th), u) + np.outer(np.sin(th), v))
    X = origin + ring[None, :, :] + h[:, None, None] * a
    ax.plot_surface(X[..., 0], X[..., 1], X[..., 2], color=color, shade=True, linewidth=0, alpha=0.95)
    for k in (0, 1):
        ax.plot(*X[k].T, color="k", lw=0.4)


def _frame(ax, T, length, lw=1.2, label=None):
    for k, c in enumerate(("r", "g", "b")):
        ax.quiver(*T[:3, 3], *(length * T[:3, k]), color=c, lw=lw, arrow_length_ratio=0.25)
    if label:
        _frame_label(ax, T, length, label)


#: the zorder of frame labels: above every depth-sorted 3D artist (mplot3d numbers those from
#: the axis panes up, one per collection: a robot's drums, links and arrows stay below 1000)
LABEL_ZORDER = 1000


def _frame_label(ax, T, length, label):
    # off the origin along x + z, beyond the joint drum (radius 0.32 * length about the axis),
    # and drawn on top of the drums, never behind them
    ax.text(*(T[:3, 3] + 0.55 * length * (T[:3, 0] + T[:3, 2])), label, fontsize=7, zorder=LABEL_ZORDER,
            bbox=dict(boxstyle="round,pad=0.1", fc="white", ec="none", alpha=0.8))


def _frame_groups(frames, tol):
    """[(frame indices, first frame)] with the frames whose origins lie within ``tol`` of the
    group's first frame, in order.

    >>> T = np.tile(np.eye(4), (3, 1, 1)); T[2, 0, 3] = 1.0
    >>> [ks for ks, _ in _frame_groups(T, 0.1)]
    [[0, 1], [2]]
    """
    groups: list[tuple[list[int], np.ndarray]] = []
    for k, T in enumerate(frames):
        for ks, T0 in groups:
            if np.linalg.norm(T[:3, 3] - T0[:3, 3]) < tol:
                ks.append(k)
                break
        else:
            groups.append(([k], T))
    return groups


def _new_axes():
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(6, 6))
    return fig.add_subplot(projection="3d")


def extent(robot, samples: int = 256) -> np.ndarray:
    """(2, 3) lower and upper corner [m] of the box the robot's frames can occupy: link origins
    and the tool over random configurations within the limits (seeded, so repeatable), plus 5 %.

    >>> import robodyn as rd
    >>> from robodyn.plotting import extent
    >>> box = extent(rd.models.planar2r())  # the vertical 2R sweeps a 2 m disc in the x-z plane
    >>> box.shape, box.round(1)
    ((2, 3), array([[-2.2, -0.2, -2.2],
           [ 2.2,  0.2,  2.2]]))
    """
    Q = np.vstack([robot.configs["qz"], robot.random_q(samples, rng=np.random.default_rng(0))])
    F = np.asarray(robot.fk_all(Q), float)[:, :, :3, 3].reshape(-1, 3)
    P = np.vstack([F, np.asarray(robot.fk(Q), float)[:, :3, 3]])
    lo, hi = P.min(axis=0), P.max(axis=0)
    pad = 0.05 * float((hi - lo).max()) + 1e-3
    return np.stack([lo - pad, hi + pad])


def _few_ticks(ax, n: int = 5):
    """At most ``n`` ticks per 3D axis, so that the tick labels of a short axis do not run together."""
    from matplotlib.ticker import MaxNLocator

    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(n))


def _limits(ax, robot):
    # axes that hold every configuration of the robot, and no more, at equal scale
    box = extent(robot)
    for k, set_lim in enumerate((ax.set_xlim, ax.set_ylim, ax.set_zlim)):
        set_lim(box[0, k], box[1, k])
    ax.set_box_aspect(tuple(box[1] - box[0]))
    _few_ticks(ax)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")


def plot(robot, q=None, ax=None, color="C0", label=None, frames=False, joints=True, tool=True,
         limits=True):
    """Draw ``robot`` at ``q`` (default qz) on a 3D axes (new pyplot figure unless ``ax``).

    - links: the DH-style segments (offset along each joint axis, then the link length), width
      scaled to the robot; ``color`` and ``label`` (legend) apply to them;
    - ``joints``: revolute joints as drums on their axes, prismatic ones as a rail and a block;
    - ``frames``: every link frame (x y z red green blue); ``tool``: the tool frame;
    - ``limits``: fit the axes to the robot's reach (False keeps the axes' limits).

    Returns the axes (``ax.figure`` is the figure).

    >>> import matplotlib.pyplot as plt, robodyn as rd
    >>> from robodyn.plotting import plot
    >>> r = rd.models.puma560()
    >>> ax = plot(r, r.qr, color="C1", label="ready")
    >>> ax2 = plot(r, r.qz, ax=ax, label="zero", limits=False)  # a second pose on the same axes
    >>> ax2 is ax, ax.get_xlabel(), [t.get_text() for t in ax.legend().get_texts()]
    (True, 'x [m]', ['ready', 'zero'])
    >>> plt.close(ax.figure)
    """
    q = as_floats(robot.configs["qz"] if q is None else q, "q")
    if q.shape != (robot.dof,):
        raise ShapeError(f"plot: q: expected one configuration of {robot.dof} joint values, got shape {q.shape}")
    ax = _new_axes() if ax is None else ax
    sk = skeleton(robot, q)
    s = sk.scale
    first = True
    for p0, p1 in sk.segments:
        if np.linalg.norm(p1 - p0) < 1e-9:
            continue
        ax.plot(*np.stack([p0, p1]).T, "-", color=color, lw=5, solid_capstyle="round",
                label=label if first else None)
        first = False
    if joints:
        for j in sk.joints:
            if j.kind == "R":
                _drum(ax, j.origin, j.axis, 0.8 * s, 2.0 * s, _JOINT)
            else:
                ax.plot(*j.rail.T, "-", color=_RAIL, lw=7, alpha=0.8)
                ax.plot(*np.stack([j.origin - 1.2 * s * j.axis, j.origin + 1.2 * s * j.axis]).T, "-",
                        color="#78be5a", lw=12)
    B = sk.frames[0]
    _drum(ax, B[:3, 3] - 0.3 * s * B[:3, 2], B[:3, 2], 2.0 * s, 0.6 * s, "#50505a")
    if frames:
        for k, T in enumerate(sk.frames[:-1]):
            _frame(ax, T, 2.5 * s, lw=0.8)
        # one label per place: frames whose origins meet (a spherical wrist's {3}, {4}, {5}) share it
        for ks, T in _frame_groups(sk.frames[:-1], 1.5 * s):
            _frame_label(ax, T, 2.5 * s, "{" + ",".join(map(str, ks)) + "}")
    if tool:
        _frame(ax, sk.tool, 4.0 * s, lw=1.6, label="tool")
    if limits:
        _limits(ax, robot)
    return ax


def animate(robot, motion, path=None, fps: float = 20.0, frames=False, title=None):
    """Animate ``motion`` (anything with ``t`` (N,) and ``q`` (N, n): a Trajectory, a SimResult,
    a teach Motion) and save it to ``path`` (``.gif`` with Pillow, ``.mp4`` with ffmpeg).

    Returns the ``matplotlib.animation.FuncAnimation`` (its figure is a pyplot figure).

    >>> import pathlib, tempfile, matplotlib.pyplot as plt, robodyn as rd
    >>> from robodyn.plotting import animate
    >>> r = rd.models.planar2r()
    >>> tr = rd.trajectory.quintic(r.qz, r.qr, duration=0.4)  # rad over 0.4 s
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     anim = animate(r, tr, pathlib.Path(tmp) / "move.gif", fps=5)  # 3 frames
    ...     size = (pathlib.Path(tmp) / "move.gif").stat().st_size
    >>> type(anim).__name__, size > 0
    ('FuncAnimation', True)
    >>> plt.close("all")
    """
    import matplotlib.pyplot as plt
    from matplotlib import animation

    if path is not None and Path(path).suffix.lower() not in (".gif", ".mp4"):
        raise ValueError(f"animate: path must end in .gif or .mp4, got {Path(path).name!r}")
    t, Q = np.asarray(motion.t, float), np.asarray(motion.q, float)
    Q = Q.reshape(len(t), -1)
    if Q.shape[1] != robot.n:
        raise ValueError(f"animate: q must be (N, {robot.n}), got {Q.shape}")
    ts = np.arange(t[0], t[-1] + 0.5 / fps, 1.0 / fps)
    Qs = np.stack([np.interp(ts, t, Q[:, j]) for j in range(robot.n)], axis=1)
    ax = _new_axes()
    fig = ax.figure
    trail = np.array([robot.fk(qk)[:3, 3] for qk in Qs])

    def draw(k):
        ax.cla()
        plot(robot, Qs[k], ax=ax, frames=frames)
        ax.plot(*trail[: k + 1].T, "-", color="m", lw=1)
        ax.set_title(title or f"{robot.name}   t = {ts[k]:.2f} s", fontsize=9)
        return []

    anim = animation.FuncAnimation(fig, draw, frames=len(ts), interval=1000.0 / fps, blit=False)
    if path is not None:
        path = Path(path)
        if path.suffix.lower() == ".gif":
            writer = animation.PillowWriter(fps=fps)
        else:
            if not animation.writers.is_available("ffmpeg"):
                raise ValueError("animate: writing .mp4 needs ffmpeg on the PATH; write a .gif instead")
            writer = animation.FFMpegWriter(fps=fps)
        anim.save(str(path), writer=writer)
    return anim
