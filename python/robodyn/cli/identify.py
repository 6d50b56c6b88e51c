"""``robodyn identify ROBOT LOG``: base parameters by least squares from a log, validation,
plots; ``robodyn identify ROBOT --plan excitation``: an optimised excitation trajectory (CSV)."""
from __future__ import annotations

import argparse
import pathlib

import numpy as np

from ._common import add_robot_arg, robot_from_args
from .log import add_bag_args

_EPILOG = """\
examples:
  robodyn identify panda ../shared/data/panda-gaz2019 --cutoff 5 --out ident_out
        the real Panda log of Gaz et al. 2019 (a directory of their text files): identify on the first
        70 %, validate on the last 30 %, print the base parameters with sigma %, write plots
  robodyn identify puma560 log.csv --weighted --fraction 0.8
        a CSV log with columns t, q1..qn, [qd1..qdn], [qdd1..qddn], tau1..taun (or an .npz with arrays
        t, q, tau, [qd, qdd]); Gautier's weighted least squares
  robodyn identify panda run.mcap --topic /joint_states
        a ROS 2 bag (sensor_msgs/JointState: position, velocity, effort), joints matched by name; the
        log's rate, gaps, jitter and left-out messages are printed first (docs/ros.md)
  robodyn identify puma560 --plan excitation --harmonics 5 --wf 0.6 --csv excitation.csv
        an excitation trajectory (finite Fourier series, Swevers 1997) optimised for a low condition
        number within the joint limits, written as t, q, qd, qdd at --rate Hz

The log is low-pass filtered (zero-phase Butterworth, --cutoff Hz), qd and qdd are differentiated where
they are missing, the filter edges trimmed. Friction per joint: viscous Fv, Coulomb Fc, offset Fo
(--no-friction to leave them out); --armature adds the motor inertia; --friction-model sigmoid_lag
--position-terms is the model closest to the real Panda (docs/identification.md). Units: SI, radians.
"""


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "identify",
        help="dynamic-parameter identification from a log, or an excitation trajectory",
        description="Identify the base dynamic parameters of a robot from measured q, (qd, qdd,) tau by least "
                    "squares, validate on held-out samples, or plan an optimised excitation trajectory.",
        epilog=_EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_robot_arg(p)
    p.add_argument("log", nargs="?", help="log file (.csv, .npz, .parquet), a ROS 2 bag (.mcap, .db3, bag directory) "
                                          "or the directory of the Gaz et al. Panda log")
    p.add_argument("--plan", choices=["excitation"], help="plan an experiment instead of identifying")
    p.add_argument("--cutoff", type=float, default=5.0, metavar="HZ", help="low-pass cutoff in Hz (default 5; 0: no filter)")
    p.add_argument("--decimate", type=int, default=1, metavar="K", help="keep every K-th sample after filtering")
    p.add_argument("--fraction", type=float, default=0.7, help="share of the samples used to identify (the rest validates; default 0.7)")
    p.add_argument("--weighted", action="store_true", help="Gautier's weighted least squares (per-joint noise)")
    p.add_argument("--no-friction", action="store_true", help="no friction columns")
    p.add_argument("--armature", action="store_true", help="identify the armature (motor inertia) too")
    p.add_argument("--friction-model", choices=["linear", "sigmoid", "stribeck", "sigmoid_lag"], default="linear",
                   help="friction law per joint: linear (viscous + Coulomb + offset, default), sigmoid (Gaz et al. 2019, + viscous "
                        "and offset), stribeck, or sigmoid_lag (the sigmoid with a friction time lag tl, at qd - tl qdd), the "
                        "nonlinear ones by separable least squares")
    p.add_argument("--position-terms", type=int, nargs="?", const=1, default=0, metavar="H",
                   help="with a nonlinear --friction-model: a position-dependent torque per joint too, Pc cos(q) + Ps sin(q) "
                        "(H = 1, the default when given) up to cos(H q), sin(H q)")
    p.add_argument("--out", default="identify_out", metavar="DIR", help="directory for the plots (default identify_out)")
    p.add_argument("--no-plots", action="store_true", help="write no plots")
    p.add_argument("--harmonics", type=int, default=5, help="--plan excitation: harmonics per joint (default 5)")
    p.add_argument("--wf", type=float, default=0.15 * np.pi, help="--plan excitation: fundamental frequency in rad/s (default 0.15 pi)")
    p.add_argument("--maxiter", type=int, default=40, help="--plan excitation: optimiser iterations (default 40)")
    p.add_argument("--rate", type=float, default=100.0, help="--plan excitation: CSV sample rate in Hz (default 100)")
    p.add_argument("--csv", default="excitation.csv", metavar="PATH", help="--plan excitation: output CSV (default excitation.csv)")
    add_bag_args(p)
    p.set_defaults(func=run)


def _load(path: str, robot=None, args=None) -> dict:
    from ..identification import load_log, load_panda_log
    from .log import is_bag, load_bag

    pth = pathlib.Path(path)
    if is_bag(pth):
        return load_bag(pth, robot, args)
    if pth.is_dir():
        return load_panda_log(pth)
    return load_log(pth)


def _outdir(path: str) -> pathlib.Path:
    out = pathlib.Path(path)
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out {path}: exists and is not a directory")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ValueError(f"--out {path}: cannot create the directory ({e.strerror})") from None
    return out


def _check_columns(robot, log: dict, path: str) -> None:
    """The log has one column per joint of the robot in each of q, qd, qdd, tau (before any filtering)."""
    for key in ("q", "qd", "qdd", "tau"):
        a = log.get(key)
        if a is None:
            continue
        cols = np.asarray(a).shape[1] if np.ndim(a) == 2 else 1
        if cols != robot.dof:
            raise ValueError(f"{path}: the log has {cols} {key} columns ({key}1..{key}{cols}), {robot.name} has "
                             f"{robot.dof} joints; give the robot the log was recorded on")


def run(args) -> int:
    from .. import identification as ident

    robot = robot_from_args(args)
    friction = not args.no_friction
    if args.plan == "excitation":
        ex = ident.excitation(robot, harmonics=args.harmonics, wf=args.wf, friction=friction, armature=args.armature, maxiter=args.maxiter)
        try:
            path = ex.to_csv(args.csv, rate=args.rate)
        except OSError as e:
            raise ValueError(f"--csv {args.csv}: cannot write ({e.strerror})") from None
        print(f"{robot.name}: excitation of {args.harmonics} harmonics per joint, wf = {args.wf:.4g} rad/s, period {ex.period:.4g} s")
        print(f"condition number of the column-scaled base regressor: {ex.cond:.4g} ({ex.iterations} iterations)")
        print(f"wrote {path}")
        return 0
    if not args.log:
        raise ValueError("a LOG to identify from is needed (or --plan excitation)")
    if not 0.05 <= args.fraction <= 1.0:
        raise ValueError(f"--fraction must lie in [0.05, 1], got {args.fraction}")
    log = _load(args.log, robot, args)
    _check_columns(robot, log, args.log)
    d = ident.prepare(log["t"], log["q"], log["tau"], qd=log.get("qd"), qdd=log.get("qdd"),
                      cutoff_hz=args.cutoff or None, decimate=args.decimate)
    for line in d.report:
        print(f"prepare: {line}")
    a, b = d.split(args.fraction) if args.fraction < 1 else (d, None)
    model = args.friction_model if friction else "linear"
    res = ident.least_squares(robot, a.q, a.qd, a.qdd, a.tau, weighted=args.weighted, friction=friction, armature=args.armature,
                              friction_model=model, position_terms=args.position_terms)
    print(f"\n{robot.name}: {res.base.count} base parameters ({'WLS' if args.weighted else 'OLS'}, {len(a)} samples)")
    print(res.table())
    print(f"\ncondition number of the base regressor: {res.cond:.2f}")
    print("fit:        relative RMS per joint [%] " + " ".join(f"{100 * v:.2f}" for v in res.rel_rms) + f"   overall {100 * res.rel_error:.2f} % (rel_error, in %)")
    if b is not None and len(b):
        v = res.errors(b)
        row = lambda d: " ".join(f"{100 * x:.2f}" for x in d["rel_rms"]) + f"   overall {100 * d['rel_error']:.2f} % (rel_error, in %)"
        print(f"validation: relative RMS per joint [%] {row(v.reference)}   (reference: measured torques at {v.reference_hz:g} Hz, "
              f"independent of --cutoff; {v.samples} samples)")
        print(f"  against the fit's own filter ({'none' if v.fit_cutoff_hz is None else f'{v.fit_cutoff_hz:g} Hz'}): {row(v.fit_filter)}")
        print(f"  against the measured torques, unfiltered: {row(v.raw)}")
    if not args.no_plots:
        import matplotlib.pyplot as plt

        out = _outdir(args.out)
        figs = [("identify_fit.png", res.plot(a.q, a.qd, a.qdd, a.tau, t=a.t, title="identification data: measured vs predicted"))]
        if b is not None and len(b):
            figs.append(("identify_validation.png", res.plot(b.q, b.qd, b.qdd, b.tau, t=b.t, title="validation data: measured vs predicted")))
            figs.append(("identify_residuals.png", res.plot(b, kind="residuals")))
        for name, fig in figs:
            fig.savefig(out / name, dpi=110)
            plt.close(fig)
            print(f"wrote {out / name}")
    return 0
