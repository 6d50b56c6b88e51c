"""Closed-loop simulation: :func:`simulate`, :func:`simulate_batch` and :class:`SimResult`.

The loop (controller, integrator, plant) runs in Rust with the GIL released for the built-in
controllers; a Python callable ``controller(t, q, qd, ref) -> tau`` (``ref = (q_d, qd_d,
qdd_d)``) runs in the same Rust loop, called back at each evaluation.
"""
from __future__ import annotations

import csv
import warnings
from pathlib import Path

import numpy as np

from ..errors import as_floats

from .. import _core
from ._common import ClearanceWarning, ControlError, number, units, vector
from .controllers import Controller, ResolvedAcceleration


def _core_call(fn, *args):
    """Call the core; its ValueErrors become ControlError (a Python controller's own errors pass)."""
    try:
        return fn(*args)
    except ControlError:
        raise
    except ValueError as e:
        raise ControlError(str(e)) from None


#: bounds on the work of one simulation: steps dt, a step's substeps, a held control sample, a delay
MIN_DT, MAX_STEPS, MAX_SUBSTEPS, MAX_HOLD, MAX_DELAY = 1e-9, 10 ** 7, 1000, 10 ** 6, 10 ** 6


def _check_robot(robot, what):
    # a robodyn Robot (anything else has no model to simulate)
    if not hasattr(robot, "dof") or not hasattr(robot, "_desc"):
        raise ControlError(f"{what}: expected a robodyn Robot, got {type(robot).__name__}")


def _steps(t_final, dt) -> int:
    dt = number(dt, "simulate: dt", low=MIN_DT, high=1e3, unit="s")
    t_final = number(t_final, "simulate: t_final", low=0.0, high=MAX_STEPS * dt, unit="s")
    if t_final / dt > MAX_STEPS + 0.5:
        raise ControlError(f"simulate: t_final / dt must be at most {MAX_STEPS} steps, got {t_final / dt:.6g}")
    steps = int(round(t_final / dt))
    if abs(steps * dt - t_final) > 1e-9 * max(1.0, t_final):
        raise ControlError(f"simulate: t_final = {t_final} s is not a whole number of steps dt = {dt} s")
    return steps


def sample_reference(reference, n: int, dt: float, steps: int, q0) -> dict:
    """The joint reference sampled at half steps k dt / 2 (the RK4 stage times), as the core's
    dictionary. ``reference``: None (hold q0), a set-point (n,), a trajectory with
    ``evaluate(t)``, a callable ``t -> (q, qd, qdd)``, or a tuple of arrays ``(t, q, qd, qdd)``
    (any sample times, interpolated by cubic Hermite).

    >>> import robodyn as rd
    >>> ref = rd.trajectory.quintic([0.0, 0.0], [0.8, -0.5], duration=1.0)
    >>> s = rd.control.sample_reference(ref, 2, 0.01, 100, [0.0, 0.0])  # 100 steps of 10 ms
    >>> s["h"], s["q"].shape, s["q"][-1]  # 2 x 100 + 1 samples, 5 ms apart
    (0.005, (201, 2), array([ 0.8, -0.5]))
    """
    h = dt / 2
    ts = np.arange(2 * steps + 1) * h
    if reference is None:
        reference = q0
    if hasattr(reference, "evaluate"):
        # a trajectory; after its end it rests at its last position
        q, qd, qdd = reference.evaluate(np.minimum(ts, float(reference.duration)))
        qd, qdd = (np.array(x, dtype=float).reshape(len(ts), n) for x in (qd, qdd))
        after = ts > float(reference.duration)
        qd[after], qdd[after] = 0.0, 0.0
        return {"h": h, "q": np.asarray(q, float).reshape(len(ts), n), "qd": qd, "qdd": qdd}
    if callable(reference):
        # a vectorised law answers all the sample times at once; otherwise one call per sample
        try:
            with np.errstate(all="ignore"):
                vec = [as_floats(x, "x") for x in reference(ts)]
            if len(vec) == 3 and all(x.shape == (len(ts), n) for x in vec):
                return {"h": h, "q": vec[0], "qd": vec[1], "qdd": vec[2]}
        except Exception:  # noqa: BLE001 - a scalar-only law: sampled one time at a time below
            pass
        try:
            vals = [reference(t) for t in ts]
            q, qd, qdd = (np.array([v[i] for v in vals], dtype=float).reshape(len(ts), n) for i in range(3))
        except (ValueError, TypeError, IndexError):
            raise ControlError(f"reference: the callable must return (q, qd, qdd), each of {n} values") from None
        return {"h": h, "q": q, "qd": qd, "qdd": qdd}
    if isinstance(reference, tuple) and len(reference) == 4:
        from scipy.interpolate import CubicHermiteSpline

        t, q, qd, qdd = (as_floats(x, "x") for x in reference)
        if t.ndim != 1 or q.shape != (len(t), n) or qd.shape != q.shape or qdd.shape != q.shape:
            raise ControlError(f"reference (t, q, qd, qdd): expected t (N,) and three ({len(t)}, {n}) arrays, got "
                               f"{t.shape}, {q.shape}, {qd.shape}, {qdd.shape}")
        if len(t) < 2 or np.any(np.diff(t) <= 0):
            raise ControlError("reference (t, q, qd, qdd): t must increase, with at least 2 samples")
        tc = np.clip(ts, t[0], t[-1])
        qs = CubicHermiteSpline(t, q, qd)(tc)
        qds = CubicHermiteSpline(t, qd, qdd)(tc)
        qdds = np.array([np.interp(tc, t, qdd[:, j]) for j in range(n)]).T
        return {"h": h, "q": qs, "qd": qds, "qdd": qdds}
    q = vector(reference, n, "reference set-point")
    return {"h": 1.0, "q": q, "qd": np.zeros(n), "qdd": np.zeros(n)}


def _signal(value, n, dt, steps, name):
    """A disturbance: (n,) constant, a callable t -> (n,) or an array (steps + 1, n) at dt."""
    if value is None:
        return None, None
    if callable(value):
        h = dt / 2
        arr = np.array([np.asarray(value(k * h), float).reshape(n) for k in range(2 * steps + 1)])
        return arr, h
    a = as_floats(value, "value")
    if a.shape == (n,):
        return a[None, :], 1.0
    if a.shape == (steps + 1, n):
        return a, dt
    raise ControlError(f"{name}: expected ({n},), ({steps + 1}, {n}) samples at dt or a callable t -> ({n},), got shape {a.shape}")


def _setup(robot, dt, steps, method, control_dt, substeps, tau_max, friction, noise, seed, quantization, delay,
           disturbance, gravity, max_velocity) -> dict:
    n = robot.dof
    m = str(method).lower()
    if m not in ("rk4", "euler", "semi-implicit", "explicit"):
        raise ControlError(f"simulate: method must be 'rk4', 'semi-implicit' (alias 'euler') or 'explicit', got {method!r}")
    if control_dt is None:
        hold = 0
    else:
        control_dt = number(control_dt, "simulate: control_dt", low=dt, high=MAX_HOLD * dt, unit="s")
        r = control_dt / dt
        hold = int(round(r))
        if not (hold >= 1 and abs(r - hold) < 1e-9 * max(1.0, r)):
            raise ControlError(f"simulate: control_dt = {control_dt} s must be a whole multiple of dt = {dt} s")
    substeps = number(substeps, "simulate: substeps", low=1, high=MAX_SUBSTEPS, integer=True)
    delay = number(delay, "simulate: delay (samples)", low=0, high=MAX_DELAY, integer=True)
    seed = number(seed, "simulate: seed", low=0, high=2 ** 64 - 1, integer=True)
    if delay and hold == 0:
        raise ControlError("simulate: a measurement delay needs a sampled controller: give control_dt")
    s = {"dt": float(dt), "steps": steps, "substeps": int(substeps), "method": m, "hold": hold, "delay": int(delay),
         "seed": int(seed), "max_velocity": float(max_velocity), "friction": False}
    if gravity is not None:
        s["gravity"] = vector(gravity, 3, "gravity")
    if tau_max is not None:
        s["tau_max"] = vector(tau_max, n, "tau_max", positive=True)
    if friction is True:
        s["friction"] = True
    elif isinstance(friction, dict):
        unknown = set(friction) - {"viscous", "coulomb"}
        if unknown:
            raise ControlError(f"friction: keys are 'viscous' and 'coulomb', got {sorted(unknown)}")
        for key in ("viscous", "coulomb"):
            if key in friction:
                s[key] = vector(friction[key], n, f"friction {key}", nonneg=True)
    elif friction not in (False, None):
        raise ControlError(f"friction: expected False, True (the plant's own) or {{'viscous': ..., 'coulomb': ...}}, got {friction!r}")
    if noise is not None:
        nd = noise if isinstance(noise, dict) else {"q": noise}
        unknown = set(nd) - {"q", "qd"}
        if unknown:
            raise ControlError(f"noise: keys are 'q' and 'qd' (standard deviations), got {sorted(unknown)}")
        for key in ("q", "qd"):
            if key in nd:
                s[f"noise_{key}"] = vector(nd[key], n, f"noise {key}", nonneg=True)
    if quantization is not None:
        s["quantum"] = vector(quantization, n, "quantization", nonneg=True)
    d, h = _signal(disturbance, n, dt, steps, "disturbance")
    if d is not None:
        s["disturbance"], s["disturbance_h"] = d, h
    return s


def _law(controller, model, dt, steps):
    if isinstance(controller, ResolvedAcceleration):
        return controller.law(model, dt=dt, steps=steps)
    return controller.law(model)


def simulate(robot, controller, reference=None, t_final: float = 1.0, dt: float = 1e-3, q0=None, qd0=None, plant=None,
             method: str = "rk4", *, control_dt=None, substeps: int = 1, tau_max=None, friction=False, noise=None,
             seed: int = 0, quantization=None, delay: int = 0, disturbance=None, gravity=None,
             max_velocity: float = 1e4) -> "SimResult":
    """Simulate ``controller`` on ``plant`` (default: ``robot`` itself, the exact model) for
    ``t_final`` seconds from (q0, qd0), recording every ``dt``.

    - ``robot``: the controller's model (a controller built with its own model uses that one).
    - ``controller``: a :mod:`robodyn.control` controller or a callable
      ``controller(t, q, qd, (q_d, qd_d, qdd_d)) -> tau``: q and qd are new arrays at each
      call (it may keep them); the reference arrays are read-only, one tuple shared by the
      calls at the same reference time (copy them to modify); tau as (n,) values.
    - ``reference``: a set-point (n,), a trajectory (``robodyn.trajectory``, at rest at its last
      position after its end), a callable
      ``t -> (q, qd, qdd)``, ``(t, q, qd, qdd)`` arrays, or None (hold q0).
    - ``method``: plant integrator ``"rk4"``, ``"semi-implicit"`` (alias ``"euler"``) or
      ``"explicit"`` Euler, at dt / ``substeps``.
    - ``control_dt``: the controller's sample period (a multiple of dt), its torque held between
      samples; None evaluates it at every integrator stage (continuous control).
    - realism: ``tau_max`` (n,) saturation; ``friction`` True (the plant's own coefficients) or
      ``{"viscous": (n,), "coulomb": (n,)}`` in the plant only; ``noise`` sigma of q, or
      ``{"q": .., "qd": ..}``, with ``seed``; ``quantization`` encoder resolution [rad or m];
      ``delay`` in controller samples; ``disturbance`` tau_d: (n,), callable t -> (n,) or
      (K+1, n) samples.

    A diverging run raises :class:`ControlError` naming the time and joint (never NaNs).

    >>> import numpy as np, robodyn as rd
    >>> r = rd.models.planar2r()
    >>> res = rd.simulate(r, rd.control.ComputedTorque(r, kp=100, kd=20), [0.4, -0.3], t_final=2.0)
    >>> res.q.shape, bool(res.rms_error.max() < 0.2), bool(np.abs(res.error[-1]).max() < 1e-5)
    ((2001, 2), True, True)
    """
    _check_robot(robot, "simulate: robot")
    n = robot.dof
    if plant is None:
        plant = robot
    if plant.dof != n:
        raise ControlError(f"simulate: the plant has {plant.dof} joints, the controller's model {n}")
    steps = _steps(t_final, dt)
    q0 = robot.configs.get("qz", np.zeros(n)) if q0 is None else vector(q0, n, "q0")
    qd0 = np.zeros(n) if qd0 is None else vector(qd0, n, "qd0")
    setup = _setup(plant, dt, steps, method, control_dt, substeps, tau_max, friction, noise, seed, quantization, delay,
                   disturbance, gravity, max_velocity)
    ref = sample_reference(reference, n, dt, steps, q0)
    _check_ref(ref, n)
    if isinstance(controller, Controller):
        model = controller.model if controller.model is not None else robot
        law, label = _law(controller, model, dt, steps), controller.label
    elif callable(controller):
        model, law, label = None, controller, getattr(controller, "__name__", "callable")
    else:
        raise ControlError(f"simulate: controller must be a robodyn.control controller or a callable (t, q, qd, ref) -> tau, got {type(controller).__name__}")
    out = _core_call(_core._control_simulate, plant, model, law, ref, setup, {"q0": q0, "qd0": qd0})
    return SimResult(out, plant, controller, label, dt, model=robot)


def _check_ref(ref, n):
    for k in ("q", "qd", "qdd"):
        a = np.asarray(ref[k])
        if a.shape[-1] != n or not np.all(np.isfinite(a)):
            raise ControlError(f"reference {k}: expected {n} finite values per sample, got shape {a.shape}")


def simulate_batch(robot, controller, reference=None, t_final: float = 1.0, dt: float = 1e-3, *, q0=None, qd0=None,
                   plants=None, controllers=None, threads: int = 0, raise_on_error: bool = True, **options) -> list:
    """Many closed-loop runs in parallel in Rust (GIL released): one per row of ``q0`` / ``qd0``
    ((N, n)), per plant of ``plants`` (parameter perturbations), or per controller of
    ``controllers`` (gains); lists of length 1 are broadcast. ``threads`` (0: all cores).
    Returns a list of :class:`SimResult` (or, with ``raise_on_error=False``, the error message
    of a diverging run in its place). Options as :func:`simulate` (built-in controllers only).

    >>> import numpy as np, robodyn as rd
    >>> r = rd.models.planar2r()
    >>> runs = rd.simulate_batch(r, rd.control.ComputedTorque(r), [0.3, 0.1], t_final=1.0, q0=np.random.default_rng(0).normal(size=(8, 2)))
    >>> len(runs), bool(max(abs(x.error[-1]).max() for x in runs) < 1e-2)
    (8, True)
    """
    _check_robot(robot, "simulate_batch: robot")
    n = robot.dof
    steps = _steps(t_final, dt)
    q0s = np.atleast_2d(robot.configs.get("qz", np.zeros(n)) if q0 is None else np.asarray(q0, float))
    qd0s = np.atleast_2d(np.zeros(n) if qd0 is None else np.asarray(qd0, float))
    plants = [robot] if plants is None else list(plants)
    ctrls = [controller] if controllers is None else list(controllers)
    sizes = {len(x) for x in (q0s, qd0s, plants, ctrls) if len(x) != 1}
    if len(sizes) > 1:
        raise ControlError(f"simulate_batch: q0, qd0, plants and controllers must have 1 or the same number of entries, got {sorted(sizes)}")
    N = sizes.pop() if sizes else 1
    pick = lambda xs, i: xs[0] if len(xs) == 1 else xs[i]  # noqa: E731
    ref = sample_reference(reference, n, dt, steps, q0s[0])
    _check_ref(ref, n)
    runs, laws = [], {}
    for i in range(N):
        c = pick(ctrls, i)
        if not isinstance(c, Controller):
            raise ControlError("simulate_batch: built-in controllers only (a Python callable cannot run in parallel); use simulate")
        model = c.model if c.model is not None else robot
        # one law dictionary per controller object (the core builds each law once from it)
        if id(c) not in laws:
            laws[id(c)] = _law(c, model, dt, steps)
        runs.append({"plant": pick(plants, i), "model": model, "law": laws[id(c)],
                     "q0": vector(pick(q0s, i), n, f"q0[{i}]"), "qd0": vector(pick(qd0s, i), n, f"qd0[{i}]")})
    setup = _setup(plants[0], dt, steps, **{"method": "rk4", "control_dt": None, "substeps": 1, "tau_max": None, "friction": False,
                                            "noise": None, "seed": 0, "quantization": None, "delay": 0, "disturbance": None,
                                            "gravity": None, "max_velocity": 1e4, **options})
    outs = _core_call(_core._control_simulate_batch, runs, ref, setup, int(threads))
    results = []
    for i, o in enumerate(outs):
        if isinstance(o, str):
            if raise_on_error:
                raise ControlError(f"simulate_batch run {i}: {o}")
            results.append(o)
        else:
            c = pick(ctrls, i)
            results.append(SimResult(o, pick(plants, i), c, c.label, dt, model=robot))
    return results


class SimResult:
    """A recorded closed-loop run: ``t`` (K+1,), ``q``, ``qd``, ``qdd``, ``tau``, ``q_ref``,
    ``qd_ref``, ``qdd_ref``, ``error`` = q_ref - q, ``error_rate`` = qd_ref - qd (K+1, n);
    ``states`` (K+1, m) the controller's internal states (integrators, a_hat); for task-space
    controllers ``x`` (K+1, 7) the tool pose [p; quaternion w x y z] and ``x_error`` (K+1, 6)
    [position error; orientation error]; with an obstacle task ``clearance`` (K+1,) the smallest
    pair distance [m], ``closest_pair`` its names per sample and ``clearance_kept`` (all >= safety). Metrics: ``rms_error``, ``max_error``,
    ``settling_time()``, ``peak_torque``, ``energy``; ``plot()``, ``to_csv()``, ``summary()``.

    >>> import robodyn as rd
    >>> r = rd.models.planar2r()
    >>> res = rd.simulate(r, rd.control.ComputedTorque(r, kp=100, kd=20), [0.5, 0.2], t_final=1.0)
    >>> res.t.shape, res.q.shape, res.error[0]  # 1 ms steps; e = q_ref - q [rad]
    ((1001,), (1001, 2), array([0.5, 0.2]))
    >>> res.settling_time().round(3), res.peak_torque.round(1)  # s, N m
    (array([0.584, 0.584]), array([169.6,  53.2]))
    >>> print(res.summary().splitlines()[0])
    computed torque on planar 2R: 1 s at dt = 0.001 s
    """

    def __init__(self, out: dict, robot, controller, label: str, dt: float, model=None):
        # robot: the plant simulated; model: the robot the controller was given (None: the plant)
        self.robot, self.controller, self.label, self.dt = robot, controller, label, dt
        self.model = model
        self.t = out["t"]
        for k in ("q", "qd", "qdd", "tau", "q_ref", "qd_ref", "qdd_ref", "states"):
            setattr(self, k, out[k])
        task = out["task"]
        self.x = task[:, :7] if task.shape[1] else None
        self.x_error = task[:, 7:13] if task.shape[1] else None
        self.error = self.q_ref - self.q
        self.error_rate = self.qd_ref - self.qd
        self.clearance = self.closest_pair = self.clearance_kept = None
        if task.shape[1] > 13:
            self._obstacle_record(task[:, 13], task[:, 14].astype(int))

    def _obstacle_record(self, clearance, pair):
        """the obstacle task's record: smallest distance per sample [m], its pair; a warning
        when it fell below the safety distance"""
        c = self.controller
        names = getattr(c, "pair_names", [])
        self.clearance = clearance
        self.closest_pair = [names[k] if 0 <= k < len(names) else None for k in pair]
        self.clearance_kept = bool(clearance.min() >= c.safety - 1e-6)
        if not self.clearance_kept:
            k = int(np.argmin(clearance))
            a, b = self.closest_pair[k] or ("?", "?")
            warnings.warn(f"{self.label}: the clearance fell to {clearance[k] * 1e3:.1f} mm < safety {c.safety * 1e3:.1f} mm "
                          f"at t = {self.t[k]:.3f} s ({a} - {b}): the tool task leaves too little null-space motion",
                          ClearanceWarning, stacklevel=4)

    @property
    def n(self) -> int:
        return self.q.shape[1]

    @property
    def s(self) -> np.ndarray:
        """The sliding variable e_dot + Lambda e of a sliding-mode controller."""
        return self.controller.sliding_variable(self.error, self.error_rate)

    @property
    def rms_error(self) -> np.ndarray:
        """RMS tracking error per joint (rad or m)."""
        return np.sqrt(np.mean(self.error**2, axis=0))

    @property
    def max_error(self) -> np.ndarray:
        """Largest |error| per joint."""
        return np.abs(self.error).max(axis=0)

    @property
    def peak_torque(self) -> np.ndarray:
        """Largest |tau| per joint (N m or N)."""
        return np.abs(self.tau).max(axis=0)

    @property
    def energy(self) -> float:
        """Actuator energy, the integral of sum |tau_i qd_i| dt [J] (trapezoidal rule)."""
        p = np.abs(self.tau * self.qd).sum(axis=1)
        return float(np.sum(0.5 * (p[1:] + p[:-1])) * self.dt)

    def settling_time(self, tol: float = 0.02) -> np.ndarray:
        """Per joint, the first time after which |e| stays within ``tol`` times its largest value
        (or within ``tol`` absolute when the error is 0 from the start); NaN if it never settles."""
        e = np.abs(self.error)
        emax = e.max(axis=0)
        band = np.where(emax > 0, tol * emax, tol)
        out = np.full(self.n, np.nan)
        for j in range(self.n):
            outside = np.flatnonzero(e[:, j] > band[j])
            if outside.size == 0:
                out[j] = 0.0
            elif outside[-1] < len(self.t) - 1:
                out[j] = self.t[outside[-1] + 1]
        return out

    def metrics(self) -> dict:
        """The metrics as a dict of plain values."""
        return {"rms_error": self.rms_error.tolist(), "max_error": self.max_error.tolist(),
                "settling_time": self.settling_time().tolist(), "peak_torque": self.peak_torque.tolist(), "energy": self.energy}

    def summary(self) -> str:
        pos, _, eff = units(self.robot)
        lines = [f"{self.label} on {self.robot.name}: {self.t[-1]:.3g} s at dt = {self.dt:g} s"]
        for j in range(self.n):
            lines.append(f"  q{j + 1}: rms error {self.rms_error[j]:.3e} {pos[j]}, max {self.max_error[j]:.3e} {pos[j]}, "
                         f"peak torque {self.peak_torque[j]:.3g} {eff[j]}")
        lines.append(f"  actuator energy {self.energy:.4g} J")
        return "\n".join(lines)

    def to_csv(self, path) -> Path:
        """Write t, q1..qn, qd*, qdd*, tau*, q_ref*, qd_ref*, qdd_ref*, e* columns (SI units)."""
        path = Path(path)
        names = ["t"]
        cols = [self.t[:, None]]
        for key, arr in (("q", self.q), ("qd", self.qd), ("qdd", self.qdd), ("tau", self.tau), ("q_ref", self.q_ref),
                         ("qd_ref", self.qd_ref), ("qdd_ref", self.qdd_ref), ("e", self.error)):
            names += [f"{key}{j + 1}" for j in range(self.n)]
            cols.append(arr)
        data = np.hstack(cols)
        with path.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(names)
            w.writerows(data.tolist())
        return path

    def unknown_payload(self) -> float:
        """Mass [kg] the plant carries beyond the robot the controller was given (0 when the
        controller knows the plant).

        >>> import robodyn as rd
        >>> r = rd.models.planar2r()
        >>> res = rd.simulate(r, rd.control.PDGravity(kp=100, kd=20), [0.3, 0.2], t_final=0.01,
        ...                   plant=rd.control.with_payload(r, 0.5))
        >>> round(res.unknown_payload(), 12)
        0.5
        """
        if self.model is None or self.model is self.robot:
            return 0.0
        m_plant = self.robot.dynamic_parameters()[9::10].sum()
        m_model = self.model.dynamic_parameters()[9::10].sum()
        return float(m_plant - m_model)

    def plot(self, path=None, *, title=None):
        """Tracking (q and q_ref), error and torque panels, one colour per joint q1..qn, units per
        joint type, the legend beside the panels; the title names a payload the controller does
        not know. Saved to ``path`` when given. Returns the figure.

        >>> import matplotlib.pyplot as plt, robodyn as rd
        >>> r = rd.models.planar2r()
        >>> res = rd.simulate(r, rd.control.PDGravity(kp=100, kd=20), [0.3, 0.2], t_final=0.05,
        ...                   plant=rd.control.with_payload(r, 0.5))
        >>> fig = res.plot()
        >>> fig.texts[0].get_text()
        'PD + gravity on planar 2R, +0.5 kg payload unknown to the controller'
        >>> plt.close(fig)
        """
        import matplotlib.pyplot as plt
        from matplotlib.lines import Line2D

        pos, _, eff = units(self.robot)
        types = set(self.robot.joint_types)
        pu = "rad" if types == {"R"} else ("m" if types == {"P"} else "rad | m")
        tu = "N m" if types == {"R"} else ("N" if types == {"P"} else "N m | N")
        fig, ax = plt.subplots(3, 1, figsize=(9.5, 8.5), sharex=True, layout="constrained")
        for j in range(self.n):
            c = f"C{j % 10}"
            ax[0].plot(self.t, self.q[:, j], color=c)
            ax[0].plot(self.t, self.q_ref[:, j], color=c, ls="--", lw=1)
            ax[1].plot(self.t, self.error[:, j], color=c)
            ax[2].plot(self.t, self.tau[:, j], color=c)
        ax[0].set_ylabel(f"q [{pu}]")
        ax[1].set_ylabel(f"error q_ref - q [{pu}]")
        ax[2].set_ylabel(f"torque [{tu}]")
        ax[2].set_xlabel("t [s]")
        for a in ax:
            a.grid(alpha=0.3)
        # one legend for the three panels, beside them (never on the data)
        handles = [Line2D([], [], color=f"C{j % 10}", label=f"q{j + 1} [{pos[j]}], tau{j + 1} [{eff[j]}]")
                   for j in range(self.n)]
        handles.append(Line2D([], [], color="0.3", ls="--", lw=1, label="reference q_ref"))
        ax[0].legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
        if title is None:
            extra = self.unknown_payload()
            title = f"{self.label} on {self.robot.name}" + (
                f", +{extra:.3g} kg payload unknown to the controller" if extra > 1e-9 else "")
        fig.suptitle(title)
        if path is not None:
            fig.savefig(path, dpi=110)
        return fig

    def __repr__(self) -> str:
        return f"SimResult({self.label}, {len(self.t)} samples, rms error {np.round(self.rms_error, 6).tolist()})"


def with_payload(robot, mass: float, com=(0.0, 0.0, 0.0)):
    """A copy of ``robot`` with a point mass [kg] added to the last link at ``com`` (link
    frame n) — a plant with a payload its controller does not know.

    >>> import robodyn as rd
    >>> r = rd.models.planar2r()
    >>> float(rd.control.with_payload(r, 0.5).dynamic_parameters()[-1])
    1.5
    """
    if not (np.isfinite(mass) and mass >= 0):
        raise ControlError(f"with_payload: mass must be >= 0 kg, got {mass}")
    c = vector(com, 3, "com")
    p = robot.dynamic_parameters().reshape(robot.dof, 10).copy()
    I = mass * (np.dot(c, c) * np.eye(3) - np.outer(c, c))
    p[-1, :6] += [I[0, 0], I[0, 1], I[0, 2], I[1, 1], I[1, 2], I[2, 2]]
    p[-1, 6:9] += mass * c
    p[-1, 9] += mass
    return robot.with_dynamic_parameters(p)


def scaled_parameters(robot, error: float, seed: int = 0):
    """A copy of ``robot`` with every link's inertial parameters scaled by a random factor in
    [1 - error, 1 + error] (one factor per link, so each link stays physical).

    >>> import robodyn as rd
    >>> r = rd.models.planar2r()
    >>> m = rd.control.scaled_parameters(r, 0.1).dynamic_parameters()[9::10]
    >>> bool(all(0.9 <= v <= 1.1 for v in m))
    True
    """
    if not (0 <= error < 1):
        raise ControlError(f"scaled_parameters: error must be in [0, 1), got {error}")
    rng = np.random.default_rng(seed)
    p = robot.dynamic_parameters().reshape(robot.dof, 10)
    f = rng.uniform(1 - error, 1 + error, size=(robot.dof, 1))
    return robot.with_dynamic_parameters(p * f)
