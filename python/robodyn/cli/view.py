"""``robodyn view``: the interactive 3D viewer in the browser."""
from __future__ import annotations

import argparse
import time

from ._common import add_robot_arg, config_arg, load_robot

_HELP = """\
Open an interactive 3D view of a robot in your web browser (served on 127.0.0.1 only; the web
client ships with robodyn's viser dependency, so no internet is needed).

In the page:
  Joints     one slider per joint, within its limits: degrees for revolute joints (R),
             millimetres for prismatic joints (P); "Go to configuration" jumps to qz, qr, ...
  Target     tick "Drag the tool" and drag the gizmo: the inverse kinematics moves the arm
             (closed form with the chosen branch - shoulder/elbow/wrist - where the arm has one,
             numerical Levenberg-Marquardt otherwise)
  Readouts   q, the tool position [mm] and roll-pitch-yaw [deg], Yoshikawa's manipulability
             w = sqrt(det(J J^T)) and sigma_min(J), the distance to the nearest singularity
  Teach      record the current pose as a waypoint, go to / update / delete one, choose how the
             tool reaches it (ptp = joint interpolation, line / arc = continuous path) and the
             PTP profile (quintic, trapezoidal, or fastest: TOPP-RA within the joint speed,
             acceleration and torque limits), play the program (its duration with each profile
             is shown), save it to a .json file and load it back
  Playback   play/pause, speed and a time slider for whatever is playing
  Collision  the links' collision shapes on/off (a URDF's <collision> elements), obstacles
             (sphere or cube, size in mm) added and dragged with a gizmo, the closest pair drawn
             with its distance [mm], links in collision red; a played program that collides
             says when (t in s) and which pair
  Display    link frames, joint axes, ground grid, workspace samples, manipulability ellipsoid

examples:
  robodyn view puma560                        open the Puma 560 at qz (Ctrl-C to stop)
  robodyn view panda --q qr --open            start at qr and open the browser
  robodyn view ur5 --program taught.json --play
  robodyn view puma560 --export puma.html     a static page to e-mail (opens without Python)
  robodyn view robot.urdf                     a URDF, drawn with its visual meshes (STL/DAE/OBJ)
"""


def _view(args) -> int:
    from ..viewer import Program, Viewer

    robot = load_robot(args.model)
    q = config_arg(robot, args.q)
    prog = Program.load(args.program) if args.program else None
    if args.play and prog is None:
        raise ValueError("--play needs --program FILE")
    v = Viewer(robot, q, port=args.port, frames=args.frames, open_browser=args.open and not args.export)
    try:
        if prog is not None:
            v.load_program(prog)
        if args.export:
            anim = prog.motion(robot) if (prog is not None and len(prog) >= 2) else None
            path = v.to_html(args.export, animation=anim)
            print(f"wrote {path} (open it in a browser; no Python or network needed)")
            return 0
        print(f"robodyn viewer: {robot.name} at {v.url}  (Ctrl-C to stop)", flush=True)
        if args.play:
            v.play_program()
        deadline = None if args.seconds is None else time.monotonic() + args.seconds
        while deadline is None or time.monotonic() < deadline:
            time.sleep(0.2)
    except KeyboardInterrupt:
        pass
    finally:
        v.close()
    return 0


def register(sub) -> None:
    p = sub.add_parser("view", help="interactive 3D viewer in the browser (sliders, IK gizmo, teach and playback)",
                       description=_HELP, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_robot_arg(p)
    p.add_argument("--q", nargs="+", metavar="Q", help="start configuration: n values [rad, m] or a name (qz, qr, ...)")
    p.add_argument("--port", type=int, default=8080, help="port on 127.0.0.1 (default 8080; the next free one if taken)")
    p.add_argument("--frames", action="store_true", help="show every link frame")
    p.add_argument("--open", action="store_true", help="open the page in the default web browser")
    p.add_argument("--program", metavar="FILE", help="load a taught program (.json written by 'Save program')")
    p.add_argument("--play", action="store_true", help="play the loaded program once the page is up")
    p.add_argument("--export", metavar="FILE.html", help="write a static page (scene, and the program's motion) and exit")
    p.add_argument("--seconds", type=float, default=None, help="serve this long, then exit (default: until Ctrl-C)")
    p.set_defaults(func=_view)
