"""Write example-robot-data's Panda collision model (panda_collision.urdf, panda.srdf's pairs),
200 random configurations and robodyn's answer at the first one to a text file, for the Rust
breakdown of where the all-pair distances go:

    python benches/collision_dump.py /tmp/panda_collision.txt
    cargo run --release -p robodyn --example collision_breakdown -- /tmp/panda_collision.txt
"""
from __future__ import annotations

import sys

import numpy as np

from robodyn.collision.example_robot_data import load_panda, panda_description


def main(path: str) -> None:
    robot = load_panda()
    core, _ = robot.collision._with(None)
    qs = np.random.default_rng(0).uniform(-1, 1, (200, 9)) * 0.8
    qs[:, 7:] = 0.02
    num = lambda v: " ".join(repr(float(x)) for x in v)  # noqa: E731
    with open(path, "w") as f:
        # the URDF (the Rust side builds the same Model), then sizes
        f.write(str(panda_description() / "urdf" / "panda_collision.urdf") + "\n")
        f.write(f"{len(core.shapes)} {len(core.pairs)} {len(qs)} {qs.shape[1]}\n")
        # objects: kind, body (-1: none), sizes, placement (16, row-major)
        for s, b, pl in zip(core.shapes, core.bodies, core.placements):
            f.write(f"{s[0]} {-1 if b is None else b} {num(s[1])} {num(pl)}\n")
        f.writelines(f"{a} {b}\n" for a, b in core.pairs)
        f.writelines(num(q) + "\n" for q in qs)
        # robodyn's (P, 10) answer at the first configuration
        f.writelines(num(row) + "\n" for row in core.distances(robot, qs[0]))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "/tmp/panda_collision.txt")
