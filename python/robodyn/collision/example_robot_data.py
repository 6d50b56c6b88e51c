"""example-robot-data's Panda with its collision model: the robot the collision tests, benchmarks
and the avoidance example share (``pip install example-robot-data``, part of the ``test`` and
``bench`` extras).

- :func:`panda_description`: the ``panda_description`` folder (``urdf/``, ``srdf/``, ``meshes/``);
- :func:`load_panda`: ``panda_collision.urdf`` (39 spheres and cylinders) or, with ``meshes=True``,
  ``panda.urdf`` (STL meshes, used as their convex hulls), with ``panda.srdf``'s disabled pairs.

>>> from robodyn.collision.example_robot_data import load_panda
>>> robot = load_panda()
>>> len(robot.collision), len(robot.collision_pairs)
(39, 252)
"""
from __future__ import annotations

import sys
from pathlib import Path

from ..errors import ModelError

__all__ = ["panda_description", "load_panda"]


def panda_description() -> Path:
    """example-robot-data's ``robots/panda_description`` folder (its package is installed with
    cmeel under ``site-packages/cmeel.prefix/share``); ModelError when it is not installed"""
    for p in map(Path, sys.path):
        d = p / "cmeel.prefix" / "share" / "example-robot-data" / "robots" / "panda_description"
        if d.is_dir():
            return d
    raise ModelError("example-robot-data is not installed (pip install example-robot-data): "
                     "no cmeel.prefix/share/example-robot-data/robots/panda_description on sys.path")


def load_panda(meshes: bool = False, tip_link: str | None = None):
    """the Panda with ``panda.srdf``'s disabled pairs: its primitive collision model
    (``panda_collision.urdf``), or with ``meshes=True`` ``panda.urdf``'s STL meshes (read on first
    use of the collision model, each with a HullWarning: their convex hulls are used); ``tip_link``
    as for :meth:`Robot.from_urdf`"""
    from ..robot import Robot
    d = panda_description()
    urdf = d / "urdf" / ("panda.urdf" if meshes else "panda_collision.urdf")
    kw = {} if tip_link is None else {"tip_link": tip_link}
    return Robot.from_urdf(urdf, srdf=d / "srdf" / "panda.srdf", package_dirs=[d.parents[2]], **kw)
