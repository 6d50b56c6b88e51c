"""``robodyn traj``: plan a joint (PTP) or Cartesian (line) trajectory for a built-in model."""

from __future__ import annotations

import argparse
import sys

import numpy as np

EPILOG = """\
Vectors are n numbers separated by spaces (one per joint: rad for revolute, m for prismatic
joints), or a named configuration of the model (qz, qr, ...); comma lists (0.5,0.8,-0.4) are
accepted too.  Poses for --line are x y z roll pitch yaw (m, rad; R = Rz(yaw) Ry(pitch) Rx(roll)).
The planned motion is checked against the joint limits of the model: leaving them is an error
(exit 2) unless --no-limits is given.

examples:
  # quintic PTP on the Puma 560, 2 s, plot position/velocity/acceleration
  robodyn traj puma560 --ptp qz qr --profile quintic --duration 2 --plot ptp.png

  # minimum-time trapezoidal PTP with per-joint limits, all joints finishing together
  robodyn traj puma560 --ptp qz 0.5 0.8 -0.4 0 0.6 0 --profile trapezoid \\
      --vmax 1 1 1 2 2 2 --amax 2 --plot lspb.png

  # jerk-limited double-S, each joint as fast as it can (asynchronous), CSV output
  robodyn traj planar2r --ptp 0 0 1 -1 --profile double-s --vmax 1 --amax 2 --jmax 10 \\
      --sync none --csv ds.csv

  # straight line in Cartesian space, converted to joints by IK (seeded by the closed form,
  # inside the limits; --q0 chooses the seed)
  robodyn traj puma560 --line 0.45 -0.15 0.6 0 1.5708 0  0.45 0.15 0.55 0 1.5708 0 \\
      --vmax 0.2 --amax 0.5 --plot line.png

  # a 6-joint URDF robot, ending the chain at a chosen link
  robodyn traj arm.urdf --tip tool0 --ptp qz 0.5 0.5 -0.5 0 0 0 --duration 3

profiles: quintic (default), trapezoid (LSPB), cycloidal, quartic, cubic, harmonic, double-s.
timing: --duration, or the limits: --vmax/--amax/--jmax are per joint (rad/s, rad/s^2, rad/s^3;
m/s... for prismatic joints) for --ptp, and linear (m/s, m/s^2) for --line, with --wmax/--dwmax
the angular ones (rad/s, rad/s^2).  Without --duration and --vmax the speed limits stored in the
robot model are used, if it has any.
"""


def register(subparsers):
    """Add the ``traj`` subcommand to an argparse subparsers object."""
    from ._common import add_robot_arg

    p = subparsers.add_parser(
        "traj", help="plan a PTP or straight-line trajectory and plot / save it",
        description="Plan a joint-space point-to-point (--ptp) or Cartesian straight-line (--line) "
                    "trajectory for a robot, print a summary, and optionally plot "
                    "it or write it to CSV.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_robot_arg(p)
    what = p.add_mutually_exclusive_group(required=True)
    what.add_argument("--ptp", nargs="+", metavar="Q",
                      help="joint-space motion from Q0 to QF: two configuration names, or n + n numbers, or a mix")
    what.add_argument("--line", nargs="+", metavar="POSE",
                      help="Cartesian line POSE0 POSE1: 12 numbers (x y z roll pitch yaw twice) or two comma lists")
    what.add_argument("--waypoints", metavar="FILE",
                      help="joint waypoints, one configuration per line (CSV or spaces), for --time-optimal")
    topp = p.add_argument_group(
        "time-optimal motion along waypoints (TOPP-RA)",
        "The fastest motion along the C2 spline through the waypoints within --vmax, --amax and the model's "
        "torque limits scaled by --tau-scale (and the tool's linear speed within --tool-speed); --plot also writes "
        "the phase plane (NAME_phase.png).  With --blend D the path is straight lines in joint space between the "
        "waypoints, each corner cut by a parabolic blend that passes within D of it (Kunz & Stilman 2012), instead "
        "of the spline.  Examples: "
        "robodyn traj panda.urdf --waypoints w.csv --time-optimal --vmax 2 --amax 5 --tau-scale 0.8 --plot out.png; "
        "robodyn traj panda.urdf --waypoints w.csv --time-optimal --amax 5 --tool-speed 0.25 --blend 0.05")
    topp.add_argument("--time-optimal", action="store_true", help="time the path through --waypoints optimally")
    topp.add_argument("--tau-scale", type=float, metavar="F",
                      help="torque limits: F x the model's (URDF effort) limits (default: no torque limit)")
    topp.add_argument("--gridpoints", type=int, metavar="N", help="TOPP-RA grid size (default 100, more is finer)")
    topp.add_argument("--tool-speed", type=float, metavar="V",
                      help="limit the linear speed of the tool frame's origin (the robot's tool, or --tip) to V m/s, "
                           "e.g. 0.25 for work beside people")
    topp.add_argument("--blend", type=float, metavar="D",
                      help="straight joint-space lines between the waypoints, each corner blended within D of it "
                           "(joint-space distance: rad for revolute, m for prismatic joints), e.g. 0.05; default: "
                           "the C2 spline through the waypoints")
    p.add_argument("--profile", default="quintic",
                   choices=["quintic", "trapezoid", "trapezoidal", "lspb", "cycloidal", "quartic", "cubic",
                            "harmonic", "double-s", "double_s"],
                   help="motion law (default quintic; --line accepts quintic or trapezoid)")
    p.add_argument("--duration", type=float, help="duration in s (else minimum time from the limits)")
    p.add_argument("--vmax", nargs="+", help="velocity limit: one value or one per joint (linear m/s for --line)")
    p.add_argument("--amax", nargs="+", help="acceleration limit: one value or one per joint (linear m/s^2 for --line)")
    p.add_argument("--jmax", nargs="+", help="jerk limit for double-s: one value or one per joint")
    p.add_argument("--wmax", type=float, help="--line: angular speed limit, rad/s")
    p.add_argument("--dwmax", type=float, help="--line: angular acceleration limit, rad/s^2")
    p.add_argument("--sync", default="time", choices=["time", "phase", "none"],
                   help="PTP: finish together (time), same phases/straight joint line (phase), or each "
                        "joint as fast as it can (none); default time")
    p.add_argument("--q0", nargs="+", help="--line: IK seed configuration, n numbers or a name (default: a "
                                           "closed-form solution of the first pose inside the limits, else qz)")
    p.add_argument("--no-limits", action="store_true", help="plan even if the motion leaves the joint limits")
    p.add_argument("--rate", type=float, help="sample rate in Hz for CSV/plots (default 201 samples)")
    p.add_argument("--plot", metavar="PNG", help="save a plot of q, qd, qdd (and the tool path for --line)")
    p.add_argument("--csv", metavar="CSV", help="write t, q, qd, qdd columns")
    p.add_argument("--ros-bag", metavar="OUT.mcap", help="write a ROS 2 bag: the trajectory_msgs/JointTrajectory on "
                                                         "/arm_controller/joint_trajectory (points at the samples) and the "
                                                         "reference as sensor_msgs/JointState on /reference/joint_states")
    p.set_defaults(func=run)
    return p


def _numbers(tokens):
    """Split tokens into words: comma lists and brackets become separate numbers."""
    out = []
    for tok in tokens:
        out += [x for x in tok.replace("[", " ").replace("]", " ").replace("(", " ").replace(")", " ")
                .replace(",", " ").split() if x]
    return out


def _float(x, flag):
    try:
        v = float(x)
    except ValueError:
        raise ValueError(f"{flag}: expected a number, got {x!r}") from None
    return v


def _configs(tokens, robot, flag, count):
    """``count`` joint vectors from tokens: names of configurations or n numbers each."""
    configs = getattr(robot, "configs", {}) or {}
    n, out, words = robot.dof, [], _numbers(tokens)
    k = 0
    while k < len(words):
        w = words[k]
        if w in configs:
            out.append(np.asarray(configs[w], dtype=float))
            k += 1
            continue
        try:
            float(w)
        except ValueError:
            raise ValueError(f"{flag}: {w!r} is neither a number nor a configuration of {robot.name} "
                             f"(it has: {', '.join(configs) or 'none'})") from None
        chunk = words[k:k + n]
        if len(chunk) < n or any(c in configs for c in chunk):
            got = len([c for c in chunk if c not in configs])
            raise ValueError(f"{flag}: expected {count} configuration(s), each {n} numbers or a name "
                             f"({', '.join(configs) or 'none'}); got {got} number(s) for configuration "
                             f"{len(out) + 1}: {' '.join(chunk)}")
        try:
            out.append(np.array([float(c) for c in chunk]))
        except ValueError:
            raise ValueError(f"{flag}: expected {n} numbers or a configuration name "
                             f"({', '.join(configs) or 'none'}), got {' '.join(chunk)!r}") from None
        k += n
    if len(out) != count:
        raise ValueError(f"{flag}: expected {count} configuration(s) for {robot.name} ({n} joints), got {len(out)}")
    return out


def _limit(tokens, flag, n=None):
    if tokens is None:
        return None
    vals = [_float(x, flag) for x in _numbers(tokens)]
    if n is not None and len(vals) not in (1, n):
        raise ValueError(f"{flag}: expected one value or {n} (one per joint), got {len(vals)}")
    return vals[0] if len(vals) == 1 else np.array(vals)


def _poses(tokens):
    import robodyn.trajectory as rt

    vals = [_float(x, "--line") for x in _numbers(tokens)]
    if len(vals) != 12:
        raise ValueError(f"--line: expected two poses x y z roll pitch yaw (12 numbers), got {len(vals)} values")
    return [rt.pose_xyzrpy(*vals[:6]), rt.pose_xyzrpy(*vals[6:])]


def _model_vmax(robot):
    """The joint speed limits stored in the model, or None when it has none."""
    v = robot.vmax
    return v if np.all(np.isfinite(v)) and np.all(v > 0) else None


def _line_seed(robot, T0, T1):
    """A seed for the line's IK: of the closed-form solutions of the first pose inside the limits,
    the one nearest to a solution of the last pose (same branch at both ends), else a named
    configuration inside the limits, else qz."""
    configs = getattr(robot, "configs", {}) or {}
    ref = np.asarray(configs.get("qr", configs.get("qz", np.zeros(robot.dof))), dtype=float)
    try:
        s0 = np.asarray(list(robot.ik_analytic(T0, q_near=ref, within_limits=True)), dtype=float)
        s1 = np.asarray(list(robot.ik_analytic(T1, q_near=ref, within_limits=True)), dtype=float)
        if len(s0) and len(s1):
            gap = np.linalg.norm(s0[:, None, :] - s1[None, :, :], axis=-1).min(axis=1)
            return s0[int(np.argmin(gap))]
        if len(s0):
            return s0[0]
    except Exception:  # noqa: BLE001 - no closed form for this arm: fall back to the configurations
        pass
    for name in ("qn", "qr", "qz"):
        if name in configs and robot.within_limits(configs[name]):
            return np.asarray(configs[name], dtype=float)
    return ref


def run(args) -> int:
    """Handler of ``robodyn traj``; returns the exit status."""
    from ._common import fmt_values, joint_units, robot_from_args

    try:
        return _run(args, robot_from_args(args), fmt_values, joint_units)
    except (ValueError, OSError) as exc:
        from . import _one_line

        print(f"robodyn traj: error: {_flags(_one_line(exc))}", file=sys.stderr)
        return 2


def _flags(text: str) -> str:
    """Name the command's flags instead of the trajectory functions' parameters.

    >>> _flags("ptp-quintic: vmax must be > 0, got [-1.0]")
    'ptp-quintic: --vmax must be > 0, got [-1.0]'
    """
    import re

    text = re.sub(r"(?<!-)\b(vmax|amax|jmax|wmax|dwmax)\b(?= must| is required|=| and |, | or |\))", r"--\1", text)
    text = re.sub(r"(?<!-)\bduration\b(?= must| is required| \d)", "--duration", text)
    return text.replace("(vmax, amax)", "(--vmax, --amax)")


def _plan(args, robot, profile):
    """The planned joint trajectory and, for --line, the Cartesian path."""
    import robodyn.trajectory as rt

    n = robot.dof
    vmax, amax, jmax = (_limit(getattr(args, k), f"--{k}", n) for k in ("vmax", "amax", "jmax"))
    if args.waypoints:
        return _time_optimal(args, robot, vmax, amax), None
    if args.ptp:
        q0, qf = _configs(args.ptp, robot, "--ptp", 2)
        sync = {"time": True, "phase": "phase", "none": False}[args.sync]
        if args.duration is None and vmax is None and amax is None:
            vmax = _model_vmax(robot)
            if vmax is None:
                raise ValueError(f"give --duration, or the limits --vmax and --amax: {robot.name} has no joint "
                                 "speed limits in its model to time the motion from")
        if profile == "double_s" and (vmax is None or amax is None or jmax is None):
            raise ValueError("--profile double-s needs --vmax, --amax and --jmax")
        if profile in ("trapezoidal", "quartic") and args.duration is None and (vmax is None or amax is None):
            raise ValueError(f"--profile {args.profile} without --duration needs both --vmax and --amax")
        if args.duration is not None and vmax is None and amax is None:
            return getattr(rt, profile)(q0, qf, args.duration), None
        return rt.ptp(q0, qf, vmax, amax, sync=sync, profile=profile, jmax=jmax, duration=args.duration), None
    Ta, Tb = _poses(args.line)
    if profile not in ("quintic", "trapezoidal"):
        raise ValueError(f"--line supports --profile quintic or trapezoid, got {args.profile}")
    vmax, amax = _limit(args.vmax, "--vmax", 1), _limit(args.amax, "--amax", 1)
    path = rt.line(Ta, Tb, vmax=vmax, amax=amax, wmax=args.wmax, dwmax=args.dwmax,
                   duration=args.duration, law=profile)
    if args.rate:
        path = path.sample(args.rate)
    seed = _configs(args.q0, robot, "--q0", 1)[0] if args.q0 else _line_seed(robot, Ta, Tb)
    mask = None if n >= 6 else [1, 1, 0, 0, 0, 0] if n == 2 else [1, 1, 0, 0, 0, 1]
    return rt.cartesian_to_joint(robot, path, seed, mask=mask, check=True), path


def _time_optimal(args, robot, vmax, amax):
    """--waypoints FILE --time-optimal: TOPP-RA along the spline through the waypoints"""
    import robodyn.trajectory as rt

    if not args.time_optimal:
        raise ValueError("--waypoints needs --time-optimal (the fastest motion along them)")
    for flag, v, what in (("--tool-speed", args.tool_speed, "speed > 0 m/s"), ("--blend", args.blend, "distance > 0")):
        if v is not None and not (np.isfinite(v) and v > 0):
            raise ValueError(f"{flag}: expected a finite {what}, got {v:g}")
    text = __import__("pathlib").Path(args.waypoints).read_text()
    w = np.array([[float(x) for x in line.replace(",", " ").split()] for line in text.splitlines()
                  if line.strip() and not line.lstrip().startswith("#")])
    if w.ndim != 2 or w.shape[1] != robot.dof or len(w) < 2:
        raise ValueError(f"--waypoints {args.waypoints}: expected at least 2 lines of {robot.dof} numbers, got shape {w.shape}")
    tau = None
    if args.tau_scale is not None:
        if not args.tau_scale > 0:
            raise ValueError(f"--tau-scale must be > 0, got {args.tau_scale}")
        tmax = robot.taumax
        if not np.all(np.isfinite(tmax)):
            raise ValueError(f"--tau-scale: {robot.name} has no torque limits in its model (URDF <limit effort=...>)")
        tau = args.tau_scale * tmax
    if vmax is None and amax is None and tau is None and args.tool_speed is None:
        vmax = _model_vmax(robot)
        if vmax is None:
            raise ValueError("--time-optimal needs --vmax, --amax, --tau-scale or --tool-speed")
    return rt.time_optimal(w, robot, vlim=vmax, alim=amax, tau_limits=tau, gridpoints=args.gridpoints,
                           dt=1.0 / args.rate if args.rate else None, tool_speed=args.tool_speed, blend=args.blend)


def _run(args, robot, fmt_values, joint_units) -> int:
    import robodyn.trajectory as rt

    profile = {"trapezoid": "trapezoidal", "lspb": "trapezoidal", "double-s": "double_s"}.get(
        args.profile, args.profile)
    for flag, out in (("--plot", args.plot), ("--csv", args.csv), ("--ros-bag", args.ros_bag)):
        # fail before planning when an output cannot be written
        if out is not None and not __import__("pathlib").Path(out).resolve().parent.is_dir():
            raise ValueError(f"{flag}: no such folder for {out!r}")
    if not args.waypoints:
        for flag, v in (("--tool-speed", args.tool_speed), ("--blend", args.blend), ("--tau-scale", args.tau_scale)):
            if v is not None:
                raise ValueError(f"{flag} belongs to --waypoints FILE --time-optimal (the fastest motion along "
                                 "waypoints)")
    traj, path = _plan(args, robot, profile)
    if args.rate and path is None:
        traj = traj.sample(args.rate)
    # the joint limits of the model
    off = [v for v in rt.check_limits(traj, qlim=robot.qlim)]
    if off and not args.no_limits:
        deg = ["R" == t for t in robot.joint_types]
        def show(v):  # noqa: E306 - a limit violation in degrees for revolute joints
            if deg[v.joint]:
                return (f"q{v.joint + 1} = {np.degrees(v.value):.1f} deg outside "
                        f"[{np.degrees(robot.qlim[0, v.joint]):.0f}, {np.degrees(robot.qlim[1, v.joint]):.0f}] deg "
                        f"at t = {v.time:.3g} s")
            return (f"q{v.joint + 1} = {v.value:.4g} m outside [{robot.qlim[0, v.joint]:.4g}, "
                    f"{robot.qlim[1, v.joint]:.4g}] m at t = {v.time:.3g} s")
        raise ValueError("the motion leaves the joint limits of " + robot.name + ": "
                         + "; ".join(show(v) for v in off) + " (pass --no-limits to plan it anyway)")

    # summary: duration, peak joint rates, end configuration
    t = np.linspace(0, traj.duration, 2001) if traj.duration > 0 else np.zeros(1)
    q, qd, qdd = (np.reshape(a, (len(t), traj.n)) for a in traj.evaluate(t))
    kind = f"line ({profile})" if path is not None else f"ptp {profile} (sync={args.sync})"
    if args.waypoints:
        kind = f"time-optimal along {args.waypoints}"
        if args.blend is not None:
            kind += f" (corners blended within {args.blend:g})"
    print(f"{robot.name}: {kind}, duration {traj.duration:.4f} s, {len(traj.t)} samples")
    print(f"  peak |qd| : {fmt_values(np.abs(qd).max(0), joint_units(robot, 1))}")
    print(f"  peak |qdd|: {fmt_values(np.abs(qdd).max(0), joint_units(robot, 2))}")
    print(f"  q(end)    : {fmt_values(q[-1], joint_units(robot, 0))}")
    if args.waypoints and args.tool_speed is not None:
        print(f"  peak tool speed: {traj.tool_speed(t).max():.4g} m/s (limit {args.tool_speed:g} m/s)")
    for v in off:
        print(f"  outside the joint limits (--no-limits): {v}")
    for v in traj.info.get("violations", []) or []:
        print(f"  limit violation: {v}")
    if args.csv:
        print(f"wrote {traj.to_csv(args.csv)}")
    if args.ros_bag:
        print(f"wrote {traj.to_ros(args.ros_bag, joint_names=robot.joint_names, state_topic='/reference/joint_states')}")
    if args.plot:
        limits = {"q": robot.qlim}
        if path is None:
            limits.update(qd=_limit(args.vmax, "--vmax", robot.dof), qdd=_limit(args.amax, "--amax", robot.dof))
        import matplotlib.pyplot as plt

        fig = traj.plot(limits=limits, path=args.plot, title=f"{robot.name}: {kind}",
                        joint_types=robot.joint_types)
        plt.close(fig)
        print(f"wrote {args.plot}")
        if args.waypoints:
            import pathlib
            p = pathlib.Path(args.plot)
            phase = p.with_name(p.stem + "_phase" + p.suffix)
            plt.close(traj.plot_phase(phase))
            print(f"wrote {phase}")
        if path is not None:
            import pathlib
            p = pathlib.Path(args.plot)
            tool = p.with_name(p.stem + "_path" + p.suffix)
            plt.close(path.plot(tool, title=f"{robot.name}: tool path"))
            print(f"wrote {tool}")
    return 0


def main(argv=None) -> int:  # pragma: no cover - convenience for `python -m robodyn.cli.traj`
    parser = argparse.ArgumentParser(prog="robodyn")
    register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
